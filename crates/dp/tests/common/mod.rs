//! Shared helpers of the integration tests: random tiny problems and a path checker.
#![allow(dead_code)]

use dp::{CostMatrix, End, Grid, Solution, StateCost};
use proptest::prelude::*;

/// A small problem: up to 7 states, moves from −3..=3, up to 6 steps, optional bounds,
/// exact or window end, costs drawn from a few values (to make ties) or +inf.
pub fn small_problem() -> impl Strategy<Value = (Grid, CostMatrix)> {
    (
        1usize..=7,
        0usize..=6,
        prop::collection::vec(any::<bool>(), 7),
        any::<bool>(),
    )
        .prop_flat_map(|(n, n_steps, mask, with_bounds)| {
            let mut u: Vec<i64> = (-3i64..=3)
                .zip(&mask)
                .filter(|&(d, &keep)| keep && d.unsigned_abs() < n as u64)
                .map(|(d, _)| d)
                .collect();
            if u.is_empty() {
                u.push(0);
            }
            let m = u.len();
            let bound = (0..n, 0..n).prop_map(|(a, b)| (a.min(b), a.max(b)));
            let bounds = if with_bounds {
                prop::collection::vec(bound, n_steps + 1)
                    .prop_map(Some)
                    .boxed()
            } else {
                Just(None).boxed()
            };
            let end = prop_oneof![
                (0..n).prop_map(End::Exact),
                (0..n, 0..n).prop_map(|(a, b)| End::Window(a.min(b), a.max(b))),
            ];
            let cost = prop_oneof![
                1 => Just(f64::INFINITY),
                2 => (0u8..4).prop_map(|c| f64::from(c) * 0.5),
                2 => 0.0..10.0f64,
            ];
            (
                Just(n),
                0..n,
                end,
                Just(u),
                bounds,
                prop::collection::vec(cost, n_steps * m),
                Just((n_steps, m)),
            )
        })
        .prop_map(|(n, x0, end, u_steps, bounds, data, (n_steps, m))| {
            let grid = Grid {
                n_states: n,
                x0,
                end,
                u_steps,
                bounds,
            };
            (grid, CostMatrix::new(n_steps, m, data).unwrap())
        })
}

/// Checks that `sol` is a feasible path of the problem and returns its cost, summed in
/// step order.
pub fn check_path(grid: &Grid, cost: &impl StateCost, sol: &Solution) -> f64 {
    let n_steps = cost.n_steps();
    assert_eq!(sol.states.len(), n_steps + 1);
    assert_eq!(sol.controls.len(), n_steps);
    assert_eq!(sol.states[0], grid.x0);
    let (lo, hi) = grid.end.range();
    assert!(
        (lo..=hi).contains(&sol.states[n_steps]),
        "end state outside window"
    );
    let mut total = 0.0;
    for (k, &x) in sol.states.iter().enumerate() {
        assert!(x < grid.n_states);
        if let Some(b) = &grid.bounds {
            assert!(
                b[k].0 <= x && x <= b[k].1,
                "state {x} outside bounds at step {k}"
            );
        }
        if k < n_steps {
            let j = sol.controls[k];
            assert_eq!(sol.states[k + 1] as i64, x as i64 + grid.u_steps[j]);
            let c = cost.cost(k, x, j);
            assert!(c.is_finite(), "infinite move at step {k}");
            total += c;
        }
    }
    total
}

/// Relative closeness within 1e-12.
pub fn close(a: f64, b: f64) -> bool {
    approx::relative_eq!(a, b, max_relative = 1e-12, epsilon = 1e-12)
}
