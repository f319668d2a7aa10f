//! The attacker's dynamics as the engagement sees them: a state, a scalar pilot input, and a pointing direction.

use lti::PitchModel;
use nalgebra::Vector2;

use crate::error::{Result, finite};
use crate::neuromuscular::InputLimits;

/// A plant the pilot flies: one scalar input through the neuromuscular
/// stage, and a pointing angle (with its rate) that the pilot tries to lay
/// on the target's line of sight.
pub trait Plant: Clone + Send + Sync {
    /// The plant's state.
    type State: Copy + Send + Sync + std::fmt::Debug;

    /// The initial state.
    fn initial(&self) -> Self::State;

    /// The state `dt` seconds later with input `u` held over the step.
    fn step(&self, x: &Self::State, u: f64, dt: f64) -> Self::State;

    /// The pointing angle (rad) and its rate (rad/s).
    fn pointing(&self, x: &Self::State) -> (f64, f64);

    /// The state's components, for selectors that plan on the whole state.
    fn components(x: &Self::State) -> &[f64];

    /// The input limits.
    fn limits(&self) -> InputLimits;
}

/// The thesis's Chapter II pitch (or heading) model J theta'' + B theta' = T
/// (Eq. 2.1), stepped exactly under a torque held over each step (Eq. 2.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchPlant {
    model: PitchModel,
    limits: InputLimits,
    initial: Vector2<f64>,
}

impl PitchPlant {
    /// A pitch plant with torque `limits` starting from angle `angle` and rate `rate`.
    ///
    /// # Errors
    /// A non-finite initial state.
    pub fn new(model: PitchModel, limits: InputLimits, angle: f64, rate: f64) -> Result<Self> {
        finite("initial angle", angle)?;
        finite("initial rate", rate)?;
        Ok(Self { model, limits, initial: Vector2::new(angle, rate) })
    }

    /// The pitch model.
    pub fn model(&self) -> &PitchModel {
        &self.model
    }
}

impl Plant for PitchPlant {
    type State = Vector2<f64>;

    fn initial(&self) -> Vector2<f64> {
        self.initial
    }

    fn step(&self, x: &Vector2<f64>, u: f64, dt: f64) -> Vector2<f64> {
        self.model.response_unchecked(x, u, dt)
    }

    fn pointing(&self, x: &Vector2<f64>) -> (f64, f64) {
        (x[0], x[1])
    }

    fn components(x: &Vector2<f64>) -> &[f64] {
        x.as_slice()
    }

    fn limits(&self) -> InputLimits {
        self.limits
    }
}
