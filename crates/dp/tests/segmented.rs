//! The vectorised segmented step against the scalar state-dependent solver (bit for bit)
//! and against exhaustive enumeration.

mod common;

use common::counted;
use dp::bench_support::SplitMix64;
use dp::{brute_force_state_dependent, solve_segmented, solve_state_dependent};
use dp::{End, Grid, SegmentedCost};
use proptest::prelude::*;

/// Costs interpolated between two tables per segment, as the SOC-dependent battery's are;
/// shifts within `±reach_max`.
fn problem(seed: u64, n_max: usize, reach_max: usize, steps_max: usize) -> (Grid, SegmentedCost) {
    let mut r = SplitMix64::new(seed);
    let n = r.range(1, n_max);
    let u_max = r.range(0, reach_max.min(n - 1)) as i64;
    let u: Vec<i64> = (-u_max..=u_max).filter(|_| r.next_f64() < 0.7).collect();
    let u = if u.is_empty() { vec![0] } else { u };
    let n_seg = r.range(1, 4.min(n));
    let mut starts: Vec<usize> = (1..n)
        .filter(|_| r.next_f64() < 0.2)
        .take(n_seg - 1)
        .collect();
    starts.insert(0, 0);
    starts.push(n);
    let mut weight = vec![0.0; n];
    for s in starts.windows(2) {
        let len = (s[1] - s[0]) as f64;
        for (i, w) in weight[s[0]..s[1]].iter_mut().enumerate() {
            *w = i as f64 / len;
        }
    }
    let n_steps = r.range(0, steps_max);
    let m = u.len();
    let cells = n_steps * (starts.len() - 1) * m;
    let (mut a, mut b) = (Vec::with_capacity(cells), Vec::with_capacity(cells));
    for _ in 0..cells {
        if r.next_f64() < 0.2 {
            a.push(f64::INFINITY);
            b.push(0.0);
        } else {
            let c0 = (r.range(0, 8) as f64) * 0.25;
            let c1 = if r.next_f64() < 0.3 {
                c0
            } else {
                2.0 * r.next_f64()
            };
            a.push(c0);
            b.push(c1 - c0);
        }
    }
    let x0 = r.range(0, n - 1);
    let lo = r.range(0, n - 1);
    let grid = Grid::new(n, x0, End::Window(lo, r.range(lo, n - 1)), u);
    let cost = SegmentedCost::new(n_steps, m, starts, weight, a, b).unwrap();
    (grid, cost)
}

/// A case counts where a path exists (an error, the same from both, says less).
#[test]
fn same_as_the_scalar_path_bit_for_bit() {
    counted("segmented vs scalar", 1500, 0.4, any::<u64>(), |seed| {
        let (grid, cost) = problem(seed, 300, 40, 25);
        let (fast, scalar) = (
            solve_segmented(&grid, &cost),
            solve_state_dependent(&grid, &cost),
        );
        prop_assert_eq!(&fast, &scalar);
        Ok(fast.is_ok())
    });
}

/// Moves of at most one cell keep the enumeration small; a case counts where a path exists.
#[test]
fn matches_brute_force() {
    counted(
        "segmented vs brute force",
        1500,
        0.3,
        any::<u64>(),
        |seed| {
            let (grid, cost) = problem(seed, 8, 1, 5);
            match (
                solve_segmented(&grid, &cost),
                brute_force_state_dependent(&grid, &cost),
            ) {
                (Ok(a), Ok(b)) => {
                    prop_assert_eq!(a.total_cost.to_bits(), b.total_cost.to_bits());
                    Ok(true)
                }
                (Err(a), Err(b)) => {
                    prop_assert_eq!(a, b);
                    Ok(false)
                }
                (a, b) => Err(TestCaseError::fail(format!("{a:?} vs {b:?}"))),
            }
        },
    );
}

#[test]
fn bad_costs_are_refused() {
    let w = vec![0.0, 0.5, 1.0];
    assert!(SegmentedCost::new(1, 1, vec![0, 3], w.clone(), vec![1.0], vec![-2.0]).is_err());
    assert!(SegmentedCost::new(1, 1, vec![0, 3], w.clone(), vec![f64::NAN], vec![0.0]).is_err());
    assert!(SegmentedCost::new(1, 1, vec![0, 2], w.clone(), vec![1.0], vec![0.0]).is_err());
    assert!(
        SegmentedCost::new(1, 1, vec![0, 3], vec![1.0, 0.5, 1.0], vec![1.0], vec![0.0]).is_err()
    );
    assert!(SegmentedCost::new(1, 1, vec![0, 3], w, vec![1.0], vec![-1.0]).is_ok());
}
