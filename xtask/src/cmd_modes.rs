//! `cargo xtask optimize --engine-state … --gear-state …`: the DP with the engine's on/off
//! state and the gear as states, its output (starts, shifts, time in each state, fuel and
//! penalties) and its per-step CSV with the states.

use crate::cmd_basic::load;
use crate::cmd_optimize::OptimizeArgs;
use crate::output::write_files;
use clap::Args;
use problem::{GearMode, Spec};

/// The engine and gear as DP states (beyond the thesis).
#[derive(Debug, Args, Default)]
pub struct ModeArgs {
    /// Carry the engine's on/off state in the DP, with a cost per start.
    #[arg(long)]
    pub engine_state: bool,
    /// Cost of an engine start in g of fuel (default: 10 s of the engine's idle fuel, the
    /// fuel of a warm restart; 0.77 g for the Civic IMA).
    #[arg(long, requires = "engine_state")]
    pub start_cost_g: Option<f64>,
    /// Least time the engine runs once started, in s (whole steps).
    #[arg(long, requires = "engine_state")]
    pub min_on_s: Option<usize>,
    /// Least time the engine stays off once stopped, in s (whole steps).
    #[arg(long, requires = "engine_state")]
    pub min_off_s: Option<usize>,
    /// Carry the gear in the DP, with a cost per shift (implies --gear optimal: every
    /// gear the step allows).
    #[arg(long)]
    pub gear_state: bool,
    /// Cost of a gear shift in g of fuel equivalent (default 0.5).
    #[arg(long, requires = "gear_state")]
    pub shift_cost_g: Option<f64>,
    /// Shifts of at most one gear per step.
    #[arg(long, requires = "gear_state")]
    pub adjacent_shifts: bool,
}

impl ModeArgs {
    /// Whether any state beyond the battery energy is asked for.
    pub fn active(&self) -> bool {
        self.engine_state || self.gear_state
    }
}

impl ModeArgs {
    /// The options as the shared layer (`api`) takes them.
    pub fn options(&self) -> api::ModeOptions {
        api::ModeOptions {
            engine_state: self.engine_state,
            start_cost_g: self.start_cost_g,
            min_on_s: self.min_on_s,
            min_off_s: self.min_off_s,
            gear_state: self.gear_state,
            shift_cost_g: self.shift_cost_g,
            adjacent_shifts: self.adjacent_shifts,
        }
    }
}

/// `optimize` with mode states: `spec` as the shared arguments give it.
pub fn optimize(a: &OptimizeArgs, mut spec: Spec) -> Result<(), String> {
    if a.export_cost_matrix.is_some() {
        return Err(api::optimize::EXPORT_WITH_MODES.into());
    }
    if a.modes.gear_state {
        spec.gear = GearMode::Optimal;
    }
    let car = load(&a.vehicle)?;
    let cycle = cycles::resolve(&a.cycle).map_err(|e| e.to_string())?;
    let label = a.options().label(&spec);
    let mspec = a.modes.options().spec(&car);
    let size = api::optimize::check_modes_grid(&car, &cycle, &spec, &mspec)?;
    if let Some(note) = api::optimize::grid_note(&size) {
        eprintln!("grid: {note}");
    }
    let r = problem::optimize_modes(&car, &cycle, &spec, &mspec, &label, None)
        .map_err(|e| e.to_string())?;
    crate::checks::finite_points("optimize", &r.run.points)?;
    let mut json = crate::checks::finite("optimize", &r.run.result)?;
    let modes_json = crate::checks::finite("optimize", &r.modes)?;
    if let Some(path) = &a.trajectory {
        write_files(&[(path.as_path(), api::trajectory::mode_csv(&r).as_slice())])?;
    }
    let res = &r.run.result;
    let optimal = matches!(spec.gear, GearMode::Optimal);
    let m = &r.modes;
    if a.json {
        if let Some(note) = crate::checks::undefined_per_distance(&mut json, res.distance_km) {
            eprintln!("note: {note}");
        }
        if let serde_json::Value::Object(o) = &mut json {
            o.insert("modes".into(), modes_json);
        }
        let inputs = api::optimize::Inputs::given(&a.vehicle, &a.cycle);
        let s = a
            .options()
            .modes_settings(&spec, &mspec, &res.grid, &inputs);
        let v = crate::settings::wrap(&json, s)?;
        say!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    let model = crate::settings::effective_model(&a.model, &spec.toggles, optimal);
    say!(
        "{} on {}, {} with {} DP modes: fuel {:.2} g ({}), + start penalties {:.2} g + shift penalties {:.2} g = {:.2} g",
        res.vehicle,
        res.cycle,
        model,
        m.n_modes,
        m.fuel_g,
        crate::checks::per_100km(res.fuel_l_per_100km, res.distance_km, 3),
        m.start_penalty_g,
        m.shift_penalty_g,
        m.total_cost_g
    );
    let gears: Vec<String> = m
        .gear_s
        .iter()
        .map(|(g, s)| format!("{g}: {s} s"))
        .collect();
    say!(
        "  {} engine starts, {} gear shifts; engine on {} s, off {} s; in gear {}",
        m.engine_starts,
        m.gear_shifts,
        m.engine_on_s,
        m.engine_off_s,
        gears.join(", ")
    );
    say!(
        "  SOC {:.3} -> {:.3}; grid {} states x {} controls x {} steps ({} J); costs {:.3} s, solve {:.3} s",
        res.soc_start,
        res.soc_end,
        res.grid.n_x,
        res.grid.n_u,
        res.grid.n_t,
        res.grid.step_j,
        res.cost_seconds,
        res.solve_seconds
    );
    if spec.best_effort {
        say!(
            "{}",
            api::checks::best_effort_line(&res.unmet_steps, res.unmet_energy_j)
        );
    }
    Ok(())
}
