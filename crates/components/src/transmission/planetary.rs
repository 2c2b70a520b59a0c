//! `planetary_gear`: one planetary set and a final drive, the Toyota Hybrid System's power
//! split device (Appendix F of the thesis, the paper's §2.1; ADVISOR `TX_PRIUS_CVT_JPN`).
//!
//! The set only names its geometry and losses here: which shaft carries what (engine on the
//! carrier, generator on the sun, motor and final drive on the ring) is the `power_split`
//! layout's business. The final drive turns ring power into wheel power with its efficiency
//! in the direction of the flow, as the other transmissions do.

use super::{Ratios, Transmission};
use crate::error::{check, FieldError};
use crate::registry::Kind;
use serde::{Deserialize, Serialize};

/// A planetary gear set (ring, sun, carrier) driving the wheels from its ring gear.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanetaryGear {
    /// Teeth of the ring gear.
    pub ring_teeth: u32,
    /// Teeth of the sun gear.
    pub sun_teeth: u32,
    /// Efficiency of the set by the paper's eq. 2.3, T_sun + T_ring = η·T_carrier, taken in
    /// the direction of the power flow (the paper: 95 %): the set loses (1−η) of the
    /// engine's power whichever way the sun's power goes.
    pub planetary_efficiency: f64,
    /// Ring-gear (motor shaft) to wheel speed ratio.
    pub final_drive_ratio: f64,
    /// Final drive + differential efficiency in (0, 1].
    pub final_drive_efficiency: f64,
    /// Inertia of the ring gear and what turns with it apart from the motor.
    pub ring_inertia_kg_m2: f64,
}

#[typetag::serde(name = "planetary_gear")]
impl Transmission for PlanetaryGear {
    fn validate(&self) -> Result<(), FieldError> {
        for (name, n) in [
            ("ring_teeth", self.ring_teeth),
            ("sun_teeth", self.sun_teeth),
        ] {
            check::range(name, f64::from(n), 8.0, 400.0, "teeth")?;
        }
        if self.ring_teeth <= self.sun_teeth {
            return Err(FieldError::new(
                "ring_teeth",
                format!(
                    "must exceed sun_teeth {} (the ring surrounds the sun)",
                    self.sun_teeth
                ),
                self.ring_teeth,
            ));
        }
        check::efficiency("planetary_efficiency", self.planetary_efficiency)?;
        check::range(
            "planetary_efficiency",
            self.planetary_efficiency,
            0.5,
            1.0,
            "",
        )?;
        check::range("final_drive_ratio", self.final_drive_ratio, 0.1, 50.0, "")?;
        check::efficiency("final_drive_efficiency", self.final_drive_efficiency)?;
        check::range(
            "final_drive_efficiency",
            self.final_drive_efficiency,
            0.5,
            1.0,
            "",
        )?;
        check::range(
            "ring_inertia_kg_m2",
            self.ring_inertia_kg_m2,
            0.0,
            10.0,
            "kg·m²",
        )
    }

    fn ratios(&self) -> Ratios {
        Ratios::Planetary {
            ring_teeth: self.ring_teeth,
            sun_teeth: self.sun_teeth,
            efficiency: self.planetary_efficiency,
        }
    }

    fn final_drive_ratio(&self) -> f64 {
        self.final_drive_ratio
    }

    /// The power at the ring gear for `wheel_w` at the wheels (speed and ratio play no part:
    /// the final drive loses a constant share).
    fn input_power_w(&self, wheel_w: f64, _input_speed_rad_s: f64, _ratio: f64) -> f64 {
        super::upstream_w(wheel_w, self.final_drive_efficiency)
    }

    fn input_inertia_kg_m2(&self, _ratio: f64) -> f64 {
        self.ring_inertia_kg_m2
    }
}

inventory::submit! {
    Kind { tag: "planetary_gear", role: "transmission", summary: "planetary gear set (ring and sun teeth, carrier-to-ring efficiency) + final drive from the ring: the power split device of an E-CVT" }
}
