//! `manual_transmission`: fixed gears with constant efficiencies (thesis §2.3).

use super::{Ratios, Transmission};
use crate::error::{check, FieldError};
use crate::registry::Kind;
use serde::{Deserialize, Serialize};

/// A manual gearbox and final drive: `η_mt` and `η_fd` applied in the direction of flow.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManualTransmission {
    /// Gear ratios, first gear first, each > 0 and decreasing.
    pub gear_ratios: Vec<f64>,
    /// Final drive ratio.
    pub final_drive_ratio: f64,
    /// Gearbox efficiency in (0, 1].
    pub gearbox_efficiency: f64,
    /// Final drive + differential efficiency in (0, 1].
    pub final_drive_efficiency: f64,
}

#[typetag::serde(name = "manual_transmission")]
impl Transmission for ManualTransmission {
    fn validate(&self) -> Result<(), FieldError> {
        if self.gear_ratios.is_empty() || self.gear_ratios.len() > 12 {
            return Err(FieldError::new(
                "gear_ratios",
                "needs 1 to 12 gears",
                format!("{} gears", self.gear_ratios.len()),
            ));
        }
        for (i, r) in self.gear_ratios.iter().enumerate() {
            check::positive(&format!("gear_ratios[{i}]"), *r)?;
            if i > 0 && *r >= self.gear_ratios[i - 1] {
                return Err(FieldError::new(
                    format!("gear_ratios[{i}]"),
                    format!(
                        "gears must get taller (ratio below gear {}'s {})",
                        i,
                        self.gear_ratios[i - 1]
                    ),
                    r,
                ));
            }
        }
        check::positive("final_drive_ratio", self.final_drive_ratio)?;
        check::all_in("gear_ratios", &self.gear_ratios, 0.1, 50.0, "")?;
        check::range("final_drive_ratio", self.final_drive_ratio, 0.1, 50.0, "")?;
        check::efficiency("gearbox_efficiency", self.gearbox_efficiency)?;
        check::efficiency("final_drive_efficiency", self.final_drive_efficiency)?;
        // A tiny efficiency divides the wheel power into infinity.
        check::range("gearbox_efficiency", self.gearbox_efficiency, 0.5, 1.0, "")?;
        check::range(
            "final_drive_efficiency",
            self.final_drive_efficiency,
            0.5,
            1.0,
            "",
        )
    }

    fn ratios(&self) -> Ratios {
        Ratios::Discrete(self.gear_ratios.clone())
    }

    fn final_drive_ratio(&self) -> f64 {
        self.final_drive_ratio
    }

    fn input_power_w(&self, wheel_w: f64, _input_speed_rad_s: f64, _ratio: f64) -> f64 {
        super::upstream_w(
            wheel_w,
            self.gearbox_efficiency * self.final_drive_efficiency,
        )
    }

    fn input_inertia_kg_m2(&self, _ratio: f64) -> f64 {
        0.0
    }
}

inventory::submit! {
    Kind { tag: "manual_transmission", role: "transmission", summary: "manual gearbox + final drive with constant efficiencies, applied in the direction of power flow" }
}
