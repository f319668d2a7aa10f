//! Criterion benches of `lti`'s hot paths: exp(A t), ZOH discretization,
//! Van Loan noise discretization, the pitch model's closed form, and RK4.

use std::hint::black_box;
use std::ops::ControlFlow;

use criterion::{Criterion, criterion_group, criterion_main};
use lti::{PitchModel, StateSpace, TimeGrid, discretize_noise, transition_matrix};
use nalgebra::{Matrix2, Matrix6, Vector2};

fn benches(c: &mut Criterion) {
    let a2 = Matrix2::new(0.0, 1.0, -2.0, -3.0);
    c.bench_function("expm 2x2 (Chapter III plant, t = 0.1)", |b| {
        b.iter(|| transition_matrix(black_box(&a2), black_box(0.1)))
    });
    #[rustfmt::skip]
    let a6 = Matrix6::from_row_slice(&[
        -0.996, 0.0, 0.0, 0.0, 0.0, 0.0,
        0.021, 0.0, 0.0, 0.0, 0.0, 0.0,
        1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, -0.822, 0.002, 0.0,
        0.0, 0.0, 0.0, 0.0, -0.083, -32.163,
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
    ]);
    c.bench_function("expm 6x6 (F-8 Eq. 4.1, t = 1)", |b| b.iter(|| transition_matrix(black_box(&a6), black_box(1.0))));
    let plant = StateSpace::new(a2, Vector2::new(0.0, 1.0)).unwrap_or_else(|e| panic!("{e}"));
    c.bench_function("zoh discretize 2x1", |b| b.iter(|| plant.discretize(black_box(0.1))));
    c.bench_function("van loan 2x2", |b| b.iter(|| discretize_noise(black_box(&a2), &Matrix2::identity(), 0.1)));
    let pitch = PitchModel::new(1.0, 1.0).unwrap_or_else(|e| panic!("{e}"));
    c.bench_function("pitch closed-form response (Eq. 2.8)", |b| {
        b.iter(|| pitch.response_unchecked(black_box(&Vector2::new(0.1, 0.2)), black_box(1.0), black_box(0.7)))
    });
    let grid = TimeGrid::new(0.0, 3.0, 0.1).unwrap_or_else(|e| panic!("{e}"));
    c.bench_function("rk4 30 steps 2 states", |b| {
        b.iter(|| {
            lti::integrate(
                &grid,
                black_box(&Vector2::new(1.0, 1.0)),
                |_, x| a2 * x,
                |_, _, _| ControlFlow::Continue(()),
            )
        })
    });
}

criterion_group!(group, benches);
criterion_main!(group);
