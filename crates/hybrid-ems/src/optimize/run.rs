//! Running a [`Plan`](super::Plan): each method's solve, its last checks, its result JSON with
//! the settings, its per-step CSV and the text the CLI prints.

use super::plan::Plan;
use super::{DpOptions, ModeOptions, PmpOptions, SocDependentOptions};
use crate::checks::{best_effort_line, finite, finite_points, per_100km, undefined_per_distance};
use crate::settings::{effective_model, model, wrap};
use crate::{Context, DpResult, ModeSummary, Note, OperatingPoint, PmpRun, Result, Trace, Vehicle};
use serde_json::{json, Map, Value};

/// A solved one-state DP: the summary, the SOC and the operating point of every step.
#[derive(Debug, Clone)]
pub struct DpRun(pub(crate) problem::Run);

impl DpRun {
    /// The summary (what the result JSON holds besides the settings).
    pub fn result(&self) -> &DpResult {
        &self.0.result
    }

    /// SOC at every sample (steps + 1).
    pub fn soc(&self) -> &[f64] {
        &self.0.soc
    }

    /// The operating point of every step on the optimum.
    pub fn points(&self) -> &[OperatingPoint] {
        &self.0.points
    }

    /// The cycle as solved (gears filled in).
    pub fn trace(&self) -> &Trace {
        &self.0.problem.cycle
    }

    /// The per-step CSV (what `--trajectory` writes).
    pub fn trajectory_csv(&self) -> Vec<u8> {
        crate::trajectory_csv(self.trace(), self.points(), Some(self.soc()))
    }

    /// The cost matrix as JSON (what `--export-cost-matrix` writes): grid, controls and one
    /// row per step (`null` = infeasible).
    pub fn cost_matrix_json(&self) -> Result<Vec<u8>> {
        let p = &self.0.problem;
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
        Ok(serde_json::to_vec(&doc)?)
    }
}

/// A solved DP with mode states: the one-state view of its path and what the states did.
#[derive(Debug, Clone)]
pub struct ModesRun {
    /// The path as a one-state run (its `fuel_g` the fuel alone).
    pub run: DpRun,
    /// Engine on at each step.
    pub engine_on: Vec<bool>,
    /// The held gear at each step (0 without a gear state).
    pub gear_state: Vec<u8>,
    /// Starts, shifts, time in each state, fuel and penalties.
    pub modes: ModeSummary,
}

impl ModesRun {
    /// The per-step CSV: the one-state columns, then `engine_on` (0/1) and `gear_state`.
    pub fn trajectory_csv(&self) -> Vec<u8> {
        let base = self.run.trajectory_csv();
        let text = String::from_utf8_lossy(&base);
        let mut out = String::with_capacity(base.len() + 16 * self.gear_state.len());
        for (i, line) in text.lines().enumerate() {
            out.push_str(line);
            match i.checked_sub(1) {
                None => out.push_str(",engine_on,gear_state"),
                Some(k) => out.push_str(&format!(
                    ",{},{}",
                    u8::from(self.engine_on[k]),
                    self.gear_state[k]
                )),
            }
            out.push('\n');
        }
        out.into_bytes()
    }
}

/// What a method found.
#[derive(Debug, Clone)]
pub enum Solved {
    /// The one-state DP (also the SOC-dependent one).
    Dp(DpRun),
    /// The DP with mode states.
    Modes(ModesRun),
    /// PMP: the costate found and the forward run at it.
    Pmp(PmpRun),
}

impl Solved {
    /// The one-state DP run, if this is one.
    pub fn dp(&self) -> Option<&DpRun> {
        match self {
            Solved::Dp(r) => Some(r),
            Solved::Modes(_) | Solved::Pmp(_) => None,
        }
    }
}

/// Everything `optimize` gives: the run, what the CLI prints and what it writes.
#[derive(Debug, Clone)]
pub struct OptimizeOutcome {
    /// What was found.
    pub solved: Solved,
    /// The result JSON with its `settings` (what `--json` prints); over no distance every
    /// `*_l_per_100km` is null.
    pub result: Value,
    /// The per-step CSV (what `--trajectory` writes); PMP's only when
    /// [`PmpOptions::trajectory`] asks for it, else empty.
    pub trajectory_csv: Vec<u8>,
    /// The cost matrix JSON, when asked for ([`DpOptions::cost_matrix`]).
    pub cost_matrix_json: Option<Vec<u8>>,
    /// The text result (what the CLI prints without `--json`).
    pub report: String,
    /// What is said besides: the plan's grid note, then the run's.
    pub notes: Vec<Note>,
}

/// The settings every DP method shares.
fn dp_settings(plan: &Plan<'_>) -> Map<String, Value> {
    let r = plan.request;
    let optimal = plan.spec.gear == drivetrain::GearMode::Optimal;
    let mut s = model(&r.model_label(), &plan.spec.toggles, optimal);
    s.insert("command".into(), "optimize".into());
    s.insert("vehicle".into(), plan.vehicle.source().clone());
    s.insert("cycle".into(), plan.cycle.source().clone());
    s.insert("gear".into(), r.method.gear().to_string().into());
    s.insert("grid_j".into(), plan.spec.grid_j.into());
    let eta_s = match r.model {
        crate::Model::VI { eta_s } => Some(eta_s),
        _ => None,
    };
    s.insert("eta_s".into(), json!(eta_s));
    s.insert("engine_off".into(), r.engine_off.into());
    let set: Vec<String> = r.set.iter().map(ToString::to_string).collect();
    s.insert("set".into(), json!(set));
    s
}

/// The text of a one-state DP result.
fn dp_report(plan: &Plan<'_>, r: &DpResult) -> String {
    let optimal = plan.spec.gear == drivetrain::GearMode::Optimal;
    let m = effective_model(&plan.request.model_label(), &plan.spec.toggles, optimal);
    let modes: Vec<String> = r
        .detail
        .mode_seconds
        .iter()
        .map(|(m, s)| format!("{m} {s} s"))
        .collect();
    let mut lines = vec![
        format!(
            "{} on {}, {}: {:.1} g, {} over {:.3} km; SOC {:.3} -> {:.3} (min {:.3}, max {:.3})",
            r.vehicle,
            r.cycle,
            m,
            r.fuel_g,
            per_100km(r.fuel_l_per_100km, r.distance_km, 3),
            r.distance_km,
            r.soc_start,
            r.soc_end,
            r.soc_min_reached,
            r.soc_max_reached
        ),
        format!(
            "  grid {} states x {} controls x {} steps ({} J); cost matrix {:.3} s, solve {:.3} s; mean efficiency battery {:.3}, motor {:.3}",
            r.grid.n_x, r.grid.n_u, r.grid.n_t, r.grid.step_j, r.cost_seconds, r.solve_seconds, r.mean_battery_efficiency, r.mean_motor_efficiency
        ),
        format!("  modes: {}", modes.join(", ")),
    ];
    if plan.spec.best_effort {
        lines.push(best_effort_line(&r.unmet_steps, r.unmet_energy_j));
    }
    lines.join("\n")
}

/// Says so when the grid cannot hold the battery's start SOC exactly and the DP ran from
/// (and back to) the nearest node instead.
fn soc_snap_note(plan: &Plan<'_>, r: &DpResult) -> Option<Note> {
    let b = plan.vehicle.powertrain().battery()?;
    ((r.soc_start - b.soc_initial).abs() > 1e-9).then(|| {
        Note::SocSnap(format!(
            "SOC {} is not on the {} J grid; the DP starts and ends at the nearest \
             node, SOC {:.4} (a grid_j that divides the SOC window's energy avoids this)",
            b.soc_initial, r.grid.step_j, r.soc_start
        ))
    })
}

/// The one-state DP.
pub(super) fn dp(plan: &Plan<'_>, o: &DpOptions, ctx: &Context<'_>) -> Result<OptimizeOutcome> {
    let (car, trace) = (plan.vehicle.powertrain(), plan.cycle.trace());
    let label = plan.request.result_label();
    let run = ctx.solve(trace.n_steps(), |hook| {
        Ok(problem::optimize_with_progress(
            car, trace, &plan.spec, &label, hook,
        )?)
    })?;
    finite_points("optimize", &run.points)?;
    let mut json = finite("optimize", &run.result)?;
    let run = DpRun(run);
    let r = run.result();
    let mut notes: Vec<Note> = soc_snap_note(plan, r).into_iter().collect();
    let cost_matrix_json = o.cost_matrix.then(|| run.cost_matrix_json()).transpose()?;
    notes.extend(undefined_per_distance(&mut json, r.distance_km));
    let mut s = dp_settings(plan);
    s.insert("grid".into(), json!(r.grid));
    s.insert("program".into(), ctx.program().record());
    Ok(OptimizeOutcome {
        result: wrap(&json, s)?,
        trajectory_csv: run.trajectory_csv(),
        cost_matrix_json,
        report: dp_report(plan, r),
        notes,
        solved: Solved::Dp(run),
    })
}

/// The DP with the battery's SOC-dependent maps (the study's; the CLI has no option for it).
pub(super) fn soc_dependent(plan: &Plan<'_>, o: &SocDependentOptions) -> Result<OptimizeOutcome> {
    let (car, trace) = (plan.vehicle.powertrain(), plan.cycle.trace());
    let label = plan.request.result_label();
    let run = problem::optimize_soc_dependent(car, trace, &plan.spec, o.soc_nodes, &label)?;
    finite_points("optimize", &run.points)?;
    let mut json = finite("optimize", &run.result)?;
    let run = DpRun(run);
    let r = run.result();
    let mut notes: Vec<Note> = soc_snap_note(plan, r).into_iter().collect();
    notes.extend(undefined_per_distance(&mut json, r.distance_km));
    let mut s = dp_settings(plan);
    s.insert("soc_nodes".into(), o.soc_nodes.into());
    s.insert("grid".into(), json!(r.grid));
    Ok(OptimizeOutcome {
        result: wrap(&json, s)?,
        trajectory_csv: run.trajectory_csv(),
        cost_matrix_json: None,
        report: dp_report(plan, r),
        notes,
        solved: Solved::Dp(run),
    })
}

/// The mode spec of `o`, with the engine-start default of the vehicle.
pub(super) fn mode_spec(vehicle: &Vehicle, o: &ModeOptions) -> problem::ModeSpec {
    let idle = vehicle.powertrain().engine().idle_fuel_g_s;
    problem::ModeSpec {
        engine: o.engine.map(|e| problem::EngineState {
            start_cost_g: e
                .start_cost_g
                .unwrap_or(problem::DEFAULT_START_IDLE_S * idle),
            min_on_steps: e.min_on_s.unwrap_or(1).max(1),
            min_off_steps: e.min_off_s.unwrap_or(1).max(1),
        }),
        gear: o.gear_state.map(|g| problem::GearState {
            shift_cost_g: g.shift_cost_g.unwrap_or(problem::DEFAULT_SHIFT_COST_G),
            adjacent_only: g.adjacent_only,
        }),
    }
}

/// The DP with mode states.
pub(super) fn modes(
    plan: &Plan<'_>,
    o: &ModeOptions,
    ctx: &Context<'_>,
) -> Result<OptimizeOutcome> {
    let (car, trace) = (plan.vehicle.powertrain(), plan.cycle.trace());
    let label = plan.request.result_label();
    let mspec = mode_spec(plan.vehicle, o);
    let r = ctx.solve(trace.n_steps(), |hook| {
        Ok(problem::optimize_modes(
            car, trace, &plan.spec, &mspec, &label, hook,
        )?)
    })?;
    finite_points("optimize", &r.run.points)?;
    let mut json = finite("optimize", &r.run.result)?;
    let modes_json = finite("optimize", &r.modes)?;
    let run = ModesRun {
        run: DpRun(r.run),
        engine_on: r.engine_on,
        gear_state: r.gear_state,
        modes: r.modes,
    };
    let res = run.run.result();
    let notes: Vec<Note> = undefined_per_distance(&mut json, res.distance_km)
        .into_iter()
        .collect();
    if let Value::Object(obj) = &mut json {
        obj.insert("modes".into(), modes_json);
    }
    let mut s = dp_settings(plan);
    s.insert("best_effort".into(), plan.request.best_effort.into());
    s.insert("states".into(), json!(mspec));
    s.insert("grid".into(), json!(res.grid));
    s.insert("program".into(), ctx.program().record());
    Ok(OptimizeOutcome {
        result: wrap(&json, s)?,
        trajectory_csv: run.trajectory_csv(),
        cost_matrix_json: None,
        report: modes_report(plan, &run),
        notes,
        solved: Solved::Modes(run),
    })
}

/// The text of a mode-state result.
fn modes_report(plan: &Plan<'_>, run: &ModesRun) -> String {
    let res = run.run.result();
    let m = &run.modes;
    let optimal = plan.spec.gear == drivetrain::GearMode::Optimal;
    let model = effective_model(&plan.request.model_label(), &plan.spec.toggles, optimal);
    let gears: Vec<String> = m
        .gear_s
        .iter()
        .map(|(g, s)| format!("{g}: {s} s"))
        .collect();
    let mut lines = vec![
        format!(
            "{} on {}, {} with {} DP modes: fuel {:.2} g ({}), + start penalties {:.2} g + shift penalties {:.2} g = {:.2} g",
            res.vehicle,
            res.cycle,
            model,
            m.n_modes,
            m.fuel_g,
            per_100km(res.fuel_l_per_100km, res.distance_km, 3),
            m.start_penalty_g,
            m.shift_penalty_g,
            m.total_cost_g
        ),
        format!(
            "  {} engine starts, {} gear shifts; engine on {} s, off {} s; in gear {}",
            m.engine_starts,
            m.gear_shifts,
            m.engine_on_s,
            m.engine_off_s,
            gears.join(", ")
        ),
        format!(
            "  SOC {:.3} -> {:.3}; grid {} states x {} controls x {} steps ({} J); costs {:.3} s, solve {:.3} s",
            res.soc_start,
            res.soc_end,
            res.grid.n_x,
            res.grid.n_u,
            res.grid.n_t,
            res.grid.step_j,
            res.cost_seconds,
            res.solve_seconds
        ),
    ];
    if plan.spec.best_effort {
        lines.push(best_effort_line(&res.unmet_steps, res.unmet_energy_j));
    }
    lines.join("\n")
}

/// Pontryagin's principle on the same vehicle, cycle and model.
pub(super) fn pmp(plan: &Plan<'_>, o: &PmpOptions, ctx: &Context<'_>) -> Result<OptimizeOutcome> {
    let (car, trace) = (plan.vehicle.powertrain(), plan.cycle.trace());
    let t = plan.spec.toggles;
    let layout = car.layout(&t, drivetrain::GearMode::Cycle);
    let opts = rules::SimOptions {
        best_effort: plan.request.best_effort,
        ..Default::default()
    };
    let prep = rules::Prepared::new(car, layout.as_ref(), trace, &opts)?;
    let started = std::time::Instant::now();
    let found = rules::pmp(&prep, o.s_max_g_per_j, o.soc_tol)?;
    let seconds = started.elapsed().as_secs_f64();
    let run = &found.run;
    finite_points("optimize --method pmp", &run.points)?;
    let converged = run.delta_soc.abs() <= o.soc_tol;
    let mut notes = Vec::new();
    if !converged {
        notes.push(Note::PmpUnconverged(format!(
            "PMP: no costate in [0, {:e}] g/J ends within {} of the start SOC; the nearest run ends {:+.4} off (the final SOC jumps across the target on the discrete candidates, or the bracket is too narrow)",
            o.s_max_g_per_j, o.soc_tol, run.delta_soc
        )));
    }
    let mut json = finite("optimize --method pmp", &found.run)?;
    if let Value::Object(obj) = &mut json {
        obj.insert("method".into(), "pmp".into());
        obj.insert("costate_g_per_j".into(), found.equivalence_g_per_j.into());
        obj.insert("iterations".into(), found.iterations.into());
        obj.insert("converged".into(), converged.into());
        obj.insert("seconds".into(), seconds.into());
    }
    notes.extend(undefined_per_distance(&mut json, run.distance_km));
    let r = plan.request;
    let mut s = model(&r.model_label(), &t, false);
    s.insert("command".into(), "optimize".into());
    s.insert("method".into(), "pmp".into());
    s.insert("vehicle".into(), plan.vehicle.source().clone());
    s.insert("cycle".into(), plan.cycle.source().clone());
    s.insert("engine_off".into(), r.engine_off.into());
    let set: Vec<String> = r.set.iter().map(ToString::to_string).collect();
    s.insert("set".into(), json!(set));
    s.insert("best_effort".into(), r.best_effort.into());
    s.insert("soc_tol".into(), o.soc_tol.into());
    s.insert("s_max_g_per_j".into(), o.s_max_g_per_j.into());
    s.insert("candidates_per_step".into(), rules::CANDIDATES.into());
    s.insert("program".into(), ctx.program().record());
    Ok(OptimizeOutcome {
        result: wrap(&json, s)?,
        trajectory_csv: match o.trajectory {
            true => rules::trajectory_csv(run).into_bytes(),
            false => Vec::new(),
        },
        cost_matrix_json: None,
        report: pmp_report(plan, &found, seconds, o.soc_tol),
        notes,
        solved: Solved::Pmp(found),
    })
}

/// The text of a PMP result.
fn pmp_report(plan: &Plan<'_>, found: &PmpRun, seconds: f64, soc_tol: f64) -> String {
    let run = &found.run;
    let per = |x| per_100km(x, run.distance_km, 3);
    let model = effective_model(&plan.request.model_label(), &plan.spec.toggles, false);
    let within = if run.delta_soc.abs() <= soc_tol {
        format!("|ΔSOC| <= {soc_tol}")
    } else {
        format!("NOT within {soc_tol}")
    };
    let modes: Vec<String> = run
        .mode_seconds
        .iter()
        .map(|(m, s)| format!("{m} {s} s"))
        .collect();
    [
        format!(
            "{} on {}, {}, PMP: {:.1} g, {} over {:.3} km; SOC {:.3} -> {:.3} (min {:.3}, max {:.3}); SOC-corrected {:.1} g",
            run.vehicle, run.cycle, model, run.fuel_g, per(run.fuel_l_per_100km), run.distance_km, run.soc_start, run.soc_end, run.soc_min_reached, run.soc_max_reached, run.fuel_corrected_g
        ),
        format!(
            "  costate s = {:.4e} g/J after {} shooting runs ({seconds:.3} s), {within}; {} machine powers per step",
            found.equivalence_g_per_j,
            found.iterations,
            rules::CANDIDATES
        ),
        format!("  modes: {}", modes.join(", ")),
    ]
    .join("\n")
}
