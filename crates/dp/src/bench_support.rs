//! Synthetic cost matrices shaped like the NEDC problem, for benchmarks (`benches/solver.rs`,
//! `examples/solve_synthetic.rs`, `cargo xtask bench`). Not part of the solver's API proper.

use crate::cost::CostMatrix;
use crate::grid::{End, Grid};
use crate::modes::{ModeCost, ModeGraph, Transition};

/// splitmix64: tiny, fixed-seed, good enough to shape benchmark data.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `lo..=hi`.
    pub fn range(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }
}

/// A problem shaped like the thesis's NEDC one (costs in grams of fuel per step).
///
/// `u_steps` = `-(n_controls / 2) ..` (213 controls give −106..=106), start and end at
/// `n_states / 2`, no bounds. The steps alternate standstill runs of 6–21 steps (about a
/// quarter of all steps) and driving runs of 20–70 steps. At standstill only about 1 %
/// of the controls around 0 are feasible (cost 0 at 0, idle stop; a little more
/// elsewhere). While driving a contiguous band of controls is feasible, from a lower edge
/// in the first quarter to an upper edge in the last quarter of the control range, with
/// cost `a_k + b_k ((j − j0_k) / n_controls)² + noise`, `j0_k` inside the band, `a_k` in
/// 0.1–0.6 g, `b_k` in 0–8 g (so about 0–2 g more at half the range away), noise 0–0.02 g.
/// Deterministic for a given `seed`.
pub fn synthetic_nedc_like(
    n_states: usize,
    n_controls: usize,
    n_steps: usize,
    seed: u64,
) -> (Grid, CostMatrix) {
    let m = n_controls;
    let center = m / 2;
    let mut rng = SplitMix64::new(seed);
    let mut data = vec![f64::INFINITY; n_steps * m];
    let mut k = 0;
    let mut standstill = true;
    while k < n_steps {
        let run = if standstill {
            rng.range(6, 21)
        } else {
            rng.range(20, 70)
        };
        for k in k..(k + run).min(n_steps) {
            let row = &mut data[k * m..(k + 1) * m];
            if standstill {
                let w = (m / 100).max(1);
                let band = center.saturating_sub(w)..=(center + w).min(m - 1);
                for (j, c) in row
                    .iter_mut()
                    .enumerate()
                    .take(*band.end() + 1)
                    .skip(*band.start())
                {
                    *c = if j == center {
                        0.0
                    } else {
                        0.08 + 0.5 * (j as f64 - center as f64).abs() / m as f64
                    };
                }
            } else {
                let lo = rng.range(0, m / 4);
                let hi = rng.range(m - 1 - m / 4, m - 1).max(center);
                let j0 = rng.range(lo, hi) as f64;
                let a = 0.1 + 0.5 * rng.next_f64();
                let b = 8.0 * rng.next_f64();
                for (j, c) in row.iter_mut().enumerate().take(hi + 1).skip(lo) {
                    let z = (j as f64 - j0) / m as f64;
                    *c = a + b * z * z + 0.02 * rng.next_f64();
                }
            }
        }
        k += run;
        standstill = !standstill;
    }
    let x0 = n_states / 2;
    let u_steps = (0..m).map(|j| j as i64 - center as i64).collect();
    let grid = Grid::new(n_states, x0, End::Exact(x0), u_steps);
    let cost = CostMatrix::new(n_steps, m, data).expect("synthetic costs are valid");
    (grid, cost)
}

/// Like [`synthetic_nedc_like`] but shaped as the real problem's rows are for the convex
/// kernel: no noise, so a driving row is convex in the control (a parabola, exactly convex
/// in its stored values at these curvatures), and on about a third of the driving steps the
/// controls below a random one cost nothing (electric driving), a concave kink that splits
/// the row into two convex runs. Deterministic for a given `seed`.
pub fn synthetic_nedc_convex(
    n_states: usize,
    n_controls: usize,
    n_steps: usize,
    seed: u64,
) -> (Grid, CostMatrix) {
    let (grid, noisy) = synthetic_nedc_like(n_states, n_controls, n_steps, seed);
    let m = n_controls;
    let mut rng = SplitMix64::new(seed ^ 0xC0_4E);
    let mut data = Vec::with_capacity(n_steps * m);
    for k in 0..n_steps {
        let row = noisy.row(k);
        let fin: Vec<usize> = (0..m).filter(|&j| row[j].is_finite()).collect();
        let moving = fin.len() > 2 * (m / 100).max(1) + 1;
        if !moving {
            data.extend_from_slice(row);
            continue;
        }
        let (lo, hi) = (fin[0], fin[fin.len() - 1]);
        let j0 = rng.range(lo, hi) as f64;
        let a = 0.1 + 0.5 * rng.next_f64();
        let b = 0.5 + 8.0 * rng.next_f64();
        let electric = if rng.next_f64() < 0.35 {
            rng.range(lo, (lo + hi) / 2)
        } else {
            lo
        };
        data.extend((0..m).map(|j| {
            let z = (j as f64 - j0) / m as f64;
            match j {
                j if j < lo || j > hi => f64::INFINITY,
                j if j < electric => 0.0,
                _ => a + b * z * z,
            }
        }));
    }
    let cost = CostMatrix::new(n_steps, m, data).expect("synthetic costs are valid");
    (grid, cost)
}

/// Like [`synthetic_nedc_like`] but with every control feasible at every step: the worst
/// case, `n_states · n_controls · n_steps` add-and-compare.
pub fn synthetic_dense(
    n_states: usize,
    n_controls: usize,
    n_steps: usize,
    seed: u64,
) -> (Grid, CostMatrix) {
    let (grid, _) = synthetic_nedc_like(n_states, n_controls, n_steps, seed);
    let mut rng = SplitMix64::new(seed ^ 0xD1CE);
    let m = n_controls;
    let cost = CostMatrix::from_fn(n_steps, m, |_, j| {
        let z = (j as f64 - (m / 2) as f64) / m as f64;
        0.3 + 4.0 * z * z + 0.02 * rng.next_f64()
    })
    .expect("synthetic costs are valid");
    (grid, cost)
}

/// Like [`synthetic_nedc_like`] but with every control feasible and costs independent
/// and uniform in 0–2 g: no structure for the solver to exploit.
pub fn synthetic_unstructured(
    n_states: usize,
    n_controls: usize,
    n_steps: usize,
    seed: u64,
) -> (Grid, CostMatrix) {
    let (grid, _) = synthetic_nedc_like(n_states, n_controls, n_steps, seed);
    let mut rng = SplitMix64::new(seed ^ 0x0BAD);
    let cost = CostMatrix::from_fn(n_steps, n_controls, |_, _| 2.0 * rng.next_f64())
        .expect("synthetic costs are valid");
    (grid, cost)
}

/// Every control feasible, cost linear in the shift (`1.2 + 0.001 · shift`): the
/// cost-to-come becomes linear in the state and all controls tie, so that nothing can be
/// pruned. The worst case of the solver's pruning (about 10 % slower than no pruning).
pub fn synthetic_linear(n_states: usize, n_controls: usize, n_steps: usize) -> (Grid, CostMatrix) {
    let (grid, _) = synthetic_nedc_like(n_states, n_controls, n_steps, 0);
    let center = (n_controls / 2) as f64;
    let cost = CostMatrix::from_fn(n_steps, n_controls, |_, j| {
        1.2 + 0.001 * (j as f64 - center)
    })
    .expect("synthetic costs are valid");
    (grid, cost)
}

/// The synthetic problem of the thesis's grid step `grid_step_j` joules on a 1180-step
/// cycle: `1 550 000 / grid_step_j` states (15 500 at 100 J), `21 300 / grid_step_j`
/// controls (213 at 100 J).
pub fn nedc_like_for_grid_step(grid_step_j: usize, seed: u64) -> (Grid, CostMatrix) {
    synthetic_nedc_like(1_550_000 / grid_step_j, 21_300 / grid_step_j, 1180, seed)
}

/// [`synthetic_nedc_convex`] on the grid of [`nedc_like_for_grid_step`].
pub fn nedc_convex_for_grid_step(grid_step_j: usize, seed: u64) -> (Grid, CostMatrix) {
    synthetic_nedc_convex(1_550_000 / grid_step_j, 21_300 / grid_step_j, 1180, seed)
}

/// A small random multi-mode problem (1–3 modes over 1–2 cost classes, random transitions
/// and start modes, costs in quarter units with ties and `+∞`), for tests against
/// [`brute_force_modes`](crate::brute_force_modes); always a valid problem, small enough
/// for the brute force.
pub fn random_mode_problem(seed: u64) -> (Grid, ModeGraph, ModeCost) {
    let mut r = SplitMix64::new(seed);
    let n = r.range(1, 12);
    let u_max = r.range(0, 2.min(n - 1)) as i64;
    let u_steps: Vec<i64> = (-u_max..=u_max).filter(|_| r.next_f64() < 0.8).collect();
    let u_steps = if u_steps.is_empty() { vec![0] } else { u_steps };
    let n_modes = r.range(1, 3);
    let n_classes = r.range(1, n_modes.min(2));
    let class = (0..n_modes).map(|_| r.range(0, n_classes - 1)).collect();
    let mut transitions = Vec::new();
    for from in 0..n_modes {
        for to in 0..n_modes {
            if from == to || r.next_f64() < 0.6 {
                let cost = [0.0, 0.25, 1.0][r.range(0, 2)];
                transitions.push(Transition { from, to, cost });
            }
        }
    }
    let mut start: Vec<usize> = (0..n_modes).filter(|_| r.next_f64() < 0.6).collect();
    if start.is_empty() {
        start.push(r.range(0, n_modes - 1));
    }
    let m = u_steps.len();
    let width = (n_modes * m) as f64;
    let mut n_steps = r.range(0, 6);
    while n_steps > 0 && width.powi(n_steps as i32) > 2e4 {
        n_steps -= 1;
    }
    let x0 = r.range(0, n - 1);
    let lo = r.range(0, n - 1);
    let end = End::Window(lo, r.range(lo, n - 1));
    let data = (0..n_steps * n_classes * m)
        .map(|_| {
            if r.next_f64() < 0.3 {
                f64::INFINITY
            } else {
                (r.range(0, 4) as f64) * 0.25
            }
        })
        .collect();
    let cost = ModeCost::new(n_steps, n_classes, m, data).expect("valid costs");
    let graph = ModeGraph {
        class,
        transitions,
        start,
    };
    (Grid::new(n, x0, end, u_steps), graph, cost)
}

/// The synthetic NEDC-shaped problem with `n_gears` gears times engine off/on as modes
/// (`2 · n_gears` modes, one cost class each): gear `g` costs the base matrix's cost plus
/// `0.05 g · |g − g*_k|` with a preferred gear `g*_k` drifting along the cycle, engine off
/// is feasible only at zero cost controls of standstill steps and at every control below
/// the band centre while driving (electric driving) at 0 fuel. Shifts of at most ±1
/// (`adjacent_shifts`) or any, at `shift_cost`; starts at `start_cost`. The shape of the
/// real problem's modes for benchmarks, deterministic for a given `seed`.
pub fn synthetic_modes(
    grid_step_j: usize,
    n_gears: usize,
    start_cost: f64,
    shift_cost: f64,
    adjacent_shifts: bool,
    seed: u64,
) -> (Grid, ModeGraph, ModeCost) {
    let (grid, base) = nedc_like_for_grid_step(grid_step_j, seed);
    let (n_t, m) = (base.n_steps(), base.n_controls());
    let n_classes = 2 * n_gears;
    let mut rng = SplitMix64::new(seed ^ 0x6EA5);
    let mut data = Vec::with_capacity(n_t * n_classes * m);
    let mut pref = 1usize;
    for k in 0..n_t {
        if rng.next_f64() < 0.05 {
            pref = rng.range(1, n_gears);
        }
        let row = base.row(k);
        let moving = row.iter().filter(|c| c.is_finite()).count() > 2 * (m / 100).max(1) + 1;
        for on in [false, true] {
            for g in 1..=n_gears {
                data.extend(row.iter().enumerate().map(|(j, &c)| match (on, moving) {
                    (true, _) => c + 0.05 * g as f64 * (g as f64 - pref as f64).abs(),
                    (false, false) => c,
                    (false, true) if j < m / 2 && c.is_finite() => 0.0,
                    (false, true) => f64::INFINITY,
                }));
            }
        }
    }
    let cost = ModeCost::new(n_t, n_classes, m, data).expect("synthetic costs are valid");
    let mode = |on: usize, g: usize| on * n_gears + g;
    let mut transitions = Vec::new();
    for (a, b) in (0..2).flat_map(|a| (0..2).map(move |b| (a, b))) {
        for g in 0..n_gears {
            for h in 0..n_gears {
                if adjacent_shifts && g.abs_diff(h) > 1 {
                    continue;
                }
                let start = if a == 0 && b == 1 { start_cost } else { 0.0 };
                let shift = if g == h { 0.0 } else { shift_cost };
                transitions.push(Transition {
                    from: mode(a, g),
                    to: mode(b, h),
                    cost: start + shift,
                });
            }
        }
    }
    let graph = ModeGraph {
        class: (0..n_classes).collect(),
        transitions,
        start: (0..n_classes).collect(),
    };
    (grid, graph, cost)
}
