//! `simulate`: a cycle driven forward, by a conventional car (or a hybrid with its battery
//! idle, which says so) or by a hybrid under an online controller.

use crate::checks::{finite, finite_points, per_100km, undefined_per_distance};
use crate::settings::{effective_model, model, wrap};
use crate::{
    defaults, Context, ControllerChoice, Cycle, Error, Model, Note, OperatingPoint, Result,
    RuleRun, SimResult, Toggles, Vehicle,
};
use serde_json::{Map, Value};

/// What a hybrid without a controller does, in the result's settings and the text output.
pub const NO_CONTROLLER: &str =
    "no controller, so battery idle: motor unused, no idle stop, no braking recovery";
/// The same for a car without battery.
pub const CONVENTIONAL: &str = "conventional car";

/// What `simulate` runs besides the vehicle and the cycle; `Default` is the CLI's (no
/// controller: the car as a conventional one).
#[derive(Debug, Clone)]
pub struct SimulateRequest {
    /// The controller of a hybrid; `None`: the car driven as a conventional one (model VII).
    pub controller: Option<ControllerChoice>,
    /// Under a controller: the cycle this many times back to back, the SOC carried over.
    pub repeat: usize,
    /// Under a controller: the thesis model of the hybrid's losses and modes (not VI).
    pub model: Model,
    /// How the settings name the model; `None`: its name.
    pub label: Option<String>,
    /// Under a controller: the engine off in motor-only and braking modes.
    pub engine_off: bool,
    /// Under a controller: deliver what the car can where it cannot follow the trace.
    pub best_effort: bool,
}

impl Default for SimulateRequest {
    fn default() -> Self {
        Self {
            controller: None,
            repeat: defaults::REPEAT,
            model: Model::V,
            label: None,
            engine_off: false,
            best_effort: false,
        }
    }
}

impl SimulateRequest {
    /// A run under `controller`, once, model V.
    pub fn with(controller: ControllerChoice) -> Self {
        Self {
            controller: Some(controller),
            ..Self::default()
        }
    }

    /// Refuses options that need a controller without one, a repeat count out of range, and
    /// model VI.
    pub fn check(&self) -> Result<()> {
        if self.controller.is_none() {
            return check_without_controller(self.repeat, self.engine_off, self.best_effort);
        }
        check_repeat(self.repeat)?;
        if matches!(self.model, Model::VI { .. }) {
            return Err(Error::Option(
                "--model VI is for the optimiser (`optimize --model VI --eta-s X`)".into(),
            ));
        }
        Ok(())
    }

    /// The toggles of a run under a controller.
    pub fn toggles(&self) -> Toggles {
        let mut t = self.model.toggles();
        t.engine_off_unloaded |= self.engine_off;
        t
    }

    fn model_label(&self) -> String {
        self.label
            .clone()
            .unwrap_or_else(|| self.model.name().to_owned())
    }
}

fn check_without_controller(repeat: usize, engine_off: bool, best_effort: bool) -> Result<()> {
    if repeat != 1 || engine_off || best_effort {
        return Err(Error::Option(
            "--repeat, --engine-off and --best-effort need --controller (a hybrid under rules)"
                .into(),
        ));
    }
    Ok(())
}

fn check_repeat(repeat: usize) -> Result<()> {
    if repeat == 0 || repeat > 1000 {
        return Err(Error::Option(format!(
            "--repeat: must be in 1..=1000, got {repeat}"
        )));
    }
    Ok(())
}

/// `simulate`'s options as a command line or a keyword call gives them; `Default` is the
/// CLI's.
#[derive(Debug, Clone)]
pub struct SimulateFlags {
    /// `--controller`.
    pub controller: Option<ControllerChoice>,
    /// `--repeat`.
    pub repeat: usize,
    /// `--model`.
    pub model: String,
    /// `--engine-off`.
    pub engine_off: bool,
    /// `--best-effort`.
    pub best_effort: bool,
}

impl Default for SimulateFlags {
    fn default() -> Self {
        Self {
            controller: None,
            repeat: defaults::REPEAT,
            model: defaults::MODEL.into(),
            engine_off: false,
            best_effort: false,
        }
    }
}

impl SimulateFlags {
    /// What the CLI checks before it reads the vehicle: without a controller, that none of
    /// its options is given; with one, the repeat count.
    pub fn check_early(&self) -> Result<()> {
        match self.controller {
            None => check_without_controller(self.repeat, self.engine_off, self.best_effort),
            Some(_) => check_repeat(self.repeat),
        }
    }

    /// The typed request: the model is read (and VI refused) only under a controller, as
    /// the CLI does after reading the vehicle and the cycle.
    pub fn request(&self) -> Result<SimulateRequest> {
        self.check_early()?;
        let model = match self.controller {
            None => Model::default(),
            Some(_) => Model::parse_for_rules(&self.model)?,
        };
        Ok(SimulateRequest {
            controller: self.controller.clone(),
            repeat: self.repeat,
            model,
            label: self.controller.as_ref().map(|_| self.model.clone()),
            engine_off: self.engine_off,
            best_effort: self.best_effort,
        })
    }
}

/// What a forward run gave.
#[derive(Debug, Clone)]
pub enum Simulated {
    /// The car as a conventional one (a hybrid with its battery idle).
    Conventional {
        /// Totals, per phase, traction energy, modes.
        result: SimResult,
        /// The operating point of every step.
        points: Vec<OperatingPoint>,
    },
    /// A hybrid under a controller (boxed: it is the larger by far).
    Rules(Box<RuleRun>),
}

/// Everything `simulate` gives: the run, what the CLI prints and what it writes.
#[derive(Debug, Clone)]
pub struct SimulateOutcome {
    /// The run.
    pub run: Simulated,
    /// The result JSON with its `settings` (what `--json` prints).
    pub result: Value,
    /// The per-step CSV (what `--trajectory` writes).
    pub trajectory_csv: Vec<u8>,
    /// The text result.
    pub report: String,
    /// What is said besides.
    pub notes: Vec<Note>,
}

/// Drives `cycle` with `vehicle` as `request` says.
pub fn simulate(
    vehicle: &Vehicle,
    cycle: &Cycle,
    request: &SimulateRequest,
    ctx: &Context<'_>,
) -> Result<SimulateOutcome> {
    request.check()?;
    match &request.controller {
        None => conventional(vehicle, cycle, ctx),
        Some(c) => with_controller(vehicle, cycle, request, c, ctx),
    }
}

fn conventional(vehicle: &Vehicle, cycle: &Cycle, ctx: &Context<'_>) -> Result<SimulateOutcome> {
    let car = vehicle.powertrain();
    let t = Toggles::CONVENTIONAL;
    let (res, points) = drivetrain::simulate_conventional(car, cycle.trace(), &t)?;
    finite_points("simulate", &points)?;
    let mut json = finite("simulate", &res)?;
    let soc = vec![f64::NAN; points.len() + 1];
    let prepared = car.prepare_cycle(cycle.trace())?;
    let csv = crate::trajectory_csv(&prepared, &points, &soc);
    let how = if car.is_hybrid() {
        NO_CONTROLLER
    } else {
        CONVENTIONAL
    };
    let notes = undefined_per_distance(&mut json, res.distance_km)
        .into_iter()
        .collect();
    let mut s = model("VII", &Toggles::CONVENTIONAL, false);
    s.insert("command".into(), "simulate".into());
    s.insert("vehicle".into(), vehicle.source().clone());
    s.insert("cycle".into(), cycle.source().clone());
    s.insert("controller".into(), Value::Null);
    s.insert("mode".into(), how.into());
    s.insert("program".into(), ctx.program().record());
    let mut lines = vec![format!(
        "{} on {} ({how}): {:.1} g, {} over {:.3} km",
        res.vehicle,
        res.cycle,
        res.fuel_g,
        per_100km(res.fuel_l_per_100km, res.distance_km, 2),
        res.distance_km
    )];
    for (name, p) in &res.phases {
        lines.push(format!(
            "  {name:<22} {:8.1} g {:>14} {:7.3} km",
            p.fuel_g,
            per_100km(p.fuel_l_per_100km, p.distance_km, 2),
            p.distance_km
        ));
    }
    lines.push(format!(
        "  traction energy +{:.0} / {:.0} kJ",
        res.traction_energy_kj.positive, res.traction_energy_kj.negative
    ));
    Ok(SimulateOutcome {
        result: wrap(&json, s)?,
        trajectory_csv: csv,
        report: lines.join("\n"),
        notes,
        run: Simulated::Conventional {
            result: res,
            points,
        },
    })
}

fn with_controller(
    vehicle: &Vehicle,
    cycle: &Cycle,
    request: &SimulateRequest,
    choice: &ControllerChoice,
    ctx: &Context<'_>,
) -> Result<SimulateOutcome> {
    let t = request.toggles();
    let opts = rules::SimOptions {
        repeat: request.repeat,
        soc0: None,
        best_effort: request.best_effort,
    };
    let (mut controller, source) = choice.resolve()?;
    let run = rules::simulate(
        vehicle.powertrain(),
        cycle.trace(),
        controller.0.as_mut(),
        &t,
        &opts,
    )?;
    finite_points("simulate", &run.points)?;
    let mut json = finite("simulate", &run)?;
    let notes = undefined_per_distance(&mut json, run.distance_km)
        .into_iter()
        .collect();
    let s = rule_settings(vehicle, cycle, request, &t, source, ctx);
    let per = |x| per_100km(x, run.distance_km, 3);
    let modes: Vec<String> = run
        .mode_seconds
        .iter()
        .map(|(m, s)| format!("{m} {s} s"))
        .collect();
    let report = [
        format!(
            "{} on {} with {}, {}: {:.1} g, {} raw; SOC {:.3} -> {:.3} (min {:.3}, max {:.3}); SOC-corrected {:.1} g, {}",
            run.vehicle, run.cycle, run.controller, effective_model(&request.model_label(), &t, false), run.fuel_g, per(run.fuel_l_per_100km), run.soc_start, run.soc_end, run.soc_min_reached, run.soc_max_reached, run.fuel_corrected_g, per(run.fuel_corrected_l_per_100km)
        ),
        format!("  modes: {}", modes.join(", ")),
        format!(
            "  fallbacks: {} steps {:?}; correction priced at {:.3e} g/J",
            run.fallback_steps, run.fallbacks, run.charge_point.fuel_g_per_j
        ),
    ]
    .join("\n");
    Ok(SimulateOutcome {
        result: wrap(&json, s)?,
        trajectory_csv: rules::trajectory_csv(&run).into_bytes(),
        report,
        notes,
        run: Simulated::Rules(Box::new(run)),
    })
}

/// The settings of a run under a controller.
fn rule_settings(
    vehicle: &Vehicle,
    cycle: &Cycle,
    request: &SimulateRequest,
    t: &Toggles,
    controller: Value,
    ctx: &Context<'_>,
) -> Map<String, Value> {
    let mut s = model(&request.model_label(), t, false);
    s.insert("command".into(), "simulate".into());
    s.insert("vehicle".into(), vehicle.source().clone());
    s.insert("cycle".into(), cycle.source().clone());
    s.insert("controller".into(), controller);
    s.insert("repeat".into(), request.repeat.into());
    s.insert("engine_off".into(), request.engine_off.into());
    s.insert("best_effort".into(), request.best_effort.into());
    s.insert("program".into(), ctx.program().record());
    s
}
