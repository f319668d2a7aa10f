//! Chapter III: the stochastic regulator model: Figures 8-10, the thesis's N = 100
//! study, the same at N = 10^6, the continuous-time probability and the search over K.

use anyhow::Result;
use nalgebra::Matrix2;
use plotters::prelude::SeriesLabelPosition;
use stochreg::{
    EmpiricalCurve, EnergyForm, EnergyMethod, EnergyTerms, GainReading, HistogramSpec, McConfig, Metric, Propagator,
    Regulator, RiccatiMethod, Scheme, SearchConfig, SearchResult, Tally, Target, chapter3, direct_search, energy,
    histogram_curve, mean_interval, paired_difference, regulator_care, solve_riccati, wilson,
};

use crate::plot::{LinePlot, Series, lines};
use crate::report::{Context, Section, fmt_num};

/// Seed of every run in this section.
const SEED: u64 = 1969;
/// Large-N sample count.
const BIG_N: u64 = 1_000_000;
/// Sample count of the continuous-time convergence table.
const TABLE_N: u64 = 1 << 16;
/// Substeps of the final continuous-time estimate.
const CONTINUOUS_SUBSTEPS: usize = 4;
/// The thesis's own sampling error at N = 100 for P near 0.61 (95%, normal):
/// the tolerance for comparing any probability or J with its printed value.
const THESIS_SAMPLING_TOL: f64 = 0.096;
const HELD: Scheme = Scheme::Rk4NoiseHeld(GainReading::Held);

/// Builds this chapter's section of the report.
pub(crate) fn run(ctx: &Context) -> Result<Section> {
    let mut s = Section::new("ch3", "Chapter III: the stochastic regulator model");
    s.text(
        "`stochreg` builds the control class u_K = -V^-1 B^T R(t) x / K (Eq. 3.6) from the Riccati equation Eq. 3.7 \
         integrated backward from R(3) = 0 with G = a-tilde^-1 = I (Eq. 3.8) and V = U / max|U_ij| = 1 (Eq. 3.5), \
         and simulates the noisy loop x1' = x2 + w1, x2' = -2 x1 - 3 x2 + u + w2 from x(0) = (1, 1). **Noise \
         intensity**: Eq. 3.3 fixes C W C^T = blockdiag(a-tilde^-1, 0); with a-tilde^-1 = I and C = I this is \
         W = I (unit white noise on both states); other intensities are an option (`Noise::Scaled`, \
         `Noise::Diffusion`). **Readings**: (1) the target statistic is the worked example's distance \
         sigma = sqrt(x1^2 + x2^2) / 0.1, not Eq. 3.9's quadratic form x'x / 0.1 (`Metric::QuadraticForm` is the \
         option); (2) the thesis's scheme is RK4 at 0.1 s with each step's white noise replaced by a constant of \
         variance W / dt and the gain R(t_k) \"calculated and stored\" on the grid held over the step \
         (`GainReading::Interpolated` is the option); the exact scheme uses exp((A - B G_k) dt) and the Van Loan \
         step covariance; (3) the minimum of Eq. 3.9 is taken on the 0.1 s grid as the thesis did, and separately \
         over continuous time (grid refinement plus a Brownian-bridge crossing correction). Every run uses \
         ChaCha8 stream i of one seed for sample i, shared by every K (common random numbers).",
    );
    let bar = ctx.progress(6, "ch3: Riccati, energy, Monte Carlo");
    let reg = chapter3::regulator(chapter3::THESIS_STEP)?;
    riccati_check(&mut s, &reg)?;
    bar.inc(1);
    let energies = energy_study(&mut s, &reg)?;
    bar.inc(1);
    let small = thesis_n_study(&mut s, &reg, &energies)?;
    bar.inc(1);
    let search = run_search(&reg)?;
    let big = large_n_study(&mut s, &search.grid_tally, &energies)?;
    bar.inc(1);
    readings_table(&mut s, &reg)?;
    let continuous = continuous_study(&mut s, &reg)?;
    bar.inc(1);
    search_and_figures(&mut s, &search, &energies, &small, &big, &continuous)?;
    bar.finish_and_clear();
    Ok(s)
}

fn riccati_check(s: &mut Section, reg: &Regulator<2, 1>) -> Result<()> {
    let thesis = solve_riccati(reg, 60.0, RiccatiMethod::Thesis)?;
    let fine = solve_riccati(reg, 60.0, RiccatiMethod::CONVERGED)?;
    let care = regulator_care(reg, 60.0)?;
    let r0 = thesis.values()[0];
    let diff = (r0 - fine.values()[0]).amax();
    let fmt = |m: &Matrix2<f64>| format!("[{:.6} {:.6}; {:.6} {:.6}]", m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
    s.text(format!(
        "**Riccati (Eq. 3.7).** At K = 60, R(0) by RK4 at 0.1 s is {} (converged RK4, {} substeps: max difference \
         {:.1e}); the stabilizing algebraic solution (matrix sign function + Newton-Kleinman with `faer`, tested on \
         CAREX 1-2 and MATLAB's `care` example) is {}: three seconds are not yet the infinite horizon, and a 30 s \
         horizon reaches it to 1e-9 (integration test). Gains u = -(R12 x1 + R22 x2)/K at t = 0: {:.5}, {:.5}.",
        fmt(&r0),
        fine.substeps(),
        diff,
        fmt(&care),
        r0[(0, 1)] / 60.0,
        r0[(1, 1)] / 60.0
    ));
    s.ours("ch3.riccati.r12_0_k60", "R12(0) at K = 60 (thesis RK4)", "1", r0[(0, 1)], "Eq. 3.7 backward from R(3) = 0");
    Ok(())
}

/// Energy on a fine log grid of K (Figure 8) and at the search grid.
struct Energies {
    curve: Vec<EnergyTerms>,
    grid: Vec<EnergyTerms>,
}

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| (lo.ln() + (hi.ln() - lo.ln()) * i as f64 / (n - 1) as f64).exp()).collect()
}

/// The K at which `form` of the thesis-method energy equals `value` (bisection in log K on a bracket).
fn k_where(reg: &Regulator<2, 1>, form: EnergyForm, value: f64, lo: f64, hi: f64) -> Result<Option<f64>> {
    let f = |k: f64| -> Result<f64> { Ok(energy(reg, k, EnergyMethod::Thesis)?.get(form) - value) };
    let (mut a, mut b) = (lo.ln(), hi.ln());
    let (fa, fb) = (f(lo)?, f(hi)?);
    if fa.signum() == fb.signum() {
        return Ok(None);
    }
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if f(m.exp())?.signum() == fa.signum() {
            a = m;
        } else {
            b = m;
        }
    }
    Ok(Some((0.5 * (a + b)).exp()))
}

fn energy_study(s: &mut Section, reg: &Regulator<2, 1>) -> Result<Energies> {
    let curve = log_grid(0.05, 300.0, 61)
        .into_iter()
        .map(|k| energy(reg, k, EnergyMethod::Thesis))
        .collect::<stochreg::Result<Vec<_>>>()?;
    let grid =
        chapter3::K_GRID.iter().map(|&k| energy(reg, k, EnergyMethod::Thesis)).collect::<stochreg::Result<Vec<_>>>()?;
    let e60 = energy(reg, 60.0, EnergyMethod::Thesis)?;
    let e60c = energy(reg, 60.0, EnergyMethod::Converged { tolerance: 1e-8, max_doublings: 12 })?;
    let mut rows = Vec::new();
    for form in EnergyForm::ALL {
        let at = k_where(reg, form, 0.20, 0.01, 1000.0)?;
        rows.push(vec![
            form.label().to_string(),
            format!("{:.3e}", e60.get(form)),
            format!("{:.3e}", e60c.get(form)),
            at.map_or("never in [0.01, 1000]".into(), |k| format!("{k:.3}")),
        ]);
    }
    s.text(
        "**Energy (Figure 8).** The three energy expressions the chapter writes agree only at K = max|U| = 1. \
         Along the noise-free closed loop (trapezoidal rule on the 0.1 s grid; converged = grid refined until \
         1e-8), at K = 60:",
    );
    s.table(&["form", "at K = 60 (thesis grid)", "at K = 60 (converged)", "K where it equals 0.20"], rows);
    s.text(format!(
        "None of the three reaches the printed 0.20 at K = 60: the printed form K int u_60^2 dt is {:.2e}, about \
         {:.0} times smaller. The gains at K = 60 are |R12/K|, |R22/K| ~ 0.004, so u ~ 0.004 |x| and any quadratic \
         energy of it over 3 s is of order 1e-5 to 1e-3. The printed numbers are consistent with each other \
         (J* = 0.61 - 0.20 = 0.41) but not with Eq. 3.6-3.7 as printed; 0.20 would be reached by int u'Uu at K \
         ~ {} or by K int u'Vu at K ~ {} (table), i.e. at a much heavier control than K = 60. We do not rescale \
         anything to land on 0.20. The noisy loop does not change this (the mean of K int u^2 over noisy paths at \
         K = 60 is also of order 1e-3).",
        e60.k_times_v,
        0.20 / e60.k_times_v,
        k_where(reg, EnergyForm::ControlWeight, 0.20, 0.01, 1000.0)?.map_or("-".into(), fmt_num),
        k_where(reg, EnergyForm::KTimesV, 0.20, 0.01, 1000.0)?.map_or("- (never above K = 0.01)".into(), fmt_num),
    ));
    Ok(Energies { curve, grid })
}

fn laws(reg: &Regulator<2, 1>, ks: &[f64], riccati: RiccatiMethod, scheme: Scheme) -> Result<Vec<Propagator<2>>> {
    Ok(ks.iter().map(|&k| chapter3::propagator_with(reg, k, riccati, scheme)).collect::<stochreg::Result<Vec<_>>>()?)
}

/// The N = 100 study: per K the count, the interpolation and the parabola at rho0 = 3.
struct SmallStudy {
    tally: Tally,
    interpolated: Vec<f64>,
    parabola: Vec<f64>,
    curve_k60: EmpiricalCurve,
    parabola_k60: stochreg::Parabola,
}

fn thesis_n_study(s: &mut Section, reg: &Regulator<2, 1>, en: &Energies) -> Result<SmallStudy> {
    let target = chapter3::target()?;
    let config = McConfig::new(chapter3::THESIS_SAMPLES, SEED, target)?.keeping_sigmas()?;
    let tally = stochreg::simulate(&laws(reg, &chapter3::K_GRID, RiccatiMethod::Thesis, HELD)?, &config)?;
    let mut rows = Vec::new();
    let (mut interpolated, mut parabola) = (Vec::new(), Vec::new());
    let mut curve_k60 = None;
    for (i, lt) in tally.loops.iter().enumerate() {
        let curve = EmpiricalCurve::new(&lt.sigmas)?;
        let par = curve.parabola()?;
        let w = wilson(lt.hits, tally.samples, 0.95)?;
        let pi = curve.interpolate(chapter3::RHO0);
        let pp = par.value(chapter3::RHO0);
        interpolated.push(pi);
        parabola.push(pp);
        rows.push(vec![
            fmt_num(chapter3::K_GRID[i]),
            format!("{:.2} [{:.2}, {:.2}]", w.estimate, w.lower, w.upper),
            format!("{pi:.3}"),
            format!("{pp:.3}"),
            format!("{:.3}", pi - en.grid[i].k_times_v),
        ]);
        if i == 4 {
            curve_k60 = Some((curve, par));
        }
    }
    s.text(format!(
        "**The thesis's study, N = 100 per K.** Our six K are 60 x 10^(j/2), j = -4..1 (half-decades anchored at the \
         thesis's K* = 60; the thesis does not list its six). sigma_i is the grid minimum of Eq. 3.9, X(j) sorted \
         decreasing, (N - j + 1)/N against X(j); P at rho0 = 3 by the count (Wilson 95%), by the worked example's \
         linear interpolation, and by Eq. 3.10's least-squares parabola (QR with `faer`). J uses the printed \
         energy form K int u^2 dt. Seed {SEED}.",
    ));
    s.table(&["K", "P count [95%]", "P interpolated", "P parabola", "J = P_interp - K int u^2"], rows);
    let Some((curve_k60, parabola_k60)) = curve_k60 else { anyhow::bail!("K grid lost K = 60") };
    Ok(SmallStudy { tally, interpolated, parabola, curve_k60, parabola_k60 })
}

struct BigStudy {
    tally: Tally,
    histogram: HistogramSpec,
}

/// The sigma histogram of the large-N grid pass.
fn big_histogram() -> Result<HistogramSpec> {
    Ok(HistogramSpec::new(15.0, 600)?)
}

/// Direct search: the grid pass (which is also the large-N study), then golden-section in log K, printed
/// energy form, N = 10^6, thesis scheme.
fn run_search(reg: &Regulator<2, 1>) -> Result<SearchResult> {
    let mc = McConfig::new(BIG_N, SEED, chapter3::target()?)?.with_histogram(big_histogram()?);
    let config = SearchConfig::new(chapter3::K_GRID.to_vec(), mc, 4)?.with_energy_form(EnergyForm::KTimesV);
    Ok(direct_search(reg, &config)?)
}

fn large_n_study(s: &mut Section, tally: &Tally, en: &Energies) -> Result<BigStudy> {
    let tally = tally.clone();
    let histogram = big_histogram()?;
    let mut rows = Vec::new();
    for (i, lt) in tally.loops.iter().enumerate() {
        let w = wilson(lt.hits, tally.samples, 0.95)?;
        let e = &en.grid[i];
        rows.push(vec![
            fmt_num(chapter3::K_GRID[i]),
            format!("{:.4} [{:.4}, {:.4}]", w.estimate, w.lower, w.upper),
            format!("{:.2e}", e.k_times_v),
            format!("{:.2e}", e.control_weight),
            format!("{:.4}", w.estimate - e.k_times_v),
            format!("{:.4}", w.estimate - e.control_weight),
        ]);
    }
    s.text(
        "**The same at N = 10^6 per K** (thesis scheme and grid minimum; one pass, all six K on common random \
         numbers, histogram of sigma in 600 bins, memory independent of N; this pass is also the grid of the \
         direct search below):",
    );
    s.table(&["K", "P grid [95% Wilson]", "K int u^2", "int u^2", "J (K int u^2)", "J (int u^2)"], rows);
    let k60 = &tally.loops[4];
    let w = wilson(k60.hits, tally.samples, 0.95)?;
    s.compare(
        "ch3.p_k60_thesis_grid",
        "P{min sigma <= 3} at K = 60, thesis scheme and 0.1 s grid minimum, N = 10^6",
        "1",
        0.61,
        w.estimate,
        THESIS_SAMPLING_TOL,
        &format!(
            "95% Wilson interval [{:.4}, {:.4}]; tolerance = the thesis's own 95% sampling error at N = 100",
            w.lower, w.upper
        ),
    );
    s.ours("ch3.p_k60_thesis_grid_lower", "lower 95% end of ch3.p_k60_thesis_grid", "1", w.lower, "Wilson");
    s.ours("ch3.p_k60_thesis_grid_upper", "upper 95% end of ch3.p_k60_thesis_grid", "1", w.upper, "Wilson");
    Ok(BigStudy { tally, histogram })
}

/// P at K = 60 under each reading of the scheme and of Eq. 3.9, on common random numbers.
fn readings_table(s: &mut Section, reg: &Regulator<2, 1>) -> Result<()> {
    let n = 1u64 << 18;
    let schemes = [
        ("RK4, noise held, gain held (thesis, default)", HELD),
        ("RK4, noise held, gain interpolated in the step", Scheme::Rk4NoiseHeld(GainReading::Interpolated)),
        ("exact (Van Loan), gain held", Scheme::Exact),
    ];
    let mut rows = Vec::new();
    for metric in [Metric::Distance, Metric::QuadraticForm] {
        let target = Target::new(chapter3::RADIUS, chapter3::RHO0, metric)?;
        let laws = schemes
            .iter()
            .map(|(_, scheme)| chapter3::propagator(reg, 60.0, *scheme))
            .collect::<stochreg::Result<Vec<_>>>()?;
        let tally = stochreg::simulate(&laws, &McConfig::new(n, SEED, target)?)?;
        for ((label, _), lt) in schemes.iter().zip(&tally.loops) {
            let w = wilson(lt.hits, tally.samples, 0.95)?;
            rows.push(vec![
                match metric {
                    Metric::Distance => "sqrt(x'x)/r <= 3 (worked example)".to_string(),
                    Metric::QuadraticForm => "x'x/r <= 3 (Eq. 3.9 as printed)".to_string(),
                },
                (*label).to_string(),
                format!("{:.4} [{:.4}, {:.4}]", w.estimate, w.lower, w.upper),
            ]);
        }
    }
    s.text(format!(
        "**Readings at K = 60** (0.1 s grid minimum, N = {n}, common random numbers within each target reading). \
         The scheme readings differ by less than the thesis's sampling error; Eq. 3.9's printed quadratic form \
         (|x| <= sqrt(0.3) = 0.55 instead of 0.3) would give a far larger probability than the printed 0.61, \
         which supports the worked example's distance reading:"
    ));
    s.table(&["target statistic", "scheme", "P [95% Wilson]"], rows);
    Ok(())
}

struct ContinuousStudy {
    /// (substeps, grid P, bridge P) for K = 60.
    table: Vec<(usize, f64, f64)>,
    /// Continuous-time P on the K grid.
    per_k: Vec<f64>,
}

fn continuous_study(s: &mut Section, reg: &Regulator<2, 1>) -> Result<ContinuousStudy> {
    let target = chapter3::target()?;
    let mut table = Vec::new();
    let mut rows = Vec::new();
    for m in [1usize, 2, 4, 8, 16] {
        let fine = reg.refined(m)?;
        let law = chapter3::propagator_with(&fine, 60.0, RiccatiMethod::CONVERGED, Scheme::Exact)?;
        let tally = stochreg::simulate(&[law], &McConfig::new(TABLE_N, SEED + m as u64, target)?.with_bridge(true))?;
        let lt = &tally.loops[0];
        let grid = wilson(lt.hits, tally.samples, 0.95)?;
        let bridge = mean_interval(lt.bridge_sum, lt.bridge_sumsq, tally.samples, 0.95)?;
        table.push((m, grid.estimate, bridge.estimate));
        rows.push(vec![
            format!("{m}"),
            format!("{}", fmt_num(0.1 / m as f64)),
            format!("{:.4} +- {:.4}", grid.estimate, grid.half_width()),
            format!("{:.4} +- {:.4}", bridge.estimate, bridge.half_width()),
        ]);
    }
    s.text(format!(
        "**Continuous-time probability at K = 60.** The minimum over continuous time is approached two ways: \
         refining the grid (exact scheme, converged Riccati gains on the finer grid) and adding a Brownian-bridge \
         correction between grid points (the chance exp(-2 d0 d1 / (s^2 dt)) that the diffusion crossed the circle \
         between two outside points at distances d0, d1, s^2 its normal diffusion; exact for a half-plane, tested on \
         Brownian motion against the reflection principle). N = {TABLE_N} per row, independent seeds:"
    ));
    s.table(&["substeps per 0.1 s", "dt (s)", "P grid minimum", "P bridge-corrected"], rows);
    let fine = reg.refined(CONTINUOUS_SUBSTEPS)?;
    let law = chapter3::propagator_with(&fine, 60.0, RiccatiMethod::CONVERGED, Scheme::Exact)?;
    let tally = stochreg::simulate(&[law], &McConfig::new(BIG_N, SEED, target)?.with_bridge(true))?;
    let lt = &tally.loops[0];
    let p = mean_interval(lt.bridge_sum, lt.bridge_sumsq, tally.samples, 0.95)?;
    let grid_limit = table.last().map_or(f64::NAN, |r| r.2);
    s.ours(
        "ch3.p_k60_continuous",
        "P{min over continuous time of sigma <= 3} at K = 60, N = 10^6",
        "1",
        p.estimate,
        &format!(
            "exact scheme, dt = {} s, bridge-corrected; 95% half-width {:.4}; the bridge estimate changes by {:.4} \
             from dt = 0.025 s to 0.00625 s in the table above, within its sampling error",
            fmt_num(0.1 / CONTINUOUS_SUBSTEPS as f64),
            p.half_width(),
            (grid_limit - table[2].2).abs()
        ),
    );
    s.ours("ch3.p_k60_continuous_halfwidth", "95% half-width of ch3.p_k60_continuous", "1", p.half_width(), "normal");
    // The same continuous estimate for all six K (Figure 9), on common random numbers.
    let fine = reg.refined(4)?;
    let tally = stochreg::simulate(
        &laws(&fine, &chapter3::K_GRID, RiccatiMethod::CONVERGED, Scheme::Exact)?,
        &McConfig::new(TABLE_N, SEED, target)?.with_bridge(true),
    )?;
    let per_k = tally.loops.iter().map(|lt| lt.bridge_sum / tally.samples as f64).collect();
    Ok(ContinuousStudy { table, per_k })
}

fn search_and_figures(
    s: &mut Section,
    result: &SearchResult,
    en: &Energies,
    small: &SmallStudy,
    big: &BigStudy,
    cont: &ContinuousStudy,
) -> Result<()> {
    let best = result.best;
    let mut rows = Vec::new();
    for c in &result.neighbours {
        rows.push(vec![
            fmt_num(c.k),
            format!("{:+.5} [{:+.5}, {:+.5}]", c.difference.estimate, c.difference.lower, c.difference.upper),
            if c.distinguishable { "yes".into() } else { "no".into() },
        ]);
    }
    // Distinguishability at N = 100 on the grid: paired intervals of J between the best grid K and neighbours.
    let t = &small.tally;
    let j_small: Vec<f64> = small.interpolated.iter().zip(&en.grid).map(|(p, e)| p - e.k_times_v).collect();
    let best_small = j_small.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).map_or(0, |(i, _)| i);
    let count = t.loops.len();
    let mut small_rows = Vec::new();
    for other in [best_small.wrapping_sub(1), best_small + 1] {
        if other >= count {
            continue;
        }
        let both = t.both_hits[best_small * count + other];
        let d = paired_difference(both, t.loops[best_small].hits - both, t.loops[other].hits - both, t.samples, 0.95)?;
        let shift = en.grid[other].k_times_v - en.grid[best_small].k_times_v;
        small_rows.push(vec![
            fmt_num(chapter3::K_GRID[other]),
            format!("{:+.3} [{:+.3}, {:+.3}]", d.estimate + shift, d.lower + shift, d.upper + shift),
            if d.lower + shift > 0.0 || d.upper + shift < 0.0 { "yes".into() } else { "no".into() },
        ]);
    }
    s.text(format!(
        "**Direct search over K.** J(u_K) = P - K int u^2 dt with P counted on the 0.1 s grid (thesis scheme). At \
         N = 100 the best grid K is {} (J = {:.3} with the interpolated P); paired Newcombe intervals of J against \
         its grid neighbours on the same 100 samples:",
        fmt_num(chapter3::K_GRID[best_small]),
        j_small[best_small]
    ));
    s.table(&["neighbour K", "J(K*) - J(K) [95%]", "distinguishable"], small_rows);
    s.text(format!(
        "At N = 10^6 the grid's best is K = {}; golden-section search in log K on the same samples ({} \
         evaluations) gives K* = {:.2} with J* = {:.4}, P = {:.4} [{:.4}, {:.4}], energy {:.2e}. Because the \
         energy term is tiny for K >= 6 while P falls only slowly towards its uncontrolled value, J is nearly flat \
         in K there, and with this energy J keeps rising up to the largest K of the grid: its supremum is the \
         uncontrolled limit K -> infinity (u -> 0), so the maximizer sits at the edge of whatever grid is used. \
         J at the best K against its grid neighbours (paired intervals, N = 10^6):",
        fmt_num(chapter3::K_GRID[result.best_grid]),
        result.golden.len(),
        best.k,
        best.j,
        best.probability.estimate,
        best.probability.lower,
        best.probability.upper,
        best.energy
    ));
    s.table(&["neighbour K", "J(K*) - J(K) [95%]", "distinguishable"], rows);
    let why = "J's energy term at K = 60 is 1e-3, not the printed 0.20 (see the energy table), so J ~ P and the \
               maximizer is decided by P's slow decline in K; no reading of Eq. 3.2/3.5/3.11 reproduces 0.20";
    let edge = if result.best_grid + 1 == chapter3::K_GRID.len() {
        "; K* is the largest K of the grid (J rises towards K -> infinity)"
    } else {
        ""
    };
    s.compare(
        "ch3.kstar",
        "K* maximizing J(u_K), N = 10^6, golden-section",
        "1",
        60.0,
        best.k,
        46.7,
        &format!("tolerance: a quarter decade around 60{edge}; {why}"),
    );
    s.compare("ch3.jstar", "J* = J(u_K*)", "1", 0.41, best.j, THESIS_SAMPLING_TOL, why);
    s.compare(
        "ch3.p_at_kstar",
        "P{min sigma <= 3} at K*",
        "1",
        0.61,
        best.probability.estimate,
        THESIS_SAMPLING_TOL,
        &format!(
            "Wilson 95% [{:.4}, {:.4}]; tolerance = thesis's N = 100 sampling error",
            best.probability.lower, best.probability.upper
        ),
    );
    s.compare("ch3.energy_at_kstar", "K int u_K*^2 dt at K*", "1", 0.20, best.energy, 0.01, why);

    // Figure 8.
    let mut plot = LinePlot::new("Figure 8. Control energy versus K", "K (log scale)", "energy (1, log10)");
    plot.log_x = true;
    for (c, form) in EnergyForm::ALL.iter().enumerate() {
        let pts = en.curve.iter().map(|e| (e.k, e.get(*form).max(1e-12).log10())).collect();
        plot.series.push(Series::line(form.label(), pts, c));
    }
    plot.series.push(Series::points("thesis: 0.20 at K = 60", vec![(60.0, 0.20f64.log10())], 7));
    s.figure(
        "fig08",
        "Figure 8. Noise-free control energy of u_K versus K (log10), three forms: int u'Uu (Eq. 3.2), K int u'Vu \
         (Eq. 3.5, the form printed beside 0.20) and the Eq. 3.11 form; thesis RK4 at 0.1 s, x(0) = (1, 1). The \
         marker is the thesis's printed 0.20 at K = 60.",
        lines(&plot)?,
    );
    // Figure 9.
    let ks = chapter3::K_GRID;
    let big_p: Vec<(f64, f64)> =
        big.tally.loops.iter().zip(ks).map(|(lt, k)| (k, lt.hits as f64 / big.tally.samples as f64)).collect();
    let mut plot =
        LinePlot::new("Figure 9. Probability of target intercept versus K", "K (log scale)", "P{min sigma <= 3}");
    plot.log_x = true;
    plot.legend = SeriesLabelPosition::UpperRight;
    plot.series.push(Series::line("N = 10^6, 0.1 s grid minimum", big_p, 0));
    plot.series.push(Series::line(
        "continuous time (bridge, N = 2^16)",
        ks.iter().copied().zip(cont.per_k.iter().copied()).collect(),
        2,
    ));
    plot.series.push(Series::dashed(
        "N = 100, linear interpolation",
        ks.iter().copied().zip(small.interpolated.iter().copied()).collect(),
        1,
    ));
    plot.series.push(Series::dashed(
        "N = 100, least-squares parabola",
        ks.iter().copied().zip(small.parabola.iter().copied()).collect(),
        3,
    ));
    plot.series.push(Series::points("thesis: 0.61 at K = 60", vec![(60.0, 0.61)], 7));
    plot.y_range = Some((0.45, 0.9));
    s.figure(
        "fig09",
        "Figure 9. P{min over [0, 3] of sqrt(x1^2 + x2^2)/0.1 <= 3} versus K: thesis scheme on the 0.1 s grid at \
         N = 10^6 and N = 100 (interpolation and parabola of the sorted sigma), and the continuous-time minimum \
         (exact scheme, dt = 0.025 s, bridge-corrected, N = 2^16). Marker: the thesis's 0.61 at K = 60.",
        lines(&plot)?,
    );
    // Figure 10.
    let mut plot = LinePlot::new("Figure 10. J(u_K) versus K", "K (log scale)", "J = P - energy");
    plot.log_x = true;
    plot.legend = SeriesLabelPosition::LowerRight;
    for (c, form) in EnergyForm::ALL.iter().enumerate() {
        let pts = big
            .tally
            .loops
            .iter()
            .zip(&en.grid)
            .map(|(lt, e)| (e.k, lt.hits as f64 / big.tally.samples as f64 - e.get(*form)))
            .collect();
        plot.series.push(Series::line(&format!("N = 10^6, energy {}", form.label()), pts, c));
    }
    let small_j = ks.iter().copied().zip(j_small.iter().copied()).collect();
    plot.series.push(Series::dashed("N = 100, interpolated P - K int u^2", small_j, 4));
    plot.series.push(Series::points("thesis: J* = 0.41 at K = 60", vec![(60.0, 0.41)], 7));
    plot.y_range = Some((0.3, 0.75));
    s.figure(
        "fig10",
        "Figure 10. J(u_K) = P - energy versus K, for the three energy forms (N = 10^6, 0.1 s grid minimum) and \
         for the thesis-sized N = 100 run. Marker: the thesis's J* = 0.41 at K = 60.",
        lines(&plot)?,
    );
    // Our figure: the empirical curve of Eq. 3.10 at K = 60.
    let mut plot = LinePlot::new("Empirical P{sigma <= rho} at K = 60 (Eq. 3.10)", "rho (1)", "(N - j + 1)/N");
    plot.legend = SeriesLabelPosition::LowerRight;
    plot.series.push(Series::points("N = 100: (X(j), (N - j + 1)/N)", small.curve_k60.points(), 1));
    let par = small.parabola_k60;
    plot.series.push(Series::dashed(
        "N = 100: least-squares parabola",
        (0..=60).map(|i| i as f64 * 0.25).map(|r| (r, par.value(r))).collect(),
        3,
    ));
    plot.series.push(Series::line(
        "N = 10^6: histogram",
        histogram_curve(&big.histogram, &big.tally.loops[4].histogram),
        0,
    ));
    plot.x_range = Some((0.0, 15.0));
    plot.y_range = Some((-0.05, 1.1));
    s.figure(
        "ch3_sigma_curve",
        "Empirical distribution of sigma_i = min over the 0.1 s grid of sqrt(x1^2 + x2^2)/0.1 at K = 60: the \
         thesis's points and parabola at N = 100 and the N = 10^6 histogram (600 bins).",
        lines(&plot)?,
    );
    // Our figure: convergence to continuous time.
    let mut plot =
        LinePlot::new("Continuous-time probability at K = 60: convergence", "dt (s, log scale)", "P{min sigma <= 3}");
    plot.log_x = true;
    plot.legend = SeriesLabelPosition::UpperRight;
    plot.series.push(Series::line("grid minimum", cont.table.iter().map(|r| (0.1 / r.0 as f64, r.1)).collect(), 0));
    plot.series.push(Series::line("bridge-corrected", cont.table.iter().map(|r| (0.1 / r.0 as f64, r.2)).collect(), 2));
    s.figure(
        "ch3_continuous_convergence",
        "P at K = 60 against the step dt (exact scheme, N = 2^16 per point): the grid minimum rises as O(sqrt dt) \
         towards the continuous-time value, which the bridge correction reaches already at coarse steps.",
        lines(&plot)?,
    );
    Ok(())
}
