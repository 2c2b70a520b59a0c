//! `cargo xtask bench` entries for the DP with engine and gear states and for the
//! SOC-dependent battery: NEDC, model V, 100 J, time of the solve (min over runs), the
//! state·control·step throughput and each entry's own peak memory.

use crate::cmd_basic::load;
use crate::cmd_bench::peak_rss_mb;
use crate::cmd_bench_report::Report;
use drivetrain::Toggles;
use problem::{EngineState, GearMode, GearState, ModeSpec, Spec};
use std::time::Instant;

/// Resets the process's peak resident memory (Linux `clear_refs` 5), so that each entry
/// reports its own peak; `false` where the kernel does not allow it.
fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

fn spec(gear: GearMode) -> Spec {
    let mut toggles = Toggles::model("V").unwrap_or_default();
    toggles.engine_off_unloaded = true;
    Spec {
        toggles,
        grid_j: 100.0,
        gear,
        best_effort: false,
    }
}

fn peak(reset: bool) -> String {
    match (reset, peak_rss_mb()) {
        (true, Some(mb)) => format!("peak memory {mb:.0} MB"),
        (false, Some(mb)) => format!("peak memory (whole process so far) {mb:.0} MB"),
        (_, None) => "peak memory unknown".into(),
    }
}

fn mode_entry(
    rep: &mut Report,
    (name, key): (&str, &str),
    gear: GearMode,
    m: ModeSpec,
    runs: usize,
) -> Result<(), String> {
    let car = load("civic_ima_mt")?;
    let nedc = cycles::by_name("nedc").map_err(|e| e.to_string())?;
    let reset = reset_peak();
    let (mut solve, mut total) = (f64::INFINITY, f64::INFINITY);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let r = problem::optimize_modes(&car, &nedc, &spec(gear), &m, "V", None)
            .map_err(|e| e.to_string())?;
        total = total.min(t.elapsed().as_secs_f64());
        solve = solve.min(r.run.result.solve_seconds);
        last = Some(r);
    }
    let r = last.ok_or("no runs")?;
    let g = r.run.result.grid;
    let n = r.modes.n_modes as f64 * g.n_x as f64 * g.n_u as f64 * g.n_t as f64;
    rep.line(&format!(
        "NEDC model V + engine off, 100 J, {name}: {} modes x {} states x {} controls x {} steps; solve min {solve:.3} s, whole optimize (costs, solve, points) min {total:.3} s over {runs} runs; {:.2e} mode-state-control-steps/s; fuel {:.2} g, {} starts, {} shifts; {}",
        r.modes.n_modes, g.n_x, g.n_u, g.n_t, n / solve, r.modes.fuel_g, r.modes.engine_starts, r.modes.gear_shifts, peak(reset)
    ));
    rep.set(&format!("{key}_solve_s"), solve);
    rep.set(&format!("{key}_optimize_s"), total);
    Ok(())
}

fn soc_entry(rep: &mut Report, runs: usize) -> Result<(), String> {
    let car = load("civic_ima_mt")?;
    let nedc = cycles::by_name("nedc").map_err(|e| e.to_string())?;
    let reset = reset_peak();
    let mut solve = f64::INFINITY;
    let mut last = None;
    for _ in 0..runs {
        let s = Spec {
            gear: GearMode::Cycle,
            toggles: Toggles::model("V").unwrap_or_default(),
            ..spec(GearMode::Cycle)
        };
        let r =
            problem::optimize_soc_dependent(&car, &nedc, &s, 6, "V").map_err(|e| e.to_string())?;
        solve = solve.min(r.result.solve_seconds);
        last = Some(r);
    }
    let r = last.ok_or("no runs")?;
    let g = r.result.grid;
    let n = g.n_x as f64 * g.n_u as f64 * g.n_t as f64;
    rep.line(&format!(
        "NEDC model V, 100 J, SOC-dependent battery (6 SOC nodes, as the study): solve min {solve:.3} s over {runs} runs; {:.2e} state-control-steps/s; fuel {:.2} g; {}",
        n / solve,
        r.result.fuel_g,
        peak(reset)
    ));
    rep.set("soc_dependent_100j_solve_s", solve);
    Ok(())
}

/// The three targets of the mode DP and the SOC-dependent battery.
pub fn bench(rep: &mut Report, runs: usize) -> Result<(), String> {
    let runs = runs.clamp(1, 5);
    let engine = EngineState {
        start_cost_g: 0.77,
        min_on_steps: 1,
        min_off_steps: 1,
    };
    let gear = GearState {
        shift_cost_g: 0.5,
        adjacent_only: true,
    };
    let e = ModeSpec {
        engine: Some(engine),
        gear: None,
    };
    let names = ("energy x engine state", "modes_engine_100j");
    mode_entry(rep, names, GearMode::Cycle, e, runs)?;
    let eg = ModeSpec {
        engine: Some(engine),
        gear: Some(gear),
    };
    let names = (
        "energy x engine x 5 gears, ±1 shifts",
        "modes_engine_gears_100j",
    );
    mode_entry(rep, names, GearMode::Optimal, eg, runs)?;
    soc_entry(rep, runs)
}
