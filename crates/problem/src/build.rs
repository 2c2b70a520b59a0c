//! Building the cost matrix C(k, j) and the DP grid from a vehicle, a cycle and a model.

use cycles::Cycle;
use drivetrain::{no_control, Layout, Powertrain, Query, StepError, StepModel, Toggles};
use rayon::prelude::*;
use std::collections::HashMap;

use crate::size::{GridSize, MAX_GRID_BYTES};

pub use drivetrain::GearMode;

/// What to build.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spec {
    /// Model toggles.
    pub toggles: Toggles,
    /// Energy grid step in J (= control step in W over 1 s).
    pub grid_j: f64,
    /// Gear choice.
    pub gear: GearMode,
    /// Where the car cannot follow the trace (no control drives a step in any gear), drive
    /// the step at the most the engine and the machine give in the gear that gives the most,
    /// and report the shortfall, instead of failing.
    pub best_effort: bool,
}

impl Default for Spec {
    fn default() -> Self {
        Self {
            toggles: Toggles::default(),
            grid_j: 100.0,
            gear: GearMode::Cycle,
            best_effort: false,
        }
    }
}

/// Why a problem cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProblemError {
    /// The vehicle has no battery to optimise.
    #[error("{0} has no motor and battery: there is nothing to optimise (use `simulate`)")]
    NotHybrid(String),
    /// A setting that makes no sense.
    #[error("{field}: {rule}, got {}", interp::Shown(*.value))]
    Setting {
        /// Which setting.
        field: &'static str,
        /// The rule.
        rule: &'static str,
        /// The value.
        value: f64,
    },
    /// The cycle does not fit the vehicle.
    #[error("{0}")]
    Cycle(String),
    /// The grid would need more memory than [`MAX_GRID_BYTES`].
    #[error("this grid needs {:.1} GB ({}; at most {:.0} GB is allowed): {}",
             .size.bytes / 1e9, .size.shape(), MAX_GRID_BYTES / 1e9, .size.remedy())]
    TooBig {
        /// The grid asked for.
        size: GridSize,
    },
    /// A step no control can drive.
    #[error("{cycle}: {source}")]
    Infeasible {
        /// Cycle name.
        cycle: String,
        /// The step and the limit.
        source: StepError,
    },
}

/// The control range in grid steps, from the battery's terminal limits (thesis Appendix H.1).
pub(crate) fn control_range(
    layout: &dyn Layout,
    batt: &components::BatteryModel,
    spec: &Spec,
) -> Result<(i64, i64), ProblemError> {
    let (p_lo, p_hi) = layout
        .internal_range_w(batt.soc_initial)
        .map_err(|e| ProblemError::Cycle(e.to_string()))?;
    Ok((
        (p_lo / spec.grid_j).floor() as i64,
        (p_hi / spec.grid_j).ceil() as i64,
    ))
}

/// What was chosen for one (step, control) cell: the engine state and gear behind its cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Choice {
    /// Engine running.
    pub engine_on: bool,
    /// Gear (0: none / CVT).
    pub gear: u8,
}

/// The DP problem for one vehicle, cycle and model.
#[derive(Debug, Clone)]
pub struct EmsProblem {
    /// The grid for the solver.
    pub grid: dp::Grid,
    /// Fuel in g per (step, control), +∞ infeasible.
    pub cost: dp::CostMatrix,
    /// Control index → internal battery power in W.
    pub controls_w: Vec<f64>,
    /// Engine state and gear behind each finite cost (row-major like `cost`).
    pub choice: Vec<Choice>,
    /// Energy step.
    pub grid_j: f64,
    /// Energy at state 0 (the SOC window's lower end).
    pub energy_min_j: f64,
    /// Battery energy capacity.
    pub energy_capacity_j: f64,
    /// The prepared cycle (gears filled in).
    pub cycle: Cycle,
    /// Steps the car could not follow (best-effort problems only): the step and the power
    /// demanded of the sources but not delivered.
    pub unmet: Vec<(usize, f64)>,
}

/// The query for one cost: the battery at `soc`, at most one grid step thrown away.
pub(crate) fn query(spec: &Spec, soc: f64, relaxed: bool) -> Query {
    Query {
        relaxed,
        max_waste_w: spec.grid_j * (1.0 + 1e-9),
        ..Query::at_soc(soc)
    }
}

/// One row of the cost matrix with its choices and the power left unmet (best effort), or
/// why the step cannot be driven.
type RowResult = Result<(Vec<f64>, Vec<Choice>, f64), StepError>;

/// Shares of the most the sources give that a best-effort step tries, largest first (the
/// most itself is rarely reachable on a control grid).
const EFFORT_SHARES: [f64; 11] = [
    1.0 - 1e-6,
    0.995,
    0.99,
    0.98,
    0.97,
    0.95,
    0.9,
    0.8,
    0.7,
    0.6,
    0.5,
];

/// For a step that no control can drive: `with` gets the step cut to the most that engine
/// and machine give, in the gear (the step's own or a lower one) where that is the most,
/// then to less of it, then the same in the gear that gives the next most, until `with`
/// finds it drivable (`Some`); returns that and the power left unmet, or `None` where
/// nothing can be driven. Deterministic, so the optimum's
/// reconstruction finds the same step.
pub(crate) fn best_effort<T>(
    step: &dyn StepModel,
    mut with: impl FnMut(&dyn StepModel) -> Option<T>,
) -> Option<(T, f64)> {
    let demanded = step.view().ok()?.drive_w;
    let lower = step.downshifts();
    let mut options: Vec<(&dyn StepModel, f64)> = std::iter::once(step)
        .chain(lower.iter().map(|b| b.as_ref()))
        .filter_map(|s| {
            let v = s.view().ok()?;
            // A layout's sum of its sources' maxima may overstate what reaches the wheels
            // (a power split's engine power passes through its machines): never cut above
            // the demand, where nothing would change.
            Some((s, (v.engine_max_w + v.machine_max_w).min(demanded)))
        })
        .collect();
    // The gear that gives the most first; stable, so ties keep the higher gear.
    options.sort_by(|a, b| b.1.total_cmp(&a.1));
    options.iter().find_map(|(s, most)| {
        EFFORT_SHARES.iter().find_map(|share| {
            let drive_w = share * most;
            let capped = s.capped(drive_w)?;
            with(capped.as_ref()).map(|t| (t, (demanded - drive_w).max(0.0)))
        })
    })
}

/// The costs of every control at one step (the battery at `soc`): as the model chooses
/// first; where that leaves every control infeasible, with the alternatives a driver takes
/// when the car cannot follow otherwise (lower gears for any limit).
pub(crate) fn cost_row(
    step: &dyn StepModel,
    controls_w: &[f64],
    u_steps: &[i64],
    spec: &Spec,
    soc: f64,
) -> RowResult {
    let n_u = controls_w.len();
    let mut costs = vec![f64::INFINITY; n_u];
    let mut choice = vec![
        Choice {
            engine_on: true,
            gear: 0
        };
        n_u
    ];
    let mut reason = None;
    let zero = u_steps.iter().position(|u| *u == 0).unwrap_or(0);
    for relaxed in [false, true] {
        let q = query(spec, soc, relaxed);
        for j in 0..n_u {
            match step.best(controls_w[j], &q) {
                Ok(p) => {
                    costs[j] = p.fuel_g_s;
                    choice[j] = Choice {
                        engine_on: p.engine_on,
                        gear: p.gear,
                    };
                }
                Err(e) => {
                    if !relaxed && (j == zero || reason.is_none()) {
                        reason = Some(e);
                    }
                }
            }
        }
        if costs.iter().any(|c| c.is_finite()) || spec.gear != GearMode::Cycle {
            break;
        }
    }
    if costs.iter().all(|c| c.is_infinite()) {
        let reason = reason.unwrap_or(drivetrain::Infeasible::NoGear { k: step.k() });
        if spec.best_effort {
            let q = query(spec, soc, false);
            let fill = |capped: &dyn StepModel| {
                let row: Vec<Option<(f64, Choice)>> = controls_w
                    .iter()
                    .map(|u| {
                        let p = capped.best(*u, &q).ok()?;
                        let c = Choice {
                            engine_on: p.engine_on,
                            gear: p.gear,
                        };
                        Some((p.fuel_g_s, c))
                    })
                    .collect();
                row.iter().any(Option::is_some).then_some(row)
            };
            if let Some((row, unmet_w)) = best_effort(step, fill) {
                for (j, cell) in row.into_iter().enumerate() {
                    if let Some((c, ch)) = cell {
                        costs[j] = c;
                        choice[j] = ch;
                    }
                }
                return Ok((costs, choice, unmet_w));
            }
        }
        return Err(no_control(step, reason));
    }
    Ok((costs, choice, 0.0))
}

/// The cost rows of every step of a prepared cycle, the battery at `soc`, in parallel; each
/// depends only on its step, so the matrix is the same whatever the thread count. A cycle
/// repeats its phases, stands and cruises (NEDC has 185 distinct steps in 1180), and a step
/// model depends on the step's values and gear, not on its index: each distinct step is
/// evaluated once and its row copied. An error names its step, so a step whose row failed
/// is evaluated again itself.
pub(crate) fn cost_rows(
    layout: &dyn Layout,
    cycle: &Cycle,
    controls_w: &[f64],
    u_steps: &[i64],
    spec: &Spec,
    soc: f64,
) -> Vec<RowResult> {
    let row = |k: usize| {
        cost_row(
            layout.step(cycle, k).as_ref(),
            controls_w,
            u_steps,
            spec,
            soc,
        )
    };
    let (first, of_step) = distinct_steps(cycle);
    let rows: Vec<RowResult> = first.par_iter().map(|&k| row(k)).collect();
    of_step
        .iter()
        .enumerate()
        .map(|(k, &i)| match &rows[i] {
            Ok(r) => Ok(r.clone()),
            Err(_) => row(k),
        })
        .collect()
}

/// The first step of each distinct step in order, and for every step the index of its
/// distinct one. Steps are the same when every value a step model reads is, bit for bit:
/// the step without its index, and the gear it prescribes for traction.
fn distinct_steps(cycle: &Cycle) -> (Vec<usize>, Vec<usize>) {
    type Key = ([u64; 6], Option<u8>, Option<u8>);
    let mut seen: HashMap<Key, usize> = HashMap::new();
    let mut first = Vec::new();
    let of_step = (0..cycle.n_steps())
        .map(|k| {
            // Every field named, so a new one cannot be left out of the key.
            let cycles::Step {
                k: _,
                speed_m_s,
                accel_m_s2,
                v_start_m_s,
                v_end_m_s,
                grade,
                gear,
                distance_m,
            } = cycle.step(k);
            let values = [
                speed_m_s,
                accel_m_s2,
                v_start_m_s,
                v_end_m_s,
                grade,
                distance_m,
            ];
            let key = (values.map(f64::to_bits), gear, cycle.traction_gear(k));
            *seen.entry(key).or_insert_with(|| {
                first.push(k);
                first.len() - 1
            })
        })
        .collect();
    (first, of_step)
}

/// Builds grid and costs. Rows are computed in parallel; each depends only on its step, so
/// the matrix is the same whatever the thread count.
pub fn build(car: &Powertrain, cycle: &Cycle, spec: &Spec) -> Result<EmsProblem, ProblemError> {
    let Some(batt) = car.battery().filter(|_| car.is_hybrid()) else {
        return Err(ProblemError::NotHybrid(car.name().to_string()));
    };
    check_grid_j(spec)?;
    if let Some(eta) = spec.toggles.constant_eta_s {
        if !(0.0..=1.0).contains(&eta) {
            return Err(ProblemError::Setting {
                field: "eta_s",
                rule: "must be in [0, 1]",
                value: eta,
            });
        }
    }
    let soc = batt.soc_initial;
    build_on(
        car,
        car.layout(&spec.toggles, spec.gear).as_ref(),
        cycle,
        spec,
        soc,
    )
}

fn check_grid_j(spec: &Spec) -> Result<(), ProblemError> {
    if spec.grid_j.is_finite() && spec.grid_j >= 1.0 && spec.grid_j <= 100_000.0 {
        Ok(())
    } else {
        Err(ProblemError::Setting {
            field: "grid_j",
            rule: "must be in [1, 100000] J",
            value: spec.grid_j,
        })
    }
}

/// [`build`] on a layout already assembled (`car.layout(&spec.toggles, spec.gear)`: the
/// toggles are not read again), the costs evaluated and the grid started (and ended) with
/// the battery at `soc`, snapped to the grid: the problem a controller that plans on a
/// preview of the route solves windows of.
pub fn build_on(
    car: &Powertrain,
    layout: &dyn Layout,
    cycle: &Cycle,
    spec: &Spec,
    soc: f64,
) -> Result<EmsProblem, ProblemError> {
    let Some(batt) = car.battery().filter(|_| car.is_hybrid()) else {
        return Err(ProblemError::NotHybrid(car.name().to_string()));
    };
    check_grid_j(spec)?;
    if !(soc.is_finite() && soc >= batt.soc_min && soc <= batt.soc_max) {
        return Err(ProblemError::Setting {
            field: "soc",
            rule: "must lie in the battery's SOC window",
            value: soc,
        });
    }
    crate::size::refuse_too_big(crate::size::grid_size_on(car, layout, cycle, spec)?)?;
    let cycle = layout
        .prepare_cycle(cycle)
        .map_err(|e| ProblemError::Cycle(e.to_string()))?;
    let e_cap = batt.energy_capacity_j;
    let e_min = batt.soc_min * e_cap;
    let n_cells = ((batt.soc_max - batt.soc_min) * e_cap / spec.grid_j).round();
    if n_cells > 5.0e6 {
        return Err(ProblemError::Setting {
            field: "grid_j",
            rule: "gives more than 5 million states",
            value: spec.grid_j,
        });
    }
    let n_states = n_cells as usize + 1;
    let x0 = ((soc - batt.soc_min) * e_cap / spec.grid_j).round() as usize;
    let (u_lo, u_hi) = control_range(layout, batt, spec)?;
    let u_steps: Vec<i64> = (u_lo..=u_hi).collect();
    let controls_w: Vec<f64> = u_steps.iter().map(|u| *u as f64 * spec.grid_j).collect();
    let n_u = u_steps.len();
    let n_t = cycle.n_steps();
    let rows = cost_rows(layout, &cycle, &controls_w, &u_steps, spec, soc);
    let mut data = Vec::with_capacity(n_t * n_u);
    let mut choices = Vec::with_capacity(n_t * n_u);
    let mut unmet = Vec::new();
    for (k, row) in rows.into_iter().enumerate() {
        let (c, ch, short_w) = row.map_err(|source| ProblemError::Infeasible {
            cycle: cycle.name.clone(),
            source,
        })?;
        data.extend(c);
        choices.extend(ch);
        if short_w > 0.0 {
            unmet.push((k, short_w));
        }
    }
    let cost =
        dp::CostMatrix::new(n_t, n_u, data).map_err(|e| ProblemError::Cycle(e.to_string()))?;
    Ok(EmsProblem {
        grid: dp::Grid::new(n_states, x0, dp::End::Exact(x0), u_steps),
        cost,
        controls_w,
        choice: choices,
        grid_j: spec.grid_j,
        energy_min_j: e_min,
        energy_capacity_j: e_cap,
        cycle,
        unmet,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_distinct_step_stands_for_steps_equal_to_it() {
        let nedc = cycles::by_name("nedc").expect("built in");
        let (first, of_step) = distinct_steps(&nedc);
        assert_eq!((first.len(), of_step.len()), (185, nedc.n_steps()));
        for (k, &i) in of_step.iter().enumerate() {
            let j = first[i];
            assert!(j <= k);
            let (a, b) = (nedc.step(k), nedc.step(j));
            assert_eq!(cycles::Step { k: 0, ..a }, cycles::Step { k: 0, ..b });
            assert_eq!(nedc.traction_gear(k), nedc.traction_gear(j));
        }
    }
}
