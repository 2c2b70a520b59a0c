//! `derive --kind ecms|a-ecms`: the equivalence factor s (s₀ for A-ECMS) from the DP costate
//! on the training cycle, the controller run forward there, and the report comparing it with
//! the DP (what the CLI prints and the Python package's `Controller.report` holds).

use drivetrain::{Powertrain, Toggles};

/// The ECMS (or A-ECMS, `adaptive`) controller priced by the DP optimum `dp`, and the
/// report: the DP's fuel, s, and the controller's run on the training cycle against the DP.
pub fn ecms(
    car: &Powertrain,
    t: &Toggles,
    dp: &problem::Run,
    adaptive: bool,
) -> Result<(Box<dyn rules::Controller>, String), String> {
    let s = rules::equivalence_from_dp(dp).map_err(|e| e.to_string())?;
    let mut controller: Box<dyn rules::Controller> = if adaptive {
        Box::new(rules::AEcms::new(s))
    } else {
        Box::new(rules::Ecms {
            equivalence_g_per_j: s,
        })
    };
    let layout = car.layout(t, drivetrain::GearMode::Cycle);
    let prep = rules::Prepared::new(car, layout.as_ref(), &dp.problem.cycle, &Default::default())
        .map_err(|e| e.to_string())?;
    let run = prep.run(controller.as_mut()).map_err(|e| e.to_string())?;
    let same = rules::dp_fuel_by_end_soc(dp)
        .and_then(|d| d.at(run.soc_end))
        .map_err(|e| e.to_string())?;
    let dp_g = dp.result.fuel_g;
    let lines = [
        format!(
            "  DP        fuel {dp_g:.1} g ({:.3} l/100 km)",
            dp.result.fuel_l_per_100km
        ),
        format!(
            "  s         {s:.4e} g/J: the DP costate (marginal price of stored energy, central difference over ±{} SOC)",
            rules::COSTATE_DELTA_SOC
        ),
        format!(
            "  {}    fuel {:.1} g ({:.3} l/100 km), SOC-corrected {:.1} g ({:+.2} % vs DP), dSOC {:+.4} ({:+.2} % vs the DP ending there, {same:.1} g)",
            if adaptive { "a_ecms" } else { "ecms  " },
            run.fuel_g,
            run.fuel_l_per_100km,
            run.fuel_corrected_g,
            (run.fuel_corrected_g / dp_g - 1.0) * 100.0,
            run.delta_soc,
            (run.fuel_g / same - 1.0) * 100.0
        ),
        format!("  {}", controller.describe()),
    ];
    crate::checks::finite("derive", &controller)?;
    Ok((controller, lines.join("\n")))
}
