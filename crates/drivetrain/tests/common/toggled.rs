//! Runs of NEDC under toggles, and comparisons of their demands.

use drivetrain::{Demand, Infeasible, OperatingPoint, Powertrain, Toggles};

/// One step's demand and point.
pub type Run = Vec<(Demand, Result<OperatingPoint, Infeasible>)>;

/// Model V, the full IMA.
pub fn v() -> Toggles {
    Toggles::model("V").unwrap()
}

/// Every step's demand and point (internal power `ps`, engine on) under `t`.
pub fn run(car: &Powertrain, t: &Toggles, ps: f64) -> Run {
    let nedc = super::nedc(car);
    (0..nedc.n_steps())
        .filter_map(|k| {
            let d = car.demand(&nedc.step(k), car.engaged(&nedc, k), t).ok()?;
            let p = car.evaluate(&d, ps, true, t);
            Some((d, p))
        })
        .collect()
}

/// The demand as numbers, to compare between toggles.
pub fn fields(d: &Demand) -> [f64; 10] {
    [
        d.wheel_w,
        d.shaft_speed_rad_s,
        d.shaft_demand_w,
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
    a: &[(Demand, Result<OperatingPoint, Infeasible>)],
    b: &[(Demand, Result<OperatingPoint, Infeasible>)],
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

pub fn points(run: &[(Demand, Result<OperatingPoint, Infeasible>)]) -> Vec<OperatingPoint> {
    run.iter()
        .filter_map(|(_, p)| p.as_ref().ok().copied())
        .collect()
}
