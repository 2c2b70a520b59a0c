//! Discrete modes beside the grid state: which modes there are, the transitions between
//! them with their costs, and the move costs of each mode's class, `c(k, class, j)`.
//!
//! The state of a multi-mode problem is the pair (mode `m`, grid state `x`). At step `k` the
//! solution first takes a transition `m → m'` (listed in [`ModeGraph::transitions`], with
//! its cost), then a control `j` in the new mode, at cost `c(k, class(m'), j)`, moving `x`
//! by `u_steps[j]`; the mode after step `k` is `m'`, the mode *of* step `k`. Several modes
//! may share a cost class: a mode that counts the steps since an engine start costs what
//! the engine-on mode costs, and only its transitions differ (how minimum on and off times
//! are written as modes).

use crate::error::{invalid, DpError};

/// One allowed mode change and what it costs (`≥ 0`, finite). A mode that may be kept
/// needs its own `m → m` transition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// Mode before the step.
    pub from: usize,
    /// Mode of the step.
    pub to: usize,
    /// Cost of the change, in the units of the move costs.
    pub cost: f64,
}

/// The modes of a multi-mode problem: the cost class of each, the transitions, and the
/// modes the solution may start in (at cost 0).
#[derive(Debug, Clone, PartialEq)]
pub struct ModeGraph {
    /// Cost class of each mode (a class index into [`ModeCost`]); `class.len()` modes.
    pub class: Vec<usize>,
    /// Allowed transitions, at most one per `(from, to)` pair.
    pub transitions: Vec<Transition>,
    /// Modes at time 0, without duplicates.
    pub start: Vec<usize>,
}

impl ModeGraph {
    /// Number of modes.
    pub fn n_modes(&self) -> usize {
        self.class.len()
    }

    /// Checks the graph against `n_classes` cost classes.
    pub fn validate(&self, n_classes: usize) -> Result<(), DpError> {
        let n = self.n_modes();
        if n == 0 {
            return Err(invalid("the mode graph has no modes"));
        }
        if let Some((m, c)) = self
            .class
            .iter()
            .enumerate()
            .find(|(_, c)| **c >= n_classes)
        {
            return Err(invalid(format!(
                "mode {m} has cost class {c}, not below n_classes = {n_classes}"
            )));
        }
        let mut seen = vec![false; n * n];
        for t in &self.transitions {
            if t.from >= n || t.to >= n {
                return Err(invalid(format!(
                    "transition {} -> {} names a mode not below {n}",
                    t.from, t.to
                )));
            }
            if !(t.cost.is_finite() && t.cost >= 0.0) {
                return Err(invalid(format!(
                    "transition {} -> {} costs {}: must be finite and >= 0",
                    t.from, t.to, t.cost
                )));
            }
            let cell = &mut seen[t.from * n + t.to];
            if *cell {
                return Err(invalid(format!(
                    "transition {} -> {} is listed twice",
                    t.from, t.to
                )));
            }
            *cell = true;
        }
        if self.start.is_empty() {
            return Err(invalid("no start mode"));
        }
        let mut started = vec![false; n];
        for &m in &self.start {
            if m >= n || std::mem::replace(&mut started[m], true) {
                return Err(invalid(format!(
                    "start mode {m} is not below {n} or is listed twice"
                )));
            }
        }
        Ok(())
    }

    /// For each mode, the transitions into it as `(from, cost)`, by ascending `from`.
    pub(crate) fn incoming(&self) -> Vec<Vec<(usize, f64)>> {
        let mut inc = vec![Vec::new(); self.n_modes()];
        for t in &self.transitions {
            inc[t.to].push((t.from, t.cost));
        }
        for v in &mut inc {
            v.sort_by_key(|p| p.0);
        }
        inc
    }
}

/// Move costs per step, cost class and control, `data[(k · n_classes + c) · n_controls + j]`;
/// entries `≥ 0` or `+∞`, checked on construction as for [`CostMatrix`](crate::CostMatrix).
#[derive(Debug, Clone, PartialEq)]
pub struct ModeCost {
    n_steps: usize,
    n_classes: usize,
    n_controls: usize,
    data: Vec<f64>,
}

impl ModeCost {
    /// Wraps the data (layout above).
    pub fn new(
        n_steps: usize,
        n_classes: usize,
        n_controls: usize,
        data: Vec<f64>,
    ) -> Result<Self, DpError> {
        let expected = n_steps
            .checked_mul(n_classes)
            .and_then(|v| v.checked_mul(n_controls))
            .ok_or_else(|| invalid("n_steps * n_classes * n_controls overflows"))?;
        if n_classes == 0 || data.len() != expected {
            return Err(invalid(format!(
                "mode cost data has {} entries, expected {n_steps} * {n_classes} * {n_controls} \
                 = {expected} (and at least one class)",
                data.len()
            )));
        }
        if let Some(i) = data.iter().position(|c| c.is_nan() || *c < 0.0) {
            let (row, j) = (i / n_controls, i % n_controls);
            return Err(invalid(format!(
                "mode cost(step {}, class {}, control {j}) = {} is NaN or negative",
                row / n_classes,
                row % n_classes,
                data[i]
            )));
        }
        Ok(ModeCost {
            n_steps,
            n_classes,
            n_controls,
            data,
        })
    }

    /// Number of steps.
    pub fn n_steps(&self) -> usize {
        self.n_steps
    }

    /// Number of cost classes.
    pub fn n_classes(&self) -> usize {
        self.n_classes
    }

    /// Number of controls.
    pub fn n_controls(&self) -> usize {
        self.n_controls
    }

    /// The costs of every control of class `c` at step `k`.
    #[inline]
    pub fn row(&self, k: usize, c: usize) -> &[f64] {
        let at = (k * self.n_classes + c) * self.n_controls;
        &self.data[at..at + self.n_controls]
    }

    /// Cost of control `j` in class `c` at step `k`.
    #[inline]
    pub fn get(&self, k: usize, c: usize, j: usize) -> f64 {
        self.row(k, c)[j]
    }
}

/// An optimal path of a multi-mode problem.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSolution {
    /// Minimal total cost: transition and move costs, added in step order as
    /// `(J + transition) + move`.
    pub total_cost: f64,
    /// Grid states at time indices `0..=n_steps`.
    pub states: Vec<usize>,
    /// Modes at time indices `0..=n_steps`: `modes[0]` a start mode, `modes[k + 1]` the
    /// mode of step `k`.
    pub modes: Vec<usize>,
    /// Control of each step.
    pub controls: Vec<usize>,
}
