//! Targets: deterministic manoeuvres (constant rate, constant acceleration, weave) and random Gauss-Markov ones.
//!
//! A target flies either directly in line-of-sight angle (the thesis's
//! Chapter II reading, where the target's angle phi above the attacker is a
//! given function of time and the attacker's own translation is ignored) or
//! in a plane, where the line of sight follows from both aircraft's
//! positions (the geometry of the thesis's Figure 2). Angles are radians,
//! counter-clockwise positive: a positive line-of-sight angle is to the
//! attacker's left, a positive lateral acceleration turns left.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::error::{Result, finite, non_negative, positive};

/// The target's manoeuvre: its acceleration program. In angular geometry
/// the acceleration is phi'' (rad/s^2); in planar geometry it is the lateral
/// acceleration (m/s^2, positive to the target's left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Manoeuvre {
    /// No acceleration: constant line-of-sight rate, or straight flight.
    None,
    /// A constant acceleration: the accelerating crossing target of Figure 2.
    Constant {
        /// The acceleration.
        acceleration: f64,
    },
    /// A weave: acceleration amplitude sin(2 pi t / period + phase).
    Weave {
        /// Peak acceleration.
        amplitude: f64,
        /// Period, s.
        period: f64,
        /// Phase at t = 0, rad.
        phase: f64,
    },
    /// First-order Gauss-Markov acceleration with the given stationary
    /// standard deviation and correlation time, started from its stationary law.
    GaussMarkov {
        /// Stationary standard deviation of the acceleration.
        std: f64,
        /// Correlation time, s.
        time_constant: f64,
    },
}

impl Manoeuvre {
    fn validate(&self) -> Result<()> {
        match *self {
            Manoeuvre::None => {}
            Manoeuvre::Constant { acceleration } => {
                finite("target acceleration", acceleration)?;
            }
            Manoeuvre::Weave { amplitude, period, phase } => {
                finite("weave amplitude", amplitude)?;
                positive("weave period", period)?;
                finite("weave phase", phase)?;
            }
            Manoeuvre::GaussMarkov { std, time_constant } => {
                non_negative("Gauss-Markov std", std)?;
                positive("Gauss-Markov time_constant", time_constant)?;
            }
        }
        Ok(())
    }

    /// Whether the manoeuvre draws random numbers.
    pub fn is_random(&self) -> bool {
        matches!(self, Manoeuvre::GaussMarkov { .. })
    }
}

/// Where the target starts and how it flies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// The target moves in line-of-sight angle directly.
    Angular {
        /// Initial line-of-sight angle, rad.
        angle: f64,
        /// Initial line-of-sight rate, rad/s.
        rate: f64,
        /// phi'' program.
        manoeuvre: Manoeuvre,
    },
    /// The target flies in the plane; the attacker starts at the origin.
    Planar {
        /// Initial position (x, y), m.
        position: (f64, f64),
        /// Speed, m/s.
        speed: f64,
        /// Initial heading, rad (0 along +x, the attacker's initial heading).
        heading: f64,
        /// Lateral acceleration program, m/s^2.
        manoeuvre: Manoeuvre,
    },
}

impl Target {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] for a NaN or infinite angle, rate, position,
    /// speed, heading or manoeuvre parameter; [`crate::Error::InvalidParameter`]
    /// for a speed, weave period or Gauss-Markov time constant that is not
    /// positive, or a negative Gauss-Markov standard deviation.
    pub fn validate(&self) -> Result<()> {
        match *self {
            Target::Angular { angle, rate, manoeuvre } => {
                finite("target angle", angle)?;
                finite("target rate", rate)?;
                manoeuvre.validate()
            }
            Target::Planar { position, speed, heading, manoeuvre } => {
                finite("target x", position.0)?;
                finite("target y", position.1)?;
                positive("target speed", speed)?;
                finite("target heading", heading)?;
                manoeuvre.validate()
            }
        }
    }

    /// The manoeuvre.
    pub fn manoeuvre(&self) -> Manoeuvre {
        match *self {
            Target::Angular { manoeuvre, .. } | Target::Planar { manoeuvre, .. } => manoeuvre,
        }
    }
}

/// The target's kinematic state during an engagement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum TargetState {
    Angular { angle: f64, rate: f64, accel: f64 },
    Planar { x: f64, y: f64, heading: f64, speed: f64, accel: f64 },
}

impl TargetState {
    /// The initial state; a Gauss-Markov acceleration is drawn from its stationary law.
    pub(crate) fn start<R: Rng>(target: &Target, rng: &mut R) -> Self {
        let accel = initial_accel(&target.manoeuvre(), rng);
        match *target {
            Target::Angular { angle, rate, .. } => TargetState::Angular { angle, rate, accel },
            Target::Planar { position, speed, heading, .. } => {
                TargetState::Planar { x: position.0, y: position.1, heading, speed, accel }
            }
        }
    }

    fn accel(&self) -> f64 {
        match *self {
            TargetState::Angular { accel, .. } | TargetState::Planar { accel, .. } => accel,
        }
    }

    /// Advances from `t` to `t + dt`. Deterministic accelerations are taken
    /// at the step's midpoint; the Gauss-Markov one is held over the step and
    /// then updated exactly.
    pub(crate) fn step<R: Rng>(&mut self, manoeuvre: &Manoeuvre, t: f64, dt: f64, rng: &mut R) {
        let a = match *manoeuvre {
            Manoeuvre::None => 0.0,
            Manoeuvre::Constant { acceleration } => acceleration,
            Manoeuvre::Weave { amplitude, period, phase } => {
                amplitude * (std::f64::consts::TAU * (t + 0.5 * dt) / period + phase).sin()
            }
            Manoeuvre::GaussMarkov { .. } => self.accel(),
        };
        let next_accel = match *manoeuvre {
            Manoeuvre::GaussMarkov { std, time_constant } => {
                let decay = (-dt / time_constant).exp();
                let n: f64 = StandardNormal.sample(rng);
                decay * self.accel() + std * (1.0 - decay * decay).sqrt() * n
            }
            _ => a,
        };
        match self {
            TargetState::Angular { angle, rate, accel } => {
                *angle += *rate * dt + 0.5 * a * dt * dt;
                *rate += a * dt;
                *accel = next_accel;
            }
            TargetState::Planar { x, y, heading, speed, accel } => {
                let turn = a / *speed;
                let mid = *heading + 0.5 * turn * dt;
                *x += *speed * dt * mid.cos();
                *y += *speed * dt * mid.sin();
                *heading += turn * dt;
                *accel = next_accel;
            }
        }
    }
}

fn initial_accel<R: Rng>(m: &Manoeuvre, rng: &mut R) -> f64 {
    match *m {
        Manoeuvre::None => 0.0,
        Manoeuvre::Constant { acceleration } => acceleration,
        Manoeuvre::Weave { amplitude, phase, .. } => amplitude * phase.sin(),
        Manoeuvre::GaussMarkov { std, .. } => {
            let n: f64 = StandardNormal.sample(rng);
            std * n
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn constant_acceleration_is_exact_parabola() {
        let target = Target::Angular { angle: 0.1, rate: -0.2, manoeuvre: Manoeuvre::Constant { acceleration: 0.05 } };
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut s = TargetState::start(&target, &mut rng);
        let dt = 0.01;
        for k in 0..300 {
            s.step(&target.manoeuvre(), k as f64 * dt, dt, &mut rng);
        }
        let t = 3.0;
        let TargetState::Angular { angle, rate, .. } = s else { panic!("angular") };
        assert!((angle - (0.1 - 0.2 * t + 0.025 * t * t)).abs() < 1e-12);
        assert!((rate - (-0.2 + 0.05 * t)).abs() < 1e-12);
    }

    #[test]
    fn planar_turn_stays_on_its_circle() {
        // Speed 100 m/s, 10 m/s^2 to the left: radius 1000 m about (0, 1000).
        let target = Target::Planar {
            position: (0.0, 0.0),
            speed: 100.0,
            heading: 0.0,
            manoeuvre: Manoeuvre::Constant { acceleration: 10.0 },
        };
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut s = TargetState::start(&target, &mut rng);
        for k in 0..1000 {
            s.step(&target.manoeuvre(), k as f64 * 0.01, 0.01, &mut rng);
        }
        let TargetState::Planar { x, y, .. } = s else { panic!("planar") };
        let r = (x * x + (y - 1000.0).powi(2)).sqrt();
        assert!((r - 1000.0).abs() < 1e-2, "radius {r}");
    }

    #[test]
    fn gauss_markov_acceleration_has_its_stationary_statistics() {
        // Exact AR(1) discretization: variance std^2 and lag-one correlation
        // e^(-dt/tau) at every step; check both over a long run.
        let (std, tau, dt) = (0.3, 0.5, 0.01);
        let m = Manoeuvre::GaussMarkov { std, time_constant: tau };
        let target = Target::Angular { angle: 0.0, rate: 0.0, manoeuvre: m };
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let mut s = TargetState::start(&target, &mut rng);
        let n = 200_000;
        let (mut sum2, mut lag1, mut prev) = (0.0, 0.0, s.accel());
        for k in 0..n {
            s.step(&m, k as f64 * dt, dt, &mut rng);
            let a = s.accel();
            sum2 += a * a;
            lag1 += a * prev;
            prev = a;
        }
        let var = sum2 / n as f64;
        let rho = lag1 / sum2;
        // 200 000 samples of a process with correlation time 50 steps: ~2000
        // independent ones, so a few percent of sampling error.
        assert!((var / (std * std) - 1.0).abs() < 0.1, "variance {var}");
        assert!((rho - (-dt / tau).exp()).abs() < 2e-3, "lag-one correlation {rho}");
    }

    #[test]
    fn bad_targets_are_errors() {
        let t = Target::Planar { position: (0.0, 0.0), speed: 0.0, heading: 0.0, manoeuvre: Manoeuvre::None };
        assert!(t.validate().is_err());
        let t = Target::Angular {
            angle: 0.0,
            rate: 0.0,
            manoeuvre: Manoeuvre::GaussMarkov { std: 1.0, time_constant: -1.0 },
        };
        assert!(t.validate().is_err());
    }
}
