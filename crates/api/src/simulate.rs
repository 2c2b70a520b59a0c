//! The options of `simulate` (a conventional car, or a hybrid under a controller) and of
//! `derive` (a controller from the DP optimum), with the CLI's defaults, checks and settings.

use crate::optimize::{model_toggles, Inputs};
use drivetrain::Toggles;
use serde_json::{json, Map, Value};

/// What a hybrid without a controller does, in the result's settings and the text output.
pub const NO_CONTROLLER: &str =
    "no controller, so battery idle: motor unused, no idle stop, no braking recovery";
/// The same for a car without battery.
pub const CONVENTIONAL: &str = "conventional car";

/// Everything `simulate` takes besides the vehicle, the cycle and the controller.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateOptions {
    /// The cycle this many times back to back, the SOC carried over.
    pub repeat: usize,
    /// Thesis model of the hybrid's losses and modes.
    pub model: String,
    /// Engine off in motor-only and braking modes.
    pub engine_off: bool,
    /// Deliver what the car can where it cannot follow the trace.
    pub best_effort: bool,
}

impl Default for SimulateOptions {
    fn default() -> Self {
        Self {
            repeat: 1,
            model: "V".into(),
            engine_off: false,
            best_effort: false,
        }
    }
}

impl SimulateOptions {
    /// Refuses the options that need a controller when there is none.
    pub fn check_without_controller(&self) -> Result<(), String> {
        if self.repeat != 1 || self.engine_off || self.best_effort {
            return Err(
                "--repeat, --engine-off and --best-effort need --controller (a hybrid under rules)"
                    .into(),
            );
        }
        Ok(())
    }

    /// Refuses a repeat count out of range (checked before the vehicle is loaded).
    pub fn check_repeat(&self) -> Result<(), String> {
        if self.repeat == 0 || self.repeat > 1000 {
            return Err(format!(
                "--repeat: must be in 1..=1000, got {}",
                self.repeat
            ));
        }
        Ok(())
    }

    /// The toggles and the run options of a hybrid under a controller.
    pub fn with_controller(&self) -> Result<(Toggles, rules::SimOptions), String> {
        let t = rule_toggles(&self.model, self.engine_off)?;
        let opts = rules::SimOptions {
            repeat: self.repeat,
            soc0: None,
            best_effort: self.best_effort,
        };
        Ok((t, opts))
    }

    /// The settings of a run under a controller (`controller` as [`controller_settings`]).
    pub fn settings(&self, t: &Toggles, controller: Value, inputs: &Inputs) -> Map<String, Value> {
        let mut s = crate::settings::model(&self.model, t, false);
        s.insert("command".into(), "simulate".into());
        s.insert("vehicle".into(), inputs.vehicle.clone());
        s.insert("cycle".into(), inputs.cycle.clone());
        s.insert("controller".into(), controller);
        s.insert("repeat".into(), self.repeat.into());
        s.insert("engine_off".into(), self.engine_off.into());
        s.insert("best_effort".into(), self.best_effort.into());
        s.insert("program".into(), inputs.program.clone());
        s
    }
}

/// The settings of a run without controller (`how`: [`NO_CONTROLLER`] or [`CONVENTIONAL`]).
pub fn conventional_settings(how: &str, inputs: &Inputs) -> Map<String, Value> {
    let mut s = crate::settings::model("VII", &Toggles::CONVENTIONAL, false);
    s.insert("command".into(), "simulate".into());
    s.insert("vehicle".into(), inputs.vehicle.clone());
    s.insert("cycle".into(), inputs.cycle.clone());
    s.insert("controller".into(), Value::Null);
    s.insert("mode".into(), how.into());
    s.insert("program".into(), inputs.program.clone());
    s
}

/// The toggles of a controller's run: a thesis model, not VI, plus `--engine-off`.
pub fn rule_toggles(model: &str, engine_off: bool) -> Result<Toggles, String> {
    let mut t = model_toggles(model)?;
    if t.constant_eta_s.is_some() {
        return Err("--model VI is for the optimiser (`optimize --model VI --eta-s X`)".into());
    }
    t.engine_off_unloaded |= engine_off;
    Ok(t)
}

/// A controller as given: a built-in name, or a file with its hash.
pub fn controller_settings(given: &str) -> Value {
    if rules::CONTROLLER_NAMES.contains(&given) {
        return json!({ "built_in": given });
    }
    match std::fs::read(given) {
        Ok(bytes) => json!({"file": given, "sha256": crate::settings::sha256(&bytes)}),
        Err(_) => json!({ "file": given }),
    }
}

/// Everything `derive` takes besides the vehicle and the cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct DeriveOptions {
    /// `torque-split`, `power-split`, `ecms` or `a-ecms`.
    pub kind: String,
    /// Thesis model of the DP optimum and the rules.
    pub model: String,
    /// Engine off in motor-only and braking modes.
    pub engine_off: bool,
    /// DP grid step (J).
    pub grid_j: f64,
}

impl Default for DeriveOptions {
    fn default() -> Self {
        Self {
            kind: "torque-split".into(),
            model: "V".into(),
            engine_off: false,
            grid_j: crate::optimize::GRID_J,
        }
    }
}

/// What `derive --kind` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeriveKind {
    /// Rules read off the DP optimum.
    Rules(rules::RuleKind),
    /// ECMS (`false`) or A-ECMS (`true`).
    Ecms(bool),
}

impl DeriveOptions {
    /// The kind (checked before the vehicle is loaded, as the CLI does).
    pub fn kind(&self) -> Result<DeriveKind, String> {
        match self.kind.trim().to_ascii_lowercase().replace('-', "_").as_str() {
            "ecms" => Ok(DeriveKind::Ecms(false)),
            "a_ecms" => Ok(DeriveKind::Ecms(true)),
            _ => self.kind.parse().map(DeriveKind::Rules).map_err(|_| {
                format!("--kind: unknown controller kind `{}` (known: torque-split, power-split, ecms, a-ecms)", self.kind)
            }),
        }
    }

    /// The toggles and the DP spec (checked after the vehicle and the cycle are loaded).
    pub fn spec(&self) -> Result<(Toggles, problem::Spec), String> {
        let t = rule_toggles(&self.model, self.engine_off)?;
        crate::optimize::check_grid_j(self.grid_j)?;
        let spec = problem::Spec {
            toggles: t,
            grid_j: self.grid_j,
            gear: problem::GearMode::Cycle,
            best_effort: false,
        };
        Ok((t, spec))
    }
}

/// A hybrid under `controller`, as `simulate` runs it: streamed
/// ([`rules::simulate_streamed`]), so a long trace or many repeats take no memory per step
/// beyond the SOC series and, when `csv` is asked for, the per-step CSV itself. Every
/// point is checked finite.
pub fn run_controller(
    car: &drivetrain::Powertrain,
    cycle: &cycles::Cycle,
    controller: &mut dyn rules::Controller,
    (t, opts): (&Toggles, &rules::SimOptions),
    csv: bool,
) -> Result<(rules::RuleRun, Option<Vec<u8>>), String> {
    let slots = car.layout(t, drivetrain::GearMode::Cycle).machine_slots();
    let mut rows = csv.then(|| rules::TrajectoryCsv::new(slots));
    let mut bad = None;
    let run = rules::simulate_streamed(car, cycle, controller, t, opts, &mut |r| {
        if bad.is_none() {
            bad = crate::checks::finite_point("simulate", r.k, r.point).err();
        }
        if let Some(w) = rows.as_mut() {
            w.push(&r);
        }
    })
    .map_err(|e| e.to_string())?;
    match bad {
        Some(e) => Err(e),
        None => Ok((run, rows.map(|w| w.finish().into_bytes()))),
    }
}

/// A car driven with its battery idle (a conventional car, or a hybrid without controller),
/// as `simulate` runs it: streamed, every point checked finite, the per-step CSV (its `soc`
/// cells empty) when `csv` is asked for.
pub fn run_conventional(
    car: &drivetrain::Powertrain,
    cycle: &cycles::Cycle,
    csv: bool,
) -> Result<(drivetrain::SimResult, Option<Vec<u8>>), String> {
    let t = Toggles::CONVENTIONAL;
    let slots = car.layout(&t, drivetrain::GearMode::Cycle).machine_slots();
    let mut rows = csv.then(|| format!("{}\n", drivetrain::trajectory_header(slots)));
    let mut bad = None;
    let res = drivetrain::simulate_conventional_with(car, cycle, &t, &mut |k, p| {
        if bad.is_none() {
            bad = crate::checks::finite_point("simulate", k, p).err();
        }
        if let Some(out) = rows.as_mut() {
            let v = cycle.step(k).speed_m_s;
            out.push_str(&drivetrain::trajectory_row(
                k,
                v,
                p,
                p.mode.name(),
                None,
                slots,
            ));
            out.push('\n');
        }
    })
    .map_err(|e| e.to_string())?;
    match bad {
        Some(e) => Err(e),
        None => Ok((res, rows.map(String::into_bytes))),
    }
}

/// The columns of the per-step CSV of a run of `car` (a controller's run has two more).
fn csv_columns(car: &drivetrain::Powertrain, t: &Toggles) -> usize {
    let slots = car.layout(t, drivetrain::GearMode::Cycle).machine_slots();
    drivetrain::trajectory_header(slots).split(',').count() + 2
}

/// The size of a `simulate` run of `car` on `cycle` repeated `repeat` times (with the
/// per-step CSV when `csv`); a run longer than a trace may be, or past the memory limit, is
/// refused here, before it starts.
pub fn check_run(
    car: &drivetrain::Powertrain,
    cycle: &cycles::Cycle,
    (t, repeat): (&Toggles, usize),
    csv: bool,
) -> Result<rules::RunSize, String> {
    let steps = rules::steps_driven(cycle, repeat).map_err(|e| e.to_string())?;
    refuse_past_limit(rules::streamed_size(
        steps,
        csv.then(|| csv_columns(car, t)),
    ))
}

/// The size of a PMP run (`optimize --method pmp`) of `car` on `cycle`, refused past the
/// memory limit.
pub fn check_pmp(
    car: &drivetrain::Powertrain,
    cycle: &cycles::Cycle,
    t: &Toggles,
    csv: bool,
) -> Result<rules::RunSize, String> {
    let steps = rules::steps_driven(cycle, 1).map_err(|e| e.to_string())?;
    refuse_past_limit(rules::pmp_size(steps, csv.then(|| csv_columns(car, t))))
}

fn refuse_past_limit(size: rules::RunSize) -> Result<rules::RunSize, String> {
    if size.bytes > problem::MAX_GRID_BYTES {
        return Err(format!(
            "this run needs {:.1} GB ({} steps; at most {:.0} GB is allowed): a shorter \
             trace or fewer repeats",
            size.bytes / 1e9,
            size.steps,
            problem::MAX_GRID_BYTES / 1e9
        ));
    }
    Ok(size)
}

/// What a run that takes long or much memory will need, said up front (as for a DP grid).
pub fn run_note(size: &rules::RunSize) -> Option<String> {
    (size.bytes > 500e6 || size.seconds > 10.0).then(|| {
        format!(
            "{} steps: needs up to {:.2} GB and roughly {}",
            size.steps,
            size.bytes / 1e9,
            crate::optimize::duration(size.seconds)
        )
    })
}
