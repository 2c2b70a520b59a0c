//! Runs of NEDC under toggles, and comparisons of their demands.

use drivetrain::{GearMode, Infeasible, OperatingPoint, Powertrain, StepView, Toggles};

/// One step's view (the demand in the prescribed gear) and point.
pub type Run = Vec<(StepView, Result<OperatingPoint, Infeasible>)>;

/// Model V, the full IMA.
pub fn v() -> Toggles {
    Toggles::model("V").unwrap()
}

/// Every step's demand and point (internal power `ps`, engine on) under `t`.
pub fn run(car: &Powertrain, t: &Toggles, ps: f64) -> Run {
    let nedc = super::nedc(car);
    let layout = car.layout(t, GearMode::Cycle);
    let soc = car.battery().map_or(0.5, |b| b.soc_initial);
    (0..nedc.n_steps())
        .filter_map(|k| {
            let step = layout.step(&nedc, k);
            let d = step.view().ok()?;
            let p = step.at(ps, true, soc);
            Some((d, p))
        })
        .collect()
}

/// The demand as numbers, to compare between toggles.
pub fn fields(d: &StepView) -> [f64; 10] {
    [
        d.wheel_w,
        d.shaft_speed_rad_s,
        d.drive_w,
        d.transmission_loss_w,
        d.clutch_loss_w,
        d.drag_w,
        d.wheel_brake_w,
        d.aux_electric_w,
        d.aux_shaft_w,
        f64::from(u8::from(d.braking)),
    ]
}

/// Asserts both runs have the same demands, except the fields named by index.
pub fn same_demands(
    a: &[(StepView, Result<OperatingPoint, Infeasible>)],
    b: &[(StepView, Result<OperatingPoint, Infeasible>)],
    except: &[usize],
) {
    assert_eq!(a.len(), b.len());
    for ((da, _), (db, _)) in a.iter().zip(b) {
        let (fa, fb) = (fields(da), fields(db));
        for i in (0..fa.len()).filter(|i| !except.contains(i)) {
            assert_eq!(fa[i], fb[i], "step {}: demand field {i}", da.k);
        }
        assert_eq!(da.clutch, db.clutch);
    }
}

pub fn points(run: &[(StepView, Result<OperatingPoint, Infeasible>)]) -> Vec<OperatingPoint> {
    run.iter()
        .filter_map(|(_, p)| p.as_ref().ok().copied())
        .collect()
}
