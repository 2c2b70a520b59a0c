//! Synthetic cost matrices shaped like the NEDC problem, for benchmarks (`benches/solver.rs`,
//! `examples/solve_synthetic.rs`, `cargo xtask bench`). Not part of the solver's API proper.

use crate::cost::CostMatrix;
use crate::grid::{End, Grid};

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
