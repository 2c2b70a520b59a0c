//! `cargo xtask optimize --method pmp`: Pontryagin's minimum principle, offline, on the
//! same vehicle, cycle and model as the DP (kept apart from `cmd_optimize` so the DP's
//! options grow independently).

use crate::cmd_optimize::OptimizeArgs;
use crate::output::write_atomic;
use clap::Args;

/// The options only PMP takes.
#[derive(Debug, Args)]
pub struct PmpArgs {
    /// `dp` (the default: dynamic programming on the energy grid) or `pmp` (Pontryagin's
    /// minimum principle: the constant costate found by shooting so the run ends at its
    /// starting SOC; machine powers chosen continuously, no grid).
    #[arg(long, default_value = "dp")]
    pub method: String,
    /// PMP: |SOC end − SOC start| the shooting accepts (default 0.002).
    #[arg(long)]
    pub soc_tol: Option<f64>,
    /// PMP: upper end of the costate bracket [0, s_max] in g/J (default 1e-3).
    #[arg(long)]
    pub s_max_g_per_j: Option<f64>,
}

/// `Some(result)` when `--method pmp` ran (or was refused), `None` for the DP; options of
/// the other method are errors.
pub fn dispatch(a: &OptimizeArgs) -> Option<Result<(), String>> {
    match a.options().method() {
        Ok(api::optimize::Method::Dp) => None,
        Ok(api::optimize::Method::Pmp) => Some(pmp(a)),
        Err(e) => Some(Err(e)),
    }
}

fn pmp(a: &OptimizeArgs) -> Result<(), String> {
    let (soc_tol, s_max) = a.options().pmp_params()?;
    let spec = crate::cmd_optimize::spec_from(a)?;
    let car = crate::cmd_basic::load(&a.vehicle)?;
    let cycle = cycles::resolve(&a.cycle).map_err(|e| e.to_string())?;
    let size = api::simulate::check_pmp(&car, &cycle, &spec.toggles, a.trajectory.is_some())?;
    if let Some(note) = api::simulate::run_note(&size) {
        eprintln!("pmp: {note}");
    }
    let layout = car.layout(&spec.toggles, drivetrain::GearMode::Cycle);
    let opts = rules::SimOptions {
        best_effort: a.best_effort,
        ..Default::default()
    };
    let prep =
        rules::Prepared::new(&car, layout.as_ref(), &cycle, &opts).map_err(|e| e.to_string())?;
    let started = std::time::Instant::now();
    let found = rules::pmp(&prep, s_max, soc_tol).map_err(|e| e.to_string())?;
    let seconds = started.elapsed().as_secs_f64();
    let run = &found.run;
    crate::checks::finite_points("optimize --method pmp", &run.points)?;
    let converged = run.delta_soc.abs() <= soc_tol;
    if !converged {
        eprintln!(
            "warning: {}",
            api::optimize::pmp_unconverged(run.delta_soc, soc_tol, s_max)
        );
    }
    if let Some(path) = &a.trajectory {
        write_atomic(path, rules::trajectory_csv(run).as_bytes())?;
    }
    let mut json = api::optimize::pmp_json(&found, converged, seconds)?;
    if a.json {
        if let Some(note) = crate::checks::undefined_per_distance(&mut json, run.distance_km) {
            eprintln!("note: {note}");
        }
        let inputs = api::optimize::Inputs::given(&a.vehicle, &a.cycle);
        let s = a
            .options()
            .pmp_settings(&spec.toggles, soc_tol, s_max, &inputs);
        let v = crate::settings::wrap(&json, s)?;
        say!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
    } else {
        say_text(a, &spec.toggles, &found, seconds, soc_tol);
    }
    Ok(())
}

/// The text result.
fn say_text(
    a: &OptimizeArgs,
    t: &drivetrain::Toggles,
    found: &rules::PmpRun,
    seconds: f64,
    soc_tol: f64,
) {
    let run = &found.run;
    let per = |x| crate::checks::per_100km(x, run.distance_km, 3);
    say!(
        "{} on {}, {}, PMP: {:.1} g, {} over {:.3} km; SOC {:.3} -> {:.3} (min {:.3}, max {:.3}); SOC-corrected {:.1} g",
        run.vehicle, run.cycle, crate::settings::effective_model(&a.model, t, false), run.fuel_g, per(run.fuel_l_per_100km), run.distance_km, run.soc_start, run.soc_end, run.soc_min_reached, run.soc_max_reached, run.fuel_corrected_g
    );
    let within = if run.delta_soc.abs() <= soc_tol {
        format!("|ΔSOC| <= {soc_tol}")
    } else {
        format!("NOT within {soc_tol}")
    };
    say!(
        "  costate s = {:.4e} g/J after {} shooting runs ({seconds:.3} s), {within}; {} machine powers per step",
        found.equivalence_g_per_j,
        found.iterations,
        rules::CANDIDATES
    );
    let modes: Vec<String> = run
        .mode_seconds
        .iter()
        .map(|(m, s)| format!("{m} {s} s"))
        .collect();
    say!("  modes: {}", modes.join(", "));
}
