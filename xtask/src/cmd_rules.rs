//! `simulate` (conventional or rule-based) and `derive` (rules from the DP optimum).

use crate::cmd_basic::load;
use crate::output::write_atomic;
use clap::Args;
use drivetrain::Toggles;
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
    #[arg(long, default_value_t = 1)]
    pub repeat: usize,
    /// Thesis model for the hybrid's losses and modes (I, ..., V, VII, ..., XI; what each
    /// is: `cargo xtask optimize --help`).
    #[arg(long, default_value = "V")]
    pub model: String,
    /// Switch the engine off in motor-only and braking modes (thesis §6.3).
    #[arg(long)]
    pub engine_off: bool,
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
    /// The options as the shared layer (`api`) takes them.
    fn options(&self) -> api::SimulateOptions {
        api::SimulateOptions {
            repeat: self.repeat,
            model: self.model.clone(),
            engine_off: self.engine_off,
            best_effort: self.best_effort,
        }
    }
}

pub fn simulate(a: &SimulateArgs) -> Result<(), String> {
    let Some(name) = &a.controller else {
        if a.horizon_s.is_some() {
            return Err("--horizon-s sets a horizon_dp controller's preview: give the controller with --controller FILE.json".into());
        }
        a.options().check_without_controller()?;
        return crate::cmd_basic::simulate(&a.vehicle, &a.cycle, a.json, a.trajectory.as_deref());
    };
    a.options().check_repeat()?;
    let car = load(&a.vehicle)?;
    let cycle = cycles::resolve(&a.cycle).map_err(|e| e.to_string())?;
    let (t, opts) = a.options().with_controller()?;
    let mut controller = rules::controller_by_name_or_path(name).map_err(|e| e.to_string())?;
    if let Some(h) = a.horizon_s {
        controller.set_horizon_s(h).map_err(|e| e.to_string())?;
    }
    let run =
        rules::simulate(&car, &cycle, controller.as_mut(), &t, &opts).map_err(|e| e.to_string())?;
    crate::checks::finite_points("simulate", &run.points)?;
    let mut json = crate::checks::finite("simulate", &run)?;
    if let Some(path) = &a.trajectory {
        write_atomic(path, rules::trajectory_csv(&run).as_bytes())?;
    }
    let km = run.distance_km;
    if a.json {
        if let Some(note) = crate::checks::undefined_per_distance(&mut json, km) {
            eprintln!("note: {note}");
        }
        let inputs = api::optimize::Inputs::given(&a.vehicle, &a.cycle);
        let mut controller = api::simulate::controller_settings(name);
        if let (Some(h), Some(c)) = (a.horizon_s, controller.as_object_mut()) {
            c.insert("horizon_s".into(), h.into());
        }
        let s = a.options().settings(&t, controller, &inputs);
        let v = crate::settings::wrap(&json, s)?;
        say!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
    } else {
        let per = |x| crate::checks::per_100km(x, km, 3);
        say!(
            "{} on {} with {}, {}: {:.1} g, {} raw; SOC {:.3} -> {:.3} (min {:.3}, max {:.3}); SOC-corrected {:.1} g, {}",
            run.vehicle, run.cycle, run.controller, crate::settings::effective_model(&a.model, &t, false), run.fuel_g, per(run.fuel_l_per_100km), run.soc_start, run.soc_end, run.soc_min_reached, run.soc_max_reached, run.fuel_corrected_g, per(run.fuel_corrected_l_per_100km)
        );
        let modes: Vec<String> = run
            .mode_seconds
            .iter()
            .map(|(m, s)| format!("{m} {s} s"))
            .collect();
        say!("  modes: {}", modes.join(", "));
        say!(
            "  fallbacks: {} steps {:?}; correction priced at {:.3e} g/J",
            run.fallback_steps,
            run.fallbacks,
            run.charge_point.fuel_g_per_j
        );
    }
    Ok(())
}

/// Options of `derive`.
#[derive(Debug, Args)]
pub struct DeriveArgs {
    /// Preset name or vehicle JSON file.
    #[arg(long, default_value = "civic_ima_mt")]
    pub vehicle: String,
    /// Training cycle.
    #[arg(long, default_value = "nedc")]
    pub cycle: String,
    /// `torque-split` or `power-split` (rules read off the DP optimum), or `ecms` or
    /// `a-ecms` (the equivalence factor s, s₀ for A-ECMS, set to the DP costate: its
    /// marginal price of stored energy on the training cycle).
    #[arg(long, default_value = "torque-split")]
    pub kind: String,
    /// Thesis model the DP optimum and the rules use.
    #[arg(long, default_value = "V")]
    pub model: String,
    /// Switch the engine off in motor-only and braking modes (thesis §6.3).
    #[arg(long)]
    pub engine_off: bool,
    /// DP grid step in J.
    #[arg(long, default_value_t = 100.0)]
    pub grid_j: f64,
    /// Where to write the controller JSON.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl DeriveArgs {
    /// The options as the shared layer (`api`) takes them.
    fn options(&self) -> api::DeriveOptions {
        api::DeriveOptions {
            kind: self.kind.clone(),
            model: self.model.clone(),
            engine_off: self.engine_off,
            grid_j: self.grid_j,
        }
    }
}

pub fn derive(a: &DeriveArgs) -> Result<(), String> {
    let kind = a.options().kind()?;
    let car = load(&a.vehicle)?;
    let cycle = cycles::resolve(&a.cycle).map_err(|e| e.to_string())?;
    let (t, spec) = a.options().spec()?;
    crate::cmd_optimize::announce_grid(&car, &cycle, &spec)?;
    let dp = problem::optimize_named(&car, &cycle, &spec, &a.model).map_err(|e| e.to_string())?;
    let kind = match kind {
        api::DeriveKind::Rules(k) => k,
        api::DeriveKind::Ecms(adaptive) => return derive_ecms(a, &car, &t, &dp, adaptive),
    };
    let d = rules::derive(
        &car,
        &cycle,
        &dp,
        kind,
        &t,
        &rules::DeriveOptions::default(),
    )
    .map_err(|e| e.to_string())?;
    crate::checks::finite("derive", &d.controller)?;
    say!("{}", d.report);
    if let Some(out) = &a.out {
        let json = serde_json::to_string_pretty(&d.controller).map_err(|e| e.to_string())?;
        write_atomic(out, json.as_bytes())?;
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}

/// `derive --kind ecms|a-ecms`: s (s₀) from the DP costate on the training cycle, the
/// controller run forward there against the DP, and written like the other kinds.
fn derive_ecms(
    a: &DeriveArgs,
    car: &drivetrain::Powertrain,
    t: &Toggles,
    dp: &problem::Run,
    adaptive: bool,
) -> Result<(), String> {
    let (controller, report) = api::derive::ecms(car, t, dp, adaptive)?;
    say!("{report}");
    if let Some(out) = &a.out {
        let json = serde_json::to_string_pretty(&controller).map_err(|e| e.to_string())?;
        write_atomic(out, json.as_bytes())?;
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}
