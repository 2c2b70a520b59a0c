//! One forward run's loop: each step decided by the controller, made feasible, the SOC
//! carried on and the totals summed as it goes, the step handed to the caller. The steps
//! come stored (a [`Prepared`](crate::Prepared) cycle that many runs share) or are made a
//! chunk at a time ([`simulate_streamed`]): then what a run holds does not grow with the
//! steps it drives, but for the SOC series its result carries.

use crate::context::{Context, Decision};
use crate::controller::{Controller, LayoutFacts};
use crate::correction::{charging_optimum_of, soc_correction_g, ChargePoint};
use crate::error::RulesError;
use crate::fallback::{Fallback, Resolver};
use crate::simulate::{RuleRun, SimOptions, StepNote};
use components::BatteryModel;
use cycles::Cycle;
use drivetrain::{
    GearMode, Layout, OperatingPoint, Powertrain, StepError, StepModel, StepView, Summary, Toggles,
};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// One decided step, as a run hands it to its caller.
#[derive(Debug, Clone, Copy)]
pub struct StepRecord<'a> {
    /// Step index.
    pub k: usize,
    /// Mean speed over the step (m/s).
    pub speed_m_s: f64,
    /// The operating point.
    pub point: &'a OperatingPoint,
    /// The decision and the fallback taken.
    pub note: &'a StepNote,
    /// SOC at the step's end.
    pub soc_end: f64,
}

/// Steps made at once (in parallel) by a streamed run: a few MB of step models.
const CHUNK: usize = 4096;

/// What every run of a car on a cycle starts from: the cycle ready to drive (gears filled,
/// repeats laid out), the start SOC and the price of the SOC correction.
#[derive(Debug)]
pub(crate) struct Setup {
    pub cycle: Cycle,
    pub soc0: f64,
    pub charge: ChargePoint,
    pub facts: LayoutFacts,
}

/// What a controller reads of a run before it starts ([`Controller::prepare`]): the car
/// under the model it is driven on, the cycle laid out (gears filled, repeats), the start
/// SOC and whether steps the car cannot follow are driven best effort. A controller that
/// knows the car (A-ECMS's kinetic-energy target) or plans on a preview of the route (the
/// horizon DP) takes it from here.
#[derive(Debug, Clone, Copy)]
pub struct RunStart<'a> {
    pub(crate) car: &'a Powertrain,
    pub(crate) layout: &'a dyn Layout,
    pub(crate) cycle: &'a Cycle,
    pub(crate) soc0: f64,
    pub(crate) best_effort: bool,
}

impl<'a> RunStart<'a> {
    /// The vehicle.
    pub fn car(&self) -> &'a Powertrain {
        self.car
    }

    /// The car under the model the run drives.
    pub fn layout(&self) -> &'a dyn Layout {
        self.layout
    }

    /// The cycle as driven (gears filled, repeated).
    pub fn cycle(&self) -> &'a Cycle {
        self.cycle
    }

    /// The SOC the run starts from.
    pub fn soc_start(&self) -> f64 {
        self.soc0
    }

    /// Whether steps the car cannot follow are driven best effort.
    pub fn best_effort(&self) -> bool {
        self.best_effort
    }

    /// The battery's SOC window.
    pub fn window(&self) -> (f64, f64) {
        self.car
            .battery()
            .map_or((0.0, 1.0), |b| (b.soc_min, b.soc_max))
    }
}

/// Checks the car, the options and the cycle's length, and lays the cycle out.
pub(crate) fn setup(
    car: &Powertrain,
    layout: &dyn Layout,
    cycle: &Cycle,
    opts: &SimOptions,
) -> Result<Setup, RulesError> {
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
    steps_driven(cycle, opts.repeat)?;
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
    Ok(Setup {
        cycle: one.repeat(opts.repeat),
        soc0,
        charge: charging_optimum_of(car, layout)?,
        facts: LayoutFacts::of(car, layout),
    })
}

/// The steps a run of `cycle` repeated `repeat` times drives, or the refusal of one longer
/// than a trace may be ([`cycles::MAX_DURATION_S`]).
pub fn steps_driven(cycle: &Cycle, repeat: usize) -> Result<usize, RulesError> {
    let steps = cycle.n_steps().saturating_mul(repeat);
    if steps as f64 > cycles::MAX_DURATION_S {
        return Err(RulesError::Cycle(format!(
            "{} x {repeat} lasts {steps} s; at most {} s are driven in one run (fewer \
             repeats or a shorter trace)",
            cycle.name,
            cycles::MAX_DURATION_S
        )));
    }
    Ok(steps)
}

/// The view of step `k`, or the error that the car cannot drive it.
pub(crate) fn view_of(cycle: &Cycle, step: &dyn StepModel) -> Result<StepView, RulesError> {
    step.view().map_err(|r| RulesError::Step {
        cycle: cycle.name.clone(),
        source: StepError::Cannot(r),
    })
}

/// One run in progress: the SOC and the totals so far.
pub(crate) struct Drive<'c> {
    car: &'c Powertrain,
    batt: &'c BatteryModel,
    setup: &'c Setup,
    best_effort: bool,
    soc: f64,
    socs: Vec<f64>,
    summary: Summary<'c>,
    fallbacks: BTreeMap<String, usize>,
    intended: BTreeMap<String, usize>,
    fallback_steps: usize,
    unmet_w: f64,
    unmet_steps: Vec<usize>,
}

impl<'c> Drive<'c> {
    /// A run of `controller` from the setup's SOC: checked against the layout `layout`
    /// (the one the setup was made on), reset, and prepared for the run.
    pub fn start(
        car: &'c Powertrain,
        layout: &dyn Layout,
        setup: &'c Setup,
        best_effort: bool,
        controller: &mut dyn Controller,
    ) -> Result<Self, RulesError> {
        controller.validate()?;
        controller
            .fits(&setup.facts)
            .map_err(|reason| RulesError::Mismatch {
                controller: controller.tag(),
                vehicle: car.name().to_string(),
                reason,
            })?;
        controller.reset();
        controller.prepare(&RunStart {
            car,
            layout,
            cycle: &setup.cycle,
            soc0: setup.soc0,
            best_effort,
        })?;
        Self::new(car, setup, best_effort)
    }

    /// A run from the setup's SOC of decisions made by no controller (PMP's shooting).
    pub fn new(
        car: &'c Powertrain,
        setup: &'c Setup,
        best_effort: bool,
    ) -> Result<Self, RulesError> {
        let batt = car
            .battery()
            .ok_or_else(|| RulesError::NotHybrid(car.name().to_string()))?;
        let mut socs = Vec::with_capacity(setup.cycle.n_steps() + 1);
        socs.push(setup.soc0);
        Ok(Self {
            car,
            batt,
            setup,
            best_effort,
            soc: setup.soc0,
            socs,
            summary: Summary::new(car, &setup.cycle),
            fallbacks: BTreeMap::new(),
            intended: BTreeMap::new(),
            fallback_steps: 0,
            unmet_w: std::iter::empty::<f64>().sum(),
            unmet_steps: Vec::new(),
        })
    }

    /// Step `k`: the decision `decide` makes (a controller's) made feasible, the SOC
    /// carried on.
    pub fn step(
        &mut self,
        decide: &mut dyn FnMut(&Context, &dyn StepModel) -> Decision,
        k: usize,
        step: &dyn StepModel,
        view: &StepView,
    ) -> Result<(OperatingPoint, StepNote), RulesError> {
        let batt = self.batt;
        let e_cap = batt.energy_capacity_j;
        let ctx = Context::new(view, self.soc, (batt.soc_min, batt.soc_max));
        let dec = decide(&ctx, step);
        let resolver = Resolver {
            soc: self.soc,
            window_w: (
                (batt.soc_min - self.soc) * e_cap,
                (batt.soc_max - self.soc) * e_cap,
            ),
            battery: batt,
            best_effort: self.best_effort,
        };
        let (p, fallback) =
            resolver
                .resolve(step, &ctx, &dec)
                .map_err(|reason| RulesError::NoFeasiblePoint {
                    cycle: self.setup.cycle.name.clone(),
                    k,
                    soc: self.soc,
                    reason,
                })?;
        // Energy-based SOC, as the DP: ΔSOC = P_s · 1 s / E_cap; the window was enforced
        // on P_s, the clamp only removes rounding.
        self.soc = (self.soc + p.battery_internal_w / e_cap).clamp(batt.soc_min, batt.soc_max);
        self.socs.push(self.soc);
        let note = StepNote {
            intended: dec.mode,
            asked_motor_w: dec.motor_w,
            fallback,
            unmet_w: (view.drive_w - p.shaft_demand_w).max(0.0),
        };
        self.summary.push(&p);
        if let Some(f) = fallback {
            *self.fallbacks.entry(f.name().to_string()).or_insert(0) += 1;
            self.fallback_steps += 1;
            if f == Fallback::Unmet {
                self.unmet_steps.push(k);
            }
        }
        *self
            .intended
            .entry(note.intended.name().to_string())
            .or_insert(0) += 1;
        self.unmet_w += note.unmet_w;
        Ok((p, note))
    }

    /// The SOC at the end of the last step.
    pub fn soc(&self) -> f64 {
        self.soc
    }

    /// The result, with the per-step vectors as given (empty for a streamed run).
    pub fn finish(
        self,
        tag: &str,
        slots: &'static [&'static str],
        (points, notes, speed_m_s): (Vec<OperatingPoint>, Vec<StepNote>, Vec<f64>),
    ) -> RuleRun {
        let car = self.car;
        let charge = self.setup.charge;
        let detail = self.summary.finish();
        let soc = self.socs;
        let soc_start = soc[0];
        let soc_end = soc[soc.len() - 1];
        let delta_energy_j = (soc_end - soc_start) * self.batt.energy_capacity_j;
        let correction_g = soc_correction_g(delta_energy_j, &charge);
        let fuel_corrected_g = detail.fuel_g + correction_g;
        let per_g = if detail.fuel_g > 0.0 {
            detail.fuel_l_per_100km / detail.fuel_g
        } else {
            let litres_per_g = 1.0 / (1000.0 * car.engine().fuel_density_kg_l);
            litres_per_g / (detail.distance_km / 100.0).max(1e-12)
        };
        RuleRun {
            vehicle: car.name().to_string(),
            cycle: self.setup.cycle.name.clone(),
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
            charge_point: charge,
            correction_g,
            fuel_corrected_g,
            fuel_corrected_l_per_100km: fuel_corrected_g * per_g,
            fallback_steps: self.fallback_steps,
            fallbacks: self.fallbacks,
            unmet_energy_j: self.unmet_w,
            unmet_steps: self.unmet_steps,
            mode_seconds: detail.mode_seconds.clone(),
            intended_mode_seconds: self.intended,
            detail,
            soc,
            points,
            notes,
            speed_m_s,
            machine_slots: slots,
        }
    }
}

/// Runs `controller` forward over `cycle` as [`simulate`](crate::simulate) does, handing
/// each decided step to `on_step` instead of keeping it: the steps are made a chunk at a
/// time, so memory does not grow with the cycle's length or its repeats (the SOC series,
/// 8 bytes a step, aside). The result's `points`, `notes` and `speed_m_s` are empty; the
/// numbers are those of `simulate`, to the bit.
pub fn simulate_streamed(
    car: &Powertrain,
    cycle: &Cycle,
    controller: &mut dyn Controller,
    t: &Toggles,
    opts: &SimOptions,
    on_step: &mut dyn FnMut(StepRecord<'_>),
) -> Result<RuleRun, RulesError> {
    let layout = car.layout(t, GearMode::Cycle);
    let setup = setup(car, layout.as_ref(), cycle, opts)?;
    let c = &setup.cycle;
    let mut drive = Drive::start(car, layout.as_ref(), &setup, opts.best_effort, controller)?;
    for lo in (0..c.n_steps()).step_by(CHUNK) {
        let hi = (lo + CHUNK).min(c.n_steps());
        // Steps are independent here: both cores make them, and the order is kept.
        let chunk = (lo..hi)
            .into_par_iter()
            .map(|k| {
                let step = layout.step(c, k);
                view_of(c, step.as_ref()).map(|v| (step, v))
            })
            .collect::<Result<Vec<_>, RulesError>>()?;
        for (i, (step, view)) in chunk.iter().enumerate() {
            let k = lo + i;
            let (point, note) =
                drive.step(&mut |c, s| controller.decide(c, s), k, step.as_ref(), view)?;
            on_step(StepRecord {
                k,
                speed_m_s: view.speed_m_s,
                point: &point,
                note: &note,
                soc_end: drive.soc(),
            });
        }
    }
    let slots = layout.machine_slots();
    Ok(drive.finish(controller.tag(), slots, Default::default()))
}
