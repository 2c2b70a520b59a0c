//! Criterion benchmarks of the solver on synthetic NEDC-shaped problems.
//!
//! `cargo bench -p dp` runs the 100 J grid (15 500 states × 213 controls × 1180 steps, the
//! issue's ≤ 0.25 s target), the dense worst case of the same size, and the 1000 J and
//! 500 J grids, and a state-dependent solve. The 10 J grid (a few seconds a solve) is timed
//! by `examples/solve_synthetic.rs`.

use criterion::{criterion_group, criterion_main, Criterion};
use dp::bench_support::{nedc_like_for_grid_step, synthetic_dense};
use std::hint::black_box;
use std::time::Duration;

fn nedc(c: &mut Criterion) {
    let mut g = c.benchmark_group("nedc_like");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    for step in [1000, 500, 100] {
        let (grid, cost) = nedc_like_for_grid_step(step, 1);
        g.bench_function(format!("{step}J"), |b| {
            b.iter(|| dp::solve(black_box(&grid), black_box(&cost)).unwrap())
        });
    }
    let (grid, cost) = synthetic_dense(15_500, 213, 1180, 1);
    g.bench_function("100J_dense", |b| {
        b.iter(|| dp::solve(black_box(&grid), black_box(&cost)).unwrap())
    });
    g.finish();
}

fn state_dependent(c: &mut Criterion) {
    let mut g = c.benchmark_group("state_dependent");
    g.sample_size(10);
    let (grid, cost) = nedc_like_for_grid_step(1000, 1);
    g.bench_function("1000J", |b| {
        b.iter(|| dp::solve_state_dependent(black_box(&grid), black_box(&cost)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, nedc, state_dependent);
criterion_main!(benches);
