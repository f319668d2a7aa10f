//! Human noise as a noise-to-signal ratio, in the convention of the optimal-control model of the human operator.
//!
//! Kleinman, Baron and Levison ("An optimal control model of human response,
//! Part I", Automatica 6, 1970, pp. 357-369) model the operator's
//! observation and motor "remnant" as white noises whose spectral densities
//! scale with the variance of the signal they corrupt:
//! V = pi * rho * sigma^2, with rho = 0.01 (-20 dB) for observation noise and
//! rho = 0.003 (-25 dB) for motor noise found to fit a wide range of
//! laboratory tracking tasks. [`NoiseRatio`] holds rho in decibels, and
//! [`NoiseRatio::sample_variance`] turns it into the variance of one
//! zero-order-hold sample of length `dt` (V / dt), so results do not depend
//! on the simulation step.
//!
//! Reading: in the laboratory tasks sigma^2 is the closed-loop variance of the
//! displayed signal, found by iterating the model. Here the signal is the
//! instantaneous magnitude of the quantity observed (the target's angle off
//! the nose, its rate, or the commanded control) plus a small floor, so the
//! noise shrinks as the pilot closes on the target, which is the same scaling
//! applied sample by sample and needs no iteration.

use crate::error::{Result, finite};

/// A noise-to-signal ratio rho, stored in decibels (10 log10 rho).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseRatio {
    decibels: f64,
}

impl NoiseRatio {
    /// Kleinman, Baron and Levison's observation noise ratio: -20 dB (rho = 0.01).
    pub const KBL_OBSERVATION_DB: f64 = -20.0;
    /// Kleinman, Baron and Levison's motor noise ratio: -25 dB (rho ~ 0.003).
    pub const KBL_MOTOR_DB: f64 = -25.0;

    /// A ratio of `decibels` dB. Any finite value is allowed; very negative
    /// values approach a noiseless pilot.
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] for a NaN or infinite ratio.
    pub fn from_db(decibels: f64) -> Result<Self> {
        finite("noise-to-signal ratio (dB)", decibels)?;
        Ok(Self { decibels })
    }

    /// The ratio in decibels.
    pub fn decibels(&self) -> f64 {
        self.decibels
    }

    /// The ratio rho itself: 10^(dB / 10).
    pub fn ratio(&self) -> f64 {
        10f64.powf(self.decibels / 10.0)
    }

    /// The spectral density V = pi rho sigma^2 of white noise on a signal of
    /// variance `signal_variance` (Kleinman, Baron and Levison 1970).
    pub fn spectral_density(&self, signal_variance: f64) -> f64 {
        std::f64::consts::PI * self.ratio() * signal_variance
    }

    /// The variance V / dt of one sample held over a step `dt` of that white noise.
    pub fn sample_variance(&self, signal_variance: f64, dt: f64) -> f64 {
        self.spectral_density(signal_variance) / dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decibels_convert() {
        let r = NoiseRatio::from_db(-20.0).unwrap();
        assert!((r.ratio() - 0.01).abs() < 1e-15);
        let m = NoiseRatio::from_db(NoiseRatio::KBL_MOTOR_DB).unwrap();
        assert!((m.ratio() - 0.003_162_277_660_168_379).abs() < 1e-15);
        assert!((r.sample_variance(2.0, 0.5) - std::f64::consts::PI * 0.04).abs() < 1e-15);
        assert!(NoiseRatio::from_db(f64::NAN).is_err());
        assert!(NoiseRatio::from_db(f64::INFINITY).is_err());
    }
}
