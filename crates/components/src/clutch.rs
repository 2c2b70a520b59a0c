//! The clutch role: when it is open, when it slips, and what slipping costs (thesis eq. 2.6).

use crate::error::{check, FieldError};
use crate::registry::Kind;
use crate::scale::{Scale, Scaled};
use serde::{Deserialize, Serialize};

/// A launch clutch between the gearbox and the wheels.
#[typetag::serde(tag = "type")]
pub trait Clutch: Send + Sync + std::fmt::Debug {
    /// Checks the data; paths in the error are relative to the component.
    fn validate(&self) -> Result<(), FieldError>;
    /// Wheel speed from which the clutch can be closed.
    fn engage_wheel_speed_rad_s(&self) -> f64;
    /// The same clutch scaled; no kind scales yet, so each refuses.
    fn scaled(&self, scale: &Scale) -> Result<Scaled<Box<dyn Clutch>>, FieldError> {
        Err(scale.refused(self.typetag_name()))
    }
    /// Power lost slipping: `(ω_in − ω_out)·T`, with `ω_in` the speed the input is held at.
    fn slip_loss_w(&self, input_speed_rad_s: f64, output_speed_rad_s: f64, torque_nm: f64) -> f64 {
        ((input_speed_rad_s - output_speed_rad_s) * torque_nm).max(0.0)
    }
    /// The speed the input (engine) side is held at while slipping with `torque_nm` through
    /// the clutch and its output at `output_speed_rad_s`: idle speed (or the output's, if
    /// faster) where `capacity_nm` — the most torque the input side gives at a speed —
    /// covers the torque there; else, as a driver raises the revs for a hard launch, the
    /// lowest speed up to `max_speed_rad_s` where it covers the torque with a 1 % reserve
    /// (so that a controller's discrete battery powers can reach it), or where none has the
    /// reserve, the speed of the most torque if that covers it. Where no speed covers the
    /// torque, idle speed, and the step is infeasible as it stands.
    fn slip_speed_rad_s(
        &self,
        output_speed_rad_s: f64,
        idle_speed_rad_s: f64,
        torque_nm: f64,
        max_speed_rad_s: f64,
        capacity_nm: &dyn Fn(f64) -> f64,
    ) -> f64 {
        let base = output_speed_rad_s.max(idle_speed_rad_s);
        if capacity_nm(base) >= torque_nm || max_speed_rad_s <= base {
            return base;
        }
        let n = 400;
        let speed = |i: u32| base + (max_speed_rad_s - base) * f64::from(i) / f64::from(n);
        let need = 1.01 * torque_nm;
        let mut most = (base, capacity_nm(base));
        for i in 1..=n {
            let (lo, hi) = (speed(i - 1), speed(i));
            let c = capacity_nm(hi);
            if c >= need {
                let (mut a, mut b) = (lo, hi);
                for _ in 0..40 {
                    let m = 0.5 * (a + b);
                    if capacity_nm(m) >= need {
                        b = m;
                    } else {
                        a = m;
                    }
                }
                return b;
            }
            if c > most.1 {
                most = (hi, c);
            }
        }
        if most.1 >= torque_nm {
            most.0
        } else {
            base
        }
    }
}

/// A dry friction clutch: open at standstill, slipping below its engagement speed.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionClutch {
    /// Wheel speed at which the clutch closes (thesis: 6.02 rad/s).
    pub engage_wheel_speed_rad_s: f64,
}

#[typetag::serde(name = "friction_clutch")]
impl Clutch for FrictionClutch {
    fn validate(&self) -> Result<(), FieldError> {
        check::non_negative("engage_wheel_speed_rad_s", self.engage_wheel_speed_rad_s)?;
        check::range(
            "engage_wheel_speed_rad_s",
            self.engage_wheel_speed_rad_s,
            0.0,
            1000.0,
            "rad/s",
        )
    }

    fn engage_wheel_speed_rad_s(&self) -> f64 {
        self.engage_wheel_speed_rad_s
    }
}

inventory::submit! {
    Kind { tag: "friction_clutch", role: "clutch", summary: "dry launch clutch: open at standstill, slips (loss = speed difference x torque) below its engagement wheel speed" }
}
