//! The one error type of the solver: an ill-posed problem, or a well-posed one with no solution.

/// Why [`solve`](crate::solve) and friends returned no [`Solution`](crate::Solution).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DpError {
    /// The problem is well formed but no finite-cost path joins the start to the end.
    ///
    /// `from_step` is the first step `k` (a time index in `0..=n_steps`, the state
    /// *after* `k` moves) at which no state is both
    ///
    /// 1. reachable from `x0` in `k` moves, every move of finite cost and every visited
    ///    state within the grid and the bounds of its step, and
    /// 2. inside the *target window* `H_k`: the states within the bounds of step `k`
    ///    from which the end window is still geometrically reachable, that is when
    ///    every remaining move may shift the state by any whole number of cells in
    ///    `min(u_steps)..=max(u_steps)` regardless of cost, with the bounds of every later
    ///    step applied to the interval so obtained. Formally `H_N = end ∩ bounds_N` and
    ///    `H_k = [lo(H_{k+1}) − max u, hi(H_{k+1}) − min u] ∩ bounds_k ∩ [0, n_states)`.
    ///
    /// Costs enter only through condition 1: had both conditions used the costs, a
    /// problem without solution would always fail at step 0 and the number would say
    /// nothing. So `from_step == n_steps` means that paths survive to the last step but
    /// none lands in the end window; a step whose controls are all infinitely costly
    /// for every reachable state shows up as `from_step == that step + 1`; a start
    /// outside `bounds[0]` or outside `H_0` gives 0.
    #[error("no feasible path: from step {from_step} of {n_steps} on, no state is reachable at finite cost and still able to reach the end window")]
    Infeasible {
        /// First time index without a surviving state (see above).
        from_step: usize,
        /// Number of steps of the problem, for context.
        n_steps: usize,
    },
    /// The grid, the bounds or the costs are malformed (bad `x0` or end, unsorted or
    /// empty `u_steps`, a move as long as the grid, bounds of the wrong length or
    /// outside the grid, a size mismatch between grid and costs, a NaN or negative cost).
    #[error("invalid problem: {reason}")]
    InvalidGrid {
        /// Human-readable explanation.
        reason: String,
    },
    /// A [`StateCost`](crate::StateCost) returned different values for the same
    /// `(k, x, j)` on different calls, so the optimal path could not be traced back.
    #[error(
        "the state-dependent cost is not deterministic (found while backtracking step {step})"
    )]
    InconsistentCost {
        /// The step at which backtracking found no predecessor.
        step: usize,
    },
}

pub(crate) fn invalid(reason: impl Into<String>) -> DpError {
    DpError::InvalidGrid {
        reason: reason.into(),
    }
}
