//! Adversarial input (issue 8): every public constructor and solver returns `Ok`
//! with finite results or a typed `Err`; nothing panics or loops without bound.
//! Case counts are the `cases:` values below; the seed is fixed for reproducibility.

use f8::{BodyState, F8Model, Input, InputLimits, LimitPolicy, Readings, Schedule, Trim, fly_feedback, fly_from};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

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
    fn constructors_and_flights(roll in mostly(0.1, 2.0), alpha in mostly(0.1, 2.0), reject in any::<bool>(),
                                speed in mostly(100.0, 400.0), alt in mostly(0.0, 10_000.0),
                                x in proptest::array::uniform6(mostly(-0.5, 0.5)),
                                seg in proptest::collection::vec((mostly(0.0, 2.0), mostly(-1.0, 1.0), mostly(-0.5, 0.5)), 0..4),
                                horizon in mostly(0.0, 3.0), step in mostly(0.01, 0.5),
                                pulse in proptest::array::uniform3(nasty())) {
        let _ = Schedule::pulse_coast_pulse(pulse[0], pulse[1], pulse[2]);
        let policy = if reject { LimitPolicy::Reject } else { LimitPolicy::Saturate };
        let Ok(limits) = InputLimits::new(roll, alpha, policy) else { return Ok(()) };
        let Ok(trim) = Trim::new(speed, alt) else { return Ok(()) };
        let model = F8Model::new(Readings::default(), limits, trim);
        let Ok(schedule) = Schedule::new(seg.iter().map(|s| (s.0, Input::new(s.1, s.2))).collect()) else {
            return Ok(());
        };
        // Keep each case small: at most 300 RK4 steps.
        if (horizon / step).abs() > 300.0 { return Ok(()); }
        if let Ok(flight) = fly_from(&model, &BodyState::from(x), &schedule, horizon, step) {
            for s in flight.samples() {
                prop_assert!(s.time.is_finite() && s.alpha.is_finite());
                prop_assert!(finite(s.body.iter()) && finite(s.position.iter()) && finite(s.velocity.iter()) && finite(s.input.iter()));
            }
        }
    }

    #[test]
    fn feedback_flights(x in proptest::array::uniform6(mostly(-0.5, 0.5)), gain in nasty(),
                        t in (mostly(0.0, 1.0), mostly(0.0, 3.0), mostly(0.01, 0.5))) {
        let model = F8Model::thesis(Readings::default());
        let Ok(grid) = lti::TimeGrid::new(t.0, t.1, t.2) else { return Ok(()) };
        if grid.steps() > 300 { return Ok(()); }
        let law = |_: f64, s: &f8::Sample| Input::new(gain * s.body[0], -gain * s.body[1]);
        if let Ok(flight) = fly_feedback(&model, &BodyState::from(x), &grid, law) {
            for s in flight.samples() {
                prop_assert!(finite(s.body.iter()) && finite(s.position.iter()) && finite(s.input.iter()));
            }
        }
    }
}
