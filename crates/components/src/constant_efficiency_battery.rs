//! `constant_efficiency_battery`: stored energy changed by the terminal power times one
//! efficiency each way, at any power and SOC (FASTSim 3.1's ReversibleEnergyStorage with a
//! constant `res.eff_interp`): charging stores `η·P`, discharging draws `P/η`.

use crate::battery::{check_soc_window, Battery, BatteryLosses, BatteryModel, MAX_POWER_W};
use crate::error::{check, FieldError};
use crate::registry::Kind;
use crate::schema::{Bound as B, Field as F, Presence as P, Schema, Shape as S};
use crate::table::Curve;
use serde::{Deserialize, Serialize};

/// A battery given by its energy, SOC window, power limits and one efficiency.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantEfficiencyBattery {
    /// Where the data come from (free text); not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Stored energy at SOC 1 (FASTSim `res.energy_capacity_joules`).
    pub energy_capacity_j: f64,
    /// Efficiency each way, charging and discharging (FASTSim `res.eff_interp`, constant).
    pub efficiency: f64,
    /// Lowest SOC allowed (FASTSim `res.min_soc`).
    pub soc_min: f64,
    /// Highest SOC allowed (FASTSim `res.max_soc`).
    pub soc_max: f64,
    /// SOC at the start (and, in the DP, at the end) of a cycle (FASTSim `res.state.soc`).
    pub soc_initial: f64,
    /// Largest discharge power at the terminals (FASTSim `res.pwr_out_max_watts`).
    pub max_discharge_power_w: f64,
    /// Largest charge power at the terminals (FASTSim `res.pwr_out_max_watts`, both ways).
    pub max_charge_power_w: f64,
    /// Nominal voltage, only compared with the motor's rated voltage (FASTSim gives none).
    pub nominal_voltage_v: f64,
}

impl ConstantEfficiencyBattery {
    fn check(&self) -> Result<(), FieldError> {
        check::range(
            "energy_capacity_j",
            self.energy_capacity_j,
            1000.0,
            1e10,
            "J",
        )?;
        check::efficiency("efficiency", self.efficiency)?;
        // Below 0.5 a round trip loses three quarters: a share in percent or a typo.
        check::range("efficiency", self.efficiency, 0.5, 1.0, "")?;
        check_soc_window(self.soc_min, self.soc_max, self.soc_initial)?;
        for (name, p) in [
            ("max_discharge_power_w", self.max_discharge_power_w),
            ("max_charge_power_w", self.max_charge_power_w),
        ] {
            check::positive_up_to(name, p, MAX_POWER_W, "W")?;
        }
        check::range(
            "nominal_voltage_v",
            self.nominal_voltage_v,
            1.0,
            2000.0,
            "V",
        )
    }
}

#[typetag::serde(name = "constant_efficiency_battery")]
impl Battery for ConstantEfficiencyBattery {
    fn validate(&self) -> Result<(), FieldError> {
        self.model().map(|_| ())
    }

    fn model(&self) -> Result<BatteryModel, FieldError> {
        self.check()?;
        // The resistance model's curves are unused at a constant efficiency; a flat nominal
        // voltage and zero resistance keep what reads them (voltage checks) meaningful.
        let socs = vec![0.0, 1.0];
        let v = self.nominal_voltage_v;
        Ok(BatteryModel {
            voc_v: Curve::new("nominal_voltage_v", socs.clone(), vec![v, v])?,
            r_discharge_ohm: Curve::new("efficiency", socs.clone(), vec![0.0, 0.0])?,
            r_charge_ohm: Curve::new("efficiency", socs, vec![0.0, 0.0])?,
            energy_capacity_j: self.energy_capacity_j,
            soc_min: self.soc_min,
            soc_max: self.soc_max,
            soc_initial: self.soc_initial,
            max_discharge_power_w: self.max_discharge_power_w,
            max_charge_power_w: self.max_charge_power_w,
            nominal_voltage_v: v,
            losses: BatteryLosses::ConstantEfficiency(self.efficiency),
        })
    }
}

inventory::submit! {
    Kind { tag: "constant_efficiency_battery", role: "battery", summary: "battery of one efficiency each way at any power and SOC, an energy, SOC window and power limits (FASTSim's ReversibleEnergyStorage)" }
}

inventory::submit! { Schema { role: "battery", tag: "constant_efficiency_battery", notes: &[
    "Charging stores efficiency · P of the terminal power P, discharging draws P / efficiency from the stored energy, at any power and SOC: FASTSim 3.1's ReversibleEnergyStorage with a constant res.eff_interp (its round trip is efficiency²).",
    "No voltage or resistance: the power limits are the only limits (FASTSim res.pwr_out_max_watts both ways); nominal_voltage_v is only compared with the motor's rated voltage.",
], fields: &[
    F::new("source", S::Text, "-", B::None, P::Computed("none"),
        "Where the data come from (e.g. the FASTSim file); not used in computing."),
    F::new("energy_capacity_j", S::Number, "J", B::Positive, P::Required,
        "Stored energy at SOC 1 (FASTSim res.energy_capacity_joules)."),
    F::new("efficiency", S::Number, "-", B::Fraction, P::Required,
        "Efficiency each way (FASTSim res.eff_interp, a constant).").rule("in [0.5, 1]"),
    F::new("soc_min", S::Number, "-", B::Closed(0.0, 1.0), P::Required, "Lowest SOC allowed (FASTSim res.min_soc)."),
    F::new("soc_max", S::Number, "-", B::Closed(0.0, 1.0), P::Required, "Highest SOC allowed (FASTSim res.max_soc).").rule("> soc_min"),
    F::new("soc_initial", S::Number, "-", B::Closed(0.0, 1.0), P::Required, "SOC at the start (and, in the DP, at the end) of a cycle (FASTSim res.state.soc).").rule("in [soc_min, soc_max]"),
    F::new("max_discharge_power_w", S::Number, "W", B::Positive, P::Required, "Largest discharge power at the terminals (FASTSim res.pwr_out_max_watts)."),
    F::new("max_charge_power_w", S::Number, "W", B::Positive, P::Required, "Largest charge power at the terminals, as a positive number (FASTSim res.pwr_out_max_watts)."),
    F::new("nominal_voltage_v", S::Number, "V", B::Positive, P::Required, "Nominal voltage, only compared with the motor's rated voltage (FASTSim gives none: an assumption)."),
]}}
