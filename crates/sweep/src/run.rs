//! Running one design: its vehicle assembled, every cycle × method driven, one row each.

use crate::method::{Plan, Source};
use crate::setup::{assemble, CyclePlan, Sweep};
use drivetrain::{OperatingPoint, Powertrain, Toggles};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::time::Instant;

/// How a row came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Solved or driven.
    Ok,
    /// The design cannot drive the cycle (a step beyond it, no SOC-feasible path).
    Infeasible,
    /// The design's values make no valid vehicle.
    Invalid,
    /// Anything else (a grid too big, a vehicle without a battery for DP).
    Error,
}

impl Status {
    /// As in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Infeasible => "infeasible",
            Status::Invalid => "invalid",
            Status::Error => "error",
        }
    }
}

/// Steps at a component's limit along the run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Limits {
    /// Battery at its terminal power limit (charge or discharge).
    pub battery_power_steps: usize,
    /// Motor at its torque limit (motoring or generating).
    pub motor_torque_steps: usize,
    /// Engine at full load.
    pub engine_wot_steps: usize,
    /// The SOC reached the window's bottom.
    pub soc_min_hit: bool,
    /// The SOC reached the window's top.
    pub soc_max_hit: bool,
}

/// One design × cycle × method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Design number.
    pub design: usize,
    /// The design's axis values.
    pub inputs: BTreeMap<String, f64>,
    /// Body mass the axes added (kg).
    pub added_mass_kg: f64,
    /// Vehicle mass (kg).
    pub mass_kg: Option<f64>,
    /// Battery energy capacity (J).
    pub battery_energy_j: Option<f64>,
    /// Motor rated power (W).
    pub motor_power_w: Option<f64>,
    /// Cycle as given.
    pub cycle: String,
    /// Method label.
    pub method: String,
    /// Outcome.
    pub status: Status,
    /// Why not ok (empty when ok).
    pub reason: String,
    /// Fuel (g); DP: the optimum, SOC back where it started.
    pub fuel_g: Option<f64>,
    /// Fuel per distance.
    pub fuel_l_per_100km: Option<f64>,
    /// Controllers: fuel with the SOC difference priced in (DP: as fuel_g).
    pub fuel_corrected_g: Option<f64>,
    /// Distance (km).
    pub distance_km: Option<f64>,
    /// SOC at the start.
    pub soc_start: Option<f64>,
    /// SOC at the end.
    pub soc_end: Option<f64>,
    /// Lowest SOC.
    pub soc_min: Option<f64>,
    /// Highest SOC.
    pub soc_max: Option<f64>,
    /// Energy the car could not deliver (best effort), J.
    pub unmet_energy_j: Option<f64>,
    /// Steps at a limit.
    pub limits: Limits,
    /// Controllers: steps a fallback changed.
    pub fallback_steps: Option<usize>,
    /// DP: grid states.
    pub grid_states: Option<usize>,
    /// DP: cost-matrix seconds (timing).
    pub cost_seconds: Option<f64>,
    /// DP: solve seconds (timing).
    pub solve_seconds: Option<f64>,
    /// Wall-clock seconds of the row (timing).
    pub seconds: f64,
}

/// The rows of one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignResult {
    /// Design number.
    pub design: usize,
    /// The sweep's fingerprint.
    pub fingerprint: String,
    /// One per cycle × method, cycles outer.
    pub rows: Vec<Row>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Counts the steps at a limit along `points`.
fn limits(car: &Powertrain, points: &[OperatingPoint], soc_min: f64, soc_max: f64) -> Limits {
    let mut l = Limits::default();
    let tol = 0.999;
    for p in points {
        if let Some(b) = car.battery() {
            let w = p.battery_terminal_w;
            if (w < 0.0 && -w >= tol * b.max_discharge_power_w)
                || (w > 0.0 && w >= tol * b.max_charge_power_w)
            {
                l.battery_power_steps += 1;
            }
        }
        if let (Some(m), Some(mp)) = (car.motor(), p.machine("motor")) {
            if let Ok((lo, hi)) = m.torque_range_nm(mp.speed_rad_s) {
                let t = mp.torque_nm;
                if (t > 0.0 && t >= tol * hi) || (t < 0.0 && t <= tol * lo) {
                    l.motor_torque_steps += 1;
                }
            }
        }
        if p.engine_on && p.engine_torque_nm > 0.0 {
            if let Ok(wot) = car.engine().max_torque_nm(p.engine_speed_rad_s) {
                if p.engine_torque_nm >= tol * wot {
                    l.engine_wot_steps += 1;
                }
            }
        }
    }
    if let Some(b) = car.battery() {
        l.soc_min_hit = soc_min <= b.soc_min + 1e-6;
        l.soc_max_hit = soc_max >= b.soc_max - 1e-6;
    }
    l
}

impl Sweep {
    /// Runs design `id` over every cycle and method.
    pub fn run_design(&self, id: usize) -> DesignResult {
        let values = self.design(id);
        let inputs: BTreeMap<String, f64> = self
            .file
            .axes
            .iter()
            .zip(&values)
            .map(|(a, x)| (a.name.clone(), *x))
            .collect();
        let built = self
            .vehicle(&values)
            .and_then(|(v, added)| Ok((assemble(&self.base_label, &v)?, added)));
        let mut rows = Vec::with_capacity(self.cycles.len() * self.methods.len());
        for c in &self.cycles {
            for m in &self.methods {
                let t0 = Instant::now();
                let mut row = Row {
                    design: id,
                    inputs: inputs.clone(),
                    added_mass_kg: 0.0,
                    mass_kg: None,
                    battery_energy_j: None,
                    motor_power_w: None,
                    cycle: c.label.clone(),
                    method: m.label().to_string(),
                    status: Status::Invalid,
                    reason: String::new(),
                    fuel_g: None,
                    fuel_l_per_100km: None,
                    fuel_corrected_g: None,
                    distance_km: None,
                    soc_start: None,
                    soc_end: None,
                    soc_min: None,
                    soc_max: None,
                    unmet_energy_j: None,
                    limits: Limits::default(),
                    fallback_steps: None,
                    grid_states: None,
                    cost_seconds: None,
                    solve_seconds: None,
                    seconds: 0.0,
                };
                match &built {
                    Ok((car, added)) => {
                        row.added_mass_kg = *added;
                        row.mass_kg = Some(car.body().mass_kg);
                        row.battery_energy_j = car.battery().map(|b| b.energy_capacity_j);
                        row.motor_power_w = car.motor().map(|m| m.max_power_w);
                        drive(car, c, m, &mut row);
                    }
                    Err(e) => row.reason = e.clone(),
                }
                row.seconds = t0.elapsed().as_secs_f64();
                rows.push(row);
            }
        }
        DesignResult {
            design: id,
            fingerprint: self.fingerprint.clone(),
            rows,
        }
    }
}

/// Fills `row` with the result of method `m` on cycle `c`.
fn drive(car: &Powertrain, c: &CyclePlan, m: &Plan, row: &mut Row) {
    match m {
        Plan::Dp { model, spec, .. } => drive_dp(car, c, spec, model, row),
        Plan::Controller {
            source,
            toggles,
            opts,
            ..
        } => drive_controller(car, c, source, toggles, opts, row),
    }
}

/// What a finished run gives a row, whichever method made it.
struct Figures<'p> {
    fuel_g: f64,
    fuel_corrected_g: f64,
    fuel_l_per_100km: f64,
    distance_km: f64,
    soc_start: f64,
    soc_end: f64,
    soc_min: f64,
    soc_max: f64,
    unmet_energy_j: f64,
    points: &'p [OperatingPoint],
}

/// A row of a run that finished: its figures and the limits its points sit on.
fn record_ok(car: &Powertrain, f: Figures<'_>, row: &mut Row) {
    row.status = Status::Ok;
    row.fuel_g = finite(f.fuel_g);
    row.fuel_corrected_g = finite(f.fuel_corrected_g);
    row.fuel_l_per_100km = finite(f.fuel_l_per_100km);
    row.distance_km = finite(f.distance_km);
    row.soc_start = finite(f.soc_start);
    row.soc_end = finite(f.soc_end);
    row.soc_min = finite(f.soc_min);
    row.soc_max = finite(f.soc_max);
    row.unmet_energy_j = finite(f.unmet_energy_j);
    row.limits = limits(car, f.points, f.soc_min, f.soc_max);
}

fn drive_dp(car: &Powertrain, c: &CyclePlan, spec: &problem::Spec, model: &str, row: &mut Row) {
    match problem::grid_size(car, &c.cycle, spec) {
        Ok(size) if size.bytes > problem::MAX_GRID_BYTES => {
            row.status = Status::Error;
            row.reason = problem::ProblemError::TooBig { size }.to_string();
            return;
        }
        Ok(_) => {}
        Err(e) => {
            row.status = Status::Error;
            row.reason = e.to_string();
            return;
        }
    }
    match problem::optimize_named(car, &c.cycle, spec, model) {
        Ok(run) => {
            let r = &run.result;
            let f = Figures {
                fuel_g: r.fuel_g,
                fuel_corrected_g: r.fuel_g,
                fuel_l_per_100km: r.fuel_l_per_100km,
                distance_km: r.distance_km,
                soc_start: r.soc_start,
                soc_end: r.soc_end,
                soc_min: r.soc_min_reached,
                soc_max: r.soc_max_reached,
                unmet_energy_j: r.unmet_energy_j,
                points: &run.points,
            };
            record_ok(car, f, row);
            row.grid_states = Some(r.grid.n_x);
            row.cost_seconds = Some(r.cost_seconds);
            row.solve_seconds = Some(r.solve_seconds);
        }
        Err(e) => {
            row.status = match &e {
                problem::OptimizeError::Problem(problem::ProblemError::Infeasible { .. })
                | problem::OptimizeError::Solver { .. } => Status::Infeasible,
                problem::OptimizeError::Problem(_) | problem::OptimizeError::Reconstruct { .. } => {
                    Status::Error
                }
            };
            row.reason = e.to_string();
        }
    }
}

fn drive_controller(
    car: &Powertrain,
    c: &CyclePlan,
    source: &Source,
    toggles: &Toggles,
    opts: &rules::SimOptions,
    row: &mut Row,
) {
    let run = Plan::controller(source)
        .map_err(|e| (Status::Error, e))
        .and_then(|mut ctl| {
            rules::simulate(car, &c.cycle, ctl.as_mut(), toggles, opts).map_err(|e| {
                let status = match e {
                    rules::RulesError::Step { .. } | rules::RulesError::NoFeasiblePoint { .. } => {
                        Status::Infeasible
                    }
                    rules::RulesError::NotHybrid(_)
                    | rules::RulesError::Cycle(_)
                    | rules::RulesError::Parameter { .. }
                    | rules::RulesError::Mismatch { .. }
                    | rules::RulesError::Setting { .. }
                    | rules::RulesError::Optimize(_)
                    | rules::RulesError::Load { .. }
                    | rules::RulesError::Derive(_)
                    | rules::RulesError::Pmp(_) => Status::Error,
                };
                (status, e.to_string())
            })
        });
    match run {
        Ok(r) => {
            let f = Figures {
                fuel_g: r.fuel_g,
                fuel_corrected_g: r.fuel_corrected_g,
                fuel_l_per_100km: r.fuel_l_per_100km,
                distance_km: r.distance_km,
                soc_start: r.soc_start,
                soc_end: r.soc_end,
                soc_min: r.soc_min_reached,
                soc_max: r.soc_max_reached,
                unmet_energy_j: r.unmet_energy_j,
                points: &r.points,
            };
            record_ok(car, f, row);
            row.fallback_steps = Some(r.fallback_steps);
        }
        Err((status, reason)) => {
            row.status = status;
            row.reason = reason;
        }
    }
}
