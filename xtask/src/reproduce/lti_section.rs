//! The `lti` section: the thesis's closed forms (Eqs. 2.6 and 2.8) against the
//! general methods, and RK4's measured order.

use std::ops::ControlFlow;

use anyhow::Result;
use lti::{PitchModel, StateSpace, TimeGrid};
use nalgebra::{Matrix2, Vector1, Vector2};

use crate::plot::{LinePlot, Series, lines};
use crate::report::{Context, Section, fmt_num};

/// Builds the `lti` section.
pub(crate) fn run(_ctx: &Context) -> Result<Section> {
    let mut s = Section::new("lti", "Foundation: the `lti` crate against the thesis's closed forms");
    s.text(
        "The thesis's pitch model theta/T = 1/(s(Js + B)) (Eq. 2.1) has the transition matrix of Eq. 2.6 and the \
         constant-torque response of Eq. 2.8. `lti::PitchModel` evaluates both through phi_1(z) = (e^z - 1)/z and \
         phi_2(z) = (e^z - 1 - z)/z^2, so B = 0 (the thesis's Figure 4 case) needs no division by B. The table \
         compares them with the general methods of `lti`: exp(A t) by Padé scaling and squaring, and the \
         augmented-matrix exponential exp([[A, B], [0, 0]] t) for the input integral. Differences are the largest \
         absolute entry difference over t in {-1.5, 0.1, 1, 3, 7} s and torques +-1.",
    );
    s.text(
        "Reading: Eq. 2.8 as printed has the term (J/B^2) e^{-B(t - t0)/J} u; the integral of Eq. 2.7 gives \
         (J/B^2)(e^{-B(t - t0)/J} - 1) u. The printed form would not return x1(t0) at t = t0, so it is a misprint \
         and the integral is implemented.",
    );
    let mut rows = Vec::new();
    let x0 = Vector2::new(0.3, -1.2);
    let mut worst = 0.0f64;
    for (j, b) in [(1.0, 1.0), (1.0, 0.0), (2.0, 0.3), (1.0, 1e-9)] {
        let pitch = PitchModel::new(j, b)?;
        let general = pitch.state_space();
        let (mut d_phi, mut d_resp) = (0.0f64, 0.0f64);
        for t in [-1.5, 0.1, 1.0, 3.0, 7.0] {
            let closed = pitch.transition(t)?;
            let numeric = general.transition(t)?;
            d_phi = d_phi.max((closed - numeric).amax());
            for u in [1.0, -1.0] {
                let c = pitch.response(&x0, u, t)?;
                let g = general.response(&x0, &Vector1::new(u), t)?;
                d_resp = d_resp.max((c - g).amax());
            }
        }
        worst = worst.max(d_phi).max(d_resp);
        rows.push(vec![fmt_num(j), fmt_num(b), format!("{d_phi:.1e}"), format!("{d_resp:.1e}")]);
    }
    s.table(&["J", "B", "max |Eq. 2.6 - exp(A t)|", "max |Eq. 2.8 - augmented exp|"], rows);
    s.ours(
        "lti.closed_form_max_difference",
        "largest difference between the closed forms (Eqs. 2.6, 2.8) and the general methods",
        "rad or rad/s",
        worst,
        "round-off level: the closed forms and the general method agree",
    );

    // RK4 against exp(A t) on the Chapter III plant: measured order.
    let a = Matrix2::new(0.0, 1.0, -2.0, -3.0);
    let x_start = Vector2::new(1.0, 1.0);
    let plant = StateSpace::new(a, Vector2::new(0.0, 1.0))?;
    let exact = plant.transition(3.0)? * x_start;
    let mut errors = Vec::new();
    for k in 0..6 {
        let dt = 0.2 / f64::from(1 << k);
        let grid = TimeGrid::new(0.0, 3.0, dt)?;
        let end = lti::integrate(&grid, &x_start, |_, x| a * x, |_, _, _| ControlFlow::Continue(()))?;
        errors.push((dt, (end - exact).norm()));
    }
    let ratios: Vec<f64> = errors.windows(2).map(|w| w[0].1 / w[1].1).collect();
    let order = ratios.iter().map(|r| r.log2()).sum::<f64>() / ratios.len() as f64;
    s.text(
        "RK4 (`lti::integrate`) on x1' = x2, x2' = -2 x1 - 3 x2 from (1, 1) to t = 3 s, against exp(A t): halving \
         the step should cut the error about 16 times (order 4).",
    );
    s.table(
        &["dt (s)", "error at t = 3 s", "ratio to next"],
        errors
            .iter()
            .enumerate()
            .map(|(i, (dt, e))| {
                vec![fmt_num(*dt), format!("{e:.3e}"), ratios.get(i).map(|r| format!("{r:.2}")).unwrap_or_default()]
            })
            .collect(),
    );
    s.ours("lti.rk4_order", "measured order of RK4 (mean log2 of error ratios)", "1", order, "expected 4");
    let mut plot = LinePlot::new("RK4 error against exp(A t)", "log10 step dt (s)", "log10 error at t = 3 s");
    plot.legend = plotters::prelude::SeriesLabelPosition::LowerRight;
    plot.series.push(Series::points(
        "RK4, measured",
        errors.iter().map(|(dt, e)| (dt.log10(), e.log10())).collect(),
        0,
    ));
    let (dt0, e0) = errors[0];
    plot.series.push(Series::line(
        "slope 4",
        errors.iter().map(|(dt, _)| (dt.log10(), e0.log10() + 4.0 * (dt / dt0).log10())).collect(),
        1,
    ));
    s.figure(
        "lti_rk4_convergence",
        "RK4 global error at t = 3 s against the step (ours; not in the thesis).",
        lines(&plot)?,
    );
    Ok(s)
}
