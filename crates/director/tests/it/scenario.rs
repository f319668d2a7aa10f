//! Scenario text: good files parse, bad ones give typed errors naming the field.

use director::Error;
use director::scenario::Scenario;

const GOOD: &str = r#"
name = "test"
seed = 9
samples = 4
[engagement]
duration = 3.0
[plant]
kind = "pitch"
inertia = 1.0
damping = 1.0
torque_max = 1.0
[target]
kind = "planar"
x = 1500.0
y = 600.0
speed = 200.0
heading = -1.5707963267948966
manoeuvre = "constant"
acceleration = 40.0
[pilot]
kind = "angle"
[estimator]
observation_delay = 0.05
[neuromuscular]
reaction_delay = 0.15
filter_natural_frequency = 12.0
filter_damping = 0.5
"#;

#[test]
fn a_good_scenario_parses_and_runs() {
    let s = Scenario::parse(GOOD).unwrap();
    assert_eq!((s.name.as_str(), s.seed, s.samples), ("test", 9, 4));
    let mc = s.engagement.monte_carlo(&s.pilot, s.samples, s.seed).unwrap();
    assert_eq!(mc.samples, 4);
}

fn err(text: &str) -> Error {
    Scenario::parse(text).expect_err("the scenario is bad")
}

#[test]
fn bad_scenarios_name_the_field() {
    let e = err(&GOOD.replace("kind = \"pitch\"", "kind = \"glider\""));
    assert!(
        matches!(&e, Error::InSection { section: "plant", source } if matches!(**source, Error::UnknownKind { field: "plant.kind", .. })),
        "{e}"
    );
    let e = err(&GOOD.replace("kind = \"angle\"", "kind = \"psychic\""));
    assert!(e.to_string().contains("pilot.kind"), "{e}");
    let e = err(&GOOD.replace("reaction_delay = 0.15", "reaction_delay = -0.15"));
    assert!(e.to_string().contains("[neuromuscular]") && e.to_string().contains("reaction_delay"), "{e}");
    let e = err(&GOOD.replace("inertia = 1.0", "inertia = \"heavy\""));
    assert!(matches!(e, Error::ScenarioSyntax { line: 9, .. }), "{e}");
    assert!(e.to_string().contains("plant.inertia"), "{e}");
    let e = err(&GOOD.replace("damping = 1.0", "dampening = 1.0"));
    assert!(e.to_string().contains("dampening"), "{e}");
    let e = err(&GOOD.replace("acceleration = 40.0", ""));
    assert!(e.to_string().contains("target.acceleration"), "{e}");
    let e = err(&GOOD.replace("filter_damping = 0.5", ""));
    assert!(e.to_string().contains("filter_damping"), "{e}");
    let e = err(&GOOD.replace("torque_max = 1.0", "torque_max = nan"));
    assert!(e.to_string().contains("not finite"), "{e}");
    let e = err("[plant]\nkind = \"pitch\"\n");
    assert!(e.to_string().contains("target"), "{e}");
    for e in [err("this is not toml"), err(&GOOD.replace("samples = 4", "samples = 0"))] {
        assert!(!e.to_string().contains('\n'), "one line: {e}");
    }
}

#[test]
fn an_f8_scenario_flies_the_pitch_channel() {
    let text = r#"
[plant]
kind = "f8"
angle_unit = "deg"
[target]
kind = "angular"
angle = 0.02
rate = 0.01
[pilot]
kind = "min_time"
[engagement]
duration = 4.0
"#;
    let s = Scenario::parse(text).unwrap();
    assert!(matches!(s.engagement, director::scenario::ScenarioEngagement::F8(_)));
    let out = s.engagement.run(&s.pilot, 1, 0, false).unwrap();
    assert!(out.rms_error.is_finite());
    let e = err(&text.replace("angle_unit = \"deg\"", "inertia = 2.0"));
    assert!(e.to_string().contains("plant.inertia does not apply"), "{e}");
    let e = err(&text.replace("\"deg\"", "\"furlongs\""));
    assert!(e.to_string().contains("[plant]") && e.to_string().contains("furlongs"), "{e}");
}
