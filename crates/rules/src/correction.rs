//! The SOC correction of fuel (thesis §6.1.1, fig. 6.4): a run that ends with less (more)
//! battery energy than it started with is charged (credited) the fuel that would store the
//! difference at the most efficient charging power.

use crate::error::RulesError;
use drivetrain::{ChargeRange, GearMode, Layout, Powertrain, Toggles};
use serde::Serialize;

/// Charging power step of the search (W).
const POWER_STEP_W: f64 = 100.0;
/// Speeds tried per charging power.
const N_SPEEDS: usize = 40;

/// One charging operating point: the engine drives the motor as a generator with the clutch
/// open (nothing else on the shaft), the battery stores what reaches it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChargePoint {
    /// Engine power P_charge = P_ice (W), all of it into the motor.
    pub engine_w: f64,
    /// Engine and motor speed (rad/s).
    pub speed_rad_s: f64,
    /// Fuel flow (g/s).
    pub fuel_g_s: f64,
    /// Power stored in the battery, internal P_s (W).
    pub stored_w: f64,
    /// η_charge = η_ICE · η_EM · η_batt = stored / (fuel · LHV).
    pub efficiency: f64,
    /// Fuel per joule stored (g/J): the price of battery energy in the SOC correction.
    pub fuel_g_per_j: f64,
}

/// η_charge over charging power, thesis fig. 6.4: for each engine power from 100 W to what
/// the generating path can take, the best speed (within the layout's charging range), the
/// battery at its initial SOC, auxiliaries left out (they load the battery whatever the
/// charging). Errors only for a car without motor and battery.
pub fn charging_curve(car: &Powertrain, t: &Toggles) -> Result<Vec<ChargePoint>, RulesError> {
    if !car.is_hybrid() {
        return Err(RulesError::NotHybrid(car.name().to_string()));
    }
    let layout = car.layout(t, GearMode::Cycle);
    let range = layout.charge_range();
    let n_p = (range.power_max_w / POWER_STEP_W).floor().clamp(0.0, 1e5) as usize;
    Ok((1..=n_p)
        .filter_map(|ip| charge_point_at(car, layout.as_ref(), &range, ip as f64 * POWER_STEP_W))
        .collect())
}

/// The best speed for charging with engine power `p`, or `None` if no speed can.
fn charge_point_at(
    car: &Powertrain,
    layout: &dyn Layout,
    range: &ChargeRange,
    p: f64,
) -> Option<ChargePoint> {
    let soc = car.battery()?.soc_initial;
    let (w_lo, w_hi) = (range.speed_min_rad_s, range.speed_max_rad_s);
    let lhv = car.engine().lhv_j_g;
    let mut best: Option<ChargePoint> = None;
    for is in 0..N_SPEEDS {
        let w = w_lo + (w_hi - w_lo) * is as f64 / (N_SPEEDS - 1) as f64;
        let Some((fuel, stored)) = layout.standstill_charge(p, w, soc) else {
            continue;
        };
        if fuel <= 0.0 || stored <= 0.0 {
            continue;
        }
        let eta = stored / (fuel * lhv);
        if best.is_none_or(|b| eta > b.efficiency) {
            best = Some(ChargePoint {
                engine_w: p,
                speed_rad_s: w,
                fuel_g_s: fuel,
                stored_w: stored,
                efficiency: eta,
                fuel_g_per_j: fuel / stored,
            });
        }
    }
    best
}

/// The most efficient charging point of [`charging_curve`] (the thesis finds 10 kW at
/// 0.737 g/s).
///
/// ```no_run
/// use drivetrain::{Powertrain, Toggles, VehicleFile};
/// let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap();
/// let cp = rules::charging_optimum(&car, &Toggles::model("V").unwrap()).unwrap();
/// println!("charge at {:.1} kW: {:.3} g/s, eta {:.3}", cp.engine_w / 1e3, cp.fuel_g_s, cp.efficiency);
/// ```
pub fn charging_optimum(car: &Powertrain, t: &Toggles) -> Result<ChargePoint, RulesError> {
    charging_optimum_of(car, car.layout(t, GearMode::Cycle).as_ref())
}

/// [`charging_optimum`] for the car under an assembled layout.
pub(crate) fn charging_optimum_of(
    car: &Powertrain,
    layout: &dyn Layout,
) -> Result<ChargePoint, RulesError> {
    if !car.is_hybrid() {
        return Err(RulesError::NotHybrid(car.name().to_string()));
    }
    // Coarse powers first, then every power step around the best coarse one: the same
    // optimum as the whole curve where η_charge has one peak (tested), at a third of the cost.
    let coarse = 5.0 * POWER_STEP_W;
    let range = layout.charge_range();
    let best_of = |powers: &mut dyn Iterator<Item = f64>| -> Option<ChargePoint> {
        powers
            .filter_map(|p| charge_point_at(car, layout, &range, p))
            .reduce(|a, b| if b.efficiency > a.efficiency { b } else { a })
    };
    let p_max = range.power_max_w;
    let n = (p_max / coarse).floor().clamp(0.0, 1e5) as usize;
    let first = best_of(&mut (1..=n).map(|i| i as f64 * coarse));
    let around = first.map(|b| b.engine_w);
    let fine = around.and_then(|c| {
        let lo = ((c - coarse) / POWER_STEP_W).round().max(1.0) as usize;
        let hi = ((c + coarse) / POWER_STEP_W)
            .round()
            .min((p_max / POWER_STEP_W).floor()) as usize;
        best_of(&mut (lo..=hi).map(|i| i as f64 * POWER_STEP_W))
    });
    fine.or(first)
        .ok_or_else(|| RulesError::Derive(format!("{}: no feasible charging point", car.name())))
}

/// The charging optimum from the whole curve (the reference [`charging_optimum`] must match).
pub fn charging_optimum_exhaustive(
    car: &Powertrain,
    t: &Toggles,
) -> Result<ChargePoint, RulesError> {
    charging_curve(car, t)?
        .into_iter()
        .reduce(|a, b| if b.efficiency > a.efficiency { b } else { a })
        .ok_or_else(|| RulesError::Derive(format!("{}: no feasible charging point", car.name())))
}

/// Fuel (g) to add for a change `delta_energy_j` of stored battery energy over a run:
/// a deficit (ΔE < 0) costs `−ΔE · fuel_g_per_j`; a surplus is credited at the same price
/// (as the thesis does for its torque split, 4.62 → 4.61 l/100 km), so the correction is zero
/// at ΔE = 0, odd in ΔE and grows linearly with |ΔE|.
pub fn soc_correction_g(delta_energy_j: f64, charge: &ChargePoint) -> f64 {
    -delta_energy_j * charge.fuel_g_per_j
}
