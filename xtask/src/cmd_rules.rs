//! `simulate` (conventional or rule-based) and `derive` (rules from the DP optimum).

use crate::output::{check_files, load_vehicle, paths_of, program, write_atomic};
use clap::Args;
use hybrid_ems::{defaults, Context, ControllerChoice, Cycle, DeriveFlags, SimulateFlags};
use std::path::PathBuf;

/// Options of `simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Preset name or vehicle JSON file.
    #[arg(long)]
    pub vehicle: String,
    /// Built-in cycle name or trace file.
    #[arg(long)]
    pub cycle: String,
    /// Rule-based controller for a hybrid: power-split, torque-split, power-split-cs,
    /// torque-split-cs, honda-ima, or a controller JSON file (e.g. from `derive`).
    #[arg(long)]
    pub controller: Option<String>,
    /// The preview (s) of a `horizon_dp` controller, in place of its file's `horizon_s`.
    #[arg(long)]
    pub horizon_s: Option<f64>,
    /// Drive the cycle this many times back to back, the SOC carried over.
    #[arg(long, default_value_t = defaults::REPEAT)]
    pub repeat: usize,
    /// Thesis model for the hybrid's losses and modes (I, ..., V, VII, ..., XI; what each
    /// is: `cargo xtask optimize --help`).
    #[arg(long, default_value = defaults::MODEL)]
    pub model: String,
    /// Switch the engine off in motor-only and braking modes (thesis §6.3).
    #[arg(long)]
    pub engine_off: bool,
    /// Override one toggle of the model (of model VII without a controller): NAME=on|off
    /// (battery_efficiency, motor_efficiency, engine_drag, auxiliaries, idle_stop, ber,
    /// charging, engine_off_unloaded, transmission_losses, clutch_slip,
    /// braking_drives_auxiliaries: off, a car without battery fuels its auxiliaries while
    /// braking as FASTSim does).
    #[arg(long = "set", value_name = "NAME=on|off")]
    pub set: Vec<String>,
    /// Where the car cannot follow the trace, deliver what it can and report the shortfall.
    #[arg(long)]
    pub best_effort: bool,
    /// Print only the result, as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the per-step trajectory as CSV.
    #[arg(long)]
    pub trajectory: Option<PathBuf>,
}

impl SimulateArgs {
    /// The options as `hybrid_ems` takes them from a command line.
    fn flags(&self) -> SimulateFlags {
        SimulateFlags {
            controller: self.controller.clone().map(ControllerChoice::Named),
            repeat: self.repeat,
            model: self.model.clone(),
            engine_off: self.engine_off,
            set: self.set.clone(),
            best_effort: self.best_effort,
            horizon_s: self.horizon_s,
            trajectory: self.trajectory.is_some(),
        }
    }
}

pub fn simulate(a: &SimulateArgs) -> Result<(), String> {
    let inputs = [
        hybrid_ems::vehicle_inputs("--vehicle", &a.vehicle),
        hybrid_ems::cycle_inputs("--cycle", &a.cycle),
        a.controller
            .as_deref()
            .map(|c| hybrid_ems::controller_inputs("--controller", c))
            .unwrap_or_default(),
    ];
    check_files(
        paths_of(&inputs),
        &[("--trajectory", a.trajectory.as_deref())],
    )?;
    let flags = a.flags();
    flags.check_early().map_err(|e| e.to_string())?;
    let vehicle = load_vehicle(&a.vehicle)?;
    let cycle = Cycle::load(&a.cycle).map_err(|e| e.to_string())?;
    let request = flags.request().map_err(|e| e.to_string())?;
    let plan = hybrid_ems::simulate_plan(&vehicle, &cycle, &request).map_err(|e| e.to_string())?;
    // What a long run will need is said before it starts, whatever the output.
    for note in plan.notes() {
        eprintln!("{note}");
    }
    let n_plan = plan.notes().len();
    let out = plan
        .run(&Context::new(program()))
        .map_err(|e| e.to_string())?;
    if let (Some(path), Some(rows)) = (&a.trajectory, &out.trajectory_csv) {
        write_atomic(path, rows)?;
    }
    if a.json {
        for note in &out.notes[n_plan..] {
            eprintln!("{note}");
        }
        say!(
            "{}",
            serde_json::to_string_pretty(&out.result).map_err(|e| e.to_string())?
        );
    } else {
        say!("{}", out.report);
    }
    Ok(())
}

/// Options of `derive`.
#[derive(Debug, Args)]
pub struct DeriveArgs {
    /// Preset name or vehicle JSON file.
    #[arg(long, default_value = defaults::VEHICLE)]
    pub vehicle: String,
    /// Training cycle.
    #[arg(long, default_value = defaults::CYCLE)]
    pub cycle: String,
    /// `torque-split` or `power-split` (rules read off the DP optimum), or `ecms` or
    /// `a-ecms` (the equivalence factor s, s₀ for A-ECMS, set to the DP costate: its
    /// marginal price of stored energy on the training cycle).
    #[arg(long, default_value = defaults::DERIVE_KIND)]
    pub kind: String,
    /// Thesis model the DP optimum and the rules use.
    #[arg(long, default_value = defaults::MODEL)]
    pub model: String,
    /// Switch the engine off in motor-only and braking modes (thesis §6.3).
    #[arg(long)]
    pub engine_off: bool,
    /// DP grid step in J.
    #[arg(long, default_value_t = defaults::GRID_J)]
    pub grid_j: f64,
    /// Where to write the controller JSON.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl DeriveArgs {
    /// The options as `hybrid_ems` takes them from a command line.
    fn flags(&self) -> DeriveFlags {
        DeriveFlags {
            kind: self.kind.clone(),
            model: self.model.clone(),
            engine_off: self.engine_off,
            grid_j: self.grid_j,
        }
    }
}

pub fn derive(a: &DeriveArgs) -> Result<(), String> {
    let inputs = [
        hybrid_ems::vehicle_inputs("--vehicle", &a.vehicle),
        hybrid_ems::cycle_inputs("--cycle", &a.cycle),
    ];
    check_files(paths_of(&inputs), &[("--out", a.out.as_deref())])?;
    let flags = a.flags();
    flags.kind().map_err(|e| e.to_string())?;
    let vehicle = load_vehicle(&a.vehicle)?;
    let cycle = Cycle::load(&a.cycle).map_err(|e| e.to_string())?;
    let request = flags.request().map_err(|e| e.to_string())?;
    let dp = request.dp_request();
    let plan = hybrid_ems::derive_plan(&vehicle, &cycle, &dp).map_err(|e| e.to_string())?;
    for note in plan.notes() {
        eprintln!("{note}");
    }
    let ctx = Context::new(program());
    let solved = plan.run(&ctx).map_err(|e| e.to_string())?.solved;
    let Some(run) = solved.dp() else {
        return Err("derive: the DP gave no one-state run".into());
    };
    let d = hybrid_ems::derive_from(&vehicle, &cycle, request.kind, &dp.toggles(), run)
        .map_err(|e| e.to_string())?;
    say!("{}", d.report);
    if let Some(out) = &a.out {
        write_atomic(out, d.controller_json.as_bytes())?;
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}
