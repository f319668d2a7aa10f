//! The matrix exponential by Padé approximation with scaling and squaring.
//!
//! This is the algorithm of Higham, "The scaling and squaring method for the
//! matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26 (2005): pick
//! the lowest Padé degree m in {3, 5, 7, 9, 13} whose backward-error bound
//! theta_m covers ||A||_1, otherwise scale A by 2^-s so that degree 13 does,
//! then square s times.

use nalgebra::{DMatrix, SMatrix};

use crate::check::{finite_dmatrix, finite_matrix, finite_value};
use crate::{Error, Result};

/// Backward-error thresholds theta_m of Higham (2005), Table 2.3, for double precision.
const THETA: [(usize, f64); 5] = [
    (3, 1.495_585_217_958_292e-2),
    (5, 2.539_398_330_063_23e-1),
    (7, 9.504_178_996_162_932e-1),
    (9, 2.097_847_961_257_068e0),
    (13, 5.371_920_351_148_152e0),
];

/// Coefficients of the [m/m] Padé approximant numerators for m = 3, 5, 7, 9.
const B3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
const B5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
const B7: [f64; 8] = [17_297_280.0, 8_648_640.0, 1_995_840.0, 277_200.0, 25_200.0, 1512.0, 56.0, 1.0];
const B9: [f64; 10] = [
    17_643_225_600.0,
    8_821_612_800.0,
    2_075_673_600.0,
    302_702_400.0,
    30_270_240.0,
    2_162_160.0,
    110_880.0,
    3960.0,
    90.0,
    1.0,
];
const B13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// The largest number of squarings allowed. 2^1100 exceeds any f64 norm, so a
/// larger count means the norm itself was not finite.
const MAX_SQUARINGS: i32 = 1100;

fn one_norm(a: &DMatrix<f64>) -> f64 {
    a.column_iter().map(|c| c.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// exp(M) for a square dynamic matrix.
///
/// # Errors
/// - [`Error::DimensionMismatch`] if `m` is not square;
/// - [`Error::NonFiniteEntry`] if `m` has a NaN or infinite entry;
/// - [`Error::ExponentialOverflow`] if the result is not representable;
/// - [`Error::Singular`] if the Padé denominator is singular (does not happen
///   for finite input within the thresholds, but is reported rather than assumed).
///
/// # Example
/// ```
/// use nalgebra::DMatrix;
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
/// let e = lti::expm_dynamic(&a).unwrap();
/// assert_eq!(e, DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]));
/// ```
pub fn expm_dynamic(m: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    if m.nrows() != m.ncols() {
        return Err(Error::DimensionMismatch {
            what: "expm: columns of a square matrix",
            expected: m.nrows(),
            found: m.ncols(),
        });
    }
    finite_dmatrix("expm argument", m)?;
    let n = m.nrows();
    let identity = DMatrix::<f64>::identity(n, n);
    let norm = one_norm(m);
    if norm == 0.0 {
        return Ok(identity);
    }
    for &(degree, theta) in &THETA[..4] {
        if norm <= theta {
            return pade_low(m, degree, &identity);
        }
    }
    let theta13 = THETA[4].1;
    let squarings = if norm <= theta13 { 0 } else { (norm / theta13).log2().ceil() as i32 };
    if squarings > MAX_SQUARINGS {
        return Err(Error::ExponentialOverflow { norm });
    }
    let scaled = m * 2f64.powi(-squarings);
    let mut result = pade13(&scaled, &identity)?;
    for _ in 0..squarings {
        result = &result * &result;
    }
    if result.iter().all(|v| v.is_finite()) { Ok(result) } else { Err(Error::ExponentialOverflow { norm }) }
}

/// Solves (V - U) R = (V + U) for the Padé approximant R.
fn pade_quotient(u: &DMatrix<f64>, v: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let numerator = v + u;
    let denominator = v - u;
    denominator.lu().solve(&numerator).ok_or(Error::Singular { what: "Padé denominator of expm" })
}

fn pade_low(a: &DMatrix<f64>, degree: usize, identity: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let b: &[f64] = match degree {
        3 => &B3,
        5 => &B5,
        7 => &B7,
        _ => &B9,
    };
    let a2 = a * a;
    // Even powers I, A^2, A^4, ... up to A^(degree - 1).
    let mut powers = vec![identity.clone(), a2.clone()];
    while powers.len() < degree.div_ceil(2) {
        let next = powers.last().map(|p| p * &a2).unwrap_or_else(|| identity.clone());
        powers.push(next);
    }
    let mut u_inner = DMatrix::<f64>::zeros(a.nrows(), a.ncols());
    let mut v = DMatrix::<f64>::zeros(a.nrows(), a.ncols());
    for (k, p) in powers.iter().enumerate() {
        v += p * b[2 * k];
        u_inner += p * b[2 * k + 1];
    }
    let u = a * u_inner;
    pade_quotient(&u, &v)
}

fn pade13(a: &DMatrix<f64>, identity: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let b = &B13;
    let a2 = a * a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let u_high = &a6 * (&a6 * b[13] + &a4 * b[11] + &a2 * b[9]);
    let u = a * (u_high + &a6 * b[7] + &a4 * b[5] + &a2 * b[3] + identity * b[1]);
    let v_high = &a6 * (&a6 * b[12] + &a4 * b[10] + &a2 * b[8]);
    let v = v_high + &a6 * b[6] + &a4 * b[4] + &a2 * b[2] + identity * b[0];
    pade_quotient(&u, &v)
}

/// exp(A) for a fixed-size square matrix.
///
/// # Errors
/// As [`expm_dynamic`] (a fixed-size square matrix never gives
/// [`Error::DimensionMismatch`]): [`Error::NonFiniteEntry`] for a NaN or
/// infinite entry, [`Error::ExponentialOverflow`] when exp(A) is not representable.
pub fn expm<const N: usize>(a: &SMatrix<f64, N, N>) -> Result<SMatrix<f64, N, N>> {
    finite_matrix("expm argument", a)?;
    let dynamic = DMatrix::from_column_slice(N, N, a.as_slice());
    let e = expm_dynamic(&dynamic)?;
    Ok(SMatrix::<f64, N, N>::from_column_slice(e.as_slice()))
}

/// The state transition matrix Phi(t) = exp(A t) (Eq. 2.4), for any real `t`,
/// zero and negative included.
///
/// # Errors
/// [`Error::NonFiniteValue`] for a non-finite `t`; [`Error::NonFiniteEntry`]
/// for a non-finite entry of A, or of A t when the product overflows;
/// [`Error::ExponentialOverflow`] when exp(A t) is not representable.
///
/// # Example
/// ```
/// use nalgebra::Matrix2;
/// let a = Matrix2::new(0.0, 1.0, 0.0, -1.0);
/// let phi = lti::transition_matrix(&a, 0.0).unwrap();
/// assert_eq!(phi, Matrix2::identity());
/// ```
pub fn transition_matrix<const N: usize>(a: &SMatrix<f64, N, N>, t: f64) -> Result<SMatrix<f64, N, N>> {
    finite_value("t", t)?;
    finite_matrix("A", a)?;
    if t == 0.0 {
        return Ok(SMatrix::identity());
    }
    expm(&(a * t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Matrix2;

    #[test]
    fn moler_van_loan_example() {
        // A = U diag(-17, -1) U^-1, U = [3 1; 4 2] (Moler and Van Loan, "Nineteen dubious ways").
        let u = Matrix2::new(3.0, 1.0, 4.0, 2.0);
        let u_inv = u.try_inverse().unwrap();
        let a = u * Matrix2::new(-17.0, 0.0, 0.0, -1.0) * u_inv;
        let expected = u * Matrix2::new((-17f64).exp(), 0.0, 0.0, (-1f64).exp()) * u_inv;
        let got = expm(&a).unwrap();
        assert_relative_eq!(got, expected, epsilon = 1e-15, max_relative = 1e-12);
    }

    #[test]
    fn every_pade_degree_matches_nalgebra() {
        // Norms that select each branch: degree 3, 5, 7, 9, 13 and scaled.
        let base = DMatrix::from_row_slice(3, 3, &[0.1, -0.3, 0.2, 0.4, -0.2, 0.1, -0.1, 0.3, 0.05]);
        for scale in [0.01, 0.2, 1.0, 2.0, 4.0, 40.0] {
            let m = &base * scale;
            let ours = expm_dynamic(&m).unwrap();
            let theirs = m.exp();
            assert_relative_eq!(ours, theirs, epsilon = 1e-13, max_relative = 1e-11);
        }
    }

    #[test]
    fn nan_and_overflow_are_errors() {
        let a = Matrix2::new(f64::NAN, 0.0, 0.0, 0.0);
        assert!(matches!(expm(&a), Err(Error::NonFiniteEntry { row: 0, col: 0, .. })));
        let big = Matrix2::new(1e300, 0.0, 0.0, 0.0);
        assert!(matches!(expm(&big), Err(Error::ExponentialOverflow { .. })));
        assert!(matches!(
            transition_matrix(&Matrix2::<f64>::zeros(), f64::INFINITY),
            Err(Error::NonFiniteValue { .. })
        ));
    }
}
