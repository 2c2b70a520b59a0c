//! How much memory and time a DP run will take, known before anything is allocated, for
//! each kind of run: the one-state problem (the thesis's), the engine and gear as states
//! with their counters, and the SOC-dependent battery. Each estimate bounds the peak from
//! above (the test `crates/problem/tests/sizing.rs` measures it against the real peak), and
//! a run past [`MAX_GRID_BYTES`] is refused before it starts.

use crate::build::{control_range, Choice, ProblemError, Spec};
use crate::modes::{ModeSet, ModeSpec};
use cycles::Cycle;
use drivetrain::{Layout, Powertrain};

/// The size of the DP a spec gives, and what it will cost, known before anything is
/// allocated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSize {
    /// States.
    pub n_x: usize,
    /// Controls.
    pub n_u: usize,
    /// Steps.
    pub n_t: usize,
    /// Modes carried beside the battery energy (engine sub-modes × gears); 1 without.
    pub n_modes: usize,
    /// SOCs the costs are tabulated at (the SOC-dependent battery); 0 for the battery at its
    /// initial SOC throughout, as the thesis has it.
    pub soc_nodes: usize,
    /// Peak memory, estimated from above (bytes): the cost tables as they are built, the
    /// solver's checkpoints (at most 128 MB) and the layers it recomputes to backtrack, at
    /// the grid's full width. Measured peaks (`/usr/bin/time`) of the one-state problem lie
    /// below: 72 MB at 100 J (estimate 0.18 GB), 1.23 GB at 1 J (estimate 2.2 GB).
    pub bytes: f64,
    /// Rough time (s) of costs and solve on a 2-core machine.
    pub seconds: f64,
}

impl GridSize {
    /// The grid in words: `15501 states x 213 controls x 1180 steps`, with the modes or SOC
    /// nodes where there are any.
    pub fn shape(&self) -> String {
        let modes = match self.n_modes {
            1 => String::new(),
            m => format!(" x {m} modes"),
        };
        let nodes = match self.soc_nodes {
            0 => String::new(),
            n => format!(", costs at {n} SOCs"),
        };
        format!(
            "{} states{modes} x {} controls x {} steps{nodes}",
            self.n_x, self.n_u, self.n_t
        )
    }
}

impl GridSize {
    /// What makes the run smaller, for the refusal of one too big.
    pub fn remedy(&self) -> &'static str {
        match (self.n_modes, self.soc_nodes) {
            (1, 0) => "choose a coarser grid_j",
            (1, _) => "choose a coarser grid_j or fewer SOC nodes",
            _ => "choose a coarser grid_j or fewer modes (shorter minimum on and off times, no gear state)",
        }
    }
}

/// Most memory (bytes) a run may need before it is refused.
pub const MAX_GRID_BYTES: f64 = 8e9;

/// What the program holds besides the DP: its code, the vehicle, the cycle, the points.
const BASE_BYTES: f64 = 50e6;
/// The solvers' checkpoint budget (`dp`'s `CHECKPOINT_BUDGET`, 128 MiB).
const CHECKPOINT_BYTES: f64 = 134_217_728.0;
/// Rates measured with `cargo xtask bench`: cost points per second, and the one-state
/// solver's state-control-steps per second (the SOC-dependent one runs about 10 times
/// slower per state-control-step).
const COSTS_PER_S: f64 = 1.2e7;
const SOLVE_PER_S: f64 = 5e10;

/// The one-state grid's dimensions on `cycle`: states, controls, steps.
fn dims(car: &Powertrain, cycle: &Cycle, spec: &Spec) -> Result<(f64, f64, f64), ProblemError> {
    dims_on(
        car,
        car.layout(&spec.toggles, spec.gear).as_ref(),
        cycle,
        spec,
    )
}

/// [`dims`] on a layout already assembled.
fn dims_on(
    car: &Powertrain,
    layout: &dyn Layout,
    cycle: &Cycle,
    spec: &Spec,
) -> Result<(f64, f64, f64), ProblemError> {
    let Some(batt) = car.battery().filter(|_| car.is_hybrid()) else {
        return Err(ProblemError::NotHybrid(car.name().to_string()));
    };
    let (u_lo, u_hi) = control_range(layout, batt, spec)?;
    let e_cap = batt.energy_capacity_j;
    let n_cells = ((batt.soc_max - batt.soc_min) * e_cap / spec.grid_j).round();
    Ok((
        n_cells + 1.0,
        (u_hi - u_lo + 1) as f64,
        cycle.n_steps() as f64,
    ))
}

/// The one-state cost matrix and its choices, twice while they are built (rows, then the
/// matrix).
fn matrix_bytes(n_u: f64, n_t: f64) -> f64 {
    let cell = (std::mem::size_of::<f64>() + std::mem::size_of::<Choice>()) as f64;
    2.0 * n_t * n_u * cell
}

/// The one-state solver (and the SOC-dependent one, which shares its loop): a checkpoint
/// every `stride` steps within 128 MB, one segment of `stride` layers recomputed to
/// backtrack, at worst the grid's width.
fn solver_bytes(n_x: f64, n_t: f64) -> f64 {
    let layer = n_x * 8.0;
    let stride = (n_t * layer / 128e6).ceil().max(1.0);
    (n_t * layer).min(128e6) + (stride + 8.0) * layer
}

fn count(x: f64) -> usize {
    x.min(usize::MAX as f64) as usize
}

/// The grid `spec` gives on `cycle` (states, controls, steps) and its estimated peak memory
/// and time; the same arithmetic [`build`](crate::build) uses, so it can refuse before
/// allocating.
pub fn grid_size(car: &Powertrain, cycle: &Cycle, spec: &Spec) -> Result<GridSize, ProblemError> {
    grid_size_on(
        car,
        car.layout(&spec.toggles, spec.gear).as_ref(),
        cycle,
        spec,
    )
}

/// [`grid_size`] on a layout already assembled (what [`build_on`](crate::build_on) sizes).
pub(crate) fn grid_size_on(
    car: &Powertrain,
    layout: &dyn Layout,
    cycle: &Cycle,
    spec: &Spec,
) -> Result<GridSize, ProblemError> {
    let (n_x, n_u, n_t) = dims_on(car, layout, cycle, spec)?;
    Ok(GridSize {
        n_x: count(n_x),
        n_u: count(n_u),
        n_t: count(n_t),
        n_modes: 1,
        soc_nodes: 0,
        bytes: matrix_bytes(n_u, n_t) + solver_bytes(n_x, n_t) + BASE_BYTES,
        seconds: n_t * n_u / COSTS_PER_S + n_x * n_u * n_t / SOLVE_PER_S,
    })
}

/// The run with engine and gear states ([`optimize_modes`](crate::optimize_modes)) of
/// `modes` (the engine sub-modes, counters included, times the gears held): the one-state
/// matrix it is built from, the costs of every class, and the multi-mode solver, whose
/// every mode keeps a layer and an entry vector, checkpoints within 128 MiB over all
/// modes, and one segment of layers of all modes recomputed to backtrack.
pub(crate) fn modes_size(
    car: &Powertrain,
    cycle: &Cycle,
    spec: &Spec,
    modes: &ModeSet,
) -> Result<GridSize, ProblemError> {
    let (n_x, n_u, n_t) = dims(car, cycle, spec)?;
    let (n_m, n_c) = (modes.graph.n_modes() as f64, modes.n_classes() as f64);
    let mode_costs = 2.0 * n_t * n_c * n_u * 8.0;
    // A layer spans the states plus margins of the control range on both sides.
    let slot = 2.0 * (n_x + 2.0 * n_u + 16.0) * 8.0;
    let stride = (n_x * n_m * (n_t + 1.0) * 8.0 / CHECKPOINT_BYTES)
        .ceil()
        .max(1.0);
    let checkpoints = (n_t / stride).ceil() * n_m * n_x * 8.0;
    let layers = (stride.min(n_t) + 1.0 + 2.0) * n_m * slot;
    Ok(GridSize {
        n_x: count(n_x),
        n_u: count(n_u),
        n_t: count(n_t),
        n_modes: modes.graph.n_modes(),
        soc_nodes: 0,
        bytes: matrix_bytes(n_u, n_t) + mode_costs + checkpoints + layers + BASE_BYTES,
        seconds: n_t * (1.0 + n_c) * n_u / COSTS_PER_S + n_x * n_u * n_t * n_m / SOLVE_PER_S,
    })
}

/// The run with engine and gear states `mspec`: its size, and why it cannot be run where
/// its settings are wrong (the same checks [`optimize_modes`](crate::optimize_modes) makes).
pub fn mode_grid_size(
    car: &Powertrain,
    cycle: &Cycle,
    spec: &Spec,
    mspec: &ModeSpec,
) -> Result<GridSize, ProblemError> {
    Ok(crate::modes_run::plan(car, cycle, spec, mspec)?.1)
}

/// The SOC-dependent battery ([`optimize_soc_dependent`](crate::optimize_soc_dependent))
/// with costs at `n_nodes` SOCs: the one-state matrix it is built from, a cost table per
/// node (one node's rows twice while built), the segmented cost (two tables over the
/// segments between nodes) and the one-state solver.
pub fn soc_dependent_size(
    car: &Powertrain,
    cycle: &Cycle,
    spec: &Spec,
    n_nodes: usize,
) -> Result<GridSize, ProblemError> {
    let (n_x, n_u, n_t) = dims(car, cycle, spec)?;
    let nodes = n_nodes as f64;
    let tables = nodes * n_t * n_u * 8.0 + matrix_bytes(n_u, n_t);
    let segmented = 2.0 * n_t * (nodes - 1.0).max(1.0) * n_u * 8.0 + n_x * 12.0;
    Ok(GridSize {
        n_x: count(n_x),
        n_u: count(n_u),
        n_t: count(n_t),
        n_modes: 1,
        soc_nodes: n_nodes,
        bytes: matrix_bytes(n_u, n_t) + tables + segmented + solver_bytes(n_x, n_t) + BASE_BYTES,
        seconds: (1.0 + nodes) * n_t * n_u / COSTS_PER_S + n_x * n_u * n_t / (SOLVE_PER_S / 10.0),
    })
}

/// `size`, or the refusal of a run past [`MAX_GRID_BYTES`].
pub fn refuse_too_big(size: GridSize) -> Result<GridSize, ProblemError> {
    if size.bytes > MAX_GRID_BYTES {
        return Err(ProblemError::TooBig { size });
    }
    Ok(size)
}
