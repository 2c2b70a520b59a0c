//! The options of `optimize` (DP, DP with mode states, PMP) with the CLI's defaults, their
//! checks, and the `settings` of each result. Messages name the CLI's flags (`--grid-j`), the
//! Python package's keyword arguments being the same names in snake case.

use drivetrain::Toggles;
use problem::{EngineState, GearMode, GearState, ModeSpec, Spec};
use serde_json::{json, Map, Value};

/// Default upper end of the PMP costate bracket (g/J): 14 times the IMA's DP costate
/// (7.0·10⁻⁵ g/J on NEDC and FTP-75), far above any charge-sustaining price.
pub const S_MAX_G_PER_J: f64 = 1e-3;
/// Default |ΔSOC| the PMP shooting accepts.
pub const SOC_TOL: f64 = 0.002;
/// The default DP grid step (J).
pub const GRID_J: f64 = 100.0;

/// Everything `optimize` takes besides the vehicle and the cycle; `Default` is the CLI's.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// Thesis model, I–XI.
    pub model: String,
    /// Constant battery + motor efficiency (model VI only).
    pub eta_s: Option<f64>,
    /// Energy grid step (J).
    pub grid_j: f64,
    /// `cycle` or `optimal`.
    pub gear: String,
    /// `ool` or `optimal`.
    pub engine_speed: String,
    /// Engine off in motor-only and braking modes.
    pub engine_off: bool,
    /// Toggle overrides, `NAME=on|off`.
    pub set: Vec<String>,
    /// Drive steps beyond the car at its most instead of failing.
    pub best_effort: bool,
    /// Engine and gear as DP states.
    pub modes: ModeOptions,
    /// `dp` or `pmp`.
    pub method: String,
    /// PMP: |ΔSOC| accepted.
    pub soc_tol: Option<f64>,
    /// PMP: upper end of the costate bracket (g/J).
    pub s_max_g_per_j: Option<f64>,
    /// A cost matrix export is asked for (the CLI's `--export-cost-matrix`).
    pub export_cost_matrix: bool,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        Self {
            model: "V".into(),
            eta_s: None,
            grid_j: GRID_J,
            gear: "cycle".into(),
            engine_speed: "ool".into(),
            engine_off: false,
            set: Vec::new(),
            best_effort: false,
            modes: ModeOptions::default(),
            method: "dp".into(),
            soc_tol: None,
            s_max_g_per_j: None,
            export_cost_matrix: false,
        }
    }
}

/// The engine and gear as DP states (beyond the thesis); `None` takes the default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModeOptions {
    /// Carry the engine's on/off state.
    pub engine_state: bool,
    /// Cost of an engine start (g); default 10 s of idle fuel.
    pub start_cost_g: Option<f64>,
    /// Least on time (steps).
    pub min_on_s: Option<usize>,
    /// Least off time (steps).
    pub min_off_s: Option<usize>,
    /// Carry the gear.
    pub gear_state: bool,
    /// Cost of a shift (g); default 0.5.
    pub shift_cost_g: Option<f64>,
    /// Shifts of at most one gear per step.
    pub adjacent_shifts: bool,
}

impl ModeOptions {
    /// Whether any state beyond the battery energy is asked for.
    pub fn active(&self) -> bool {
        self.engine_state || self.gear_state
    }

    /// The mode spec, with the engine-start default of `car`.
    pub fn spec(&self, car: &drivetrain::Powertrain) -> ModeSpec {
        let idle = car.engine().idle_fuel_g_s;
        ModeSpec {
            engine: self.engine_state.then(|| EngineState {
                start_cost_g: self
                    .start_cost_g
                    .unwrap_or(problem::DEFAULT_START_IDLE_S * idle),
                min_on_steps: self.min_on_s.unwrap_or(1).max(1),
                min_off_steps: self.min_off_s.unwrap_or(1).max(1),
            }),
            gear: self.gear_state.then(|| GearState {
                shift_cost_g: self.shift_cost_g.unwrap_or(problem::DEFAULT_SHIFT_COST_G),
                adjacent_only: self.adjacent_shifts,
            }),
        }
    }
}

/// Which method `method` names; the other method's options are errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Dynamic programming on the energy grid.
    Dp,
    /// Pontryagin's minimum principle.
    Pmp,
}

impl OptimizeOptions {
    /// The method, or the error for an unknown one or for PMP options given to the DP.
    pub fn method(&self) -> Result<Method, String> {
        match self.method.trim().to_ascii_lowercase().as_str() {
            "dp" => {
                if self.soc_tol.is_some() || self.s_max_g_per_j.is_some() {
                    return Err("--soc-tol and --s-max-g-per-j apply only to --method pmp".into());
                }
                Ok(Method::Dp)
            }
            "pmp" => Ok(Method::Pmp),
            m => Err(format!("--method: must be `dp` or `pmp`, got `{m}`")),
        }
    }

    /// The problem spec the options describe; every nonsensical value is an error.
    pub fn spec(&self) -> Result<Spec, String> {
        let mut t = model_toggles(&self.model)?;
        let is_vi = self.model.trim().eq_ignore_ascii_case("VI");
        match (self.eta_s, is_vi) {
            (Some(e), true) => {
                if !(0.0..=1.0).contains(&e) {
                    return Err(format!(
                        "--eta-s: must be in [0, 1], got {}",
                        interp::Shown(e)
                    ));
                }
                t.constant_eta_s = Some(e);
            }
            (Some(_), false) => return Err("--eta-s only applies to --model VI".to_string()),
            (None, true) => {
                return Err(
                    "--model VI needs --eta-s (a constant battery + motor efficiency in [0, 1])"
                        .to_string(),
                )
            }
            (None, false) => {}
        }
        if self.engine_off {
            t.engine_off_unloaded = true;
        }
        apply_set(&mut t, &self.set, self.engine_off)?;
        check_grid_j(self.grid_j)?;
        let gear = match self.gear.as_str() {
            "cycle" => GearMode::Cycle,
            "optimal" => GearMode::Optimal,
            g => return Err(format!("--gear: must be `cycle` or `optimal`, got `{g}`")),
        };
        t.engine_speed = match self.engine_speed.as_str() {
            "ool" => drivetrain::EngineSpeed::Ool,
            "optimal" => drivetrain::EngineSpeed::Optimal,
            e => {
                return Err(format!(
                    "--engine-speed: must be `ool` or `optimal`, got `{e}`"
                ))
            }
        };
        Ok(Spec {
            toggles: t,
            grid_j: self.grid_j,
            gear,
            best_effort: self.best_effort,
        })
    }

    /// The label of the result's `model` field.
    pub fn label(&self, spec: &Spec) -> String {
        match spec.toggles.constant_eta_s {
            Some(e) => format!("VI (eta_s = {e})"),
            None => self.model.clone(),
        }
    }

    /// PMP's `(soc_tol, s_max_g_per_j)`, after refusing the DP's options.
    pub fn pmp_params(&self) -> Result<(f64, f64), String> {
        self.refuse_dp_options()?;
        let soc_tol = self.soc_tol.unwrap_or(SOC_TOL);
        if !(soc_tol.is_finite() && (1e-6..=0.1).contains(&soc_tol)) {
            return Err(format!(
                "--soc-tol: must be in [1e-6, 0.1], got {}",
                interp::Shown(soc_tol)
            ));
        }
        let s_max = self.s_max_g_per_j.unwrap_or(S_MAX_G_PER_J);
        if !(s_max.is_finite() && s_max > 0.0 && s_max <= 1e-2) {
            return Err(format!(
                "--s-max-g-per-j: must be in (0, 0.01] g/J, got {}",
                interp::Shown(s_max)
            ));
        }
        Ok((soc_tol, s_max))
    }

    /// The DP options PMP has no use for, named in the error.
    fn refuse_dp_options(&self) -> Result<(), String> {
        let mut bad = Vec::new();
        if self.grid_j != GRID_J {
            bad.push("--grid-j (PMP has no energy grid: it tries 41 machine powers per step)");
        }
        if self.export_cost_matrix {
            bad.push("--export-cost-matrix (PMP builds no cost matrix)");
        }
        if self.gear.trim() != "cycle" {
            bad.push("--gear (PMP drives the cycle's prescribed gears, as the controllers do)");
        }
        if self.modes.active() {
            bad.push("--engine-state / --gear-state (states of the DP's grid)");
        }
        if self.eta_s.is_some() || self.model.trim().eq_ignore_ascii_case("VI") {
            bad.push("--model VI / --eta-s (a constant η_s is the DP's model only)");
        }
        if bad.is_empty() {
            Ok(())
        } else {
            Err(format!("--method pmp: does not apply: {}", bad.join("; ")))
        }
    }

    /// The settings of a one-state DP result.
    pub fn dp_settings(
        &self,
        spec: &Spec,
        grid: &problem::GridInfo,
        inputs: &Inputs,
    ) -> Map<String, Value> {
        let optimal = matches!(spec.gear, GearMode::Optimal);
        let mut s = crate::settings::model(&self.model, &spec.toggles, optimal);
        s.insert("command".into(), "optimize".into());
        s.insert("vehicle".into(), inputs.vehicle.clone());
        s.insert("cycle".into(), inputs.cycle.clone());
        s.insert("gear".into(), self.gear.clone().into());
        s.insert("grid_j".into(), self.grid_j.into());
        s.insert("eta_s".into(), json!(self.eta_s));
        s.insert("engine_off".into(), self.engine_off.into());
        s.insert("set".into(), json!(self.set));
        s.insert("grid".into(), json!(grid));
        s.insert("program".into(), inputs.program.clone());
        s
    }

    /// The settings of a DP result with mode states (`spec` after the gear state set the
    /// gears optimal).
    pub fn modes_settings(
        &self,
        spec: &Spec,
        mspec: &ModeSpec,
        grid: &problem::GridInfo,
        inputs: &Inputs,
    ) -> Map<String, Value> {
        let optimal = matches!(spec.gear, GearMode::Optimal);
        let mut s = crate::settings::model(&self.model, &spec.toggles, optimal);
        s.insert("command".into(), "optimize".into());
        s.insert("vehicle".into(), inputs.vehicle.clone());
        s.insert("cycle".into(), inputs.cycle.clone());
        s.insert(
            "gear".into(),
            if optimal { "optimal" } else { "cycle" }.into(),
        );
        s.insert("grid_j".into(), self.grid_j.into());
        s.insert("eta_s".into(), json!(self.eta_s));
        s.insert("engine_off".into(), self.engine_off.into());
        s.insert("set".into(), json!(self.set));
        s.insert("best_effort".into(), self.best_effort.into());
        s.insert("states".into(), json!(mspec));
        s.insert("grid".into(), json!(grid));
        s.insert("program".into(), inputs.program.clone());
        s
    }

    /// The settings of a PMP result.
    pub fn pmp_settings(
        &self,
        t: &Toggles,
        soc_tol: f64,
        s_max: f64,
        inputs: &Inputs,
    ) -> Map<String, Value> {
        let mut s = crate::settings::model(&self.model, t, false);
        s.insert("command".into(), "optimize".into());
        s.insert("method".into(), "pmp".into());
        s.insert("vehicle".into(), inputs.vehicle.clone());
        s.insert("cycle".into(), inputs.cycle.clone());
        s.insert("engine_off".into(), self.engine_off.into());
        s.insert("set".into(), json!(self.set));
        s.insert("best_effort".into(), self.best_effort.into());
        s.insert("soc_tol".into(), soc_tol.into());
        s.insert("s_max_g_per_j".into(), s_max.into());
        s.insert("candidates_per_step".into(), rules::CANDIDATES.into());
        s.insert("program".into(), inputs.program.clone());
        s
    }
}

/// What a result's settings say about where its inputs came from and what computed it.
#[derive(Debug, Clone, PartialEq)]
pub struct Inputs {
    /// The vehicle ([`crate::settings::vehicle`] for one given by name or path).
    pub vehicle: Value,
    /// The cycle ([`crate::settings::cycle`]).
    pub cycle: Value,
    /// The program ([`crate::settings::program`] for the CLI).
    pub program: Value,
}

impl Inputs {
    /// A vehicle and a cycle as the CLI takes them (name or path), computed by the CLI.
    pub fn given(vehicle: &str, cycle: &str) -> Self {
        Self {
            vehicle: crate::settings::vehicle(vehicle),
            cycle: crate::settings::cycle(cycle),
            program: crate::settings::program(),
        }
    }
}

/// The toggles of a thesis model, or the error listing the known ones.
pub fn model_toggles(model: &str) -> Result<Toggles, String> {
    Toggles::model(model).ok_or_else(|| {
        format!(
            "--model: unknown model `{model}` (known: {})",
            Toggles::MODELS.join(", ")
        )
    })
}

/// Applies `NAME=on|off` overrides; a toggle given both ways, or against `--engine-off`, is
/// an error.
fn apply_set(t: &mut Toggles, set: &[String], engine_off: bool) -> Result<(), String> {
    let mut seen: Vec<(&str, bool)> = Vec::new();
    for s in set {
        let (name, val) = s
            .split_once('=')
            .ok_or_else(|| format!("--set {s}: expected NAME=on|off"))?;
        let on = match val {
            "on" | "true" => true,
            "off" | "false" => false,
            _ => return Err(format!("--set {s}: value must be on or off")),
        };
        if engine_off && name == "engine_off_unloaded" && !on {
            return Err(format!(
                "--set {s} contradicts --engine-off (which sets engine_off_unloaded=on)"
            ));
        }
        if let Some((_, before)) = seen.iter().find(|(n, _)| *n == name) {
            if *before != on {
                return Err(format!("--set {name} is given both on and off"));
            }
        }
        seen.push((name, on));
        let field = match name {
            "battery_efficiency" => &mut t.battery_efficiency,
            "motor_efficiency" => &mut t.motor_efficiency,
            "engine_drag" => &mut t.engine_drag,
            "auxiliaries" => &mut t.auxiliaries,
            "idle_stop" => &mut t.idle_stop,
            "ber" => &mut t.ber,
            "charging" => &mut t.charging,
            "engine_off_unloaded" => &mut t.engine_off_unloaded,
            "transmission_losses" => &mut t.transmission_losses,
            "clutch_slip" => &mut t.clutch_slip,
            _ => return Err(format!("--set {s}: unknown toggle `{name}`")),
        };
        *field = on;
    }
    Ok(())
}

/// Refuses a `--grid-j` below 1 J or not a number.
pub fn check_grid_j(grid_j: f64) -> Result<(), String> {
    if !(grid_j.is_finite() && grid_j >= 1.0) {
        return Err(format!(
            "--grid-j: must be a number >= 1, got {}",
            interp::Shown(grid_j)
        ));
    }
    Ok(())
}

/// Refuses the options that mean nothing for the vehicle's layout.
pub fn check_freedoms(car: &drivetrain::Powertrain, spec: &Spec) -> Result<(), String> {
    let free = car.layout(&spec.toggles, spec.gear).freedoms();
    if spec.gear == GearMode::Optimal && !free.gears {
        return Err(format!(
            "--gear optimal: {} has no stepped gearbox to choose gears in",
            car.name()
        ));
    }
    if spec.toggles.engine_speed == drivetrain::EngineSpeed::Optimal && !free.engine_speed {
        return Err(format!(
            "--engine-speed optimal: {}'s engine speed follows the road speed (only a power split leaves it free)",
            car.name()
        ));
    }
    Ok(())
}

/// The grid's size; one past the limit is refused here, before anything is allocated.
pub fn check_grid(
    car: &drivetrain::Powertrain,
    cycle: &cycles::Cycle,
    spec: &Spec,
) -> Result<problem::GridSize, String> {
    problem::grid_size(car, cycle, spec)
        .and_then(problem::refuse_too_big)
        .map_err(|e| e.to_string())
}

/// The size of a run with engine and gear states (their modes and counters counted); one
/// past the limit, or with settings that make no sense, is refused here.
pub fn check_modes_grid(
    car: &drivetrain::Powertrain,
    cycle: &cycles::Cycle,
    spec: &Spec,
    mspec: &problem::ModeSpec,
) -> Result<problem::GridSize, String> {
    problem::mode_grid_size(car, cycle, spec, mspec).map_err(|e| e.to_string())
}

/// The PMP result as JSON: the run, then what the shooting found.
pub fn pmp_json(found: &rules::PmpRun, converged: bool, seconds: f64) -> Result<Value, String> {
    let mut json = crate::checks::finite("optimize --method pmp", &found.run)?;
    if let Value::Object(o) = &mut json {
        o.insert("method".into(), "pmp".into());
        o.insert("costate_g_per_j".into(), found.equivalence_g_per_j.into());
        o.insert("iterations".into(), found.iterations.into());
        o.insert("converged".into(), converged.into());
        o.insert("seconds".into(), seconds.into());
    }
    Ok(json)
}

/// The warning of a PMP run whose shooting ended off the start SOC.
pub fn pmp_unconverged(delta_soc: f64, soc_tol: f64, s_max: f64) -> String {
    format!(
        "PMP: no costate in [0, {s_max:e}] g/J ends within {soc_tol} of the start SOC; the nearest run ends {delta_soc:+.4} off (the final SOC jumps across the target on the discrete candidates, or the bracket is too narrow)"
    )
}

/// Says so when the grid cannot hold the battery's start SOC exactly and the DP ran from
/// (and back to) the nearest node instead.
pub fn soc_snap_note(car: &drivetrain::Powertrain, r: &problem::DpResult) -> Option<String> {
    let b = car.battery()?;
    ((r.soc_start - b.soc_initial).abs() > 1e-9).then(|| {
        format!(
            "SOC {} is not on the {} J grid; the DP starts and ends at the nearest \
             node, SOC {:.4} (a grid_j that divides the SOC window's energy avoids this)",
            b.soc_initial, r.grid.step_j, r.soc_start
        )
    })
}

/// What a grid that takes long or much memory will need, said up front.
pub fn grid_note(size: &problem::GridSize) -> Option<String> {
    (size.bytes > 500e6 || size.seconds > 10.0).then(|| {
        format!(
            "{}: needs up to {:.2} GB and roughly {}",
            size.shape(),
            size.bytes / 1e9,
            duration(size.seconds)
        )
    })
}

/// A rough duration in words: `40 s`, `13 min`.
pub fn duration(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else {
        format!("{:.0} min", seconds / 60.0)
    }
}

/// Why `--export-cost-matrix` is refused with mode states.
pub const EXPORT_WITH_MODES: &str =
    "--export-cost-matrix writes the one-state matrix: not with --engine-state or --gear-state";

/// The cost matrix as JSON (what `--export-cost-matrix` writes): grid, controls and one row
/// per step (`null` = infeasible).
pub fn cost_matrix_json(p: &problem::EmsProblem) -> Result<Vec<u8>, String> {
    let rows: Vec<Vec<Option<f64>>> = (0..p.cost.n_steps())
        .map(|k| {
            p.cost
                .row(k)
                .iter()
                .map(|c| c.is_finite().then_some(*c))
                .collect()
        })
        .collect();
    let (x_end, _) = p.grid.end.range();
    let doc = json!({
        "n_x": p.grid.n_states,
        "x0": p.grid.x0,
        "x_end": x_end,
        "u_steps": p.grid.u_steps,
        "cost": rows,
    });
    serde_json::to_vec(&doc).map_err(|e| e.to_string())
}
