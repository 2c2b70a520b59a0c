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

/// Runs `check` on `cases` values of `strategy` (shrinking on failure, as `proptest!`) and
/// fails unless at least `min_share` of them were really checked: `check` returns whether
/// its case was (a case it cannot judge returns `Ok(false)`). Returns the number checked.
pub fn counted<S: Strategy>(
    name: &str,
    cases: u32,
    min_share: f64,
    strategy: S,
    check: impl Fn(S::Value) -> Result<bool, TestCaseError>,
) -> u32 {
    let checked = std::cell::Cell::new(0u32);
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(cases));
    let result = runner.run(&strategy, |v| {
        if check(v)? {
            checked.set(checked.get() + 1);
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    let n = checked.get();
    eprintln!("{name}: {n} of {cases} cases checked");
    assert!(
        f64::from(n) >= min_share * f64::from(cases),
        "{name}: only {n} of {cases} cases were checked (at least {:.0} % needed)",
        100.0 * min_share
    );
    n
}

/// Whether state `y` is on the grid and within the bounds of time index `k`.
pub fn allowed(grid: &Grid, k: usize, y: i64) -> bool {
    (0..grid.n_states as i64).contains(&y)
        && match &grid.bounds {
            Some(b) => (b[k].0 as i64..=b[k].1 as i64).contains(&y),
            None => true,
        }
}

/// The cost-to-come of every time index by the textbook recursion over every state and
/// control (`+∞` where no path of finite cost arrives).
pub fn textbook_layers(grid: &Grid, cost: &CostMatrix) -> Vec<Vec<f64>> {
    let n = grid.n_states;
    let mut j = vec![f64::INFINITY; n];
    if allowed(grid, 0, grid.x0 as i64) {
        j[grid.x0] = 0.0;
    }
    let mut layers = vec![j];
    for k in 0..cost.n_steps() {
        let mut next = vec![f64::INFINITY; n];
        for (x, &jx) in layers[k].iter().enumerate() {
            for (c, &d) in grid.u_steps.iter().enumerate() {
                let y = x as i64 + d;
                if allowed(grid, k + 1, y) {
                    let v = jx + cost.get(k, c);
                    if v < next[y as usize] {
                        next[y as usize] = v;
                    }
                }
            }
        }
        layers.push(next);
    }
    layers
}

/// The solution the solver's documented tie rule picks, built from the textbook layers:
/// the lowest end state of minimal cost, then going back at each step the smallest control
/// index whose predecessor's cost-to-come plus move cost equals the node's. `None` when no
/// path of finite cost exists.
pub fn tie_rule_solution(grid: &Grid, cost: &CostMatrix) -> Option<Solution> {
    let layers = textbook_layers(grid, cost);
    let n_steps = cost.n_steps();
    let (lo, hi) = grid.end.range();
    let mut best: Option<(usize, f64)> = None;
    for (y, &v) in layers[n_steps].iter().enumerate().take(hi + 1).skip(lo) {
        if v < best.map_or(f64::INFINITY, |b| b.1) {
            best = Some((y, v));
        }
    }
    let (end, total_cost) = best?;
    let mut states = vec![0; n_steps + 1];
    let mut controls = vec![0; n_steps];
    states[n_steps] = end;
    for i in (0..n_steps).rev() {
        let y = states[i + 1];
        let target = layers[i + 1][y];
        let (j, x) = (0..grid.n_controls())
            .find_map(|j| {
                let x = y as i64 - grid.u_steps[j];
                let ok = allowed(grid, i, x)
                    && layers[i][x as usize] < f64::INFINITY
                    && layers[i][x as usize] + cost.get(i, j) == target;
                ok.then_some((j, x as usize))
            })
            .expect("an optimal node has an optimal predecessor");
        (controls[i], states[i]) = (j, x);
    }
    Some(Solution {
        total_cost,
        states,
        controls,
    })
}
