//! The `director` section: Figure 2's argument made quantitative, and what human delay and lag cost.

use anyhow::Result;
use director::{
    Engagement, EngagementSettings, EstimatorConfig, EstimatorSettings, InputLimits, LinearLaw, LinearPilot, Manoeuvre,
    MinTimePilot, MinTimeSettings, MonteCarlo, NeuromuscularConfig, NeuromuscularSettings, Outcome, Pilot, PitchPlant,
    PursuitGains, RegulatorPilot, RegulatorSettings, Selector, Target,
};
use plotters::prelude::SeriesLabelPosition;

use crate::plot::{LinePlot, Series, lines};
use crate::report::{Context, Section, fmt_num};

/// Base seed of every Monte Carlo run in this section.
const SEED: u64 = 20_261_214;
/// Monte Carlo samples per pilot for Figure 2.
const FIG2_SAMPLES: usize = 200;
/// Monte Carlo samples per cell of the delay and lag sweep.
const SWEEP_SAMPLES: usize = 80;
/// Monte Carlo samples per pilot for the angular reading.
const ANGULAR_SAMPLES: usize = 100;
/// Monte Carlo samples per pilot on the F-8.
const F8_SAMPLES: usize = 100;
/// The attacker's torque bound: with J = B = 1 a turn rate of at most 0.3 rad/s (17 deg/s).
const TORQUE: f64 = 0.3;

fn model() -> Result<lti::PitchModel> {
    Ok(lti::PitchModel::new(1.0, 1.0)?)
}

/// The five pilots, all fed by the same estimator.
fn pilots() -> Result<Vec<(&'static str, Pilot)>> {
    let m = model()?;
    let g = PursuitGains::default();
    Ok(vec![
        ("LOS angle only", Pilot::Linear(LinearPilot::new(LinearLaw::AngleOnly, m, g))),
        ("LOS angle + rate", Pilot::Linear(LinearPilot::new(LinearLaw::AngleRate, m, g))),
        ("whole estimate, linear", Pilot::Linear(LinearPilot::new(LinearLaw::FullEstimate, m, g))),
        ("director (min-time)", Pilot::MinTime(MinTimePilot::new(MinTimeSettings::default(), m, -TORQUE, TORQUE)?)),
        ("stochastic regulator u_K", Pilot::Regulator(RegulatorPilot::new(RegulatorSettings::default(), m)?)),
    ])
}

/// The crossing target of Figure 2: 800 m ahead, 5 degrees to the left,
/// crossing left to right at 200 m/s and pulling 40 m/s^2 (about 4 g) to its
/// left, which is the attacker's direction of flight.
fn figure2_target() -> Target {
    let (range, bearing) = (800.0, 5f64.to_radians());
    Target::Planar {
        position: (range * bearing.cos(), range * bearing.sin()),
        speed: 200.0,
        heading: -std::f64::consts::FRAC_PI_2,
        manoeuvre: Manoeuvre::Constant { acceleration: 40.0 },
    }
}

fn engagement(
    target: Target,
    noisy: bool,
    hand: NeuromuscularSettings,
    duration: f64,
) -> Result<Engagement<PitchPlant>> {
    let plant = PitchPlant::new(model()?, InputLimits::symmetric(TORQUE)?, 0.0, 0.0)?;
    let estimator = EstimatorConfig::new(EstimatorSettings {
        observation_noise_db: if noisy { EstimatorSettings::default().observation_noise_db } else { None },
        ..Default::default()
    })?;
    let hand = NeuromuscularSettings { motor_noise_db: if noisy { hand.motor_noise_db } else { None }, ..hand };
    let settings = EngagementSettings { duration, ..Default::default() };
    Ok(Engagement::new(settings, plant, target, estimator, NeuromuscularConfig::new(hand)?)?)
}

/// The overshoot (deg): after the largest error excursion, the largest error of the opposite sign.
fn overshoot(o: &Outcome) -> Option<f64> {
    let tr = o.trace.as_ref()?;
    let errors: Vec<f64> = tr.target_angle.iter().zip(&tr.own_angle).map(|(p, h)| p - h).collect();
    let (peak, _) = errors.iter().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
    let sign = errors[peak].signum();
    Some(errors[peak..].iter().fold(0.0f64, |m, e| m.max(-sign * e)).to_degrees())
}

fn acquisition_text(o: &Outcome) -> String {
    o.acquisition_time.map_or_else(|| "not acquired".into(), fmt_num)
}

fn interval_text(mc: &MonteCarlo) -> String {
    format!("{} ({}-{})", fmt_num(mc.probability), fmt_num(mc.interval.0), fmt_num(mc.interval.1))
}

/// Builds the `director` section.
pub(crate) fn run(ctx: &Context) -> Result<Section> {
    let mut s =
        Section::new("director", "The whole pilot (`director`): Figure 2's argument, and what human limits cost");
    s.text(
        "The thesis builds only the selector of its Figure 1 pilot. `director` completes it: a Kalman filter on the \
         line-of-sight angle, rate and acceleration (Singer model, 0.1 rad/s^2, 2 s) with the operator's noise of \
         Kleinman, Baron and Levison (observation -20 dB on angle and rate, motor -25 dB), a reaction delay of 0.2 s \
         and a first-order neuromotor lag of 0.1 s, and a pilot who plans from where his delayed hand will have put \
         the aircraft. Every pilot below sees the same estimate; they differ only in what they use of it.",
    );
    s.text(
        "Figure 2's engagement, made concrete (our numbers; the thesis gives none): the attacker flies the \
         Chapter II model J = B = 1 as a heading model with |T| <= 0.3 (at most 0.3 rad/s = 17 deg/s of turn) at \
         200 m/s. The target starts 800 m ahead and 5 degrees to the left, crosses left to right at 200 m/s, and \
         pulls 40 m/s^2 (about 4 g; \"banked 90 degrees to the left\") toward its left, which is the attacker's \
         direction of flight. Acquisition means the pointing error enters 1 degree and stays there for 1 s. Angles \
         are counter-clockwise positive: \"left\" is a positive turn. The turn is read at 0.5 s.",
    );
    s.text(
        "Pilots: LOS angle only (theta'' = w^2 e - 2 zeta w theta', pursuit of where the target is), LOS angle + \
         rate (theta'' = w^2 e + 2 zeta w e'), the linear law on the whole estimate (adds the estimated LOS \
         acceleration), all with w = 2 rad/s, zeta = 0.7, and the director: one-switch minimum-time intercept of \
         the predicted trajectory (`mintime`'s certified earliest intercept), replanned every 0.1 s, handing over to \
         the linear law for the last 0.5 s of a plan (the capture, which the thesis leaves open); and the stochastic \
         regulator of Chapter III: u_K = u_ff - V^-1 B' R x / K on the pointing error x, R from `stochreg`'s \
         Riccati solution over Chapter III's 3 s horizon with a-tilde^-1 = I, read as a receding horizon, \
         K = 1/16 (our choice: for J = B = 1 a regulated loop near the linear pilots' 2 rad/s), u_ff the torque \
         that follows the predicted target.",
    );
    let pilots = pilots()?;
    let bar = ctx.progress(pilots.len() as u64, "director: Figure 2");
    let clean = engagement(figure2_target(), false, NeuromuscularSettings::default(), 10.0)?;
    let noisy = engagement(figure2_target(), true, NeuromuscularSettings::default(), 10.0)?;
    let mut rows = Vec::new();
    let mut traces = Vec::new();
    for (i, (label, pilot)) in pilots.iter().enumerate() {
        let o = clean.run(pilot, SEED, 0, true)?;
        let mc = noisy.monte_carlo(pilot, FIG2_SAMPLES, SEED)?;
        let key = pilot.name();
        s.ours(
            &format!("director.fig2.{key}.turn"),
            &format!("{label}: first turn (+1 left, -1 right), noise-free"),
            "sign",
            o.turn_angle.signum(),
            "Figure 2 says: angle only turns left, angle + rate turns right",
        );
        s.ours(
            &format!("director.fig2.{key}.acquired"),
            &format!("{label}: acquired within 10 s (1 yes, 0 no), noise-free"),
            "flag",
            if o.intercepted() { 1.0 } else { 0.0 },
            "",
        );
        if let Some(v) = overshoot(&o) {
            s.ours(
                &format!("director.fig2.{key}.overshoot"),
                &format!(
                    "{label}: overshoot (largest error of the other sign after the largest excursion), noise-free"
                ),
                "deg",
                v,
                "",
            );
        }
        if let Some(t) = o.acquisition_time {
            s.ours(
                &format!("director.fig2.{key}.acquisition_time"),
                &format!("{label}: time to acquisition, noise-free"),
                "s",
                t,
                "",
            );
        }
        s.ours(
            &format!("director.fig2.{key}.p_intercept"),
            &format!("{label}: probability of acquisition within 10 s, {FIG2_SAMPLES} noisy runs"),
            "1",
            mc.probability,
            &format!("95% Wilson interval {}-{}", fmt_num(mc.interval.0), fmt_num(mc.interval.1)),
        );
        rows.push(vec![
            (*label).to_string(),
            o.turn.name().into(),
            acquisition_text(&o),
            overshoot(&o).map_or_else(|| "-".into(), fmt_num),
            o.rms_error_after_acquisition.map_or_else(|| "-".into(), |e| fmt_num(e.to_degrees())),
            fmt_num(o.control_energy),
            interval_text(&mc),
            mc.mean_acquisition_time.map_or_else(|| "-".into(), fmt_num),
        ]);
        traces.push((i, *label, o));
        bar.inc(1);
    }
    bar.finish_and_clear();
    s.table(
        &[
            "pilot",
            "first turn",
            "acquisition (s), noise-free",
            "overshoot (deg)",
            "RMS error after (deg)",
            "energy (T^2 s)",
            "P(acquire), noisy (95% CI)",
            "mean acquisition (s), noisy",
        ],
        rows,
    );
    s.figure("fig02", "Figure 2 made quantitative: the target's path and the attackers' paths (noise-free eye and hand, 0.2 s delay, 0.1 s lag), x along the attacker's initial heading, y to its left, m; dots mark acquisition", figure2_paths(&traces)?);
    s.figure(
        "director_fig2_error",
        "Pointing error (line of sight minus heading, deg) against time (s) for the five pilots of Figure 2, noise-free; the band is the 1 degree acquisition tolerance",
        figure2_errors(&traces)?,
    );
    angular(ctx, &mut s)?;
    f8_pitch(ctx, &mut s)?;
    sweep(ctx, &mut s)?;
    Ok(s)
}

/// The Chapter II reading: the target moves in line-of-sight angle with a
/// constant acceleration, which the estimator's model can represent exactly.
fn angular(ctx: &Context, s: &mut Section) -> Result<()> {
    s.text(
        "Why the director trails the linear pilot in the plane (from the error figure): for the first 3.5 s every \
         pilot that turns right is at its torque limit, because the line of sight runs right faster than the \
         0.3 rad/s the attacker can turn, so their paths coincide and the error grows to about -16 degrees whatever \
         they plan. The difference is the capture: the director's bang-bang plan is made on the aircraft model \
         alone, without the 0.1 s neuromotor lag, so its last switch acts late and it overshoots the target by more \
         than the linear law does (the overshoot column). Under noise the director acquires least often of the \
         right-turning pilots and the regulator, whose smooth linear correction never overshoots, most often; that \
         the bang-bang arcs amplify the estimator's errors is our hypothesis for the director's loss, not something \
         measured here. In the thesis's Chapter II reading the target moves in line-of-sight angle directly, and a \
         constant angular acceleration is exactly what the estimator models. The same pilots against \
         phi(0) = 0.1 rad (left), phi'(0) = -0.25 rad/s (moving right), phi'' = +0.08 rad/s^2 (the crossing \
         slows), 6 s:",
    );
    let target = Target::Angular { angle: 0.1, rate: -0.25, manoeuvre: Manoeuvre::Constant { acceleration: 0.08 } };
    let clean = engagement(target, false, NeuromuscularSettings::default(), 6.0)?;
    let noisy = engagement(target, true, NeuromuscularSettings::default(), 6.0)?;
    let pilots = pilots()?;
    let bar = ctx.progress(pilots.len() as u64, "director: angular reading");
    let mut rows = Vec::new();
    for (label, pilot) in &pilots {
        let o = clean.run(pilot, SEED, 0, false)?;
        let mc = noisy.monte_carlo(pilot, ANGULAR_SAMPLES, SEED)?;
        let key = pilot.name();
        s.ours(
            &format!("director.angular.{key}.acquired"),
            &format!("{label}: acquired within 6 s (1 yes, 0 no), noise-free, angular target"),
            "flag",
            if o.intercepted() { 1.0 } else { 0.0 },
            "",
        );
        if let Some(t) = o.acquisition_time {
            s.ours(
                &format!("director.angular.{key}.acquisition_time"),
                &format!("{label}: time to acquisition, noise-free, angular target"),
                "s",
                t,
                "",
            );
        }
        s.ours(
            &format!("director.angular.{key}.p_intercept"),
            &format!("{label}: probability of acquisition within 6 s, {ANGULAR_SAMPLES} noisy runs, angular target"),
            "1",
            mc.probability,
            &format!("95% Wilson interval {}-{}", fmt_num(mc.interval.0), fmt_num(mc.interval.1)),
        );
        rows.push(vec![
            (*label).to_string(),
            o.turn.name().into(),
            acquisition_text(&o),
            interval_text(&mc),
            mc.mean_acquisition_time.map_or_else(|| "-".into(), fmt_num),
        ]);
        bar.inc(1);
    }
    bar.finish_and_clear();
    s.table(
        &[
            "pilot",
            "first turn",
            "acquisition (s), noise-free",
            "P(acquire), noisy (95% CI)",
            "mean acquisition (s), noisy",
        ],
        rows,
    );
    Ok(())
}

fn figure2_paths(traces: &[(usize, &str, Outcome)]) -> Result<String> {
    let mut plot = LinePlot::new("Figure 2: paths against the accelerating crossing target", "x (m)", "y (m)");
    plot.legend = SeriesLabelPosition::LowerLeft;
    if let Some((_, _, o)) = traces.first()
        && let Some(tr) = &o.trace
    {
        plot.series.push(Series::dashed("target", tr.target_position.clone(), 7));
    }
    for (i, label, o) in traces {
        if let Some(tr) = &o.trace {
            plot.series.push(Series::line(label, tr.attacker_position.clone(), *i));
            if let Some(t) = o.acquisition_time {
                let k = (t / 0.01).round() as usize;
                if let (Some(a), Some(b)) = (tr.attacker_position.get(k), tr.target_position.get(k)) {
                    plot.series.push(Series::points("", vec![*a, *b], *i));
                }
            }
        }
    }
    lines(&plot)
}

fn figure2_errors(traces: &[(usize, &str, Outcome)]) -> Result<String> {
    let mut plot = LinePlot::new("Pointing error against the crossing target", "time (s)", "pointing error (deg)");
    plot.legend = SeriesLabelPosition::LowerRight;
    let tol = 1.0;
    for (i, label, o) in traces {
        if let Some(tr) = &o.trace {
            let pts = tr
                .time
                .iter()
                .zip(tr.target_angle.iter().zip(&tr.own_angle))
                .map(|(&t, (&p, &h))| (t, (p - h).to_degrees()));
            plot.series.push(Series::line(label, pts.collect(), *i));
        }
    }
    plot.series.push(Series::dashed("1 deg tolerance", vec![(0.0, tol), (10.0, tol)], 7));
    plot.series.push(Series::dashed("", vec![(0.0, -tol), (10.0, -tol)], 7));
    lines(&plot)
}

/// The same pilots on the F-8's pitch channel (Eq. 4.1), planning on its equivalent pitch model.
fn f8_pitch(ctx: &Context, s: &mut Section) -> Result<()> {
    let readings = f8::Readings { angle_unit: f8::AngleUnit::Degrees, ..Default::default() };
    let dt = EngagementSettings::default().dt;
    let plant = director::F8PitchPlant::new(f8::F8Model::thesis(readings), dt)?;
    let m = plant.pitch_model()?;
    let bound = plant.model().limits().alpha_rate();
    s.text(format!(
        "The F-8 of Eq. 4.1 on its pitch channel: the pilot's input is the angle-of-attack rate (|u2| <= {} rad/s, \
         sign reversed so positive pitches up), the pointing angle is the pitch angle x6, read as degrees (the \
         `f8` crate's `AngleUnit::Degrees`; under radians the same limit would allow 94.82 x 0.05 = 4.7 rad/s^2 of \
         pitch acceleration). Apart from the weak airspeed coupling the channel is the pitch model with \
         J = {} and B = {} (in radians and rad/s), on which the pilots plan. Target: 0.03 rad above the nose, \
         rising at 0.02 rad/s and slowing at 0.005 rad/s^2; 8 s; turn sign +1 is nose up.",
        fmt_num(bound),
        fmt_num(m.inertia()),
        fmt_num(m.damping())
    ));
    let target = Target::Angular { angle: 0.03, rate: 0.02, manoeuvre: Manoeuvre::Constant { acceleration: -0.005 } };
    let settings = EngagementSettings { duration: 8.0, ..Default::default() };
    let make = |noisy: bool| -> Result<Engagement<director::F8PitchPlant>> {
        let d = EstimatorSettings::default();
        let estimator = EstimatorConfig::new(EstimatorSettings {
            observation_noise_db: if noisy { d.observation_noise_db } else { None },
            ..d
        })?;
        let h = NeuromuscularSettings::default();
        let hand = NeuromuscularSettings { motor_noise_db: if noisy { h.motor_noise_db } else { None }, ..h };
        Ok(Engagement::new(settings, plant, target, estimator, NeuromuscularConfig::new(hand)?)?)
    };
    let (clean, noisy) = (make(false)?, make(true)?);
    let g = PursuitGains::default();
    let pilots = [
        ("LOS angle only", Pilot::Linear(LinearPilot::new(LinearLaw::AngleOnly, m, g))),
        ("LOS angle + rate", Pilot::Linear(LinearPilot::new(LinearLaw::AngleRate, m, g))),
        ("whole estimate, linear", Pilot::Linear(LinearPilot::new(LinearLaw::FullEstimate, m, g))),
        ("director (min-time)", Pilot::MinTime(MinTimePilot::new(MinTimeSettings::default(), m, -bound, bound)?)),
        ("stochastic regulator u_K", Pilot::Regulator(RegulatorPilot::new(RegulatorSettings::default(), m)?)),
    ];
    let bar = ctx.progress(pilots.len() as u64, "director: F-8 pitch channel");
    let mut rows = Vec::new();
    for (label, pilot) in &pilots {
        let o = clean.run(pilot, SEED, 0, false)?;
        let mc = noisy.monte_carlo(pilot, F8_SAMPLES, SEED)?;
        let key = pilot.name();
        if let Some(t) = o.acquisition_time {
            s.ours(
                &format!("director.f8.{key}.acquisition_time"),
                &format!("{label}: F-8 time to acquisition, noise-free"),
                "s",
                t,
                "",
            );
        }
        s.ours(
            &format!("director.f8.{key}.p_intercept"),
            &format!("{label}: F-8 probability of acquisition within 8 s, {F8_SAMPLES} noisy runs"),
            "1",
            mc.probability,
            &format!("95% Wilson interval {}-{}", fmt_num(mc.interval.0), fmt_num(mc.interval.1)),
        );
        rows.push(vec![
            (*label).to_string(),
            o.turn.name().replace("left", "nose up").replace("right", "nose down"),
            acquisition_text(&o),
            fmt_num(o.control_energy),
            interval_text(&mc),
            mc.mean_acquisition_time.map_or_else(|| "-".into(), fmt_num),
        ]);
        bar.inc(1);
    }
    bar.finish_and_clear();
    s.table(
        &[
            "pilot",
            "first move",
            "acquisition (s), noise-free",
            "energy (rad^2/s)",
            "P(acquire), noisy (95% CI)",
            "mean acquisition (s), noisy",
        ],
        rows,
    );
    Ok(())
}

/// Reaction delay and neuromotor lag against acquisition time and probability.
fn sweep(ctx: &Context, s: &mut Section) -> Result<()> {
    let delays = [0.0, 0.1, 0.2, 0.3, 0.4];
    let lags = [0.05, 0.1, 0.2];
    let m = model()?;
    let sweep_pilots = [
        ("director", Pilot::MinTime(MinTimePilot::new(MinTimeSettings::default(), m, -TORQUE, TORQUE)?)),
        ("full_estimate", Pilot::Linear(LinearPilot::new(LinearLaw::FullEstimate, m, PursuitGains::default()))),
    ];
    s.text(format!(
        "Sweep: the same engagement with the default noises, reaction delay 0-0.4 s and neuromotor lag 0.05-0.2 s, \
         {SWEEP_SAMPLES} seeded runs per cell (common random numbers across cells and pilots). Acquisition within \
         10 s is the reading of \"intercept\"; the mean acquisition time is over the runs that acquired. The \
         sweep starts at a 0.05 s lag, not 0: with no lag the white -25 dB motor noise reaches the torque limit \
         unfiltered (one sample per 0.01 s step has a standard deviation about equal to the command itself), the \
         clipping biases the torque, and the result depends on the step; Kleinman, Baron and Levison's model \
         always has a lag. (Measured: with lag 0 and delay 0.2 s no run acquires; without motor noise all do.)",
    ));
    let bar = ctx.progress((delays.len() * lags.len() * sweep_pilots.len()) as u64, "director: delay/lag sweep");
    let mut p_series = Vec::new();
    let mut t_series = Vec::new();
    for (pi, (key, pilot)) in sweep_pilots.iter().enumerate() {
        let mut rows = Vec::new();
        for (li, &lag) in lags.iter().enumerate() {
            let mut p_points = Vec::new();
            let mut t_points = Vec::new();
            let mut row = vec![fmt_num(lag)];
            for &delay in &delays {
                let hand = NeuromuscularSettings { reaction_delay: delay, neuromotor_lag: lag, ..Default::default() };
                let e = engagement(figure2_target(), true, hand, 10.0)?;
                let mc = e.monte_carlo(pilot, SWEEP_SAMPLES, SEED)?;
                s.ours(
                    &format!("director.sweep.{key}.delay{}_lag{}.p_intercept", fmt_num(delay), fmt_num(lag)),
                    &format!("{key}: P(acquire) at reaction delay {} s, lag {} s", fmt_num(delay), fmt_num(lag)),
                    "1",
                    mc.probability,
                    "",
                );
                p_points.push((delay, mc.probability));
                if let Some(t) = mc.mean_acquisition_time {
                    t_points.push((delay, t));
                }
                row.push(format!(
                    "{} / {}",
                    fmt_num(mc.probability),
                    mc.mean_acquisition_time.map_or_else(|| "-".into(), fmt_num)
                ));
                bar.inc(1);
            }
            rows.push(row);
            let color = li;
            let label = format!("{key}, lag {} s", fmt_num(lag));
            if pi == 0 {
                p_series.push(Series::line(&label, p_points, color));
                t_series.push(Series::line(&label, t_points, color));
            } else {
                p_series.push(Series::dashed(&label, p_points, color));
                t_series.push(Series::dashed(&label, t_points, color));
            }
        }
        s.text(format!(
            "`{key}`: P(acquire) / mean acquisition time (s); rows neuromotor lag (s), columns reaction delay (s)."
        ));
        let mut header = vec!["lag \\ delay".to_string()];
        header.extend(delays.iter().map(|d| fmt_num(*d)));
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        s.table(&header_refs, rows);
    }
    bar.finish_and_clear();
    let mut p_plot = LinePlot::new(
        "Probability of acquisition against reaction delay",
        "reaction delay (s)",
        "P(acquire within 10 s)",
    );
    p_plot.series = p_series;
    p_plot.y_range = Some((0.0, 1.05));
    p_plot.legend = SeriesLabelPosition::LowerLeft;
    s.figure(
        "director_sweep_probability",
        &format!("Probability of acquiring the Figure 2 target within 10 s against reaction delay (s), one line per neuromotor lag; solid the min-time director, dashed the linear whole-estimate pilot (same colour, same lag); {SWEEP_SAMPLES} runs per point"),
        lines(&p_plot)?,
    );
    let mut t_plot = LinePlot::new(
        "Mean time to acquisition against reaction delay",
        "reaction delay (s)",
        "mean acquisition time (s)",
    );
    t_plot.series = t_series;
    t_plot.legend = SeriesLabelPosition::UpperLeft;
    s.figure(
        "director_sweep_time",
        "Mean time to acquisition (s, over the runs that acquired) against reaction delay (s), one line per neuromotor lag; solid the min-time director, dashed the linear whole-estimate pilot",
        lines(&t_plot)?,
    );
    Ok(())
}
