//! The vehicle body: mass, drag, wheels, auxiliaries and the braking split (thesis §2.5).

use components::{check, FieldError};
use serde::{Deserialize, Serialize};

/// Road-load and wheel data of a vehicle, in SI units.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Vehicle test mass.
    pub mass_kg: f64,
    /// Aerodynamic drag coefficient c_d.
    pub drag_coefficient: f64,
    /// Frontal area A_f.
    pub frontal_area_m2: f64,
    /// Air density ρ.
    #[serde(default = "air")]
    pub air_density_kg_m3: f64,
    /// Rolling resistance coefficient c_r.
    pub rolling_resistance: f64,
    /// Dynamic wheel radius r_w.
    pub wheel_radius_m: f64,
    /// Inertia of all wheels together J_w.
    pub wheel_inertia_kg_m2: f64,
    /// Constant auxiliary load (electrical in a hybrid, on the crank in a conventional car).
    pub aux_power_w: f64,
    /// What drives a hybrid's auxiliaries: the battery bus (default) or the crank.
    #[serde(default, skip_serializing_if = "AuxDrive::is_bus")]
    pub aux_drive: AuxDrive,
    /// Share of the braking power at the wheels that may go back through the drivetrain
    /// (front-axle stability), in [0, 1].
    pub ber_fraction: f64,
    /// Gravity.
    #[serde(default = "gravity")]
    pub gravity_m_s2: f64,
}

/// What drives the auxiliaries of a hybrid (a car without a battery has them on the crank).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AuxDrive {
    /// Electrical, on the battery bus.
    #[default]
    Bus,
    /// Belt-driven from the crank: engine or motor pays them while the shaft turns, and they
    /// stop with the engine when the clutch is open (the thesis's free idle stop).
    Crank,
}

impl AuxDrive {
    fn is_bus(&self) -> bool {
        *self == AuxDrive::Bus
    }
}

fn air() -> f64 {
    1.22
}
fn gravity() -> f64 {
    9.81
}

impl Body {
    /// Checks every field; paths are relative to `body`.
    pub fn validate(&self) -> Result<(), FieldError> {
        check::positive("mass_kg", self.mass_kg)?;
        check::non_negative("drag_coefficient", self.drag_coefficient)?;
        check::non_negative("frontal_area_m2", self.frontal_area_m2)?;
        check::positive("air_density_kg_m3", self.air_density_kg_m3)?;
        check::within("rolling_resistance", self.rolling_resistance, 0.0, 0.1)?;
        check::positive("wheel_radius_m", self.wheel_radius_m)?;
        check::non_negative("wheel_inertia_kg_m2", self.wheel_inertia_kg_m2)?;
        check::non_negative("aux_power_w", self.aux_power_w)?;
        check::within("ber_fraction", self.ber_fraction, 0.0, 1.0)?;
        check::positive("gravity_m_s2", self.gravity_m_s2)?;
        // Plausible ranges: beyond them a value is a typo or a unit mix-up.
        check::range("mass_kg", self.mass_kg, 50.0, 50_000.0, "kg")?;
        check::range("drag_coefficient", self.drag_coefficient, 0.0, 2.0, "")?;
        check::range("frontal_area_m2", self.frontal_area_m2, 0.0, 20.0, "m²")?;
        check::range(
            "air_density_kg_m3",
            self.air_density_kg_m3,
            0.1,
            3.0,
            "kg/m³",
        )?;
        check::range("wheel_radius_m", self.wheel_radius_m, 0.05, 2.0, "m")?;
        check::range(
            "wheel_inertia_kg_m2",
            self.wheel_inertia_kg_m2,
            0.0,
            1000.0,
            "kg·m²",
        )?;
        check::range("aux_power_w", self.aux_power_w, 0.0, 100_000.0, "W")?;
        check::range("gravity_m_s2", self.gravity_m_s2, 1.0, 30.0, "m/s²")
    }

    /// Road load without inertia: aerodynamic drag, rolling resistance (only while moving)
    /// and grade, in N (eq. 2.21–2.23).
    pub fn road_load_n(&self, speed_m_s: f64, grade: f64) -> f64 {
        let aero = 0.5
            * self.air_density_kg_m3
            * self.frontal_area_m2
            * self.drag_coefficient
            * speed_m_s
            * speed_m_s;
        // cos and sin of the road angle, without trigonometry: 1/√(1+g²) and g/√(1+g²).
        let k = 1.0 / (1.0 + grade * grade).sqrt();
        let roll = if speed_m_s > 0.0 {
            self.mass_kg * self.gravity_m_s2 * self.rolling_resistance * k
        } else {
            0.0
        };
        aero + roll + self.mass_kg * self.gravity_m_s2 * grade * k
    }
}
