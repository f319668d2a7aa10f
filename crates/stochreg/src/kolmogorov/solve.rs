//! Backward time stepping (Crank-Nicolson with Rannacher start-up) and the
//! solution u(x, t0).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, Mat, Par};
use nalgebra::Vector2;

use super::grid::{PolarGrid, PolarGridConfig};
use super::operator::Generator;
use super::problem::HittingProblem;
use crate::{Error, Result};

/// u(x, t0) on the grid: the probability of entering the target set at some
/// time in [t0, tf] from each grid node.
#[derive(Debug, Clone)]
pub struct HittingSolution {
    grid: PolarGrid,
    target_radius: f64,
    /// Interior values, indexed as `PolarGrid::index`.
    values: Vec<f64>,
}

impl HittingSolution {
    /// The grid the solution lives on.
    pub fn grid(&self) -> &PolarGrid {
        &self.grid
    }

    /// The probability at the point the grid was aligned with (a grid node,
    /// so no interpolation error).
    pub fn at_aligned_point(&self) -> f64 {
        self.values[self.grid.index(self.grid.point_node, 0)]
    }

    /// The probability at any point: 1 inside the target, 0 beyond the far
    /// boundary, bilinear in (ln r, theta) between nodes.
    pub fn at(&self, x: &Vector2<f64>) -> f64 {
        let r = x.norm();
        if r <= self.target_radius {
            return 1.0;
        }
        let (nr, nt) = self.grid.shape();
        let p = (r.ln() - self.grid.rho0) / self.grid.h_rho;
        if !p.is_finite() || p >= nr as f64 {
            return 0.0;
        }
        let theta = x[1].atan2(x[0]) - self.grid.theta0;
        let q = theta.rem_euclid(std::f64::consts::TAU) / self.grid.h_theta();
        let (i, fi) = (p.floor() as usize, p - p.floor());
        let (j, fj) = ((q.floor() as usize) % nt, q - q.floor());
        let jp = (j + 1) % nt;
        let node = |i: usize, j: usize| -> f64 {
            if i == 0 {
                1.0
            } else if i >= nr {
                0.0
            } else {
                self.values[self.grid.index(i, j)]
            }
        };
        let lower = node(i, j) * (1.0 - fj) + node(i, jp) * fj;
        let upper = node(i + 1, j) * (1.0 - fj) + node(i + 1, jp) * fj;
        lower * (1.0 - fi) + upper * fi
    }
}

fn sparse_error(_: impl std::fmt::Debug) -> Error {
    Error::SparseSolve { what: "sparse LU of (I - tau/2 M)" }
}

/// Factorized (I - (tau/2) M) for one interval, reusing one symbolic analysis.
struct Factor {
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    solve_buffer: MemBuffer,
}

impl Factor {
    fn new(generator: &Generator, n: usize, half_tau: f64, symbolic: Option<&SymbolicLu<usize>>) -> Result<Self> {
        let mut entries: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(generator.triplets.len() + n);
        for i in 0..n {
            entries.push(Triplet::new(i, i, 1.0));
        }
        for &(r, c, v) in &generator.triplets {
            entries.push(Triplet::new(r, c, -half_tau * v));
        }
        let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &entries).map_err(sparse_error)?;
        let symbolic = match symbolic {
            Some(s) => s.clone(),
            None => factorize_symbolic_lu(matrix.symbolic(), Default::default()).map_err(sparse_error)?,
        };
        let mut numeric = NumericLu::new();
        // Sequential on purpose: the result must not depend on the thread count.
        let mut buffer = MemBuffer::try_new(symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()))
            .map_err(sparse_error)?;
        symbolic
            .factorize_numeric_lu(
                &mut numeric,
                matrix.as_ref(),
                Par::Seq,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map_err(sparse_error)?;
        let solve_buffer =
            MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq)).map_err(sparse_error)?;
        Ok(Self { symbolic, numeric, solve_buffer })
    }

    fn solve_in_place(&mut self, rhs: &mut Mat<f64>) -> Result<()> {
        // The numeric factors came from this symbolic analysis (see `Factor::new`).
        let lu = faer::sparse::linalg::lu::LuRef::new_unchecked(&self.symbolic, &self.numeric);
        lu.solve_in_place_with_conj(Conj::No, rhs.as_mut(), Par::Seq, MemStack::new(&mut self.solve_buffer));
        Ok(())
    }
}

/// Solves the backward Kolmogorov equation of `problem` on the grid of
/// `config`, aligned with `point`, and returns u(x, t0).
///
/// Time stepping: each interval of constant drift is split into
/// `config.substeps` steps of tau; the interval touching tf starts with four
/// backward-Euler steps of tau/2 (Rannacher smoothing of the discontinuous
/// terminal data), every other step is Crank-Nicolson. Both use the same
/// matrix I - (tau/2) M, factorized once per interval.
///
/// # Errors
/// The errors of [`PolarGrid::new`] for `config`, the problem's target radius
/// and `point` ([`Error::InvalidParameter`], [`Error::GridTooCoarse`]), and
/// [`Error::SparseSolve`] if assembling or factorizing a time-step matrix fails.
pub fn solve_hitting_probability(
    problem: &HittingProblem,
    config: &PolarGridConfig,
    point: &Vector2<f64>,
) -> Result<HittingSolution> {
    let grid = PolarGrid::new(config, problem.target_radius(), point)?;
    let n = grid.unknowns();
    let tau = problem.dt() / config.substeps as f64;
    let half = 0.5 * tau;
    // u(x, tf) = 0 outside the target.
    let mut u = Mat::<f64>::zeros(n, 1);
    // Buffers reused by every Crank-Nicolson step (no allocation inside the time loop).
    let mut current = vec![0.0; n];
    let mut scratch = vec![0.0; n];
    let mut symbolic: Option<SymbolicLu<usize>> = None;
    for (k, a) in problem.drift().iter().enumerate().rev() {
        let generator = Generator::assemble(&grid, a, &problem.offsets()[k], problem.diffusion());
        let mut factor = Factor::new(&generator, n, half, symbolic.as_ref())?;
        symbolic.get_or_insert_with(|| factor.symbolic.clone());
        let last_interval = k + 1 == problem.drift().len();
        let mut remaining = config.substeps;
        if last_interval {
            // Four implicit Euler steps of tau/2 cover the first two steps.
            for _ in 0..4 {
                for i in 0..n {
                    u[(i, 0)] += half * generator.boundary[i];
                }
                factor.solve_in_place(&mut u)?;
            }
            remaining -= 2;
        }
        for _ in 0..remaining {
            for (i, c) in current.iter_mut().enumerate() {
                *c = u[(i, 0)];
            }
            generator.apply_explicit(&current, half, tau, &mut scratch);
            for i in 0..n {
                u[(i, 0)] = scratch[i];
            }
            factor.solve_in_place(&mut u)?;
        }
    }
    let values: Vec<f64> = (0..n).map(|i| u[(i, 0)]).collect();
    Ok(HittingSolution { grid, target_radius: problem.target_radius(), values })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix2;

    /// Steady state of x' = -a x + w (Q = I) in the annulus R0 < r < R1:
    /// u(r) = int_r^R1 e^{a s^2}/s ds / int_R0^R1 e^{a s^2}/s ds (Simpson, 20000 panels).
    fn ou_steady_state(a: f64, r0: f64, r1: f64, r: f64) -> f64 {
        let f = |s: f64| (a * s * s).exp() / s;
        let simpson = |lo: f64, hi: f64| {
            let n = 20_000;
            let h = (hi - lo) / n as f64;
            let mut acc = f(lo) + f(hi);
            for k in 1..n {
                acc += f(lo + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
            }
            acc * h / 3.0
        };
        simpson(r, r1) / simpson(r0, r1)
    }

    fn long_horizon(a: f64) -> HittingProblem {
        HittingProblem::new(0.0, 0.25, vec![Matrix2::identity() * (-a); 400], Matrix2::identity(), 0.3).unwrap()
    }

    fn config(radial: usize, angular: usize) -> PolarGridConfig {
        PolarGridConfig { radial_cells_to_point: radial, angular_cells: angular, far_radius: 3.0, substeps: 2 }
    }

    #[test]
    fn brownian_steady_state_is_exact_in_log_radius() {
        // Harmonic in 2-D: u = ln(R1/r)/ln(R1/R0), linear in rho, so the scheme is exact.
        let s = solve_hitting_probability(&long_horizon(0.0), &config(8, 8), &Vector2::new(1.0, 0.0)).unwrap();
        let r1 = s.grid().far_radius();
        let exact = (r1 / 1.0f64).ln() / (r1 / 0.3f64).ln();
        assert!((s.at_aligned_point() - exact).abs() < 1e-9, "{} vs {exact}", s.at_aligned_point());
    }

    #[test]
    fn ou_steady_state_converges_at_second_order() {
        let mut errors = Vec::new();
        for radial in [8, 16, 32] {
            let s = solve_hitting_probability(&long_horizon(0.5), &config(radial, 8), &Vector2::new(1.0, 0.0)).unwrap();
            let exact = ou_steady_state(0.5, 0.3, s.grid().far_radius(), 1.0);
            errors.push((s.at_aligned_point() - exact).abs());
        }
        // The far radius is rounded to whole cells differently at level 1; judge the last halving.
        let ratio = errors[1] / errors[2];
        assert!(ratio > 3.0 && errors[2] < 5e-4, "errors {errors:?}");
    }

    #[test]
    fn rotating_the_problem_leaves_the_probability_unchanged() {
        // Anisotropic Q exercises the mixed derivative; a rotation R maps
        // (A, Q, x0) to (R A R', R Q R', R x0) with the same probability.
        let a = Matrix2::new(-0.5, 1.0, -1.5, -1.0);
        let q = Matrix2::new(1.0, 0.4, 0.4, 0.5);
        let (s, c) = 0.9f64.sin_cos();
        let rot = Matrix2::new(c, -s, s, c);
        let x0 = Vector2::new(0.8, 0.6);
        let cfg = PolarGridConfig { radial_cells_to_point: 24, angular_cells: 96, far_radius: 5.0, substeps: 4 };
        let p1 = HittingProblem::new(0.0, 0.1, vec![a; 10], q, 0.3).unwrap();
        let p2 =
            HittingProblem::new(0.0, 0.1, vec![rot * a * rot.transpose(); 10], rot * q * rot.transpose(), 0.3).unwrap();
        let u1 = solve_hitting_probability(&p1, &cfg, &x0).unwrap().at_aligned_point();
        let u2 = solve_hitting_probability(&p2, &cfg, &(rot * x0)).unwrap().at_aligned_point();
        assert!(u1 > 0.05 && u1 < 0.95, "a non-trivial probability: {u1}");
        assert!((u1 - u2).abs() < 2e-3, "{u1} vs {u2}");
    }

    #[test]
    fn probability_grows_with_the_horizon_and_stays_in_unit_interval() {
        let a = Matrix2::new(0.0, 1.0, -2.0, -3.0);
        let cfg = config(16, 32);
        let mut last = 0.0;
        for intervals in [2, 5, 10, 20] {
            let p = HittingProblem::new(0.0, 0.1, vec![a; intervals], Matrix2::identity(), 0.3).unwrap();
            let s = solve_hitting_probability(&p, &PolarGridConfig { far_radius: 4.0, ..cfg }, &Vector2::new(1.0, 1.0))
                .unwrap();
            let u = s.at_aligned_point();
            assert!(u >= last - 1e-9 && (0.0..=1.0).contains(&u), "u = {u} after {intervals} intervals");
            last = u;
            // Interpolation agrees with the node value at the node.
            assert!((s.at(&Vector2::new(1.0, 1.0)) - u).abs() < 1e-12);
            assert_eq!(s.at(&Vector2::new(0.1, 0.0)), 1.0);
            assert_eq!(s.at(&Vector2::new(100.0, 0.0)), 0.0);
        }
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let a = Matrix2::new(0.0, 1.0, -2.0, -3.0);
        let q = Matrix2::identity();
        assert!(matches!(HittingProblem::new(0.0, 0.1, vec![a], q, 0.0), Err(Error::InvalidParameter { .. })));
        assert!(matches!(
            HittingProblem::new(0.0, 0.1, vec![Matrix2::new(f64::NAN, 0.0, 0.0, 0.0)], q, 0.3),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(HittingProblem::new(0.0, 0.1, vec![a], Matrix2::zeros(), 0.3).is_err());
        assert!(HittingProblem::new(0.0, 0.0, vec![a], q, 0.3).is_err());
        assert!(HittingProblem::new(0.0, 0.1, vec![], q, 0.3).is_err());
        let p = HittingProblem::new(0.0, 0.1, vec![a], q, 0.3).unwrap();
        let x0 = Vector2::new(1.0, 1.0);
        let coarse = PolarGridConfig { radial_cells_to_point: 1, angular_cells: 32, far_radius: 4.0, substeps: 2 };
        assert!(matches!(solve_hitting_probability(&p, &coarse, &x0), Err(Error::GridTooCoarse { .. })));
        let coarse = PolarGridConfig { radial_cells_to_point: 8, angular_cells: 4, ..coarse };
        assert!(matches!(solve_hitting_probability(&p, &coarse, &x0), Err(Error::GridTooCoarse { .. })));
        let inside = solve_hitting_probability(&p, &PolarGridConfig::refined(1, 4.0), &Vector2::new(0.1, 0.0));
        assert!(matches!(inside, Err(Error::InvalidParameter { .. })));
        let far = solve_hitting_probability(&p, &PolarGridConfig::refined(1, 1.0), &x0);
        assert!(matches!(far, Err(Error::InvalidParameter { .. })));
    }
}
