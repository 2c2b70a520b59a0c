//! Results are bit-identical on thread pools of 1 and 2 threads and across runs.

use dp::{solve, solve_state_dependent, DpError, End, Grid, Solution, StateCostFn};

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
    // 5000 states: the window is split into several chunks once it has grown.
    let (grid, cost) = dp::bench_support::synthetic_nedc_like(5000, 101, 100, 11);
    let one = on_pool(1, || solve(&grid, &cost)).unwrap();
    let two = on_pool(2, || solve(&grid, &cost)).unwrap();
    same(&one, &two);
    same(&one, &on_pool(2, || solve(&grid, &cost)).unwrap());
    same(&one, &on_pool(3, || solve(&grid, &cost)).unwrap());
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

#[test]
fn unchanged_grid_step_gives_unchanged_answer() {
    let make = || dp::bench_support::synthetic_nedc_like(3000, 61, 90, 4);
    let (g1, c1) = make();
    let (g2, c2) = make();
    assert_eq!((&g1, &c1), (&g2, &c2));
    same(&solve(&g1, &c1).unwrap(), &solve(&g2, &c2).unwrap());
    let _ = Grid::new(1, 0, End::Exact(0), vec![0]);
}
