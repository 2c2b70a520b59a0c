//! `power_efficiency_engine`: an engine whose efficiency is a curve over the fraction of its
//! peak power (FASTSim 3.1's `fc.eff_interp_from_pwr_out`): fuel power = P / η(P / P_max).
//!
//! FASTSim's engine has no speed; this kind's speed range, idle speed and torque limit are
//! what the power flow here needs and are the user's assumptions. Fuel depends on power only,
//! so any speed in the range burns the same at the same power.

use super::tabulated::{
    check_fuel, check_speed_range, gasoline_density, gasoline_lhv, MAX_TORQUE_NM,
};
use super::{Engine, EngineMap, FuelBasis};
use crate::error::{check, FieldError};
use crate::power_curve::{check_step, geometric, tabulate, PowerCurve, Torques, CLAMP_POWER_SHARE};
use crate::registry::Kind;
use crate::schema::{Bound as B, Field as F, Presence as P, Schema, Shape as S};
use crate::table::Curve;
use serde::{Deserialize, Serialize};

/// An engine given by its peak power and an efficiency curve over the fraction of it.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowerEfficiencyEngine {
    /// Where the data come from (free text); not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Peak brake power (FASTSim `fc.pwr_out_max_watts`).
    pub max_power_w: f64,
    /// Fractions of peak power, 0 to 1 (FASTSim `eff_interp_from_pwr_out.data.grid[0]`).
    pub power_fractions: Vec<f64>,
    /// Brake efficiency at each fraction (FASTSim `eff_interp_from_pwr_out.data.values`).
    pub efficiencies: Vec<f64>,
    /// Lowest running speed (an assumption: FASTSim's engine has no speed).
    pub min_speed_rad_s: f64,
    /// Idle speed, in the speed range (an assumption).
    pub idle_speed_rad_s: f64,
    /// Highest speed (an assumption).
    pub max_speed_rad_s: f64,
    /// Torque limit: full load is `min(max_torque_nm, max_power_w / ω)` (an assumption).
    pub max_torque_nm: f64,
    /// Fuel of the running engine with no load (FASTSim `fc.pwr_idle_fuel_watts` / LHV).
    #[serde(default)]
    pub idle_fuel_g_s: f64,
    /// Closed-throttle drag torque, the same at every speed (FASTSim has none: 0).
    #[serde(default)]
    pub drag_torque_nm: f64,
    /// Crank inertia (FASTSim has none: 0).
    #[serde(default)]
    pub inertia_kg_m2: f64,
    /// Lower heating value (FASTSim `fs.specific_energy_joules_per_kilogram` / 1000).
    #[serde(default = "gasoline_lhv")]
    pub lhv_j_g: f64,
    /// Fuel density, for litres only.
    #[serde(default = "gasoline_density")]
    pub fuel_density_kg_l: f64,
    /// Relative step of the geometric speed and torque grids the curve is tabulated on.
    #[serde(default = "default_step")]
    pub map_step: f64,
}

fn default_step() -> f64 {
    0.02
}

/// No combustion engine converts more than about half its fuel's heat; above 0.6 a value is
/// a typo or a share given in percent.
const MAX_ENGINE_EFFICIENCY: f64 = 0.6;

impl PowerEfficiencyEngine {
    /// The efficiency curve, checked.
    fn curve(&self) -> Result<PowerCurve, FieldError> {
        let c = PowerCurve::new(
            &self.power_fractions,
            &self.efficiencies,
            MAX_ENGINE_EFFICIENCY,
        )?;
        c.check_input_rises()?;
        Ok(c)
    }

    /// Fuel flow (g/s) at a brake power `p_w` >= 0: `P / (η(P / P_max) · LHV)`.
    pub fn fuel_g_s(&self, p_w: f64) -> Result<f64, FieldError> {
        Ok(fuel_at(&self.curve()?, self.max_power_w, self.lhv_j_g, p_w))
    }

    fn check_scalars(&self) -> Result<(), FieldError> {
        check::positive_up_to("max_power_w", self.max_power_w, 2e6, "W")?;
        check_speed_range(
            self.min_speed_rad_s,
            self.idle_speed_rad_s,
            self.max_speed_rad_s,
            1.0,
        )?;
        check::positive_up_to("max_torque_nm", self.max_torque_nm, MAX_TORQUE_NM, "N·m")?;
        check::range("idle_fuel_g_s", self.idle_fuel_g_s, 0.0, 1000.0, "g/s")?;
        check::range(
            "drag_torque_nm",
            self.drag_torque_nm,
            0.0,
            MAX_TORQUE_NM,
            "N·m",
        )?;
        check::range("inertia_kg_m2", self.inertia_kg_m2, 0.0, 100.0, "kg·m²")?;
        check_fuel(self.lhv_j_g, self.fuel_density_kg_l)?;
        check_step(self.map_step)
    }
}

/// `P / (η(P / P_max) · LHV)`, the power clamped at [`CLAMP_POWER_SHARE`] · P_max.
fn fuel_at(curve: &PowerCurve, max_power_w: f64, lhv_j_g: f64, p_w: f64) -> f64 {
    let p = p_w.clamp(0.0, CLAMP_POWER_SHARE * max_power_w);
    p / (curve.efficiency(p / max_power_w) * lhv_j_g)
}

#[typetag::serde(name = "power_efficiency_engine")]
impl Engine for PowerEfficiencyEngine {
    fn validate(&self) -> Result<(), FieldError> {
        self.map().map(|_| ())
    }

    fn map(&self) -> Result<EngineMap, FieldError> {
        self.check_scalars()?;
        let curve = self.curve()?;
        let speeds = geometric(self.min_speed_rad_s, self.max_speed_rad_s, self.map_step);
        let (t_max, p_max, lhv) = (self.max_torque_nm, self.max_power_w, self.lhv_j_g);
        let fuel = tabulate(
            speeds.clone(),
            p_max,
            t_max,
            self.map_step,
            Torques::Driving,
            self.idle_fuel_g_s,
            |p| fuel_at(&curve, p_max, lhv, p),
        );
        let wot: Vec<f64> = speeds.iter().map(|w| t_max.min(p_max / w)).collect();
        let wot = Curve::new("max_torque_nm", speeds.clone(), wot)?;
        let drag = Curve::new(
            "drag_torque_nm",
            speeds.clone(),
            vec![self.drag_torque_nm; speeds.len()],
        )?;
        Ok(EngineMap {
            fuel_g_s: fuel,
            wot_nm: wot,
            drag_cis_nm: drag.clone(),
            drag_nm: drag,
            inertia_kg_m2: self.inertia_kg_m2,
            lhv_j_g: self.lhv_j_g,
            fuel_density_kg_l: self.fuel_density_kg_l,
            idle_speed_rad_s: self.idle_speed_rad_s,
            idle_fuel_g_s: self.idle_fuel_g_s,
            fuel_basis: FuelBasis::PowerOnly,
        })
    }
}

inventory::submit! {
    Kind { tag: "power_efficiency_engine", role: "engine", summary: "engine whose efficiency is a curve over the fraction of peak power (FASTSim's eff_interp_from_pwr_out); fuel depends on power only" }
}

inventory::submit! { Schema { role: "engine", tag: "power_efficiency_engine", notes: &[
    "Fuel power = P / η(P / max_power_w), η linear between the nodes: FASTSim 3.1's fuel converter (fc.pwr_out_max_watts, fc.eff_interp_from_pwr_out). Fuel depends on power only, so the engine burns the same at any speed for the same power.",
    "FASTSim's engine has no speed: min_speed_rad_s, idle_speed_rad_s, max_speed_rad_s and max_torque_nm are assumptions that only bound where the engine may run (full load is min(max_torque_nm, max_power_w / ω)); choose them wide enough for the gearing.",
    "The curve is tabulated on geometric speed and torque grids of relative step map_step, so every cell spans the same relative power range: the map equals P / η(P / max_power_w) at its grid nodes and is within about 0.2 % of it between them (most at the curve's kinks; map_step 0.01 halves it). Between speed nodes full load may exceed max_power_w by about 0.01 %, burning at η(1).",
], fields: &[
    F::new("source", S::Text, "-", B::None, P::Computed("none"),
        "Where the data come from (e.g. the FASTSim file); not used in computing."),
    F::new("max_power_w", S::Number, "W", B::Positive, P::Required,
        "Peak brake power (FASTSim fc.pwr_out_max_watts)."),
    F::new("power_fractions", S::Numbers, "-", B::Closed(0.0, 1.0), P::Required,
        "Fractions of peak power of the efficiency curve (FASTSim fc.eff_interp_from_pwr_out.data.grid[0]).").rule("strictly increasing from 0 to 1"),
    F::new("efficiencies", S::Numbers, "-", B::Fraction, P::Required,
        "Brake efficiency at each fraction (FASTSim fc.eff_interp_from_pwr_out.data.values).").rule("one per fraction, at most 0.6; input power P/η must rise with P"),
    F::new("min_speed_rad_s", S::Number, "rad/s", B::Positive, P::Required,
        "Lowest running speed; an assumption (FASTSim's engine has no speed).").rule("at least 1"),
    F::new("idle_speed_rad_s", S::Number, "rad/s", B::Positive, P::Required,
        "Idle speed; an assumption.").rule("within [min_speed_rad_s, max_speed_rad_s]"),
    F::new("max_speed_rad_s", S::Number, "rad/s", B::Positive, P::Required,
        "Highest speed; an assumption.").rule("above min_speed_rad_s"),
    F::new("max_torque_nm", S::Number, "N·m", B::Positive, P::Required,
        "Torque limit; full load is min(max_torque_nm, max_power_w / ω). An assumption: max_power_w / min_speed_rad_s gives peak power at every speed."),
    F::new("idle_fuel_g_s", S::Number, "g/s", B::NonNegative, P::Value("0.0"),
        "Fuel of the running engine with no load, at any speed (FASTSim fc.pwr_idle_fuel_watts / LHV); with crank-driven auxiliaries a standstill burns the curve's fuel at their power instead."),
    F::new("drag_torque_nm", S::Number, "N·m", B::NonNegative, P::Value("0.0"),
        "Closed-throttle drag, the same at every speed (FASTSim models none)."),
    F::new("inertia_kg_m2", S::Number, "kg·m²", B::NonNegative, P::Value("0.0"),
        "Crank inertia (FASTSim models none)."),
    F::new("lhv_j_g", S::Number, "J/g", B::Positive, P::Value("44000.0"),
        "Lower heating value of the fuel (FASTSim fs.specific_energy_joules_per_kilogram / 1000)."),
    F::new("fuel_density_kg_l", S::Number, "kg/l", B::Positive, P::Value("0.745"),
        "Fuel density, to turn grams into litres (FASTSim gives none)."),
    F::new("map_step", S::Number, "-", B::Closed(0.002, 0.2), P::Value("0.02"),
        "Relative step of the geometric speed and torque grids the curve is tabulated on."),
]}}
