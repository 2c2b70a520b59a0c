//! Costs of the moves: the state-independent matrix `C(k, j)` and the general `c(k, x, j)`.

use crate::error::{invalid, DpError};

/// State-independent costs `c(k, j)`, row-major `n_steps × n_controls` (the thesis's
/// cost matrix C). Entries are `≥ 0` or `+∞` (control infeasible at that step);
/// construction rejects NaN and negative entries, so a `CostMatrix` is always valid.
#[derive(Debug, Clone, PartialEq)]
pub struct CostMatrix {
    n_steps: usize,
    n_controls: usize,
    data: Vec<f64>,
}

impl CostMatrix {
    /// Wraps row-major data (`data[k * n_controls + j]` = cost of control `j` at step `k`).
    pub fn new(n_steps: usize, n_controls: usize, data: Vec<f64>) -> Result<Self, DpError> {
        let expected = n_steps
            .checked_mul(n_controls)
            .ok_or_else(|| invalid("n_steps * n_controls overflows"))?;
        if data.len() != expected {
            return Err(invalid(format!(
                "cost data has {} entries, expected {n_steps} * {n_controls} = {expected}",
                data.len()
            )));
        }
        if let Some(i) = data.iter().position(|c| c.is_nan() || *c < 0.0) {
            return Err(invalid(format!(
                "cost({}, {}) = {} is NaN or negative",
                i / n_controls,
                i % n_controls,
                data[i]
            )));
        }
        Ok(CostMatrix {
            n_steps,
            n_controls,
            data,
        })
    }

    /// Builds the matrix from `f(k, j)`.
    pub fn from_fn(
        n_steps: usize,
        n_controls: usize,
        mut f: impl FnMut(usize, usize) -> f64,
    ) -> Result<Self, DpError> {
        let mut data = Vec::with_capacity(n_steps.saturating_mul(n_controls));
        for k in 0..n_steps {
            data.extend((0..n_controls).map(|j| f(k, j)));
        }
        Self::new(n_steps, n_controls, data)
    }

    /// Number of steps (rows).
    pub fn n_steps(&self) -> usize {
        self.n_steps
    }

    /// Number of controls (columns).
    pub fn n_controls(&self) -> usize {
        self.n_controls
    }

    /// Cost of control `j` at step `k`.
    #[inline]
    pub fn get(&self, k: usize, j: usize) -> f64 {
        self.data[k * self.n_controls + j]
    }

    /// Costs of all controls at step `k`.
    #[inline]
    pub fn row(&self, k: usize) -> &[f64] {
        &self.data[k * self.n_controls..(k + 1) * self.n_controls]
    }

    /// The row-major data.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }
}

/// A general cost `c(k, x, j)` of applying control `j` in state `x` at step `k`.
///
/// Values must be `≥ 0` or `+∞`; NaN or a negative value makes the solve fail with
/// [`DpError::InvalidGrid`]. The solver calls `cost` from several threads and more
/// than once for the same arguments, so it must be a pure function. It is only
/// called for states `x` on the grid whose cost-to-come is finite.
pub trait StateCost: Sync {
    /// Number of steps of the problem.
    fn n_steps(&self) -> usize;
    /// Cost of control `j` in state `x` at step `k`.
    fn cost(&self, k: usize, x: usize, j: usize) -> f64;
}

/// The matrix seen as a state-dependent cost that ignores `x`.
impl StateCost for CostMatrix {
    fn n_steps(&self) -> usize {
        self.n_steps
    }

    #[inline]
    fn cost(&self, k: usize, _x: usize, j: usize) -> f64 {
        self.get(k, j)
    }
}

/// A [`StateCost`] from a closure `f(k, x, j)`.
pub struct StateCostFn<F> {
    n_steps: usize,
    f: F,
}

impl<F: Fn(usize, usize, usize) -> f64 + Sync> StateCostFn<F> {
    /// Wraps `f` for a problem of `n_steps` steps.
    pub fn new(n_steps: usize, f: F) -> Self {
        StateCostFn { n_steps, f }
    }
}

impl<F: Fn(usize, usize, usize) -> f64 + Sync> StateCost for StateCostFn<F> {
    fn n_steps(&self) -> usize {
        self.n_steps
    }

    #[inline]
    fn cost(&self, k: usize, x: usize, j: usize) -> f64 {
        (self.f)(k, x, j)
    }
}

impl<F> std::fmt::Debug for StateCostFn<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StateCostFn")
            .field("n_steps", &self.n_steps)
            .finish_non_exhaustive()
    }
}
