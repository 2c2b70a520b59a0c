//! `cargo xtask optimize`: the DP optimum of a hybrid on a cycle, for any model I–XI.

use crate::cmd_basic::load;
use crate::output::{trajectory_csv, write_files};
use clap::Args;
use problem::{GearMode, Spec};
use std::path::PathBuf;

/// Options shared by `optimize` (and the study's runs).
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Preset name or vehicle JSON file.
    #[arg(long, default_value = "civic_ima_mt")]
    pub vehicle: String,
    /// Built-in cycle name or trace file.
    #[arg(long, default_value = "nedc")]
    pub cycle: String,
    /// Thesis model (tables 5.1-5.3): I no battery/motor losses, no drag, no auxiliaries;
    /// II + battery losses; III + motor losses (not battery); IV both; IV+drag + engine drag;
    /// IV+drag+aux + auxiliaries; V the full IMA (+ clutch slip); VI IV with a constant
    /// battery+motor efficiency (--eta-s); VII conventional driving (no idle stop, BER,
    /// charging); VIII V with idle stop only (no BER, no charging); IX V without charging;
    /// X V without BER; XI = V.
    #[arg(long, default_value = "V", verbatim_doc_comment)]
    pub model: String,
    /// Constant efficiency of battery + motor (model VI), in [0, 1].
    #[arg(long)]
    pub eta_s: Option<f64>,
    /// Energy grid step in J (control step in W over 1 s).
    #[arg(long, default_value_t = 100.0)]
    pub grid_j: f64,
    /// Gear choice: `cycle` (prescribed) or `optimal` (lowest fuel per step and control).
    #[arg(long, default_value = "cycle")]
    pub gear: String,
    /// Engine speed where the layout leaves it free (a power split): `ool` (on Ω, the fit
    /// of the optimal operating line, the paper's control) or `optimal` (the cheapest
    /// feasible speed per step and control).
    #[arg(long, default_value = "ool")]
    pub engine_speed: String,
    /// Switch the engine off (not idling) in motor-only and braking modes (thesis §6.3).
    #[arg(long)]
    pub engine_off: bool,
    /// Override one toggle: NAME=on|off (battery_efficiency, motor_efficiency, engine_drag,
    /// auxiliaries, idle_stop, ber, charging, engine_off_unloaded, transmission_losses, clutch_slip).
    #[arg(long = "set", value_name = "NAME=on|off")]
    pub set: Vec<String>,
    /// Print only the result, as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the per-step optimal trajectory as CSV.
    #[arg(long)]
    pub trajectory: Option<PathBuf>,
    /// Write the cost matrix as JSON.
    #[arg(long)]
    pub export_cost_matrix: Option<PathBuf>,
    /// Where the car cannot follow the trace, drive those steps at the most engine and
    /// motor give and report the shortfall instead of failing.
    #[arg(long)]
    pub best_effort: bool,
    /// Engine and gear as DP states (`cmd_modes`).
    #[command(flatten)]
    pub modes: crate::cmd_modes::ModeArgs,
    /// `--method` and the PMP options (`cmd_pmp`).
    #[command(flatten)]
    pub pmp: crate::cmd_pmp::PmpArgs,
}

impl OptimizeArgs {
    /// The options as the shared layer (`api`) takes them.
    pub fn options(&self) -> api::OptimizeOptions {
        api::OptimizeOptions {
            model: self.model.clone(),
            eta_s: self.eta_s,
            grid_j: self.grid_j,
            gear: self.gear.clone(),
            engine_speed: self.engine_speed.clone(),
            engine_off: self.engine_off,
            set: self.set.clone(),
            best_effort: self.best_effort,
            modes: self.modes.options(),
            method: self.pmp.method.clone(),
            soc_tol: self.pmp.soc_tol,
            s_max_g_per_j: self.pmp.s_max_g_per_j,
            export_cost_matrix: self.export_cost_matrix.is_some(),
        }
    }
}

/// The problem spec the arguments describe; every nonsensical value is an error.
pub fn spec_from(a: &OptimizeArgs) -> Result<Spec, String> {
    a.options().spec()
}

pub fn optimize(a: &OptimizeArgs) -> Result<(), String> {
    let inputs = [
        api::inputs::vehicle("--vehicle", &a.vehicle),
        api::inputs::cycle("--cycle", &a.cycle),
    ];
    crate::output::check_files(
        crate::output::paths_of(&inputs),
        &[
            ("--trajectory", a.trajectory.as_deref()),
            ("--export-cost-matrix", a.export_cost_matrix.as_deref()),
        ],
    )?;
    if let Some(done) = crate::cmd_pmp::dispatch(a) {
        return done;
    }
    let spec = spec_from(a)?;
    if a.modes.active() {
        return crate::cmd_modes::optimize(a, spec);
    }
    let car = load(&a.vehicle)?;
    api::optimize::check_freedoms(&car, &spec)?;
    let cycle = cycles::resolve(&a.cycle).map_err(|e| e.to_string())?;
    let label = a.options().label(&spec);
    let size = announce_grid(&car, &cycle, &spec)?;
    // Progress for the grids that take seconds: a bar on a terminal, plain lines elsewhere.
    let big = size.seconds > 5.0;
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let bar = indicatif::ProgressBar::new(cycle.n_steps() as u64);
    if big && terminal {
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "solving {bar:40} {pos}/{len} steps {elapsed}/{eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
    } else {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let started = std::time::Instant::now();
    let printed = std::sync::atomic::AtomicUsize::new(0);
    let n_t = cycle.n_steps().max(1);
    let tick = |k: usize| {
        bar.set_position(k as u64);
        let tenth = k * 10 / n_t;
        if big
            && !terminal
            && printed.fetch_max(tenth, std::sync::atomic::Ordering::Relaxed) < tenth
        {
            eprintln!(
                "solving: {} % ({k}/{n_t} steps) after {:.0} s",
                tenth * 10,
                started.elapsed().as_secs_f64()
            );
        }
    };
    let run = problem::optimize_with_progress(&car, &cycle, &spec, &label, Some(&tick))
        .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    crate::checks::finite_points("optimize", &run.points)?;
    let mut json = crate::checks::finite("optimize", &run.result)?;
    say_soc_snap(&car, &run.result);
    // Both files are staged first and renamed together: never a new one beside an old one.
    let mut files: Vec<(&std::path::Path, Vec<u8>)> = Vec::new();
    if let Some(path) = &a.trajectory {
        files.push((
            path,
            trajectory_csv(&run.problem.cycle, &run.points, Some(&run.soc)),
        ));
    }
    if let Some(path) = &a.export_cost_matrix {
        files.push((path, api::optimize::cost_matrix_json(&run.problem)?));
    }
    let refs: Vec<(&std::path::Path, &[u8])> =
        files.iter().map(|(p, b)| (*p, b.as_slice())).collect();
    write_files(&refs)?;
    let r = &run.result;
    let optimal = matches!(spec.gear, GearMode::Optimal);
    if a.json {
        if let Some(note) = crate::checks::undefined_per_distance(&mut json, r.distance_km) {
            eprintln!("note: {note}");
        }
        let inputs = api::optimize::Inputs::given(&a.vehicle, &a.cycle);
        let s = a.options().dp_settings(&spec, &r.grid, &inputs);
        let v = crate::settings::wrap(&json, s)?;
        say!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
    } else {
        let model = crate::settings::effective_model(&a.model, &spec.toggles, optimal);
        say!(
            "{} on {}, {}: {:.1} g, {} over {:.3} km; SOC {:.3} -> {:.3} (min {:.3}, max {:.3})",
            r.vehicle,
            r.cycle,
            model,
            r.fuel_g,
            crate::checks::per_100km(r.fuel_l_per_100km, r.distance_km, 3),
            r.distance_km,
            r.soc_start,
            r.soc_end,
            r.soc_min_reached,
            r.soc_max_reached
        );
        say!(
            "  grid {} states x {} controls x {} steps ({} J); cost matrix {:.3} s, solve {:.3} s; mean efficiency battery {:.3}, motor {:.3}",
            r.grid.n_x, r.grid.n_u, r.grid.n_t, r.grid.step_j, r.cost_seconds, r.solve_seconds, r.mean_battery_efficiency, r.mean_motor_efficiency
        );
        let modes: Vec<String> = r
            .detail
            .mode_seconds
            .iter()
            .map(|(m, s)| format!("{m} {s} s"))
            .collect();
        say!("  modes: {}", modes.join(", "));
        if spec.best_effort {
            say!(
                "{}",
                api::checks::best_effort_line(&r.unmet_steps, r.unmet_energy_j)
            );
        }
    }
    Ok(())
}

/// Says so when the grid cannot hold the battery's start SOC exactly and the DP ran from
/// (and back to) the nearest node instead.
fn say_soc_snap(car: &drivetrain::Powertrain, r: &problem::DpResult) {
    if let Some(note) = api::optimize::soc_snap_note(car, r) {
        eprintln!("note: {note}");
    }
}

/// Says up front what a grid that takes long or much memory will need; a grid past the
/// limit is refused here, before anything is allocated.
pub fn announce_grid(
    car: &drivetrain::Powertrain,
    cycle: &cycles::Cycle,
    spec: &Spec,
) -> Result<problem::GridSize, String> {
    let size = api::optimize::check_grid(car, cycle, spec)?;
    if let Some(note) = api::optimize::grid_note(&size) {
        eprintln!("grid: {note}");
    }
    Ok(size)
}
