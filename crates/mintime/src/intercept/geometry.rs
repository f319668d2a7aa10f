//! The attacker's reachable set at a fixed final time, in closed form.
//!
//! From x0 at t0, the set R(T) of states reachable at t0 + T with Tmin <= u <= Tmax
//! is convex and compact (a linear system with a convex control set). Its
//! boundary consists of one-switch bang-bang trajectories, so:
//!
//! * membership: the rates reachable at T form [v_min(T), v_max(T)] (pure
//!   arcs). For a rate z2 inside it, the switch time matching x2(T) = z2 is
//!   unique for each sequence (dx2(T)/dt1 = e^{-a(T - t1)} (u_a - u_b)/J never
//!   vanishes) and is given in closed form; the first-Tmax trajectory has the
//!   largest angle p_hi of all admissible trajectories with that end rate and
//!   the first-Tmin one the smallest p_lo (its rate profile is the pointwise
//!   maximum, resp. minimum). So z is in R(T) iff p_lo <= z1 <= p_hi, and the
//!   continuous gap G = max(z1 - p_hi, p_lo - z1) (extended outside the rate
//!   range by the rate excess) is <= 0 exactly on R(T).
//! * distance: for any unit vector lambda, lambda . z - h(lambda) <= dist(z, R(T)),
//!   where h is the support function, attained by the bang-bang control
//!   u = Tmax where lambda^T Phi(t0 + T - s) b > 0 (one switch at most).

use nalgebra::Vector2;

use crate::{Bang, PitchPlant};

/// Membership gap of `z` in R(T): <= 0 iff inside; with the sequence that
/// attains the nearer boundary and its switch time after t0.
pub(crate) struct Gap {
    pub(crate) gap: f64,
    pub(crate) first: Bang,
    pub(crate) switch_after: f64,
}

/// The switch time (after t0) of the sequence `first` whose rate at T equals z2, clamped to [0, T].
fn matching_switch(plant: &PitchPlant, x0: &Vector2<f64>, first: Bang, horizon: f64, rate: f64) -> f64 {
    let (ua, ub) = (plant.torque(first), plant.torque(first.other()));
    let j = plant.inertia();
    let decay = (-plant.decay_rate() * horizon).exp();
    // x2(T) = e^{-aT} v0 + (ua (E(T) - E(t2)) + ub E(t2))/J with t2 = T - t1.
    let e2 = (j * (rate - decay * x0[1]) - ua * plant.rate_integral(horizon)) / (ub - ua);
    let coast = plant.rate_integral_inverse(e2.max(0.0));
    horizon - coast.clamp(0.0, horizon)
}

pub(crate) fn gap(plant: &PitchPlant, x0: &Vector2<f64>, horizon: f64, z: &Vector2<f64>) -> Gap {
    let top = plant.arc(x0, Bang::Max, horizon);
    let bottom = plant.arc(x0, Bang::Min, horizon);
    if z[1] > top[1] {
        return Gap { gap: (z[1] - top[1]) + (z[0] - top[0]).abs(), first: Bang::Max, switch_after: horizon };
    }
    if z[1] < bottom[1] {
        return Gap { gap: (bottom[1] - z[1]) + (z[0] - bottom[0]).abs(), first: Bang::Min, switch_after: horizon };
    }
    let s_hi = matching_switch(plant, x0, Bang::Max, horizon, z[1]);
    let s_lo = matching_switch(plant, x0, Bang::Min, horizon, z[1]);
    let p_hi = plant.one_switch(x0, Bang::Max, s_hi, horizon)[0];
    let p_lo = plant.one_switch(x0, Bang::Min, s_lo, horizon)[0];
    let (above, below) = (z[0] - p_hi, p_lo - z[0]);
    if above >= below {
        Gap { gap: above, first: Bang::Max, switch_after: s_hi }
    } else {
        Gap { gap: below, first: Bang::Min, switch_after: s_lo }
    }
}

/// The parts of R(T) that do not depend on the direction: the free response
/// Phi(T) x0 and the input integral int_0^T Phi(s) b ds = (PI(T), E(T))/J,
/// so that each support point costs one logarithm.
struct Reach<'a> {
    plant: &'a PitchPlant,
    free: Vector2<f64>,
    input: Vector2<f64>,
    rate_integral: f64,
}

impl<'a> Reach<'a> {
    fn new(plant: &'a PitchPlant, x0: &Vector2<f64>, horizon: f64) -> Self {
        let c = plant.coefficients(horizon);
        let free = c.apply(x0, 0.0);
        let input = Vector2::new(c.position, c.rate) / plant.inertia();
        Self { plant, free, input, rate_integral: c.rate }
    }

    /// The input integral over the last sigma seconds, where E(sigma) = e.
    fn input_to_go(&self, e: f64) -> Vector2<f64> {
        let p = self.plant;
        let a = p.decay_rate();
        let sigma = p.rate_integral_inverse(e);
        // PI(sigma) = sigma^2 phi_2(-a sigma) = (sigma - E)/a; the latter is free of cancellation for a sigma >= 1/2.
        let position = if a * sigma < 0.5 { sigma * sigma * lti::phi2(-a * sigma) } else { (sigma - e) / a };
        Vector2::new(position, e) / p.inertia()
    }

    /// The support point of R(T) in direction `lambda`: the bang-bang state maximizing lambda . x.
    fn support_point(&self, lambda: &Vector2<f64>) -> Vector2<f64> {
        // eta(sigma) = lambda^T Phi(sigma) b ~ lambda2 + (lambda1 - a lambda2) E(sigma), sigma = time to go.
        let p = self.plant;
        let slope = lambda[0] - p.decay_rate() * lambda[1];
        let end_sign = if lambda[1] != 0.0 { lambda[1] } else { slope };
        let last = if end_sign > 0.0 { Bang::Max } else { Bang::Min };
        let crossing = if slope != 0.0 { -lambda[1] / slope } else { -1.0 };
        if crossing > 0.0 && crossing < self.rate_integral {
            let late = self.input_to_go(crossing);
            self.free + (self.input - late) * p.torque(last.other()) + late * p.torque(last)
        } else {
            self.free + self.input * p.torque(last)
        }
    }
}

/// f(theta) = lambda . (z - x*(lambda)) and its slope df/dtheta = lambda_perp . (z - x*) (Danskin).
fn support_gap(reach: &Reach<'_>, z: &Vector2<f64>, theta: f64) -> (f64, f64) {
    let (s, c) = theta.sin_cos();
    let lambda = Vector2::new(c, s);
    let d = z - reach.support_point(&lambda);
    (lambda.dot(&d), Vector2::new(-s, c).dot(&d))
}

/// A lower bound on dist(z, R(T)): the maximum of f(theta) = lambda . z - h(lambda)
/// over at most `evaluations` directions, starting at angle `theta`. Every
/// direction gives a valid bound; when z is outside, f is unimodal on the arc
/// where it is positive (its superlevel cones are convex), so a bracketed
/// secant search on the slope finds the maximum, the true distance. Returns
/// the best bound and its angle.
pub(crate) fn distance_lower_bound(
    plant: &PitchPlant,
    x0: &Vector2<f64>,
    horizon: f64,
    z: &Vector2<f64>,
    theta: f64,
    evaluations: usize,
) -> (f64, f64) {
    let reach = Reach::new(plant, x0, horizon);
    let eval = |t: f64| support_gap(&reach, z, t);
    let (mut a, (f_a, mut s_a)) = (theta, eval(theta));
    let (mut best, mut best_theta) = (f_a, theta);
    let mut used = 1;
    let mut consider = |t: f64, f: f64| {
        if f > best {
            best = f;
            best_theta = t;
        }
    };
    // Expand in the uphill direction until the slope changes sign. The first
    // step is Newton's with the curvature of the boundary neglected,
    // d(slope)/d(theta) ~ -f, which overshoots slightly and so brackets at once.
    let mut step = if f_a > 0.0 { (1.5 * s_a / f_a).clamp(-0.5, 0.5) } else { 0.003f64.copysign(s_a) };
    if step.abs() < 1e-4 {
        step = 1e-4f64.copysign(s_a);
    }
    let mut b = a;
    let mut s_b = s_a;
    // An angle error e costs about f e^2 / 2 of the bound; |slope| <= 1e-3 f means e <~ 1e-3.
    let flat = |f: f64, s: f64| f > 0.0 && s.abs() <= 1e-3 * f;
    if flat(f_a, s_a) {
        return (best, best_theta);
    }
    while used < evaluations && s_b.signum() == s_a.signum() && s_a != 0.0 {
        a = b;
        s_a = s_b;
        b = a + step;
        let (f, s) = eval(b);
        used += 1;
        consider(b, f);
        s_b = s;
        step *= 2.0;
        if step.abs() > std::f64::consts::PI {
            break;
        }
    }
    // Illinois secant on the slope inside [a, b].
    let mut side = 0;
    // The bound's error is second order in the angle error, so 1e-3 rad suffices.
    while used < evaluations && s_a.signum() != s_b.signum() && (b - a).abs() > 1e-3 {
        let t = b - s_b * (b - a) / (s_b - s_a);
        let t = if t.is_finite() && (t - a) * (t - b) < 0.0 { t } else { 0.5 * (a + b) };
        let (f, s) = eval(t);
        used += 1;
        consider(t, f);
        if flat(f, s) {
            break;
        }
        if s.signum() == s_b.signum() {
            b = t;
            s_b = s;
            if side == 1 {
                s_a *= 0.5;
            }
            side = 1;
        } else {
            a = t;
            s_a = s;
            if side == -1 {
                s_b *= 0.5;
            }
            side = -1;
        }
    }
    (best, best_theta)
}

/// An upper bound on dh/dT over horizons [t_a, t_b] for the support function h(T, lambda):
/// dh/dT = lambda1 v0 + max_u c(T) (u - B v0)/J with c(T) = lambda1 E(T) + lambda2 e^{-aT}
/// (differentiate h = lambda^T Phi(T) x0 + int_0^T max_u lambda^T Phi(s) b u ds). c is
/// monotone in T, and the maximum over u is convex in c, so the window's endpoints bound it.
pub(crate) fn support_rate_bound(
    plant: &PitchPlant,
    x0: &Vector2<f64>,
    t_a: f64,
    t_b: f64,
    lambda: &Vector2<f64>,
) -> f64 {
    let c = |t: f64| {
        let k = plant.coefficients(t);
        lambda[0] * k.rate + lambda[1] * k.decay
    };
    let v0 = x0[1];
    let accel = |c: f64| {
        let hi = c * (plant.torque_max() - plant.damping() * v0);
        let lo = c * (plant.torque_min() - plant.damping() * v0);
        hi.max(lo) / plant.inertia()
    };
    lambda[0] * v0 + accel(c(t_a)).max(accel(c(t_b)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gap_sign_matches_brute_force_membership() {
        // Sample the boundary densely and test points just inside and outside it.
        let p = PitchPlant::new(1.0, 0.6, -0.8, 1.2).unwrap();
        let x0 = Vector2::new(0.2, -0.3);
        let horizon = 2.5;
        for first in [Bang::Max, Bang::Min] {
            for k in 1..40 {
                let s = horizon * k as f64 / 40.0;
                let b = p.one_switch(&x0, first, s, horizon);
                let g = gap(&p, &x0, horizon, &b);
                assert!(g.gap.abs() < 1e-12, "boundary point has gap {}", g.gap);
                let out = if first == Bang::Max { 1e-6 } else { -1e-6 };
                assert!(gap(&p, &x0, horizon, &(b + Vector2::new(out, 0.0))).gap > 0.0);
                assert!(gap(&p, &x0, horizon, &(b - Vector2::new(out, 0.0))).gap < 0.0);
            }
        }
    }

    #[test]
    fn support_point_maximizes_over_the_boundary() {
        let p = PitchPlant::new(1.3, 0.7, -0.6, 1.1).unwrap();
        let x0 = Vector2::new(0.4, 0.2);
        let reach = Reach::new(&p, &x0, 3.0);
        for k in 0..24 {
            let theta = k as f64 * std::f64::consts::PI / 12.0 + 0.1;
            let lambda = Vector2::new(theta.cos(), theta.sin());
            let best = reach.support_point(&lambda).dot(&lambda);
            let mut brute = f64::NEG_INFINITY;
            for first in [Bang::Max, Bang::Min] {
                for i in 0..=3000 {
                    brute = brute.max(p.one_switch(&x0, first, 3.0 * i as f64 / 3000.0, 3.0).dot(&lambda));
                }
            }
            assert!(best >= brute - 1e-12 && best <= brute + 1e-5, "theta {theta}: {best} vs {brute}");
        }
    }

    #[test]
    fn support_rate_matches_finite_differences() {
        // dh/dT at a single horizon is the window bound with t_a = t_b.
        let p = PitchPlant::new(1.3, 0.7, -0.6, 1.1).unwrap();
        let x0 = Vector2::new(0.4, -0.3);
        for k in 0..12 {
            let theta = k as f64 * std::f64::consts::PI / 6.0 + 0.2;
            let lambda = Vector2::new(theta.cos(), theta.sin());
            let h = |t: f64| Reach::new(&p, &x0, t).support_point(&lambda).dot(&lambda);
            let (t, d) = (1.7, 1e-6);
            let fd = (h(t + d) - h(t - d)) / (2.0 * d);
            let exact = support_rate_bound(&p, &x0, t, t, &lambda);
            assert!((fd - exact).abs() < 1e-7, "theta {theta}: {fd} vs {exact}");
        }
    }

    #[test]
    fn lower_bound_never_exceeds_true_distance() {
        let p = PitchPlant::new(1.0, 1.0, -1.0, 1.0).unwrap();
        let x0 = Vector2::zeros();
        let z = Vector2::new(3.0, 0.5);
        let (d, _) = distance_lower_bound(&p, &x0, 2.0, &z, 0.0, 20);
        // Brute-force distance to the boundary curves.
        let mut best = f64::INFINITY;
        for first in [Bang::Max, Bang::Min] {
            for k in 0..=20000 {
                let b = p.one_switch(&x0, first, 2.0 * k as f64 / 20000.0, 2.0);
                best = best.min((b - z).norm());
            }
        }
        assert!(d <= best + 1e-9 && d > 0.99 * best, "bound {d}, distance {best}");
    }
}
