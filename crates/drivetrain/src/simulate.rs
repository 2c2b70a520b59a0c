//! Forward run of a cycle with no battery use (conventional cars): fuel per phase, distance,
//! traction energy — tables 3.1, 3.2 and G.1.

use crate::layout::{no_control, Query, StepModel};
use crate::model::{GearMode, Toggles};
use crate::point::OperatingPoint;
use crate::powertrain::Powertrain;
use cycles::Cycle;
use serde::Serialize;
use std::collections::BTreeMap;

/// Fuel and distance of one phase (or the whole cycle).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhaseResult {
    /// Fuel burnt.
    pub fuel_g: f64,
    /// Fuel per distance, at the engine's fuel density.
    pub fuel_l_per_100km: f64,
    /// Distance.
    pub distance_km: f64,
}

impl PhaseResult {
    /// From grams, metres and a density in kg/l.
    pub fn new(fuel_g: f64, distance_m: f64, density_kg_l: f64) -> Self {
        let litres = fuel_g / 1000.0 / density_kg_l;
        Self {
            fuel_g,
            fuel_l_per_100km: if distance_m > 0.0 {
                litres / (distance_m / 1e5)
            } else {
                0.0
            },
            distance_km: distance_m / 1000.0,
        }
    }
}

/// Energy at the wheels over the cycle, positive (driving) and negative (braking) parts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TractionEnergy {
    /// Driving energy.
    pub positive: f64,
    /// Braking energy (a negative number).
    pub negative: f64,
}

/// The result `cargo xtask simulate --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimResult {
    /// Vehicle name.
    pub vehicle: String,
    /// Cycle name.
    pub cycle: String,
    /// Fuel over the cycle.
    pub fuel_g: f64,
    /// Fuel per distance.
    pub fuel_l_per_100km: f64,
    /// Distance.
    pub distance_km: f64,
    /// Fuel density used for litres.
    pub fuel_density_kg_l: f64,
    /// Per phase of the cycle.
    pub phases: BTreeMap<String, PhaseResult>,
    /// Wheel energy in kJ (incl. lumped rotating inertia).
    pub traction_energy_kj: TractionEnergy,
    /// The thesis's "drive power" energy (§3.1, §5.6): positive = wheel energy plus the
    /// auxiliaries over the whole cycle; negative = the BER share of the braking energy.
    pub drive_energy_kj: TractionEnergy,
    /// Seconds per mode.
    pub mode_seconds: BTreeMap<String, usize>,
}

/// A cycle that could not be simulated.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A step the car cannot drive.
    #[error("{cycle}: {source}")]
    Infeasible {
        /// Cycle name.
        cycle: String,
        /// The step and why.
        source: crate::StepError,
    },
    /// The cycle does not fit the vehicle (gears).
    #[error(transparent)]
    Cycle(#[from] cycles::CycleError),
}

/// Sums per-step points into the result (fuel, phases, traction energy, modes).
pub fn summarize(car: &Powertrain, cycle: &Cycle, points: &[OperatingPoint]) -> SimResult {
    let rho = car.engine().fuel_density_kg_l;
    let fuel: Vec<f64> = points.iter().map(|p| p.fuel_g_s).collect();
    let dist: Vec<f64> = (0..cycle.n_steps())
        .map(|k| cycle.step(k).distance_m)
        .collect();
    let total_f: f64 = fuel.iter().sum();
    let total_d: f64 = dist.iter().sum();
    let mut phases = BTreeMap::new();
    for ph in &cycle.phases {
        let f: f64 = fuel[ph.start_step..ph.end_step].iter().sum();
        let d: f64 = dist[ph.start_step..ph.end_step].iter().sum();
        phases.insert(ph.name.clone(), PhaseResult::new(f, d, rho));
    }
    let mut pos = 0.0;
    let mut neg = 0.0;
    let mut modes = BTreeMap::new();
    for p in points {
        if p.wheel_w > 0.0 {
            pos += p.wheel_w
        } else {
            neg += p.wheel_w
        }
        *modes.entry(p.mode.name().to_string()).or_insert(0) += 1;
    }
    let whole = PhaseResult::new(total_f, total_d, rho);
    let b = car.body();
    let drive = TractionEnergy {
        positive: (pos + b.aux_power_w * points.len() as f64) / 1e3,
        negative: b.ber_fraction * neg / 1e3,
    };
    SimResult {
        vehicle: car.name().to_string(),
        cycle: cycle.name.clone(),
        fuel_g: total_f,
        fuel_l_per_100km: whole.fuel_l_per_100km,
        distance_km: whole.distance_km,
        fuel_density_kg_l: rho,
        phases,
        traction_energy_kj: TractionEnergy {
            positive: pos / 1e3,
            negative: neg / 1e3,
        },
        drive_energy_kj: drive,
        mode_seconds: modes,
    }
}

/// Drives the cycle with the battery idle (internal power 0; the machine, if any, only
/// covers the auxiliaries) and the engine running: the conventional benchmark. Where the
/// engine cannot deliver in the prescribed gear a lower one is tried, as a driver would.
/// Returns the summary and the per-step points.
pub fn simulate_conventional(
    car: &Powertrain,
    cycle: &Cycle,
    t: &Toggles,
) -> Result<(SimResult, Vec<OperatingPoint>), SimError> {
    let layout = car.layout(t, GearMode::Cycle);
    let cycle = layout.prepare_cycle(cycle)?;
    let soc = car.battery().map_or(0.5, |b| b.soc_initial);
    let query = Query {
        engine_on: Some(true),
        ..Query::at_soc(soc)
    };
    let mut points = Vec::with_capacity(cycle.n_steps());
    for k in 0..cycle.n_steps() {
        let step = layout.step(&cycle, k);
        let p = step
            .best(0.0, &query)
            .map_err(|reason| SimError::Infeasible {
                cycle: cycle.name.clone(),
                source: no_reason(step.as_ref(), reason),
            })?;
        points.push(p);
    }
    Ok((summarize(car, &cycle, &points), points))
}

/// The step error for a conventional run: the limit as it is, named with its step.
fn no_reason(step: &dyn StepModel, reason: crate::Infeasible) -> crate::StepError {
    match no_control(step, reason) {
        crate::StepError::NoFeasibleControl { reason, .. } => crate::StepError::Cannot(reason),
        e @ crate::StepError::Cannot(_) => e,
    }
}
