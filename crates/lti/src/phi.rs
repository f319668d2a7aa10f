//! The functions phi_1(z) = (e^z - 1)/z and phi_2(z) = (e^z - 1 - z)/z^2,
//! evaluated without cancellation near z = 0.
//!
//! They carry the closed forms of the pitch model through the limit B -> 0:
//! (1 - e^{-a t})/a = t phi_1(-a t) and (e^{-a t} - 1 + a t)/a^2 = t^2 phi_2(-a t).

/// Below this |z| the Taylor series is used; 17 terms reach round-off there.
const SERIES_LIMIT: f64 = 0.5;

/// phi_1(z) = (e^z - 1)/z, with phi_1(0) = 1. Accurate to a few ulps for all finite z.
///
/// # Example
/// ```
/// assert_eq!(lti::phi1(0.0), 1.0);
/// assert!((lti::phi1(1e-12) - (1.0 + 0.5e-12)).abs() < 1e-16);
/// ```
pub fn phi1(z: f64) -> f64 {
    if z == 0.0 {
        1.0
    } else if z == f64::NEG_INFINITY {
        0.0
    } else {
        // expm1 is accurate to 1 ulp everywhere, so its quotient by z is too.
        z.exp_m1() / z
    }
}

/// phi_2(z) = (e^z - 1 - z)/z^2, with phi_2(0) = 1/2. Accurate to a few ulps for all finite z.
///
/// # Example
/// ```
/// assert_eq!(lti::phi2(0.0), 0.5);
/// assert!((lti::phi2(-1.0) - (-1f64).exp()).abs() < 1e-15);
/// ```
pub fn phi2(z: f64) -> f64 {
    if z.abs() < SERIES_LIMIT {
        // Near zero e^z - 1 - z cancels to z^2/2: use the series instead.
        series_phi2(z)
    } else if z == f64::NEG_INFINITY {
        0.0
    } else {
        (z.exp_m1() - z) / (z * z)
    }
}

/// Taylor series of phi_2: 1/2! + z/3! + z^2/4! + ..., by Horner.
fn series_phi2(z: f64) -> f64 {
    // Terms up to z^17 / 19!; |z| < 0.5 makes the next term below 1e-22.
    let mut sum = 0.0;
    for k in (0..18).rev() {
        // Coefficient of z^k is 1/(k + 2)!.
        sum = sum * z + INV_FACTORIAL[k + 2];
    }
    sum
}

/// 1/n! for n = 0..=19, each by repeated division (1/1)/2/.../n, at compile time
/// (the series sits in the intercept solver's inner loop).
const INV_FACTORIAL: [f64; 20] = {
    let mut table = [1.0; 20];
    let mut n = 1;
    while n < 20 {
        table[n] = table[n - 1] / n as f64;
        n += 1;
    }
    table
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn against_direct_forms_away_from_zero() {
        for z in [-30.0, -3.0, -0.6, 0.6, 2.0, 10.0] {
            let f: f64 = z;
            assert!((phi1(f) - (f.exp() - 1.0) / f).abs() < 1e-14 * phi1(f).abs());
            assert!((phi2(f) - (f.exp() - 1.0 - f) / (f * f)).abs() < 1e-13 * phi2(f).abs());
        }
    }

    #[test]
    fn series_and_direct_forms_agree_at_the_switch() {
        // At |z| = 0.5 the direct form loses at most a factor 4 to cancellation.
        for z in [SERIES_LIMIT, -SERIES_LIMIT] {
            let direct = (z.exp_m1() - z) / (z * z);
            assert!((series_phi2(z) - direct).abs() < 4e-16, "z = {z}");
        }
    }

    #[test]
    fn small_arguments() {
        // phi2(z) ~ 1/2 + z/6 + z^2/24.
        let z = 1e-9;
        assert!((phi2(z) - (0.5 + z / 6.0)).abs() < 1e-17);
        assert!((phi1(-z) - (1.0 - z / 2.0)).abs() < 1e-17);
    }
}
