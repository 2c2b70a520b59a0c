//! `cargo xtask bench` entries for the one-state DP on the thesis's problem (NEDC, model V):
//! cost matrix, solve on the convex kernel and, in the same runs, on the reference kernel.

use crate::cmd_basic::load;
use crate::cmd_bench::median;
use crate::cmd_bench_report::Report;
use drivetrain::Toggles;
use problem::{GearMode, Spec};
use std::time::Instant;

/// Times of one vehicle's runs.
#[derive(Debug, Default)]
struct Times {
    build: Vec<f64>,
    solve: Vec<f64>,
    reference: Vec<f64>,
}

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Builds and solves `vehicle` on NEDC, model V, `grid_j`, `runs` times, the convex kernel and
/// the reference one alternating; records `{key}_cost_matrix_s`, `{key}_solve_s`,
/// `{key}_reference_kernel_s` (minima over the runs), `{key}_fuel_g`,
/// `{key}_reference_fuel_g` and the shares of steps and pieces on the convex path.
pub fn entry(
    r: &mut Report,
    vehicle: &str,
    grid_j: f64,
    runs: usize,
    key: &str,
) -> Result<(), String> {
    let car = load(vehicle)?;
    let nedc = cycles::by_name("nedc").map_err(|e| e.to_string())?;
    let spec = Spec {
        toggles: Toggles::model("V").unwrap_or_default(),
        grid_j,
        gear: GearMode::Cycle,
        best_effort: false,
    };
    let mut t = Times::default();
    let mut last = None;
    for _ in 0..runs.max(1) {
        let t0 = Instant::now();
        let p = problem::build(&car, &nedc, &spec).map_err(|e| e.to_string())?;
        t.build.push(t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        let fast = dp::solve_with_kernel(&p.grid, &p.cost, dp::Kernel::default());
        t.solve.push(t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        let reference = dp::solve_with_kernel(&p.grid, &p.cost, dp::Kernel::Reference);
        t.reference.push(t0.elapsed().as_secs_f64());
        last = Some((
            p,
            fast.map_err(|e| e.to_string())?,
            reference.map_err(|e| e.to_string())?,
        ));
    }
    let (p, (sol, stats), (ref_sol, _)) = last.ok_or("no runs")?;
    if sol != ref_sol {
        return Err(format!(
            "{vehicle} at {grid_j} J: the kernels' solutions differ"
        ));
    }
    let (nx, nu, nt) = (p.grid.n_states, p.grid.u_steps.len(), p.cost.n_steps());
    let (fast_s, ref_s) = (min(&t.solve), min(&t.reference));
    let step_share = stats.fast_steps as f64 / stats.steps.max(1) as f64;
    let piece_share = stats.fast_pieces as f64 / stats.pieces.max(1) as f64;
    r.line(&format!(
        "{vehicle}, NEDC model V, {grid_j} J: {nx} states x {nu} controls x {nt} steps; cost matrix median {:.4} s, solve (incl. backtracking) median {:.4} s, min {fast_s:.4} s over {} runs; {:.2e} state-control-steps/s; fuel {:.3} g",
        median(t.build.clone()),
        median(t.solve.clone()),
        t.solve.len(),
        nx as f64 * nu as f64 * nt as f64 / median(t.solve.clone()),
        sol.total_cost
    ));
    r.line(&format!(
        "  convex kernel on {} of {} steps ({:.0} %), {} of {} convex pieces convolved; reference kernel (same runs) median {:.4} s, min {ref_s:.4} s: {:.1}x; same solution, fuel {:.3} g",
        stats.fast_steps, stats.steps, 100.0 * step_share, stats.fast_pieces, stats.pieces,
        median(t.reference.clone()), ref_s / fast_s, ref_sol.total_cost
    ));
    r.set(&format!("{key}_cost_matrix_s"), min(&t.build));
    r.set(&format!("{key}_solve_s"), fast_s);
    r.set(&format!("{key}_reference_kernel_s"), ref_s);
    r.set(&format!("{key}_fuel_g"), sol.total_cost);
    r.set(&format!("{key}_reference_fuel_g"), ref_sol.total_cost);
    let share = if key == "dp_100j" {
        String::new()
    } else {
        format!("{key}_")
    };
    r.set(&format!("{share}fast_path_step_share"), step_share);
    r.set(&format!("{share}fast_path_piece_share"), piece_share);
    Ok(())
}
