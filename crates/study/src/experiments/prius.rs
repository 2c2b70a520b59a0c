//! The Toyota Prius of Appendix F (the paper): the DP optimum of its power split on NEDC and
//! FTP-75, with the engine on Ω and with a free engine speed, the THS baseline controller,
//! and the E-CVT's efficiency at steady speed against the IMA's CVT (the paper's fig. 10).

use super::Ctx;
use super::{cycle, dp, toggles};
use crate::figures::Series;
use crate::plots;
use crate::row::{Row, Section};
use drivetrain::EngineSpeed;
use performance::{steady_curve, SteadyCurve};

pub fn prius(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section {
        what: format!("The Prius of the paper (preset `prius_ths`: Table 2 body, ADVISOR's 1997 maps scaled to the paper's 50 kW motor and 22 kW generator, 28 NiMH modules): DP at {:.0} J with the engine on Ω and with a free engine speed (`--engine-speed optimal`), the THS baseline (`--controller ths`, ADVISOR PTC_PRIUS_JPN's thresholds), and the E-CVT's efficiency at steady speed against the Civic IMA's CVT (battery idle, auxiliaries off).", ctx.grid_j),
        ..Section::default()
    };
    let prius = ctx.car("prius_ths")?;
    let civic = ctx.car("civic_ima_mt")?;
    let v = toggles("V")?;
    let cycles: &[&str] = if ctx.quick {
        &["nedc"]
    } else {
        &["nedc", "ftp75"]
    };
    for name in cycles {
        let c = cycle(name)?;
        let run = dp(&prius, &c, v, ctx.grid_j, "V")?;
        s.rows.push(Row::fuel(
            format!("F.ths/{name}/dp"),
            run.result.fuel_l_per_100km,
            None,
        ));
        let mut ths = rules::controller_by_name_or_path("ths").map_err(|e| e.to_string())?;
        let r = rules::simulate(&prius, &c, ths.as_mut(), &v, &Default::default())
            .map_err(|e| e.to_string())?;
        s.rows.push(Row::fuel(
            format!("F.ths/{name}/ths_baseline"),
            r.fuel_corrected_l_per_100km,
            None,
        ));
        s.rows.push(Row::other(
            format!("F.ths/{name}/ths_baseline_vs_dp"),
            "gap",
            "%",
            (r.fuel_corrected_g / run.result.fuel_g - 1.0) * 100.0,
            None,
        ));
        if *name == "nedc" {
            let ima = dp(&civic, &c, v, ctx.grid_j, "V")?;
            s.rows.push(Row::other(
                "F.ths/nedc/dp_vs_civic_ima",
                "gap",
                "%",
                (run.result.fuel_l_per_100km / ima.result.fuel_l_per_100km - 1.0) * 100.0,
                None,
            ));
            let mut free = v;
            free.engine_speed = EngineSpeed::Optimal;
            let opt = dp(&prius, &c, free, ctx.grid_j, "V")?;
            s.rows.push(Row::fuel(
                "F.ths/nedc/dp_engine_speed_optimal",
                opt.result.fuel_l_per_100km,
                None,
            ));
        }
    }
    // The 1997 car exactly as ADVISOR assembles it: a check on the data path.
    let jpn = dp(&ctx.car("prius_jpn")?, &cycle("nedc")?, v, ctx.grid_j, "V")?;
    s.rows.push(Row::fuel(
        "F.ths/prius_jpn/nedc/dp",
        jpn.result.fuel_l_per_100km,
        None,
    ));
    ecvt_rows(ctx, &mut s)?;
    s.notes.push("The catalogue gives the (second-generation) Prius 4.3 l/100 km combined. Our DP optimum is lower for reasons the model states: it knows the whole cycle, the engine is warm from the start (type approval starts cold), engine and generator inertias are left out (their speeds are controls here), the 1997 engine map (43 kW, ADVISOR FC_PRIUS_JPN) replaces the 57 kW second-generation engine, and the battery is held SOC-neutral exactly; the THS baseline, a causal controller on the same model, shows how much of the gap is the optimum's foresight.".into());
    s.notes.push("The E-CVT's efficiency is wheel power over engine power with the battery idle and the engine on Ω: below the speed where EM1 stops, part of the engine's power goes through EM1 and EM2; above it EM1 motors and power recirculates. Ω runs the engine at its lowest-consumption speed for the power, which at high road speed and low load means a slow engine and a fast, backwards-turning EM1: our dip is deeper than the paper's, and a free engine speed (`--engine-speed optimal`) avoids most of it.".into());
    Ok(s)
}

fn ecvt_rows(ctx: &Ctx<'_>, s: &mut Section) -> Result<(), String> {
    let prius = ctx.car("prius_ths")?;
    let ima = ctx.car("civic_ima_cvt")?;
    let a = steady_curve(&prius, EngineSpeed::Ool);
    let free = steady_curve(&prius, EngineSpeed::Optimal);
    let b = steady_curve(&ima, EngineSpeed::Ool);
    // The paper compares mean efficiencies as a difference: percentage points.
    let points = |x: &SteadyCurve| {
        let (ma, mb, _) = x.mean_gain(&b);
        (ma - mb) * 100.0
    };
    let (gain, gain_free) = (points(&a), points(&free));
    // A curve without recirculation has no such speed: no row rather than a NaN.
    let speeds = [
        (
            "F.ecvt/recirculation_onset_rad_s",
            a.recirculation_from_wheel_rad_s,
            13.4,
        ),
        (
            "F.ecvt/least_efficient_rad_s",
            a.least_efficient_recirculating_wheel_rad_s,
            63.0,
        ),
    ];
    for (id, w, paper) in speeds {
        if let Some(w) = w {
            s.rows
                .push(Row::other(id, "wheel speed", "rad/s", w, Some(paper)));
        }
    }
    s.rows.push(Row::other(
        "F.ecvt/mean_gain_pct",
        "mean efficiency difference",
        "%",
        gain,
        Some(5.0),
    ));
    s.rows.push(Row::other(
        "F.ecvt/mean_gain_pct/engine_speed_optimal",
        "mean efficiency difference",
        "%",
        gain_free,
        None,
    ));
    let pts = |c: &SteadyCurve| {
        c.points
            .iter()
            .map(|p| (p.wheel_rad_s, p.efficiency))
            .collect()
    };
    plots::curve(
        ctx.figures_dir,
        "ecvt_efficiency.svg",
        "Transmission efficiency at steady speed (battery idle, auxiliaries off)",
        "wheel speed [rad/s]",
        "wheel power / engine power [-]",
        vec![
            Series::line("Prius E-CVT, engine on Ω", pts(&a)),
            Series::line("Prius E-CVT, cheapest of Ω and 12 fixed speeds", pts(&free)),
            Series::line("Civic IMA push-belt CVT", pts(&b)),
        ],
    )?;
    s.figures.push((
        "ecvt_efficiency.svg".into(),
        "E-CVT against CVT efficiency at steady speed (paper fig. 10)".into(),
    ));
    let mut csv = String::from("wheel_rad_s,speed_km_h,ecvt_efficiency,generator_rad_s,ecvt_free_efficiency,cvt_efficiency\n");
    for p in &a.points {
        let find = |c: &SteadyCurve| {
            c.at(p.wheel_rad_s)
                .map_or(String::new(), |q| q.efficiency.to_string())
        };
        csv.push_str(&format!(
            "{},{},{},{},{},{}\n",
            p.wheel_rad_s,
            p.speed_km_h,
            p.efficiency,
            p.generator_rad_s.map_or(String::new(), |g| g.to_string()),
            find(&free),
            find(&b)
        ));
    }
    s.csv.push(("ecvt_efficiency.csv".into(), csv.into_bytes()));
    Ok(())
}
