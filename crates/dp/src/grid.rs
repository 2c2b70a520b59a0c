//! Problem geometry: the state grid, start and end conditions, control moves and bounds.

use crate::error::{invalid, DpError};

/// The end condition on the state after the last step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// The final state must be exactly this one.
    Exact(usize),
    /// The final state may be any of `lo..=hi` (inclusive).
    Window(usize, usize),
}

impl End {
    /// The allowed final states as an inclusive range `(lo, hi)`.
    pub fn range(&self) -> (usize, usize) {
        match *self {
            End::Exact(x) => (x, x),
            End::Window(lo, hi) => (lo, hi),
        }
    }
}

/// States `0..n_states`, start `x0`, end condition, the move of each control and
/// optional per-step bounds: the shape of the problem, independent of the costs.
///
/// Control `j` moves the state from `x` to `x + u_steps[j]`; `u_steps` must be strictly
/// ascending and every `|u_steps[j]| < n_states`. `bounds`, if given, has one inclusive
/// range `(lo, hi)` of allowed states for each time index `0..=n_steps`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Grid {
    /// Number of states.
    pub n_states: usize,
    /// Start state.
    pub x0: usize,
    /// End condition.
    pub end: End,
    /// State shift of each control, strictly ascending.
    pub u_steps: Vec<i64>,
    /// Allowed states per time index `0..=n_steps`, inclusive; `None` for the whole grid.
    pub bounds: Option<Vec<(usize, usize)>>,
}

impl Grid {
    /// A grid without per-step bounds.
    pub fn new(n_states: usize, x0: usize, end: End, u_steps: Vec<i64>) -> Self {
        Grid {
            n_states,
            x0,
            end,
            u_steps,
            bounds: None,
        }
    }

    /// The same grid with per-step bounds (one inclusive range per time index).
    pub fn with_bounds(mut self, bounds: Vec<(usize, usize)>) -> Self {
        self.bounds = Some(bounds);
        self
    }

    /// Number of controls, `u_steps.len()`.
    pub fn n_controls(&self) -> usize {
        self.u_steps.len()
    }

    /// Checks the grid for a problem of `n_steps` steps.
    pub fn validate(&self, n_steps: usize) -> Result<(), DpError> {
        let n = self.n_states;
        if n == 0 {
            return Err(invalid("n_states is 0"));
        }
        if self.x0 >= n {
            return Err(invalid(format!(
                "x0 = {} is not below n_states = {n}",
                self.x0
            )));
        }
        let (lo, hi) = self.end.range();
        if lo > hi || hi >= n {
            return Err(invalid(format!(
                "end window {lo}..={hi} is empty or outside 0..{n}"
            )));
        }
        if self.u_steps.is_empty() {
            return Err(invalid("u_steps is empty"));
        }
        if let Some(w) = self.u_steps.windows(2).find(|w| w[0] >= w[1]) {
            return Err(invalid(format!(
                "u_steps not strictly ascending ({} then {})",
                w[0], w[1]
            )));
        }
        // Longer moves can never stay on the grid; refusing them also keeps every
        // shifted index well inside i64.
        if let Some(u) = self.u_steps.iter().find(|u| u.unsigned_abs() >= n as u64) {
            return Err(invalid(format!(
                "|u_step| = {} is not below n_states = {n}",
                u.abs()
            )));
        }
        if let Some(b) = &self.bounds {
            if b.len() != n_steps + 1 {
                return Err(invalid(format!(
                    "bounds has {} entries, expected n_steps + 1 = {}",
                    b.len(),
                    n_steps + 1
                )));
            }
            if let Some((k, &(lo, hi))) = b
                .iter()
                .enumerate()
                .find(|(_, &(lo, hi))| lo > hi || hi >= n)
            {
                return Err(invalid(format!(
                    "bounds[{k}] = {lo}..={hi} is empty or outside 0..{n}"
                )));
            }
        }
        Ok(())
    }

    /// Bounds of time index `k` as a span (the whole grid when there are none).
    pub(crate) fn bound(&self, k: usize) -> Span {
        match &self.bounds {
            Some(b) => Span::new(b[k].0, b[k].1),
            None => Span::new(0, self.n_states - 1),
        }
    }
}

/// A non-empty inclusive range of states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Span {
    pub lo: usize,
    pub hi: usize,
}

impl Span {
    pub fn new(lo: usize, hi: usize) -> Self {
        debug_assert!(lo <= hi);
        Span { lo, hi }
    }

    pub fn len(&self) -> usize {
        self.hi - self.lo + 1
    }

    pub fn contains(&self, x: usize) -> bool {
        self.lo <= x && x <= self.hi
    }

    pub fn intersect(self, other: Span) -> Option<Span> {
        let lo = self.lo.max(other.lo);
        let hi = self.hi.min(other.hi);
        (lo <= hi).then_some(Span { lo, hi })
    }

    /// `[lo + a, hi + b]` clipped to `0..n`; `None` when nothing is left.
    pub fn widen(self, a: i64, b: i64, n: usize) -> Option<Span> {
        let lo = (self.lo as i64 + a).max(0);
        let hi = (self.hi as i64 + b).min(n as i64 - 1);
        (lo <= hi).then(|| Span::new(lo as usize, hi as usize))
    }
}

/// The target windows `H_k` of [`DpError::Infeasible`], `None` where empty.
pub(crate) fn target_windows(grid: &Grid, n_steps: usize) -> Vec<Option<Span>> {
    let (umin, umax) = (grid.u_steps[0], grid.u_steps[grid.u_steps.len() - 1]);
    let (lo, hi) = grid.end.range();
    let mut h = vec![None; n_steps + 1];
    h[n_steps] = Span::new(lo, hi).intersect(grid.bound(n_steps));
    for k in (0..n_steps).rev() {
        h[k] = h[k + 1]
            .and_then(|s| s.widen(-umax, -umin, grid.n_states))
            .and_then(|s| s.intersect(grid.bound(k)));
    }
    h
}
