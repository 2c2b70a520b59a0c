//! `loss_model_motor`: a permanent-magnet machine from a physical loss model.
//!
//! `P_loss = k_cu·T² + k_fe·ω + k_w·ω² + P_0` whenever the machine carries torque (copper
//! ∝ T², iron ∝ ω, friction and windage ∝ ω², electronics constant); zero at zero torque,
//! where the inverter is off. Reference: Guzzella & Sciarretta, *Vehicle Propulsion Systems*,
//! §4.3 (loss-based electric motor models).

use super::limits::{check_inertia_voltage, check_ranges, MAX_POWER_W};
use super::{Motor, MotorMap};
use crate::error::{check, FieldError};
use crate::registry::Kind;
use crate::table::{Curve, Map2};
use serde::{Deserialize, Serialize};

/// A PM motor with a loss model and a torque curve; see the module docs.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LossModelMotor {
    /// Speed breakpoints of the torque curve, from 0.
    pub speed_breakpoints_rad_s: Vec<f64>,
    /// Motoring torque limit at each breakpoint (generating is the same magnitude).
    pub max_torque_nm: Vec<f64>,
    /// Mechanical power limit.
    pub max_power_w: f64,
    /// Copper loss coefficient `k_cu`.
    pub copper_loss_w_per_nm2: f64,
    /// Iron loss coefficient `k_fe`.
    pub iron_loss_w_per_rad_s: f64,
    /// Friction and windage coefficient `k_w`.
    pub windage_loss_w_per_rad2_s2: f64,
    /// Constant loss `P_0` (electronics).
    pub constant_loss_w: f64,
    /// Rotor inertia.
    pub inertia_kg_m2: f64,
    /// Rated DC voltage.
    pub rated_voltage_v: f64,
    /// Grid of the generated loss map: `[speed points, torque points per sign]`.
    #[serde(default = "default_grid")]
    pub map_points: [usize; 2],
}

fn default_grid() -> [usize; 2] {
    [60, 40]
}

impl LossModelMotor {
    /// Loss power at a speed and torque (0 at zero torque).
    pub fn loss_w(&self, w: f64, t: f64) -> f64 {
        if t == 0.0 {
            return 0.0;
        }
        self.copper_loss_w_per_nm2 * t * t
            + self.iron_loss_w_per_rad_s * w
            + self.windage_loss_w_per_rad2_s2 * w * w
            + self.constant_loss_w
    }
}

#[typetag::serde(name = "loss_model_motor")]
impl Motor for LossModelMotor {
    fn validate(&self) -> Result<(), FieldError> {
        self.map().map(|_| ())
    }

    fn rated_voltage_v(&self) -> f64 {
        self.rated_voltage_v
    }

    fn map(&self) -> Result<MotorMap, FieldError> {
        check::breakpoints("speed_breakpoints_rad_s", &self.speed_breakpoints_rad_s)?;
        check::len(
            "max_torque_nm",
            self.max_torque_nm.len(),
            self.speed_breakpoints_rad_s.len(),
            "speed breakpoint",
        )?;
        let curve = Curve::new(
            "max_torque_nm",
            self.speed_breakpoints_rad_s.clone(),
            self.max_torque_nm.clone(),
        )?;
        if self.speed_breakpoints_rad_s[0] != 0.0 {
            return Err(FieldError::new(
                "speed_breakpoints_rad_s[0]",
                "must be 0 (the curve has to cover standstill)",
                self.speed_breakpoints_rad_s[0],
            ));
        }
        for (i, t) in self.max_torque_nm.iter().enumerate() {
            check::positive(&format!("max_torque_nm[{i}]"), *t)?;
        }
        check::positive("max_power_w", self.max_power_w)?;
        check::non_negative("copper_loss_w_per_nm2", self.copper_loss_w_per_nm2)?;
        check::non_negative("iron_loss_w_per_rad_s", self.iron_loss_w_per_rad_s)?;
        check::non_negative(
            "windage_loss_w_per_rad2_s2",
            self.windage_loss_w_per_rad2_s2,
        )?;
        check::non_negative("constant_loss_w", self.constant_loss_w)?;
        check::positive("inertia_kg_m2", self.inertia_kg_m2)?;
        check::positive("rated_voltage_v", self.rated_voltage_v)?;
        check_ranges(
            &self.speed_breakpoints_rad_s,
            &self.max_torque_nm,
            "max_torque_nm",
        )?;
        check::positive_up_to("max_power_w", self.max_power_w, MAX_POWER_W, "W")?;
        check::range(
            "copper_loss_w_per_nm2",
            self.copper_loss_w_per_nm2,
            0.0,
            1000.0,
            "W/(N·m)²",
        )?;
        check::range(
            "iron_loss_w_per_rad_s",
            self.iron_loss_w_per_rad_s,
            0.0,
            1e4,
            "W/(rad/s)",
        )?;
        check::range(
            "windage_loss_w_per_rad2_s2",
            self.windage_loss_w_per_rad2_s2,
            0.0,
            100.0,
            "W/(rad/s)²",
        )?;
        check::range("constant_loss_w", self.constant_loss_w, 0.0, 1e5, "W")?;
        check_inertia_voltage(self.inertia_kg_m2, self.rated_voltage_v)?;
        let [ns, nt] = self.map_points;
        if !(4..=1000).contains(&ns) || !(2..=1000).contains(&nt) {
            return Err(FieldError::new(
                "map_points",
                "must be in [4, 1000] speeds and [2, 1000] torques",
                format!("{ns}, {nt}"),
            ));
        }
        let w_max = *self.speed_breakpoints_rad_s.last().unwrap_or(&0.0);
        let t_max = self.max_torque_nm.iter().copied().fold(0.0, f64::max);
        let ws: Vec<f64> = (0..ns)
            .map(|i| w_max * i as f64 / (ns - 1) as f64)
            .collect();
        let ts: Vec<f64> = (0..2 * nt + 1)
            .map(|j| t_max * (j as f64 - nt as f64) / nt as f64)
            .collect();
        let loss = Map2::from_fn(ws, ts, |w, t| self.loss_w(w, t));
        Ok(MotorMap {
            loss_w: loss,
            max_torque_nm: curve.clone(),
            max_generating_torque_nm: curve,
            max_power_w: self.max_power_w,
            inertia_kg_m2: self.inertia_kg_m2,
        })
    }
}

inventory::submit! {
    Kind { tag: "loss_model_motor", role: "motor", summary: "PM motor from a loss model (copper ~T^2, iron ~w, windage ~w^2, constant) and a torque curve" }
}
