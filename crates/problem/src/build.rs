//! Building the cost matrix C(k, j) and the DP grid from a vehicle, a cycle and a model.

use components::{EngineLimit, Ratios};
use cycles::Cycle;
use drivetrain::{Infeasible, OperatingPoint, Powertrain, SpeedPolicy, StepError, Toggles};
use rayon::prelude::*;

/// How the gear is chosen at each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum GearMode {
    /// The cycle's prescribed gear (or the default schedule), one lower where the engine
    /// cannot deliver in it (the thesis's setting).
    Cycle,
    /// For each step and control, the lowest-fuel feasible gear (no shift cost).
    Optimal,
}

/// What to build.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spec {
    /// Model toggles.
    pub toggles: Toggles,
    /// Energy grid step in J (= control step in W over 1 s).
    pub grid_j: f64,
    /// Gear choice.
    pub gear: GearMode,
}

impl Default for Spec {
    fn default() -> Self {
        Self {
            toggles: Toggles::default(),
            grid_j: 100.0,
            gear: GearMode::Cycle,
        }
    }
}

/// Why a problem cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// The vehicle has no battery to optimise.
    #[error("{0} has no motor and battery: there is nothing to optimise (use `simulate`)")]
    NotHybrid(String),
    /// A setting that makes no sense.
    #[error("{field}: {rule}, got {value}")]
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
    /// A step no control can drive.
    #[error("{cycle}: {source}")]
    Infeasible {
        /// Cycle name.
        cycle: String,
        /// The step and the limit.
        source: StepError,
    },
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
}

fn candidates(car: &Powertrain, cycle: &Cycle, k: usize, mode: GearMode) -> Vec<Option<(u8, f64)>> {
    if car.policy != SpeedPolicy::Gear {
        return vec![None];
    }
    let step = cycle.step(k);
    let prescribed = car.engaged(cycle, k);
    match (mode, &car.ratios, prescribed) {
        (GearMode::Optimal, Ratios::Discrete(r), Some(_)) if !step.is_standstill() => (1..=r.len())
            .filter_map(|g| u8::try_from(g).ok())
            .map(|g| car.gear_ratio(g).map(|x| (g, x)))
            .collect(),
        (_, _, Some((g, _))) => (1..=g)
            .rev()
            .map(|h| car.gear_ratio(h).map(|x| (h, x)))
            .collect(),
        _ => vec![prescribed],
    }
}

/// The demands of one step, one per candidate gear, computed once for all controls.
pub(crate) type StepDemands = Vec<Result<drivetrain::Demand, StepError>>;

pub(crate) fn step_demands(car: &Powertrain, cycle: &Cycle, k: usize, spec: &Spec) -> StepDemands {
    if car.policy != SpeedPolicy::Gear {
        return Vec::new();
    }
    let step = cycle.step(k);
    candidates(car, cycle, k, spec.gear)
        .into_iter()
        .map(|e| car.demand(&step, e, &spec.toggles))
        .collect()
}

/// How one control is evaluated: whether any downshift is allowed and the battery's SOC
/// (`None`: its initial SOC, as the thesis's DP).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pass {
    /// Lower gears for any infeasibility, not only past full load.
    pub downshift_any: bool,
    /// Battery SOC.
    pub soc: Option<f64>,
}

/// The cheapest feasible point for one step and control over engine states and gears, or the
/// reason the most natural one (prescribed gear, engine on) fails. With prescribed gears a
/// lower gear is tried where the engine is past full load, or, with `downshift_any`, where the
/// prescribed gear cannot take this control at all (used only for steps that no control can
/// drive in the prescribed gear, as a driver shifts down when the car cannot follow).
pub(crate) fn best_point(
    car: &Powertrain,
    cycle: &Cycle,
    k: usize,
    demands: &StepDemands,
    p_s: f64,
    spec: &Spec,
    pass: Pass,
) -> Result<OperatingPoint, Result<Infeasible, StepError>> {
    let Pass { downshift_any, soc } = pass;
    let t = &spec.toggles;
    let waste_max = spec.grid_j * (1.0 + 1e-9);
    let standstill = cycle.step(k).is_standstill();
    let off_allowed = if standstill {
        t.idle_stop
    } else {
        t.engine_off_unloaded
    };
    let mut best: Option<OperatingPoint> = None;
    let mut first_err: Option<Result<Infeasible, StepError>> = None;
    let mut consider = |res: Result<OperatingPoint, Result<Infeasible, StepError>>,
                        best: &mut Option<OperatingPoint>|
     -> bool {
        match res {
            Ok(p) => {
                // Rounding to the grid may leave a surplus while driving or standing: at
                // most one grid step may be thrown away, never more.
                let waste = p.unused_electrical_w
                    + if p.wheel_w >= 0.0 {
                        p.friction_brake_w
                    } else {
                        0.0
                    };
                if waste > waste_max {
                    return false;
                }
                if best.is_none_or(|b| p.fuel_g_s < b.fuel_g_s) {
                    *best = Some(p);
                }
                true
            }
            Err(e) => {
                if first_err.is_none() {
                    first_err = Some(e);
                }
                false
            }
        }
    };
    if car.policy != SpeedPolicy::Gear {
        for engine_on in [true, false] {
            if !engine_on && !off_allowed {
                continue;
            }
            let res = car.point(cycle, k, p_s, engine_on, t).map_err(|e| match e {
                drivetrain::PointError::Step(s) => Err(s),
                drivetrain::PointError::Point(p) => Ok(p),
                _ => Err(StepError::NoGear { k }),
            });
            consider(res, &mut best);
        }
        return best.ok_or(first_err.unwrap_or(Err(StepError::NoGear { k })));
    }
    let n = demands.len();
    for (gi, d) in demands.iter().enumerate() {
        let mut gear_ok = false;
        let mut wot = false;
        for engine_on in [true, false] {
            if !engine_on && !off_allowed {
                continue;
            }
            let res = match d {
                Ok(d) => match soc {
                    Some(soc) => car.evaluate_at_soc(d, p_s, engine_on, t, soc).map_err(Ok),
                    None => car.evaluate(d, p_s, engine_on, t).map_err(Ok),
                },
                Err(e) => Err(Err(e.clone())),
            };
            wot |= matches!(
                res,
                Err(Ok(Infeasible::Engine {
                    limit: EngineLimit::AboveWot { .. },
                    ..
                }))
            );
            gear_ok |= consider(res, &mut best);
        }
        // With the prescribed gear, lower gears are only a fallback when the engine cannot
        // deliver in it; with optimal gears every gear competes.
        if spec.gear == GearMode::Cycle && (gear_ok || !(wot || downshift_any)) && gi + 1 < n {
            break;
        }
    }
    best.ok_or(first_err.unwrap_or(Err(StepError::NoGear { k })))
}

/// One row of the cost matrix with its choices, or why the step cannot be driven.
type RowResult = Result<(Vec<f64>, Vec<Choice>), StepError>;

/// The costs of every control at step `k` (the battery at `soc`, or at its initial SOC): the
/// prescribed gear first, lower gears for every control if none can drive the step in it.
pub(crate) fn cost_row(
    car: &Powertrain,
    cycle: &Cycle,
    k: usize,
    u_steps: &[i64],
    controls_w: &[f64],
    spec: &Spec,
    soc: Option<f64>,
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
    let mut reason: Option<Result<Infeasible, StepError>> = None;
    let zero = u_steps.iter().position(|u| *u == 0).unwrap_or(0);
    let demands = step_demands(car, cycle, k, spec);
    for downshift_any in [false, true] {
        for j in 0..n_u {
            match best_point(
                car,
                cycle,
                k,
                &demands,
                controls_w[j],
                spec,
                Pass { downshift_any, soc },
            ) {
                Ok(p) => {
                    costs[j] = p.fuel_g_s;
                    choice[j] = Choice {
                        engine_on: p.engine_on,
                        gear: p.gear,
                    };
                }
                Err(e) => {
                    if !downshift_any && (j == zero || reason.is_none()) {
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
        let step = cycle.step(k);
        let d = car.demand(&step, car.engaged(cycle, k), &spec.toggles);
        return Err(match reason {
            Some(Err(s)) => s,
            Some(Ok(reason)) => StepError::NoFeasibleControl {
                k,
                demand_w: d.as_ref().map_or(0.0, |d| d.shaft_demand_w),
                speed_rad_s: d.as_ref().map_or(0.0, |d| d.shaft_speed_rad_s),
                reason,
            },
            None => StepError::NoGear { k },
        });
    }
    Ok((costs, choice))
}

/// Builds grid and costs. Rows are computed in parallel; each depends only on its step, so
/// the matrix is the same whatever the thread count.
pub fn build(car: &Powertrain, cycle: &Cycle, spec: &Spec) -> Result<EmsProblem, ProblemError> {
    let Some(batt) = car.battery.as_ref().filter(|_| car.is_hybrid()) else {
        return Err(ProblemError::NotHybrid(car.name.clone()));
    };
    let t = &spec.toggles;
    if !(spec.grid_j.is_finite() && spec.grid_j >= 1.0 && spec.grid_j <= 100_000.0) {
        return Err(ProblemError::Setting {
            field: "grid_j",
            rule: "must be in [1, 100000] J",
            value: spec.grid_j,
        });
    }
    if let Some(eta) = t.constant_eta_s {
        if !(0.0..=1.0).contains(&eta) {
            return Err(ProblemError::Setting {
                field: "eta_s",
                rule: "must be in [0, 1]",
                value: eta,
            });
        }
    }
    let cycle = car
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
    let x0 = ((batt.soc_initial - batt.soc_min) * e_cap / spec.grid_j).round() as usize;
    // Control range from the battery's terminal limits (thesis Appendix H.1).
    let (p_lo, p_hi) = if t.battery_efficiency && t.constant_eta_s.is_none() {
        batt.internal_range_w(batt.soc_initial)
            .map_err(|e| ProblemError::Cycle(e.to_string()))?
    } else {
        (-batt.max_discharge_power_w, batt.max_charge_power_w)
    };
    let u_lo = (p_lo / spec.grid_j).floor() as i64;
    let u_hi = (p_hi / spec.grid_j).ceil() as i64;
    let u_steps: Vec<i64> = (u_lo..=u_hi).collect();
    let controls_w: Vec<f64> = u_steps.iter().map(|u| *u as f64 * spec.grid_j).collect();
    let n_u = u_steps.len();
    let n_t = cycle.n_steps();
    let rows: Vec<RowResult> = (0..n_t)
        .into_par_iter()
        .map(|k| cost_row(car, &cycle, k, &u_steps, &controls_w, spec, None))
        .collect();
    let mut data = Vec::with_capacity(n_t * n_u);
    let mut choices = Vec::with_capacity(n_t * n_u);
    for row in rows {
        let (c, ch) = row.map_err(|source| ProblemError::Infeasible {
            cycle: cycle.name.clone(),
            source,
        })?;
        data.extend(c);
        choices.extend(ch);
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
    })
}
