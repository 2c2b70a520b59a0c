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
