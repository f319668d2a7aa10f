//! Adversarial input (issue 8): scenario files with NaN, +-inf, zero, -0,
//! subnormal, 1e300 and negative values in every numeric field parse to a typed
//! error or to an engagement whose run returns finite results; nothing panics.
//! Case counts are the `cases:` values below; the seed is fixed for reproducibility.

use director::scenario::Scenario;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, rng_seed: RngSeed::Fixed(2026), failure_persistence: None, ..ProptestConfig::default() }
}

/// Values that break naive numerics, and ordinary ones (`None` keeps the good value).
fn nasty() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        6 => Just(None),
        1 => prop_oneof![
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
        ].prop_map(Some),
    ]
}

/// The numeric fields of a good scenario, with their good values.
const FIELDS: [(&str, &str, f64); 14] = [
    ("engagement", "duration", 3.0),
    ("plant", "inertia", 1.0),
    ("plant", "damping", 1.0),
    ("plant", "torque_max", 1.0),
    ("target", "x", 1500.0),
    ("target", "y", 600.0),
    ("target", "speed", 200.0),
    ("target", "heading", -std::f64::consts::FRAC_PI_2),
    ("target", "acceleration", 40.0),
    ("estimator", "observation_delay", 0.05),
    ("neuromuscular", "reaction_delay", 0.15),
    ("neuromuscular", "filter_natural_frequency", 12.0),
    ("neuromuscular", "filter_damping", 0.5),
    ("", "seed", 9.0),
];

fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:e}")
    }
}

fn scenario(values: &[Option<f64>], samples: u64) -> String {
    let mut text = format!("name = \"adversarial\"\nsamples = {samples}\n");
    let value = |i: usize| values[i].map_or_else(|| format!("{:?}", FIELDS[i].2), toml_float);
    // seed is an integer field: a float there must be a typed syntax error.
    text += &format!("seed = {}\n", values[13].map_or_else(|| "9".to_string(), toml_float));
    let mut section = "";
    for (i, (s, key, _)) in FIELDS.iter().enumerate().take(13) {
        if *s != section {
            section = s;
            text += &format!("[{s}]\n");
            match *s {
                "plant" => text += "kind = \"pitch\"\n",
                "target" => text += "kind = \"planar\"\nmanoeuvre = \"constant\"\n",
                _ => {}
            }
        }
        text += &format!("{key} = {}\n", value(i));
    }
    text += "[pilot]\nkind = \"angle\"\n";
    text
}

proptest! {
    #![proptest_config(config(10_000))]

    #[test]
    fn scenario_parse(values in proptest::collection::vec(nasty(), 14), samples in 0u64..3) {
        let _ = Scenario::parse(&scenario(&values, samples));
    }

    #[test]
    fn garbage_text_parses_to_typed_errors(text in ".{0,200}") {
        let _ = Scenario::parse(&text);
    }
}

proptest! {
    // Each case flies one engagement of at most a few seconds.
    #![proptest_config(config(1_000))]

    #[test]
    fn scenario_run(values in proptest::collection::vec(nasty(), 14)) {
        let Ok(s) = Scenario::parse(&scenario(&values, 1)) else { return Ok(()) };
        if s.engagement.settings().duration > 10.0 { return Ok(()); }
        if let Ok(outcome) = s.engagement.run(&s.pilot, s.seed, 0, false) {
            let text = format!("{outcome:?}");
            prop_assert!(!text.contains("NaN") && !text.contains("inf"), "{}", text);
        }
    }
}

/// The generator's unmodified scenario is valid, so the cases above exercise the run.
#[test]
fn the_unmodified_scenario_parses() {
    let text = scenario(&[None; 14], 1);
    assert!(Scenario::parse(&text).is_ok(), "{text}");
}
