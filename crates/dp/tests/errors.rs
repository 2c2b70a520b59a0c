//! Infeasible problems report the right step; malformed ones an `InvalidGrid`, never a panic.

mod common;

use dp::{brute_force, solve, solve_state_dependent, CostMatrix, DpError, End, Grid, StateCostFn};
use proptest::prelude::*;

const INF: f64 = f64::INFINITY;

fn from_step(r: Result<dp::Solution, DpError>) -> usize {
    match r {
        Err(DpError::Infeasible { from_step, .. }) => from_step,
        other => panic!("expected Infeasible, got {other:?}"),
    }
}

fn both(grid: &Grid, cost: &CostMatrix) -> usize {
    let k = from_step(solve(grid, cost));
    assert_eq!(k, from_step(brute_force(grid, cost)), "oracle disagrees");
    assert_eq!(
        k,
        from_step(solve_state_dependent(grid, cost)),
        "state-dependent disagrees"
    );
    k
}

#[test]
fn a_step_with_no_finite_control() {
    let grid = Grid::new(10, 5, End::Exact(5), vec![-1, 0, 1]);
    let mut data = vec![1.0; 4 * 3];
    data[6..9].fill(INF); // step 2: nothing possible, so time index 3 is dead
    assert_eq!(both(&grid, &CostMatrix::new(4, 3, data).unwrap()), 3);
}

#[test]
fn end_too_far_for_the_moves() {
    let grid = Grid::new(10, 0, End::Exact(9), vec![0, 1]);
    assert_eq!(
        both(&grid, &CostMatrix::new(3, 2, vec![1.0; 6]).unwrap()),
        0
    );
}

#[test]
fn parity_misses_the_end_at_the_last_step() {
    let grid = Grid::new(6, 2, End::Exact(2), vec![-1, 1]);
    assert_eq!(
        both(&grid, &CostMatrix::new(3, 2, vec![1.0; 6]).unwrap()),
        3
    );
}

#[test]
fn costs_cut_the_way_back_inside_bounds() {
    // Bounds squeeze step 2 to state 3; from there only "stay" or "down" is finite, so
    // the end state 5 is out of reach from time index 3 on.
    let bounds = vec![(0, 9), (0, 9), (0, 3), (0, 9), (0, 9)];
    let grid = Grid::new(10, 5, End::Exact(5), vec![-1, 0, 1]).with_bounds(bounds);
    #[rustfmt::skip]
    let cost = CostMatrix::new(4, 3, vec![
        1.0, 1.0, 1.0,
        1.0, 1.0, 1.0,
        1.0, 1.0, INF,
        1.0, 1.0, INF,
    ]).unwrap();
    assert_eq!(both(&grid, &cost), 3);
}

#[test]
fn start_outside_its_bounds() {
    let grid = Grid::new(10, 5, End::Exact(5), vec![0]).with_bounds(vec![(0, 4), (0, 9)]);
    assert_eq!(both(&grid, &CostMatrix::new(1, 1, vec![0.0]).unwrap()), 0);
}

#[test]
fn infeasible_message_names_the_step() {
    let e = DpError::Infeasible {
        from_step: 7,
        n_steps: 9,
    };
    assert!(e.to_string().contains("step 7 of 9"));
}

fn invalid(r: Result<dp::Solution, DpError>) -> String {
    match r {
        Err(DpError::InvalidGrid { reason }) => reason,
        other => panic!("expected InvalidGrid, got {other:?}"),
    }
}

#[test]
fn malformed_grids() {
    let ok = Grid::new(5, 2, End::Exact(2), vec![-1, 0, 1]);
    let cost = CostMatrix::new(2, 3, vec![1.0; 6]).unwrap();
    assert!(solve(&ok, &cost).is_ok());
    let cases: Vec<(Grid, &str)> = vec![
        (
            Grid {
                n_states: 0,
                x0: 0,
                end: End::Exact(0),
                ..ok.clone()
            },
            "n_states",
        ),
        (
            Grid {
                x0: 5,
                ..ok.clone()
            },
            "x0",
        ),
        (
            Grid {
                end: End::Exact(5),
                ..ok.clone()
            },
            "end",
        ),
        (
            Grid {
                end: End::Window(3, 1),
                ..ok.clone()
            },
            "end",
        ),
        (
            Grid {
                end: End::Window(1, 9),
                ..ok.clone()
            },
            "end",
        ),
        (
            Grid {
                u_steps: vec![],
                ..ok.clone()
            },
            "empty",
        ),
        (
            Grid {
                u_steps: vec![1, 0, -1],
                ..ok.clone()
            },
            "ascending",
        ),
        (
            Grid {
                u_steps: vec![0, 0, 1],
                ..ok.clone()
            },
            "ascending",
        ),
        (
            Grid {
                u_steps: vec![-5, 0, 1],
                ..ok.clone()
            },
            "n_states",
        ),
        (
            Grid {
                u_steps: vec![-1, 0, i64::MAX],
                ..ok.clone()
            },
            "n_states",
        ),
        (
            Grid {
                u_steps: vec![-1, 1],
                ..ok.clone()
            },
            "controls",
        ),
        (ok.clone().with_bounds(vec![(0, 4); 2]), "bounds"),
        (
            ok.clone().with_bounds(vec![(0, 4), (3, 2), (0, 4)]),
            "bounds[1]",
        ),
        (
            ok.clone().with_bounds(vec![(0, 4), (0, 5), (0, 4)]),
            "bounds[1]",
        ),
    ];
    for (grid, word) in cases {
        let reason = invalid(solve(&grid, &cost));
        assert!(reason.contains(word), "{reason:?} should mention {word:?}");
        if grid.u_steps.len() == 3 {
            invalid(brute_force(&grid, &cost));
            invalid(solve_state_dependent(&grid, &cost));
        }
    }
}

#[test]
fn malformed_costs() {
    for bad in [f64::NAN, -1.0, f64::NEG_INFINITY] {
        let r = CostMatrix::new(1, 2, vec![0.0, bad]);
        assert!(
            matches!(r, Err(DpError::InvalidGrid { .. })),
            "{bad}: {r:?}"
        );
    }
    assert!(matches!(
        CostMatrix::new(2, 2, vec![0.0; 3]),
        Err(DpError::InvalidGrid { .. })
    ));
    assert!(matches!(
        CostMatrix::new(usize::MAX, 3, vec![]),
        Err(DpError::InvalidGrid { .. })
    ));
    // -0.0 is a valid zero.
    assert!(CostMatrix::new(1, 1, vec![-0.0]).is_ok());
}

#[test]
fn malformed_state_costs_are_reported_not_panicked() {
    let grid = Grid::new(5000, 2500, End::Exact(2500), vec![-1, 0, 1]);
    for bad in [f64::NAN, -1.0] {
        let cost = StateCostFn::new(
            3,
            move |k, x, _| if k == 1 && x == 2500 { bad } else { 1.0 },
        );
        let reason = invalid(solve_state_dependent(&grid, &cost));
        assert!(reason.contains("cost(1, 2500"), "{reason}");
    }
}

proptest! {
    /// Arbitrary, mostly malformed, inputs: an answer or an error, never a panic, and the
    /// same verdict as the oracle.
    #[test]
    fn never_panics(
        n in 0usize..6, x0 in 0usize..8, lo in 0usize..8, hi in 0usize..8,
        u in prop::collection::vec(-7i64..8, 0..4),
        bounds in prop::option::of(prop::collection::vec((0usize..8, 0usize..8), 0..5)),
        n_steps in 0usize..4, width in 0usize..5, c in 0.0f64..3.0,
    ) {
        let grid = Grid { n_states: n, x0, end: End::Window(lo, hi), u_steps: u, bounds };
        let cost = CostMatrix::new(n_steps, width, vec![c; n_steps * width]).unwrap();
        let (a, b) = (solve(&grid, &cost), brute_force(&grid, &cost));
        match (&a, &b) {
            (Ok(s), Ok(t)) => prop_assert_eq!(s.total_cost, t.total_cost),
            (Err(DpError::InvalidGrid { .. }), Err(DpError::InvalidGrid { .. })) => {}
            _ => prop_assert_eq!(&a, &b),
        }
    }
}

/// A cost that changes between calls breaks the contract; the solver must still return
/// rather than panic, with `InconsistentCost` when it notices.
#[test]
fn nondeterministic_state_cost_does_not_panic() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let calls = AtomicUsize::new(0);
    let grid = Grid::new(50, 25, End::Exact(25), vec![-2, -1, 0, 1, 2]);
    let cost = StateCostFn::new(20, |_, _, _| {
        (calls.fetch_add(1, Ordering::Relaxed) % 5) as f64
    });
    match solve_state_dependent(&grid, &cost) {
        Ok(_) | Err(DpError::InconsistentCost { .. }) => {}
        Err(e) => panic!("unexpected {e:?}"),
    }
}
