//! The solver against exhaustive enumeration, plus handwritten cases with known answers.

mod common;

use common::{check_path, counted, small_problem};
use dp::{brute_force, solve, solve_with_progress, CostMatrix, DpError, End, Grid};
use proptest::prelude::*;

/// The optimum bit for bit (both sum the move costs in step order), the path feasible at
/// that cost, or the same error. A case counts where a path exists.
#[test]
fn matches_brute_force() {
    counted(
        "brute force",
        2000,
        0.2,
        small_problem(),
        |(grid, cost)| match (solve(&grid, &cost), brute_force(&grid, &cost)) {
            (Ok(d), Ok(b)) => {
                prop_assert_eq!(d.total_cost.to_bits(), b.total_cost.to_bits());
                prop_assert_eq!(
                    check_path(&grid, &cost, &d).to_bits(),
                    d.total_cost.to_bits()
                );
                Ok(true)
            }
            (Err(e1), Err(e2)) => {
                prop_assert_eq!(e1, e2);
                Ok(false)
            }
            (dp, bf) => Err(TestCaseError::fail(format!(
                "solver {dp:?} but brute force {bf:?}"
            ))),
        },
    );
}

#[test]
fn charge_early_discharge_late() {
    let grid = Grid::new(3, 1, End::Exact(1), vec![-1, 0, 1]);
    #[rustfmt::skip]
    let cost = CostMatrix::new(3, 3, vec![
        5.0, 1.0, 0.5,
        9.0, 1.0, f64::INFINITY,
        0.0, 1.0, 9.0,
    ]).unwrap();
    let sol = solve(&grid, &cost).unwrap();
    assert_eq!(sol.total_cost, 1.5);
    assert_eq!(sol.states, vec![1, 2, 2, 1]);
    assert_eq!(sol.controls, vec![2, 1, 0]);
}

/// Equal costs everywhere: the end state is fixed, and going back the smallest control
/// index with an optimal predecessor wins at each step.
#[test]
fn ties_take_the_smallest_control_going_back() {
    let grid = Grid::new(3, 1, End::Exact(1), vec![-1, 0, 1]);
    let cost = CostMatrix::new(2, 3, vec![1.0; 6]).unwrap();
    let sol = solve(&grid, &cost).unwrap();
    assert_eq!(sol.total_cost, 2.0);
    // last step: control 0 (−1) from state 2, which state 1 reached with control 2 (+1).
    assert_eq!(sol.controls, vec![2, 0]);
    assert_eq!(sol.states, vec![1, 2, 1]);
}

#[test]
fn ties_among_end_states_take_the_lowest() {
    let grid = Grid::new(5, 2, End::Window(1, 3), vec![-1, 0, 1]);
    let cost = CostMatrix::new(1, 3, vec![1.0; 3]).unwrap();
    let sol = solve(&grid, &cost).unwrap();
    assert_eq!(sol.states, vec![2, 1]);
}

/// Bounds forbid the cheap route through the top state, forcing the dearer one.
#[test]
fn bounds_force_a_detour() {
    let mut grid = Grid::new(4, 1, End::Exact(1), vec![-1, 0, 1]);
    // going up then down is free, staying costs 1 per step, going down then up 3
    let cost = CostMatrix::new(2, 3, vec![1.5, 1.0, 0.0, 0.0, 1.0, 1.5]).unwrap();
    assert_eq!(solve(&grid, &cost).unwrap().total_cost, 0.0);
    grid.bounds = Some(vec![(0, 3), (0, 1), (0, 3)]);
    let sol = solve(&grid, &cost).unwrap();
    assert_eq!(sol.total_cost, 2.0);
    assert_eq!(sol.states, vec![1, 1, 1]);
}

#[test]
fn zero_steps() {
    let grid = Grid::new(4, 2, End::Window(1, 2), vec![0]);
    let cost = CostMatrix::new(0, 1, vec![]).unwrap();
    let sol = solve(&grid, &cost).unwrap();
    assert_eq!(
        (sol.total_cost, sol.states, sol.controls),
        (0.0, vec![2], vec![])
    );
    let grid = Grid::new(4, 3, End::Window(1, 2), vec![0]);
    assert_eq!(
        solve(&grid, &cost),
        Err(DpError::Infeasible {
            from_step: 0,
            n_steps: 0
        })
    );
}

#[test]
fn progress_counts_every_step_in_order() {
    let grid = Grid::new(10, 5, End::Exact(5), vec![-1, 0, 1]);
    let cost = CostMatrix::new(7, 3, vec![1.0; 21]).unwrap();
    let seen = std::sync::Mutex::new(Vec::new());
    solve_with_progress(&grid, &cost, &|k| seen.lock().unwrap().push(k)).unwrap();
    assert_eq!(seen.into_inner().unwrap(), (1..=7).collect::<Vec<_>>());
}

/// A medium-sized problem with standstill steps, through the vectorised and parallel
/// paths, against a simple reference DP written here from the textbook recursion.
#[test]
fn synthetic_problem_matches_reference_dp() {
    let (grid, cost) = dp::bench_support::synthetic_nedc_like(3001, 41, 60, 7);
    let sol = solve(&grid, &cost).unwrap();
    assert_eq!(Some(sol.total_cost), reference_dp(&grid, &cost));
    assert_eq!(check_path(&grid, &cost, &sol), sol.total_cost);
}

/// The textbook recursion over every state and control, with bounds and end window:
/// the optimal total, or `None` when no finite path exists.
fn reference_dp(grid: &Grid, cost: &CostMatrix) -> Option<f64> {
    let n = grid.n_states;
    let allowed = |k: usize, y: i64| {
        (0..n as i64).contains(&y)
            && match &grid.bounds {
                Some(b) => (b[k].0 as i64..=b[k].1 as i64).contains(&y),
                None => true,
            }
    };
    let mut j = vec![f64::INFINITY; n];
    if allowed(0, grid.x0 as i64) {
        j[grid.x0] = 0.0;
    }
    for k in 0..cost.n_steps() {
        let mut next = vec![f64::INFINITY; n];
        for (x, &jx) in j.iter().enumerate() {
            for (c, &d) in grid.u_steps.iter().enumerate() {
                let y = x as i64 + d;
                if allowed(k + 1, y) {
                    let v = jx + cost.get(k, c);
                    if v < next[y as usize] {
                        next[y as usize] = v;
                    }
                }
            }
        }
        j = next;
    }
    let (lo, hi) = grid.end.range();
    let best = j[lo..=hi].iter().copied().fold(f64::INFINITY, f64::min);
    (best < f64::INFINITY).then_some(best)
}

/// Problems with many controls (where the solver prunes) and costs that are random,
/// tied, linear in the shift (pruning fails) or convex, with infeasible bands.
fn many_controls() -> impl Strategy<Value = (Grid, CostMatrix)> {
    (
        40usize..300,
        16usize..45,
        1usize..25,
        0u8..4,
        any::<u64>(),
        any::<bool>(),
    )
        .prop_map(|(n, half, n_steps, kind, seed, bounded)| {
            let mut r = dp::bench_support::SplitMix64::new(seed);
            let half = half.min(n / 2 - 1) as i64;
            let u: Vec<i64> = (-half..=half).collect();
            let m = u.len();
            let x0 = r.range(0, n - 1);
            let lo = r.range(0, n - 1);
            let end = End::Window(lo, r.range(lo, (lo + 20).min(n - 1)));
            let cost = CostMatrix::from_fn(n_steps, m, |_, j| {
                let z = j as f64 - half as f64;
                if r.next_f64() < 0.1 {
                    return f64::INFINITY;
                }
                match kind {
                    0 => r.next_f64(),
                    1 => 0.25,
                    2 => 1.0 + 0.01 * z,
                    _ => 0.3 + 1e-3 * z * z + 1e-3 * r.next_f64(),
                }
            })
            .unwrap();
            let mut grid = Grid::new(n, x0, end, u);
            if bounded {
                grid.bounds = Some(
                    (0..=n_steps)
                        .map(|_| (r.range(0, n / 4), r.range(3 * n / 4, n - 1)))
                        .collect(),
                );
            }
            (grid, cost)
        })
}

/// A case counts where a path exists.
#[test]
fn many_controls_match_reference_dp() {
    counted(
        "many controls",
        64,
        0.3,
        many_controls(),
        |(grid, cost)| match (solve(&grid, &cost), reference_dp(&grid, &cost)) {
            (Ok(sol), Some(best)) => {
                prop_assert_eq!(sol.total_cost.to_bits(), best.to_bits());
                prop_assert_eq!(check_path(&grid, &cost, &sol), best);
                Ok(true)
            }
            (Err(DpError::Infeasible { .. }), None) => Ok(false),
            (got, want) => Err(TestCaseError::fail(format!(
                "solver {got:?}, reference {want:?}"
            ))),
        },
    );
}
