//! The exact probability of entering the target set: the backward Kolmogorov
//! equation that Chapter III left for further study, solved on a grid.
//!
//! For a two-state linear closed loop dx = A_cl(t) x dt + dw with white noise
//! of diffusion Q (Eq. 3.1 under u_K), the probability
//! u(x, t) = P{ |x(s)| <= R0 for some s in [t, tf] | x(t) = x }
//! solves the backward Kolmogorov equation
//!
//! u_t + (A_cl(t) x) . grad u + (1/2) tr(Q grad^2 u) = 0  outside the disk |x| < R0,
//!
//! with u = 1 on the disk, u(x, tf) = 0 outside it, and u = 0 on a far circle
//! whose radius is chosen, and checked, so that its effect is below the
//! tolerance. The equation is written in log-polar coordinates
//! (rho = ln |x|, theta), where the disk boundary is the grid line
//! rho = ln R0, discretized by second-order finite differences (first-order
//! upwind where the cell Péclet number would break the maximum principle), and
//! stepped backward in time by Crank-Nicolson with Rannacher start-up steps.
//! Each time step solves one sparse system with `faer`'s sparse LU, factorized
//! once per interval of held gain.

mod grid;
mod operator;
mod problem;
mod solve;

pub use grid::{PolarGrid, PolarGridConfig};
pub use problem::HittingProblem;
pub use solve::{HittingSolution, solve_hitting_probability};
