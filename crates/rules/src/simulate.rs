//! Forward simulation of a controller over a cycle: the battery SOC stepped with the
//! battery model, every decision made feasible, fuel raw and SOC-corrected.

use crate::context::{Context, Decision};
use crate::controller::Controller;
use crate::correction::{soc_correction_g, ChargePoint};
use crate::error::RulesError;
use crate::fallback::{Fallback, Resolver};
use cycles::Cycle;
use drivetrain::{
    summarize, GearMode, Layout, Mode, OperatingPoint, Powertrain, SimResult, StepError, StepModel,
    StepView, Steps, Toggles,
};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// How to run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimOptions {
    /// Copies of the cycle driven back to back (1: once), the SOC carried over.
    pub repeat: usize,
    /// SOC at the start; `None`: the battery's initial SOC.
    pub soc0: Option<f64>,
    /// At a step the car cannot follow (engine at full load plus the motor short of the
    /// demand), deliver what they can and go on ([`Fallback::Unmet`]) instead of failing.
    pub best_effort: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            repeat: 1,
            soc0: None,
            best_effort: false,
        }
    }
}

/// What happened at one step besides the operating point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepNote {
    /// The mode the controller meant.
    pub intended: Mode,
    /// The motor power it asked for (W).
    pub asked_motor_w: f64,
    /// The fallback that made the step feasible, if one was needed.
    pub fallback: Option<Fallback>,
    /// Shaft demand left unmet (W, best-effort runs only).
    pub unmet_w: f64,
}

/// A forward run: totals (serialized) and per-step traces (`points`, `notes` are not
/// serialized; write them with [`trajectory_csv`](crate::trajectory_csv)).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleRun {
    /// Vehicle.
    pub vehicle: String,
    /// Cycle (with `_xN` for repeats).
    pub cycle: String,
    /// The controller's kind tag.
    pub controller: String,
    /// Fuel burnt (g).
    pub fuel_g: f64,
    /// Fuel per distance.
    pub fuel_l_per_100km: f64,
    /// Distance (km).
    pub distance_km: f64,
    /// SOC at the start.
    pub soc_start: f64,
    /// SOC at the end.
    pub soc_end: f64,
    /// `soc_end − soc_start`.
    pub delta_soc: f64,
    /// Change of stored battery energy (J).
    pub delta_energy_j: f64,
    /// Lowest SOC on the way.
    pub soc_min_reached: f64,
    /// Highest SOC on the way.
    pub soc_max_reached: f64,
    /// The charging point that prices the SOC correction.
    pub charge_point: ChargePoint,
    /// Fuel added (> 0, deficit) or credited (< 0, surplus) for ΔE (g).
    pub correction_g: f64,
    /// `fuel_g + correction_g`.
    pub fuel_corrected_g: f64,
    /// SOC-corrected fuel per distance.
    pub fuel_corrected_l_per_100km: f64,
    /// Steps that needed a fallback.
    pub fallback_steps: usize,
    /// Fallback steps by kind.
    pub fallbacks: BTreeMap<String, usize>,
    /// Shaft energy demanded but not delivered (J; best-effort runs that could not follow).
    pub unmet_energy_j: f64,
    /// Seconds per simulated mode.
    pub mode_seconds: BTreeMap<String, usize>,
    /// Seconds per mode the controller meant.
    pub intended_mode_seconds: BTreeMap<String, usize>,
    /// Per phase, traction energy (as the optimiser reports).
    pub detail: SimResult,
    /// SOC at every sample (n_steps + 1).
    pub soc: Vec<f64>,
    /// Operating point of every step.
    #[serde(skip)]
    pub points: Vec<OperatingPoint>,
    /// Decision and fallback of every step.
    #[serde(skip)]
    pub notes: Vec<StepNote>,
    /// Mean speed of every step (m/s), for the per-step CSV.
    #[serde(skip)]
    pub speed_m_s: Vec<f64>,
    /// The vehicle's machine slots, for the per-step CSV's column groups.
    #[serde(skip)]
    pub machine_slots: &'static [&'static str],
}

impl RuleRun {
    /// The per-step mode column: the simulated mode, with `!fallback` appended where the
    /// decision had to be changed (e.g. `E!soc_window`).
    pub fn mode_labels(&self) -> Vec<String> {
        self.points
            .iter()
            .zip(&self.notes)
            .map(|(p, n)| match n.fallback {
                Some(f) => format!("{}!{}", p.mode.name(), f.name()),
                None => p.mode.name().to_string(),
            })
            .collect()
    }
}

/// A cycle made ready for repeated forward runs: gears filled, repeats laid out, every
/// step's model and view and the charging price computed once. Derivation runs thousands of
/// simulations on one of these.
#[derive(Debug)]
pub struct Prepared<'a> {
    car: &'a Powertrain,
    layout: &'a dyn Layout,
    cycle: Cycle,
    steps: Box<dyn Steps + 'a>,
    views: Vec<StepView>,
    slots: &'static [&'static str],
    charge: ChargePoint,
    soc0: f64,
    best_effort: bool,
}

impl<'a> Prepared<'a> {
    /// Prepares `cycle` for `car` under `layout` (the car under a model, see
    /// [`Powertrain::layout`]; controllers drive the prescribed gears).
    pub fn new(
        car: &'a Powertrain,
        layout: &'a dyn Layout,
        cycle: &Cycle,
        opts: &SimOptions,
    ) -> Result<Self, RulesError> {
        let Some(batt) = car.battery().filter(|_| car.is_hybrid()) else {
            return Err(RulesError::NotHybrid(car.name().to_string()));
        };
        if opts.repeat == 0 || opts.repeat > 1000 {
            return Err(RulesError::Setting {
                field: "repeat",
                rule: "must be in 1..=1000",
                value: opts.repeat as f64,
            });
        }
        let soc0 = opts.soc0.unwrap_or(batt.soc_initial);
        if !(soc0 >= batt.soc_min && soc0 <= batt.soc_max) {
            return Err(RulesError::Setting {
                field: "soc0",
                rule: "must lie in the battery's SOC window",
                value: soc0,
            });
        }
        let one = layout
            .prepare_cycle(cycle)
            .map_err(|e| RulesError::Cycle(e.to_string()))?;
        let cycle = one.repeat(opts.repeat);
        // Steps are independent here: both cores share them, and the order is kept.
        let steps = layout.steps(&cycle);
        let views = (0..steps.len())
            .into_par_iter()
            .map(|k| {
                steps.get(k).view().map_err(|r| RulesError::Step {
                    cycle: cycle.name.clone(),
                    source: StepError::Cannot(r),
                })
            })
            .collect::<Result<Vec<_>, RulesError>>()?;
        Ok(Self {
            car,
            layout,
            charge: crate::correction::charging_optimum_of(car, layout)?,
            cycle,
            steps,
            views,
            slots: layout.machine_slots(),
            soc0,
            best_effort: opts.best_effort,
        })
    }

    /// The vehicle.
    pub fn car(&self) -> &'a Powertrain {
        self.car
    }

    /// The prepared (gears filled, repeated) cycle.
    pub fn cycle(&self) -> &Cycle {
        &self.cycle
    }

    /// The SOC the runs start from.
    pub fn soc_start(&self) -> f64 {
        self.soc0
    }

    /// The charging point that prices the SOC correction.
    pub fn charge_point(&self) -> &ChargePoint {
        &self.charge
    }

    /// The car under the model the cycle was prepared for.
    pub fn layout(&self) -> &'a dyn Layout {
        self.layout
    }

    /// The step models of the prepared cycle (what a controller with a preview of the
    /// route, the horizon DP, plans on).
    pub fn steps(&self) -> &dyn Steps {
        self.steps.as_ref()
    }

    /// Whether steps the car cannot follow are driven best effort.
    pub fn best_effort(&self) -> bool {
        self.best_effort
    }

    /// The SOC window.
    pub fn window(&self) -> (f64, f64) {
        self.car
            .battery()
            .map_or((0.0, 1.0), |b| (b.soc_min, b.soc_max))
    }

    /// The contexts of the steps at a given SOC trace (`soc[k]` at the start of step `k`).
    pub fn contexts(&self, soc: &[f64]) -> Vec<Context> {
        let window = self.window();
        self.views
            .iter()
            .enumerate()
            .map(|(k, view)| {
                let s = soc.get(k).copied().unwrap_or(self.soc0);
                Context::new(view, s, window)
            })
            .collect()
    }

    /// One forward run of `controller` (reset first).
    pub fn run(&self, controller: &mut dyn Controller) -> Result<RuleRun, RulesError> {
        controller.validate()?;
        controller.reset();
        controller.prepare(self)?;
        let tag = controller.tag();
        self.run_with(tag, &mut |ctx, step| controller.decide(ctx, step))
    }

    /// One forward run of the decisions `decide` makes, reported under `tag` (what
    /// [`Prepared::run`] does with a controller, and what PMP's switched runs use).
    pub(crate) fn run_with(
        &self,
        tag: &str,
        decide: &mut dyn FnMut(&Context, &dyn StepModel) -> Decision,
    ) -> Result<RuleRun, RulesError> {
        let car = self.car;
        let batt = car
            .battery()
            .ok_or_else(|| RulesError::NotHybrid(car.name().to_string()))?;
        let e_cap = batt.energy_capacity_j;
        let window = self.window();
        let n = self.views.len();
        let mut soc = self.soc0;
        let mut socs = Vec::with_capacity(n + 1);
        socs.push(soc);
        let mut points = Vec::with_capacity(n);
        let mut notes = Vec::with_capacity(n);
        for (k, view) in self.views.iter().enumerate() {
            let step = self.steps.get(k);
            let ctx = Context::new(view, soc, window);
            let dec = decide(&ctx, step);
            let resolver = Resolver {
                soc,
                window_w: ((batt.soc_min - soc) * e_cap, (batt.soc_max - soc) * e_cap),
                battery: batt,
                best_effort: self.best_effort,
            };
            let (p, fallback) = resolver.resolve(step, &ctx, &dec).map_err(|reason| {
                RulesError::NoFeasiblePoint {
                    cycle: self.cycle.name.clone(),
                    k,
                    soc,
                    reason,
                }
            })?;
            // Energy-based SOC, as the DP: ΔSOC = P_s · 1 s / E_cap; the window was enforced
            // on P_s, the clamp only removes rounding.
            soc = (soc + p.battery_internal_w / e_cap).clamp(batt.soc_min, batt.soc_max);
            socs.push(soc);
            points.push(p);
            notes.push(StepNote {
                intended: dec.mode,
                asked_motor_w: dec.motor_w,
                fallback,
                unmet_w: (view.drive_w - p.shaft_demand_w).max(0.0),
            });
        }
        Ok(self.summarize(tag, points, notes, socs))
    }

    fn summarize(
        &self,
        tag: &str,
        points: Vec<OperatingPoint>,
        notes: Vec<StepNote>,
        soc: Vec<f64>,
    ) -> RuleRun {
        let car = self.car;
        let e_cap = car.battery().map_or(1.0, |b| b.energy_capacity_j);
        let detail = summarize(car, &self.cycle, &points);
        let soc_start = soc[0];
        let soc_end = soc[soc.len() - 1];
        let delta_energy_j = (soc_end - soc_start) * e_cap;
        let correction_g = soc_correction_g(delta_energy_j, &self.charge);
        let fuel_corrected_g = detail.fuel_g + correction_g;
        let per_g = if detail.fuel_g > 0.0 {
            detail.fuel_l_per_100km / detail.fuel_g
        } else {
            let litres_per_g = 1.0 / (1000.0 * car.engine().fuel_density_kg_l);
            litres_per_g / (detail.distance_km / 100.0).max(1e-12)
        };
        let mut fallbacks = BTreeMap::new();
        let mut intended = BTreeMap::new();
        for n in &notes {
            if let Some(f) = n.fallback {
                *fallbacks.entry(f.name().to_string()).or_insert(0) += 1;
            }
            *intended.entry(n.intended.name().to_string()).or_insert(0) += 1;
        }
        RuleRun {
            vehicle: car.name().to_string(),
            cycle: self.cycle.name.clone(),
            controller: tag.to_string(),
            fuel_g: detail.fuel_g,
            fuel_l_per_100km: detail.fuel_l_per_100km,
            distance_km: detail.distance_km,
            soc_start,
            soc_end,
            delta_soc: soc_end - soc_start,
            delta_energy_j,
            soc_min_reached: soc.iter().copied().fold(f64::INFINITY, f64::min),
            soc_max_reached: soc.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            charge_point: self.charge,
            correction_g,
            fuel_corrected_g,
            fuel_corrected_l_per_100km: fuel_corrected_g * per_g,
            fallback_steps: notes.iter().filter(|n| n.fallback.is_some()).count(),
            fallbacks,
            unmet_energy_j: notes.iter().map(|n| n.unmet_w).sum(),
            mode_seconds: detail.mode_seconds.clone(),
            intended_mode_seconds: intended,
            detail,
            soc,
            points,
            notes,
            speed_m_s: self.views.iter().map(|v| v.speed_m_s).collect(),
            machine_slots: self.slots,
        }
    }
}

/// Runs `controller` forward over `cycle` (see [`Prepared`] to run many controllers on one
/// cycle).
///
/// ```no_run
/// use drivetrain::{Powertrain, Toggles, VehicleFile};
/// let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap();
/// let nedc = cycles::by_name("nedc").unwrap();
/// let mut ps = rules::PowerSplit::default();
/// let run = rules::simulate(&car, &nedc, &mut ps, &Toggles::model("V").unwrap(), &Default::default()).unwrap();
/// println!("{:.2} l/100 km raw, {:.2} corrected", run.fuel_l_per_100km, run.fuel_corrected_l_per_100km);
/// ```
pub fn simulate(
    car: &Powertrain,
    cycle: &Cycle,
    controller: &mut dyn Controller,
    t: &Toggles,
    opts: &SimOptions,
) -> Result<RuleRun, RulesError> {
    let layout = car.layout(t, GearMode::Cycle);
    let run = Prepared::new(car, layout.as_ref(), cycle, opts)?.run(controller);
    run
}
