//! Chapter II: the minimum-time deterministic model: Figures 4-7, the
//! numerical example and its self-consistency, and a well-posed intercept.

use anyhow::{Result, anyhow};
use mintime::{
    Bang, DerivativeReading, Dynamics, FinalTimeReading, InputChannel, InterceptConfig, MinTimeConfig, PitchPlant,
    SampledTarget, Schedule, SwitchConfig, SwitchingProblem, Target, TerminalTarget, ThesisConfig, ThesisIntercept,
    ode_target,
};
use nalgebra::{SMatrix, Vector2};
use plotters::prelude::SeriesLabelPosition;

use crate::plot::{LinePlot, Series, lines};
use crate::report::{Context, Section, fmt_num};

/// RK4 step of the thesis's example, in seconds.
const THESIS_STEP: f64 = 0.1;

/// Builds this chapter's section of the report.
pub(crate) fn run(ctx: &Context) -> Result<Section> {
    let mut s = Section::new("ch2", "Chapter II: the minimum-time deterministic model");
    s.text(
        "`mintime` solves the bounded pitch plant J theta'' + B theta' = T, Tmin <= T <= Tmax (Eq. 2.1) with the \
         closed-form arcs of Eqs. 2.8-2.10 (through phi functions, exact at B = 0). Readings: (1) Eq. 2.8's third \
         term is (J/B^2)(e^{-B(t-t0)/J} - 1) u, not the printed (J/B^2) e^{-B(t-t0)/J} u (see the `lti` section). \
         (2) Pontryagin's costate lambda_2 = lambda_1/a + c e^{a t} changes sign at most once, so the time-optimal \
         control to a fixed point is bang-bang with at most one switch for any bounds Tmin < Tmax; both sequences \
         are solved exactly (a monotone 1-D root in the first-arc duration on each side of zero switch rate) and the \
         faster kept. (3) For a moving target, `earliest_intercept` scans the final time with a rate-bound \
         certificate (distance from the target to the attacker's convex reachable set, bounded below through the \
         support function) and refines the entry time on a closed-form membership gap; the thesis's Taylor \
         iteration (Eq. 2.11) is reproduced separately with the readings named below.",
    );
    let bar = ctx.progress(5, "ch2: figures and example");
    figure_4(&mut s)?;
    bar.inc(1);
    figure_5(&mut s)?;
    bar.inc(1);
    figure_6(&mut s)?;
    bar.inc(1);
    printed_example(&mut s)?;
    bar.inc(1);
    well_posed(&mut s)?;
    bar.finish_and_clear();
    Ok(s)
}

fn phase_plot(title: &str) -> LinePlot {
    let mut plot = LinePlot::new(title, "x1 = theta (rad)", "x2 = theta' (rad/s)");
    plot.legend = SeriesLabelPosition::LowerRight;
    plot
}

fn points(path: &[Vector2<f64>]) -> Vec<(f64, f64)> {
    path.iter().map(|x| (x[0], x[1])).collect()
}

/// `samples` + 1 states along an arc of `bang` from `x0` lasting `duration`.
fn arc_path(plant: &PitchPlant, x0: &Vector2<f64>, bang: Bang, duration: f64, samples: usize) -> Vec<Vector2<f64>> {
    (0..=samples).map(|k| plant.arc(x0, bang, duration * k as f64 / samples as f64)).collect()
}

/// The one-switch path from `x0`: `first` for `switch_after`, then the other extreme until `duration`.
fn one_switch_path(
    plant: &PitchPlant,
    x0: &Vector2<f64>,
    first: Bang,
    switch_after: f64,
    duration: f64,
) -> Vec<Vector2<f64>> {
    let n = 200;
    (0..=n).map(|k| plant.one_switch(x0, first, switch_after, duration * k as f64 / n as f64)).collect()
}

/// Families of Tmax arcs (rate rising from `low`) and Tmin arcs (rate falling from `high`).
fn families(plant: &PitchPlant, starts: &[f64], low: f64, high: f64, duration: f64) -> Vec<Series> {
    let mut out = Vec::new();
    for (k, &c) in starts.iter().enumerate() {
        let label = if k == 0 { "u = Tmax" } else { "" };
        out.push(Series::line(label, points(&arc_path(plant, &Vector2::new(c, low), Bang::Max, duration, 120)), 0));
    }
    for (k, &c) in starts.iter().enumerate() {
        let label = if k == 0 { "u = Tmin" } else { "" };
        out.push(Series::dashed(label, points(&arc_path(plant, &Vector2::new(c, high), Bang::Min, duration, 120)), 1));
    }
    out
}

fn switching_curve_series(plant: &PitchPlant, target: &Vector2<f64>, span: f64, label: &str) -> Result<Vec<Series>> {
    let [up, down] = plant.switching_curve(target, span, 200)?;
    Ok(vec![Series::line(label, points(&up), 7), Series::line("", points(&down), 7)])
}

fn figure_4(s: &mut Section) -> Result<()> {
    let plant = PitchPlant::new(1.0, 0.0, -1.0, 1.0)?;
    // Parabolas x1 = +-x2^2/2 + c: start at rate -+3 and run 6 s to rate +-3.
    let starts: Vec<f64> = (-4..=4).map(|c| f64::from(c) + 4.5).collect();
    let mut plot = phase_plot("Figure 4: B = 0, J = 1, |T| <= 1");
    plot.series = families(&plant, &starts, -3.0, 3.0, 6.0);
    let starts_min: Vec<f64> = starts.iter().map(|c| c - 9.0).collect();
    plot.series.truncate(starts.len());
    plot.series.extend(families(&plant, &starts_min, -3.0, 3.0, 6.0).into_iter().skip(starts.len()));
    plot.series.extend(switching_curve_series(&plant, &Vector2::zeros(), 3.0, "switching curve to the origin")?);
    plot.x_range = Some((-8.0, 8.0));
    plot.y_range = Some((-3.2, 3.2));
    s.figure(
        "fig04",
        "Figure 4. Trajectories under u = Tmax (solid, traversed upward) and u = Tmin (dashed, traversed downward) \
         for B = 0, J = 1, with the switching curve x1 = -x2|x2|/2 through the origin (angle in rad, rate in rad/s).",
        lines(&plot)?,
    );
    Ok(())
}

fn figure_5(s: &mut Section) -> Result<()> {
    let plant = PitchPlant::new(1.0, 0.0, -1.0, 1.0)?;
    let (x0, xf) = (Vector2::new(2.0, -1.0), Vector2::new(3.0, 0.0));
    let sol = plant.min_time(&x0, &xf, &MinTimeConfig::default())?;
    let (t1, tf) = (1.0 + 1.5f64.sqrt(), 1.0 + 2.0 * 1.5f64.sqrt());
    s.ours(
        "ch2.fig5.switch_time",
        "switch time t1, Figure 5 (Tmax then Tmin)",
        "s",
        sol.switch_after,
        &format!(
            "the thesis draws the path but prints no number; closed form 1 + sqrt(1.5) = {}; |ours - closed form| = {:.1e}",
            fmt_num(t1),
            (sol.switch_after - t1).abs()
        ),
    );
    s.ours(
        "ch2.fig5.final_time",
        "minimum time tf, Figure 5",
        "s",
        sol.duration,
        &format!(
            "closed form 1 + 2 sqrt(1.5) = {}; |ours - closed form| = {:.1e}",
            fmt_num(tf),
            (sol.duration - tf).abs()
        ),
    );
    let mut plot = phase_plot("Figure 5: optimal path from (2, -1) to (3, 0), B = 0, J = 1");
    plot.series.push(Series::line(
        "u = Tmax to t1",
        points(&arc_path(&plant, &x0, Bang::Max, sol.switch_after, 100)),
        0,
    ));
    plot.series.push(Series::line(
        "u = Tmin to tf",
        points(&arc_path(&plant, &sol.switch_state, Bang::Min, sol.coast(), 100)),
        1,
    ));
    plot.series.extend(switching_curve_series(&plant, &xf, 2.5, "switching curve to (3, 0)")?);
    plot.series.push(Series::points(
        "start, switch, target",
        vec![(x0[0], x0[1]), (sol.switch_state[0], sol.switch_state[1]), (xf[0], xf[1])],
        3,
    ));
    s.figure(
        "fig05",
        "Figure 5. The time-optimal path from (2, -1) to (3, 0) for B = 0, J = 1, |T| <= 1: Tmax until \
         t1 = 1 + sqrt(1.5) s, then Tmin until tf = 1 + 2 sqrt(1.5) s, switching on the curve through the target.",
        lines(&plot)?,
    );
    Ok(())
}

fn figure_6(s: &mut Section) -> Result<()> {
    let plant = PitchPlant::new(1.0, 1.0, -1.0, 1.0)?;
    let starts: Vec<f64> = (-4..=4).map(f64::from).collect();
    let fam = families(&plant, &starts, -2.0, 2.0, 6.0);
    let (max_family, min_family) = fam.split_at(starts.len());
    for (id, title, series, caption) in [
        (
            "fig06a",
            "Figure 6(a): u = Tmax = 1, J = B = 1",
            max_family.to_vec(),
            "u = Tmax = 1 (Eq. 2.9): every rate tends to the terminal rate Tmax/B = 1 rad/s",
        ),
        (
            "fig06b",
            "Figure 6(b): u = Tmin = -1, J = B = 1",
            min_family.to_vec(),
            "u = Tmin = -1 (Eq. 2.10): every rate tends to Tmin/B = -1 rad/s",
        ),
    ] {
        let mut plot = phase_plot(title);
        plot.series = series;
        plot.x_range = Some((-6.0, 10.0));
        plot.y_range = Some((-2.2, 2.2));
        s.figure(
            id,
            &format!("Figure {}. Trajectories from initial states (c, -+2), c = -4..4 rad, under {caption}.", &id[3..]),
            lines(&plot)?,
        );
    }
    let (x0, xf) = (Vector2::new(0.0, 0.0), Vector2::new(3.0, 0.0));
    let sol = plant.min_time(&x0, &xf, &MinTimeConfig::default())?;
    let mut plot = phase_plot("Figure 6(c): optimal path from (0, 0) to (3, 0), J = B = 1");
    plot.series = fam.clone();
    plot.series.extend(switching_curve_series(&plant, &xf, 4.0, "switching curve to (3, 0)")?);
    plot.series.push(Series::line(
        "optimal path",
        points(&one_switch_path(&plant, &x0, sol.first, sol.switch_after, sol.duration)),
        2,
    ));
    plot.x_range = Some((-6.0, 10.0));
    plot.y_range = Some((-2.2, 2.2));
    s.figure(
        "fig06c",
        &format!(
            "Figure 6(c). Both families of Figure 6(a, b) with the switching curve through the target (3, 0) and the \
             optimal path from (0, 0): Tmax for {} s, then Tmin until {} s.",
            fmt_num(sol.switch_after),
            fmt_num(sol.duration)
        ),
        lines(&plot)?,
    );
    s.ours(
        "ch2.fig6c.switch_time",
        "switch time, (0, 0) to (3, 0), J = B = 1",
        "s",
        sol.switch_after,
        "Figure 6(c) draws such a path without numbers",
    );
    s.ours("ch2.fig6c.final_time", "minimum time, (0, 0) to (3, 0), J = B = 1", "s", sol.duration, "");
    Ok(())
}

/// The thesis's target ODE: y1' = -y1 + 5, y2' = -2 y2^2 + 24 y2 - 70.
fn thesis_target_rhs(_t: f64, y: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-y[0] + 5.0, -2.0 * y[1] * y[1] + 24.0 * y[1] - 70.0)
}

/// Table rows of every reading, and the successful results by reading name.
type Readings = (Vec<Vec<String>>, Vec<(String, ThesisIntercept)>);

fn readings_table<T: Target>(plant: &PitchPlant, target: &T, horizon: f64, step: f64) -> Result<Readings> {
    let mut rows = Vec::new();
    let mut kept = Vec::new();
    for derivative in [DerivativeReading::AsPrinted, DerivativeReading::PrintedPartials, DerivativeReading::Corrected] {
        for final_time in [FinalTimeReading::GridMinimum, FinalTimeReading::FirstBelow(0.0013)] {
            let config = ThesisConfig::new(step, horizon, 50, derivative, final_time)?;
            let name = format!("{derivative:?}, {final_time:?}");
            match plant.thesis_intercept(0.0, &Vector2::zeros(), target, &config) {
                Ok(r) => {
                    let c = r.chosen;
                    rows.push(vec![
                        name.clone(),
                        fmt_num(c.switch_time),
                        fmt_num(c.final_time - c.switch_time),
                        fmt_num(c.final_time),
                        format!("{:.4e}", c.performance),
                        format!("{:?}", c.stop),
                    ]);
                    kept.push((name, r));
                }
                Err(e) => rows.push(vec![name, "-".into(), "-".into(), "-".into(), "-".into(), format!("{e}")]),
            }
        }
    }
    Ok((rows, kept))
}

const READINGS_HEADER: [&str; 6] =
    ["dP/dt1 reading, final-time reading", "t1 (s)", "tf - t1 (s)", "tf (s)", "P (Eq. 2.11)", "stopped"];

fn printed_example(s: &mut Section) -> Result<()> {
    let plant = PitchPlant::new(1.0, 1.0, -1.0, 1.0)?;
    s.text(
        "**Numerical example.** J = B = 1, Tmax = 1, Tmin = -1, x(0) = (0, 0), target y1' = -y1 + 5, \
         y2' = -2 y2^2 + 24 y2 - 70 by RK4 with step 0.1 s; the thesis reports t1 = 7.38 s, 2.8 s from the switch \
         to intercept, P = 0.0013, and gives no initial target state. Readings of the iteration: the printed \
         dP/dt1 uses dx1/dt1 in both terms (`AsPrinted`); with each printed partial in its own term \
         (`PrintedPartials`); and the exact Phi(t2 - t1) b (u_a - u_b) (`Corrected`). The printed dx1/dt1 differs \
         from the exact one by (1/B - 1)(e^{-a(t1-t0)} + e^{-a(t2-t1)}), so for this plant (B = 1) \
         `PrintedPartials` and `Corrected` coincide; the duplicated dx1/dt1 does matter. The thesis does not say \
         how tf is chosen: we scan tf on the RK4 grid (warm-starting t1) and take either the grid minimum of P \
         (`GridMinimum`) or the first tf with P <= 0.0013 (`FirstBelow`); each inner iteration stops when a \
         Taylor step no longer lowers P (\"until P(t) is minimized\").",
    );
    // Self-consistency: the attacker's rate never reaches 1 in magnitude.
    let (t1, coast) = (7.38, 2.8);
    let tf = t1 + coast;
    let x_tf = plant.one_switch(&Vector2::zeros(), Bang::Max, t1, tf);
    let rate_bound = 1.0 - (-tf).exp();
    // y2 = 5 - 2/(K e^{-4t} - 1) with K = 1 + 2/(5 - y2(0)) for y2(0) < 5 (exact solution).
    let k_needed = (4.0 * tf).exp() * (1.0 + 2.0 / (5.0 - x_tf[1]));
    let offset_needed = 2.0 / (k_needed - 1.0);
    let y1_needed = 5.0 + (x_tf[0] - 5.0) * tf.exp();
    let ulp_below_5 = 5.0 - f64::from_bits(5f64.to_bits() - 1);
    let (latest_crossing, latest_offset) = latest_band_crossing()?;
    s.text(format!(
        "**Is the printed example self-consistent?** An intercept needs x2(tf) = y2(tf). The attacker's rate obeys \
         |x2(t)| <= 1 - e^{{-t}} < 1 rad/s (terminal rate Tmax/B = 1). The target's rate equation \
         y2' = -2 (y2 - 5)(y2 - 7) has rest points 5 (unstable) and 7 (stable): from y2(0) >= 5 the rate stays >= 5 \
         forever, so P >= (5 - 1)^2 = 16 for every control and final time; from y2(0) < 5 it falls through the band \
         (-1, 1) in about 0.03 s (|y2'| >= 48 there) and blows up in finite time, at t = ln(1 + 2/(5 - y2(0)))/4. \
         With the thesis's t1 = 7.38 s and tf = 10.18 s the attacker ends at x = ({}, {}); matching it exactly needs \
         5 - y2(0) = {:.3e} (exact solution), far below the spacing {:.3e} of doubles just under 5, and \
         y1(0) = {} rad (from y1 = 5 + (y1(0) - 5) e^{{-t}}). In double-precision RK4 (step 0.1 s) over every \
         y2(0) = 5 - 2^k ulp, the latest time the target's rate falls below 1 rad/s is {} s (5 - y2(0) = {:.3e}); \
         closer to 5 the rounding of -2 y2^2 + 24 y2 - 70 keeps it at 5. So no representable initial state \
         reproduces an intercept near 10.2 s, and no initial state gives P = 0.0013 with a target that exists \
         that long: the printed example is not self-consistent. Below we run it from y(0) = (0, 5) (the target \
         level with the attacker, at the rest point of its rate).",
        fmt_num(x_tf[0]),
        fmt_num(x_tf[1]),
        offset_needed,
        ulp_below_5,
        fmt_num(y1_needed),
        fmt_num(latest_crossing),
        latest_offset,
    ));
    s.ours(
        "ch2.example.required_rate_offset",
        "5 - y2(0) needed for y2(10.18) = x2(10.18)",
        "rad/s",
        offset_needed,
        "exact solution of the rate ODE; not representable in double precision",
    );
    s.ours(
        "ch2.example.required_angle",
        "y1(0) needed for y1(10.18) = x1(10.18)",
        "rad",
        y1_needed,
        "physically meaningless",
    );
    s.ours(
        "ch2.example.latest_band_crossing",
        "latest time the RK4 target rate drops below 1 rad/s, any double y2(0) < 5",
        "s",
        latest_crossing,
        "before the thesis's 10.18 s intercept",
    );
    s.ours("ch2.example.attacker_rate_bound", "largest attacker rate by 10.18 s, 1 - e^{-t}", "rad/s", rate_bound, "");

    let horizon = 20.0;
    let target = ode_target(
        thesis_target_rhs,
        0.0,
        Vector2::new(0.0, 5.0),
        THESIS_STEP,
        (horizon / THESIS_STEP).round() as usize,
    )?;
    let (rows, kept) = readings_table(&plant, &target, horizon, THESIS_STEP)?;
    s.table(&READINGS_HEADER, rows);
    let faithful = kept
        .iter()
        .find(|(n, _)| n.starts_with("AsPrinted, GridMinimum"))
        .map(|(_, r)| r.clone())
        .ok_or_else(|| anyhow!("the as-printed grid-minimum reading failed"))?;
    let c = faithful.chosen;
    let why = "target from y(0) = (0, 5), AsPrinted dP/dt1, GridMinimum final time; the thesis's numbers cannot \
               arise from any target state (see the self-consistency computation): P >= 16 whenever the target \
               rate starts at or above 5";
    s.compare("ch2.example.switch_time", "switch time t1, numerical example", "s", 7.38, c.switch_time, 0.01, why);
    s.compare(
        "ch2.example.coast_time",
        "time from the switch to intercept, numerical example",
        "s",
        2.8,
        c.final_time - c.switch_time,
        0.05,
        why,
    );
    s.compare(
        "ch2.example.miss",
        "performance index P at the end (Eq. 2.11), numerical example",
        "rad^2 + (rad/s)^2",
        0.0013,
        c.performance,
        0.0001,
        why,
    );
    let robust = plant.earliest_intercept(0.0, &Vector2::zeros(), &target, &InterceptConfig::new(horizon)?);
    let closest = match robust {
        Err(mintime::Error::NoIntercept { closest_distance, .. }) => closest_distance,
        Ok(hit) => return Err(anyhow!("unexpected intercept of the printed target: {hit:?}")),
        Err(e) => return Err(e.into()),
    };
    s.ours(
        "ch2.example.robust_closest_distance",
        "robust solver on the printed target: no intercept in 20 s; smallest distance bound to the reachable set at the scanned times",
        "rad, rad/s (Euclidean)",
        closest,
        "NoIntercept: the target's rate 5 stays outside the attacker's band |x2| < 1",
    );

    let mut plot = phase_plot("Figure 7: printed example, target from (0, 5)");
    plot.legend = SeriesLabelPosition::UpperLeft;
    let target_path: Vec<(f64, f64)> = target.states().iter().map(|y| (y[0], y[1])).collect();
    plot.series.push(Series::line("target y(t), 0-20 s", target_path, 1));
    plot.series.push(Series::line(
        "attacker, thesis iteration",
        points(&one_switch_path(&plant, &Vector2::zeros(), Bang::Max, c.switch_time, c.final_time)),
        0,
    ));
    plot.series.push(Series::dashed("attacker rate limits +-Tmax/B", vec![(-1.0, 1.0), (8.0, 1.0)], 7));
    plot.series.push(Series::dashed("", vec![(-1.0, -1.0), (8.0, -1.0)], 7));
    plot.x_range = Some((-1.0, 8.0));
    plot.y_range = Some((-1.5, 5.5));
    s.figure(
        "fig07",
        "Figure 7. The printed example run from target state y(0) = (0, 5): the target (rate fixed at 5 rad/s, angle \
         rising to 5 rad) and the attacker's path from the thesis's iteration (as-printed dP/dt1, grid minimum of P); \
         the attacker's rate cannot leave the band |x2| < 1 rad/s, so the phase-plane paths never meet.",
        lines(&plot)?,
    );
    Ok(())
}

/// The latest RK4 (0.1 s) time at which the rate falls below 1 rad/s over y2(0) = 5 - 2^k ulp, and that offset.
fn latest_band_crossing() -> Result<(f64, f64)> {
    let mut latest = (0.0, 0.0);
    for k in 0..52u32 {
        let y20 = f64::from_bits(5f64.to_bits() - (1u64 << k));
        let mut y = Vector2::new(0.0, y20);
        let mut rhs = thesis_target_rhs;
        for step in 1..=300 {
            y = lti::rk4_step(&mut rhs, THESIS_STEP * f64::from(step - 1), &y, THESIS_STEP);
            if !y[1].is_finite() {
                break;
            }
            if y[1] < 1.0 {
                let t = THESIS_STEP * f64::from(step);
                if t > latest.0 {
                    latest = (t, 5.0 - y20);
                }
                break;
            }
        }
    }
    if latest.0 == 0.0 {
        return Err(anyhow!("no RK4 target rate crossed 1 rad/s"));
    }
    Ok(latest)
}

/// The well-posed target: y1' = y2, y2' = -y2 + 0.6 cos(0.4 t), y(0) = (2, 0.3).
fn well_posed_rhs(t: f64, y: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(y[1], -y[1] + 0.6 * (0.4 * t).cos())
}

fn well_posed(s: &mut Section) -> Result<()> {
    let plant = PitchPlant::new(1.0, 1.0, -1.0, 1.0)?;
    let horizon = 30.0;
    let target =
        ode_target(well_posed_rhs, 0.0, Vector2::new(2.0, 0.3), THESIS_STEP, (horizon / THESIS_STEP).round() as usize)?;
    s.text(
        "**A well-posed target.** Same attacker (J = B = 1, |T| <= 1, x(0) = (0, 0)); the target is a slower \
         pitching aircraft with consistent kinematics, y1' = y2, y2' = -y2 + 0.6 cos(0.4 t), y(0) = (2 rad, \
         0.3 rad/s), integrated by RK4 with step 0.1 s and interpolated by cubic Hermite polynomials. The robust \
         solver certifies the earliest intercept; the thesis's iteration on the 0.1 s grid stops at a grid final \
         time near it with P > 0, because an exact one-switch intercept happens only when the target crosses the \
         boundary of the reachable set, generally between grid points (this is one plausible source of the thesis's \
         nonzero P = 0.0013).",
    );
    let hit = plant.earliest_intercept(0.0, &Vector2::zeros(), &target, &InterceptConfig::new(horizon)?)?;
    s.ours(
        "ch2.wellposed.switch_time",
        "earliest intercept: switch time t1 (Tmax first)",
        "s",
        hit.switch_time,
        "robust solver",
    );
    s.ours("ch2.wellposed.final_time", "earliest intercept: final time tf", "s", hit.final_time, "");
    s.ours(
        "ch2.wellposed.miss",
        "earliest intercept: |x(tf) - y(tf)|",
        "rad, rad/s (Euclidean)",
        hit.miss,
        "the scan stops once the target is within 1e-9 (1 + |y|) of the reachable set and the boundary point with its rate meets it as closely",
    );
    s.ours(
        "ch2.wellposed.uncertified",
        "total length of scan probes without a certificate",
        "s",
        hit.uncertified,
        "0 means every final time before tf is certified free of intercepts",
    );
    let (rows, kept) = readings_table(&plant, &target, horizon, THESIS_STEP)?;
    s.table(&READINGS_HEADER, rows);
    let faithful = kept
        .iter()
        .find(|(n, _)| n.starts_with("AsPrinted, GridMinimum"))
        .map(|(_, r)| r.chosen)
        .ok_or_else(|| anyhow!("the as-printed grid-minimum reading failed"))?;
    let corrected = kept
        .iter()
        .find(|(n, _)| n.starts_with("Corrected, GridMinimum"))
        .map(|(_, r)| r.chosen)
        .ok_or_else(|| anyhow!("the corrected grid-minimum reading failed"))?;
    s.ours(
        "ch2.wellposed.thesis_switch_time",
        "thesis iteration (AsPrinted, GridMinimum): t1",
        "s",
        faithful.switch_time,
        "",
    );
    s.ours(
        "ch2.wellposed.thesis_final_time",
        "thesis iteration (AsPrinted, GridMinimum): tf",
        "s",
        faithful.final_time,
        "",
    );
    s.ours(
        "ch2.wellposed.thesis_miss",
        "thesis iteration (AsPrinted, GridMinimum): P",
        "rad^2 + (rad/s)^2",
        faithful.performance,
        "",
    );
    let floor = min_over_switch(&plant, &target, faithful.final_time);
    s.ours(
        "ch2.wellposed.corrected_miss",
        "thesis iteration (Corrected, GridMinimum): P",
        "rad^2 + (rad/s)^2",
        corrected.performance,
        "the Taylor step -P/(dP/dt1) aims at a zero of P, which does not exist at a grid tf before the entry, so \
         it overshoots the minimum over t1 and the stopping rule halts it; which reading stops lower is chance",
    );
    s.ours(
        "ch2.wellposed.grid_floor",
        "smallest P over all t1 at the thesis iteration's grid tf (dense scan)",
        "rad^2 + (rad/s)^2",
        floor,
        "the floor any iteration on t1 could reach at that tf",
    );

    // Several switches cannot beat the earliest intercept: start the multi-switch optimizer there.
    let multi = multi_switch_check(&plant, &target, &hit)?;
    s.ours(
        "ch2.wellposed.multi_switch_final_time",
        "multi-switch optimizer (3 switches) started from the one-switch intercept: tf",
        "s",
        multi,
        "equal to the one-switch earliest intercept: no admissible control intercepts earlier",
    );

    let mut plot = phase_plot("Well-posed target: earliest intercept, J = B = 1");
    plot.legend = SeriesLabelPosition::UpperLeft;
    let path: Vec<(f64, f64)> =
        target.states().iter().take(((hit.final_time + 1.0) / THESIS_STEP) as usize).map(|y| (y[0], y[1])).collect();
    plot.series.push(Series::line("target y(t)", path, 1));
    plot.series.push(Series::line(
        "attacker, robust earliest intercept",
        points(&one_switch_path(&plant, &Vector2::zeros(), hit.first, hit.switch_time, hit.final_time)),
        0,
    ));
    plot.series.push(Series::dashed(
        "attacker, thesis iteration (0.1 s grid)",
        points(&one_switch_path(&plant, &Vector2::zeros(), Bang::Max, faithful.switch_time, faithful.final_time)),
        2,
    ));
    let y = target.state(hit.final_time);
    plot.series.push(Series::points("intercept", vec![(y[0], y[1])], 3));
    s.figure(
        "ch2_wellposed",
        &format!(
            "Well-posed target (ours): the attacker (Tmax until {} s, then Tmin) meets the target's angle and rate at \
             {} s; the thesis's iteration on the 0.1 s grid ends at tf = {} s with P = {:.2e}.",
            fmt_num(hit.switch_time),
            fmt_num(hit.final_time),
            fmt_num(faithful.final_time),
            faithful.performance
        ),
        lines(&plot)?,
    );
    Ok(())
}

/// min over t1 in [0, tf] of P(t1) at the final time `tf`: a dense scan, then golden-section refinement.
fn min_over_switch(plant: &PitchPlant, target: &SampledTarget, tf: f64) -> f64 {
    let y = target.state(tf);
    let p = |t1: f64| (plant.one_switch(&Vector2::zeros(), Bang::Max, t1, tf) - y).norm_squared();
    let n = 2000;
    let h = tf / f64::from(n);
    let best = (0..=n).map(|k| h * f64::from(k)).min_by(|a, b| p(*a).total_cmp(&p(*b))).unwrap_or(0.0);
    let (mut a, mut b) = ((best - h).max(0.0), (best + h).min(tf));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if p(c) < p(d) { b = d } else { a = c }
    }
    p(0.5 * (a + b)).min(p(best))
}

fn multi_switch_check(plant: &PitchPlant, target: &SampledTarget, hit: &mintime::Intercept) -> Result<f64> {
    let moving = target.clone();
    let problem = SwitchingProblem::new(
        Dynamics::Linear(plant.model().state_space()),
        0.0,
        Vector2::zeros(),
        [InputChannel::bang_bang(-1.0, 1.0, hit.first == Bang::Max, 3)?],
        SMatrix::<f64, 2, 2>::identity(),
        TerminalTarget::moving(move |t| moving.state(t)),
    )?;
    // Two idle switches parked beyond tf.
    let start = Schedule::new([vec![hit.switch_time, hit.final_time, 1.0]], hit.final_time);
    let best = problem.minimize_time(&start, &SwitchConfig::default())?;
    Ok(best.schedule.final_time())
}
