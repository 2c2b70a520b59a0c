//! `derive`: an online controller from the DP optimum of a training cycle: rules read off the
//! optimum (torque split, power split), or ECMS / A-ECMS priced by the DP's costate, with the
//! report comparing it with the DP.

use crate::checks::finite;
use crate::optimize::{plan, DpOptions, DpRun, Method, OptimizeRequest, Plan};
use crate::{defaults, Context, Controller, Cycle, Error, Model, Note, Result, Toggles, Vehicle};
use std::fmt;
use std::str::FromStr;

/// What `derive --kind` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DeriveKind {
    /// Regions on the torque at the gearbox input, read off the DP optimum.
    #[default]
    TorqueSplit,
    /// Regions on the vehicle's power demand.
    PowerSplit,
    /// ECMS, its equivalence factor the DP costate.
    Ecms,
    /// Adaptive ECMS starting from the DP costate.
    AEcms,
}

impl FromStr for DeriveKind {
    type Err = Error;
    /// `torque-split`, `power-split`, `ecms` or `a-ecms` (any case, `_` for `-`).
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().replace('-', "_").as_str() {
            "ecms" => Ok(DeriveKind::Ecms),
            "a_ecms" => Ok(DeriveKind::AEcms),
            "torque_split" => Ok(DeriveKind::TorqueSplit),
            "power_split" => Ok(DeriveKind::PowerSplit),
            _ => Err(Error::Option(format!(
                "--kind: unknown controller kind `{s}` (known: torque-split, power-split, ecms, a-ecms)"
            ))),
        }
    }
}

impl fmt::Display for DeriveKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DeriveKind::TorqueSplit => "torque-split",
            DeriveKind::PowerSplit => "power-split",
            DeriveKind::Ecms => "ecms",
            DeriveKind::AEcms => "a-ecms",
        })
    }
}

/// What `derive` takes besides the vehicle and the training cycle; `Default` is the CLI's.
#[derive(Debug, Clone, PartialEq)]
pub struct DeriveRequest {
    /// Which controller.
    pub kind: DeriveKind,
    /// The thesis model of the DP optimum and the controller (not VI).
    pub model: Model,
    /// How the DP result names the model; `None`: its name.
    pub label: Option<String>,
    /// The engine off in motor-only and braking modes.
    pub engine_off: bool,
    /// The DP's grid step (J).
    pub grid_j: f64,
}

impl Default for DeriveRequest {
    fn default() -> Self {
        Self {
            kind: DeriveKind::TorqueSplit,
            model: Model::V,
            label: None,
            engine_off: false,
            grid_j: defaults::GRID_J,
        }
    }
}

impl DeriveRequest {
    /// The DP the controller is derived from.
    pub fn dp_request(&self) -> OptimizeRequest {
        OptimizeRequest {
            model: self.model,
            label: self.label.clone(),
            engine_off: self.engine_off,
            method: Method::Dp(DpOptions {
                grid_j: self.grid_j,
                ..DpOptions::default()
            }),
            ..OptimizeRequest::default()
        }
    }

    /// Refuses model VI and a grid step below 1 J.
    pub fn check(&self) -> Result<()> {
        if matches!(self.model, Model::VI { .. }) {
            return Err(Error::Option(
                "--model VI is for the optimiser (`optimize --model VI --eta-s X`)".into(),
            ));
        }
        crate::optimize::check_grid_j(self.grid_j)
    }
}

/// `derive`'s options as a command line or a keyword call gives them; `Default` is the CLI's.
#[derive(Debug, Clone, PartialEq)]
pub struct DeriveFlags {
    /// `--kind`.
    pub kind: String,
    /// `--model`.
    pub model: String,
    /// `--engine-off`.
    pub engine_off: bool,
    /// `--grid-j`.
    pub grid_j: f64,
}

impl Default for DeriveFlags {
    fn default() -> Self {
        Self {
            kind: defaults::DERIVE_KIND.into(),
            model: defaults::MODEL.into(),
            engine_off: false,
            grid_j: defaults::GRID_J,
        }
    }
}

impl DeriveFlags {
    /// The kind (the CLI checks it before it reads the vehicle).
    pub fn kind(&self) -> Result<DeriveKind> {
        self.kind.parse()
    }

    /// The typed request: the kind, then the model and the grid step (the CLI checks
    /// these after reading the vehicle and the cycle).
    pub fn request(&self) -> Result<DeriveRequest> {
        let kind = self.kind()?;
        let model = Model::parse_for_rules(&self.model)?;
        crate::optimize::check_grid_j(self.grid_j)?;
        Ok(DeriveRequest {
            kind,
            model,
            label: Some(self.model.clone()),
            engine_off: self.engine_off,
            grid_j: self.grid_j,
        })
    }
}

/// A derived controller: what `--out` writes and what the CLI prints.
#[derive(Debug, Clone)]
pub struct DeriveOutcome {
    /// The controller.
    pub controller: Controller,
    /// Its JSON, pretty (what `--out` writes).
    pub controller_json: String,
    /// The report: the rules read off the DP, or for ECMS the DP's fuel, s and the
    /// controller's run on the training cycle against the DP.
    pub report: String,
    /// What is said besides (what a big grid needs).
    pub notes: Vec<Note>,
}

/// The DP of `request` on `vehicle` and `cycle`, planned (its grid sized, a big one's note
/// said) before it runs; then [`derive_from`].
pub fn derive_plan<'a>(
    vehicle: &'a Vehicle,
    cycle: &'a Cycle,
    dp: &'a OptimizeRequest,
) -> Result<Plan<'a>> {
    plan(vehicle, cycle, dp)
}

/// A controller of `request.kind` from the DP optimum on the training cycle.
pub fn derive(
    vehicle: &Vehicle,
    cycle: &Cycle,
    request: &DeriveRequest,
    ctx: &Context<'_>,
) -> Result<DeriveOutcome> {
    request.check()?;
    let dp_request = request.dp_request();
    let p = derive_plan(vehicle, cycle, &dp_request)?;
    let notes = p.notes().to_vec();
    let solved = p.run(ctx)?.solved;
    let crate::Solved::Dp(dp) = solved else {
        return Err(Error::Internal(
            "derive: the DP gave no one-state run".into(),
        ));
    };
    let t = request.dp_request().toggles();
    let mut out = derive_from(vehicle, cycle, request.kind, &t, &dp)?;
    out.notes = notes;
    Ok(out)
}

/// A controller of `kind` from `dp`, the DP optimum of `cycle` (the training cycle) under the
/// toggles `t` (the controller runs under them too).
pub fn derive_from(
    vehicle: &Vehicle,
    cycle: &Cycle,
    kind: DeriveKind,
    t: &Toggles,
    dp: &DpRun,
) -> Result<DeriveOutcome> {
    let (controller, report) = match kind {
        DeriveKind::TorqueSplit | DeriveKind::PowerSplit => {
            crate::derive_rules_on(vehicle.powertrain(), cycle.trace(), kind, t, dp)?
        }
        DeriveKind::Ecms => return ecms(vehicle, t, dp, false),
        DeriveKind::AEcms => return ecms(vehicle, t, dp, true),
    };
    Ok(DeriveOutcome {
        controller_json: controller.to_json()?,
        controller,
        report,
        notes: Vec::new(),
    })
}

/// The ECMS (or A-ECMS, `adaptive`) controller priced by the DP optimum `dp`, and the
/// report: the DP's fuel, s, and the controller's run on the training cycle against the DP.
fn ecms(vehicle: &Vehicle, t: &Toggles, dp: &DpRun, adaptive: bool) -> Result<DeriveOutcome> {
    let car = vehicle.powertrain();
    let s = rules::equivalence_from_dp(&dp.0)?;
    let mut controller = if adaptive {
        Controller::a_ecms(s)
    } else {
        Controller::ecms(s)
    };
    let layout = car.layout(t, drivetrain::GearMode::Cycle);
    let prep = rules::Prepared::new(car, layout.as_ref(), dp.trace(), &Default::default())?;
    let run = prep.run(controller.0.as_mut())?;
    let same = rules::dp_fuel_by_end_soc(&dp.0).and_then(|d| d.at(run.soc_end))?;
    let r = dp.result();
    let dp_g = r.fuel_g;
    let lines = [
        format!(
            "  DP        fuel {dp_g:.1} g ({:.3} l/100 km)",
            r.fuel_l_per_100km
        ),
        format!(
            "  s         {s:.4e} g/J: the DP costate (marginal price of stored energy, central difference over ±{} SOC)",
            rules::COSTATE_DELTA_SOC
        ),
        format!(
            "  {}    fuel {:.1} g ({:.3} l/100 km), SOC-corrected {:.1} g ({:+.2} % vs DP), dSOC {:+.4} ({:+.2} % vs the DP ending there, {same:.1} g)",
            if adaptive { "a_ecms" } else { "ecms  " },
            run.fuel_g,
            run.fuel_l_per_100km,
            run.fuel_corrected_g,
            (run.fuel_corrected_g / dp_g - 1.0) * 100.0,
            run.delta_soc,
            (run.fuel_g / same - 1.0) * 100.0
        ),
        format!("  {}", controller.describe()),
    ];
    finite("derive", &controller.0)?;
    Ok(DeriveOutcome {
        controller_json: controller.to_json()?,
        controller,
        report: lines.join("\n"),
        notes: Vec::new(),
    })
}
