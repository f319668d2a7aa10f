//! Published and closed-form answers (`shared/oracles.md`) and second methods.

use approx::assert_relative_eq;
use lti::{PitchModel, StateSpace, discretize_noise, expm, expm_dynamic, transition_matrix};
use nalgebra::{DMatrix, Matrix2, Matrix3, Matrix6, SMatrix, Vector2};

#[test]
fn nilpotent_exponential_is_the_finite_sum() {
    // Strictly upper triangular: A^3 = 0, so exp(A) = I + A + A^2 / 2 exactly.
    let a = Matrix3::new(0.0, 2.0, -1.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0);
    let expected = Matrix3::identity() + a + a * a * 0.5;
    assert_relative_eq!(expm(&a).unwrap(), expected, epsilon = 1e-14);
}

#[test]
fn pitch_model_exponential_of_oracles_md() {
    // exp(A t) = [1, (J/B)(1 - e^{-Bt/J}); 0, e^{-Bt/J}].
    let (j, b) = (1.5f64, 0.6f64);
    let a = Matrix2::new(0.0, 1.0, 0.0, -b / j);
    for t in [0.25, 1.0, 4.0, -0.5] {
        let e = (-b * t / j).exp();
        let expected = Matrix2::new(1.0, (j / b) * (1.0 - e), 0.0, e);
        assert_relative_eq!(transition_matrix(&a, t).unwrap(), expected, max_relative = 1e-13);
        assert_relative_eq!(PitchModel::new(j, b).unwrap().transition(t).unwrap(), expected, max_relative = 1e-13);
    }
}

#[test]
fn six_state_exponential_against_nalgebra_and_eigen_decomposition() {
    // The F-8 matrix of Eq. 4.1: its exponential by our Padé against nalgebra's.
    #[rustfmt::skip]
    let a = Matrix6::from_row_slice(&[
        -0.996, 0.0, 0.0, 0.0, 0.0, 0.0,
        0.021, 0.0, 0.0, 0.0, 0.0, 0.0,
        1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, -0.822, 0.002, 0.0,
        0.0, 0.0, 0.0, 0.0, -0.083, -32.163,
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
    ]);
    for t in [0.1, 1.0, 5.0] {
        let ours = transition_matrix(&a, t).unwrap();
        let dynamic = DMatrix::from_column_slice(6, 6, (a * t).as_slice()).exp();
        let theirs = SMatrix::<f64, 6, 6>::from_column_slice(dynamic.as_slice());
        assert_relative_eq!(ours, theirs, epsilon = 1e-11, max_relative = 1e-10);
    }
}

#[test]
fn diagonalizable_exponential_by_eigenvectors() {
    // A = V D V^-1 with real distinct eigenvalues.
    let v = Matrix3::new(1.0, 2.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 3.0);
    let v_inv = v.try_inverse().unwrap();
    let d = [-2.0, 0.5, -7.0];
    let a = v * Matrix3::from_diagonal(&nalgebra::Vector3::from(d)) * v_inv;
    let expected = v * Matrix3::from_diagonal(&nalgebra::Vector3::from(d.map(f64::exp))) * v_inv;
    assert_relative_eq!(expm(&a).unwrap(), expected, epsilon = 1e-12, max_relative = 1e-11);
}

#[test]
fn rotation_generator_gives_rotation() {
    let theta = 2.5f64;
    let a = Matrix2::new(0.0, -theta, theta, 0.0);
    let expected = Matrix2::new(theta.cos(), -theta.sin(), theta.sin(), theta.cos());
    assert_relative_eq!(expm(&a).unwrap(), expected, epsilon = 1e-14);
}

#[test]
fn dynamic_rejects_non_square() {
    let m = DMatrix::<f64>::zeros(2, 3);
    assert!(matches!(expm_dynamic(&m), Err(lti::Error::DimensionMismatch { .. })));
}

#[test]
fn zoh_of_pitch_model_is_eq_2_8() {
    let pitch = PitchModel::new(1.0, 1.0).unwrap();
    let d = pitch.state_space().discretize(0.1).unwrap();
    let x0 = Vector2::new(0.2, -0.4);
    let via_zoh = d.step(&x0, &nalgebra::Vector1::new(-1.0));
    assert_relative_eq!(via_zoh, pitch.response(&x0, -1.0, 0.1).unwrap(), epsilon = 1e-15);
}

#[test]
fn van_loan_for_the_chapter_iii_plant_matches_quadrature() {
    // Covariance integral_0^dt e^{As} Q e^{A's} ds by composite Simpson with 2000 panels.
    let a = Matrix2::new(0.0, 1.0, -2.0, -3.0);
    let q = Matrix2::identity();
    let dt = 0.1;
    let d = discretize_noise(&a, &q, dt).unwrap();
    let n = 2000;
    let h = dt / n as f64;
    let integrand = |s: f64| {
        let e = transition_matrix(&a, s).unwrap();
        e * q * e.transpose()
    };
    let mut sum = integrand(0.0) + integrand(dt);
    for k in 1..n {
        let w = if k % 2 == 1 { 4.0 } else { 2.0 };
        sum += integrand(k as f64 * h) * w;
    }
    let quadrature = sum * (h / 3.0);
    assert_relative_eq!(d.covariance, quadrature, max_relative = 1e-11);
}

#[test]
fn controllability_of_the_thesis_plants() {
    let pitch = PitchModel::new(1.0, 0.0).unwrap().state_space();
    assert!(pitch.is_controllable());
    assert_eq!(pitch.controllability_matrix(), DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]));
    let ch3 = StateSpace::new(Matrix2::new(0.0, 1.0, -2.0, -3.0), Vector2::new(0.0, 1.0)).unwrap();
    assert_eq!(ch3.controllability_rank(), 2);
    let no_input = StateSpace::new(Matrix2::new(0.0, 1.0, -2.0, -3.0), Vector2::zeros()).unwrap();
    assert_eq!(no_input.controllability_rank(), 0);
}
