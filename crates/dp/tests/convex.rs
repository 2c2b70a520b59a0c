//! The convex step kernel against exhaustive enumeration, the textbook recursion and the
//! reference kernel: on rows that are convex, piecewise convex, convex but for rounding,
//! convex with infeasible holes, tied or not convex at all, with bounds, end windows, gaps
//! in the shifts and modes. The optimum must be bit-identical, the path optimal and the one
//! the documented tie rule picks, and every kernel must give the same solution.

mod common;

use common::{check_path, counted, textbook_layers, tie_rule_solution};
use dp::bench_support::{random_mode_problem, synthetic_modes, synthetic_nedc_convex, SplitMix64};
use dp::{brute_force, brute_force_modes, solve_modes_with_kernel, solve_with_kernel};
use dp::{CostMatrix, DpError, End, Grid, Kernel, KernelStats, Solution};
use proptest::prelude::*;

const INF: f64 = f64::INFINITY;

/// A convex sequence of `len` costs, exact: slopes in multiples of 2^-6 that never fall.
fn convex(r: &mut SplitMix64, len: usize) -> Vec<f64> {
    let q = 1.0 / 64.0;
    let mut slope = -(r.range(0, 16) as f64) * q;
    let mut c = vec![r.range(0, 8) as f64 * 0.25 + 0.25 * len as f64];
    while c.len() < len {
        if r.next_f64() < 0.4 {
            slope += r.range(0, 12) as f64 * q;
        }
        c.push(c[c.len() - 1] + slope);
    }
    c
}

/// One cost row of `m` controls; `kind` (0 to 9) picks the shape.
fn row(r: &mut SplitMix64, m: usize, kind: usize) -> Vec<f64> {
    let (lo, hi) = if r.next_f64() < 0.3 {
        let lo = r.range(0, m - 1);
        (lo, r.range(lo, m - 1))
    } else {
        (0, m - 1)
    };
    let mut c = vec![INF; m];
    let band = &mut c[lo..=hi];
    let base = convex(r, band.len());
    match kind {
        // Convex.
        0 => band.copy_from_slice(&base),
        // Piecewise convex: the minimum of two convex rows (engine on or off), or two
        // convex parts side by side with a step between.
        1 => {
            let a = base;
            let b = convex(r, band.len());
            let cut = r.range(0, band.len());
            for (i, v) in band.iter_mut().enumerate() {
                *v = if r.next_f64() < 0.5 || i < cut {
                    a[i].min(b[i])
                } else {
                    b[i] + 0.5
                };
            }
        }
        // Convex up to rounding: a relative wobble of an ulp or two.
        2 => {
            for (v, x) in band.iter_mut().zip(base) {
                *v = x * (1.0 + [0.0, f64::EPSILON, -f64::EPSILON][r.range(0, 2)]);
            }
        }
        // Convex with infeasible holes inside.
        3 => {
            for (v, x) in band.iter_mut().zip(base) {
                *v = if r.next_f64() < 0.2 { INF } else { x };
            }
        }
        // Ties: constant, or linear in the shift.
        4 => {
            let (a, s) = (r.range(0, 4) as f64 * 0.25, r.range(0, 2) as f64 * 0.125);
            for (i, v) in band.iter_mut().enumerate() {
                *v = a + s * i as f64;
            }
        }
        // Convex at the scale of 2^-55, alone or on top of whole numbers: with the other
        // rows, cost-to-come values far apart in magnitude, whose differences are not
        // doubles, so the exact remainders decide.
        6 | 7 => {
            let i0 = r.range(0, band.len()) as f64;
            let whole = kind == 7 && r.next_f64() < 0.5;
            for (i, v) in band.iter_mut().enumerate() {
                let t = (i as f64 - i0).powi(2) * (2f64).powi(-55);
                *v = if whole {
                    t + ((i as f64 - i0) / 2.0).powi(2).round()
                } else {
                    t
                };
            }
        }
        // Values an ulp or a half ulp apart (0.5 + 2^-53 against 2^-54, ...), where a
        // comparison of rounded differences ties and only the exact remainder decides, and
        // where that decision shows in the rounded sums.
        8 => {
            let e = |k: i32| (2f64).powi(k);
            let set = [
                0.0,
                e(-54),
                e(-53),
                3.0 * e(-54),
                0.5,
                0.5 + e(-53),
                0.5 + e(-52),
                1.0,
            ];
            for v in band.iter_mut() {
                *v = set[r.range(0, set.len() - 1)];
            }
        }
        // Not convex: quarter units (ties) or any value.
        _ => {
            let any = r.next_f64() < 0.5;
            for v in band.iter_mut() {
                *v = if any {
                    2.0 * r.next_f64()
                } else {
                    r.range(0, 4) as f64 * 0.25
                };
            }
        }
    }
    c
}

/// A random problem: up to `n_max` states, shifts within `±u_max` (consecutive, or with a
/// gap), up to `steps_max` steps of random row kinds, optional bounds, exact or window end.
fn problem(seed: u64, n_max: usize, u_max: usize, steps_max: usize) -> (Grid, CostMatrix) {
    let mut r = SplitMix64::new(seed);
    let n = r.range(1, n_max);
    let reach = r.range(0, u_max.min(n - 1)) as i64;
    let mut u: Vec<i64> = (-reach..=reach).collect();
    if u.len() > 2 && r.next_f64() < 0.2 {
        u.remove(r.range(1, u.len() - 2));
    }
    let m = u.len();
    let mut n_steps = r.range(0, steps_max);
    while (m as f64).powi(n_steps as i32) > 2e5 && n_max <= 8 {
        n_steps -= 1;
    }
    let mut data = Vec::with_capacity(n_steps * m);
    for _ in 0..n_steps {
        let kind = r.range(0, 9);
        data.extend(row(&mut r, m, kind));
    }
    let x0 = r.range(0, n - 1);
    let lo = r.range(0, n - 1);
    let end = if r.next_f64() < 0.3 {
        End::Exact(lo)
    } else {
        End::Window(lo, r.range(lo, n - 1))
    };
    let mut grid = Grid::new(n, x0, end, u);
    if r.next_f64() < 0.4 {
        let b = (0..=n_steps)
            .map(|_| {
                let a = r.range(0, n / 3);
                (a, r.range(a.max(2 * n / 3), n - 1))
            })
            .collect();
        grid = grid.with_bounds(b);
    }
    (
        grid,
        CostMatrix::new(n_steps, m, data).expect("costs are valid"),
    )
}

/// The kernels every case is solved on: the reference first.
const KERNELS: [Kernel; 5] = [
    Kernel::Reference,
    Kernel::Convex { min_run: 1 },
    Kernel::Convex { min_run: 2 },
    Kernel::Convex { min_run: 4 },
    Kernel::Convex { min_run: 16 },
];

/// Every kernel's solution, checked equal to the reference's; the stats of `min_run: 1`.
fn every_kernel(grid: &Grid, cost: &CostMatrix) -> (Result<Solution, DpError>, KernelStats) {
    let reference = solve_with_kernel(grid, cost, KERNELS[0]).map(|r| r.0);
    let mut stats = KernelStats::default();
    for k in &KERNELS[1..] {
        let got = solve_with_kernel(grid, cost, *k);
        if *k == KERNELS[1] {
            stats = got.as_ref().map(|r| r.1).unwrap_or_default();
        }
        assert_eq!(got.map(|r| r.0), reference, "{k:?} against the reference");
    }
    (reference, stats)
}

/// The optimum is the oracle's bit for bit, the path is feasible and costs it, and it is
/// the path of the documented tie rule.
fn check_solution(
    grid: &Grid,
    cost: &CostMatrix,
    sol: &Solution,
    oracle: f64,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(sol.total_cost.to_bits(), oracle.to_bits());
    prop_assert_eq!(
        check_path(grid, cost, sol).to_bits(),
        sol.total_cost.to_bits()
    );
    let rule = tie_rule_solution(grid, cost);
    prop_assert_eq!(Some(sol), rule.as_ref());
    Ok(())
}

/// Tiny problems against exhaustive enumeration. A case counts when it is feasible and
/// the convex kernel convolved at least one run.
#[test]
fn tiny_problems_match_brute_force_on_every_kernel() {
    counted("tiny", 3000, 0.35, any::<u64>(), |seed| {
        let (grid, cost) = problem(seed, 7, 3, 6);
        let (got, stats) = every_kernel(&grid, &cost);
        match (got, brute_force(&grid, &cost)) {
            (Ok(sol), Ok(bf)) => {
                check_solution(&grid, &cost, &sol, bf.total_cost)?;
                Ok(stats.fast_pieces > 0)
            }
            (Err(a), Err(b)) => {
                prop_assert_eq!(a, b);
                Ok(false)
            }
            (a, b) => Err(TestCaseError::fail(format!(
                "solver {a:?}, brute force {b:?}"
            ))),
        }
    });
}

/// Larger problems (up to 150 states, 41 shifts, 25 steps) against the textbook recursion.
#[test]
fn larger_problems_match_the_textbook_recursion_on_every_kernel() {
    counted("larger", 600, 0.4, any::<u64>(), |seed| {
        let (grid, cost) = problem(seed, 150, 20, 25);
        let (got, stats) = every_kernel(&grid, &cost);
        let last = &textbook_layers(&grid, &cost)[cost.n_steps()];
        let (lo, hi) = grid.end.range();
        let best = last[lo..=hi].iter().copied().fold(INF, f64::min);
        match got {
            Ok(sol) => {
                check_solution(&grid, &cost, &sol, best)?;
                Ok(stats.fast_pieces > 0 && stats.fast_steps > 0)
            }
            Err(DpError::Infeasible { .. }) => {
                prop_assert_eq!(best, INF);
                Ok(false)
            }
            Err(e) => Err(TestCaseError::fail(format!("solver failed: {e}"))),
        }
    });
}

/// Modes: each mode's step goes through the same kernels.
#[test]
fn modes_match_brute_force_on_every_kernel() {
    counted("modes", 2000, 0.25, any::<u64>(), |seed| {
        let (grid, modes, cost) = random_mode_problem(seed);
        let reference = solve_modes_with_kernel(&grid, &modes, &cost, Kernel::Reference);
        let (convex, stats) =
            match solve_modes_with_kernel(&grid, &modes, &cost, Kernel::Convex { min_run: 1 }) {
                Ok((s, st)) => (Ok(s), st),
                Err(e) => (Err(e), KernelStats::default()),
            };
        prop_assert_eq!(reference.clone().map(|r| r.0), convex.clone());
        match (convex, brute_force_modes(&grid, &modes, &cost)) {
            (Ok(s), Ok(b)) => {
                prop_assert_eq!(s.total_cost.to_bits(), b.total_cost.to_bits());
                Ok(stats.fast_pieces > 0)
            }
            (Err(a), Err(b)) => {
                prop_assert_eq!(a, b);
                Ok(false)
            }
            (a, b) => Err(TestCaseError::fail(format!(
                "solver {a:?}, brute force {b:?}"
            ))),
        }
    });
}

/// The shapes of the thesis's problem, large enough for several threads: the default
/// kernel takes the convex path on most steps and changes nothing. (The modes' synthetic
/// rows are noisy, so there it is mostly the reference that runs, through the same code.)
#[test]
fn synthetic_nedc_problems_are_unchanged_by_the_kernel() {
    let (mut grid, cost) = synthetic_nedc_convex(3001, 81, 120, 3);
    grid.end = End::Window(1400, 1600);
    grid.bounds = Some((0..=120).map(|k| (200 + 5 * k, 2900 - 4 * k)).collect());
    let (a, stats) = solve_with_kernel(&grid, &cost, Kernel::default()).unwrap();
    let (b, _) = solve_with_kernel(&grid, &cost, Kernel::Reference).unwrap();
    assert_eq!(a, b);
    assert!(stats.fast_steps * 2 > stats.steps, "{stats:?}");
    let (grid, modes, cost) = synthetic_modes(1000, 3, 0.7, 0.3, true, 5);
    let (a, stats) = solve_modes_with_kernel(&grid, &modes, &cost, Kernel::default()).unwrap();
    let (b, _) = solve_modes_with_kernel(&grid, &modes, &cost, Kernel::Reference).unwrap();
    assert_eq!(a, b);
    assert!(stats.steps > 0, "{stats:?}");
}
