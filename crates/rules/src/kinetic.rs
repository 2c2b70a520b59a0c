//! The battery energy a stop will bring back, by speed: what a charge-sustaining controller
//! keeps room for while the car moves (the kinetic-energy SOC target of A-ECMS).
//!
//! At speed v the car carries kinetic energy that braking returns in part to the battery.
//! A controller that steers to a fixed SOC holds that energy on top of its target, and the
//! last stop of a cycle leaves it in the battery (NEDC's last stop from 120 km/h puts 0.04
//! of the Civic's SOC back). Steering instead to `SOC_ref − E_rec(v) / E_cap` keeps the
//! room free, and the stop fills it (D. Ambühl, L. Guzzella, "Predictive reference signal
//! generator for hybrid electric vehicles", IEEE Trans. Veh. Technol. 58(9), 2009: the SOC
//! reference lowered by the recuperable kinetic energy).
//!
//! `E_rec(v)` is not a guess of an efficiency: it is the car's own model driven through a
//! stop from v at a nominal deceleration on a level road, every braking step taken by brake
//! energy recovery as every controller takes it ([`Decision::ber`]), the battery energy
//! summed from v down. So the motor's and battery's limits and losses, the share the
//! friction brakes keep and engine drag are the car's, and only the deceleration is assumed.

use crate::context::{Context, Decision};
use crate::drive::RunStart;
use crate::error::RulesError;
use cycles::Cycle;

/// Highest speed the table covers (m/s, 216 km/h); above it the energy at the top holds.
const TOP_SPEED_M_S: f64 = 60.0;

/// The battery energy a stop returns from each speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Recovery {
    /// Speeds (m/s), ascending from 0.
    speeds_m_s: Vec<f64>,
    /// Battery energy a stop from each speed returns (J, internal, ≥ 0, non-decreasing).
    energy_j: Vec<f64>,
}

impl Recovery {
    /// The energy (J) a stop from `speed_m_s` returns to the battery.
    pub fn at(&self, speed_m_s: f64) -> f64 {
        if self.energy_j.len() < 2 {
            return self.energy_j.first().copied().unwrap_or(0.0);
        }
        let (i, f) = interp_segment(&self.speeds_m_s, speed_m_s.clamp(0.0, TOP_SPEED_M_S));
        self.energy_j[i] + f * (self.energy_j[i + 1] - self.energy_j[i])
    }

    /// The car of `start` braking from [`TOP_SPEED_M_S`] to a stop at `decel_m_s2`, the
    /// battery at `soc`.
    pub fn of(start: &RunStart<'_>, decel_m_s2: f64, soc: f64) -> Result<Self, RulesError> {
        let n = (TOP_SPEED_M_S / decel_m_s2).ceil() as usize;
        let speeds: Vec<f64> = (0..=n)
            .map(|i| (TOP_SPEED_M_S - decel_m_s2 * i as f64).max(0.0))
            .collect();
        let stop = Cycle {
            name: "nominal stop".into(),
            grade: vec![0.0; n],
            speed_m_s: speeds,
            gear: None,
            phases: Vec::new(),
            soak_s: 0.0,
        };
        let layout = start.layout();
        let stop = layout
            .prepare_cycle(&stop)
            .map_err(|e| RulesError::Cycle(e.to_string()))?;
        let window = start.window();
        // Per step, what BER puts into the battery (≥ 0: the auxiliaries it also feeds are
        // drawn whatever the controller does).
        let gained: Vec<f64> = (0..stop.n_steps())
            .map(|k| {
                let step = layout.step(&stop, k);
                let Ok(view) = step.view() else {
                    return 0.0;
                };
                let ctx = Context::new(&view, soc, window);
                if ctx.standstill {
                    return 0.0;
                }
                let d = if ctx.braking || ctx.drive_w < 0.0 {
                    Decision::ber(&ctx)
                } else {
                    let m = Decision::motor_only(&ctx);
                    Decision {
                        motor_w: m.motor_w.min(ctx.motor_max_w),
                        ..m
                    }
                };
                let gain = |m: f64| step.internal_for_machine(m, d.engine_on, soc).ok();
                match (gain(d.motor_w), gain(0.0)) {
                    (Some(with), Some(without)) => with - without,
                    _ => 0.0,
                }
            })
            .collect();
        // Step k runs from stop.speed_m_s[k] down to [k + 1]: the energy from speed
        // [k] is what steps k.. return. Reversed, so the speeds ascend.
        let mut speeds_m_s = Vec::with_capacity(gained.len() + 1);
        let mut energy_j = Vec::with_capacity(gained.len() + 1);
        let mut total = 0.0;
        speeds_m_s.push(0.0);
        energy_j.push(0.0);
        for k in (0..gained.len()).rev() {
            total = (total + gained[k]).max(0.0);
            let v = stop.speed_m_s[k];
            if v > speeds_m_s[speeds_m_s.len() - 1] {
                speeds_m_s.push(v);
                energy_j.push(total);
            }
        }
        Ok(Self {
            speeds_m_s,
            energy_j,
        })
    }
}

/// The segment of ascending `xs` holding `x` and the fraction along it (clamped ends).
fn interp_segment(xs: &[f64], x: f64) -> (usize, f64) {
    let i = xs.partition_point(|t| *t <= x).clamp(1, xs.len() - 1) - 1;
    let (a, b) = (xs[i], xs[i + 1]);
    (i, ((x - a) / (b - a)).clamp(0.0, 1.0))
}
