//! The error type of the `mintime` crate.

/// Everything that can go wrong in `mintime`: bad parameters caught at
/// construction, unreachable targets, and numerical failures caught while
/// solving. Every variant carries the values that caused it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An error from the `lti` crate below (a non-finite matrix, a bad step).
    #[error(transparent)]
    Lti(#[from] lti::Error),
    /// A scalar argument (a state component, a time, a target value) is NaN or infinite.
    #[error("{what} = {value} is not finite")]
    NonFiniteValue {
        /// Which argument.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A parameter outside its admissible range.
    #[error("parameter {what} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Parameter name.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// What the parameter must satisfy.
        reason: &'static str,
    },
    /// The control bounds are not ordered: the lower bound must be strictly below the upper.
    #[error("control bounds are not ordered: lower {lower} must be < upper {upper}")]
    BoundsNotOrdered {
        /// The lower bound (Tmin).
        lower: f64,
        /// The upper bound (Tmax).
        upper: f64,
    },
    /// No bang-bang control with at most one switch reaches the target point
    /// within the time cap (for example a rate beyond the terminal rate Tmax/B).
    #[error("target {target:?} is unreachable from {start:?} within {time_cap} s")]
    Unreachable {
        /// The initial state.
        start: [f64; 2],
        /// The target state.
        target: [f64; 2],
        /// The longest arc duration that was searched.
        time_cap: f64,
    },
    /// The moving target cannot be intercepted within the search horizon.
    #[error(
        "no intercept within the horizon [{start}, {end}] s; smallest distance bound at the scanned times {closest_distance}"
    )]
    NoIntercept {
        /// Start of the search (t0).
        start: f64,
        /// End of the search horizon.
        end: f64,
        /// The smallest lower bound on the distance from the target to the
        /// attacker's reachable set at the scanned final times (between them the
        /// distance is only known to stay positive). For the thesis iteration:
        /// the square root of the smallest P on its grid.
        closest_distance: f64,
    },
    /// The target function returned a non-finite state.
    #[error("target state at t = {time} has component {component} = {value}, not finite")]
    TargetNotFinite {
        /// The time at which the target was evaluated.
        time: f64,
        /// The offending component.
        component: usize,
        /// Its value.
        value: f64,
    },
    /// The target was evaluated outside the time span it is defined on.
    #[error("target is defined on [{start}, {end}] s but was needed at t = {time}")]
    OutsideTargetDomain {
        /// The requested time.
        time: f64,
        /// Start of the target's domain.
        start: f64,
        /// End of the target's domain.
        end: f64,
    },
    /// Sample times of a tabulated target are not strictly increasing.
    #[error("sample times must be strictly increasing: t[{index}] = {time} follows {previous}")]
    SamplesNotIncreasing {
        /// Index of the offending sample.
        index: usize,
        /// Its time.
        time: f64,
        /// The time before it.
        previous: f64,
    },
    /// Two arrays that must have the same length do not.
    #[error("{what}: expected length {expected}, found {found}")]
    LengthMismatch {
        /// What was being sized.
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// An iterative method reached its configured iteration limit without converging.
    #[error("{method} did not converge within {limit} iterations (last residual {residual})")]
    IterationLimit {
        /// Which method.
        method: &'static str,
        /// The configured limit.
        limit: usize,
        /// The last residual seen (method-specific units).
        residual: f64,
    },
    /// The certified scan used up its evaluation budget before reaching the horizon.
    #[error("scan budget of {limit} evaluations exhausted; no intercept before t = {certified_until}")]
    ScanBudget {
        /// The configured budget.
        limit: usize,
        /// Time up to which the absence of an intercept was certified.
        certified_until: f64,
    },
    /// The intercept time is bracketed, but the one-switch control found there
    /// misses the target by more than the bracket allows: its switch time cannot
    /// be resolved in f64 (for instance torque bounds of very different magnitude,
    /// where a switch one ulp later changes the final rate by more than the target).
    #[error(
        "intercept at t = {final_time} bracketed, but its one-switch control misses by {miss} (allowed {tolerance})"
    )]
    UnresolvedIntercept {
        /// The bracketed intercept time.
        final_time: f64,
        /// |x(tf) - y(tf)| of the best one-switch control found.
        miss: f64,
        /// The miss the bracket allows.
        tolerance: f64,
    },
    /// A control level of a switching schedule lies outside the input's bounds.
    #[error("input {input}: level {level} lies outside [{lower}, {upper}]")]
    LevelOutOfBounds {
        /// Which input channel.
        input: usize,
        /// The offending level.
        level: f64,
        /// The channel's lower bound.
        lower: f64,
        /// The channel's upper bound.
        upper: f64,
    },
    /// Switch times of a schedule are not ordered within [t0, tf].
    #[error("input {input}: switch {index} at t = {time} is outside [{earliest}, {latest}] or out of order")]
    ScheduleNotOrdered {
        /// Which input channel.
        input: usize,
        /// Index of the switch within the channel.
        index: usize,
        /// Its time.
        time: f64,
        /// The earliest admissible time (t0 or the previous switch).
        earliest: f64,
        /// The latest admissible time (the final time).
        latest: f64,
    },
    /// The starting schedule of the switching-time optimizer does not meet the target.
    #[error("starting schedule misses the target by {residual} (tolerance {tolerance})")]
    Infeasible {
        /// The norm of the terminal residual after the feasibility solve.
        residual: f64,
        /// The tolerance it had to meet.
        tolerance: f64,
    },
}

/// `Result` with this crate's [`Error`] as the default error.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Returns `value` if it is finite, else [`Error::NonFiniteValue`] naming `what`.
pub(crate) fn finite(what: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(Error::NonFiniteValue { what, value }) }
}
