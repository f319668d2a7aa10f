//! The direct search over K of Chapter III: J(u_K) = P(K) - E(K) (Eq. 3.11) on a
//! grid of K, refined by golden-section search in log K on common random numbers.

use crate::{ControlSchedule, solve_riccati};
use crate::{
    EmpiricalCurve, EnergyForm, EnergyMethod, Error, Interval, McConfig, Propagator, Regulator, Result, RiccatiMethod,
    Scheme, Tally, energy, paired_difference, simulate, wilson,
};

/// How P{min sigma <= rho0} is read off the samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProbabilityRule {
    /// The fraction of samples whose grid minimum is <= rho0 (with a Wilson interval).
    Count,
    /// The worked example's linear interpolation of (X(j), (N - j + 1)/N) at rho0.
    Interpolation,
    /// The least-squares parabola of Eq. 3.10 at rho0.
    Parabola,
}

/// The validated configuration of [`direct_search`].
#[derive(Debug, Clone, PartialEq)]
pub struct SearchConfig {
    k_grid: Vec<f64>,
    energy_form: EnergyForm,
    energy_method: EnergyMethod,
    riccati: RiccatiMethod,
    scheme: Scheme,
    rule: ProbabilityRule,
    mc: McConfig,
    golden_iterations: usize,
    level: f64,
}

impl SearchConfig {
    /// A search over `k_grid` (at least three positive K, increasing) with
    /// `golden_iterations` golden-section steps after the grid.
    ///
    /// # Errors
    /// [`Error::WeightNotPositive`] for a K that is not positive and finite,
    /// [`Error::InvalidParameter`] for a K whose reciprocal overflows (below about 5.6e-309),
    /// [`Error::InvalidCount`] for a grid of fewer than three,
    /// [`Error::InvalidParameter`] if it is not strictly increasing.
    pub fn new(k_grid: Vec<f64>, mc: McConfig, golden_iterations: usize) -> Result<Self> {
        for &k in &k_grid {
            crate::riccati::check_k(k)?;
        }
        if k_grid.len() < 3 {
            return Err(Error::InvalidCount {
                what: "K grid size",
                value: k_grid.len() as u64,
                reason: "must be >= 3",
            });
        }
        if let Some(w) = k_grid.windows(2).find(|w| w[1] <= w[0]) {
            return Err(Error::InvalidParameter { what: "K grid", value: w[1], reason: "must be increasing" });
        }
        Ok(Self {
            k_grid,
            energy_form: EnergyForm::KTimesV,
            energy_method: EnergyMethod::Thesis,
            riccati: RiccatiMethod::Thesis,
            scheme: Scheme::Rk4NoiseHeld(crate::GainReading::Held),
            rule: ProbabilityRule::Count,
            mc,
            golden_iterations,
            level: 0.95,
        })
    }
    /// The energy expression used in J (default: K int u'Vu, as printed beside 0.20).
    pub fn with_energy_form(self, energy_form: EnergyForm) -> Self {
        Self { energy_form, ..self }
    }
    /// Thesis or converged energy.
    pub fn with_energy_method(self, energy_method: EnergyMethod) -> Self {
        Self { energy_method, ..self }
    }
    /// Riccati integration of the control laws.
    pub fn with_riccati(self, riccati: RiccatiMethod) -> Self {
        Self { riccati, ..self }
    }
    /// Simulation scheme.
    pub fn with_scheme(self, scheme: Scheme) -> Self {
        Self { scheme, ..self }
    }
    /// How P is read off the samples; the sigma-based rules keep every sigma.
    ///
    /// # Errors
    /// [`Error::InvalidCount`] for a sigma-based rule when the sample count
    /// exceeds [`crate::MAX_KEPT_SIGMAS`] ([`McConfig::keeping_sigmas`]).
    pub fn with_rule(self, rule: ProbabilityRule) -> Result<Self> {
        let mc = if rule == ProbabilityRule::Count { self.mc } else { self.mc.keeping_sigmas()? };
        Ok(Self { rule, mc, ..self })
    }
    /// The grid of K.
    pub fn k_grid(&self) -> &[f64] {
        &self.k_grid
    }
}

/// J(u_K) at one K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KEvaluation {
    /// K.
    pub k: f64,
    /// The probability estimate with its interval (Wilson for counts; the
    /// Wilson interval of the count is also reported for the sigma rules).
    pub probability: Interval,
    /// The energy term in the configured form.
    pub energy: f64,
    /// J = P - energy.
    pub j: f64,
}

/// A paired comparison of J between two K on common random numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairedComparison {
    /// The K compared against K*.
    pub k: f64,
    /// J(K*) - J(k) with Newcombe's paired interval (energy is deterministic and shifts it).
    pub difference: Interval,
    /// Whether the interval excludes zero.
    pub distinguishable: bool,
}

/// The outcome of [`direct_search`].
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    /// J on the grid.
    pub grid: Vec<KEvaluation>,
    /// Index of the best grid point.
    pub best_grid: usize,
    /// Every golden-section evaluation, in order.
    pub golden: Vec<KEvaluation>,
    /// The best K found (grid or golden).
    pub best: KEvaluation,
    /// J(K*) against its grid neighbours.
    pub neighbours: Vec<PairedComparison>,
    /// The Monte Carlo tally of the grid pass (every K of the grid, in order).
    pub grid_tally: Tally,
}

fn law<const N: usize, const M: usize>(reg: &Regulator<N, M>, k: f64, config: &SearchConfig) -> Result<Propagator<N>> {
    let sol = solve_riccati(reg, k, config.riccati)?;
    Propagator::new(reg, &ControlSchedule::riccati(reg, &sol), config.scheme)
}

fn evaluations<const N: usize, const M: usize>(
    reg: &Regulator<N, M>,
    ks: &[f64],
    config: &SearchConfig,
) -> Result<(Vec<KEvaluation>, Tally)> {
    let laws = ks.iter().map(|&k| law(reg, k, config)).collect::<Result<Vec<_>>>()?;
    let tally = simulate(&laws, &config.mc)?;
    let rho0 = config.mc.target().rho0();
    let mut out = Vec::with_capacity(ks.len());
    for (&k, lt) in ks.iter().zip(&tally.loops) {
        let count = wilson(lt.hits, tally.samples, config.level)?;
        let p = match config.rule {
            ProbabilityRule::Count => count.estimate,
            ProbabilityRule::Interpolation => EmpiricalCurve::new(&lt.sigmas)?.interpolate(rho0),
            ProbabilityRule::Parabola => EmpiricalCurve::new(&lt.sigmas)?.parabola()?.value(rho0),
        };
        let e = energy(reg, k, config.energy_method)?.get(config.energy_form);
        out.push(KEvaluation { k, probability: Interval { estimate: p, ..count }, energy: e, j: p - e });
    }
    Ok((out, tally))
}

/// Evaluates J(u_K) on the grid of K (one Monte Carlo pass on common random
/// numbers for all of them), then refines the best bracket by golden-section
/// search in log K (the same seed, so J(K) is a fixed function of K), and
/// compares J at the best K with its grid neighbours by paired intervals.
///
/// # Errors
/// For each K evaluated: the errors of [`solve_riccati`]
/// ([`Error::RiccatiEscape`], [`Error::NotConverged`],
/// [`Error::InvalidParameter`]), of [`Propagator::new`] ([`Error::Lti`]), and of
/// [`energy`] under the configured method; from the Monte Carlo pass,
/// [`Error::ScheduleLength`] if the laws differ in step count; from the
/// statistics, [`Error::InvalidParameter`] for a non-finite sigma and
/// [`Error::Singular`] when [`ProbabilityRule::Parabola`] meets fewer than
/// three distinct sigma values.
pub fn direct_search<const N: usize, const M: usize>(
    reg: &Regulator<N, M>,
    config: &SearchConfig,
) -> Result<SearchResult> {
    let (grid, grid_tally) = evaluations(reg, &config.k_grid, config)?;
    let best_grid = grid.iter().enumerate().max_by(|a, b| a.1.j.total_cmp(&b.1.j)).map_or(0, |(i, _)| i);
    let lo = config.k_grid[best_grid.saturating_sub(1)].ln();
    let hi = config.k_grid[(best_grid + 1).min(config.k_grid.len() - 1)].ln();
    let mut golden = Vec::new();
    let mut best = grid[best_grid];
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let eval = |log_k: f64| -> Result<KEvaluation> { Ok(evaluations(reg, &[log_k.exp()], config)?.0[0]) };
    if config.golden_iterations > 0 && hi > lo {
        let mut c = b - ratio * (b - a);
        let mut d = a + ratio * (b - a);
        let mut fc = eval(c)?;
        let mut fd = eval(d)?;
        golden.push(fc);
        golden.push(fd);
        for _ in 0..config.golden_iterations {
            if fc.j >= fd.j {
                b = d;
                d = c;
                fd = fc;
                c = b - ratio * (b - a);
                fc = eval(c)?;
                golden.push(fc);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + ratio * (b - a);
                fd = eval(d)?;
                golden.push(fd);
            }
        }
        for e in &golden {
            if e.j > best.j {
                best = *e;
            }
        }
    }
    // Paired comparison of K* with its grid neighbours on the same samples.
    let mut ks = vec![best.k];
    if best_grid > 0 {
        ks.push(config.k_grid[best_grid - 1]);
    }
    if best_grid + 1 < config.k_grid.len() {
        ks.push(config.k_grid[best_grid + 1]);
    }
    let (evals, tally) = evaluations(reg, &ks, config)?;
    let mut neighbours = Vec::new();
    for (other, eval_other) in evals.iter().enumerate().skip(1) {
        let both = tally.both_hits[other];
        let only_best = tally.loops[0].hits - both;
        let only_other = tally.loops[other].hits - both;
        let dp = paired_difference(both, only_best, only_other, tally.samples, config.level)?;
        let shift = -(evals[0].energy - eval_other.energy);
        let difference = Interval { estimate: dp.estimate + shift, lower: dp.lower + shift, upper: dp.upper + shift };
        neighbours.push(PairedComparison {
            k: eval_other.k,
            difference,
            distinguishable: difference.lower > 0.0 || difference.upper < 0.0,
        });
    }
    Ok(SearchResult { grid, best_grid, golden, best, neighbours, grid_tally })
}
