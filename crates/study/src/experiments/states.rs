//! Beyond the thesis: engine on/off and gear as DP states. Fuel against engine starts and
//! against gear shifts as their costs rise (Pareto fronts), and the SOC-dependent battery
//! on the thesis's 100 J grid with the vectorised state-dependent step.

use super::Ctx;
use super::{cycle, toggles};
use crate::figures::Series;
use crate::plots;
use crate::row::{Row, Section};
use problem::{EngineState, GearMode, GearState, ModeSpec, Spec};

pub fn states(ctx: &Ctx<'_>) -> Result<Section, String> {
    // Default 1000 J and 5-6 cost points (a few seconds); --fine: 100 J and more points.
    let (grid_j, starts, shifts): (f64, Vec<f64>, Vec<f64>) = if ctx.fine {
        (
            100.0,
            vec![0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0],
            vec![0.0, 0.1, 0.2, 0.5, 1.0, 1.5, 2.0],
        )
    } else if ctx.quick {
        (1000.0, vec![0.0, 2.0, 20.0], vec![0.0, 0.5, 2.0])
    } else {
        (
            1000.0,
            vec![0.0, 1.0, 2.0, 5.0, 10.0, 20.0],
            vec![0.0, 0.2, 0.5, 1.0, 2.0],
        )
    };
    let cycles_used: &[&str] = if ctx.quick {
        &["nedc"]
    } else {
        &["nedc", "ftp75"]
    };
    let mut s = Section {
        what: format!("Engine on/off and gear as DP states (model V; engine off in M and BER for the start cost, optimal gears for the shift cost), start costs {starts:?} g and shift costs {shifts:?} g on {}, {grid_j} J grid{}.", cycles_used.join(" and "), if ctx.fine { "" } else { " (--fine: 100 J and more cost points)" }),
        ..Section::default()
    };
    let car = ctx.car("civic_ima_mt")?;
    let mut t = toggles("V")?;
    let (mut start_fronts, mut shift_fronts) = (Vec::new(), Vec::new());
    for name in cycles_used {
        let cyc = cycle(name)?;
        let mut front = (Vec::new(), Vec::new());
        t.engine_off_unloaded = true;
        let spec = Spec {
            toggles: t,
            grid_j,
            gear: GearMode::Cycle,
            best_effort: false,
        };
        for &c in &starts {
            let e = EngineState {
                start_cost_g: c,
                min_on_steps: 1,
                min_off_steps: 1,
            };
            let m = ModeSpec {
                engine: Some(e),
                gear: None,
            };
            let r = problem::optimize_modes(&car, &cyc, &spec, &m, "V", None)
                .map_err(|e| e.to_string())?;
            let id = format!("states/{name}/start_cost_{c}g");
            s.rows
                .push(Row::fuel(&id, r.run.result.fuel_l_per_100km, None));
            s.rows.push(Row::other(
                format!("{id}/engine_starts"),
                "engine starts",
                "",
                r.modes.engine_starts as f64,
                None,
            ));
            front
                .0
                .push((r.modes.engine_starts as f64, r.run.result.fuel_l_per_100km));
            front.1.push(format!("{c} g"));
        }
        start_fronts.push(Series::samples(name, front.0).labelled(front.1));
        let mut front = (Vec::new(), Vec::new());
        t.engine_off_unloaded = false;
        let spec = Spec {
            toggles: t,
            grid_j,
            gear: GearMode::Optimal,
            best_effort: false,
        };
        for &c in &shifts {
            let g = GearState {
                shift_cost_g: c,
                adjacent_only: false,
            };
            let m = ModeSpec {
                engine: None,
                gear: Some(g),
            };
            let r = problem::optimize_modes(&car, &cyc, &spec, &m, "V", None)
                .map_err(|e| e.to_string())?;
            let id = format!("states/{name}/shift_cost_{c}g");
            s.rows
                .push(Row::fuel(&id, r.run.result.fuel_l_per_100km, None));
            s.rows.push(Row::other(
                format!("{id}/gear_shifts"),
                "gear shifts",
                "",
                r.modes.gear_shifts as f64,
                None,
            ));
            front
                .0
                .push((r.modes.gear_shifts as f64, r.run.result.fuel_l_per_100km));
            front.1.push(format!("{c} g"));
        }
        shift_fronts.push(Series::samples(name, front.0).labelled(front.1));
    }
    plots::curve(
        ctx.figures_dir,
        "fuel_vs_starts.svg",
        "Fuel against engine starts as the start cost rises (model V + engine off)",
        "engine starts",
        "fuel [l/100 km]",
        start_fronts,
    )?;
    s.figures.push((
        "fuel_vs_starts.svg".into(),
        "Pareto front: fuel against engine starts, start cost beside each point".into(),
    ));
    plots::curve(
        ctx.figures_dir,
        "fuel_vs_shifts.svg",
        "Fuel against gear shifts as the shift cost rises (model V, optimal gears)",
        "gear shifts",
        "fuel [l/100 km]",
        shift_fronts,
    )?;
    s.figures.push((
        "fuel_vs_shifts.svg".into(),
        "Pareto front: fuel against gear shifts, shift cost beside each point".into(),
    ));
    if !ctx.quick {
        let spec = Spec {
            toggles: toggles("V")?,
            grid_j: 100.0,
            gear: GearMode::Cycle,
            best_effort: false,
        };
        let r = problem::optimize_soc_dependent(&car, &cycle("nedc")?, &spec, 6, "V")
            .map_err(|e| e.to_string())?;
        s.rows.push(Row::fuel(
            "states/V/battery_soc_dependent/100J",
            r.result.fuel_l_per_100km,
            None,
        ));
        s.notes.push(format!("SOC-dependent battery at 100 J (6 SOC nodes): solved in {:.2} s by the vectorised segmented step.", r.result.solve_seconds));
    }
    s.notes.push("Starts count engine off -> on between steps; shifts count changes of the held gear (including at standstill, where the gear is held but the clutch is open). At zero cost the counts are those of one of many equally cheap paths.".into());
    Ok(s)
}
