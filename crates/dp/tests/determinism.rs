//! Results are bit-identical on thread pools of 1 and 2 threads and across runs, on either
//! step kernel.

use dp::bench_support::{synthetic_nedc_convex, synthetic_nedc_like};
use dp::StateCostFn;
use dp::{solve, solve_state_dependent, solve_with_kernel, DpError, End, Kernel, Solution};

fn on_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
        .install(f)
}

fn same(a: &Solution, b: &Solution) {
    assert_eq!(a.total_cost.to_bits(), b.total_cost.to_bits());
    assert_eq!(a.states, b.states);
    assert_eq!(a.controls, b.controls);
}

#[test]
fn matrix_solve_is_thread_count_independent() {
    // 5000 states: the window is split into several chunks once it has grown. The noisy
    // rows take the reference kernel, the convex ones the convex kernel (checked).
    for (grid, cost) in [
        synthetic_nedc_like(5000, 101, 100, 11),
        synthetic_nedc_convex(9000, 101, 100, 11),
    ] {
        let one = on_pool(1, || solve(&grid, &cost)).unwrap();
        let two = on_pool(2, || solve(&grid, &cost)).unwrap();
        same(&one, &two);
        same(&one, &on_pool(2, || solve(&grid, &cost)).unwrap());
        same(&one, &on_pool(3, || solve(&grid, &cost)).unwrap());
    }
    let (grid, cost) = synthetic_nedc_convex(9000, 101, 100, 11);
    let (_, stats) = solve_with_kernel(&grid, &cost, Kernel::default()).unwrap();
    assert!(stats.fast_steps * 2 > stats.steps, "{stats:?}");
}

#[test]
fn matrix_solve_with_bounds_and_window_is_thread_count_independent() {
    let (mut grid, cost) = dp::bench_support::synthetic_dense(5000, 41, 80, 5);
    grid.end = End::Window(2400, 2700);
    grid.bounds = Some((0..=80).map(|k| (1000 + 3 * k, 4999 - 5 * k)).collect());
    let one = on_pool(1, || solve(&grid, &cost)).unwrap();
    same(&one, &on_pool(2, || solve(&grid, &cost)).unwrap());
}

#[test]
fn state_dependent_solve_and_errors_are_thread_count_independent() {
    let (grid, cost) = dp::bench_support::synthetic_nedc_like(5000, 41, 50, 2);
    let f = StateCostFn::new(50, |k, x, j| cost.get(k, j) * (1.0 + (x % 7) as f64 * 1e-3));
    let one = on_pool(1, || solve_state_dependent(&grid, &f)).unwrap();
    same(
        &one,
        &on_pool(2, || solve_state_dependent(&grid, &f)).unwrap(),
    );
    // Many NaNs all over the grid: the same one is reported whatever the pool.
    let bad = StateCostFn::new(50, |k, x, j| {
        if k > 30 && x % 97 == 0 {
            f64::NAN
        } else {
            cost.get(k, j)
        }
    });
    let e1 = on_pool(1, || solve_state_dependent(&grid, &bad)).unwrap_err();
    let e2 = on_pool(2, || solve_state_dependent(&grid, &bad)).unwrap_err();
    assert!(matches!(e1, DpError::InvalidGrid { .. }));
    assert_eq!(e1, e2);
}

/// The same problem built twice is the same problem, and repeated solves on either kernel
/// give the same solution, bit for bit.
#[test]
fn repeated_solves_are_identical_on_either_kernel() {
    let make = || synthetic_nedc_convex(3000, 61, 90, 4);
    let (g1, c1) = make();
    let (g2, c2) = make();
    assert_eq!((&g1, &c1), (&g2, &c2));
    let first = solve(&g1, &c1).unwrap();
    for kernel in [Kernel::default(), Kernel::Reference, Kernel::default()] {
        same(&first, &solve_with_kernel(&g2, &c2, kernel).unwrap().0);
    }
}
