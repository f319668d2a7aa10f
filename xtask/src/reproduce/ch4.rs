//! Chapter IV: an attacker/target aircraft application (F-8): reproduced in `cargo xtask reproduce`.

use anyhow::{Context as _, Result, anyhow};
use plotters::prelude::*;

use f8::chapter4::{
    PulseFreedom, THESIS_INTERCEPT_TIME, THESIS_PULSE, THESIS_SWITCH_TIME, THESIS_TARGET, TargetMotion, minimum_time,
    pulse_intercept, thesis_schedule,
};
use f8::phase_plane::{ReachableRegion, RegionConfig};
use f8::{F8Model, Flight, Input, PITCH, PhasePoint, Readings, Schedule, fly};

use crate::plot::{self, Series};
use crate::report::{Context, Section};

/// The reading the figures are drawn in (see the readings table for why).
const REPORT_READING: &str = "whole,deg,rad/s,theta";
/// Largest RK4 step of every flight and of the optimizer (s).
const STEP: f64 = 0.01;
/// Largest RK4 step inside the multi-switch continuation (s): RK4 at 0.02 s
/// is within 1e-7 ft/s of the 0.01 s flights here and halves the cost.
const OPT_STEP: f64 = 0.02;
/// Horizon of Figures 11 and 12 (s).
const HORIZON: f64 = 5.0;

/// Builds this chapter's section of the report.
pub(crate) fn run(ctx: &Context) -> Result<Section> {
    let mut s = Section::new("ch4", "Chapter IV: an attacker/target aircraft application (F-8)");
    s.text(
        "Eq. 4.1 is implemented exactly as printed (`f8::eq_4_1_a`, `f8::eq_4_1_b`), with the limits \
         |u1| <= pi/2 rad/s and |u2| <= 0.05 rad/s (saturated; `LimitPolicy::Reject` errs instead), and \
         flown by RK4 (steps <= 0.01 s, switch times on step boundaries) together with the earth kinematics \
         of a coordinated, sideslip-free aircraft: vx = V cos(gamma) cos(psi), vy = V cos(gamma) sin(psi), \
         altitude rate V sin(gamma), psi = x3, starting at 700 ft/s along x at 12,000 ft.\n\n\
         **The units of Eq. 4.1 cannot all be physical at once.** The x5 row's -32.163 x6 is g times the pitch \
         angle, which needs x6 in radians and x5 in ft/s; but then the u2 column gives a pitch acceleration of \
         94.82 x 0.05 = 4.7 rad/s^2 (272 deg/s^2) and one 0.5 s pulse pitches the aircraft by about 2.9 rad; read \
         in degrees, the same numbers are a plausible 4.7 deg/s^2 and 2.9 deg. Likewise the text's start \
         (\"all initial conditions zero except velocity\") can mean x5(0) = 700 ft/s (x5 the whole airspeed) or x5 a \
         perturbation about 700 ft/s; only the second makes the start an equilibrium (under the first, the -0.083 x5 \
         term decelerates the aircraft at 58 ft/s^2 with no thrust to balance it). Each reading is an `f8::Readings` \
         option; the table flies the chapter's Figure 13 schedule under all 24 combinations.",
    );
    let report: Readings = REPORT_READING.parse().map_err(|e| anyhow!("{e}"))?;
    readings_table(&mut s)?;
    let model = F8Model::thesis(report);
    let bar = ctx.progress(5, "ch4");
    phase_plane_figures(&mut s, &model)?;
    bar.inc(1);
    figure_13(&mut s, &model)?;
    bar.inc(1);
    minimum_time_section(&mut s, &model)?;
    bar.inc(1);
    stochastic_section(&mut s)?;
    bar.inc(1);
    engagement_3d(&mut s)?;
    bar.inc(1);
    bar.finish_and_clear();
    Ok(s)
}

/// The x-plane point of a flight sample.
fn xplane(flight: &Flight, t: f64) -> PhasePoint {
    let s = flight.at(t);
    PhasePoint { x: s.position[0], vx: s.velocity[0] }
}

/// The x-plane path of a flight as plot points.
fn path(flight: &Flight) -> Vec<(f64, f64)> {
    flight.samples().iter().map(|s| (s.position[0], s.velocity[0])).collect()
}

/// Distance to the thesis's target point in units of (100 ft, 10 ft/s).
fn scaled_miss(p: PhasePoint) -> f64 {
    (((p.x - THESIS_TARGET.x) / 100.0).powi(2) + ((p.vx - THESIS_TARGET.vx) / 10.0).powi(2)).sqrt()
}

fn readings_table(s: &mut Section) -> Result<()> {
    let mut rows = Vec::new();
    let mut best: Option<(f64, Readings)> = None;
    for readings in Readings::all() {
        let model = F8Model::thesis(readings);
        let flight = fly(&model, &thesis_schedule(&model), THESIS_INTERCEPT_TIME, STEP)?;
        let end = flight.last();
        let p = xplane(&flight, THESIS_INTERCEPT_TIME);
        let theta_max = flight.samples().iter().map(|s| s.body[PITCH].abs()).fold(0.0, f64::max);
        let miss = scaled_miss(p);
        if best.is_none_or(|(m, _)| miss < m) {
            best = Some((miss, readings));
        }
        rows.push(vec![
            readings.airspeed.to_string(),
            readings.angle_unit.to_string(),
            readings.input_unit.to_string(),
            readings.flight_path.to_string(),
            format!("{:.0}", p.x),
            format!("{:.0}", p.vx),
            format!("{:.0}", end.position[2]),
            format!("{theta_max:.2}"),
            format!("{miss:.2}"),
        ]);
    }
    s.table(
        &[
            "x5",
            "angles",
            "B acts on",
            "gamma",
            "x(4.5 s) ft",
            "vx(4.5 s) ft/s",
            "altitude(4.5 s) ft",
            "max |x6| (angle unit)",
            "miss of (2600 ft, 310 ft/s) in (100 ft, 10 ft/s)",
        ],
        rows,
    );
    let (miss, best) = best.context("no readings")?;
    s.text(format!(
        "Where the chapter's schedule (u2 = +0.05 rad/s for 0.5 s, 0 until 2.9 s, -0.05 for 0.5 s, 0 after) takes the \
         attacker at 4.5 s under each reading. **No reading reproduces the chapter's intercept point (2,600 ft, 310 \
         ft/s).** The closest is {best} (scaled miss {miss:.2}); the readings with x5 the whole airspeed and a small \
         flight-path angle (angles in degrees with B on rad/s, any gamma, or radians with gamma = 0) all land within \
         80 ft and 95 ft/s of it. The perturbation readings with B on rad/s speed the aircraft up to 883 ft/s instead \
         (its nose drops and -32.163 x6 accelerates it), and every reading with B on deg/s, or with radians and a \
         pitching flight path, loops or dives it. The figures below use `{REPORT_READING}` (x5 whole airspeed, x5(0) = \
         700 ft/s, as the text's initial condition reads literally; angles in degrees, the only unit in which the u2 \
         column gives plausible pitch motion; B on rad/s, the chapter's stated unit; gamma = pitch angle). The \
         library's default reading is the consistent linearization (perturbation, radians) instead.",
    ));
    Ok(())
}

/// The thesis-class schedule with first pulse `first` and second pulse (opposite) at `switch`.
fn class_schedule(first: f64, switch: f64) -> Result<Schedule> {
    Ok(Schedule::new(vec![
        (THESIS_PULSE, Input::new(0.0, first)),
        (switch - THESIS_PULSE, Input::zeros()),
        (THESIS_PULSE, Input::new(0.0, -first)),
    ])?)
}

fn phase_plane_figures(s: &mut Section, model: &F8Model) -> Result<()> {
    let a = model.limits().alpha_rate();
    for (id, first, number) in [("fig11", a, 11), ("fig12", -a, 12)] {
        let region = ReachableRegion::compute(model, &RegionConfig::chapter(first)?)?;
        let (bx, bv) = region.bounds();
        let x_range = pad((bx.0.min(0.0), bx.1.max(THESIS_TARGET.x)));
        let v_range = pad((bv.0.min(THESIS_TARGET.vx), bv.1));
        let raster = region.raster(x_range, v_range, 240, 180)?;
        let mut series = Vec::new();
        for (i, switch) in [1.0, 2.0, THESIS_SWITCH_TIME, 4.0].into_iter().enumerate() {
            let flight = fly(model, &class_schedule(first, switch)?, HORIZON, STEP)?;
            series.push(Series::line(&format!("second pulse at {switch} s"), path(&flight), i));
        }
        let coast = fly(model, &Schedule::new(vec![(THESIS_PULSE, Input::new(0.0, first))])?, HORIZON, STEP)?;
        series.push(Series::dashed("no second pulse", path(&coast), 7));
        series.push(Series::points("thesis target (2600 ft, 310 ft/s)", vec![(THESIS_TARGET.x, THESIS_TARGET.vx)], 1));
        let inside = point_in_raster(&raster, THESIS_TARGET);
        let sign = if first > 0.0 { "+" } else { "-" };
        let svg = phase_plot(
            &format!("Figure {number}: x-plane, u2 = {sign}0.05 rad/s for the first 0.5 s"),
            Some(&raster),
            &series,
            x_range,
            v_range,
        )?;
        s.figure(
            id,
            &format!(
                "Figure {number}. Phase-plane trajectories (earth x position, ft, against earth x velocity, ft/s) over \
                 5 s for u2 = {sign}0.05 rad/s during the first half second, then zero, then the opposite pulse of 0.5 \
                 s at the switch time shown, reading `{REPORT_READING}`. Shaded: every (x, vx) the attacker passes \
                 through within 5 s under any schedule of this class (second pulse of width 0 to 0.5 s starting \
                 anywhere in [0.5 s, 5 s]; the union over 4 widths x 46 switch times of the image of the (switch time, \
                 time) grid, rasterized on 240 x 180 cells; it covers {:.0}% of the plotted box). The thesis's target \
                 point is {} the shaded region.",
                100.0 * raster.fill_fraction(),
                if inside { "inside" } else { "outside" },
            ),
            svg,
        );
    }
    Ok(())
}

fn pad(r: (f64, f64)) -> (f64, f64) {
    let w = (r.1 - r.0).max(1.0);
    (r.0 - 0.05 * w, r.1 + 0.05 * w)
}

fn point_in_raster(raster: &f8::phase_plane::Raster, p: PhasePoint) -> bool {
    let c = ((p.x - raster.x_range.0) / (raster.x_range.1 - raster.x_range.0) * raster.columns as f64).floor();
    let r = ((p.vx - raster.vx_range.0) / (raster.vx_range.1 - raster.vx_range.0) * raster.rows as f64).floor();
    if c < 0.0 || r < 0.0 || c >= raster.columns as f64 || r >= raster.rows as f64 {
        return false;
    }
    raster.filled[r as usize * raster.columns + c as usize]
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("plotting failed: {e:?}")
}

/// An x-plane chart with an optional shaded region under the series.
fn phase_plot(
    title: &str,
    raster: Option<&f8::phase_plane::Raster>,
    series: &[Series],
    x_range: (f64, f64),
    v_range: (f64, f64),
) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x_range.0..x_range.1, v_range.0..v_range.1)
            .map_err(err)?;
        chart.configure_mesh().x_desc("earth x position (ft)").y_desc("earth x velocity (ft/s)").draw().map_err(err)?;
        if let Some(raster) = raster {
            let shade = RGBColor(205, 220, 240);
            let cells =
                raster.runs().into_iter().map(|(x0, v0, x1, v1)| Rectangle::new([(x0, v0), (x1, v1)], shade.filled()));
            chart
                .draw_series(cells)
                .map_err(err)?
                .label("reachable within 5 s (shaded)")
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], shade.filled()));
        }
        plot::draw_series(&mut chart, series, SeriesLabelPosition::UpperRight)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The time (interpolated between samples) at which the flight first passes x = `x`.
fn time_at_x(flight: &Flight, x: f64) -> Option<(f64, f64)> {
    flight.samples().windows(2).find_map(|w| {
        let (a, b) = (&w[0], &w[1]);
        if (a.position[0] - x) * (b.position[0] - x) <= 0.0 && b.position[0] != a.position[0] {
            let f = (x - a.position[0]) / (b.position[0] - a.position[0]);
            Some((a.time + f * (b.time - a.time), a.velocity[0] + f * (b.velocity[0] - a.velocity[0])))
        } else {
            None
        }
    })
}

fn switch_config() -> Result<mintime::SwitchConfig> {
    Ok(mintime::SwitchConfig::new(1e-6, 40, 60, 1e-3, 1e-6)?)
}

fn figure_13(s: &mut Section, model: &F8Model) -> Result<()> {
    let flight = fly(model, &thesis_schedule(model), HORIZON, STEP)?;
    let reached = xplane(&flight, THESIS_INTERCEPT_TIME);
    let (t_pass, vx_pass) = time_at_x(&flight, THESIS_TARGET.x).context("the attacker never reaches 2,600 ft")?;
    let config = switch_config()?;
    let why = format!(
        "Under reading `{REPORT_READING}` the chapter's schedule leaves the attacker at ({:.0} ft, {:.0} ft/s) at 4.5 \
         s; no reading of Eq. 4.1 lands on (2,600 ft, 310 ft/s) (see the readings table).",
        reached.x, reached.vx
    );
    s.compare("ch4.fig13.x_at_intercept", "attacker x at 4.5 s, thesis schedule", "ft", 2600.0, reached.x, 50.0, &why);
    s.compare(
        "ch4.fig13.vx_at_intercept",
        "attacker vx at 4.5 s, thesis schedule",
        "ft/s",
        310.0,
        reached.vx,
        10.0,
        &why,
    );
    s.compare(
        "ch4.fig13.intercept_time",
        "time the attacker passes x = 2,600 ft, thesis schedule",
        "s",
        THESIS_INTERCEPT_TIME,
        t_pass,
        0.05,
        &format!(
            "Our attacker passes 2,600 ft at {t_pass:.3} s, at {vx_pass:.0} ft/s instead of 310 ft/s: under the \
             chapter's schedule the point is never reached."
        ),
    );
    // The chapter's class: both pulses 0.5 s, t1 and tf free.
    let chapter_class = pulse_intercept(
        model,
        THESIS_TARGET,
        TargetMotion::Fixed,
        PulseFreedom::ChapterPulses,
        THESIS_INTERCEPT_TIME,
        &config,
        STEP,
    );
    let mut series = vec![Series::line("chapter's schedule (switch 2.9 s)", path(&flight), 0)];
    let mut inputs_series = vec![Series::line("chapter's u2", input_path(&thesis_schedule(model), 1, 1.0, HORIZON), 0)];
    match &chapter_class {
        Ok(sol) => {
            let t1 = sol.switch_times[1].get(1).copied().context("no switch time")?;
            s.compare(
                "ch4.fig13.mintime_switch_time",
                "switch time t1 reaching (2600 ft, 310 ft/s), both pulses 0.5 s (mintime)",
                "s",
                THESIS_SWITCH_TIME,
                t1,
                0.05,
                &format!(
                    "mintime's Levenberg-Marquardt on t1 and the intercept time tf with both pulses held at 0.5 s, as \
                     in the chapter, started from t1 = 2.9 s, tf = 4.5 s; x and vx at tf imposed. The switch comes \
                     {:.2} s earlier: under the chapter's switch this reading's attacker is still at {:.0} ft/s at 4.5 \
                     s, and an earlier second pulse slows it sooner.",
                    THESIS_SWITCH_TIME - t1,
                    reached.vx
                ),
            );
            s.compare(
                "ch4.fig13.mintime_intercept_time",
                "intercept time of that schedule (mintime)",
                "s",
                THESIS_INTERCEPT_TIME,
                sol.final_time,
                0.05,
                "The intercept time the same solve returns.",
            );
            s.ours(
                "ch4.fig13.mintime_residual",
                "terminal residual of that schedule, |(x, vx) - (2600, 310)|",
                "ft, ft/s",
                sol.residual,
                "Euclidean norm in (ft, ft/s); optimizer tolerance 1e-6.",
            );
            let f = fly(model, &sol.schedule, HORIZON, STEP)?;
            series.push(Series::line(
                &format!("mintime, 0.5 s pulses: switch {t1:.3} s, intercept {:.3} s", sol.final_time),
                path(&f),
                2,
            ));
            inputs_series.push(Series::dashed(
                "mintime u2, 0.5 s pulses",
                input_path(&sol.schedule, 1, 1.0, HORIZON),
                2,
            ));
        }
        Err(f8::Error::Unreachable { residual, .. }) => s.ours(
            "ch4.fig13.mintime_residual",
            "best residual with both pulses 0.5 s (t1 and tf free)",
            "ft, ft/s",
            *residual,
            "mintime finds no t1, tf with 0.5 s pulses that reach the chapter's point from the chapter's start.",
        ),
        Err(e) => return Err(anyhow!("{e}")),
    }
    // The other reading of the target: an aircraft flying at 310 ft/s that is at 2,600 ft at 4.5 s.
    let motion = TargetMotion::ConstantVelocity { at_time: THESIS_INTERCEPT_TIME };
    let moving = pulse_intercept(
        model,
        THESIS_TARGET,
        motion,
        PulseFreedom::ChapterPulses,
        THESIS_INTERCEPT_TIME,
        &config,
        STEP,
    )?;
    let met = motion.at(THESIS_TARGET, moving.final_time);
    s.ours(
        "ch4.fig13.moving_target_switch_time",
        "switch time t1 meeting a target flying at 310 ft/s (at 2,600 ft at 4.5 s), 0.5 s pulses (mintime)",
        "s",
        moving.switch_times[1].get(1).copied().context("no switch time")?,
        &format!(
            "The target reading of Chapter II (attacker matches the target's position and velocity): intercept \
             at {:.3} s at ({:.0} ft, {:.0} ft/s); residual {:.1e}.",
            moving.final_time, met.x, met.vx, moving.residual
        ),
    );
    // The chapter's intercept time kept: t1 and the end of the second pulse free.
    let fixed = pulse_intercept(
        model,
        THESIS_TARGET,
        TargetMotion::Fixed,
        PulseFreedom::FixedInterceptTime,
        THESIS_INTERCEPT_TIME,
        &config,
        STEP,
    )?;
    let f1 = fixed.switch_times[1].get(1).copied().context("no switch time")?;
    let f2 = fixed.switch_times[1].get(2).copied().context("no pulse end")?;
    s.ours(
        "ch4.fig13.fixed_time_switch_time",
        "switch time t1 reaching the point at exactly 4.5 s (mintime)",
        "s",
        f1,
        &format!(
            "First pulse 0.5 s; t1 and the end t2 = {f2:.3} s of the second pulse free, tf = 4.5 s held; the second \
             pulse then lasts {:.3} s; residual {:.1e}.",
            f2 - f1,
            fixed.residual
        ),
    );
    let fixed_flight = fly(model, &fixed.schedule, HORIZON, STEP)?;
    series.push(Series::dashed(&format!("mintime, tf = 4.5 s: pulse {f1:.3}-{f2:.3} s"), path(&fixed_flight), 3));
    series.push(Series::points("thesis target (2600 ft, 310 ft/s)", vec![(THESIS_TARGET.x, THESIS_TARGET.vx)], 1));
    series.push(Series::points("chapter's schedule at 4.5 s", vec![(reached.x, reached.vx)], 0));
    inputs_series.push(Series::dashed("mintime u2, tf = 4.5 s", input_path(&fixed.schedule, 1, 1.0, HORIZON), 3));
    let x_range = plot::fit_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let v_range = plot::fit_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let svg = phase_plot("Figure 13: a suboptimal trajectory with switching at t1", None, &series, x_range, v_range)?;
    s.figure(
        "fig13",
        &format!(
            "Figure 13. x-plane trajectories (earth x position, ft, against earth x velocity, ft/s) over 5 s, reading \
             `{REPORT_READING}`: the chapter's schedule (u2 = +0.05 rad/s for 0.5 s, zero until 2.9 s, -0.05 rad/s for \
             0.5 s, zero after) and the bang-off-bang schedules mintime finds to reach the chapter's point (2,600 ft, \
             310 ft/s): with the chapter's 0.5 s pulses (t1 and tf free), and at the chapter's 4.5 s (t1 and the \
             second pulse's end free)."
        ),
        svg,
    );
    let mut lp = plot::LinePlot::new("Figure 13 inputs", "time (s)", "u2, angle-of-attack rate (rad/s)");
    lp.series = inputs_series;
    lp.y_range = Some((-0.06, 0.06));
    s.figure(
        "ch4-fig13-inputs",
        "The angle-of-attack-rate schedules of Figure 13 (rad/s against s): the chapter's and mintime's two.",
        plot::lines(&lp)?,
    );
    Ok(())
}

/// One input of a schedule sampled every 0.01 s up to `until` s, times `scale`.
fn input_path(schedule: &Schedule, input: usize, scale: f64, until: f64) -> Vec<(f64, f64)> {
    let n = (until / 0.01).round() as usize;
    (0..=n).map(|k| k as f64 * 0.01).map(|t| (t, schedule.at(t.min(until - 1e-9))[input] * scale)).collect()
}

fn minimum_time_section(s: &mut Section, model: &F8Model) -> Result<()> {
    s.text(
        "**Multi-switch minimum time with both inputs.** The chapter notes that the true minimum-time control of Eq. \
         4.1 is bang-bang with at most five switches, and keeps one switch in the x-plane. Target: the point the \
         chapter's schedule actually reaches at 4.5 s under the reading, so the one-switch schedule (t1 = 2.9 s, tf = \
         4.5 s) is feasible by construction. mintime's continuation then lowers the final time on the twelve-state \
         earth-augmented model with five switches per input (u2 through +0.05, 0, -0.05, 0, +0.05, 0 rad/s; u1 through \
         0, +pi/2, 0, -pi/2, ... or its mirror; zero arcs may shrink to nothing), from the one-switch schedule with \
         the extra arcs of zero length (u1's at a fraction of the flight, either sign; the earliest result kept). The \
         continuation is local, so the time is an upper bound on the true minimum. Done in the report reading and, for \
         contrast, the library's default reading (perturbation, radians), where the roll input turns the aircraft by \
         degrees per second.",
    );
    let config = switch_config()?;
    let cases = [
        ("ch4.mintime", *model, REPORT_READING.to_string(), vec![0.5]),
        (
            "ch4.mintime_default",
            F8Model::thesis(Readings::default()),
            "perturbation,rad,rad/s,theta".to_string(),
            vec![0.1, 0.25, 0.5],
        ),
    ];
    for (prefix, m, name, roll_starts) in cases {
        // The target is recomputed with the optimizer's step so that the
        // chapter's schedule meets it to round-off.
        let target = xplane(&fly(&m, &thesis_schedule(&m), HORIZON, OPT_STEP)?, THESIS_INTERCEPT_TIME);
        let one = pulse_intercept(
            &m,
            target,
            TargetMotion::Fixed,
            PulseFreedom::ChapterPulses,
            THESIS_INTERCEPT_TIME,
            &config,
            OPT_STEP,
        )?;
        let mut runs = Vec::new();
        for f in &roll_starts {
            runs.push(minimum_time(&m, target, &one, 5, &[*f], &config, OPT_STEP)?);
        }
        let spread = (
            runs.iter().map(|r| r.final_time).fold(f64::INFINITY, f64::min),
            runs.iter().map(|r| r.final_time).fold(0.0, f64::max),
        );
        let best =
            runs.into_iter().min_by(|a, b| a.final_time.total_cmp(&b.final_time)).context("no minimum-time run")?;
        let saved = one.final_time - best.final_time;
        let flown = fly(&m, &best.schedule, best.final_time, OPT_STEP)?;
        let alpha_max = flown.samples().iter().map(|x| x.alpha.abs()).fold(0.0, f64::max).to_degrees();
        s.ours(
            &format!("{prefix}.one_switch_time"),
            &format!("one-switch (chapter's) intercept time, reading {name}"),
            "s",
            one.final_time,
            &format!("Target ({:.1} ft, {:.1} ft/s); t1 = {:.3} s.", target.x, target.vx, one.switch_times[1][1]),
        );
        s.ours(
            &format!("{prefix}.multi_switch_time"),
            &format!("multi-switch minimum time, both inputs, reading {name}"),
            "s",
            best.final_time,
            &format!(
                "u1 switches {:?} s, u2 switches {:?} s (those before tf); residual {:.1e}; largest |alpha| \
                 {alpha_max:.1} deg. Starts with u1's idle pulse at {roll_starts:?} of the flight (both signs) ended \
                 between {:.3} s and {:.3} s.",
                round3(&best.switch_times[0]),
                round3(&best.switch_times[1]),
                best.residual,
                spread.0,
                spread.1
            ),
        );
        s.ours(&format!("{prefix}.time_saved"), &format!("time saved, reading {name}"), "s", saved, "");
        let mut lp = plot::LinePlot::new(
            &format!("One switch against multi-switch minimum time ({name})"),
            "time (s)",
            "input (rad/s)",
        );
        lp.series = vec![
            Series::line("one switch: u2", input_path(&one.schedule, 1, 1.0, one.final_time), 0),
            Series::line("multi-switch: u2", input_path(&best.schedule, 1, 1.0, best.final_time), 1),
            Series::dashed("multi-switch: u1 / 30", input_path(&best.schedule, 0, 1.0 / 30.0, best.final_time), 2),
        ];
        lp.y_range = Some((-0.06, 0.06));
        s.figure(
            &format!("{}-schedules", prefix.replace(['.', '_'], "-")),
            &format!(
                "The chapter's one-switch schedule (intercept at {:.3} s) and the multi-switch minimum-time schedule \
                 with both inputs (intercept at {:.3} s; each drawn until its intercept), reading `{name}`; u2 in \
                 rad/s, u1 divided by 30 to share the axis (its bound pi/2 rad/s plots as 0.052).",
                one.final_time, best.final_time
            ),
            plot::lines(&lp)?,
        );
    }
    Ok(())
}

/// The three-dimensional engagement: a straight-flying target intercepted in
/// position with the roll and angle-of-attack-rate inputs.
fn engagement_3d(s: &mut Section) -> Result<()> {
    let model = F8Model::thesis(Readings::default());
    let r = model.limits().roll_rate();
    let a = model.limits().alpha_rate();
    // The target's track is placed through the point a reference schedule
    // takes the attacker at 4 s, so an intercept is known to exist; the
    // optimizer starts from a different schedule.
    let reference = Schedule::new(vec![
        (0.6, Input::new(r, 0.0)),
        (1.4, Input::zeros()),
        (0.3, Input::new(-r, 0.0)),
        (0.2, Input::zeros()),
        (0.03, Input::new(0.0, -a)),
        (0.5, Input::zeros()),
        (0.03, Input::new(0.0, a)),
    ])?;
    let anchor = fly(&model, &reference, 4.0, OPT_STEP)?.last().position;
    let (speed, heading) = (450.0, 35f64.to_radians());
    let target_at = move |t: f64| {
        nalgebra::Vector3::new(
            anchor[0] + speed * heading.cos() * (t - 4.0),
            anchor[1] + speed * heading.sin() * (t - 4.0),
            anchor[2],
        )
    };
    let channels = [
        mintime::InputChannel::bang_off_bang(-r, r, true, 3)?,
        mintime::InputChannel::with_levels(-a, a, vec![0.0, -a, 0.0, a])?,
    ];
    let problem = f8::earth::earth_problem(
        &model,
        f8::earth::position_output(),
        mintime::TerminalTarget::moving(target_at),
        channels,
        OPT_STEP,
    )?;
    let start = mintime::Schedule::new([vec![0.5, 2.0, 0.5], vec![2.0, 0.05, 0.5]], 4.5);
    let config = switch_config()?;
    let (feasible, _) = problem.solve_feasible(&start, &config)?;
    let first = f8::chapter4::solved(&problem, &feasible)?;
    let best = problem.minimize_time(&feasible, &config)?;
    let best = f8::chapter4::solved(&problem, &best.schedule)?;
    s.text(format!(
        "**A three-dimensional engagement with the roll input** (library default reading: x5 perturbation, radians, so \
         a roll command of pi/2 rad/s builds a yaw rate of 0.17 rad/s). The target flies straight and level at {speed} \
         ft/s on a heading of 35 degrees; its track is placed through the point ({:.0} ft, {:.0} ft, {:.0} ft) that a \
         reference schedule (roll right 0.6 s, left 0.3 s at 2 s, two 0.03 s angle-of-attack-rate pulses) takes the \
         attacker to at 4 s, so an intercept is known to exist. mintime matches the attacker's earth position to the \
         target's (x, y and altitude at tf) with u1 bang-off-bang (+, 0, -, 0) and u2 through 0, -0.05, 0, +0.05 \
         rad/s, first solving for a feasible schedule from roll pulses at 0 s and 2.5 s and an angle-of-attack pulse \
         at 2 s (tf = 4.5 s guessed), then lowering tf.",
        anchor[0], anchor[1], anchor[2]
    ));
    s.ours(
        "ch4.engagement.feasible_time",
        "first intercept found (mintime, from the guess)",
        "s",
        first.final_time,
        &format!(
            "u1 switches {:?} s, u2 switches {:?} s.",
            round3(&first.switch_times[0]),
            round3(&first.switch_times[1])
        ),
    );
    s.ours(
        "ch4.engagement.minimum_time",
        "minimum intercept time (mintime continuation)",
        "s",
        best.final_time,
        &format!(
            "u1 switches {:?} s, u2 switches {:?} s; position residual {:.1e} ft. The reference schedule meets the \
             target at 4 s.",
            round3(&best.switch_times[0]),
            round3(&best.switch_times[1]),
            best.residual
        ),
    );
    let flights = [
        ("first intercept", fly(&model, &first.schedule, first.final_time, STEP)?, 0),
        ("minimum time", fly(&model, &best.schedule, best.final_time, STEP)?, 2),
    ];
    let tf_max = first.final_time.max(best.final_time);
    let target_track: Vec<nalgebra::Vector3<f64>> = (0..=100).map(|k| target_at(tf_max * k as f64 / 100.0)).collect();
    for (id, title, axis, label) in [
        ("ch4-engagement-plan", "3-D engagement: plan view", 1, "earth y position (ft)"),
        ("ch4-engagement-elevation", "3-D engagement: elevation", 2, "altitude (ft)"),
    ] {
        let mut lp = plot::LinePlot::new(title, "earth x position (ft)", label);
        for (name, f, color) in &flights {
            lp.series.push(Series::line(
                &format!("attacker, {name} ({:.3} s)", f.last().time),
                f.samples().iter().map(|x| (x.position[0], x.position[axis])).collect(),
                *color,
            ));
        }
        lp.series.push(Series::dashed("target track", target_track.iter().map(|p| (p[0], p[axis])).collect(), 1));
        let end = flights[1].1.last().position;
        lp.series.push(Series::points("intercept (minimum time)", vec![(end[0], end[axis])], 1));
        lp.legend = SeriesLabelPosition::UpperLeft;
        s.figure(
            id,
            &format!(
                "Three-dimensional engagement, {}: the attacker's earth path (x against {}) for mintime's first \
                 intercept and its minimum-time intercept, and the target's straight track (dashed), reading \
                 `perturbation,rad,rad/s,theta`; distances in ft.",
                if axis == 1 { "plan view" } else { "elevation" },
                if axis == 1 { "y" } else { "altitude" }
            ),
            plot::lines(&lp)?,
        );
    }
    Ok(())
}

/// Samples of the Monte Carlo estimates of Figure 14.
const MC_SAMPLES: u64 = 4000;
/// Its seed.
const MC_SEED: u64 = 14;
/// The Riccati weights K compared with the deterministic schedule.
const K_GRID: [f64; 6] = [1e-2, 1.0, 1e2, 1e3, 1e4, 1e5];

/// Figure 14 and Eq. 4.2: probability of entering the target manifold under
/// random disturbances, deterministic bang-bang against the Riccati class.
fn stochastic_section(s: &mut Section) -> Result<()> {
    use f8::stochastic::{StochasticConfig, covariances, manifold_distance, open_loop, regulator};
    use stochreg::{ControlSchedule, McConfig, Metric, Propagator, RiccatiMethod, Scheme, Target};
    let model = F8Model::thesis("whole,deg,rad/s,level".parse().map_err(|e| anyhow!("{e}"))?);
    let (a_ft, b_fps, gust, horizon, dt) = (100.0, 50.0, 100.0, 5.0, 0.02);
    s.text(format!(
        "**Figure 14 and Eq. 4.2: does the deterministic control do as well under noise?** The x-plane of Eq. 4.1 \
         (reading `whole,deg,rad/s,level`, so that vx = V and the x-plane is exactly linear; u1 = 0) is written \
         relative to the target, (e_x, e_v) = (x - x_T, V - vx_T), with the pitch states and a constant state \
         (`f8::stochastic`). Disturbance (our choice; the thesis states none): white noise on the velocity equation, \
         an along-track gust acceleration of intensity {gust} ft^2/s^3. Target manifold (our choice): the ellipse (e_x \
         / {a_ft} ft)^2 + (e_v / {b_fps} ft/s)^2 <= 1 (a-tilde^-1 = diag(1/a^2, 1/b^2), r = 1, rho0 = 1). Horizon \
         {horizon} s, step {dt} s, exact (Van Loan) discretization, entry counted on the grid, {MC_SAMPLES} samples \
         (seed {MC_SEED}) on common random numbers for every law, 95% Wilson intervals and Newcombe intervals for the \
         paired differences. The deterministic control is the chapter-class schedule (0.5 s pulses, t1 and tf from \
         mintime) that meets the target exactly without noise; the Riccati controls are u_K of Eq. 3.6 with U = 1, K \
         over {K_GRID:?}, unconstrained (stochreg's engine is linear), so their noise-free peak |u2| is shown against \
         the 0.05 rad/s limit. Two readings of the target: the fixed x-plane point (2,600 ft, 310 ft/s), and a target \
         aircraft flying at 310 ft/s that is at 2,600 ft at 4.5 s. Eq. 4.2 itself (the state-plus-time cost over \
         bang-bang controls) has no solver in mintime or stochreg; its K -> infinity member is the minimum-time \
         deterministic control, the one evaluated here.",
    ));
    let config_mintime = switch_config()?;
    let mc = McConfig::new(MC_SAMPLES, MC_SEED, Target::new(1.0, 1.0, Metric::Distance)?)?;
    let mut prob_series = Vec::new();
    let mut fig14 = Vec::new();
    let mut summary = Vec::new();
    let mut admissible_never_better = true;
    for (tag, label, motion, color) in [
        ("fixed", "fixed point", TargetMotion::Fixed, 0),
        ("moving", "moving target", TargetMotion::ConstantVelocity { at_time: THESIS_INTERCEPT_TIME }, 2),
    ] {
        let det = pulse_intercept(
            &model,
            THESIS_TARGET,
            motion,
            PulseFreedom::ChapterPulses,
            THESIS_INTERCEPT_TIME,
            &config_mintime,
            STEP,
        )?;
        let config = StochasticConfig::new(THESIS_TARGET, motion, a_ft, b_fps, gust, horizon, dt)?;
        let reg = regulator(&model, &config)?;
        let grid = config.grid()?;
        let mut laws = vec![Propagator::new(&reg, &open_loop(&det.schedule, &grid)?, Scheme::Exact)?];
        let mut peaks = Vec::new();
        for k in K_GRID {
            let sol = stochreg::solve_riccati(&reg, k, RiccatiMethod::CONVERGED)?;
            let schedule = ControlSchedule::riccati(&reg, &sol);
            let law = Propagator::new(&reg, &schedule, Scheme::Exact)?;
            let mean = law.mean_trajectory();
            peaks.push(mean.iter().enumerate().map(|(i, x)| schedule.control(i, x)[0].abs()).fold(0.0, f64::max));
            laws.push(law);
        }
        let tally = stochreg::simulate(&laws, &mc)?;
        let n = tally.samples;
        let count = laws.len();
        let det_p = stochreg::wilson(tally.loops[0].hits, n, 0.95)?;
        s.ours(
            &format!("ch4.fig14.{tag}.deterministic_probability"),
            &format!("P(enter manifold), deterministic schedule, {label}"),
            "1",
            det_p.estimate,
            &format!(
                "95% interval [{:.3}, {:.3}]; switch t1 = {:.3} s, noise-free intercept at {:.3} s.",
                det_p.lower, det_p.upper, det.switch_times[1][1], det.final_time
            ),
        );
        let mut rows = Vec::new();
        let (mut better, mut better_admissible, mut worse, mut worse_admissible) = (0, 0, 0, 0);
        let mut points = vec![];
        for (i, k) in K_GRID.iter().enumerate() {
            let j = i + 1;
            let p = stochreg::wilson(tally.loops[j].hits, n, 0.95)?;
            let both = tally.both_hits[j * count];
            let diff =
                stochreg::paired_difference(both, tally.loops[j].hits - both, tally.loops[0].hits - both, n, 0.95)?;
            let admissible = peaks[i] <= model.limits().alpha_rate();
            if diff.lower > 0.0 {
                better += 1;
                better_admissible += usize::from(admissible);
            }
            if diff.upper < 0.0 {
                worse += 1;
                worse_admissible += usize::from(admissible);
            }
            points.push((k.log10(), p.estimate));
            rows.push(vec![
                label.to_string(),
                format!("{k:e}"),
                format!("{:.4}", peaks[i]),
                if admissible { "yes".into() } else { "no".into() },
                format!("{:.3} [{:.3}, {:.3}]", p.estimate, p.lower, p.upper),
                format!("{:+.3} [{:+.3}, {:+.3}]", diff.estimate, diff.lower, diff.upper),
            ]);
        }
        s.table(
            &[
                "target",
                "K",
                "noise-free peak |u2| (rad/s)",
                "within 0.05 rad/s",
                "P(enter), 95% interval",
                "P_K - P_deterministic, 95% interval",
            ],
            rows,
        );
        s.ours(
            &format!("ch4.fig14.{tag}.riccati_better_count"),
            &format!("K values whose Riccati control enters significantly more often, {label}"),
            "count",
            better as f64,
            &format!(
                "Of {} K; {better_admissible} of them with admissible noise-free controls (|u2| <= 0.05 rad/s). The \
                 chapter's conclusion (the deterministic control is as good) fails wherever this counts.",
                K_GRID.len()
            ),
        );
        admissible_never_better &= better_admissible == 0;
        let cov = covariances(&laws[0])?;
        let at = ((THESIS_INTERCEPT_TIME / dt).round() as usize).min(cov.len() - 1);
        summary.push(format!(
            "{label}: deterministic P = {:.3} (gust spread at 4.5 s under it: {:.0} ft, {:.0} ft/s); Riccati controls \
             significantly better for {better} of {} K, {better_admissible} of them admissible; significantly worse \
             for {worse} ({worse_admissible} admissible)",
            det_p.estimate,
            cov[at][(0, 0)].sqrt(),
            cov[at][(1, 1)].sqrt(),
            K_GRID.len()
        ));
        prob_series.push(Series::line(&format!("Riccati u_K, {label}"), points, color));
        prob_series.push(Series::dashed(
            &format!("deterministic, {label} ({:.3})", det_p.estimate),
            vec![(K_GRID[0].log10(), det_p.estimate), (K_GRID[K_GRID.len() - 1].log10(), det_p.estimate)],
            color,
        ));
        if motion == TargetMotion::Fixed {
            // Figure 14: the deterministic mean path in the relative plane, its
            // 2-sigma spread at closest approach, the manifold, and two Riccati paths.
            let mean = laws[0].mean_trajectory();
            let cov = covariances(&laws[0])?;
            let (closest, _) = mean
                .iter()
                .enumerate()
                .map(|(i, x)| (i, manifold_distance(&config, x)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .context("empty trajectory")?;
            let (sx, sv) = (cov[closest][(0, 0)].sqrt(), cov[closest][(1, 1)].sqrt());
            let rho = cov[closest][(0, 1)] / (sx * sv);
            let ellipse = |ax: f64, bv: f64, cx: f64, cv: f64, r: f64| -> Vec<(f64, f64)> {
                (0..=100)
                    .map(|i| {
                        let t = std::f64::consts::TAU * i as f64 / 100.0;
                        // Correlated ellipse of the 2-sigma level: x = ax cos, v = bv (r cos + sqrt(1 - r^2) sin).
                        (cx + ax * t.cos(), cv + bv * (r * t.cos() + (1.0 - r * r).max(0.0).sqrt() * t.sin()))
                    })
                    .collect()
            };
            fig14.push(Series::line("deterministic (mean path)", mean.iter().map(|x| (x[0], x[1])).collect(), 7));
            for (idx, color) in [(1usize, 1usize), (4, 3)] {
                let m = laws[idx].mean_trajectory();
                fig14.push(Series::dashed(
                    &format!("Riccati K = {:e} (mean path)", K_GRID[idx - 1]),
                    m.iter().map(|x| (x[0], x[1])).collect(),
                    color,
                ));
            }
            fig14.push(Series::line("target manifold", ellipse(a_ft, b_fps, 0.0, 0.0, 0.0), 2));
            fig14.push(Series::dashed(
                &format!("2-sigma spread at {:.2} s", closest as f64 * dt),
                ellipse(2.0 * sx, 2.0 * sv, mean[closest][0], mean[closest][1], rho),
                4,
            ));
        }
    }
    s.text(format!(
        "**The chapter's conclusion tested.** {}. {} The Riccati class trades the distance to the target against \
         control energy rather than aiming at the manifold. These are statements about our choice of noise, manifold \
         and horizon, which the thesis does not give.",
        summary.join("; "),
        if admissible_never_better {
            "No admissible Riccati control (noise-free peak |u2| <= 0.05 rad/s) enters significantly more often than \
             the deterministic minimum-time schedule, in either reading: this supports the chapter's conclusion; only \
             gains whose command exceeds the limit many times over beat it."
        } else {
            "Some admissible Riccati control enters significantly more often than the deterministic schedule: the \
             chapter's conclusion fails there."
        }
    ));
    let mut lp = plot::LinePlot::new("Probability of entering the target manifold", "log10 K", "P(enter)");
    lp.series = prob_series;
    lp.y_range = Some((-0.02, 1.02));
    lp.legend = SeriesLabelPosition::LowerRight;
    s.figure(
        "ch4-fig14-probability",
        &format!(
            "Probability of entering the target manifold (ellipse {a_ft} ft by {b_fps} ft/s) within {horizon} s under \
             a gust of intensity {gust} ft^2/s^3: the Riccati controls u_K against K (solid) and the deterministic \
             chapter-class schedule (dashed), for the fixed-point and the moving-target readings; {MC_SAMPLES} \
             common-random-number samples (95% intervals in the tables)."
        ),
        plot::lines(&lp)?,
    );
    let mut lp = plot::LinePlot::new(
        "Figure 14: the stochastic minimum-time trajectory",
        "e_x = x - 2600 (ft)",
        "e_v = vx - 310 (ft/s)",
    );
    lp.series = fig14;
    lp.x_range = Some((-2700.0, 300.0));
    lp.legend = SeriesLabelPosition::UpperRight;
    s.figure(
        "fig14",
        "Figure 14. The target-relative x-plane (fixed-point reading): the deterministic minimum-time (chapter-class) \
         mean path (heavy), its 2-sigma spread under the gust where it passes closest to the target point, the target \
         manifold about z, and the mean paths of two Riccati controls.",
        plot::lines(&lp)?,
    );
    Ok(())
}

fn round3(v: &[f64]) -> Vec<f64> {
    v.iter().map(|t| (t * 1000.0).round() / 1000.0).collect()
}
