//! The control selector: one trait, and the pilots that implement it.
//!
//! The second block of Figure 1 "must then select the appropriate controls
//! which will cause the attacker to intercept the target somewhere along its
//! predicted trajectory". Every selector sees the same estimator output, so
//! a comparison of selectors isolates what each does with the information.

mod linear;
mod min_time;
mod regulator;

pub use linear::{LinearLaw, LinearPilot, PursuitGains};
pub use min_time::{MinTimePilot, MinTimeSettings};
pub use regulator::{HorizonReading, RegulatorPilot, RegulatorSettings};

use crate::estimator::Prediction;
use crate::neuromuscular::InputLimits;

/// What a selector knows when it chooses a command.
#[derive(Debug, Clone, Copy)]
pub struct SelectorInput<'a> {
    /// Absolute time the plan starts from, s (now, or now plus the reaction
    /// delay when the pilot compensates his own delay).
    pub time: f64,
    /// The attacker's state at that time (the plant's components).
    pub own_state: &'a [f64],
    /// The attacker's pointing angle at that time, rad.
    pub own_angle: f64,
    /// Its rate, rad/s.
    pub own_rate: f64,
    /// The predicted line of sight from that time on.
    pub prediction: &'a Prediction,
    /// The plant's input limits.
    pub limits: InputLimits,
}

impl SelectorInput<'_> {
    /// The predicted pointing error (line of sight minus own angle), rad, and its rate.
    pub fn error(&self) -> (f64, f64) {
        let s = self.prediction.now();
        (s[0] - self.own_angle, s[1] - self.own_rate)
    }
}

/// A control selector: given the predicted target and its own state, the
/// command to send to the neuromuscular stage.
pub trait Selector {
    /// A short name for reports.
    fn name(&self) -> &str;

    /// The command at `input.time`. Called once per simulation step.
    fn command(&mut self, input: &SelectorInput<'_>) -> f64;

    /// Whether the selector will look beyond the prediction's first point at
    /// `time`; if not, the engagement skips computing the trajectory.
    fn needs_trajectory(&self, time: f64) -> bool {
        let _ = time;
        true
    }
}

/// Every pilot this crate provides, as one value (what a scenario file builds).
#[derive(Debug, Clone, PartialEq)]
pub enum Pilot {
    /// A linear pursuit law.
    Linear(LinearPilot),
    /// The minimum-time director.
    MinTime(MinTimePilot),
    /// The stochastic-regulator pilot.
    Regulator(RegulatorPilot),
}

impl Selector for Pilot {
    fn name(&self) -> &str {
        match self {
            Pilot::Linear(p) => p.name(),
            Pilot::MinTime(p) => p.name(),
            Pilot::Regulator(p) => p.name(),
        }
    }

    fn command(&mut self, input: &SelectorInput<'_>) -> f64 {
        match self {
            Pilot::Linear(p) => p.command(input),
            Pilot::MinTime(p) => p.command(input),
            Pilot::Regulator(p) => p.command(input),
        }
    }

    fn needs_trajectory(&self, time: f64) -> bool {
        match self {
            Pilot::Linear(p) => p.needs_trajectory(time),
            Pilot::MinTime(p) => p.needs_trajectory(time),
            Pilot::Regulator(p) => p.needs_trajectory(time),
        }
    }
}
