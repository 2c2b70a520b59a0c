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
    /// auxiliaries over the whole cycle; negative = the BER share of the braking energy
    /// (`body.ber_fraction` of it; 0 for a car without a battery, which recovers nothing).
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
    let mut s = Summary::new(car, cycle);
    for p in points {
        s.push(p);
    }
    s.finish()
}

/// [`summarize`] one point at a time, so that a long run need not keep its points: the
/// same additions in the same order, so the same result to the bit.
#[derive(Debug)]
pub struct Summary<'a> {
    car: &'a Powertrain,
    cycle: &'a Cycle,
    /// Points pushed so far (the step the next one is).
    n: usize,
    fuel: f64,
    /// Each phase's fuel so far, in the cycle's phase order.
    phase_fuel: Vec<f64>,
    /// Phase indices by start step, the next to open, and the open ones.
    by_start: Vec<usize>,
    next: usize,
    open: Vec<usize>,
    pos: f64,
    neg: f64,
    modes: BTreeMap<String, usize>,
}

/// What `Iterator::sum` starts from, so that a running sum adds as it does.
fn sum_start() -> f64 {
    std::iter::empty::<f64>().sum()
}

impl<'a> Summary<'a> {
    /// Nothing summed yet, for points of `cycle`'s steps in order.
    pub fn new(car: &'a Powertrain, cycle: &'a Cycle) -> Self {
        let mut by_start: Vec<usize> = (0..cycle.phases.len()).collect();
        by_start.sort_by_key(|&i| cycle.phases[i].start_step);
        Self {
            car,
            cycle,
            n: 0,
            fuel: sum_start(),
            phase_fuel: vec![sum_start(); cycle.phases.len()],
            by_start,
            next: 0,
            open: Vec::new(),
            pos: 0.0,
            neg: 0.0,
            modes: BTreeMap::new(),
        }
    }

    /// Adds the point of the next step.
    pub fn push(&mut self, p: &OperatingPoint) {
        let k = self.n;
        let phases = &self.cycle.phases;
        self.open.retain(|&i| phases[i].end_step > k);
        while let Some(&i) = self.by_start.get(self.next) {
            if phases[i].start_step > k {
                break;
            }
            if phases[i].end_step > k {
                self.open.push(i);
            }
            self.next += 1;
        }
        for &i in &self.open {
            self.phase_fuel[i] += p.fuel_g_s;
        }
        self.fuel += p.fuel_g_s;
        if p.wheel_w > 0.0 {
            self.pos += p.wheel_w
        } else {
            self.neg += p.wheel_w
        }
        *self.modes.entry(p.mode.name().to_string()).or_insert(0) += 1;
        self.n += 1;
    }

    /// The result: fuel, phases, traction energy, modes.
    pub fn finish(self) -> SimResult {
        let (car, cycle) = (self.car, self.cycle);
        let rho = car.engine().fuel_density_kg_l;
        let dist: Vec<f64> = (0..cycle.n_steps())
            .map(|k| cycle.step(k).distance_m)
            .collect();
        let total_d: f64 = dist.iter().sum();
        let mut phases = BTreeMap::new();
        for (ph, f) in cycle.phases.iter().zip(&self.phase_fuel) {
            let d: f64 = dist[ph.start_step..ph.end_step].iter().sum();
            phases.insert(ph.name.clone(), PhaseResult::new(*f, d, rho));
        }
        let whole = PhaseResult::new(self.fuel, total_d, rho);
        let b = car.body();
        // A car without a battery recovers nothing, whatever its body's BER share says.
        let recoverable = if car.battery().is_some() {
            b.ber_fraction
        } else {
            0.0
        };
        let drive = TractionEnergy {
            positive: (self.pos + b.aux_power_w * self.n as f64) / 1e3,
            negative: recoverable * self.neg / 1e3,
        };
        SimResult {
            vehicle: car.name().to_string(),
            cycle: cycle.name.clone(),
            fuel_g: self.fuel,
            fuel_l_per_100km: whole.fuel_l_per_100km,
            distance_km: whole.distance_km,
            fuel_density_kg_l: rho,
            phases,
            traction_energy_kj: TractionEnergy {
                positive: self.pos / 1e3,
                negative: self.neg / 1e3,
            },
            drive_energy_kj: drive,
            mode_seconds: self.modes,
        }
    }
}

/// Drives the cycle with the battery idle (internal power 0; the machine, if any, only
/// covers the auxiliaries) and the engine running: the conventional benchmark. Where the
/// engine cannot deliver in the prescribed gear a lower one is tried, as a driver would, and
/// where the control cannot drive a step at all (a power split's engine on its line short of
/// power), the cheapest point at any engine speed the hardware allows
/// ([`StepModel::full_throttle`](crate::StepModel::full_throttle)).
/// Returns the summary and the per-step points.
pub fn simulate_conventional(
    car: &Powertrain,
    cycle: &Cycle,
    t: &Toggles,
) -> Result<(SimResult, Vec<OperatingPoint>), SimError> {
    let mut points = Vec::with_capacity(cycle.n_steps());
    let res = simulate_conventional_with(car, cycle, t, &mut |_, p| points.push(*p))?;
    Ok((res, points))
}

/// [`simulate_conventional`] handing each step's point to `on_step` (step, point) instead of
/// keeping it: a long trace runs in memory that does not grow with it.
pub fn simulate_conventional_with(
    car: &Powertrain,
    cycle: &Cycle,
    t: &Toggles,
    on_step: &mut dyn FnMut(usize, &OperatingPoint),
) -> Result<SimResult, SimError> {
    let layout = car.layout(t, GearMode::Cycle);
    let cycle = layout.prepare_cycle(cycle)?;
    let soc = car.battery().map_or(0.5, |b| b.soc_initial);
    let query = Query {
        engine_on: Some(true),
        ..Query::at_soc(soc)
    };
    let mut summary = Summary::new(car, &cycle);
    for k in 0..cycle.n_steps() {
        let step = layout.step(&cycle, k);
        // Where the control cannot drive the step (a power split's engine on its line short
        // of power), the driver's foot goes down: the cheapest point the hardware drives the
        // step with, at any engine speed it allows (the run fails only where none does).
        let p = step
            .best(0.0, &query)
            .or_else(|reason| step.full_throttle(0.0, soc).map_err(|_| reason))
            .map_err(|reason| SimError::Infeasible {
                cycle: cycle.name.clone(),
                source: no_reason(step.as_ref(), reason),
            })?;
        summary.push(&p);
        on_step(k, &p);
    }
    Ok(summary.finish())
}

/// The step error for a conventional run: the limit as it is, named with its step.
fn no_reason(step: &dyn StepModel, reason: crate::Infeasible) -> crate::StepError {
    match no_control(step, reason) {
        crate::StepError::NoFeasibleControl { reason, .. } => crate::StepError::Cannot(reason),
        e @ crate::StepError::Cannot(_) => e,
    }
}
