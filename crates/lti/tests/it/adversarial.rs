//! Adversarial input: every public entry point returns `Ok` with finite
//! results or a typed `Err`; nothing panics.

use std::ops::ControlFlow;

use lti::{PitchModel, StateSpace, TimeGrid, discretize_noise, transition_matrix};
use nalgebra::{Matrix2, Vector1, Vector2};
use proptest::prelude::*;

/// Values that break naive numerics.
fn nasty() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MIN_POSITIVE / 4.0),
        Just(1e300),
        Just(-1e300),
        Just(f64::MAX),
        -10.0f64..10.0,
    ]
}

fn all_finite<I: IntoIterator<Item = f64>>(values: I) -> bool {
    values.into_iter().all(f64::is_finite)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn transition_matrix_never_panics(v in proptest::array::uniform4(nasty()), t in nasty()) {
        let a = Matrix2::from_row_slice(&v);
        if let Ok(phi) = transition_matrix(&a, t) {
            prop_assert!(all_finite(phi.iter().copied()));
        }
    }

    #[test]
    fn state_space_and_discretization_never_panic(v in proptest::array::uniform6(nasty()), dt in nasty(), w in nasty()) {
        let a = Matrix2::new(v[0], v[1], v[2], v[3]);
        let b = Vector2::new(v[4], v[5]);
        if let Ok(plant) = StateSpace::new(a, b) {
            if let Ok(d) = plant.discretize(dt) {
                prop_assert!(all_finite(d.phi.iter().chain(d.gamma.iter()).copied()));
            }
            if let Ok(noisy) = plant.with_noise(Matrix2::identity(), Matrix2::identity() * w)
                && let Ok(nd) = discretize_noise(noisy.a(), noisy.diffusion().unwrap_or(&Matrix2::zeros()), dt)
            {
                prop_assert!(all_finite(nd.covariance.iter().chain(nd.factor().iter()).copied()));
            }
            if let Ok(x) = plant.response(&Vector2::new(w, dt), &Vector1::new(w), dt) {
                prop_assert!(all_finite(x.iter().copied()));
            }
        }
    }

    #[test]
    fn pitch_model_never_panics(j in nasty(), b in nasty(), x in proptest::array::uniform2(nasty()), u in nasty(), t in nasty()) {
        if let Ok(p) = PitchModel::new(j, b) {
            if let Ok(phi) = p.transition(t) {
                prop_assert!(all_finite(phi.iter().copied()));
            }
            if let Ok(x) = p.response(&Vector2::from(x), u, t) {
                prop_assert!(all_finite(x.iter().copied()));
            }
        }
    }

    #[test]
    fn grids_and_rk4_never_panic(t0 in nasty(), tf in nasty(), dt in nasty(), x0 in nasty()) {
        if let Ok(grid) = TimeGrid::new(t0, tf, dt) {
            prop_assert!(grid.dt() > 0.0 && grid.tf().is_finite());
            if grid.steps() <= 10_000 {
                let r = lti::integrate(&grid, &Vector1::new(x0), |_, x| x * 2.0, |_, _, _| ControlFlow::Continue(()));
                if let Ok(x) = r {
                    prop_assert!(x[0].is_finite());
                }
            }
        }
    }
}

#[test]
fn non_finite_entries_are_named() {
    let err = StateSpace::new(Matrix2::new(0.0, 1.0, f64::NAN, 0.0), Vector2::zeros()).unwrap_err();
    assert!(matches!(err, lti::Error::NonFiniteEntry { what: "A", row: 1, col: 0, value } if value.is_nan()));
    let err = StateSpace::new(Matrix2::zeros(), Vector2::new(0.0, f64::INFINITY)).unwrap_err();
    assert!(matches!(err, lti::Error::NonFiniteEntry { what: "B", row: 1, col: 0, .. }));
    let msg = err.to_string();
    assert!(msg.contains("B[1, 0]") && msg.contains("inf"), "{msg}");
}

#[test]
fn invalid_noise_intensity_is_rejected() {
    let plant = StateSpace::new(Matrix2::zeros(), Vector2::zeros()).unwrap();
    assert!(matches!(
        plant.with_noise(Matrix2::identity(), Matrix2::new(1.0, 0.5, 0.0, 1.0)),
        Err(lti::Error::NotSymmetric { .. })
    ));
    assert!(matches!(
        plant.with_noise(Matrix2::identity(), Matrix2::new(1.0, 0.0, 0.0, -1.0)),
        Err(lti::Error::NotPositiveSemidefinite { .. })
    ));
}
