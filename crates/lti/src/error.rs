//! The error type of the `lti` crate.

/// Everything that can go wrong in `lti`: bad parameters caught at
/// construction and numerical failures caught while computing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A matrix entry is NaN or infinite.
    #[error("{what}[{row}, {col}] = {value} is not finite")]
    NonFiniteEntry {
        /// Which matrix (for example `"A"` or `"noise intensity"`).
        what: &'static str,
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// A scalar argument (a time, a parameter) is NaN or infinite.
    #[error("{what} = {value} is not finite")]
    NonFiniteValue {
        /// Which argument.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An integration step that is zero, negative or not finite.
    #[error("step dt = {dt} must be positive and finite")]
    StepNotPositive {
        /// The offending step.
        dt: f64,
    },
    /// The step does not divide the horizon into a whole number of steps.
    #[error("step dt = {dt} does not divide the horizon {span} (ratio {ratio})")]
    StepDoesNotDivide {
        /// Length of the horizon, `tf - t0`.
        span: f64,
        /// The step.
        dt: f64,
        /// `span / dt`, which should have been a whole number.
        ratio: f64,
    },
    /// The horizon is negative or has too many steps to count.
    #[error("horizon from t0 = {t0} to tf = {tf} is not a valid forward span")]
    InvalidHorizon {
        /// Start time.
        t0: f64,
        /// End time.
        tf: f64,
    },
    /// A physical parameter outside its admissible range.
    #[error("parameter {what} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Parameter name.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// What the parameter must satisfy.
        reason: &'static str,
    },
    /// A matrix that must be symmetric is not.
    #[error("{what} is not symmetric: [{row}, {col}] = {upper} but [{col}, {row}] = {lower}")]
    NotSymmetric {
        /// Which matrix.
        what: &'static str,
        /// Row of the first mismatching pair.
        row: usize,
        /// Column of the first mismatching pair.
        col: usize,
        /// The entry above the diagonal.
        upper: f64,
        /// The mirrored entry below the diagonal.
        lower: f64,
    },
    /// A matrix that must be positive semi-definite has a negative eigenvalue.
    #[error("{what} is not positive semi-definite: smallest eigenvalue {min_eigenvalue}")]
    NotPositiveSemidefinite {
        /// Which matrix.
        what: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// Dimensions that must agree do not.
    #[error("{what}: expected dimension {expected}, found {found}")]
    DimensionMismatch {
        /// What was being sized.
        what: &'static str,
        /// The dimension required.
        expected: usize,
        /// The dimension given.
        found: usize,
    },
    /// exp(A t) overflows: the norm of `A t` is too large to represent the result.
    #[error("exp(A t) overflows: ||A t||_1 = {norm}")]
    ExponentialOverflow {
        /// The 1-norm of the scaled matrix `A t`.
        norm: f64,
    },
    /// A result overflowed to infinity although every input was finite.
    #[error("{what} overflowed: the result is not representable in f64")]
    Overflow {
        /// What was being computed.
        what: &'static str,
    },
    /// A linear solve inside an algorithm met a singular matrix.
    #[error("singular matrix in {what}")]
    Singular {
        /// Where it happened.
        what: &'static str,
    },
    /// An integration produced a non-finite state: the solution diverged.
    #[error("state became non-finite at step {step} (t = {time}): component {component} = {value}")]
    Diverged {
        /// Index of the step whose result was not finite (1-based: step 1 ends at t0 + dt).
        step: usize,
        /// Time at the end of that step.
        time: f64,
        /// The first non-finite component.
        component: usize,
        /// Its value.
        value: f64,
    },
}

/// `Result` with this crate's [`Error`] as the default error.
pub type Result<T, E = Error> = std::result::Result<T, E>;
