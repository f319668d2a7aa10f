//! The error type of the `f8` crate.

/// Everything that can go wrong in `f8`: bad parameters caught at
/// construction, commands outside the chapter's input limits, and numerical
/// failures of the crates below.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An error of the `lti` crate (integration, exponentials, grids).
    #[error(transparent)]
    Lti(#[from] lti::Error),
    /// An error of the `mintime` crate (switching-time optimization).
    #[error(transparent)]
    Mintime(#[from] mintime::Error),
    /// An error of the `stochreg` crate (Riccati class, Monte Carlo).
    #[error(transparent)]
    Stochreg(#[from] stochreg::Error),
    /// The switching-time optimizer could not bring the attacker to the
    /// target point: the best residual it reached is reported.
    #[error("target (x = {target_x} ft, vx = {target_vx} ft/s) not reached at t = {final_time} s: residual {residual}")]
    Unreachable {
        /// Target x position (ft).
        target_x: f64,
        /// Target x velocity (ft/s).
        target_vx: f64,
        /// The final time tried (s).
        final_time: f64,
        /// Norm of the best terminal residual (ft and ft/s combined).
        residual: f64,
    },
    /// A commanded input is NaN or infinite.
    #[error("input {input} = {value} is not finite")]
    NonFiniteInput {
        /// Which input (`"u1 roll rate"` or `"u2 angle-of-attack rate"`).
        input: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A state component is NaN or infinite.
    #[error("state component {component} = {value} is not finite")]
    NonFiniteState {
        /// Index of the component (0-based: 0 is x1, the yaw rate).
        component: usize,
        /// The offending value.
        value: f64,
    },
    /// An input limit that is not a positive finite number.
    #[error("limit on {input} = {value} must be positive and finite")]
    LimitNotPositive {
        /// Which input the limit bounds.
        input: &'static str,
        /// The offending limit.
        value: f64,
    },
    /// A command outside its limit under [`crate::LimitPolicy::Reject`].
    #[error("input {input} = {value} exceeds its limit {limit} in magnitude")]
    InputOutOfLimits {
        /// Which input.
        input: &'static str,
        /// The commanded value (rad/s).
        value: f64,
        /// The limit it exceeds (rad/s).
        limit: f64,
    },
    /// A text naming a reading of Eq. 4.1 that this crate does not know.
    #[error("unknown {what} reading {found:?}; expected one of {expected}")]
    UnknownReading {
        /// Which reading (for example `"airspeed"`).
        what: &'static str,
        /// The text given.
        found: String,
        /// The accepted spellings, comma separated.
        expected: &'static str,
    },
    /// A trim parameter (airspeed, altitude) outside its admissible range.
    #[error("trim {what} = {value} is invalid: {reason}")]
    InvalidTrim {
        /// Which parameter.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// A duration, horizon or step that is negative, zero where it may not be, or not finite.
    #[error("{what} = {value} must be {requirement}")]
    InvalidTime {
        /// Which time quantity.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A covariance of [`crate::stochastic::covariances`] stopped being finite
    /// (an unstable step map overflows it).
    #[error("covariance P_{step}[{row}, {col}] = {value} is not finite")]
    CovarianceNotFinite {
        /// The grid point (P_0 = 0 is at step 0).
        step: usize,
        /// Row of the first non-finite entry.
        row: usize,
        /// Its column.
        col: usize,
        /// Its value.
        value: f64,
    },
    /// A configuration count (samples, grid points) that is zero or too large.
    #[error("{what} = {value} must be {requirement}")]
    InvalidCount {
        /// Which count.
        what: &'static str,
        /// The offending value.
        value: usize,
        /// What it must satisfy.
        requirement: &'static str,
    },
}

/// `Result` with this crate's [`Error`] as the default error.
pub type Result<T, E = Error> = std::result::Result<T, E>;
