//! The discrete generator L u = M u + g of the backward Kolmogorov equation
//! on the log-polar grid, for one constant drift matrix.

use nalgebra::{Matrix2, Vector2};

use super::grid::PolarGrid;

/// The generator as a sparse matrix in triplet form plus the boundary term:
/// L u = M u + g, where g carries u = 1 on the target circle (u = 0 on the
/// far circle contributes nothing).
pub(crate) struct Generator {
    pub(crate) triplets: Vec<(usize, usize, f64)>,
    pub(crate) boundary: Vec<f64>,
}

/// Coefficients of L u = a_rr u_rhorho + a_rt u_rhotheta + a_tt u_thetatheta + b_r u_rho + b_t u_theta
/// at radius r and angle theta, for drift A x + c and diffusion Q.
///
/// With e_r = (cos, sin), e_t = (-sin, cos), q_rr = e_r'Q e_r, q_rt = e_r'Q e_t,
/// q_tt = e_t'Q e_t, the polar Hessian H_rr = u_rr, H_rt = u_rt/r - u_t/r^2,
/// H_tt = u_tt/r^2 + u_r/r and rho = ln r give
/// (1/2) tr(Q H) = (1/2) e^{-2 rho} [q_rr (u_pp - u_p) + 2 q_rt (u_pt - u_t) + q_tt (u_tt + u_p)]
/// and (A x) . grad u = (e_r'A e_r) u_p + (e_t'A e_r) u_t.
fn coefficients(a: &Matrix2<f64>, c_drift: &Vector2<f64>, q: &Matrix2<f64>, r: f64, theta: f64) -> [f64; 5] {
    let (s, c) = theta.sin_cos();
    let er = Vector2::new(c, s);
    let et = Vector2::new(-s, c);
    let q_rr = er.dot(&(q * er));
    let q_rt = er.dot(&(q * et));
    let q_tt = et.dot(&(q * et));
    let w = 1.0 / (r * r);
    let a_rr = 0.5 * w * q_rr;
    let a_rt = w * q_rt;
    let a_tt = 0.5 * w * q_tt;
    // A constant drift c adds (c . e_r) u_r + (c . e_t / r) u_t = (c . e_r / r) u_p + (c . e_t / r) u_t.
    let b_r = er.dot(&(a * er)) + er.dot(c_drift) / r + 0.5 * w * (q_tt - q_rr);
    let b_t = et.dot(&(a * er)) + et.dot(c_drift) / r - w * q_rt;
    [a_rr, a_rt, a_tt, b_r, b_t]
}

/// Weights (minus, centre, plus) of a u'' + b u' on a uniform step h:
/// central differences where they keep the off-diagonal weights
/// non-negative (cell Péclet |b| h / (2 a) <= 1), first-order upwind
/// otherwise, so the scheme keeps the discrete maximum principle.
fn one_dimensional(a: f64, b: f64, h: f64) -> (f64, f64, f64) {
    let diffusion = a / (h * h);
    if b.abs() * h <= 2.0 * a {
        let adv = b / (2.0 * h);
        (diffusion - adv, -2.0 * diffusion, diffusion + adv)
    } else if b > 0.0 {
        (diffusion, -2.0 * diffusion - b / h, diffusion + b / h)
    } else {
        (diffusion - b / h, -2.0 * diffusion + b / h, diffusion)
    }
}

impl Generator {
    /// Assembles the generator for drift `a` and diffusion `q` on `grid`.
    pub(crate) fn assemble(grid: &PolarGrid, a: &Matrix2<f64>, c_drift: &Vector2<f64>, q: &Matrix2<f64>) -> Self {
        let (nr, nt) = grid.shape();
        let n = grid.unknowns();
        let (hr, ht) = (grid.h_rho, grid.h_theta());
        let mut triplets = Vec::with_capacity(n * 9);
        let mut boundary = vec![0.0; n];
        for i in 1..nr {
            let r = grid.radius(i);
            for j in 0..nt {
                let row = grid.index(i, j);
                let [a_rr, a_rt, a_tt, b_r, b_t] = coefficients(a, c_drift, q, r, grid.angle(j));
                let (rm, rc, rp) = one_dimensional(a_rr, b_r, hr);
                let (tm, tc, tp) = one_dimensional(a_tt, b_t, ht);
                let jm = (j + nt - 1) % nt;
                let jp = (j + 1) % nt;
                triplets.push((row, row, rc + tc));
                // Radial neighbours: node 0 is the target circle (u = 1), node nr the far circle (u = 0).
                if i == 1 {
                    boundary[row] += rm;
                } else {
                    triplets.push((row, grid.index(i - 1, j), rm));
                }
                if i + 1 < nr {
                    triplets.push((row, grid.index(i + 1, j), rp));
                }
                triplets.push((row, grid.index(i, jm), tm));
                triplets.push((row, grid.index(i, jp), tp));
                if a_rt != 0.0 {
                    let m = a_rt / (4.0 * hr * ht);
                    for (di, dj, sign) in [(1i64, 1i64, 1.0), (1, -1, -1.0), (-1, 1, -1.0), (-1, -1, 1.0)] {
                        let ii = (i as i64 + di) as usize;
                        let jj = ((j as i64 + dj).rem_euclid(nt as i64)) as usize;
                        if ii == 0 {
                            boundary[row] += sign * m;
                        } else if ii < nr {
                            triplets.push((row, grid.index(ii, jj), sign * m));
                        }
                    }
                }
            }
        }
        Self { triplets, boundary }
    }

    /// y = x + s M x + t g, the explicit half of a Crank-Nicolson step.
    pub(crate) fn apply_explicit(&self, x: &[f64], s: f64, t: f64, y: &mut [f64]) {
        for (yi, (xi, gi)) in y.iter_mut().zip(x.iter().zip(&self.boundary)) {
            *yi = xi + t * gi;
        }
        for &(row, col, v) in &self.triplets {
            y[row] += s * v * x[col];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polar_coefficients_of_the_laplacian() {
        // Q = I, A = 0: (1/2) Laplacian = (1/2) r^-2 (u_pp + u_tt).
        let c = coefficients(&Matrix2::zeros(), &Vector2::zeros(), &Matrix2::identity(), 2.0, 0.7);
        assert!((c[0] - 0.125).abs() < 1e-15 && c[1].abs() < 1e-15 && (c[2] - 0.125).abs() < 1e-15);
        assert!(c[3].abs() < 1e-15 && c[4].abs() < 1e-15);
    }

    #[test]
    fn polar_coefficients_of_a_rotation_and_a_dilation() {
        // A = [[d, -w], [w, d]]: radial drift d (per unit log radius), angular drift w.
        let (d, w) = (-0.4, 1.3);
        let a = Matrix2::new(d, -w, w, d);
        let c = coefficients(&a, &Vector2::zeros(), &Matrix2::zeros(), 3.0, 2.1);
        assert!((c[3] - d).abs() < 1e-15 && (c[4] - w).abs() < 1e-15);
    }

    #[test]
    fn upwinding_keeps_weights_non_negative() {
        for (a, b, h) in [(1.0, 0.5, 0.1), (0.01, 3.0, 0.1), (0.01, -3.0, 0.1)] {
            let (m, c, p) = one_dimensional(a, b, h);
            assert!(m >= 0.0 && p >= 0.0 && c <= 0.0);
            assert!((m + c + p).abs() < 1e-12, "rows of a generator sum to zero");
        }
    }
}
