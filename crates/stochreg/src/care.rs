//! The continuous algebraic Riccati equation A^T X + X A - X G X + Q = 0, solved
//! independently of Eq. 3.7 (matrix sign function, then Newton-Kleinman), with `faer`.
//!
//! It is the oracle for the long-horizon limit of the Riccati differential equation.

use faer::Mat;
use faer::linalg::solvers::DenseSolveCore;
use faer::prelude::*;
use nalgebra::DMatrix;

use crate::{Error, Result};

/// Iteration limits and tolerances of [`solve_care`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CareConfig {
    /// Largest number of sign-function iterations.
    pub max_sign_iterations: usize,
    /// Largest number of Newton-Kleinman refinement steps.
    pub max_newton_iterations: usize,
    /// Relative tolerance on the change between iterates.
    pub tolerance: f64,
}

impl Default for CareConfig {
    fn default() -> Self {
        Self { max_sign_iterations: 100, max_newton_iterations: 50, tolerance: 1e-13 }
    }
}

fn to_nalgebra(m: &Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |r, c| m[(r, c)])
}

fn norm1(m: &Mat<f64>) -> f64 {
    (0..m.ncols()).map(|c| (0..m.nrows()).map(|r| m[(r, c)].abs()).sum::<f64>()).fold(0.0, f64::max)
}

fn check_square(what: &'static str, m: &DMatrix<f64>, n: usize) -> Result<()> {
    if m.nrows() != n || m.ncols() != n {
        return Err(Error::DimensionMismatch {
            what,
            expected: n,
            found: if m.nrows() != n { m.nrows() } else { m.ncols() },
        });
    }
    lti::finite_dmatrix(what, m)?;
    Ok(())
}

/// Solves the Lyapunov equation F^T X + X F = -C by its Kronecker form (small n).
///
/// # Errors
/// [`Error::DimensionMismatch`] if F is not square or C is not of F's size;
/// [`Error::Lti`] ([`lti::Error::NonFiniteEntry`]) for a NaN or infinite entry;
/// [`Error::Singular`] if F and -F share an eigenvalue (or the solution
/// overflows).
pub fn solve_lyapunov(f: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = f.nrows();
    check_square("Lyapunov F", f, n)?;
    check_square("Lyapunov C", c, n)?;
    // vec(F^T X + X F) = (I kron F^T + F^T kron I) vec X, column-major vec.
    let big = Mat::from_fn(n * n, n * n, |row, col| {
        let (i, j) = (row % n, row / n);
        let (p, q) = (col % n, col / n);
        let mut v = 0.0;
        if q == j {
            v += f[(p, i)];
        }
        if p == i {
            v += f[(q, j)];
        }
        v
    });
    let rhs = Mat::from_fn(n * n, 1, |row, _| -c[(row % n, row / n)]);
    let lu = big.partial_piv_lu();
    let x = lu.solve(&rhs);
    if (0..n * n).any(|i| !x[(i, 0)].is_finite()) {
        return Err(Error::Singular { what: "Lyapunov Kronecker system" });
    }
    let x = DMatrix::from_fn(n, n, |r, c| x[(r + c * n, 0)]);
    // Symmetrize by halves: (x + x^T) / 2 overflows for entries near f64::MAX.
    let x = &x * 0.5 + x.transpose() * 0.5;
    if x.iter().any(|v| !v.is_finite()) {
        return Err(Error::Singular { what: "Lyapunov Kronecker system" });
    }
    Ok(x)
}

/// Spectral abscissa (largest real part of an eigenvalue).
fn spectral_abscissa(m: &DMatrix<f64>) -> f64 {
    m.complex_eigenvalues().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
}

/// Newton-Kleinman iteration from a stabilizing X0: solve
/// (A - G X_k)^T X_{k+1} + X_{k+1} (A - G X_k) = -(Q + X_k G X_k).
///
/// # Errors
/// [`Error::DimensionMismatch`] if A is not square or G, Q or X0 is not of its
/// size; [`Error::Lti`] for a non-finite entry; [`Error::NotStable`] if
/// A - G X0 is not stable; [`Error::Singular`] from [`solve_lyapunov`];
/// [`Error::NotConverged`] when the iteration limit is reached.
pub fn newton_kleinman(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x0: &DMatrix<f64>,
    config: &CareConfig,
) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    for (what, m) in [("A", a), ("G", g), ("Q", q), ("X0", x0)] {
        check_square(what, m, n)?;
    }
    let abscissa = spectral_abscissa(&(a - g * x0));
    if abscissa >= 0.0 {
        return Err(Error::NotStable { what: "A - G X0", max_real_part: abscissa });
    }
    let mut x = x0.clone();
    let mut change = f64::INFINITY;
    for _ in 0..config.max_newton_iterations {
        let f = a - g * &x;
        let next = solve_lyapunov(&f, &(q + &x * g * &x))?;
        change = (&next - &x).amax() / next.amax().max(1.0);
        x = next;
        if change <= config.tolerance {
            return Ok(x);
        }
    }
    Err(Error::NotConverged {
        method: "Newton-Kleinman",
        iterations: config.max_newton_iterations,
        change,
        tolerance: config.tolerance,
    })
}

/// The stabilizing solution of A^T X + X A - X G X + Q = 0 (G = B R^-1 B^T).
///
/// The matrix sign function of the Hamiltonian H = [[A, -G], [-Q, -A^T]]
/// (Newton iteration with determinant scaling) gives the stable invariant
/// subspace, from which X is a least-squares solve (Gardiner and Laub 1986);
/// Newton-Kleinman steps then polish it to full accuracy.
///
/// # Errors
/// [`Error::DimensionMismatch`] if A is not square or G or Q is not of its
/// size; [`Error::Lti`] for a non-finite entry; [`Error::Singular`] when the
/// Hamiltonian has eigenvalues on the imaginary axis (no stabilizing
/// solution); [`Error::NotConverged`] at the sign-function or Newton limits;
/// [`Error::NotStable`] if the sign-function estimate does not stabilize.
///
/// # Example
/// ```
/// use nalgebra::DMatrix;
/// // CAREX 1: A = [0 1; 0 0], G = diag(0, 1), Q = diag(1, 2): X = [2 1; 1 2].
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
/// let g = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
/// let q = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]);
/// let x = stochreg::solve_care(&a, &g, &q, &Default::default())?;
/// assert!((x - DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0])).amax() < 1e-12);
/// # Ok::<(), stochreg::Error>(())
/// ```
pub fn solve_care(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, config: &CareConfig) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    for (what, m) in [("A", a), ("G", g), ("Q", q)] {
        check_square(what, m, n)?;
    }
    let mut z = Mat::from_fn(2 * n, 2 * n, |r, c| match (r < n, c < n) {
        (true, true) => a[(r, c)],
        (true, false) => -g[(r, c - n)],
        (false, true) => -q[(r - n, c)],
        (false, false) => -a[(c - n, r - n)],
    });
    let mut converged = false;
    let mut change = f64::INFINITY;
    for _ in 0..config.max_sign_iterations {
        let lu = z.partial_piv_lu();
        let inv = lu.inverse();
        let det: f64 = z.determinant();
        if !det.is_finite() || det == 0.0 || (0..2 * n).any(|i| !inv[(i, i)].is_finite()) {
            return Err(Error::Singular { what: "Hamiltonian sign iteration" });
        }
        // Determinant scaling c = |det Z|^(-1/(2n)) speeds the early iterations.
        let c = det.abs().powf(-1.0 / (2 * n) as f64);
        let next = (&z * c + &inv * (1.0 / c)) * 0.5;
        change = norm1(&(&next - &z)) / norm1(&next);
        z = next;
        if change <= 1e-10 {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(Error::NotConverged {
            method: "matrix sign function",
            iterations: config.max_sign_iterations,
            change,
            tolerance: 1e-10,
        });
    }
    // [W12; W22 + I] X = -[W11 + I; W21].
    let lhs = Mat::from_fn(2 * n, n, |r, c| z[(r, c + n)] + if r >= n && r - n == c { 1.0 } else { 0.0 });
    let rhs = Mat::from_fn(2 * n, n, |r, c| -(z[(r, c)] + if r == c { 1.0 } else { 0.0 }));
    let x = lhs.qr().solve_lstsq(&rhs);
    let x = to_nalgebra(&x);
    let x = (&x + x.transpose()) * 0.5;
    newton_kleinman(a, g, q, &x, config)
}

/// [`solve_care`] for fixed-size matrices, as the regulator of Eq. 3.7 has them:
/// A, G = B V^-1 B^T / K, Q = the state weight of Eq. 3.8.
///
/// # Errors
/// [`Error::WeightNotPositive`] for a K that is not positive and finite,
/// [`Error::InvalidParameter`] for a K whose reciprocal overflows, then
/// as [`solve_care`] ([`Error::Singular`], [`Error::NotConverged`],
/// [`Error::NotStable`], and [`Error::Lti`] if G = S / K overflows for a tiny K;
/// a validated regulator has no dimension errors).
pub fn regulator_care<const N: usize, const M: usize>(
    reg: &crate::Regulator<N, M>,
    k: f64,
) -> Result<nalgebra::SMatrix<f64, N, N>> {
    let k = crate::riccati::check_k(k)?;
    let s = reg.b() * reg.v_inv() * reg.b().transpose() / k;
    let dynamic = |m: &nalgebra::SMatrix<f64, N, N>| DMatrix::from_fn(N, N, |r, c| m[(r, c)]);
    let x = solve_care(&dynamic(reg.a()), &dynamic(&s), &dynamic(reg.state_weight()), &CareConfig::default())?;
    Ok(nalgebra::SMatrix::<f64, N, N>::from_fn(|r, c| x[(r, c)]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(r: usize, c: usize, v: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(r, c, v)
    }

    fn residual(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
        (a.transpose() * x + x * a - x * g * x + q).amax()
    }

    #[test]
    fn carex_1() {
        let (a, g, q) =
            (m(2, 2, &[0.0, 1.0, 0.0, 0.0]), m(2, 2, &[0.0, 0.0, 0.0, 1.0]), m(2, 2, &[1.0, 0.0, 0.0, 2.0]));
        let x = solve_care(&a, &g, &q, &CareConfig::default()).unwrap();
        assert!((x - m(2, 2, &[2.0, 1.0, 1.0, 2.0])).amax() < 1e-12);
    }

    #[test]
    fn carex_2_stabilizable_not_controllable() {
        let a = m(2, 2, &[4.0, 3.0, -4.5, -3.5]);
        let g = m(2, 2, &[1.0, -1.0, -1.0, 1.0]);
        let q = m(2, 2, &[9.0, 6.0, 6.0, 4.0]);
        let x = solve_care(&a, &g, &q, &CareConfig::default()).unwrap();
        let expected = &q * (1.0 + 2f64.sqrt());
        assert!((&x - expected).amax() < 1e-10, "{x}");
        assert!(residual(&a, &g, &q, &x) < 1e-10);
    }

    #[test]
    fn matlab_care_example() {
        let a = m(2, 2, &[-3.0, 2.0, 1.0, 1.0]);
        let b = m(2, 1, &[0.0, 1.0]);
        let c = m(1, 2, &[1.0, -1.0]);
        let g = &b * b.transpose() / 3.0;
        let q = c.transpose() * &c;
        let x = solve_care(&a, &g, &q, &CareConfig::default()).unwrap();
        let expected = m(2, 2, &[0.5895, 1.8216, 1.8216, 8.8188]);
        assert!((&x - expected).amax() < 6e-5, "{x}");
        let gain = b.transpose() * &x / 3.0;
        assert!((gain[0] - 0.6072).abs() < 6e-5 && (gain[1] - 2.9396).abs() < 6e-5);
        let mut eig: Vec<f64> = (&a - &b * &gain).complex_eigenvalues().iter().map(|z| z.re).collect();
        eig.sort_by(f64::total_cmp);
        assert!((eig[0] + 3.5026).abs() < 1e-4 && (eig[1] + 1.4370).abs() < 1e-4);
    }

    #[test]
    fn lyapunov_scalar_and_unstable_start_rejected() {
        let x = solve_lyapunov(&m(1, 1, &[-2.0]), &m(1, 1, &[4.0])).unwrap();
        assert!((x[(0, 0)] - 1.0).abs() < 1e-15);
        let a = m(1, 1, &[1.0]);
        let err = newton_kleinman(&a, &m(1, 1, &[1.0]), &m(1, 1, &[1.0]), &m(1, 1, &[0.0]), &CareConfig::default());
        assert!(matches!(err, Err(Error::NotStable { .. })));
    }

    #[test]
    fn imaginary_axis_hamiltonian_is_an_error() {
        // A = 0, G = 0, Q = 0: H = 0 is singular, no stabilizing solution.
        let z = m(1, 1, &[0.0]);
        assert!(solve_care(&z, &z, &z, &CareConfig::default()).is_err());
    }
}
