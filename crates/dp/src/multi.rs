//! The multi-mode solver: the grid state times a small set of discrete modes.
//!
//! One step is `J_{k+1}[m'][y] = min_j (E_{m'}[y − u_j] + c(k, class(m'), j))` with the
//! *entry* vector `E_{m'}[x] = min over transitions m → m' of (J_k[m][x] + cost)`. The
//! transition costs depend on neither the state nor the control, so the entry vector is an
//! elementwise minimum over a few vectors, and the step proper is the matrix solver's
//! vectorised, pruned add-and-min, once per mode (modes in parallel). As in the one-mode
//! solver only minima are computed, so results are bit-identical on any thread count, and
//! the path is recovered from checkpoints by exact equality (`solver` module notes).
//!
//! Ties, the documented rule: at the end the cheapest `(mode, state)` with the lowest mode,
//! then the lowest state; going back, the smallest control index whose entry value plus
//! move cost equals the node's value, then the lowest predecessor mode whose value plus
//! transition cost equals that entry value.

use rayon::prelude::*;

use crate::error::{invalid, DpError};
use crate::grid::{target_windows, Grid, Span};
use crate::kernel::{relax_row, Kernel, KernelStats, Path};
use crate::layer::Layer;
use crate::modes::{ModeCost, ModeGraph, ModeSolution};

const INF: f64 = f64::INFINITY;
/// Bytes the forward checkpoints may take (on the full grid width, all modes).
const CHECKPOINT_BUDGET: usize = 128 << 20;

/// Every mode's cost-to-come at one time index, `(lo, values)` where finite anywhere.
type Checkpoint = Vec<Option<(usize, Vec<f64>)>>;

/// One mode's cost-to-come and its scratch entry vector.
#[derive(Debug, Clone)]
struct Slot {
    live: bool,
    layer: Layer,
    entry: Layer,
    /// How the step into this layer went.
    path: Option<Path>,
}

/// Solves a multi-mode problem: minimises transition plus move costs over paths that start
/// at `grid.x0` in one of `modes.start`, keep the state on the grid and within its bounds,
/// and end in the end window in any mode. Tie rule in the module notes.
///
/// # Errors
/// [`DpError::InvalidGrid`] for a malformed grid or mode graph, or costs of the wrong
/// size; [`DpError::Infeasible`] when no finite path exists, `from_step` as for
/// [`solve`](crate::solve) with (mode, state) pairs in place of states.
pub fn solve_modes(
    grid: &Grid,
    modes: &ModeGraph,
    cost: &ModeCost,
) -> Result<ModeSolution, DpError> {
    solve_modes_with_progress(grid, modes, cost, &|_| {})
}

/// [`solve_modes`] with a progress callback as in [`solve_with_progress`](crate::solve_with_progress).
pub fn solve_modes_with_progress(
    grid: &Grid,
    modes: &ModeGraph,
    cost: &ModeCost,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<ModeSolution, DpError> {
    grid.validate(cost.n_steps())?;
    modes.validate(cost.n_classes())?;
    if cost.n_controls() != grid.n_controls() {
        return Err(invalid(format!(
            "mode cost has {} controls, u_steps has {}",
            cost.n_controls(),
            grid.n_controls()
        )));
    }
    let p = Problem::new(grid, modes, cost, Kernel::configured());
    rayon::scope(|_| p.run(progress, None)).map(|(s, _)| s)
}

/// [`solve_modes`] on the step kernel `kernel`, with how its forward pass stepped (each
/// mode's step counts as a step): the same result, bit for bit, on any kernel.
pub fn solve_modes_with_kernel(
    grid: &Grid,
    modes: &ModeGraph,
    cost: &ModeCost,
    kernel: Kernel,
) -> Result<(ModeSolution, KernelStats), DpError> {
    grid.validate(cost.n_steps())?;
    modes.validate(cost.n_classes())?;
    if cost.n_controls() != grid.n_controls() {
        return Err(invalid(format!(
            "mode cost has {} controls, u_steps has {}",
            cost.n_controls(),
            grid.n_controls()
        )));
    }
    let p = Problem::new(grid, modes, cost, kernel);
    rayon::scope(|_| p.run(&|_| {}, None))
}

struct Problem<'a> {
    grid: &'a Grid,
    modes: &'a ModeGraph,
    cost: &'a ModeCost,
    incoming: Vec<Vec<(usize, f64)>>,
    margin: usize,
    kernel: Kernel,
}

/// The finite controls of `row`, ascending.
fn feasible(row: &[f64], out: &mut Vec<usize>) {
    out.clear();
    out.extend((0..row.len()).filter(|&j| row[j] < INF));
}

fn hull(a: Option<Span>, b: Span) -> Span {
    a.map_or(b, |a| Span::new(a.lo.min(b.lo), a.hi.max(b.hi)))
}

impl<'a> Problem<'a> {
    fn new(grid: &'a Grid, modes: &'a ModeGraph, cost: &'a ModeCost, kernel: Kernel) -> Self {
        let u = &grid.u_steps;
        Problem {
            grid,
            modes,
            cost,
            incoming: modes.incoming(),
            margin: (u[u.len() - 1] - u[0]) as usize,
            kernel,
        }
    }

    fn slots(&self) -> Vec<Slot> {
        let l = Layer::new(self.margin);
        let s = Slot {
            live: false,
            layer: l.clone(),
            entry: l,
            path: None,
        };
        vec![s; self.modes.n_modes()]
    }

    /// The shift range of every class's finite controls at step `k` together.
    fn shifts(&self, k: usize) -> Option<(i64, i64)> {
        let u = &self.grid.u_steps;
        let mut r: Option<(i64, i64)> = None;
        for c in 0..self.cost.n_classes() {
            let row = self.cost.row(k, c);
            let lo = row.iter().position(|v| *v < INF);
            let hi = row.iter().rposition(|v| *v < INF);
            if let (Some(lo), Some(hi)) = (lo, hi) {
                r = Some(r.map_or((u[lo], u[hi]), |(a, b)| (a.min(u[lo]), b.max(u[hi]))));
            }
        }
        r
    }

    /// Mode `m`'s layer at time `k + 1` from the layers `prev` at time `k`, within `clip`;
    /// `false` when it has no finite value.
    fn step_mode(&self, k: usize, m: usize, prev: &[Slot], clip: Span, slot: &mut Slot) -> bool {
        let mut span = None;
        for &(f, _) in &self.incoming[m] {
            if prev[f].live {
                span = Some(hull(span, prev[f].layer.span()));
            }
        }
        let Some(span) = span else { return false };
        let row = self.cost.row(k, self.modes.class[m]);
        let mut ctl = Vec::new();
        feasible(row, &mut ctl);
        let u = &self.grid.u_steps;
        let Some(dst) = ctl
            .first()
            .and_then(|&a| span.widen(u[a], u[ctl[ctl.len() - 1]], self.grid.n_states))
            .and_then(|d| d.intersect(clip))
        else {
            return false;
        };
        let e = slot.entry.reset(span, 0);
        e.fill(INF);
        for &(f, t) in &self.incoming[m] {
            if !prev[f].live {
                continue;
            }
            let s = prev[f].layer.span();
            let out = &mut e[s.lo - span.lo..=s.hi - span.lo];
            for (o, &v) in out.iter_mut().zip(prev[f].layer.vals()) {
                let v = v + t;
                *o = if *o < v { *o } else { v };
            }
        }
        slot.path = Some(relax_row(
            u,
            row,
            &ctl,
            &slot.entry,
            dst,
            &mut slot.layer,
            self.kernel,
        ));
        slot.layer.trim()
    }

    /// All modes one step on, in parallel; `clip` gives each time index's window.
    fn step_all(&self, k: usize, prev: &[Slot], next: &mut [Slot], clip: Span) {
        next.par_iter_mut().enumerate().for_each(|(m, slot)| {
            slot.path = None;
            slot.live = self.step_mode(k, m, prev, clip, slot);
        });
    }

    fn run(
        &self,
        progress: &(dyn Fn(usize) + Sync),
        stride: Option<usize>,
    ) -> Result<(ModeSolution, KernelStats), DpError> {
        let (grid, n_steps, n_modes) = (self.grid, self.cost.n_steps(), self.modes.n_modes());
        let infeasible = |from_step| DpError::Infeasible { from_step, n_steps };
        let targets = target_windows(grid, n_steps);
        if !targets[0].is_some_and(|h| h.contains(grid.x0)) {
            return Err(infeasible(0));
        }
        let stride = stride
            .unwrap_or_else(|| {
                let bytes = grid.n_states * n_modes * (n_steps + 1) * 8;
                bytes.div_ceil(CHECKPOINT_BUDGET)
            })
            .max(1);
        let mut cur = self.slots();
        for &m in &self.modes.start {
            cur[m].layer.reset(Span::new(grid.x0, grid.x0), 0)[0] = 0.0;
            cur[m].live = true;
        }
        let mut next = self.slots();
        let mut hulls = vec![Span::new(grid.x0, grid.x0)];
        let mut checkpoints: Vec<Checkpoint> = Vec::new();
        let mut stats = KernelStats::default();
        for k in 0..n_steps {
            if k % stride == 0 {
                checkpoints.push(snapshot(&cur));
            }
            let clip = targets[k + 1].ok_or_else(|| infeasible(k + 1))?;
            self.step_all(k, &cur, &mut next, clip);
            for p in next.iter().filter_map(|s| s.path) {
                stats.add(p);
            }
            std::mem::swap(&mut cur, &mut next);
            let h = live_hull(&cur).ok_or_else(|| infeasible(k + 1))?;
            hulls.push(h);
            progress(k + 1);
        }
        // Lowest mode, then lowest state, among the cheapest: strict `<` keeps the first.
        let (mut best, mut total_cost) = ((0, 0), INF);
        for (m, s) in cur.iter().enumerate().filter(|(_, s)| s.live) {
            for (i, &v) in s.layer.vals().iter().enumerate() {
                if v < total_cost {
                    (best, total_cost) = ((m, s.layer.lo + i), v);
                }
            }
        }
        let mut states = vec![0; n_steps + 1];
        let mut modes = vec![0; n_steps + 1];
        let mut controls = vec![0; n_steps];
        (modes[n_steps], states[n_steps]) = best;
        drop((cur, next));
        for seg in (0..n_steps.div_ceil(stride)).rev() {
            let s0 = seg * stride;
            let e = (s0 + stride).min(n_steps);
            checkpoints.truncate(seg + 1);
            let layers = self.recompute(s0, e, states[e], &hulls, &checkpoints[seg])?;
            for i in (s0..e).rev() {
                let (m, x, j) = self.back(i, modes[i + 1], states[i + 1], &layers[i - s0..])?;
                (modes[i], states[i], controls[i]) = (m, x, j);
            }
        }
        let sol = ModeSolution {
            total_cost,
            states,
            modes,
            controls,
        };
        Ok((sol, stats))
    }

    /// The layers of time indices `s0..=e` on the cone of states leading to `y_e`.
    fn recompute(
        &self,
        s0: usize,
        e: usize,
        y_e: usize,
        hulls: &[Span],
        checkpoint: &[Option<(usize, Vec<f64>)>],
    ) -> Result<Vec<Vec<Slot>>, DpError> {
        let n = self.grid.n_states;
        let mut cones = vec![Span::new(y_e, y_e); e - s0 + 1];
        for i in (s0..e).rev() {
            cones[i - s0] = self
                .shifts(i)
                .and_then(|(a, b)| cones[i + 1 - s0].widen(-b, -a, n))
                .and_then(|c| c.intersect(hulls[i]))
                .ok_or(DpError::InconsistentCost { step: i })?;
        }
        let mut first = self.slots();
        for (slot, cp) in first.iter_mut().zip(checkpoint) {
            let Some((lo, vals)) = cp else { continue };
            let s = Span::new(*lo, lo + vals.len() - 1);
            if let Some(c) = s.intersect(cones[0]) {
                let v = &vals[c.lo - lo..=c.hi - lo];
                slot.layer = Layer::from_slice(c, v, self.margin);
                slot.live = slot.layer.trim();
            }
        }
        let mut layers = vec![first];
        for i in s0..e {
            let mut next = self.slots();
            self.step_all(i, &layers[i - s0], &mut next, cones[i + 1 - s0]);
            layers.push(next);
        }
        Ok(layers)
    }

    /// The predecessor `(mode, state, control)` of `(m2, y)` at time `i + 1`; `layers[0]`
    /// and `layers[1]` are time indices `i` and `i + 1`.
    fn back(
        &self,
        i: usize,
        m2: usize,
        y: usize,
        layers: &[Vec<Slot>],
    ) -> Result<(usize, usize, usize), DpError> {
        let at = |s: &Slot, x: usize| if s.live { s.layer.get(x) } else { INF };
        let target = at(&layers[1][m2], y);
        let row = self.cost.row(i, self.modes.class[m2]);
        let u = &self.grid.u_steps;
        let inc = &self.incoming[m2];
        let entry = |x: usize| {
            inc.iter()
                .map(|&(f, t)| at(&layers[0][f], x) + t)
                .fold(INF, |a, v| if a < v { a } else { v })
        };
        (0..row.len())
            .filter(|&j| row[j] < INF)
            .find_map(|j| {
                let x = usize::try_from(y as i64 - u[j]).ok()?;
                let ex = entry(x);
                (ex < INF && ex + row[j] == target).then(|| {
                    let (m, _) = *inc
                        .iter()
                        .find(|&&(f, t)| at(&layers[0][f], x) + t == ex)
                        .expect("the entry value is one of its terms");
                    (m, x, j)
                })
            })
            .ok_or(DpError::InconsistentCost { step: i })
    }
}

fn snapshot(slots: &[Slot]) -> Checkpoint {
    slots
        .iter()
        .map(|s| s.live.then(|| (s.layer.lo, s.layer.vals().to_vec())))
        .collect()
}

fn live_hull(slots: &[Slot]) -> Option<Span> {
    slots
        .iter()
        .filter(|s| s.live)
        .fold(None, |h, s| Some(hull(h, s.layer.span())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench_support::random_mode_problem;
    use proptest::prelude::*;

    proptest! {
        /// Backtracking from checkpoints gives the same answer, bit for bit, whatever the
        /// checkpoint interval.
        #[test]
        fn checkpoint_stride_is_invisible(seed in any::<u64>(), stride in 2usize..9) {
            let (grid, modes, cost) = random_mode_problem(seed);
            let p = Problem::new(&grid, &modes, &cost, Kernel::Convex { min_run: 1 });
            let full = p.run(&|_| {}, Some(1));
            prop_assert_eq!(&full, &p.run(&|_| {}, Some(stride)));
        }
    }
}
