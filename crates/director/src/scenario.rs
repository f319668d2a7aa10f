//! Engagements described in TOML text: plant, target, pilot, estimator, neuromuscular stage, seeds.
//!
//! The library parses a `&str` (it reads no files). Every table is optional
//! except `[plant]`, `[target]` and `[pilot]`; absent fields take the
//! documented defaults of the corresponding settings struct. Units are SI
//! and radians. A malformed file gives [`Error::ScenarioSyntax`] with the line
//! and the parser's message (which names the field); an unknown kind gives
//! [`Error::UnknownKind`]; a bad value gives [`Error::InSection`] naming the
//! table and the field.
//!
//! ```
//! let text = r#"
//! seed = 3
//! [plant]
//! kind = "pitch"
//! inertia = 1.0
//! damping = 1.0
//! torque_max = 1.0
//! [target]
//! kind = "angular"
//! angle = 0.2
//! rate = 0.05
//! [pilot]
//! kind = "angle_rate"
//! "#;
//! let scenario = director::scenario::Scenario::parse(text)?;
//! assert_eq!(scenario.seed, 3);
//! let outcome = scenario.engagement.run(&scenario.pilot, scenario.seed, 0, false)?;
//! assert!(outcome.rms_error.is_finite());
//! # Ok::<(), director::Error>(())
//! ```

use serde::Deserialize;

use crate::engagement::{Engagement, EngagementSettings, MonteCarlo};
use crate::error::{Error, Result};
use crate::estimator::{EstimatorConfig, EstimatorSettings, TargetModel};
use crate::metrics::Outcome;
use crate::neuromuscular::{InputLimits, NeuromuscularConfig, NeuromuscularSettings, SecondOrderFilter};
use crate::plant::{F8PitchPlant, PitchPlant, Plant};
use crate::selector::{
    HorizonReading, LinearLaw, LinearPilot, MinTimePilot, MinTimeSettings, Pilot, PursuitGains, RegulatorPilot,
    RegulatorSettings,
};
use crate::target::{Manoeuvre, Target};

/// The plant kinds a scenario may name.
pub const PLANT_KINDS: &[&str] = &["pitch", "f8"];
/// The pilot kinds a scenario may name.
pub const PILOT_KINDS: &[&str] = &["angle", "angle_rate", "full_estimate", "min_time", "regulator"];
/// The regulator horizon readings a scenario may name.
pub const HORIZON_KINDS: &[&str] = &["receding", "shrinking"];
/// The target kinds a scenario may name.
pub const TARGET_KINDS: &[&str] = &["angular", "planar"];
/// The manoeuvres a scenario may name.
pub const MANOEUVRE_KINDS: &[&str] = &["none", "constant", "weave", "gauss_markov"];
/// The estimator models a scenario may name.
pub const MODEL_KINDS: &[&str] = &["singer", "constant_acceleration"];

/// A parsed, validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario's name (empty if not given).
    pub name: String,
    /// The base seed of the random streams.
    pub seed: u64,
    /// Number of Monte Carlo samples (1 if not given).
    pub samples: usize,
    /// The engagement.
    pub engagement: ScenarioEngagement,
    /// The pilot's selector.
    pub pilot: Pilot,
}

/// A scenario's engagement, on whichever plant it names.
#[derive(Debug, Clone)]
pub enum ScenarioEngagement {
    /// The Chapter II pitch model (both variants boxed: an engagement carries its stages' configurations).
    Pitch(Box<Engagement<PitchPlant>>),
    /// The F-8's pitch channel.
    F8(Box<Engagement<F8PitchPlant>>),
}

impl ScenarioEngagement {
    /// As [`Engagement::run`].
    ///
    /// # Errors
    /// As [`Engagement::run`]: [`Error::Diverged`] when a state becomes non-finite.
    pub fn run(&self, pilot: &Pilot, seed: u64, sample: u64, record: bool) -> Result<Outcome> {
        match self {
            ScenarioEngagement::Pitch(e) => e.run(pilot, seed, sample, record),
            ScenarioEngagement::F8(e) => e.run(pilot, seed, sample, record),
        }
    }

    /// As [`Engagement::monte_carlo`].
    ///
    /// # Errors
    /// As [`Engagement::monte_carlo`]: [`Error::InvalidCount`] for zero samples,
    /// [`Error::Diverged`] from the first failing sample.
    pub fn monte_carlo(&self, pilot: &Pilot, samples: usize, seed: u64) -> Result<MonteCarlo> {
        match self {
            ScenarioEngagement::Pitch(e) => e.monte_carlo(pilot, samples, seed),
            ScenarioEngagement::F8(e) => e.monte_carlo(pilot, samples, seed),
        }
    }

    /// The engagement's settings.
    pub fn settings(&self) -> &EngagementSettings {
        match self {
            ScenarioEngagement::Pitch(e) => e.settings(),
            ScenarioEngagement::F8(e) => e.settings(),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: Option<String>,
    seed: Option<u64>,
    samples: Option<u64>,
    engagement: Option<RawEngagement>,
    plant: RawPlant,
    target: RawTarget,
    pilot: RawPilot,
    estimator: Option<RawEstimator>,
    neuromuscular: Option<RawNeuromuscular>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEngagement {
    dt: Option<f64>,
    duration: Option<f64>,
    attacker_speed: Option<f64>,
    tolerance: Option<f64>,
    hold: Option<f64>,
    turn_probe: Option<f64>,
    delay_compensation: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlant {
    kind: String,
    inertia: Option<f64>,
    damping: Option<f64>,
    torque_max: Option<f64>,
    torque_min: Option<f64>,
    angle: Option<f64>,
    rate: Option<f64>,
    angle_unit: Option<String>,
    input_unit: Option<String>,
    airspeed: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTarget {
    kind: String,
    angle: Option<f64>,
    rate: Option<f64>,
    x: Option<f64>,
    y: Option<f64>,
    speed: Option<f64>,
    heading: Option<f64>,
    manoeuvre: Option<String>,
    acceleration: Option<f64>,
    amplitude: Option<f64>,
    period: Option<f64>,
    phase: Option<f64>,
    std: Option<f64>,
    time_constant: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPilot {
    kind: String,
    natural_frequency: Option<f64>,
    damping: Option<f64>,
    decision_period: Option<f64>,
    search_horizon: Option<f64>,
    capture_time: Option<f64>,
    release_error: Option<f64>,
    weight_k: Option<f64>,
    horizon: Option<f64>,
    step: Option<f64>,
    horizon_reading: Option<String>,
    feedforward: Option<bool>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEstimator {
    model: Option<String>,
    acceleration_std: Option<f64>,
    time_constant: Option<f64>,
    jerk_density: Option<f64>,
    observation_noise: Option<bool>,
    observation_noise_db: Option<f64>,
    noise_floor: Option<f64>,
    observe_rate: Option<bool>,
    observation_delay: Option<f64>,
    initial_rate_std: Option<f64>,
    initial_acceleration_std: Option<f64>,
    horizon: Option<f64>,
    horizon_step: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNeuromuscular {
    reaction_delay: Option<f64>,
    neuromotor_lag: Option<f64>,
    motor_noise: Option<bool>,
    motor_noise_db: Option<f64>,
    motor_noise_floor: Option<f64>,
    filter_natural_frequency: Option<f64>,
    filter_damping: Option<f64>,
}

fn require(value: Option<f64>, field: &'static str, context: &'static str) -> Result<f64> {
    value.ok_or(Error::MissingField { field, context })
}

fn kind<'a>(found: &'a str, field: &'static str, expected: &'static [&'static str]) -> Result<&'a str> {
    if expected.contains(&found) {
        Ok(found)
    } else {
        Err(Error::UnknownKind { field, found: found.to_string(), expected })
    }
}

/// The dotted key written at 1-based `line` of `text`: the nearest table
/// header above it joined with the key before `=`.
fn key_at(text: &str, line: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let Some(here) = line.checked_sub(1).and_then(|i| lines.get(i)) else { return String::new() };
    let header = |l: &str| {
        let l = l.trim();
        (l.starts_with('[') && l.ends_with(']')).then(|| l.trim_matches(|c| c == '[' || c == ']').trim().to_string())
    };
    if let Some(table) = header(here) {
        return table;
    }
    let key = here.split('=').next().unwrap_or("").trim().trim_matches('"').to_string();
    if !here.contains('=') {
        return key;
    }
    match lines[..line - 1].iter().rev().find_map(|l| header(l)) {
        Some(table) => format!("{table}.{key}"),
        None => key,
    }
}

/// The 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes().iter().take(offset).filter(|&&b| b == b'\n').count() + 1
}

impl Scenario {
    /// Parses and validates a scenario from TOML `text`.
    ///
    /// # Errors
    /// [`Error::ScenarioSyntax`] (line and field) for malformed TOML or unknown
    /// or mistyped fields; [`Error::InvalidCount`] for a sample count outside
    /// 1..=10^7; and [`Error::InSection`] naming the table (`plant`, `target`,
    /// `pilot`, `estimator`, `neuromuscular` or `engagement`) around the error
    /// found there: [`Error::UnknownKind`] for an unknown plant, pilot, target,
    /// manoeuvre or model ([`Error::F8`] with [`f8::Error::UnknownReading`] for
    /// an unknown F-8 reading), [`Error::MissingField`] for a field the
    /// chosen kind needs, [`Error::FieldNotApplicable`] for one it does not
    /// use, or the validation error of a bad value ([`Error::NonFinite`],
    /// [`Error::InvalidParameter`], [`Error::NotMultipleOfStep`], or a wrapped
    /// lower-crate error).
    pub fn parse(text: &str) -> Result<Self> {
        let raw: RawScenario = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(0, |s| line_of(text, s.start));
            Error::ScenarioSyntax { line, field: key_at(text, line), message: e.message().trim().to_string() }
        })?;
        let samples = raw.samples.unwrap_or(1);
        if samples == 0 || samples > 10_000_000 {
            return Err(Error::InvalidCount { what: "samples", value: samples, reason: "must be 1 to 10^7" });
        }
        let e = raw.engagement.unwrap_or_default();
        let d = EngagementSettings::default();
        let settings = EngagementSettings {
            dt: e.dt.unwrap_or(d.dt),
            duration: e.duration.unwrap_or(d.duration),
            attacker_speed: e.attacker_speed.unwrap_or(d.attacker_speed),
            tolerance: e.tolerance.unwrap_or(d.tolerance),
            hold: e.hold.unwrap_or(d.hold),
            turn_probe: e.turn_probe.unwrap_or(d.turn_probe),
            delay_compensation: e.delay_compensation.unwrap_or(d.delay_compensation),
        };
        let plant = build_plant(&raw.plant, settings.dt).map_err(|e| e.in_section("plant"))?;
        let (model, limits) = match &plant {
            BuiltPlant::Pitch(p) => (*p.model(), p.limits()),
            BuiltPlant::F8(p) => (p.pitch_model().map_err(|e| e.in_section("plant"))?, p.limits()),
        };
        let target = build_target(&raw.target).map_err(|e| e.in_section("target"))?;
        let pilot = build_pilot(&raw.pilot, model, limits).map_err(|e| e.in_section("pilot"))?;
        let estimator = build_estimator(&raw.estimator.unwrap_or_default()).map_err(|e| e.in_section("estimator"))?;
        let neuromuscular =
            build_neuromuscular(&raw.neuromuscular.unwrap_or_default()).map_err(|e| e.in_section("neuromuscular"))?;
        let place = |e: Error| {
            // A delay that is not a whole number of steps belongs to its own table.
            let section = match &e {
                Error::NotMultipleOfStep { what: "reaction_delay", .. }
                | Error::InvalidParameter { what: "reaction_delay", .. } => "neuromuscular",
                Error::NotMultipleOfStep { what: "observation_delay", .. }
                | Error::InvalidParameter { what: "observation_delay", .. } => "estimator",
                _ => "engagement",
            };
            e.in_section(section)
        };
        let engagement = match plant {
            BuiltPlant::Pitch(p) => ScenarioEngagement::Pitch(Box::new(
                Engagement::new(settings, p, target, estimator, neuromuscular).map_err(place)?,
            )),
            BuiltPlant::F8(p) => ScenarioEngagement::F8(Box::new(
                Engagement::new(settings, *p, target, estimator, neuromuscular).map_err(place)?,
            )),
        };
        // `samples` was checked to be at most 10^7 above.
        Ok(Self {
            name: raw.name.unwrap_or_default(),
            seed: raw.seed.unwrap_or(0),
            samples: samples as usize,
            engagement,
            pilot,
        })
    }
}

enum BuiltPlant {
    Pitch(PitchPlant),
    F8(Box<F8PitchPlant>),
}

fn build_plant(p: &RawPlant, dt: f64) -> Result<BuiltPlant> {
    let unused = |given: bool, field: &'static str, context: &'static str| {
        if given { Err(Error::FieldNotApplicable { field, context }) } else { Ok(()) }
    };
    if kind(&p.kind, "plant.kind", PLANT_KINDS)? == "f8" {
        let context = "plant.kind = \"f8\"";
        unused(p.inertia.is_some(), "plant.inertia", context)?;
        unused(p.damping.is_some(), "plant.damping", context)?;
        unused(p.torque_max.is_some(), "plant.torque_max", context)?;
        unused(p.torque_min.is_some(), "plant.torque_min", context)?;
        unused(p.angle.is_some() || p.rate.is_some(), "plant.angle and plant.rate", context)?;
        let mut readings = f8::Readings::default();
        if let Some(u) = &p.angle_unit {
            readings.angle_unit = u.parse()?;
        }
        if let Some(u) = &p.input_unit {
            readings.input_unit = u.parse()?;
        }
        if let Some(a) = &p.airspeed {
            readings.airspeed = a.parse()?;
        }
        return Ok(BuiltPlant::F8(Box::new(F8PitchPlant::new(f8::F8Model::thesis(readings), dt)?)));
    }
    let context = "plant.kind = \"pitch\"";
    unused(p.angle_unit.is_some(), "plant.angle_unit", context)?;
    unused(p.input_unit.is_some(), "plant.input_unit", context)?;
    unused(p.airspeed.is_some(), "plant.airspeed", context)?;
    let model = lti::PitchModel::new(p.inertia.unwrap_or(1.0), p.damping.unwrap_or(1.0))?;
    let max = require(p.torque_max, "plant.torque_max", context)?;
    let limits = InputLimits::new(p.torque_min.unwrap_or(-max), max)?;
    Ok(BuiltPlant::Pitch(PitchPlant::new(model, limits, p.angle.unwrap_or(0.0), p.rate.unwrap_or(0.0))?))
}

fn build_manoeuvre(t: &RawTarget) -> Result<Manoeuvre> {
    let name = t.manoeuvre.as_deref().unwrap_or("none");
    Ok(match kind(name, "target.manoeuvre", MANOEUVRE_KINDS)? {
        "constant" => Manoeuvre::Constant {
            acceleration: require(t.acceleration, "target.acceleration", "target.manoeuvre = \"constant\"")?,
        },
        "weave" => Manoeuvre::Weave {
            amplitude: require(t.amplitude, "target.amplitude", "target.manoeuvre = \"weave\"")?,
            period: require(t.period, "target.period", "target.manoeuvre = \"weave\"")?,
            phase: t.phase.unwrap_or(0.0),
        },
        "gauss_markov" => Manoeuvre::GaussMarkov {
            std: require(t.std, "target.std", "target.manoeuvre = \"gauss_markov\"")?,
            time_constant: require(t.time_constant, "target.time_constant", "target.manoeuvre = \"gauss_markov\"")?,
        },
        _ => Manoeuvre::None,
    })
}

fn build_target(t: &RawTarget) -> Result<Target> {
    let manoeuvre = build_manoeuvre(t)?;
    let target = match kind(&t.kind, "target.kind", TARGET_KINDS)? {
        "planar" => {
            let context = "target.kind = \"planar\"";
            Target::Planar {
                position: (require(t.x, "target.x", context)?, require(t.y, "target.y", context)?),
                speed: require(t.speed, "target.speed", context)?,
                heading: t.heading.unwrap_or(0.0),
                manoeuvre,
            }
        }
        _ => Target::Angular {
            angle: require(t.angle, "target.angle", "target.kind = \"angular\"")?,
            rate: t.rate.unwrap_or(0.0),
            manoeuvre,
        },
    };
    target.validate()?;
    Ok(target)
}

fn build_pilot(p: &RawPilot, model: lti::PitchModel, limits: InputLimits) -> Result<Pilot> {
    let gains = PursuitGains::new(
        p.natural_frequency.unwrap_or(PursuitGains::DEFAULT_NATURAL_FREQUENCY),
        p.damping.unwrap_or(PursuitGains::DEFAULT_DAMPING),
    )?;
    let law = match kind(&p.kind, "pilot.kind", PILOT_KINDS)? {
        "angle" => LinearLaw::AngleOnly,
        "angle_rate" => LinearLaw::AngleRate,
        "full_estimate" => LinearLaw::FullEstimate,
        "regulator" => {
            let d = RegulatorSettings::default();
            let reading = match p.horizon_reading.as_deref() {
                None => d.reading,
                Some(r) => match kind(r, "pilot.horizon_reading", HORIZON_KINDS)? {
                    "shrinking" => HorizonReading::Shrinking,
                    _ => HorizonReading::Receding,
                },
            };
            let settings = RegulatorSettings {
                weight_k: p.weight_k.unwrap_or(d.weight_k),
                horizon: p.horizon.unwrap_or(d.horizon),
                step: p.step.unwrap_or(d.step),
                reading,
                feedforward: p.feedforward.unwrap_or(d.feedforward),
            };
            return Ok(Pilot::Regulator(RegulatorPilot::new(settings, model)?));
        }
        _ => {
            let d = MinTimeSettings::default();
            let settings = MinTimeSettings {
                decision_period: p.decision_period.unwrap_or(d.decision_period),
                search_horizon: p.search_horizon.unwrap_or(d.search_horizon),
                capture_time: p.capture_time.unwrap_or(d.capture_time),
                release_error: p.release_error.unwrap_or(d.release_error),
                tracking: gains,
            };
            return Ok(Pilot::MinTime(MinTimePilot::new(settings, model, limits.min(), limits.max())?));
        }
    };
    Ok(Pilot::Linear(LinearPilot::new(law, model, gains)))
}

fn build_estimator(e: &RawEstimator) -> Result<EstimatorConfig> {
    let d = EstimatorSettings::default();
    let model = match kind(e.model.as_deref().unwrap_or("singer"), "estimator.model", MODEL_KINDS)? {
        "constant_acceleration" => TargetModel::ConstantAcceleration { jerk_density: e.jerk_density.unwrap_or(0.01) },
        _ => {
            let (std, tau) = match d.model {
                TargetModel::Singer { acceleration_std, time_constant } => (acceleration_std, time_constant),
                TargetModel::ConstantAcceleration { .. } => (0.1, 2.0),
            };
            TargetModel::Singer {
                acceleration_std: e.acceleration_std.unwrap_or(std),
                time_constant: e.time_constant.unwrap_or(tau),
            }
        }
    };
    let noise_on = e.observation_noise.unwrap_or(true);
    EstimatorConfig::new(EstimatorSettings {
        model,
        observation_noise_db: noise_on.then(|| e.observation_noise_db.or(d.observation_noise_db)).flatten(),
        noise_floor: e.noise_floor.unwrap_or(d.noise_floor),
        observe_rate: e.observe_rate.unwrap_or(d.observe_rate),
        observation_delay: e.observation_delay.unwrap_or(d.observation_delay),
        initial_rate_std: e.initial_rate_std.unwrap_or(d.initial_rate_std),
        initial_acceleration_std: e.initial_acceleration_std.unwrap_or(d.initial_acceleration_std),
        horizon: e.horizon.unwrap_or(d.horizon),
        horizon_step: e.horizon_step.unwrap_or(d.horizon_step),
    })
}

fn build_neuromuscular(n: &RawNeuromuscular) -> Result<NeuromuscularConfig> {
    let d = NeuromuscularSettings::default();
    let filter = match (n.filter_natural_frequency, n.filter_damping) {
        (Some(natural_frequency), Some(damping)) => Some(SecondOrderFilter { natural_frequency, damping }),
        (None, None) => None,
        (Some(_), None) => {
            return Err(Error::MissingField {
                field: "neuromuscular.filter_damping",
                context: "neuromuscular.filter_natural_frequency is given",
            });
        }
        (None, Some(_)) => {
            return Err(Error::MissingField {
                field: "neuromuscular.filter_natural_frequency",
                context: "neuromuscular.filter_damping is given",
            });
        }
    };
    let noise_on = n.motor_noise.unwrap_or(true);
    NeuromuscularConfig::new(NeuromuscularSettings {
        reaction_delay: n.reaction_delay.unwrap_or(d.reaction_delay),
        neuromotor_lag: n.neuromotor_lag.unwrap_or(d.neuromotor_lag),
        filter,
        motor_noise_db: noise_on.then(|| n.motor_noise_db.or(d.motor_noise_db)).flatten(),
        motor_noise_floor: n.motor_noise_floor.unwrap_or(d.motor_noise_floor),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_numbers_count_from_one() {
        assert_eq!(line_of("a\nb\nc", 0), 1);
        assert_eq!(line_of("a\nb\nc", 2), 2);
        assert_eq!(line_of("a\nb\nc", 4), 3);
    }

    #[test]
    fn keys_are_found_under_their_table() {
        let text = "seed = 1\n[plant]\ninertia = \"x\"\n[pilot]\n";
        assert_eq!(key_at(text, 1), "seed");
        assert_eq!(key_at(text, 2), "plant");
        assert_eq!(key_at(text, 3), "plant.inertia");
        assert_eq!(key_at(text, 9), "");
    }
}
