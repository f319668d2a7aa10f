//! The Chapter IV scenarios: the Figure 13 schedule, switch times that reach
//! an x-plane target point, and the multi-switch minimum-time solution with
//! both inputs, all on `mintime`'s switching-time optimizer.

use mintime::{InputChannel, SwitchConfig, SwitchingProblem};

use crate::earth::{EARTH_STATES, xplane_problem};
use crate::flight::Schedule;
use crate::model::{F8Model, Input};
use crate::phase_plane::PhasePoint;
use crate::{Error, Result};

/// The chapter's Figure 13 target point: 2,600 ft, 310 ft/s.
pub const THESIS_TARGET: PhasePoint = PhasePoint { x: 2600.0, vx: 310.0 };
/// The chapter's Figure 13 intercept time (s).
pub const THESIS_INTERCEPT_TIME: f64 = 4.5;
/// The chapter's Figure 13 switch time (s): start of the second pulse.
pub const THESIS_SWITCH_TIME: f64 = 2.9;
/// The chapter's pulse width (s).
pub const THESIS_PULSE: f64 = 0.5;

/// The chapter's Figure 13 schedule: u2 = +0.05 rad/s for 0.5 s, zero until
/// 2.9 s, -0.05 for 0.5 s, zero after; u1 = 0.
pub fn thesis_schedule(model: &F8Model) -> Schedule {
    let a = model.limits().alpha_rate();
    // The durations are positive constants and the limit is finite.
    Schedule::from_trusted(vec![
        (THESIS_PULSE, Input::new(0.0, a)),
        (THESIS_SWITCH_TIME - THESIS_PULSE, Input::zeros()),
        (THESIS_PULSE, Input::new(0.0, -a)),
    ])
}

/// A schedule found by the optimizer, in both forms.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// The schedule as this crate flies it.
    pub schedule: Schedule,
    /// The optimizer's form of it.
    pub switching: mintime::Schedule<2>,
    /// Switch times of u1 and u2 that fall before the final time (s).
    pub switch_times: [Vec<f64>; 2],
    /// Final (intercept) time (s).
    pub final_time: f64,
    /// Norm of the terminal residual (ft and ft/s).
    pub residual: f64,
    /// Final time of the starting schedule (s).
    pub start_final_time: f64,
}

/// Converts an optimizer schedule into this crate's piecewise-constant schedule.
fn to_schedule(problem: &SwitchingProblem<EARTH_STATES, 2, 2>, s: &mintime::Schedule<2>) -> Result<Solved> {
    let tf = s.final_time();
    let mut times: Vec<f64> = vec![0.0, tf];
    let mut switch_times: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for (input, list) in switch_times.iter_mut().enumerate() {
        for t in s.switch_times(0.0, input) {
            if t < tf {
                list.push(t);
                times.push(t);
            }
        }
    }
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() <= 0.0);
    let mut segments = Vec::new();
    for w in times.windows(2) {
        if w[1] > w[0] {
            segments.push((w[1] - w[0], problem.input_at(s, 0.5 * (w[0] + w[1]))));
        }
    }
    let residual = problem.residual(s)?.norm();
    Ok(Solved {
        schedule: Schedule::new(segments)?,
        switching: s.clone(),
        switch_times,
        final_time: tf,
        residual,
        start_final_time: tf,
    })
}

fn unreachable_error(target: PhasePoint, final_time: f64, e: mintime::Error) -> Error {
    match e {
        mintime::Error::Infeasible { residual, .. } => {
            Error::Unreachable { target_x: target.x, target_vx: target.vx, final_time, residual }
        }
        other => Error::Mintime(other),
    }
}

/// Chapter IV's one-switch schedule that reaches `target` at `final_time`:
/// u2 = +limit for the first `THESIS_PULSE` s (kept fixed, as the chapter
/// applies it), zero until a switch time t1, -limit until t2, zero after;
/// t1 and t2 are found by `mintime` starting from the thesis's 2.9 s and
/// 3.4 s (two equations, x and vx, in two unknowns).
///
/// # Errors
/// [`Error::Unreachable`] with the best residual when no such t1, t2 exist
/// near the start; [`Error::Mintime`] for other optimizer failures.
pub fn pulse_intercept(
    model: &F8Model,
    target: PhasePoint,
    final_time: f64,
    config: &SwitchConfig,
    max_step: f64,
) -> Result<Solved> {
    let r = model.limits().roll_rate();
    let a = model.limits().alpha_rate();
    let channels =
        [InputChannel::with_levels(-r, r, vec![0.0])?, InputChannel::bang_off_bang(-a, a, true, 3)?.freeze(0)?];
    let problem = xplane_problem(model, target, channels, max_step)?;
    let start = mintime::Schedule::new(
        [vec![], vec![THESIS_PULSE, THESIS_SWITCH_TIME - THESIS_PULSE, THESIS_PULSE]],
        final_time,
    );
    let (solved, _) = problem.solve_feasible(&start, config).map_err(|e| unreachable_error(target, final_time, e))?;
    to_schedule(&problem, &solved)
}

/// Levels for a channel that may pulse either way: 0, +b, 0, -b, 0, +b, ...
fn alternating_from_zero(bound: f64, switches: usize) -> Vec<f64> {
    (0..=switches)
        .map(|k| match k % 4 {
            1 => bound,
            3 => -bound,
            _ => 0.0,
        })
        .collect()
}

/// The multi-switch minimum-time schedule with both inputs: from the
/// feasible one-switch schedule `start` (u2 only), `mintime` lowers the
/// final time with `switches` switches per input: u2 stepping through
/// +a, 0, -a, 0, +a, ... and u1 through 0, +r, 0, -r, ... (zero-level arcs
/// may shrink to nothing, which leaves a bang-bang schedule). The extra
/// arcs start with zero length at the middle of the last coast (u2) and of
/// the flight (u1), so the start is exactly the one-switch schedule.
///
/// # Errors
/// [`Error::InvalidCount`] for fewer than 4 switches; the errors of `mintime`.
pub fn minimum_time(
    model: &F8Model,
    target: PhasePoint,
    start: &Solved,
    switches: usize,
    config: &SwitchConfig,
    max_step: f64,
) -> Result<Solved> {
    if !(4..=40).contains(&switches) {
        return Err(Error::InvalidCount { what: "switches per input", value: switches, requirement: "in 3..=40" });
    }
    let r = model.limits().roll_rate();
    let a = model.limits().alpha_rate();
    let channels = [
        InputChannel::with_levels(-r, r, alternating_from_zero(r, switches))?,
        InputChannel::bang_off_bang(-a, a, true, switches)?,
    ];
    let problem = xplane_problem(model, target, channels, max_step)?;
    let tf = start.final_time;
    let d2 = start.switching.durations(1);
    let mut u2 = vec![0.0; switches];
    let used = d2.len().min(3);
    u2[..used].copy_from_slice(&d2[..used]);
    let end_of_pulses: f64 = u2.iter().sum();
    if switches > 3 {
        u2[3] = 0.5 * (tf - end_of_pulses).max(0.0);
    }
    let mut u1 = vec![0.0; switches];
    u1[0] = 0.5 * tf;
    let initial = mintime::Schedule::new([u1, u2], tf);
    let solution = problem.minimize_time(&initial, config).map_err(|e| unreachable_error(target, tf, e))?;
    let mut out = to_schedule(&problem, &solution.schedule)?;
    out.residual = solution.residual;
    out.start_final_time = solution.start_final_time;
    Ok(out)
}
