//! The state-dependent solver: identical to the matrix one when the cost ignores the
//! state, and optimal (against enumeration) when it does not.

mod common;

use common::{check_path, counted, small_problem};
use dp::{
    brute_force_state_dependent, solve, solve_state_dependent, End, Grid, StateCost, StateCostFn,
};
use proptest::prelude::*;

/// A cost table over (step, state, control).
#[derive(Debug)]
struct Table {
    n_steps: usize,
    n_states: usize,
    m: usize,
    data: Vec<f64>,
}

impl StateCost for Table {
    fn n_steps(&self) -> usize {
        self.n_steps
    }
    fn cost(&self, k: usize, x: usize, j: usize) -> f64 {
        self.data[(k * self.n_states + x) * self.m + j]
    }
}

fn table_problem() -> impl Strategy<Value = (Grid, Table)> {
    small_problem().prop_flat_map(|(grid, matrix)| {
        let (n_steps, n, m) = (matrix.n_steps(), grid.n_states, grid.n_controls());
        let cost =
            prop_oneof![1 => Just(f64::INFINITY), 3 => (0u8..6).prop_map(|c| f64::from(c) * 0.25)];
        (Just(grid), prop::collection::vec(cost, n_steps * n * m)).prop_map(move |(g, data)| {
            (
                g,
                Table {
                    n_steps,
                    n_states: n,
                    m,
                    data,
                },
            )
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn same_as_matrix_when_state_is_ignored((grid, cost) in small_problem()) {
        prop_assert_eq!(solve(&grid, &cost), solve_state_dependent(&grid, &cost));
        let f = StateCostFn::new(cost.n_steps(), |k, _x, j| cost.get(k, j));
        prop_assert_eq!(solve(&grid, &cost), solve_state_dependent(&grid, &f));
    }
}

/// The optimum bit for bit, the path feasible at that cost, or the same error; a case
/// counts where a path exists.
#[test]
fn matches_brute_force() {
    counted(
        "state-dependent brute force",
        1000,
        0.2,
        table_problem(),
        |(grid, cost)| {
            let dp = solve_state_dependent(&grid, &cost);
            let bf = brute_force_state_dependent(&grid, &cost);
            match (&dp, &bf) {
                (Ok(d), Ok(b)) => {
                    prop_assert_eq!(d.total_cost.to_bits(), b.total_cost.to_bits());
                    prop_assert_eq!(check_path(&grid, &cost, d), d.total_cost);
                    Ok(true)
                }
                (Err(e1), Err(e2)) => {
                    prop_assert_eq!(e1, e2);
                    Ok(false)
                }
                _ => Err(TestCaseError::fail(format!(
                    "solver {dp:?} but brute force {bf:?}"
                ))),
            }
        },
    );
}

/// Staying costs the state's index, moving 0.5: the optimum dives to 0, rests there
/// and climbs back (unique: two moves and three stays cost at least 4).
#[test]
fn state_dependent_known_answer() {
    let grid = Grid::new(4, 2, End::Exact(2), vec![-1, 0, 1]);
    let cost = StateCostFn::new(5, |_, x, j| if j == 1 { x as f64 } else { 0.5 });
    let sol = solve_state_dependent(&grid, &cost).unwrap();
    assert_eq!(sol.states, vec![2, 1, 0, 0, 1, 2]);
    assert_eq!(sol.controls, vec![0, 0, 1, 2, 2]);
    assert_eq!(sol.total_cost, 2.0);
}

/// The state-dependent path on a grid big enough to be split into parallel chunks.
#[test]
fn medium_state_dependent_matches_matrix() {
    let (grid, matrix) = dp::bench_support::synthetic_nedc_like(4500, 21, 40, 3);
    let a = solve(&grid, &matrix).unwrap();
    let b = solve_state_dependent(&grid, &matrix).unwrap();
    assert_eq!(a, b);
    // A cost that penalises the upper half a little changes the answer, and stays exact.
    let f = StateCostFn::new(40, |k, x, j| {
        matrix.get(k, j) + if x > 2250 { 1e-3 } else { 0.0 }
    });
    let c = solve_state_dependent(&grid, &f).unwrap();
    assert_eq!(check_path(&grid, &f, &c), c.total_cost);
    assert!(c.total_cost >= a.total_cost);
}
