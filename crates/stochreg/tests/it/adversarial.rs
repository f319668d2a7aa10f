//! Adversarial input (issue 8): every public constructor and solver returns `Ok`
//! with finite results or a typed `Err`; nothing panics or loops without bound.
//! Case counts are the `cases:` values below; the seed is fixed for reproducibility.

use nalgebra::{DMatrix, Matrix1, Matrix2, Vector2};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use stochreg::{
    CareConfig, ControlSchedule, EnergyMethod, HistogramSpec, McConfig, Metric, Noise, Propagator, Regulator,
    RegulatorSpec, RiccatiMethod, Scheme, Target, clopper_pearson, energy, fit_parabola, mean_interval, simulate,
    solve_care, solve_lyapunov, solve_riccati, wilson,
};

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, rng_seed: RngSeed::Fixed(2026), failure_persistence: None, ..ProptestConfig::default() }
}

/// Values that break naive numerics, and ordinary ones.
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
        Just(-1.0),
        -10.0f64..10.0,
    ]
}

/// Mostly ordinary, sometimes adversarial: lets cases reach the solvers.
fn mostly(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![3 => lo..hi, 1 => nasty()]
}

fn finite<'a>(v: impl IntoIterator<Item = &'a f64>) -> bool {
    v.into_iter().all(|x| x.is_finite())
}

proptest! {
    #![proptest_config(config(10_000))]

    #[test]
    fn regulator_riccati_energy_simulate(a in proptest::array::uniform4(mostly(-3.0, 3.0)),
                                         b in proptest::array::uniform2(mostly(-2.0, 2.0)),
                                         w in proptest::array::uniform4(mostly(0.0, 2.0)),
                                         u in mostly(0.01, 3.0), x0 in proptest::array::uniform2(nasty()),
                                         t in (mostly(-1.0, 1.0), mostly(0.0, 3.0), mostly(0.01, 0.5)),
                                         noise in mostly(0.0, 2.0), k in mostly(0.01, 100.0),
                                         dim in 1usize..4, exact in any::<bool>()) {
        let (t0, tf, dt) = t;
        // Keep the grid short; a fine grid would only cost time.
        if ((tf - t0) / dt).abs() > 200.0 { return Ok(()); }
        let mut weight = DMatrix::from_row_slice(2, 2, &w);
        if dim != 2 { weight = DMatrix::identity(dim, dim); }
        let spec = RegulatorSpec {
            a: Matrix2::from_row_slice(&a),
            b: Vector2::from(b),
            a_tilde_inv: weight,
            control_weight: Matrix1::new(u),
            noise: Noise::Scaled(noise),
            x0: Vector2::from(x0),
            t0,
            tf,
            dt,
        };
        let Ok(reg) = Regulator::new(spec) else { return Ok(()) };
        let Ok(sol) = solve_riccati(&reg, k, RiccatiMethod::Thesis) else { return Ok(()) };
        prop_assert!(sol.values().iter().all(|m| finite(m.iter())));
        if let Ok(e) = energy(&reg, k, EnergyMethod::Thesis) {
            prop_assert!(e.control_weight.is_finite() && e.k_times_v.is_finite() && e.scaled.is_finite());
        }
        let schedule = ControlSchedule::riccati(&reg, &sol);
        let scheme = if exact { Scheme::Exact } else { Scheme::Rk4NoiseHeld(stochreg::GainReading::Held) };
        let Ok(law) = Propagator::new(&reg, &schedule, scheme) else { return Ok(()) };
        let target = Target::new(0.5, 1.0, Metric::Distance).unwrap();
        if let Ok(tally) = simulate(&[law], &McConfig::new(8, 7, target).unwrap()) {
            prop_assert!(finite(tally.bridge_cross.iter()) && tally.samples == 8);
        }
    }
}

proptest! {
    #![proptest_config(config(10_000))]

    #[test]
    fn small_constructors_and_intervals(r in nasty(), rho in nasty(), max in nasty(), bins in 0usize..5,
                                        samples in 0u64..5, s in 0u64..20, n in 0u64..20, level in nasty(),
                                        sum in nasty(), sumsq in nasty()) {
        let _ = Target::new(r, rho, Metric::Distance);
        let _ = HistogramSpec::new(max, bins);
        if let Ok(t) = Target::new(r.abs(), rho.abs(), Metric::Distance) {
            let _ = McConfig::new(samples, 1, t);
        }
        for i in [wilson(s, n, level), clopper_pearson(s, n, level), mean_interval(sum, sumsq, n, level)]
            .into_iter()
            .flatten()
        {
            prop_assert!(finite([&i.estimate, &i.lower, &i.upper]) && i.lower <= i.upper);
        }
    }

    #[test]
    fn parabola(points in proptest::collection::vec((nasty(), nasty()), 0..6),
                weights in proptest::collection::vec(nasty(), 0..6)) {
        if let Ok(p) = fit_parabola(&points, None) {
            prop_assert!(finite(p.coefficients.iter()));
        }
        let _ = fit_parabola(&points, Some(&weights));
    }

    #[test]
    fn care_and_lyapunov(a in proptest::collection::vec(mostly(-3.0, 3.0), 4), g in proptest::collection::vec(mostly(0.0, 2.0), 4),
                         q in proptest::collection::vec(mostly(0.0, 2.0), 4), n in 1usize..3, m in 1usize..3) {
        let a = DMatrix::from_row_slice(2, 2, &a);
        let g = DMatrix::from_row_slice(2, 2, &g);
        let q = DMatrix::from_row_slice(2, 2, &q);
        if let Ok(x) = solve_lyapunov(&a, &q) {
            prop_assert!(finite(x.iter()));
        }
        if let Ok(x) = solve_care(&a, &g, &q, &CareConfig::default()) {
            prop_assert!(finite(x.iter()));
        }
        // Mismatched sizes.
        let _ = solve_lyapunov(&DMatrix::identity(n, m), &q);
        let _ = solve_care(&a, &DMatrix::identity(n, m), &q, &CareConfig::default());
    }
}

/// Found by the suite: each of these panicked (index out of bounds) or returned non-finite `Ok`.
#[test]
fn defects_found_by_the_suite() {
    let pts = [(0.0, 1.0), (1.0, 2.0), (2.0, 5.0)];
    assert!(matches!(fit_parabola(&pts, Some(&[1.0])), Err(stochreg::Error::DimensionMismatch { found: 1, .. })));
    assert!(matches!(
        fit_parabola(&[(0.0, f64::NAN), (1.0, 0.0), (2.0, 0.0)], None),
        Err(stochreg::Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        mean_interval(f64::NAN, 1.0, 1, 0.95),
        Err(stochreg::Error::InvalidParameter { what: "sum", .. })
    ));
    let a = DMatrix::from_row_slice(2, 2, &[f64::MIN_POSITIVE / 4.0, 0.0, 0.0, 2.47]);
    assert!(matches!(solve_lyapunov(&a, &(DMatrix::identity(2, 2) * 4.0)), Err(stochreg::Error::Singular { .. })));
}
