//! Wall-clock timing: the median of repeated batches, so one noisy moment on
//! a shared machine does not decide a figure.

use std::hint::black_box;
use std::time::Instant;

/// Median seconds per call of `f`, from `samples` batches each long enough
/// to take about `batch_seconds` (the batch size is found by doubling).
pub(crate) fn median_seconds_per_call<R>(samples: usize, batch_seconds: f64, mut f: impl FnMut() -> R) -> f64 {
    let mut calls = 1usize;
    loop {
        let start = Instant::now();
        for _ in 0..calls {
            black_box(f());
        }
        if start.elapsed().as_secs_f64() >= batch_seconds / 4.0 || calls >= 1 << 30 {
            break;
        }
        calls *= 2;
    }
    let calls = calls.saturating_mul(4).max(1);
    let mut per_call: Vec<f64> = (0..samples)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..calls {
                black_box(f());
            }
            start.elapsed().as_secs_f64() / calls as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[per_call.len() / 2]
}

/// Median wall-clock seconds of `repeats` runs of one long job.
pub(crate) fn median_seconds_of_runs<R>(repeats: usize, mut f: impl FnMut() -> R) -> f64 {
    let mut times: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}
