//! Forward simulation of a controller over a cycle: the battery SOC stepped with the
//! battery model, every decision made feasible, fuel raw and SOC-corrected.

use crate::context::{Context, Decision};
use crate::controller::Controller;
use crate::correction::ChargePoint;
use crate::drive::{setup, view_of, Drive, RunStart, Setup};
use crate::error::RulesError;
use crate::fallback::Fallback;
use cycles::Cycle;
use drivetrain::{
    Layout, Mode, OperatingPoint, Powertrain, SimResult, StepModel, StepView, Steps, Toggles,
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
    /// The steps the car could not follow, driven at the most its sources give (best-effort
    /// runs: the fallback `unmet`).
    pub unmet_steps: Vec<usize>,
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
            .map(|(p, n)| mode_label(p, n))
            .collect()
    }
}

/// A step's mode as the per-step CSV writes it: `E`, or `E!soc_window` after a fallback.
pub(crate) fn mode_label(p: &OperatingPoint, n: &StepNote) -> String {
    match n.fallback {
        Some(f) => format!("{}!{}", p.mode.name(), f.name()),
        None => p.mode.name().to_string(),
    }
}

/// A cycle made ready for repeated forward runs: gears filled, repeats laid out, every
/// step's model and view and the charging price computed once. Derivation runs thousands of
/// simulations on one of these; one long run is better made by [`simulate_streamed`](crate::simulate_streamed),
/// which keeps no step models.
#[derive(Debug)]
pub struct Prepared<'a> {
    car: &'a Powertrain,
    layout: &'a dyn Layout,
    setup: Setup,
    steps: Box<dyn Steps + 'a>,
    views: Vec<StepView>,
    slots: &'static [&'static str],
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
        let setup = setup(car, layout, cycle, opts)?;
        // Steps are independent here: both cores share them, and the order is kept.
        let steps = layout.steps(&setup.cycle);
        let views = (0..steps.len())
            .into_par_iter()
            .map(|k| view_of(&setup.cycle, steps.get(k)))
            .collect::<Result<Vec<_>, RulesError>>()?;
        Ok(Self {
            car,
            layout,
            setup,
            steps,
            views,
            slots: layout.machine_slots(),
            best_effort: opts.best_effort,
        })
    }

    /// The vehicle.
    pub fn car(&self) -> &'a Powertrain {
        self.car
    }

    /// The prepared (gears filled, repeated) cycle.
    pub fn cycle(&self) -> &Cycle {
        &self.setup.cycle
    }

    /// The SOC the runs start from.
    pub fn soc_start(&self) -> f64 {
        self.setup.soc0
    }

    /// The charging point that prices the SOC correction.
    pub fn charge_point(&self) -> &ChargePoint {
        &self.setup.charge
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

    /// What a controller reads of a run on this cycle before it starts
    /// ([`Controller::prepare`]).
    pub fn start(&self) -> RunStart<'_> {
        RunStart {
            car: self.car,
            layout: self.layout,
            cycle: &self.setup.cycle,
            soc0: self.setup.soc0,
            best_effort: self.best_effort,
        }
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
                let s = soc.get(k).copied().unwrap_or(self.setup.soc0);
                Context::new(view, s, window)
            })
            .collect()
    }

    /// One forward run of `controller` (reset first); a controller that cannot drive this
    /// layout ([`Controller::fits`]) is refused.
    pub fn run(&self, controller: &mut dyn Controller) -> Result<RuleRun, RulesError> {
        let drive = Drive::start(
            self.car,
            self.layout,
            &self.setup,
            self.best_effort,
            controller,
        )?;
        let tag = controller.tag();
        self.drive(drive, tag, &mut |ctx, step| controller.decide(ctx, step))
    }

    /// One forward run of the decisions `decide` makes, reported under `tag` (what
    /// [`Prepared::run`] does with a controller, and what PMP's switched runs use).
    pub(crate) fn run_with(
        &self,
        tag: &str,
        decide: &mut dyn FnMut(&Context, &dyn StepModel) -> Decision,
    ) -> Result<RuleRun, RulesError> {
        let drive = Drive::new(self.car, &self.setup, self.best_effort)?;
        self.drive(drive, tag, decide)
    }

    /// The run `drive` over every stored step, each decided by `decide`.
    fn drive(
        &self,
        mut drive: Drive<'_>,
        tag: &str,
        decide: &mut dyn FnMut(&Context, &dyn StepModel) -> Decision,
    ) -> Result<RuleRun, RulesError> {
        let n = self.views.len();
        let (mut points, mut notes) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for (k, view) in self.views.iter().enumerate() {
            let (p, note) = drive.step(decide, k, self.steps.get(k), view)?;
            points.push(p);
            notes.push(note);
        }
        let speeds = self.views.iter().map(|v| v.speed_m_s).collect();
        Ok(drive.finish(tag, self.slots, (points, notes, speeds)))
    }
}

/// Runs `controller` forward over `cycle`, keeping every step (see [`Prepared`] to run many
/// controllers on one cycle, [`simulate_streamed`](crate::simulate_streamed) to keep none).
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
    let (mut points, mut notes, mut speeds) = (Vec::new(), Vec::new(), Vec::new());
    let mut run = crate::drive::simulate_streamed(car, cycle, controller, t, opts, &mut |r| {
        points.push(*r.point);
        notes.push(*r.note);
        speeds.push(r.speed_m_s);
    })?;
    (run.points, run.notes, run.speed_m_s) = (points, notes, speeds);
    Ok(run)
}
