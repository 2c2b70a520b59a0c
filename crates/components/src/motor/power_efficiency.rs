//! `power_efficiency_motor`: a machine whose efficiency is a curve over the fraction of its
//! peak power (FASTSim 3.1's `em.eff_interp_achieved`), the same curve motoring and
//! generating: electrical power = P / η(|P| / P_max) motoring, P · η(|P| / P_max) generating.
//!
//! FASTSim's machine has no speed; the speed range and torque limit are the user's
//! assumptions. Losses depend on power only, so any speed gives the same loss at one power.

use super::limits::{MAX_POWER_W, MAX_SPEED_RAD_S, MAX_TORQUE_NM};
use super::{Motor, MotorMap};
use crate::error::{check, FieldError};
use crate::power_curve::{check_step, geometric, tabulate, PowerCurve, Torques, CLAMP_POWER_SHARE};
use crate::registry::Kind;
use crate::schema::{Bound as B, Field as F, Presence as P, Schema, Shape as S};
use crate::table::Curve;
use serde::{Deserialize, Serialize};

/// A machine given by its peak power and an efficiency curve over the fraction of it.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowerEfficiencyMotor {
    /// Where the data come from (free text); not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Peak mechanical power, both directions (FASTSim `em.pwr_out_max_watts`).
    pub max_power_w: f64,
    /// Fractions of peak power, 0 to 1 (FASTSim `em.eff_interp_achieved.data.grid[0]`).
    pub power_fractions: Vec<f64>,
    /// Efficiency incl. electronics at each fraction (FASTSim `eff_interp_achieved.data.values`).
    pub efficiencies: Vec<f64>,
    /// Highest speed (an assumption: FASTSim's machine has no speed).
    pub max_speed_rad_s: f64,
    /// Torque limit both ways: the limit is `min(max_torque_nm, max_power_w / ω)` (an assumption).
    pub max_torque_nm: f64,
    /// Rotor inertia (FASTSim models none: 0).
    #[serde(default)]
    pub inertia_kg_m2: f64,
    /// DC voltage, only compared with the battery's (FASTSim gives none).
    pub rated_voltage_v: f64,
    /// Relative step of the geometric speed and torque grids the curve is tabulated on.
    #[serde(default = "default_step")]
    pub map_step: f64,
}

fn default_step() -> f64 {
    0.05
}

/// Lowest non-zero speed node as a share of the highest: below it the loss is linear in speed
/// down to zero at standstill (where the power is zero).
const LOWEST_SPEED_SHARE: f64 = 1e-3;

impl PowerEfficiencyMotor {
    fn curve(&self) -> Result<PowerCurve, FieldError> {
        let c = PowerCurve::new(&self.power_fractions, &self.efficiencies, 1.0)?;
        c.check_input_rises()?;
        Ok(c)
    }

    fn check_scalars(&self) -> Result<(), FieldError> {
        check::positive_up_to("max_power_w", self.max_power_w, MAX_POWER_W, "W")?;
        check::range(
            "max_speed_rad_s",
            self.max_speed_rad_s,
            1.0,
            MAX_SPEED_RAD_S,
            "rad/s",
        )?;
        check::positive_up_to("max_torque_nm", self.max_torque_nm, MAX_TORQUE_NM, "N·m")?;
        check::range("inertia_kg_m2", self.inertia_kg_m2, 0.0, 100.0, "kg·m²")?;
        check::positive_up_to("rated_voltage_v", self.rated_voltage_v, 2000.0, "V")?;
        check_step(self.map_step)
    }
}

/// Loss at mechanical power `p_w` (> 0 motoring): `|P|·(1/η − 1)` motoring, `|P|·(1 − η)`
/// generating, the power clamped at [`CLAMP_POWER_SHARE`] · P_max.
fn loss_at(curve: &PowerCurve, max_power_w: f64, p_w: f64) -> f64 {
    let p = p_w.abs().min(CLAMP_POWER_SHARE * max_power_w);
    let eta = curve.efficiency(p / max_power_w);
    if p_w > 0.0 {
        p * (1.0 / eta - 1.0)
    } else {
        p * (1.0 - eta)
    }
}

#[typetag::serde(name = "power_efficiency_motor")]
impl Motor for PowerEfficiencyMotor {
    fn validate(&self) -> Result<(), FieldError> {
        self.map().map(|_| ())
    }

    fn rated_voltage_v(&self) -> f64 {
        self.rated_voltage_v
    }

    fn map(&self) -> Result<MotorMap, FieldError> {
        self.check_scalars()?;
        let curve = self.curve()?;
        let (w_max, t_max, p_max) = (self.max_speed_rad_s, self.max_torque_nm, self.max_power_w);
        let mut speeds = vec![0.0];
        speeds.extend(geometric(LOWEST_SPEED_SHARE * w_max, w_max, self.map_step));
        let loss = tabulate(
            speeds,
            p_max,
            t_max,
            self.map_step,
            Torques::BothWays,
            0.0,
            |p| loss_at(&curve, p_max, p),
        );
        let limit = Curve::new("max_torque_nm", vec![0.0, w_max], vec![t_max, t_max])?;
        Ok(MotorMap {
            loss_w: loss,
            max_torque_nm: limit.clone(),
            max_generating_torque_nm: limit,
            max_power_w: p_max,
            inertia_kg_m2: self.inertia_kg_m2,
        })
    }
}

inventory::submit! {
    Kind { tag: "power_efficiency_motor", role: "motor", summary: "machine whose efficiency is a curve over the fraction of peak power (FASTSim's eff_interp_achieved), both directions; losses depend on power only" }
}

inventory::submit! { Schema { role: "motor", tag: "power_efficiency_motor", notes: &[
    "Electrical power = P / η(|P| / max_power_w) motoring and P · η(|P| / max_power_w) generating, η linear between the nodes: FASTSim 3.1's electric machine (em.pwr_out_max_watts, em.eff_interp_achieved; its eff_interp_at_max_input is the same curve over input power).",
    "FASTSim's machine has no speed: max_speed_rad_s and max_torque_nm are assumptions that only bound where it may run (the limit is min(max_torque_nm, max_power_w / ω)); losses depend on power only.",
    "The curve is tabulated on geometric speed and torque grids of relative step map_step: exact at the grid nodes, a bilinear blend between them.",
], fields: &[
    F::new("source", S::Text, "-", B::None, P::Computed("none"),
        "Where the data come from (e.g. the FASTSim file); not used in computing."),
    F::new("max_power_w", S::Number, "W", B::Positive, P::Required,
        "Peak mechanical power, motoring and generating (FASTSim em.pwr_out_max_watts)."),
    F::new("power_fractions", S::Numbers, "-", B::Closed(0.0, 1.0), P::Required,
        "Fractions of peak power of the efficiency curve (FASTSim em.eff_interp_achieved.data.grid[0]).").rule("strictly increasing from 0 to 1"),
    F::new("efficiencies", S::Numbers, "-", B::Fraction, P::Required,
        "Efficiency incl. the electronics at each fraction (FASTSim em.eff_interp_achieved.data.values).").rule("one per fraction; input power P/η must rise with P"),
    F::new("max_speed_rad_s", S::Number, "rad/s", B::Positive, P::Required,
        "Highest speed; an assumption (FASTSim's machine has no speed).").rule("at least 1"),
    F::new("max_torque_nm", S::Number, "N·m", B::Positive, P::Required,
        "Torque limit, both directions; an assumption."),
    F::new("inertia_kg_m2", S::Number, "kg·m²", B::NonNegative, P::Value("0.0"),
        "Rotor inertia (FASTSim models none)."),
    F::new("rated_voltage_v", S::Number, "V", B::Positive, P::Required,
        "DC voltage, only compared with the battery's nominal voltage (FASTSim gives none)."),
    F::new("map_step", S::Number, "-", B::Closed(0.002, 0.2), P::Value("0.05"),
        "Relative step of the geometric speed and torque grids the curve is tabulated on."),
]}}
