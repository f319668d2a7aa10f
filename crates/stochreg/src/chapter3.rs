//! The worked example of Chapter III: x1' = x2 + w1, x2' = -2 x1 - 3 x2 + u + w2,
//! x(0) = (1, 1), r = 0.1, U = V = 1, t in [0, 3], rho0 = 3.

use nalgebra::{DMatrix, Matrix1, Matrix2, Vector2};

use crate::{
    ControlSchedule, McConfig, Metric, Noise, Propagator, Regulator, RegulatorSpec, Result, RiccatiMethod, Scheme,
    Tally, Target, simulate, solve_riccati,
};

/// The thesis's step, 0.1 s.
pub const THESIS_STEP: f64 = 0.1;
/// The thesis's sample count per K.
pub const THESIS_SAMPLES: u64 = 100;
/// The thesis's radius r = 0.1.
pub const RADIUS: f64 = 0.1;
/// The thesis's rho0 = 3.
pub const RHO0: f64 = 3.0;
/// The six K of our grid (the thesis does not list its six): half-decades
/// 60 x 10^(j/2), j = -4..=1, anchored at the thesis's K* = 60.
pub const K_GRID: [f64; 6] = [0.6, 1.897_366_596_101_028, 6.0, 18.973_665_961_010_276, 60.0, 189.736_659_610_102_77];

/// The example with step `dt` and the noise of Eq. 3.3 (W = I).
///
/// # Errors
/// [`crate::Error::Lti`] from the grid: [`lti::Error::StepNotPositive`] for a
/// zero, negative or non-finite `dt`, [`lti::Error::StepDoesNotDivide`] if
/// `dt` does not divide 3 s; [`crate::Error::InvalidCount`] for more than
/// [`crate::MAX_GRID_STEPS`] steps (a `dt` below 3e-7 s).
pub fn regulator(dt: f64) -> Result<Regulator<2, 1>> {
    regulator_with_noise(dt, Noise::Eq33)
}

/// The example with another noise intensity.
///
/// # Errors
/// As [`regulator`] for `dt`; for `noise`, as [`Regulator::new`]:
/// [`crate::Error::InvalidParameter`] for a negative or non-finite scale,
/// [`crate::Error::Lti`] for a diffusion with a non-finite entry or that is not
/// symmetric positive semi-definite.
pub fn regulator_with_noise(dt: f64, noise: Noise<2>) -> Result<Regulator<2, 1>> {
    Regulator::new(RegulatorSpec {
        a: Matrix2::new(0.0, 1.0, -2.0, -3.0),
        b: Vector2::new(0.0, 1.0),
        a_tilde_inv: DMatrix::identity(2, 2),
        control_weight: Matrix1::new(1.0),
        noise,
        x0: Vector2::new(1.0, 1.0),
        t0: 0.0,
        tf: 3.0,
        dt,
    })
}

/// The worked example's target: sqrt(x1^2 + x2^2) / 0.1 <= 3.
///
/// # Errors
/// Never: r = 0.1 and rho0 = 3 pass [`Target::new`]'s checks; the `Result` is its.
pub fn target() -> Result<Target> {
    Target::new(RADIUS, RHO0, Metric::Distance)
}

/// The closed loop of u_K with the thesis's Riccati integration on the regulator's grid.
///
/// # Errors
/// As [`propagator_with`] with [`RiccatiMethod::Thesis`].
pub fn propagator(reg: &Regulator<2, 1>, k: f64, scheme: Scheme) -> Result<Propagator<2>> {
    propagator_with(reg, k, RiccatiMethod::Thesis, scheme)
}

/// The closed loop of u_K with a chosen Riccati integration.
///
/// # Errors
/// From [`solve_riccati`]: [`crate::Error::WeightNotPositive`] for a K that is
/// not positive and finite, [`crate::Error::InvalidParameter`] for a K whose
/// reciprocal overflows, [`crate::Error::RiccatiEscape`] when R(t) escapes,
/// [`crate::Error::NotConverged`] or [`crate::Error::InvalidParameter`] for the
/// converged method; from [`Propagator::new`]: [`crate::Error::Lti`] when a
/// step's discretization fails (under [`Scheme::Exact`]) and
/// [`crate::Error::NonFiniteStepMap`] for a step map that is not finite.
pub fn propagator_with(reg: &Regulator<2, 1>, k: f64, riccati: RiccatiMethod, scheme: Scheme) -> Result<Propagator<2>> {
    let sol = solve_riccati(reg, k, riccati)?;
    Propagator::new(reg, &ControlSchedule::riccati(reg, &sol), scheme)
}

/// The benchmark workload of `cargo xtask bench`: the Chapter III closed loop at
/// K = 60 (thesis scheme, 0.1 s, 30 steps) for `samples` samples on the current
/// rayon pool. Returns the tally (hits, sample-steps).
///
/// # Errors
/// [`crate::Error::InvalidCount`] for zero samples (the fixed K = 60 law itself cannot fail).
pub fn benchmark_run(samples: u64, seed: u64) -> Result<Tally> {
    let reg = regulator(THESIS_STEP)?;
    let law = propagator(&reg, 60.0, Scheme::Rk4NoiseHeld(crate::GainReading::Held))?;
    simulate(&[law], &McConfig::new(samples, seed, target()?)?)
}

/// The continuous-time probability of entering the target set at K: exact
/// scheme on the 0.1 s grid refined `substeps` times, converged Riccati gains,
/// Brownian-bridge correction between grid points, `samples` samples from
/// `seed`, with its 95% normal interval. This is the Monte Carlo estimate a
/// Kolmogorov-equation solver should agree with.
///
/// # Errors
/// [`crate::Error::WeightNotPositive`] for a K that is not positive and finite
/// ([`crate::Error::InvalidParameter`] for one whose reciprocal overflows);
/// [`crate::Error::InvalidCount`] for zero substeps, a substep count that
/// overflows, a refined grid of more than [`crate::MAX_GRID_STEPS`] steps, or zero
/// samples; [`crate::Error::Lti`] for a failed discretization; and the errors of
/// [`solve_riccati`] with [`RiccatiMethod::CONVERGED`]
/// ([`crate::Error::RiccatiEscape`], [`crate::Error::NotConverged`]).
pub fn continuous_probability(k: f64, substeps: usize, samples: u64, seed: u64) -> Result<crate::Interval> {
    let fine = regulator(THESIS_STEP)?.refined(substeps)?;
    let law = propagator_with(&fine, k, RiccatiMethod::CONVERGED, Scheme::Exact)?;
    let tally = simulate(&[law], &McConfig::new(samples, seed, target()?)?.with_bridge(true))?;
    let lt = &tally.loops[0];
    crate::mean_interval(lt.bridge_sum, lt.bridge_sumsq, tally.samples, 0.95)
}
