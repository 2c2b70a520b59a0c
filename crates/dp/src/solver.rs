//! The solver driver: forward cost-to-come over shrinking windows, checkpoints, and
//! backtracking by recomputation.
//!
//! Memory: instead of a node matrix (the argmin per step and state), the forward pass
//! keeps the cost-to-come of every `stride`-th step only. Backtracking then walks the
//! checkpoint segments from the end; within a segment it recomputes the cost-to-come
//! on the *cone* of states that can still lead to the already known path state at the
//! segment's end, and picks, going back, the predecessor whose cost-to-come plus move
//! cost equals the node's value exactly (the values are recomputed by the same float
//! operations, so equality is exact). The cones are narrow, so the recomputation adds
//! only a few per cent to the forward work. `stride` is the smallest interval that keeps
//! the checkpoints within [`CHECKPOINT_BUDGET`] on the full grid width: 2 on the 100 J
//! NEDC grid, 11 on the 10 J one.

use crate::cost::{CostMatrix, StateCost};
use crate::error::{invalid, DpError};
use crate::grid::{target_windows, Grid, Span};
use crate::kernel::{Kernel, KernelStats, MatrixStepper, StateStepper, Stepper};
use crate::layer::Layer;
use crate::segmented::{SegmentStepper, SegmentedCost};

/// Bytes the forward checkpoints may take (estimated on the full grid width).
const CHECKPOINT_BUDGET: usize = 128 << 20;

/// An optimal path.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Minimal total cost (sum of the move costs, added in step order).
    pub total_cost: f64,
    /// States at time indices `0..=n_steps` (`states[0] == x0`).
    pub states: Vec<usize>,
    /// Control index applied at each step `0..n_steps`.
    pub controls: Vec<usize>,
}

/// Solves the problem with a state-independent cost matrix `c(k, j)`.
///
/// Minimises `Σ_k c(k, j_k)` over control sequences that keep the state on the grid and
/// within the bounds and end in the end window. Ties are broken deterministically: the
/// lowest end state among those of minimal cost, then, going back from the end, at every
/// step the smallest control index whose predecessor's cost-to-come plus move cost
/// equals the node's cost-to-come. The result is bit-identical for any thread count.
///
/// Costs whose running sum overflows to `+∞` count as infeasible.
///
/// # Errors
/// [`DpError::InvalidGrid`] for a malformed grid or a cost matrix whose width is not
/// `u_steps.len()`; [`DpError::Infeasible`] when no finite-cost path exists.
pub fn solve(grid: &Grid, cost: &CostMatrix) -> Result<Solution, DpError> {
    solve_with_progress(grid, cost, &|_| {})
}

/// [`solve`], calling `progress(k)` after each of the `n_steps` forward steps with the
/// number of steps done, in order and one call at a time (from the thread driving the
/// solve, a rayon worker); the short backtracking is not reported.
pub fn solve_with_progress(
    grid: &Grid,
    cost: &CostMatrix,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Solution, DpError> {
    solve_matrix(grid, cost, Kernel::configured(), progress).map(|(s, _)| s)
}

/// [`solve`] on the step kernel `kernel`, with how its forward pass stepped: the same
/// result, bit for bit, on either kernel (for benchmarks and tests).
pub fn solve_with_kernel(
    grid: &Grid,
    cost: &CostMatrix,
    kernel: Kernel,
) -> Result<(Solution, KernelStats), DpError> {
    solve_matrix(grid, cost, kernel, &|_| {})
}

fn solve_matrix(
    grid: &Grid,
    cost: &CostMatrix,
    kernel: Kernel,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<(Solution, KernelStats), DpError> {
    grid.validate(cost.n_steps())?;
    if cost.n_controls() != grid.n_controls() {
        return Err(invalid(format!(
            "cost matrix has {} controls, u_steps has {}",
            cost.n_controls(),
            grid.n_controls()
        )));
    }
    let stepper = MatrixStepper {
        u: &grid.u_steps,
        cost,
        kernel,
    };
    run(grid, cost.n_steps(), &stepper, progress, None)
}

/// Solves the problem with a general state-dependent cost `c(k, x, j)`.
///
/// Same problem, tie rule and errors as [`solve`]; slower, as no control can be
/// skipped and the cost is evaluated per state. A NaN or negative cost met during the
/// solve is reported as [`DpError::InvalidGrid`].
pub fn solve_state_dependent(grid: &Grid, cost: &impl StateCost) -> Result<Solution, DpError> {
    solve_state_dependent_with_progress(grid, cost, &|_| {})
}

/// [`solve_state_dependent`] with a progress callback as in [`solve_with_progress`].
pub fn solve_state_dependent_with_progress(
    grid: &Grid,
    cost: &impl StateCost,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Solution, DpError> {
    let stepper = StateStepper {
        u: &grid.u_steps,
        cost,
    };
    run(grid, cost.n_steps(), &stepper, progress, None).map(|(s, _)| s)
}

/// Solves the problem with a [`SegmentedCost`] (affine in a state weight per segment)
/// on its vectorised step: the same problem, tie rule, errors and result, bit for bit, as
/// [`solve_state_dependent`] on the same cost.
pub fn solve_segmented(grid: &Grid, cost: &SegmentedCost) -> Result<Solution, DpError> {
    if cost.n_states() != grid.n_states || cost.n_controls() != grid.n_controls() {
        return Err(invalid(format!(
            "segmented cost has {} states x {} controls, the grid {} x {}",
            cost.n_states(),
            cost.n_controls(),
            grid.n_states,
            grid.n_controls()
        )));
    }
    let stepper = SegmentStepper {
        u: &grid.u_steps,
        cost,
    };
    run(grid, cost.n_steps(), &stepper, &|_| {}, None).map(|(s, _)| s)
}

fn infeasible(from_step: usize, n_steps: usize) -> DpError {
    DpError::Infeasible { from_step, n_steps }
}

/// Shift range `(min, max)` of the controls `ctl` (ascending, so are the shifts).
fn shifts(u: &[i64], ctl: &[usize]) -> Option<(i64, i64)> {
    Some((u[*ctl.first()?], u[*ctl.last()?]))
}

/// The solver proper; `stride` overrides the checkpoint interval (tests).
///
/// Runs as one task of the current rayon pool: a caller outside the pool would
/// otherwise hand every step's chunks to the pool and sleep until they are done, and
/// waking threads twice per step costs about a sixth of the solve.
fn run<S: Stepper>(
    grid: &Grid,
    n_steps: usize,
    st: &S,
    progress: &(dyn Fn(usize) + Sync),
    stride: Option<usize>,
) -> Result<(Solution, KernelStats), DpError> {
    grid.validate(n_steps)?;
    rayon::scope(|_| run_in_pool(grid, n_steps, st, progress, stride))
}

fn run_in_pool<S: Stepper>(
    grid: &Grid,
    n_steps: usize,
    st: &S,
    progress: &(dyn Fn(usize) + Sync),
    stride: Option<usize>,
) -> Result<(Solution, KernelStats), DpError> {
    let (n, u) = (grid.n_states, st.u_steps());
    let targets = target_windows(grid, n_steps);
    if !targets[0].is_some_and(|h| h.contains(grid.x0)) {
        return Err(infeasible(0, n_steps));
    }
    let stride = stride
        .unwrap_or_else(|| {
            (n.saturating_mul(n_steps + 1).saturating_mul(8)).div_ceil(CHECKPOINT_BUDGET)
        })
        .max(1);

    // Forward: cost-to-come restricted to the window of states that are reachable
    // (trimmed to the finite values) and can still reach the end.
    let margin = (u[u.len() - 1] - u[0]) as usize;
    let mut layer = Layer::new(margin);
    layer.reset(Span::new(grid.x0, grid.x0), 0)[0] = 0.0;
    let mut spans = Vec::with_capacity(n_steps + 1);
    spans.push(layer.span());
    let mut checkpoints: Vec<(usize, Vec<f64>)> = Vec::new();
    let mut ctl = Vec::new();
    let mut next = Layer::new(margin);
    let mut stats = KernelStats::default();
    for k in 0..n_steps {
        st.controls(k, &mut ctl);
        let dst = shifts(u, &ctl)
            .and_then(|(a, b)| layer.span().widen(a, b, n))
            .and_then(|s| s.intersect(targets[k + 1]?))
            .ok_or_else(|| infeasible(k + 1, n_steps))?;
        if k % stride == 0 {
            // Copy the checkpoint while the other thread starts on the step.
            let (snap, res) = rayon::join(
                || (layer.lo, layer.vals().to_vec()),
                || st.relax(k, &ctl, &layer, dst, &mut next),
            );
            checkpoints.push(snap);
            stats.add(res?);
        } else {
            stats.add(st.relax(k, &ctl, &layer, dst, &mut next)?);
        }
        if !next.trim() {
            return Err(infeasible(k + 1, n_steps));
        }
        std::mem::swap(&mut layer, &mut next);
        spans.push(layer.span());
        progress(k + 1);
    }

    let mut states = vec![0; n_steps + 1];
    let mut controls = vec![0; n_steps];
    // Lowest state among the cheapest: strict `<` keeps the first.
    let (mut best_i, mut total_cost) = (0, layer.vals()[0]);
    for (i, &v) in layer.vals().iter().enumerate() {
        if v < total_cost {
            (best_i, total_cost) = (i, v);
        }
    }
    states[n_steps] = layer.lo + best_i;
    drop((layer, next));

    for seg in (0..n_steps.div_ceil(stride)).rev() {
        let s0 = seg * stride;
        let e = (s0 + stride).min(n_steps);
        // cones[i - s0]: states at time i from which states[e] is reachable.
        let mut cones = vec![Span::new(states[e], states[e]); e - s0 + 1];
        for i in (s0..e).rev() {
            st.controls(i, &mut ctl);
            // Never empty: the forward pass found a predecessor for every state of
            // spans[i + 1] within these shifts.
            cones[i - s0] = shifts(u, &ctl)
                .and_then(|(a, b)| cones[i + 1 - s0].widen(-b, -a, n))
                .and_then(|c| c.intersect(spans[i]))
                .ok_or(DpError::InconsistentCost { step: i })?;
        }
        checkpoints.truncate(seg + 1);
        let mut layers = Vec::with_capacity(e - s0 + 1);
        let (lo, vals) = &checkpoints[seg];
        let c = cones[0];
        layers.push(Layer::from_slice(c, &vals[c.lo - lo..=c.hi - lo], margin));
        for i in s0..e {
            st.controls(i, &mut ctl);
            let mut next = Layer::new(margin);
            st.relax(i, &ctl, &layers[i - s0], cones[i + 1 - s0], &mut next)?;
            layers.push(next);
        }
        for i in (s0..e).rev() {
            let y = states[i + 1];
            let target = layers[i + 1 - s0].get(y);
            let prev = &layers[i - s0];
            st.controls(i, &mut ctl);
            let (j, x) = ctl
                .iter()
                .find_map(|&j| {
                    let x = usize::try_from(y as i64 - u[j]).ok()?;
                    let jx = prev.get(x);
                    (jx < f64::INFINITY && jx + st.edge(i, x, j) == target).then_some((j, x))
                })
                .ok_or(DpError::InconsistentCost { step: i })?;
            controls[i] = j;
            states[i] = x;
        }
    }
    let sol = Solution {
        total_cost,
        states,
        controls,
    };
    Ok((sol, stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench_support::SplitMix64;
    use crate::grid::End;
    use proptest::prelude::*;

    fn random_problem(seed: u64) -> (Grid, CostMatrix) {
        let mut r = SplitMix64::new(seed);
        let n = r.range(1, 40);
        let u_max = r.range(0, 4.min(n - 1)) as i64;
        let u_steps: Vec<i64> = (-u_max..=u_max).filter(|_| r.next_f64() < 0.8).collect();
        let u_steps = if u_steps.is_empty() { vec![0] } else { u_steps };
        let n_steps = r.range(0, 30);
        let x0 = r.range(0, n - 1);
        let lo = r.range(0, n - 1);
        let end = End::Window(lo, r.range(lo, n - 1));
        let m = u_steps.len();
        let cost = CostMatrix::from_fn(n_steps, m, |_, _| {
            if r.next_f64() < 0.3 {
                f64::INFINITY
            } else {
                (r.range(0, 4) as f64) * 0.25
            }
        })
        .unwrap();
        (Grid::new(n, x0, end, u_steps), cost)
    }

    proptest! {
        /// Backtracking from checkpoints gives the same answer, bit for bit, whatever
        /// the checkpoint interval (the default one is 1 on such small problems) and kernel.
        #[test]
        fn checkpoint_stride_is_invisible(seed in any::<u64>(), stride in 2usize..9) {
            let (grid, cost) = random_problem(seed);
            let m = |kernel, s| {
                let st = MatrixStepper { u: &grid.u_steps, cost: &cost, kernel };
                run(&grid, cost.n_steps(), &st, &|_| {}, Some(s)).map(|r| r.0)
            };
            let full = m(Kernel::Reference, 1);
            prop_assert_eq!(&full, &m(Kernel::Reference, stride));
            prop_assert_eq!(&full, &m(Kernel::Convex { min_run: 1 }, stride));
            let sd = StateStepper { u: &grid.u_steps, cost: &cost };
            let strided = run(&grid, cost.n_steps(), &sd, &|_| {}, Some(stride)).map(|r| r.0);
            prop_assert_eq!(&full, &strided);
        }
    }

    #[test]
    fn default_stride_spans_several_steps_on_big_grids() {
        // 10 J NEDC: 155 000 states x 1181 time indices x 8 B = 1.46 GB of layers.
        let full = 155_000usize * 1181 * 8;
        assert_eq!(full.div_ceil(CHECKPOINT_BUDGET), 11);
    }
}
