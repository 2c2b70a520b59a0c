//! `cargo xtask optimize --method pmp`: Pontryagin's minimum principle, offline, on the
//! same vehicle, cycle and model as the DP (kept apart from `cmd_optimize` so the DP's
//! options grow independently).

use crate::cmd_optimize::OptimizeArgs;
use crate::output::write_atomic;
use clap::Args;

/// Default upper end of the costate bracket (g/J): 14 times the IMA's DP costate
/// (7.0·10⁻⁵ g/J on NEDC and FTP-75), far above any charge-sustaining price.
pub const S_MAX_G_PER_J: f64 = 1e-3;
/// Default |ΔSOC| the shooting accepts.
pub const SOC_TOL: f64 = 0.002;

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
    match a.pmp.method.trim().to_ascii_lowercase().as_str() {
        "dp" => {
            if a.pmp.soc_tol.is_some() || a.pmp.s_max_g_per_j.is_some() {
                return Some(Err(
                    "--soc-tol and --s-max-g-per-j apply only to --method pmp".into(),
                ));
            }
            None
        }
        "pmp" => Some(pmp(a)),
        m => Some(Err(format!("--method: must be `dp` or `pmp`, got `{m}`"))),
    }
}

/// The DP options PMP has no use for, named in the error.
fn refuse_dp_options(a: &OptimizeArgs) -> Result<(), String> {
    let mut bad = Vec::new();
    if a.grid_j != 100.0 {
        bad.push("--grid-j (PMP has no energy grid: it tries 41 machine powers per step)");
    }
    if a.export_cost_matrix.is_some() {
        bad.push("--export-cost-matrix (PMP builds no cost matrix)");
    }
    if a.gear.trim() != "cycle" {
        bad.push("--gear (PMP drives the cycle's prescribed gears, as the controllers do)");
    }
    if a.modes.active() {
        bad.push("--engine-state / --gear-state (states of the DP's grid)");
    }
    if a.eta_s.is_some() || a.model.trim().eq_ignore_ascii_case("VI") {
        bad.push("--model VI / --eta-s (a constant η_s is the DP's model only)");
    }
    if bad.is_empty() {
        Ok(())
    } else {
        Err(format!("--method pmp: does not apply: {}", bad.join("; ")))
    }
}

fn pmp(a: &OptimizeArgs) -> Result<(), String> {
    refuse_dp_options(a)?;
    let soc_tol = a.pmp.soc_tol.unwrap_or(SOC_TOL);
    if !(soc_tol.is_finite() && (1e-6..=0.1).contains(&soc_tol)) {
        return Err(format!("--soc-tol: must be in [1e-6, 0.1], got {soc_tol}"));
    }
    let s_max = a.pmp.s_max_g_per_j.unwrap_or(S_MAX_G_PER_J);
    if !(s_max.is_finite() && s_max > 0.0 && s_max <= 1e-2) {
        return Err(format!(
            "--s-max-g-per-j: must be in (0, 0.01] g/J, got {s_max}"
        ));
    }
    let spec = crate::cmd_optimize::spec_from(a)?;
    let car = crate::cmd_basic::load(&a.vehicle)?;
    let cycle = cycles::resolve(&a.cycle).map_err(|e| e.to_string())?;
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
            "warning: PMP: no costate in [0, {s_max:e}] g/J ends within {soc_tol} of the start SOC; the nearest run ends {:+.4} off (the final SOC jumps across the target on the discrete candidates, or the bracket is too narrow)",
            run.delta_soc
        );
    }
    if let Some(path) = &a.trajectory {
        write_atomic(path, rules::trajectory_csv(run).as_bytes())?;
    }
    let mut json = crate::checks::finite("optimize --method pmp", run)?;
    if let serde_json::Value::Object(o) = &mut json {
        o.insert("method".into(), "pmp".into());
        o.insert("costate_g_per_j".into(), found.equivalence_g_per_j.into());
        o.insert("iterations".into(), found.iterations.into());
        o.insert("converged".into(), converged.into());
        o.insert("seconds".into(), seconds.into());
    }
    if a.json {
        crate::checks::undefined_per_distance(&mut json, run.distance_km);
        let s = settings(a, &spec.toggles, soc_tol, s_max);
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

/// What made a PMP result, for its JSON.
fn settings(
    a: &OptimizeArgs,
    t: &drivetrain::Toggles,
    soc_tol: f64,
    s_max: f64,
) -> serde_json::Map<String, serde_json::Value> {
    let mut s = crate::settings::model(&a.model, t, false);
    s.insert("command".into(), "optimize".into());
    s.insert("method".into(), "pmp".into());
    s.insert("vehicle".into(), crate::settings::vehicle(&a.vehicle));
    s.insert("cycle".into(), crate::settings::cycle(&a.cycle));
    s.insert("engine_off".into(), a.engine_off.into());
    s.insert("set".into(), serde_json::json!(a.set));
    s.insert("best_effort".into(), a.best_effort.into());
    s.insert("soc_tol".into(), soc_tol.into());
    s.insert("s_max_g_per_j".into(), s_max.into());
    s.insert("candidates_per_step".into(), rules::CANDIDATES.into());
    s.insert("program".into(), crate::settings::program());
    s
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
