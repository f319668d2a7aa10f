//! The thesis's pitch model theta(s)/T(s) = 1/(s (J s + B)) (Eq. 2.1) in closed form.

use nalgebra::{Matrix2, Vector2};

use crate::check::finite_value;
use crate::phi::{phi1, phi2};
use crate::{Error, Result, StateSpace};

/// Second-order pitch dynamics J theta'' + B theta' = T (Eq. 2.1), with
/// x1 = theta, x2 = theta' (Eq. 2.5). J > 0, B >= 0; B = 0 (the double
/// integrator of Figure 4) is handled exactly, with no division by B.
///
/// # Example
/// ```
/// use nalgebra::Vector2;
/// let pitch = lti::PitchModel::new(1.0, 0.0)?;
/// // Double integrator from rest under unit torque for 2 s: theta = 2, rate = 2.
/// let x = pitch.response(&Vector2::zeros(), 1.0, 2.0)?;
/// assert_eq!(x, Vector2::new(2.0, 2.0));
/// # Ok::<(), lti::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchModel {
    inertia: f64,
    damping: f64,
}

impl PitchModel {
    /// A pitch model with rotational inertia `inertia` (J) and damping `damping` (B).
    ///
    /// # Errors
    /// [`Error::NonFiniteValue`] for a NaN or infinite J or B;
    /// [`Error::InvalidParameter`] for J <= 0, for B < 0, and for a J so small
    /// that 1/J or B/J overflows (a subnormal J: the state-space form would
    /// not be finite).
    pub fn new(inertia: f64, damping: f64) -> Result<Self> {
        finite_value("inertia J", inertia)?;
        finite_value("damping B", damping)?;
        if inertia <= 0.0 {
            return Err(Error::InvalidParameter { what: "inertia J", value: inertia, reason: "must be positive" });
        }
        if damping < 0.0 {
            return Err(Error::InvalidParameter { what: "damping B", value: damping, reason: "must be non-negative" });
        }
        if !((1.0 / inertia).is_finite() && (damping / inertia).is_finite()) {
            return Err(Error::InvalidParameter {
                what: "inertia J",
                value: inertia,
                reason: "too small: 1/J or B/J overflows",
            });
        }
        Ok(Self { inertia, damping })
    }

    /// J.
    pub fn inertia(&self) -> f64 {
        self.inertia
    }

    /// B.
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// The decay rate a = B / J of the pitch rate.
    pub fn decay_rate(&self) -> f64 {
        self.damping / self.inertia
    }

    /// The state-space form of Eq. 2.5: A = [0 1; 0 -B/J], B = [0; 1/J].
    pub fn state_space(&self) -> StateSpace<2, 1> {
        Self::state_space_of(self.decay_rate(), 1.0 / self.inertia)
    }

    fn state_space_of(a: f64, gain: f64) -> StateSpace<2, 1> {
        // `new` rejected every J and B for which a = B/J or 1/J is not finite.
        StateSpace::from_finite(Matrix2::new(0.0, 1.0, 0.0, -a), nalgebra::Vector2::new(0.0, gain))
    }

    /// The state transition matrix of Eq. 2.6,
    /// Phi(t) = [1, (J/B)(1 - e^{-B t/J}); 0, e^{-B t/J}],
    /// written as [1, t phi_1(-a t); 0, e^{-a t}] so that B = 0 gives [1, t; 0, 1].
    /// Valid for any real t.
    ///
    /// # Errors
    /// [`Error::NonFiniteValue`] for a non-finite `t`; [`Error::ExponentialOverflow`]
    /// when e^{-a t} overflows (a large negative `t` with damping).
    pub fn transition(&self, t: f64) -> Result<Matrix2<f64>> {
        finite_value("t", t)?;
        let phi = self.transition_unchecked(t);
        if phi.iter().all(|v| v.is_finite()) {
            Ok(phi)
        } else {
            Err(Error::ExponentialOverflow { norm: (self.decay_rate() * t).abs() })
        }
    }

    /// [`PitchModel::transition`] without validation, for hot loops.
    #[inline]
    pub fn transition_unchecked(&self, t: f64) -> Matrix2<f64> {
        let z = -self.decay_rate() * t;
        Matrix2::new(1.0, t * phi1(z), 0.0, z.exp())
    }

    /// The state at `t0 + t` from `x0` at `t0` under the constant torque `torque` (Eq. 2.8):
    ///
    /// x1 = x1(t0) + (J/B)(1 - e^{-a t}) x2(t0) + (J/B^2)(e^{-a t} - 1) u + t u / B,
    /// x2 = e^{-a t} x2(t0) + (1/B)(1 - e^{-a t}) u,
    ///
    /// evaluated as x1 = x1(t0) + t phi_1(-a t) x2(t0) + (u/J) t^2 phi_2(-a t) and
    /// x2 = e^{-a t} x2(t0) + (u/J) t phi_1(-a t).
    ///
    /// The thesis prints the third term of x1 as (J/B^2) e^{-a t} u, without the
    /// "- 1": that misprint would give x1(t0) != x1(t0) + J u / B^2 at t = t0.
    /// The form here is the integral of Eq. 2.7 and is tested against the
    /// general augmented-matrix method.
    ///
    /// # Errors
    /// [`Error::NonFiniteValue`] for a non-finite state, torque or time;
    /// [`Error::ExponentialOverflow`] when the result is not representable.
    pub fn response(&self, x0: &Vector2<f64>, torque: f64, t: f64) -> Result<Vector2<f64>> {
        finite_value("x0[0]", x0[0])?;
        finite_value("x0[1]", x0[1])?;
        finite_value("torque", torque)?;
        finite_value("t", t)?;
        let x = self.response_unchecked(x0, torque, t);
        if x.iter().all(|v| v.is_finite()) {
            Ok(x)
        } else {
            Err(Error::ExponentialOverflow { norm: (self.decay_rate() * t).abs() })
        }
    }

    /// [`PitchModel::response`] without validation, for hot loops whose
    /// inputs are already known to be finite. Non-finite inputs give
    /// non-finite outputs rather than an error.
    #[inline]
    pub fn response_unchecked(&self, x0: &Vector2<f64>, torque: f64, t: f64) -> Vector2<f64> {
        let z = -self.decay_rate() * t;
        let accel = torque / self.inertia;
        let p1 = t * phi1(z);
        Vector2::new(x0[0] + p1 * x0[1] + accel * t * t * phi2(z), z.exp() * x0[1] + accel * p1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn closed_form_transition_matches_general_method() {
        for (j, b) in [(1.0, 1.0), (2.0, 0.3), (1.0, 0.0), (0.5, 1e-9)] {
            let p = PitchModel::new(j, b).unwrap();
            for t in [-1.5, 0.0, 0.1, 2.0, 7.0] {
                let general = p.state_space().transition(t).unwrap();
                assert_relative_eq!(p.transition(t).unwrap(), general, epsilon = 1e-14, max_relative = 1e-12);
            }
        }
    }

    #[test]
    fn closed_form_response_matches_general_method() {
        let x0 = Vector2::new(0.3, -1.2);
        for (j, b) in [(1.0, 1.0), (3.0, 0.7), (1.0, 0.0), (1.0, 1e-12)] {
            let p = PitchModel::new(j, b).unwrap();
            for (u, t) in [(1.0, 0.5), (-1.0, 3.0), (0.25, 10.0), (1.0, -2.0)] {
                let general = p.state_space().response(&x0, &nalgebra::Vector1::new(u), t).unwrap();
                let closed = p.response(&x0, u, t).unwrap();
                assert_relative_eq!(closed, general, epsilon = 1e-13, max_relative = 1e-12);
            }
        }
    }

    #[test]
    fn eq_2_6_printed_form_for_positive_damping() {
        let (j, b, t) = (2.0, 0.5, 1.7);
        let p = PitchModel::new(j, b).unwrap();
        let e = (-b / j * t).exp();
        let printed = Matrix2::new(1.0, -j / b * e + j / b, 0.0, e);
        assert_relative_eq!(p.transition(t).unwrap(), printed, max_relative = 1e-14);
    }

    #[test]
    fn continuous_as_damping_vanishes() {
        let x0 = Vector2::new(2.0, -1.0);
        let exact = PitchModel::new(1.0, 0.0).unwrap().response(&x0, 1.0, 3.0).unwrap();
        // Double integrator: x1 = 2 - 3 + 4.5, x2 = -1 + 3.
        assert_eq!(exact, Vector2::new(3.5, 2.0));
        for b in [1e-6, 1e-10, 1e-14, 1e-300] {
            let near = PitchModel::new(1.0, b).unwrap().response(&x0, 1.0, 3.0).unwrap();
            assert_relative_eq!(near, exact, max_relative = 1e-5_f64.max(10.0 * b));
        }
    }

    #[test]
    fn bad_parameters_are_errors() {
        assert!(matches!(PitchModel::new(0.0, 1.0), Err(Error::InvalidParameter { what: "inertia J", .. })));
        assert!(matches!(PitchModel::new(1.0, -0.1), Err(Error::InvalidParameter { what: "damping B", .. })));
        assert!(matches!(PitchModel::new(f64::NAN, 1.0), Err(Error::NonFiniteValue { .. })));
        // A subnormal J used to pass, and `state_space` then panicked on its infinite 1/J.
        assert!(matches!(
            PitchModel::new(f64::MIN_POSITIVE / 4.0, 1.0),
            Err(Error::InvalidParameter { what: "inertia J", .. })
        ));
        assert!(matches!(PitchModel::new(1e-300, 1e300), Err(Error::InvalidParameter { what: "inertia J", .. })));
        let smallest = PitchModel::new(f64::MIN_POSITIVE, 0.0).unwrap().state_space();
        assert!(smallest.a().iter().chain(smallest.b().iter()).all(|v| v.is_finite()));
        let p = PitchModel::new(1.0, 1.0).unwrap();
        assert!(p.response(&Vector2::new(f64::INFINITY, 0.0), 1.0, 1.0).is_err());
    }
}
