//! Beyond the thesis: how much of the DP's advantage a preview of the route buys. The
//! receding-horizon DP (`horizon_dp`) with previews from a few seconds to the whole cycle,
//! on the cars and cycles of `studies/thesis/horizon.json`, driven on the DP's own model and
//! set against the DP optimum ending at the SOC the run ends at.

experiment!(
    215,
    "horizon",
    horizon,
    "Preview horizon: the receding-horizon DP from 5 s to the whole cycle"
);

use super::{cycle, dp, toggles, Ctx};
use crate::figures::Series;
use crate::plots;
use crate::row::{Row, Section};
use hybrid_ems::SimOptions;
use serde::Deserialize;

/// `studies/thesis/horizon.json`: the cars, cycles, previews and grids of the series.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Horizon {
    /// The presets, each with the short name of its rows.
    vehicles: Vec<Car>,
    /// The thesis model.
    model: String,
    /// The cycles, and those under `--quick`.
    cycles: Vec<String>,
    quick_cycles: Vec<String>,
    /// The previews (s); the whole cycle is added as the last.
    horizons_s: Vec<f64>,
    quick_horizons_s: Vec<f64>,
    /// The grid of the DP and of every window by default, and under `--fine` (`--quick`
    /// runs on the study's quick grid).
    grid_j: f64,
    fine_grid_j: f64,
    /// The cycle whose DP costate prices the windows' ends (s₀ of A-ECMS's law).
    costate_cycle: String,
}

/// A car of the series.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Car {
    /// The preset.
    preset: String,
    /// Its name in row ids and the figure.
    short: String,
}

/// The gap to the DP (%, at the same end SOC) of each preview on each cycle for each car.
pub fn horizon(ctx: &Ctx<'_>, plan: &Horizon) -> Result<Section, String> {
    let grid = if ctx.quick {
        ctx.grid_j
    } else if ctx.fine {
        plan.fine_grid_j
    } else {
        plan.grid_j
    };
    let mut s = Section { what: format!("The receding-horizon DP (`horizon_dp`, model {}): every step the DP over the next H seconds of the cycle from the battery's present SOC, the window's end priced by A-ECMS's law with s₀ the DP costate on {}, the first control applied, driven on the DP's own model (the state moves as the controls say, each step costs what the DP's cost matrix says), so its fuel compares exactly with the DP optimum ending at the SOC the run ends at, on the same {grid} J grid{}. The last preview is the whole cycle, where the controller is the DP (gap 0). A short preview is priced mostly by the terminal law at the window's end; the gap it leaves is what a longer preview buys.", plan.model, plan.costate_cycle, if ctx.fine || ctx.quick { "" } else { " (`--fine` runs the series at 100 J)" }), ..Section::default() };
    let t = toggles(&plan.model)?;
    let cycles = ctx.pick(&plan.cycles, &plan.quick_cycles);
    let previews = ctx.pick(&plan.horizons_s, &plan.quick_horizons_s);
    for car in &plan.vehicles {
        let v = ctx.car(&car.preset)?;
        let training = dp(&v, &cycle(&plan.costate_cycle)?, t, grid, &plan.model)?;
        let s0 = hybrid_ems::equivalence_from_dp(&training).map_err(|e| e.to_string())?;
        let mut series = Vec::new();
        for name in cycles {
            let cyc = cycle(name)?;
            let best = dp(&v, &cyc, t, grid, &plan.model)?;
            let end = hybrid_ems::dp_fuel_by_end_soc(&best).map_err(|e| e.to_string())?;
            let whole = cyc.n_steps() as f64;
            let hs: Vec<f64> = previews.iter().copied().chain([whole]).collect();
            let runs = hybrid_ems::with_prepared(&v, &cyc, &t, &SimOptions::default(), |p| {
                hs.iter()
                    .map(|&h| p.horizon_on_grid(h, grid, s0))
                    .collect::<hybrid_ems::Result<Vec<_>>>()
            })
            .map_err(|e| format!("{} on {name}: {e}", car.preset))?;
            let mut points = Vec::new();
            for (&h, r) in hs.iter().zip(&runs) {
                let same = end.at(r.soc_end).map_err(|e| e.to_string())?;
                let gap = (r.trace.planned_fuel_g / same - 1.0) * 100.0;
                let label = if h == whole {
                    "whole".to_owned()
                } else {
                    format!("{h}s")
                };
                s.rows.push(Row::other(
                    format!("horizon/{}/{name}/{label}", car.short),
                    "fuel above the DP at the same end SOC",
                    "%",
                    gap,
                ));
                points.push((h.log10(), gap));
            }
            series.push(Series::line(name, points));
        }
        let file = format!("horizon_{}.svg", car.short.to_lowercase());
        plots::curve(
            ctx.figures_dir,
            &file,
            &format!("{}: receding-horizon DP against the DP optimum", car.preset),
            "log10(preview / s); the last point is the whole cycle",
            "fuel above the DP at the same end SOC [%]",
            series,
        )?;
        s.figures.push((
            file,
            format!(
                "{}: fuel above the DP against the preview horizon",
                car.short
            ),
        ));
    }
    Ok(s)
}
