//! Generic node-to-node dynamic programming on a uniform state grid: the globally optimal
//! control sequence for costs given per step and control (or per step, state and control).
//!
//! The problem (the thesis's, Chapter 4 and Appendix H; Bellman, *Dynamic Programming*,
//! 1957): states `x = 0..n_states`, steps `k = 0..n_steps`, control `j` moves the state by
//! `u_steps[j]` cells with no interpolation, start exactly at `x0`, end in a window,
//! optional per-step state bounds; minimise the sum of the move costs `c(k, j)` (a
//! [`CostMatrix`], the fast path) or `c(k, x, j)` (a [`StateCost`]). `+∞` marks an
//! infeasible move.
//!
//! The solver runs forward on the cost-to-come `J_{k+1}[x + u_j] = min_j (J_k[x] + c(k, j))`
//! like the thesis's routine, restricted at every step to the states that are reachable
//! at finite cost and can still reach the end. For the matrix form, blocks of 16
//! destination states stay in registers while the step's feasible controls stream past
//! (a branch-free shifted add-and-min that vectorises with plain SSE2), the destination
//! range is split into chunks across threads, and (block, control) pairs that provably
//! cannot improve the block are skipped (exactly: see the `block` module notes).
//! Instead of the thesis's node matrix it keeps checkpoints of the cost-to-come and
//! recomputes narrow cones of it to backtrack (see the `solver` module notes). Only
//! minima are computed, and minima of floats do not depend on evaluation order, so
//! results are bit-identical whatever the number of threads.
//!
//! Throughput on the 2-core development machine (default target, no `target-cpu`), synthetic
//! NEDC-shaped costs (`bench_support`): the 100 J grid (15 500 states × 213 controls × 1180
//! steps) in about 0.15 s and 70 MB, the 10 J grid (155 000 × 2130 × 1180) in about 3 s
//! and 145 MB. `examples/solve_synthetic.rs` and `benches/solver.rs` measure it.
//!
//! Knows nothing of cars: the Civic IMA problem builds the grid and the costs elsewhere.
//!
//! # Example
//! Three steps, moves −1, 0, +1, from state 1 back to state 1:
//! ```
//! use dp::{solve, CostMatrix, End, Grid};
//!
//! let grid = Grid::new(3, 1, End::Exact(1), vec![-1, 0, 1]);
//! // rows: steps; columns: controls −1, 0, +1. Charging (+1) is cheap at step 0,
//! // discharging (−1) is free at step 2, holding costs 1 everywhere.
//! let cost = CostMatrix::new(3, 3, vec![
//!     5.0, 1.0, 0.5,
//!     9.0, 1.0, f64::INFINITY,
//!     0.0, 1.0, 9.0,
//! ])?;
//! let sol = solve(&grid, &cost)?;
//! assert_eq!(sol.total_cost, 1.5);
//! assert_eq!(sol.states, vec![1, 2, 2, 1]);
//! assert_eq!(sol.controls, vec![2, 1, 0]);
//! # Ok::<(), dp::DpError>(())
//! ```

mod block;
mod brute;
mod brute_modes;
mod convex;
mod cost;
mod error;
mod grid;
mod kernel;
mod layer;
mod modes;
mod multi;
mod reach;
mod segmented;
mod solver;

pub mod bench_support;

pub use brute::{brute_force, brute_force_state_dependent, BRUTE_FORCE_LIMIT};
pub use brute_modes::brute_force_modes;
pub use cost::{CostMatrix, StateCost, StateCostFn};
pub use error::DpError;
pub use grid::{End, Grid};
pub use kernel::{Kernel, KernelStats, KERNEL_ENV};
pub use modes::{ModeCost, ModeGraph, ModeSolution, Transition};
pub use multi::{solve_modes, solve_modes_with_kernel, solve_modes_with_progress};
pub use reach::{end_costs, EndCosts};
pub use segmented::SegmentedCost;
pub use solver::{
    solve, solve_segmented, solve_state_dependent, solve_state_dependent_with_progress,
    solve_with_kernel, solve_with_progress, Solution,
};
