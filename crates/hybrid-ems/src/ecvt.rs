//! The E-CVT curve (`ecvt`): a transmission's efficiency at steady speed (the paper's
//! figure 10): wheel power over engine power with the engine on its line, the battery idle and the
//! auxiliaries off, for a power split's E-CVT against another car (the IMA's CVT), and where
//! power recirculates (EM1 turning backwards with the engine running).

use drivetrain::{EngineSpeed, GearMode, Powertrain, Query, Toggles};
use serde::Serialize;

/// Wheel speeds of the curve (rad/s): 3 to 130 (1 to 40 m/s on a 0.31 m wheel).
pub const ECVT_WHEEL_SPEEDS_RAD_S: std::ops::RangeInclusive<u32> = 3..=130;

/// One steady speed.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SteadyPoint {
    /// Wheel speed.
    pub wheel_rad_s: f64,
    /// Road speed.
    pub speed_km_h: f64,
    /// Road load at the wheels.
    pub wheel_w: f64,
    /// Engine power that drives it.
    pub engine_w: f64,
    /// wheel / engine.
    pub efficiency: f64,
    /// EM1's speed, where the car has a generator (< 0: power recirculates).
    pub generator_rad_s: Option<f64>,
}

/// The car at a steady wheel speed, or `None` where it cannot drive it this way.
pub fn ecvt_steady(car: &Powertrain, wheel_rad_s: f64, speed: EngineSpeed) -> Option<SteadyPoint> {
    let t = Toggles {
        auxiliaries: false,
        engine_speed: speed,
        ..Toggles::default()
    };
    let layout = car.layout(&t, GearMode::Cycle);
    let v = wheel_rad_s * car.body().wheel_radius_m;
    let step = cycles::Step {
        k: 0,
        speed_m_s: v,
        accel_m_s2: 0.0,
        v_start_m_s: v,
        v_end_m_s: v,
        grade: 0.0,
        gear: None,
        distance_m: v,
    };
    // A stepped gearbox is driven in its top gear that the engine can pull.
    let gears = match car.transmission().ratios() {
        components::Ratios::Discrete(g) => (1..=g.len() as u8).rev().collect(),
        components::Ratios::Continuous { .. } | components::Ratios::Planetary { .. } => vec![1],
    };
    let soc = car.battery().map_or(0.5, |b| b.soc_initial);
    let q = Query {
        engine_on: Some(true),
        ..Query::at_soc(soc)
    };
    let p = gears
        .into_iter()
        .find_map(|g| layout.step_of(step, Some(g)).best(0.0, &q).ok())?;
    (p.engine_w > 0.0).then(|| SteadyPoint {
        wheel_rad_s,
        speed_km_h: v * 3.6,
        wheel_w: p.wheel_w,
        engine_w: p.engine_w,
        efficiency: p.wheel_w / p.engine_w,
        generator_rad_s: p.machine("generator").map(|m| m.speed_rad_s),
    })
}

/// The curve of one car and what it says.
#[derive(Debug, Clone, Serialize)]
pub struct EcvtCurve {
    /// Vehicle name.
    pub vehicle: String,
    /// The points the car can drive.
    pub points: Vec<SteadyPoint>,
    /// Lowest wheel speed at which EM1 turns backwards (power recirculates).
    pub recirculation_from_wheel_rad_s: Option<f64>,
    /// Wheel speed of the least efficient point with power recirculating.
    pub least_efficient_recirculating_wheel_rad_s: Option<f64>,
}

/// The curve of `car` over [`ECVT_WHEEL_SPEEDS_RAD_S`], the engine speed on Ω or free (where
/// the layout leaves it free).
pub fn ecvt_curve(car: &Powertrain, speed: EngineSpeed) -> EcvtCurve {
    let points: Vec<SteadyPoint> = ECVT_WHEEL_SPEEDS_RAD_S
        .filter_map(|w| ecvt_steady(car, f64::from(w), speed))
        .collect();
    let back = |p: &&SteadyPoint| p.generator_rad_s.is_some_and(|g| g < 0.0);
    EcvtCurve {
        vehicle: car.name().to_string(),
        recirculation_from_wheel_rad_s: points.iter().find(back).map(|p| p.wheel_rad_s),
        least_efficient_recirculating_wheel_rad_s: points
            .iter()
            .filter(back)
            .min_by(|a, b| a.efficiency.total_cmp(&b.efficiency))
            .map(|p| p.wheel_rad_s),
        points,
    }
}

/// Mean efficiency of each curve over the wheel speeds both drive, and the first's gain over
/// the second in %.
pub fn ecvt_mean_gain(a: &EcvtCurve, b: &EcvtCurve) -> (f64, f64, f64) {
    let both: Vec<(f64, f64)> = a
        .points
        .iter()
        .filter_map(|p| {
            b.points
                .iter()
                .find(|q| q.wheel_rad_s == p.wheel_rad_s)
                .map(|q| (p.efficiency, q.efficiency))
        })
        .collect();
    let n = both.len().max(1) as f64;
    let ma = both.iter().map(|x| x.0).sum::<f64>() / n;
    let mb = both.iter().map(|x| x.1).sum::<f64>() / n;
    (ma, mb, (ma / mb - 1.0) * 100.0)
}
