//! Gear choice for traces that prescribe none: speed thresholds with hysteresis.

use serde::{Deserialize, Serialize};

use crate::cycle::Cycle;
use crate::error::CycleError;

/// A shift schedule for a manual gearbox: the speeds at which a driver changes up and down.
///
/// `upshift_m_s[i]` is the speed at or above which gear `i + 1` is left for `i + 2`;
/// `downshift_m_s[i]` the speed below which gear `i + 2` is left for `i + 1`. Each
/// downshift speed lies below its upshift speed, so a car cruising near a threshold keeps
/// its gear instead of chattering. The speed compared is each step's mean speed.
///
/// The default suits a 5-speed: up at 16 / 35 / 51 / 70 km/h, down at 10 / 25 / 40 / 55
/// km/h. The upshift speeds are the NEDC's (15, 35, 50 and 70 km/h), nudged up where the
/// regulation still holds the lower gear at that speed (steady 15 km/h in 1st, steady 50
/// km/h in 3rd), so the schedule reproduces the NEDC's gears on nearly every driven step.
/// The downshift speeds are this crate's choice for an unhurried driver: with the Civic's
/// ratios (SPEC §1: 1.241 / 0.911 / 0.756, final drive 3.0, 0.31 m wheels) 3rd, 4th and 5th
/// are left at about 800, 940 and 1070 rpm; 2nd is kept down to 10 km/h because the NEDC
/// brakes in 2nd to that speed.
///
/// ```
/// let schedule = cycles::GearSchedule::default();
/// let udds = cycles::by_name("udds")?.with_gears(&schedule);
/// assert!(udds.gear.as_ref().is_some_and(|g| g.iter().all(|&g| g <= 5)));
/// # Ok::<(), cycles::CycleError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Thresholds")]
pub struct GearSchedule {
    upshift_m_s: Vec<f64>,
    downshift_m_s: Vec<f64>,
}

/// The serialized form, checked on the way in.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Thresholds {
    upshift_m_s: Vec<f64>,
    downshift_m_s: Vec<f64>,
}

impl TryFrom<Thresholds> for GearSchedule {
    type Error = CycleError;

    fn try_from(t: Thresholds) -> Result<Self, CycleError> {
        Self::new(t.upshift_m_s, t.downshift_m_s)
    }
}

impl Default for GearSchedule {
    fn default() -> Self {
        let kmh = |v: &[f64]| v.iter().map(|x| x / 3.6).collect();
        Self {
            upshift_m_s: kmh(&[16.0, 35.0, 51.0, 70.0]),
            downshift_m_s: kmh(&[10.0, 25.0, 40.0, 55.0]),
        }
    }
}

impl GearSchedule {
    /// A schedule from its thresholds (m/s), one pair per gear change: both lists rising,
    /// each downshift below its upshift, all finite, upshifts above 0, downshifts at least 0.
    pub fn new(upshift_m_s: Vec<f64>, downshift_m_s: Vec<f64>) -> Result<Self, CycleError> {
        let bad = |rule: String| Err(CycleError::InvalidSchedule { rule });
        if upshift_m_s.len() != downshift_m_s.len() {
            return bad(format!(
                "{} upshift and {} downshift speeds (one of each per gear change)",
                upshift_m_s.len(),
                downshift_m_s.len()
            ));
        }
        if upshift_m_s.len() >= usize::from(u8::MAX) {
            return bad(format!("{} gears are more than 255", upshift_m_s.len() + 1));
        }
        for (i, (&up, &down)) in upshift_m_s.iter().zip(&downshift_m_s).enumerate() {
            let (lo, hi) = (i + 1, i + 2);
            let (up_s, down_s) = (interp::Shown(up), interp::Shown(down));
            if !up.is_finite() || up <= 0.0 {
                return bad(format!(
                    "upshift {lo}->{hi} at {up_s} m/s (must be finite and above 0)"
                ));
            }
            if !down.is_finite() || down < 0.0 {
                return bad(format!(
                    "downshift {hi}->{lo} at {down_s} m/s (must be finite and at least 0)"
                ));
            }
            if down >= up {
                return bad(format!(
                    "downshift {hi}->{lo} at {down_s} m/s is not below upshift {lo}->{hi} at {up_s} m/s"
                ));
            }
        }
        for (name, list) in [("upshift", &upshift_m_s), ("downshift", &downshift_m_s)] {
            if let Some(i) = list.windows(2).position(|w| w[1] <= w[0]) {
                return bad(format!(
                    "{name} speeds must rise with the gear, but gear change {} is at {} m/s \
                     and gear change {} at {} m/s",
                    i + 1,
                    interp::Shown(list[i]),
                    i + 2,
                    interp::Shown(list[i + 1])
                ));
            }
        }
        Ok(Self {
            upshift_m_s,
            downshift_m_s,
        })
    }

    /// Upshift speeds (m/s), from 1->2 on.
    pub fn upshift_m_s(&self) -> &[f64] {
        &self.upshift_m_s
    }

    /// Downshift speeds (m/s), from 2->1 on.
    pub fn downshift_m_s(&self) -> &[f64] {
        &self.downshift_m_s
    }

    /// Forward gears the schedule covers.
    pub fn n_gears(&self) -> u8 {
        // `new` keeps the count within u8.
        u8::try_from(self.upshift_m_s.len() + 1).unwrap_or(u8::MAX)
    }

    /// A gear for each step of `cycle`: 0 at standstill, moving off in 1st, then up or down
    /// as the step's mean speed crosses the thresholds (several gears at once if it jumps).
    pub fn gears(&self, cycle: &Cycle) -> Vec<u8> {
        let top = self.n_gears();
        let mut gear = 0u8;
        cycle
            .steps()
            .map(|step| {
                if step.is_standstill() {
                    gear = 0;
                    return 0;
                }
                let v = step.speed_m_s;
                gear = gear.max(1);
                while gear < top && v >= self.upshift_m_s[usize::from(gear) - 1] {
                    gear += 1;
                }
                while gear > 1 && v < self.downshift_m_s[usize::from(gear) - 2] {
                    gear -= 1;
                }
                gear
            })
            .collect()
    }
}
