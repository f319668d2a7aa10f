//! Validation helpers shared by the constructors of this crate.

use nalgebra::{DMatrix, SMatrix};

use crate::{Error, Result};

/// Returns an error naming the first non-finite entry of `m`.
///
/// # Errors
/// [`Error::NonFiniteEntry`] with the position and value of the first
/// non-finite entry, in column-major order.
pub fn finite_matrix<const R: usize, const C: usize>(what: &'static str, m: &SMatrix<f64, R, C>) -> Result<()> {
    for col in 0..C {
        for row in 0..R {
            let value = m[(row, col)];
            if !value.is_finite() {
                return Err(Error::NonFiniteEntry { what, row, col, value });
            }
        }
    }
    Ok(())
}

/// Returns an error naming the first non-finite entry of a dynamic matrix.
///
/// # Errors
/// [`Error::NonFiniteEntry`] as [`finite_matrix`].
pub fn finite_dmatrix(what: &'static str, m: &DMatrix<f64>) -> Result<()> {
    for col in 0..m.ncols() {
        for row in 0..m.nrows() {
            let value = m[(row, col)];
            if !value.is_finite() {
                return Err(Error::NonFiniteEntry { what, row, col, value });
            }
        }
    }
    Ok(())
}

/// Returns an error if `value` is NaN or infinite.
///
/// # Errors
/// [`Error::NonFiniteValue`] naming `what`.
pub fn finite_value(what: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(Error::NonFiniteValue { what, value }) }
}

/// Checks that a square matrix is symmetric to a relative tolerance of
/// `1e-12` of its largest entry, and that it is positive semi-definite to the
/// same tolerance.
///
/// # Errors
/// [`Error::NonFiniteEntry`], [`Error::NotSymmetric`] or
/// [`Error::NotPositiveSemidefinite`].
pub fn symmetric_psd<const N: usize>(what: &'static str, m: &SMatrix<f64, N, N>) -> Result<()> {
    finite_matrix(what, m)?;
    let scale = m.amax();
    let tol = 1e-12 * scale;
    for row in 0..N {
        for col in (row + 1)..N {
            let (upper, lower) = (m[(row, col)], m[(col, row)]);
            if (upper - lower).abs() > tol {
                return Err(Error::NotSymmetric { what, row, col, upper, lower });
            }
        }
    }
    if N == 0 || scale == 0.0 {
        return Ok(());
    }
    let dynamic = DMatrix::from_fn(N, N, |r, c| 0.5 * (m[(r, c)] + m[(c, r)]));
    let min_eigenvalue = dynamic.symmetric_eigenvalues().min();
    if min_eigenvalue < -1e-10 * scale {
        return Err(Error::NotPositiveSemidefinite { what, min_eigenvalue });
    }
    Ok(())
}
