//! The estimator: a Kalman filter on the target's line-of-sight angle, rate and acceleration, and its predictor.
//!
//! Chapter I asks for "a dynamical estimator [that] must utilize all
//! appropriate, noise-corrupted inputs to predict not only some future target
//! position, but also a total target trajectory over some realistic time
//! span". The filter's state is s = (phi, phi', phi'') of the line of sight,
//! with phi''' driven by white noise: either white jerk (constant
//! acceleration model) or a first-order Gauss-Markov acceleration (Singer's
//! model). The pilot observes the line-of-sight angle, and by default its
//! rate (Kleinman, Baron and Levison's operator perceives a displayed
//! quantity and its rate), each with noise and an optional delay; the
//! predictor carries the estimate forward over the delay and then over a
//! horizon, with its covariance.

use nalgebra::{Matrix3, RowVector3, Vector3};

use crate::delay::DelayLine;
use crate::error::{Result, non_negative, positive, whole_steps};
use crate::noise::NoiseRatio;

/// The filter's model of how the target's line of sight moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TargetModel {
    /// phi''' is white noise of spectral density `jerk_density` (rad^2/s^5):
    /// the acceleration is a random walk.
    ConstantAcceleration {
        /// Spectral density of the jerk, rad^2/s^5. Zero makes the acceleration constant.
        jerk_density: f64,
    },
    /// Singer's model: phi'' is a first-order Gauss-Markov process with the
    /// given standard deviation (rad/s^2) and correlation time (s).
    Singer {
        /// Stationary standard deviation of the acceleration, rad/s^2.
        acceleration_std: f64,
        /// Correlation time of the acceleration, s.
        time_constant: f64,
    },
}

impl TargetModel {
    fn validate(&self) -> Result<()> {
        match *self {
            TargetModel::ConstantAcceleration { jerk_density } => {
                non_negative("jerk_density", jerk_density)?;
            }
            TargetModel::Singer { acceleration_std, time_constant } => {
                non_negative("acceleration_std", acceleration_std)?;
                positive("time_constant", time_constant)?;
            }
        }
        Ok(())
    }

    /// The decay rate beta of the acceleration (0 for constant acceleration).
    fn decay(&self) -> f64 {
        match *self {
            TargetModel::ConstantAcceleration { .. } => 0.0,
            TargetModel::Singer { time_constant, .. } => 1.0 / time_constant,
        }
    }

    /// The diffusion of phi'' (rad^2/s^5).
    fn diffusion(&self) -> f64 {
        match *self {
            TargetModel::ConstantAcceleration { jerk_density } => jerk_density,
            TargetModel::Singer { acceleration_std, time_constant } => {
                2.0 * acceleration_std * acceleration_std / time_constant
            }
        }
    }

    /// The continuous model matrix A of s' = A s + w.
    fn a(&self) -> Matrix3<f64> {
        Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -self.decay())
    }

    /// The state transition matrix exp(A s) in closed form, for any s:
    /// [[1, s, s^2 phi_2(-beta s)], [0, 1, s phi_1(-beta s)], [0, 0, e^{-beta s}]].
    pub fn transition(&self, s: f64) -> Matrix3<f64> {
        let z = -self.decay() * s;
        Matrix3::new(1.0, s, s * s * lti::phi2(z), 0.0, 1.0, s * lti::phi1(z), 0.0, 0.0, z.exp())
    }

    /// The exact one-step map (Phi, Q) over `dt` (Van Loan, through `lti`).
    fn discrete(&self, dt: f64) -> Result<(Matrix3<f64>, Matrix3<f64>)> {
        let q = Matrix3::from_diagonal(&Vector3::new(0.0, 0.0, self.diffusion()));
        let d = lti::discretize_noise(&self.a(), &q, dt)?;
        Ok((self.transition(dt), d.covariance))
    }
}

/// The estimator's settings, as plain fields; [`EstimatorConfig::new`] validates them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorSettings {
    /// How the filter models the target. Default: Singer, 0.1 rad/s^2, 2 s
    /// (our choice: a manoeuvring fighter seen at about a kilometre).
    pub model: TargetModel,
    /// Observation noise-to-signal ratio in dB, or `None` for a noiseless
    /// eye. Default -20 dB (Kleinman, Baron and Levison 1970).
    pub observation_noise_db: Option<f64>,
    /// Noise floor added to the observed signal's magnitude, rad (or rad/s
    /// for the rate). Default 1 mrad: our choice, a visual resolution of
    /// about 3.4 arc minutes.
    pub noise_floor: f64,
    /// Whether the pilot also perceives the line-of-sight rate. Default true,
    /// as in Kleinman, Baron and Levison's model (displayed quantity and rate).
    pub observe_rate: bool,
    /// Delay from the eye to the estimator, s. Default 0: the optimal-control
    /// model's single lumped delay is put in the reaction delay of the
    /// neuromuscular stage instead, so it is not counted twice.
    pub observation_delay: f64,
    /// Prior standard deviation of the rate when only the angle is observed, rad/s. Default 0.5.
    pub initial_rate_std: f64,
    /// Prior standard deviation of the acceleration, rad/s^2. Default 0.5.
    pub initial_acceleration_std: f64,
    /// How far ahead the predictor reports the trajectory, s. Default 6 s.
    pub horizon: f64,
    /// Spacing of the reported trajectory, s. Default 0.1 s.
    pub horizon_step: f64,
}

impl Default for EstimatorSettings {
    fn default() -> Self {
        Self {
            model: TargetModel::Singer { acceleration_std: 0.1, time_constant: 2.0 },
            observation_noise_db: Some(NoiseRatio::KBL_OBSERVATION_DB),
            noise_floor: 1e-3,
            observe_rate: true,
            observation_delay: 0.0,
            initial_rate_std: 0.5,
            initial_acceleration_std: 0.5,
            horizon: 6.0,
            horizon_step: 0.1,
        }
    }
}

/// Validated estimator settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorConfig {
    settings: EstimatorSettings,
    noise: Option<NoiseRatio>,
}

impl EstimatorConfig {
    /// Validates `settings`.
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] for a NaN or infinite value;
    /// [`crate::Error::InvalidParameter`] for a negative delay, floor, standard
    /// deviation or jerk density, a prior standard deviation whose square
    /// overflows, a horizon step or Singer time constant that is not positive,
    /// or a horizon of more than 10^6 steps; [`crate::Error::NotMultipleOfStep`]
    /// for a horizon that is not a whole number of horizon steps.
    pub fn new(settings: EstimatorSettings) -> Result<Self> {
        settings.model.validate()?;
        let noise = settings.observation_noise_db.map(NoiseRatio::from_db).transpose()?;
        non_negative("noise_floor", settings.noise_floor)?;
        non_negative("observation_delay", settings.observation_delay)?;
        for (what, std) in [
            ("initial_rate_std", settings.initial_rate_std),
            ("initial_acceleration_std", settings.initial_acceleration_std),
        ] {
            non_negative(what, std)?;
            // The filter starts from the variance std^2, which must not overflow.
            if !(std * std).is_finite() {
                return Err(crate::Error::InvalidParameter { what, value: std, reason: "its square overflows" });
            }
        }
        positive("horizon_step", settings.horizon_step)?;
        non_negative("horizon", settings.horizon)?;
        whole_steps("horizon", settings.horizon, settings.horizon_step)?;
        Ok(Self { settings, noise })
    }

    /// The settings.
    pub fn settings(&self) -> &EstimatorSettings {
        &self.settings
    }

    /// The observation noise ratio, if any.
    pub fn noise(&self) -> Option<NoiseRatio> {
        self.noise
    }
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        let settings = EstimatorSettings::default();
        let noise = settings.observation_noise_db.and_then(|db| NoiseRatio::from_db(db).ok());
        Self { settings, noise }
    }
}

/// One observation of the line of sight: angle (rad) and optionally rate
/// (rad/s), with the variances of their noises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Observed line-of-sight angle, rad.
    pub angle: f64,
    /// Variance of the angle's noise, rad^2.
    pub angle_variance: f64,
    /// Observed line-of-sight rate and its noise variance, if perceived.
    pub rate: Option<(f64, f64)>,
}

/// The predicted target trajectory: the line-of-sight state on a uniform
/// grid from the prediction's origin, with covariances.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    origin: f64,
    spacing: f64,
    model: TargetModel,
    mean: Vec<Vector3<f64>>,
    covariance: Vec<Matrix3<f64>>,
}

impl Prediction {
    /// Absolute time of the first point, s.
    pub fn origin(&self) -> f64 {
        self.origin
    }

    /// Spacing of the points, s.
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// The predicted state (phi, phi', phi'') at the origin.
    pub fn now(&self) -> Vector3<f64> {
        self.mean[0]
    }

    /// The predicted states on the grid, from the origin.
    pub fn mean(&self) -> &[Vector3<f64>] {
        &self.mean
    }

    /// Their covariances.
    pub fn covariance(&self) -> &[Matrix3<f64>] {
        &self.covariance
    }

    /// The predicted state `s` seconds after the origin (any s >= 0, also
    /// beyond the grid), from the model's transition in closed form.
    pub fn state_at(&self, s: f64) -> Vector3<f64> {
        self.model.transition(s) * self.mean[0]
    }
}

/// The Kalman filter and predictor of the target's line of sight.
#[derive(Debug, Clone)]
pub struct Estimator {
    config: EstimatorConfig,
    dt: f64,
    phi_dt: Matrix3<f64>,
    q_dt: Matrix3<f64>,
    phi_h: Matrix3<f64>,
    q_h: Matrix3<f64>,
    horizon_points: usize,
    delay: DelayLine<Option<Observation>>,
    state: Option<(Vector3<f64>, Matrix3<f64>)>,
}

impl Estimator {
    /// An estimator stepping every `dt` seconds.
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] or [`crate::Error::InvalidParameter`] for a
    /// `dt` that is not finite or not positive; [`crate::Error::NotMultipleOfStep`]
    /// for an observation delay that is not a whole number of steps,
    /// [`crate::Error::InvalidParameter`] for one of more than 10^6 steps;
    /// [`crate::Error::Lti`] when the target model's discretization over `dt` or
    /// the horizon step fails (an overflowing exponential).
    pub fn new(config: EstimatorConfig, dt: f64) -> Result<Self> {
        positive("dt", dt)?;
        let s = config.settings;
        let delay_steps = whole_steps("observation_delay", s.observation_delay, dt)?;
        let (phi_dt, q_dt) = s.model.discrete(dt)?;
        let (phi_h, q_h) = s.model.discrete(s.horizon_step)?;
        let horizon_points = whole_steps("horizon", s.horizon, s.horizon_step)? + 1;
        Ok(Self {
            config,
            dt,
            phi_dt,
            q_dt,
            phi_h,
            q_h,
            horizon_points,
            delay: DelayLine::new(delay_steps, None),
            state: None,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &EstimatorConfig {
        &self.config
    }

    /// The observation delay in steps.
    pub fn delay_steps(&self) -> usize {
        self.delay.steps()
    }

    /// The current (delayed) estimate and its covariance, once initialized.
    pub fn estimate(&self) -> Option<(Vector3<f64>, Matrix3<f64>)> {
        self.state
    }

    /// Advances the filter one step of `dt` and takes `observation` (made now;
    /// it reaches the filter after the observation delay). Call once per step.
    pub fn step(&mut self, observation: Option<Observation>) {
        let arriving = self.delay.push(observation);
        if let Some((x, p)) = self.state.as_mut() {
            *x = self.phi_dt * *x;
            *p = symmetrize(self.phi_dt * *p * self.phi_dt.transpose() + self.q_dt);
        }
        if let Some(obs) = arriving {
            self.update(&obs);
        }
    }

    fn update(&mut self, obs: &Observation) {
        let s = self.config.settings;
        let (x, p) = self.state.get_or_insert_with(|| {
            // First look: angle (and rate) as seen, acceleration unknown.
            let (rate, rate_var) = obs.rate.unwrap_or((0.0, s.initial_rate_std * s.initial_rate_std));
            let x0 = Vector3::new(obs.angle, rate, 0.0);
            let p0 = Matrix3::from_diagonal(&Vector3::new(
                obs.angle_variance,
                rate_var,
                s.initial_acceleration_std * s.initial_acceleration_std,
            ));
            (x0, p0)
        });
        scalar_update(x, p, RowVector3::new(1.0, 0.0, 0.0), obs.angle, obs.angle_variance);
        if let Some((rate, var)) = obs.rate {
            scalar_update(x, p, RowVector3::new(0.0, 1.0, 0.0), rate, var);
        }
    }

    /// The predicted trajectory with origin `lead` seconds after now (the
    /// estimate is first carried over the observation delay, then over
    /// `lead`), or `None` before the first observation has arrived. With
    /// `full` unset only the origin is computed.
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] or [`crate::Error::InvalidParameter`] for a
    /// `lead` that is not finite, negative or more than 10^6 steps;
    /// [`crate::Error::NotMultipleOfStep`] for one that is not a whole number of steps.
    pub fn predict(&self, now: f64, lead: f64, full: bool) -> Result<Option<Prediction>> {
        let lead_steps = whole_steps("prediction lead", lead, self.dt)?;
        let Some((x, p)) = self.state else { return Ok(None) };
        let steps = lead_steps + self.delay.steps();
        let mut x0 = x;
        let mut p0 = p;
        for _ in 0..steps {
            x0 = self.phi_dt * x0;
            p0 = symmetrize(self.phi_dt * p0 * self.phi_dt.transpose() + self.q_dt);
        }
        let mut mean = Vec::with_capacity(self.horizon_points);
        let mut covariance = Vec::with_capacity(self.horizon_points);
        mean.push(x0);
        covariance.push(p0);
        let points = if full { self.horizon_points } else { 1 };
        for _ in 1..points {
            x0 = self.phi_h * x0;
            p0 = symmetrize(self.phi_h * p0 * self.phi_h.transpose() + self.q_h);
            mean.push(x0);
            covariance.push(p0);
        }
        Ok(Some(Prediction {
            origin: now + lead,
            spacing: self.config.settings.horizon_step,
            model: self.config.settings.model,
            mean,
            covariance,
        }))
    }

    /// The one-step map (Phi, Q) of the filter, for tests and analysis.
    pub fn step_map(&self) -> (Matrix3<f64>, Matrix3<f64>) {
        (self.phi_dt, self.q_dt)
    }
}

/// A scalar measurement update in Joseph form, skipped when the innovation
/// variance vanishes (the measured direction is already known exactly).
fn scalar_update(x: &mut Vector3<f64>, p: &mut Matrix3<f64>, h: RowVector3<f64>, z: f64, r: f64) {
    let ph = *p * h.transpose();
    let s = (h * ph)[0] + r;
    if s <= f64::MIN_POSITIVE || !s.is_finite() {
        return;
    }
    let k = ph / s;
    let innovation = z - (h * *x)[0];
    *x += k * innovation;
    let i_kh = Matrix3::identity() - k * h;
    *p = symmetrize(i_kh * *p * i_kh.transpose() + k * r * k.transpose());
}

fn symmetrize(p: Matrix3<f64>) -> Matrix3<f64> {
    (p + p.transpose()) * 0.5
}

/// The observation noise variances of one sample for a signal of magnitude
/// `signal` (angle off the nose, rad, or its rate, rad/s) under `config`.
pub(crate) fn observation_variance(config: &EstimatorConfig, signal: f64, dt: f64) -> f64 {
    let floor = config.settings.noise_floor;
    config.noise.map_or(0.0, |n| n.sample_variance(signal * signal + floor * floor, dt))
}

/// Checks that an observation is usable (finite values, non-negative variances).
///
/// # Errors
/// [`crate::Error::NonFinite`] or [`crate::Error::InvalidParameter`] naming the bad value.
pub fn check_observation(obs: &Observation) -> Result<()> {
    crate::error::finite("observation angle", obs.angle)?;
    non_negative("observation angle variance", obs.angle_variance)?;
    if let Some((rate, var)) = obs.rate {
        crate::error::finite("observation rate", rate)?;
        non_negative("observation rate variance", var)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn closed_form_transition_matches_expm() {
        for model in [
            TargetModel::ConstantAcceleration { jerk_density: 1.0 },
            TargetModel::Singer { acceleration_std: 1.0, time_constant: 0.7 },
        ] {
            for s in [0.0, 0.01, 0.5, 3.0] {
                let general = lti::transition_matrix(&model.a(), s).unwrap();
                assert_relative_eq!(model.transition(s), general, epsilon = 1e-13, max_relative = 1e-12);
            }
        }
    }

    #[test]
    fn prediction_is_none_before_first_observation() {
        let est = Estimator::new(EstimatorConfig::default(), 0.01).unwrap();
        assert!(est.predict(0.0, 0.0, true).unwrap().is_none());
    }

    #[test]
    fn bad_settings_are_errors() {
        let bad = EstimatorSettings { observation_delay: -0.1, ..Default::default() };
        assert!(matches!(
            EstimatorConfig::new(bad),
            Err(crate::Error::InvalidParameter { what: "observation_delay", .. })
        ));
        let bad = EstimatorSettings { observation_noise_db: Some(f64::NAN), ..Default::default() };
        assert!(matches!(EstimatorConfig::new(bad), Err(crate::Error::NonFinite { .. })));
        let bad = EstimatorSettings {
            model: TargetModel::Singer { acceleration_std: 1.0, time_constant: 0.0 },
            ..Default::default()
        };
        assert!(EstimatorConfig::new(bad).is_err());
        let ok = EstimatorConfig::new(EstimatorSettings { observation_delay: 0.015, ..Default::default() }).unwrap();
        assert!(matches!(Estimator::new(ok, 0.01), Err(crate::Error::NotMultipleOfStep { .. })));
    }
}
