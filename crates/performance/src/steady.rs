//! A transmission's efficiency at steady speed (the Appendix F paper's figure 10): wheel power
//! over engine power with the engine on its line (or free, where the layout leaves it free),
//! the battery idle and the auxiliaries off, and where power recirculates (EM1 turning
//! backwards with the engine running). `cargo xtask ecvt` prints it; the study's `F.ths`
//! compares the power split's E-CVT with the IMA's CVT on it.
//!
//! Like the full-throttle run, it asks the vehicle only through the drivetrain's
//! [`Layout`](drivetrain::Layout) / [`StepModel`](drivetrain::StepModel) interface: each
//! speed is one constant-speed [`cycles::Step`], driven by the cheapest point that keeps the
//! engine on and the battery at zero power.

use drivetrain::{EngineSpeed, GearMode, Powertrain, Query, Toggles};
use serde::Serialize;

/// Wheel speeds of the curve (rad/s): 3 to 130 (1 to 40 m/s on a 0.31 m wheel).
pub const WHEEL_SPEEDS_RAD_S: std::ops::RangeInclusive<u32> = 3..=130;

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
pub fn steady(car: &Powertrain, wheel_rad_s: f64, speed: EngineSpeed) -> Option<SteadyPoint> {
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
pub struct SteadyCurve {
    /// Vehicle name.
    pub vehicle: String,
    /// The points the car can drive.
    pub points: Vec<SteadyPoint>,
    /// Lowest wheel speed at which EM1 turns backwards (power recirculates).
    pub recirculation_from_wheel_rad_s: Option<f64>,
    /// Wheel speed of the least efficient point with power recirculating.
    pub least_efficient_recirculating_wheel_rad_s: Option<f64>,
}

/// The curve of `car` over [`WHEEL_SPEEDS_RAD_S`], the engine speed on Ω or free (where
/// the layout leaves it free).
pub fn steady_curve(car: &Powertrain, speed: EngineSpeed) -> SteadyCurve {
    let points: Vec<SteadyPoint> = WHEEL_SPEEDS_RAD_S
        .filter_map(|w| steady(car, f64::from(w), speed))
        .collect();
    let back = |p: &&SteadyPoint| p.generator_rad_s.is_some_and(|g| g < 0.0);
    SteadyCurve {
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

impl SteadyCurve {
    /// The efficiency at a wheel speed of the curve, if the car drives it.
    pub fn at(&self, wheel_rad_s: f64) -> Option<&SteadyPoint> {
        self.points.iter().find(|q| q.wheel_rad_s == wheel_rad_s)
    }

    /// Mean efficiency of this curve and of `other` over the wheel speeds both drive, and
    /// this one's gain over the other in %.
    pub fn mean_gain(&self, other: &SteadyCurve) -> (f64, f64, f64) {
        let both: Vec<(f64, f64)> = self
            .points
            .iter()
            .filter_map(|p| {
                other
                    .at(p.wheel_rad_s)
                    .map(|q| (p.efficiency, q.efficiency))
            })
            .collect();
        let n = both.len().max(1) as f64;
        let ma = both.iter().map(|x| x.0).sum::<f64>() / n;
        let mb = both.iter().map(|x| x.1).sum::<f64>() / n;
        (ma, mb, (ma / mb - 1.0) * 100.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use drivetrain::VehicleFile;

    fn car(name: &str) -> Powertrain {
        Powertrain::assemble(VehicleFile::resolve(name).unwrap()).unwrap()
    }

    /// Below the speed where EM1 stops the power split does not recirculate; the CVT never
    /// does (it has no generator); every efficiency is a share of the engine's power.
    #[test]
    fn the_power_split_recirculates_above_a_speed_and_the_cvt_never() {
        let ths = steady_curve(&car("prius_ths"), EngineSpeed::Ool);
        let cvt = steady_curve(&car("civic_ima_cvt"), EngineSpeed::Ool);
        let onset = ths.recirculation_from_wheel_rad_s.expect("recirculates");
        assert!(ths
            .points
            .iter()
            .filter(|p| p.wheel_rad_s < onset)
            .all(|p| p.generator_rad_s.is_some_and(|g| g >= 0.0)));
        assert!(cvt.recirculation_from_wheel_rad_s.is_none());
        assert!(cvt.points.iter().all(|p| p.generator_rad_s.is_none()));
        for p in ths.points.iter().chain(&cvt.points) {
            assert!(p.efficiency > 0.0 && p.efficiency < 1.0, "{p:?}");
            approx::assert_relative_eq!(p.speed_km_h, p.wheel_rad_s * 0.31 * 3.6, epsilon = 1e-9);
        }
        let (a, b, gain) = ths.mean_gain(&cvt);
        approx::assert_relative_eq!(gain, (a / b - 1.0) * 100.0);
        let (self_a, self_b, zero) = cvt.mean_gain(&cvt);
        assert_eq!((self_a, zero), (self_b, 0.0));
    }
}
