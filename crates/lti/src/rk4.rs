//! Fixed-step classical fourth-order Runge-Kutta for any x' = f(t, x).

use std::ops::ControlFlow;

use nalgebra::SVector;

use crate::check::{finite_matrix, finite_value};
use crate::{Error, Result};

/// A validated uniform time grid t_k = t0 + k dt, k = 0..=steps.
///
/// # Example
/// ```
/// let grid = lti::TimeGrid::new(0.0, 3.0, 0.1)?;
/// assert_eq!(grid.steps(), 30);
/// assert!((grid.time(30) - 3.0).abs() < 1e-15);
/// assert!(lti::TimeGrid::new(0.0, 1.0, 0.3).is_err());
/// # Ok::<(), lti::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeGrid {
    t0: f64,
    dt: f64,
    steps: usize,
}

/// Largest number of steps a grid may hold; more is certainly a unit mistake.
const MAX_STEPS: f64 = 1e12;

impl TimeGrid {
    /// The grid from `t0` to `tf` with step `dt`, which must divide `tf - t0`
    /// into a whole number of steps to a relative tolerance of 1e-9.
    ///
    /// # Errors
    /// [`Error::NonFiniteValue`] for a NaN or infinite `t0` or `tf`;
    /// [`Error::StepNotPositive`] for a zero, negative or non-finite `dt`;
    /// [`Error::InvalidHorizon`] for tf < t0, a span tf - t0 that overflows, or
    /// more than 1e12 steps; [`Error::StepDoesNotDivide`] when `dt` does not
    /// divide the span (a step longer than the span included).
    pub fn new(t0: f64, tf: f64, dt: f64) -> Result<Self> {
        finite_value("t0", t0)?;
        finite_value("tf", tf)?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::StepNotPositive { dt });
        }
        let span = tf - t0;
        if span.is_nan() || span < 0.0 || !span.is_finite() {
            return Err(Error::InvalidHorizon { t0, tf });
        }
        let ratio = span / dt;
        let steps = ratio.round();
        if steps > MAX_STEPS {
            return Err(Error::InvalidHorizon { t0, tf });
        }
        if (ratio - steps).abs() > 1e-9 * steps.max(1.0) {
            return Err(Error::StepDoesNotDivide { span, dt, ratio });
        }
        Ok(Self { t0, dt, steps: steps as usize })
    }

    /// The grid of `steps` steps of size `dt` from `t0`.
    ///
    /// # Errors
    /// [`Error::NonFiniteValue`] for a non-finite `t0`, [`Error::StepNotPositive`]
    /// for a zero, negative or non-finite `dt`, [`Error::InvalidHorizon`] if
    /// the end time overflows or `steps` exceeds 1e12.
    pub fn from_steps(t0: f64, dt: f64, steps: usize) -> Result<Self> {
        finite_value("t0", t0)?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::StepNotPositive { dt });
        }
        let tf = t0 + dt * steps as f64;
        if !tf.is_finite() || steps as f64 > MAX_STEPS {
            return Err(Error::InvalidHorizon { t0, tf });
        }
        Ok(Self { t0, dt, steps })
    }

    /// Start time.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// End time t0 + steps dt.
    pub fn tf(&self) -> f64 {
        self.time(self.steps)
    }

    /// The step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of steps.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// t_k = t0 + k dt (computed from k, never accumulated, so no drift).
    pub fn time(&self, k: usize) -> f64 {
        self.t0 + self.dt * k as f64
    }
}

/// One classical RK4 step of size `dt` from (t, x).
#[inline]
pub fn rk4_step<const N: usize, F>(f: &mut F, t: f64, x: &SVector<f64, N>, dt: f64) -> SVector<f64, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let half = 0.5 * dt;
    let k1 = f(t, x);
    let k2 = f(t + half, &(x + k1 * half));
    let k3 = f(t + half, &(x + k2 * half));
    let k4 = f(t + dt, &(x + k3 * dt));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0)
}

/// Integrates x' = f(t, x) over `grid` from `x0`, calling `visit(k, t_k, x_k)`
/// at every grid point (k = 0 first) without storing the trajectory. `visit`
/// may stop early by returning [`ControlFlow::Break`]. Returns the last state
/// reached.
///
/// # Errors
/// [`Error::NonFiniteEntry`] for a non-finite `x0`; [`Error::Diverged`] with
/// the step, time and component the moment a state becomes non-finite.
///
/// # Example
/// ```
/// use std::ops::ControlFlow;
/// use nalgebra::Vector1;
/// // x' = x from 1: x(1) = e, to RK4's accuracy at dt = 0.01.
/// let grid = lti::TimeGrid::new(0.0, 1.0, 0.01)?;
/// let end = lti::integrate(&grid, &Vector1::new(1.0), |_, x| *x, |_, _, _| ControlFlow::Continue(()))?;
/// assert!((end[0] - 1f64.exp()).abs() < 1e-9);
/// # Ok::<(), lti::Error>(())
/// ```
pub fn integrate<const N: usize, F, V>(
    grid: &TimeGrid,
    x0: &SVector<f64, N>,
    mut f: F,
    mut visit: V,
) -> Result<SVector<f64, N>>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    V: FnMut(usize, f64, &SVector<f64, N>) -> ControlFlow<()>,
{
    finite_matrix("x0", x0)?;
    let mut x = *x0;
    if visit(0, grid.t0(), &x).is_break() {
        return Ok(x);
    }
    for k in 0..grid.steps() {
        let t = grid.time(k);
        x = rk4_step(&mut f, t, &x, grid.dt());
        let time = grid.time(k + 1);
        if let Some((component, value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::Diverged { step: k + 1, time, component, value: *value });
        }
        if visit(k + 1, time, &x).is_break() {
            break;
        }
    }
    Ok(x)
}

/// Integrates over `grid` and returns every grid state, `grid.steps() + 1` of them.
///
/// # Errors
/// As [`integrate`].
pub fn trajectory<const N: usize, F>(grid: &TimeGrid, x0: &SVector<f64, N>, f: F) -> Result<Vec<SVector<f64, N>>>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let mut out = Vec::with_capacity(grid.steps() + 1);
    integrate(grid, x0, f, |_, _, x| {
        out.push(*x);
        ControlFlow::Continue(())
    })?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn grid_rejects_bad_steps() {
        assert!(matches!(TimeGrid::new(0.0, 1.0, 0.0), Err(Error::StepNotPositive { .. })));
        assert!(matches!(TimeGrid::new(0.0, 1.0, -0.1), Err(Error::StepNotPositive { .. })));
        assert!(matches!(TimeGrid::new(0.0, 1.0, f64::NAN), Err(Error::StepNotPositive { .. })));
        assert!(matches!(TimeGrid::new(0.0, 1.0, 0.3), Err(Error::StepDoesNotDivide { .. })));
        assert!(matches!(TimeGrid::new(1.0, 0.0, 0.1), Err(Error::InvalidHorizon { .. })));
        assert!(matches!(TimeGrid::new(0.0, 1e300, 1e-300), Err(Error::InvalidHorizon { .. })));
        assert!(matches!(TimeGrid::new(0.0, f64::INFINITY, 0.1), Err(Error::NonFiniteValue { .. })));
        // A step larger than the horizon does not divide it.
        assert!(matches!(TimeGrid::new(0.0, 1.0, 5.0), Err(Error::StepDoesNotDivide { .. })));
        assert_eq!(TimeGrid::new(0.0, 3.0, 0.1).unwrap().steps(), 30);
    }

    #[test]
    fn fourth_order_convergence_against_exponential() {
        // Damped oscillator; the exact answer is exp(A t) x0.
        let a = Matrix2::new(0.0, 1.0, -2.0, -3.0);
        let x0 = Vector2::new(1.0, 1.0);
        let exact = crate::transition_matrix(&a, 3.0).unwrap() * x0;
        let mut errors = Vec::new();
        for dt in [0.1, 0.05, 0.025, 0.0125] {
            let grid = TimeGrid::new(0.0, 3.0, dt).unwrap();
            let end = integrate(&grid, &x0, |_, x| a * x, |_, _, _| ControlFlow::Continue(())).unwrap();
            errors.push((end - exact).norm());
        }
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((13.0..19.0).contains(&ratio), "halving dt cut the error by {ratio}, expected about 16");
        }
    }

    #[test]
    fn divergence_is_reported_with_its_step() {
        let grid = TimeGrid::new(0.0, 10.0, 0.5).unwrap();
        let err = integrate(
            &grid,
            &nalgebra::Vector1::new(1.0),
            |_, x| x * x.abs() * 1e3,
            |_, _, _| ControlFlow::Continue(()),
        );
        match err {
            Err(Error::Diverged { step, time, .. }) => {
                assert!(step >= 1);
                assert!((time - 0.5 * step as f64).abs() < 1e-12);
            }
            other => panic!("expected divergence, got {other:?}"),
        }
    }

    #[test]
    fn visitor_can_stop_early() {
        let grid = TimeGrid::new(0.0, 1.0, 0.1).unwrap();
        let mut seen = 0;
        integrate(
            &grid,
            &nalgebra::Vector1::new(0.0),
            |_, _| nalgebra::Vector1::new(1.0),
            |k, _, _| {
                seen = k;
                if k == 4 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
            },
        )
        .unwrap();
        assert_eq!(seen, 4);
        assert_eq!(
            trajectory(&grid, &nalgebra::Vector1::new(0.0), |_, _| nalgebra::Vector1::new(1.0)).unwrap().len(),
            11
        );
    }
}
