//! Chapter III, further study: the exact probability of entering the target
//! set from the backward Kolmogorov equation (`stochreg::kolmogorov`), against
//! the Monte Carlo engine's continuous-time estimate, and J(u_K) without
//! sampling noise.

use anyhow::Result;
use nalgebra::Vector2;
use plotters::prelude::*;
use stochreg::kolmogorov::{HittingProblem, HittingSolution, PolarGridConfig, solve_hitting_probability};
use stochreg::{ControlSchedule, EnergyForm, EnergyMethod, Regulator, RiccatiMethod, chapter3, energy, solve_riccati};

use crate::plot::{LinePlot, Series, lines};
use crate::report::{Context, Section, fmt_num};

/// The start x(0) = (1, 1) of the worked example.
const X0: [f64; 2] = [1.0, 1.0];
/// Substeps per 0.1 s of the gain schedule: the same fine grid as the Monte
/// Carlo continuous-time estimate of `ch3.p_k60_continuous`.
const GAIN_SUBSTEPS: usize = 4;
/// Far boundary radius of the reported solution (its effect is measured below).
const FAR_RADIUS: f64 = 8.0;
/// Monte Carlo comparison: samples and seed (those of `ch3.p_k60_continuous`).
const MC_SAMPLES: u64 = 1_000_000;
const MC_SEED: u64 = 1969;

/// The grid of refinement `level`: cells `level` times the coarsest useful
/// grid; two time steps per interval of held gain at every level (the time
/// error is measured separately).
fn grid(level: usize, far_radius: f64, substeps: usize) -> PolarGridConfig {
    PolarGridConfig { radial_cells_to_point: 8 * level, angular_cells: 32 * level, far_radius, substeps }
}

/// The hitting problem of u_K with converged Riccati gains on the grid of
/// `reg`, held over each of its steps.
fn problem(reg: &Regulator<2, 1>, k: f64) -> Result<HittingProblem> {
    let sol = solve_riccati(reg, k, RiccatiMethod::CONVERGED)?;
    let schedule = ControlSchedule::riccati(reg, &sol);
    Ok(HittingProblem::from_schedule(reg, &schedule, &chapter3::target()?)?)
}

fn solve_at(p: &HittingProblem, config: &PolarGridConfig) -> Result<HittingSolution> {
    Ok(solve_hitting_probability(p, config, &Vector2::from(X0))?)
}

/// Builds the section.
pub(crate) fn run(ctx: &Context) -> Result<Section> {
    let mut s = Section::new("ch3", "Chapter III, further study: the exact probability from the Kolmogorov equation");
    s.text(
        "Chapter III estimates the probability term by Monte Carlo because \"no exact, closed-form solution is \
         presently known for the probability term, which is the solution to the Kolmogorov diffusion equation\", \
         and Chapter V recommends solving that equation. `stochreg::kolmogorov` solves it numerically: \
         u(x, t) = P{|x(s)| <= 0.3 for some s in [t, 3] | x(t) = x} for the closed loop of u_K with white noise \
         of intensity W = I (the reading of Eq. 3.3 used throughout Chapter III), u = 1 on the target disk \
         (r rho0 = 0.1 x 3), u(x, 3) = 0 outside it and u = 0 on a far circle. The equation is written in \
         log-polar coordinates, where the target circle is a grid line, discretized by second-order finite \
         differences (first-order upwind where the cell Péclet number exceeds 2), and stepped backward by \
         Crank-Nicolson with Rannacher start-up, one sparse LU (`faer`) per interval of held gain. The gains are \
         the converged Riccati gains held over steps of 0.025 s, the same closed loop as the Monte Carlo \
         continuous-time estimate `ch3.p_k60_continuous`.",
    );
    s.text(
        "Oracles (unit tests of `stochreg::kolmogorov`): for Brownian motion (A = 0) the long-horizon solution in \
         an annulus is ln(R1/r)/ln(R1/R0), which the scheme reproduces to round-off; for x' = -0.5 x + w the \
         steady state is a quadrature in r and the error falls at second order; rotating an anisotropic problem \
         leaves the probability unchanged.",
    );
    let fine = chapter3::regulator(chapter3::THESIS_STEP)?.refined(GAIN_SUBSTEPS)?;
    let p60 = problem(&fine, 60.0)?;
    let bar = ctx.progress(7, "kolmogorov: convergence study");
    // Space refinement at two time steps per held-gain interval.
    let mut space = Vec::new();
    for level in [1usize, 2, 4] {
        let sol = solve_at(&p60, &grid(level, FAR_RADIUS, 2))?;
        space.push((level, sol.grid().shape(), sol.at_aligned_point()));
        bar.inc(1);
    }
    // Time refinement on the level-2 grid: 2, 4 and 8 steps per interval.
    let mut time = Vec::new();
    for substeps in [2usize, 4, 8] {
        time.push((substeps, solve_at(&p60, &grid(2, FAR_RADIUS, substeps))?.at_aligned_point()));
        bar.inc(1);
    }
    // Far-boundary effect on the level-2 grid.
    let far_near = solve_at(&p60, &grid(2, FAR_RADIUS / 2.0, 2))?.at_aligned_point();
    let far_far = solve_at(&p60, &grid(2, FAR_RADIUS * 2.0, 2))?.at_aligned_point();
    bar.finish_and_clear();

    let p_fine = space[2].2;
    let space_error = (space[2].2 - space[1].2).abs() / 3.0;
    let time_error = (time[2].1 - time[1].1).abs() / 3.0;
    let far_error = (far_far - space[1].2).abs();
    let estimated_error = space_error + time_error + far_error;
    s.text(
        "**Convergence at K = 60, x(0) = (1, 1).** Space: the radial and angular cells double together (two time \
         steps per 0.025 s interval). Time: the level-2 grid with 2, 4 and 8 time steps per interval. Far \
         boundary: radius 4, 8 and 16 on the level-2 grid. The estimated error of the reported value is the sum \
         of the Richardson estimates |P_h - P_2h|/3 (second order) of space and time and the change when the far \
         radius doubles.",
    );
    let mut rows: Vec<Vec<String>> = space
        .iter()
        .map(|(level, shape, p)| {
            vec![
                format!("space level {level}"),
                format!("{} x {}", shape.0, shape.1),
                "2".into(),
                fmt_num(FAR_RADIUS),
                format!("{p:.6}"),
            ]
        })
        .collect();
    for (substeps, p) in &time {
        rows.push(vec!["time".into(), "level 2".into(), format!("{substeps}"), fmt_num(FAR_RADIUS), format!("{p:.6}")]);
    }
    rows.push(vec![
        "far boundary".into(),
        "level 2".into(),
        "2".into(),
        fmt_num(FAR_RADIUS / 2.0),
        format!("{far_near:.6}"),
    ]);
    rows.push(vec![
        "far boundary".into(),
        "level 2".into(),
        "2".into(),
        fmt_num(FAR_RADIUS * 2.0),
        format!("{far_far:.6}"),
    ]);
    s.table(&["refinement", "radial x angular cells", "time steps per 0.025 s", "far radius", "P at (1, 1)"], rows);
    s.ours(
        "ch3.p_k60_kolmogorov",
        "P{enter |x| <= 0.3 at some t in [0, 3]} at K = 60 from the Kolmogorov equation",
        "1",
        p_fine,
        &format!(
            "level-4 grid; estimated error {:.1e} (space {:.1e}, time {:.1e}, far boundary {:.1e})",
            estimated_error, space_error, time_error, far_error
        ),
    );
    s.ours(
        "ch3.p_k60_kolmogorov_error",
        "estimated error of ch3.p_k60_kolmogorov",
        "1",
        estimated_error,
        "see the table",
    );

    // The Monte Carlo engine on the same closed loop, continuous-time estimate.
    let mc = chapter3::continuous_probability(60.0, GAIN_SUBSTEPS, MC_SAMPLES, MC_SEED)?;
    let inside = (p_fine - mc.estimate).abs() <= mc.half_width() + estimated_error;
    s.text(format!(
        "**Against Monte Carlo.** The engine's continuous-time estimate (exact scheme on the same 0.025 s gain \
         grid, Brownian-bridge corrected, N = {MC_SAMPLES}, seed {MC_SEED}) is {:.4} with 95% interval \
         [{:.4}, {:.4}]; the Kolmogorov value {:.4} {} that interval (widened by its own estimated error). \
         The grid-minimum probability of the thesis's scheme is much smaller (see `ch3.p_k60_thesis_grid`): with \
         unit noise intensity the state moves about 0.32 per 0.1 s step, the size of the target disk, so most \
         visits fall between grid points.",
        mc.estimate,
        mc.lower,
        mc.upper,
        p_fine,
        if inside { "lies within" } else { "lies OUTSIDE" }
    ));
    s.ours(
        "ch3.p_k60_kolmogorov_minus_mc",
        "Kolmogorov value minus the Monte Carlo continuous-time estimate",
        "1",
        p_fine - mc.estimate,
        &format!("Monte Carlo 95% half-width {:.4}", mc.half_width()),
    );

    // The figure of u(x, 0) over the plane.
    let field = solve_at(&p60, &grid(2, FAR_RADIUS, 2))?;
    s.figure(
        "kolmogorov_u0",
        "u(x, 0): probability of entering the target disk (radius 0.3, white) during [0, 3] s from each start, \
         K = 60, Kolmogorov equation; the cross marks x(0) = (1, 1) (ours; the thesis had no such figure).",
        heatmap(&field)?,
    );

    // The criterion bench's configuration (thesis grid, level 2, four steps per
    // interval) against level 4 on the same problem: its accuracy.
    let thesis_reg = chapter3::regulator(chapter3::THESIS_STEP)?;
    let thesis_p60 = problem(&thesis_reg, 60.0)?;
    let bench_value = solve_at(&thesis_p60, &grid(2, FAR_RADIUS, 4))?.at_aligned_point();
    let reference = solve_at(&thesis_p60, &grid(4, FAR_RADIUS, 4))?.at_aligned_point();
    s.ours(
        "ch3.kolmogorov.bench_config_error",
        "difference between the bench configuration (level 2) and level 4, thesis 0.1 s gain grid, K = 60",
        "1",
        (bench_value - reference).abs(),
        &format!(
            "the bench (`cargo bench -p stochreg --bench kolmogorov`) solves this problem at level 2: P = {bench_value:.5}; \
             level 4 gives {reference:.5}"
        ),
    );

    // J(u_K) against K with the exact probability, for the thesis's controller:
    // gains on the 0.1 s grid (converged Riccati values there) held over each step.
    let reg = thesis_reg;
    let j_of = |k: f64| -> Result<(f64, f64, f64)> {
        let p = solve_at(&problem(&reg, k)?, &grid(2, FAR_RADIUS, 4))?.at_aligned_point();
        let e = energy(&reg, k, EnergyMethod::Thesis)?.get(EnergyForm::KTimesV);
        Ok((p, e, p - e))
    };
    let mut curve = Vec::new();
    let bar = ctx.progress(18, "kolmogorov: J(u_K) against K");
    for i in 0..=10 {
        let k = 10f64.powf(-1.0 + 3.5 * f64::from(i) / 10.0);
        let (p, e, j) = j_of(k)?;
        curve.push((k, p, e, j));
        bar.inc(1);
    }
    // Golden-section search in log K around the best grid point.
    let best = curve.iter().enumerate().max_by(|a, b| a.1.3.total_cmp(&b.1.3)).map_or(0, |(i, _)| i);
    let (mut lo, mut hi) = (curve[best.saturating_sub(1)].0.ln(), curve[(best + 1).min(curve.len() - 1)].0.ln());
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    let mut a = hi - phi * (hi - lo);
    let mut b = lo + phi * (hi - lo);
    let (mut ja, mut jb) = (j_of(a.exp())?.2, j_of(b.exp())?.2);
    for _ in 0..6 {
        if ja >= jb {
            hi = b;
            b = a;
            jb = ja;
            a = hi - phi * (hi - lo);
            ja = j_of(a.exp())?.2;
        } else {
            lo = a;
            a = b;
            ja = jb;
            b = lo + phi * (hi - lo);
            jb = j_of(b.exp())?.2;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let k_star = ((lo + hi) / 2.0).exp();
    let (p_star, e_star, j_star) = j_of(k_star)?;
    s.text(
        "**J(u_K) without sampling noise.** J = P - K int u_K^2 dt (Eq. 3.11 with the energy form printed beside \
         0.20, `EnergyForm::KTimesV`), with P from the Kolmogorov equation for the thesis's controller (gains on \
         the 0.1 s grid held over each step; level-2 grid, four time steps per interval, error about 1e-3) on 11 \
         values of K from 0.1 to 316, then golden-section search in log K around the best.",
    );
    let at_edge = best + 1 == curve.len();
    s.ours(
        "ch3.kolmogorov.kstar",
        "K maximizing J(u_K) with the exact probability",
        "1",
        k_star,
        if at_edge {
            "golden section in log K; the best grid value is the largest K searched: the energy term is so small \
             (see ch3.energy_at_kstar) that J keeps rising toward weaker control, as with Monte Carlo"
        } else {
            "golden section in log K"
        },
    );
    s.ours("ch3.kolmogorov.jstar", "J at that K", "1", j_star, "");
    s.ours("ch3.kolmogorov.p_at_kstar", "exact probability at that K", "1", p_star, "");
    s.ours("ch3.kolmogorov.energy_at_kstar", "K int u_K^2 dt at that K", "1", e_star, "");
    let mut plot = LinePlot::new("J(u_K) from the Kolmogorov equation", "log10 K", "probability, energy, J");
    plot.series.push(Series::line("P (Kolmogorov)", curve.iter().map(|c| (c.0.log10(), c.1)).collect(), 0));
    plot.series.push(Series::line("K int u^2 dt", curve.iter().map(|c| (c.0.log10(), c.2)).collect(), 1));
    plot.series.push(Series::line("J = P - energy", curve.iter().map(|c| (c.0.log10(), c.3)).collect(), 2));
    plot.series.push(Series::points("maximum", vec![(k_star.log10(), j_star)], 3));
    s.figure(
        "kolmogorov_j_of_k",
        "J(u_K), its probability term and its energy term against K, the probability from the Kolmogorov equation \
         (ours; compare Figure 10).",
        lines(&plot)?,
    );
    Ok(s)
}

/// A colour for a probability in [0, 1]: dark blue through teal to yellow.
fn shade(v: f64) -> RGBColor {
    let stops = [(0.0, (68.0, 1.0, 84.0)), (0.5, (33.0, 145.0, 140.0)), (1.0, (253.0, 231.0, 37.0))];
    let v = v.clamp(0.0, 1.0);
    let (i, w) = if v <= 0.5 { (0, v / 0.5) } else { (1, (v - 0.5) / 0.5) };
    let (a, b) = (stops[i].1, stops[i + 1].1);
    let mix = |x: f64, y: f64| (x + (y - x) * w).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn heatmap(field: &HittingSolution) -> Result<String> {
    let err = |e: &dyn std::fmt::Debug| anyhow::anyhow!("plotting failed: {e:?}");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (760, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let (area, legend) = root.split_horizontally(660);
        let mut chart = ChartBuilder::on(&area)
            .caption("u(x, 0), K = 60", ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(-2.5f64..2.5, -2.5f64..2.5)
            .map_err(|e| err(&e))?;
        chart.configure_mesh().x_desc("x1 (theta, rad)").y_desc("x2 (rate, rad/s)").draw().map_err(|e| err(&e))?;
        let n = 100;
        let h = 5.0 / n as f64;
        let cells = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| {
            let (x, y) = (-2.5 + h * i as f64, -2.5 + h * j as f64);
            let v = field.at(&Vector2::new(x + h / 2.0, y + h / 2.0));
            Rectangle::new([(x, y), (x + h, y + h)], shade(v).filled())
        });
        chart.draw_series(cells).map_err(|e| err(&e))?;
        let circle = (0..=100).map(|k| {
            let t = std::f64::consts::TAU * f64::from(k) / 100.0;
            (0.3 * t.cos(), 0.3 * t.sin())
        });
        chart
            .draw_series(LineSeries::new(circle, WHITE.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label("target set |x| = 0.3")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        chart
            .draw_series(std::iter::once(Cross::new((X0[0], X0[1]), 6, RED.stroke_width(2))))
            .map_err(|e| err(&e))?
            .label("x(0) = (1, 1)")
            .legend(|(x, y)| Cross::new((x + 10, y), 5, RED.stroke_width(2)));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| err(&e))?;
        // Colour bar.
        let mut bar = ChartBuilder::on(&legend)
            .margin_top(40)
            .margin_bottom(50)
            .y_label_area_size(40)
            .build_cartesian_2d(0f64..1.0, 0f64..1.0)
            .map_err(|e| err(&e))?;
        bar.configure_mesh().disable_x_mesh().disable_x_axis().y_desc("probability").draw().map_err(|e| err(&e))?;
        bar.draw_series((0..50).map(|k| {
            let v = f64::from(k) / 50.0;
            Rectangle::new([(0.0, v), (1.0, v + 0.02)], shade(v + 0.01).filled())
        }))
        .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}
