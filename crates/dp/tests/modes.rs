//! The multi-mode solver against exhaustive enumeration, the one-mode solver, several
//! thread counts, and handwritten cases with known answers.

use dp::bench_support::{random_mode_problem, synthetic_modes};
use dp::{brute_force_modes, solve, solve_modes, CostMatrix, End, Grid};
use dp::{DpError, ModeCost, ModeGraph, ModeSolution, Transition};
use proptest::prelude::*;

mod common;

use common::counted;

/// The cost of a path recomputed from its modes and controls, as the solver adds it.
fn path_cost(grid: &Grid, modes: &ModeGraph, cost: &ModeCost, s: &ModeSolution) -> f64 {
    assert!(modes.start.contains(&s.modes[0]));
    let mut acc = 0.0;
    for k in 0..cost.n_steps() {
        let t = modes
            .transitions
            .iter()
            .find(|t| t.from == s.modes[k] && t.to == s.modes[k + 1])
            .expect("the path takes listed transitions");
        let j = s.controls[k];
        assert_eq!(s.states[k + 1] as i64, s.states[k] as i64 + grid.u_steps[j]);
        acc = (acc + t.cost) + cost.get(k, modes.class[s.modes[k + 1]], j);
    }
    let (lo, hi) = grid.end.range();
    assert!(lo <= s.states[cost.n_steps()] && s.states[cost.n_steps()] <= hi);
    acc
}

/// A case counts where a path exists.
#[test]
fn matches_brute_force() {
    counted("modes brute force", 3000, 0.3, any::<u64>(), |seed| {
        let (grid, modes, cost) = random_mode_problem(seed);
        let dp = solve_modes(&grid, &modes, &cost);
        let bf = brute_force_modes(&grid, &modes, &cost);
        match (&dp, &bf) {
            (Ok(d), Ok(b)) => {
                prop_assert_eq!(d.total_cost.to_bits(), b.total_cost.to_bits());
                prop_assert_eq!(
                    path_cost(&grid, &modes, &cost, d).to_bits(),
                    d.total_cost.to_bits()
                );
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
    });
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// One mode kept at no cost is the one-mode problem, bit for bit and path for path.
    #[test]
    fn one_mode_is_the_plain_solver(seed in any::<u64>()) {
        let (grid, _, cost) = random_mode_problem(seed);
        let m = grid.n_controls();
        let data: Vec<f64> = (0..cost.n_steps()).flat_map(|k| cost.row(k, 0).to_vec()).collect();
        let matrix = CostMatrix::new(cost.n_steps(), m, data.clone()).unwrap();
        let one = ModeCost::new(cost.n_steps(), 1, m, data).unwrap();
        let graph = ModeGraph { class: vec![0], transitions: vec![Transition { from: 0, to: 0, cost: 0.0 }], start: vec![0] };
        match (solve(&grid, &matrix), solve_modes(&grid, &graph, &one)) {
            (Ok(a), Ok(b)) => {
                prop_assert_eq!(a.total_cost.to_bits(), b.total_cost.to_bits());
                prop_assert_eq!(a.states, b.states);
                prop_assert_eq!(a.controls, b.controls);
            }
            (Err(a), Err(b)) => prop_assert_eq!(a, b),
            (a, b) => prop_assert!(false, "{:?} vs {:?}", a, b),
        }
    }
}

/// Enough random problems are feasible, and enough use more than one mode, to bite.
#[test]
fn random_problems_are_often_feasible_with_several_modes() {
    let (mut ok, mut multi) = (0, 0);
    for seed in 0..500 {
        let (grid, modes, cost) = random_mode_problem(seed);
        if let Ok(s) = brute_force_modes(&grid, &modes, &cost) {
            ok += 1;
            multi += usize::from(s.modes.windows(2).any(|w| w[0] != w[1]));
        }
    }
    assert!(
        ok > 150 && multi > 30,
        "{ok} feasible, {multi} changing mode"
    );
}

fn on_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
        .install(f)
}

#[test]
fn thread_count_independent_and_shift_costs_bite() {
    let (mut grid, modes, cost) = synthetic_modes(1000, 5, 0.5, 0.2, true, 3);
    grid.end = End::Window(grid.x0 - 50, grid.x0 + 50);
    let one = on_pool(1, || solve_modes(&grid, &modes, &cost)).unwrap();
    let two = on_pool(2, || solve_modes(&grid, &modes, &cost)).unwrap();
    assert_eq!(one.total_cost.to_bits(), two.total_cost.to_bits());
    assert_eq!(one, two);
    assert_eq!(
        one,
        on_pool(3, || solve_modes(&grid, &modes, &cost)).unwrap()
    );
    assert_eq!(
        path_cost(&grid, &modes, &cost, &one).to_bits(),
        one.total_cost.to_bits()
    );
    // ±1: no jump of two gears between consecutive steps.
    let gear = |m: usize| m % 5;
    assert!(one
        .modes
        .windows(2)
        .all(|w| gear(w[0]).abs_diff(gear(w[1])) <= 1));
}

/// Two modes, the second cheaper at every step but 3 to enter: worth it only for a
/// long enough stay.
#[test]
fn a_start_cost_is_paid_once_and_only_when_it_pays() {
    let grid = Grid::new(1, 0, End::Exact(0), vec![0]);
    let graph = |c: f64| ModeGraph {
        class: vec![0, 1],
        transitions: vec![
            Transition {
                from: 0,
                to: 0,
                cost: 0.0,
            },
            Transition {
                from: 0,
                to: 1,
                cost: c,
            },
            Transition {
                from: 1,
                to: 1,
                cost: 0.0,
            },
            Transition {
                from: 1,
                to: 0,
                cost: 0.0,
            },
        ],
        start: vec![0],
    };
    // Mode 0 costs 1 per step, mode 1 costs 0 per step.
    let cost = ModeCost::new(4, 2, 1, vec![1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0]).unwrap();
    let s = solve_modes(&grid, &graph(3.0), &cost).unwrap();
    assert_eq!(s.total_cost, 3.0);
    // Ties (stay in 0 for 4, or enter at once for 3 + 0): 3 wins; entering later is dearer.
    assert_eq!(s.modes, vec![0, 1, 1, 1, 1]);
    let s = solve_modes(&grid, &graph(5.0), &cost).unwrap();
    assert_eq!((s.total_cost, s.modes.clone()), (4.0, vec![0, 0, 0, 0, 0]));
    // A tie between entering (4 + 0) and staying (4): the smallest predecessor mode
    // going back, so the last step keeps mode 0 ... and the path stays in 0.
    let s = solve_modes(&grid, &graph(4.0), &cost).unwrap();
    assert_eq!(s.total_cost, 4.0);
    assert_eq!(s.modes, vec![0, 0, 0, 0, 0]);
}

#[test]
fn infeasible_and_invalid_problems_are_reported() {
    let grid = Grid::new(3, 1, End::Exact(1), vec![-1, 0, 1]);
    // Mode 1 is the only one that can hold still at step 1, and it is unreachable.
    let graph = ModeGraph {
        class: vec![0, 1],
        transitions: vec![Transition {
            from: 0,
            to: 0,
            cost: 0.0,
        }],
        start: vec![0],
    };
    let inf = f64::INFINITY;
    let cost = ModeCost::new(
        2,
        2,
        3,
        vec![1.0, 1.0, 1.0, 0.0, 0.0, 0.0, inf, inf, inf, 0.0, 0.0, 0.0],
    )
    .unwrap();
    let e = solve_modes(&grid, &graph, &cost).unwrap_err();
    assert_eq!(
        e,
        DpError::Infeasible {
            from_step: 2,
            n_steps: 2
        }
    );
    assert_eq!(e, brute_force_modes(&grid, &graph, &cost).unwrap_err());
    let mut bad = graph.clone();
    bad.transitions.push(Transition {
        from: 0,
        to: 0,
        cost: 1.0,
    });
    assert!(matches!(
        solve_modes(&grid, &bad, &cost),
        Err(DpError::InvalidGrid { .. })
    ));
    let mut bad = graph.clone();
    bad.start = vec![];
    assert!(matches!(
        solve_modes(&grid, &bad, &cost),
        Err(DpError::InvalidGrid { .. })
    ));
    let mut bad = graph;
    bad.transitions[0].cost = f64::NAN;
    assert!(matches!(
        solve_modes(&grid, &bad, &cost),
        Err(DpError::InvalidGrid { .. })
    ));
    assert!(ModeCost::new(1, 2, 3, vec![0.0; 5]).is_err());
    assert!(ModeCost::new(1, 1, 1, vec![-1.0]).is_err());
}
