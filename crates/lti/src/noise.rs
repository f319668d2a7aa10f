//! Exact discretization of white-noise input by Van Loan's method.

use nalgebra::{DMatrix, SMatrix};

use crate::check::{finite_matrix, finite_value, symmetric_psd};
use crate::expm::expm_dynamic;
use crate::{Error, Result};

/// The exact one-step statistics of x' = A x + w with white noise of diffusion Q:
/// x(t + dt) = Phi x(t) + e, where e is Gaussian with zero mean and covariance
/// `covariance` = integral_0^dt exp(A s) Q exp(A^T s) ds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseDiscrete<const N: usize> {
    /// The step dt.
    pub dt: f64,
    /// exp(A dt).
    pub phi: SMatrix<f64, N, N>,
    /// Covariance of the state increment over one step (symmetric PSD).
    pub covariance: SMatrix<f64, N, N>,
}

impl<const N: usize> NoiseDiscrete<N> {
    /// A lower-triangular factor L with L L^T = covariance, for drawing
    /// increments as L z with z standard normal. Works for singular
    /// (semi-definite) covariances: a zero pivot gives a zero column.
    pub fn factor(&self) -> SMatrix<f64, N, N> {
        psd_cholesky(&self.covariance)
    }
}

/// Van Loan's method (Van Loan 1978, "Computing integrals involving the
/// matrix exponential", Theorem 1): with M = [[-A, Q], [0, A^T]] dt,
/// exp(M) = [[F11, F12], [0, F22]], Phi = F22^T and the covariance is
/// Phi F12.
///
/// # Errors
/// [`Error::NonFiniteValue`] for a non-finite `dt`; [`Error::NonFiniteEntry`]
/// for a non-finite entry of A or Q (or of A dt, Q dt after overflow);
/// [`Error::NotSymmetric`] or [`Error::NotPositiveSemidefinite`] for a Q that
/// is not a valid diffusion; [`Error::StepNotPositive`] for a negative `dt`;
/// and [`Error::ExponentialOverflow`] (or [`Error::Singular`]) from
/// [`crate::expm_dynamic`].
///
/// # Example
/// ```
/// use nalgebra::Matrix1;
/// // Scalar Brownian motion: the increment variance over dt is q dt.
/// let d = lti::discretize_noise(&Matrix1::new(0.0), &Matrix1::new(2.0), 0.5)?;
/// assert!((d.covariance[0] - 1.0).abs() < 1e-15);
/// # Ok::<(), lti::Error>(())
/// ```
pub fn discretize_noise<const N: usize>(
    a: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
    dt: f64,
) -> Result<NoiseDiscrete<N>> {
    finite_value("dt", dt)?;
    finite_matrix("A", a)?;
    symmetric_psd("diffusion Q", q)?;
    if dt < 0.0 {
        return Err(Error::StepNotPositive { dt });
    }
    let mut m = DMatrix::<f64>::zeros(2 * N, 2 * N);
    m.view_mut((0, 0), (N, N)).copy_from(&(-a * dt));
    m.view_mut((0, N), (N, N)).copy_from(&(q * dt));
    m.view_mut((N, N), (N, N)).copy_from(&(a.transpose() * dt));
    let e = expm_dynamic(&m)?;
    let f12 = SMatrix::<f64, N, N>::from_fn(|r, c| e[(r, N + c)]);
    let phi = SMatrix::<f64, N, N>::from_fn(|r, c| e[(N + c, N + r)]);
    let cov = phi * f12;
    let covariance = (cov + cov.transpose()) * 0.5;
    Ok(NoiseDiscrete { dt, phi, covariance })
}

/// Cholesky factor of a symmetric positive semi-definite matrix that
/// tolerates zero (or round-off negative) pivots by zeroing their column.
pub(crate) fn psd_cholesky<const N: usize>(s: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    let mut l = SMatrix::<f64, N, N>::zeros();
    let scale = s.amax().max(f64::MIN_POSITIVE);
    for j in 0..N {
        let mut d = s[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if d <= 1e-15 * scale {
            continue;
        }
        let pivot = d.sqrt();
        l[(j, j)] = pivot;
        for i in (j + 1)..N {
            let mut v = s[(i, j)];
            for k in 0..j {
                v -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = v / pivot;
        }
    }
    l
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Matrix2;

    #[test]
    fn double_integrator_noise_closed_form() {
        // x1' = x2, x2' = w with intensity q: covariance q [dt^3/3, dt^2/2; dt^2/2, dt].
        let a = Matrix2::new(0.0, 1.0, 0.0, 0.0);
        let q = Matrix2::new(0.0, 0.0, 0.0, 3.0);
        let dt = 0.7;
        let d = discretize_noise(&a, &q, dt).unwrap();
        let expected = Matrix2::new(dt.powi(3) / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt) * 3.0;
        assert_relative_eq!(d.covariance, expected, max_relative = 1e-13);
        let l = d.factor();
        assert_relative_eq!(l * l.transpose(), expected, max_relative = 1e-12);
    }

    #[test]
    fn scalar_ou_closed_form() {
        // x' = -a x + w: variance q (1 - e^{-2 a dt}) / (2 a).
        let (a, q, dt) = (1.3, 0.8, 0.25);
        let d = discretize_noise(&nalgebra::Matrix1::new(-a), &nalgebra::Matrix1::new(q), dt).unwrap();
        assert_relative_eq!(d.covariance[0], q * (1.0 - (-2.0 * a * dt).exp()) / (2.0 * a), max_relative = 1e-14);
        assert_relative_eq!(d.phi[0], (-a * dt).exp(), max_relative = 1e-15);
    }

    #[test]
    fn singular_covariance_factor() {
        let s = Matrix2::new(0.0, 0.0, 0.0, 4.0);
        let l = psd_cholesky(&s);
        assert_eq!(l, Matrix2::new(0.0, 0.0, 0.0, 2.0));
    }
}
