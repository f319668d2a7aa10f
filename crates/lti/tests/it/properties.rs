//! Property tests of the transition matrix and the input integral.

use approx::relative_eq;
use lti::{StateSpace, transition_matrix};
use nalgebra::{Matrix3, Vector1, Vector3};
use proptest::prelude::*;

fn matrix3() -> impl Strategy<Value = Matrix3<f64>> {
    proptest::array::uniform9(-2.0f64..2.0).prop_map(|v| Matrix3::from_row_slice(&v))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn semigroup_property(a in matrix3(), s in -1.5f64..1.5, t in -1.5f64..1.5) {
        let lhs = transition_matrix(&a, s + t).unwrap();
        let rhs = transition_matrix(&a, s).unwrap() * transition_matrix(&a, t).unwrap();
        let scale = lhs.amax().max(1.0);
        prop_assert!((lhs - rhs).amax() <= 1e-12 * scale, "difference {}", (lhs - rhs).amax());
    }

    #[test]
    fn identity_at_zero(a in matrix3()) {
        prop_assert_eq!(transition_matrix(&a, 0.0).unwrap(), Matrix3::identity());
    }

    #[test]
    fn inverse_is_negative_time(a in matrix3(), t in -2.0f64..2.0) {
        let product = transition_matrix(&a, t).unwrap() * transition_matrix(&a, -t).unwrap();
        prop_assert!((product - Matrix3::identity()).amax() <= 1e-11 * transition_matrix(&a, t.abs()).unwrap().amax().max(1.0));
    }

    #[test]
    fn input_integral_matches_quadrature(a in matrix3(), b in proptest::array::uniform3(-1.0f64..1.0), dt in 0.01f64..1.0) {
        // Gamma = integral_0^dt exp(A s) ds B by composite Simpson (400 panels: error ~ (dt/400)^4).
        let b = Vector3::from(b);
        let plant = StateSpace::new(a, b).unwrap();
        let gamma = plant.discretize(dt).unwrap().gamma;
        let n = 400;
        let h = dt / n as f64;
        let f = |s: f64| transition_matrix(&a, s).unwrap() * b;
        let mut sum = f(0.0) + f(dt);
        for k in 1..n {
            sum += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        let quadrature = sum * (h / 3.0);
        prop_assert!(relative_eq!(gamma, quadrature, epsilon = 1e-11, max_relative = 1e-9), "{gamma} vs {quadrature}");
    }

    #[test]
    fn response_is_linear_in_state_and_input(a in matrix3(), x in proptest::array::uniform3(-5.0f64..5.0), u in -3.0f64..3.0, t in 0.0f64..2.0) {
        let plant = StateSpace::new(a, Vector3::new(0.0, 0.0, 1.0)).unwrap();
        let x = Vector3::from(x);
        let whole = plant.response(&x, &Vector1::new(u), t).unwrap();
        let free = plant.response(&x, &Vector1::new(0.0), t).unwrap();
        let forced = plant.response(&Vector3::zeros(), &Vector1::new(u), t).unwrap();
        prop_assert!((whole - free - forced).amax() <= 1e-12 * whole.amax().max(1.0));
    }
}
