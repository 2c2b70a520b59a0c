//! The battery role: an internal-resistance model (thesis §2.4, eq. 2.8–2.19).
//!
//! Sign convention, as the thesis's DP: power is positive when it flows INTO the battery
//! (charging). `internal` is `P_s = V_oc·I`, the power that changes the stored energy;
//! `terminal` is `P_batt` at the clamps. Charging stores less than arrives, discharging draws
//! more than leaves, and the efficiency `η = P_s / P_batt` is < 1 charging and > 1
//! discharging (eq. 2.19).

use crate::error::{check, FieldError};
use crate::registry::Kind;
use crate::scale::{times, Scale, Scaled};
use crate::table::Curve;
use serde::{Deserialize, Serialize};

/// Why a battery power cannot be delivered.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum BatteryLimit {
    /// More discharge than the cell can give: the discriminant of eq. 2.18 is negative.
    #[error("battery cannot deliver {requested_w:.0} W at SOC {soc:.3}: at most {max_w:.0} W (V_oc²/4R)")]
    Discriminant {
        requested_w: f64,
        max_w: f64,
        soc: f64,
    },
    /// Internal power beyond the maximum-power point of the cell.
    #[error("battery internal power {internal_w:.0} W at SOC {soc:.3} is past the maximum-power point ({limit_w:.0} W)")]
    PastMaxPower {
        internal_w: f64,
        limit_w: f64,
        soc: f64,
    },
}

/// The battery as the power-flow code uses it.
#[typetag::serde(tag = "type")]
pub trait Battery: Send + Sync + std::fmt::Debug {
    /// Checks the data; paths in the error are relative to the component.
    fn validate(&self) -> Result<(), FieldError>;
    /// The tabulated model, after validation.
    fn model(&self) -> Result<BatteryModel, FieldError>;
    /// The same battery scaled (`modules` in series); kinds that cannot be scaled refuse.
    fn scaled(&self, scale: &Scale) -> Result<Scaled<Box<dyn Battery>>, FieldError> {
        Err(scale.refused(self.typetag_name()))
    }
}

/// `internal_resistance_battery`: V_oc(SOC) and R_i(SOC) tables, separate charge and
/// discharge resistance, an energy capacity and an SOC window.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InternalResistanceBattery {
    /// Where the data come from (free text, e.g. the ADVISOR file and its licence); not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// SOC breakpoints in [0, 1], strictly increasing.
    pub soc_breakpoints: Vec<f64>,
    /// Open-circuit voltage of the pack at each SOC breakpoint.
    pub open_circuit_voltage_v: Vec<f64>,
    /// Internal resistance while discharging.
    pub discharge_resistance_ohm: Vec<f64>,
    /// Internal resistance while charging.
    pub charge_resistance_ohm: Vec<f64>,
    /// Charge capacity.
    pub capacity_ah: f64,
    /// Nominal voltage.
    pub nominal_voltage_v: f64,
    /// Stored energy at SOC 1 (the thesis's E_cap = 3.1 MJ); default `capacity_ah · 3600 · nominal_voltage_v`.
    #[serde(default)]
    pub energy_capacity_j: Option<f64>,
    /// Lowest SOC allowed.
    pub soc_min: f64,
    /// Highest SOC allowed.
    pub soc_max: f64,
    /// SOC at the start (and, in the DP, at the end) of a cycle.
    pub soc_initial: f64,
    /// Largest discharge power at the terminals (positive number).
    pub max_discharge_power_w: f64,
    /// Largest charge power at the terminals.
    pub max_charge_power_w: f64,
}

/// The battery model in SI tables; see the module docs for the sign convention.
#[derive(Debug, Clone, PartialEq)]
pub struct BatteryModel {
    /// Open-circuit voltage over SOC.
    pub voc_v: Curve,
    /// Discharge resistance over SOC.
    pub r_discharge_ohm: Curve,
    /// Charge resistance over SOC.
    pub r_charge_ohm: Curve,
    /// Energy at SOC 1.
    pub energy_capacity_j: f64,
    /// SOC window and start.
    pub soc_min: f64,
    /// Upper end of the window.
    pub soc_max: f64,
    /// Start (and DP end) SOC.
    pub soc_initial: f64,
    /// Terminal power limits (positive numbers).
    pub max_discharge_power_w: f64,
    /// Terminal charge limit.
    pub max_charge_power_w: f64,
    /// Nominal voltage.
    pub nominal_voltage_v: f64,
    /// How internal and terminal power relate.
    pub losses: BatteryLosses,
}

/// The loss model of a battery.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BatteryLosses {
    /// `V_oc` behind `R` (eq. 2.17-2.18): the curves `voc_v`, `r_charge_ohm`, `r_discharge_ohm`.
    InternalResistance,
    /// One efficiency each way, at any power and SOC (FASTSim's ReversibleEnergyStorage):
    /// charging stores `η·P`, discharging draws `P/η`. The curves are unused.
    ConstantEfficiency(f64),
}

impl BatteryModel {
    /// Internal power from terminal power (eq. 2.17 charging, 2.18 discharging).
    pub fn internal_from_terminal(&self, terminal_w: f64, soc: f64) -> Result<f64, BatteryLimit> {
        internal_from_terminal(
            self.losses,
            terminal_w,
            soc,
            self.voc_v.eval(soc),
            || self.r_charge_ohm.eval(soc),
            || self.r_discharge_ohm.eval(soc),
        )
    }

    /// Terminal power from internal power: `P_batt = P_s + R·(P_s/V_oc)²` either way.
    pub fn terminal_from_internal(&self, internal_w: f64, soc: f64) -> Result<f64, BatteryLimit> {
        terminal_from_internal(
            self.losses,
            internal_w,
            soc,
            self.voc_v.eval(soc),
            || self.r_charge_ohm.eval(soc),
            || self.r_discharge_ohm.eval(soc),
        )
    }

    /// The battery at one SOC, its voltage and resistances looked up once for many powers.
    pub fn at_soc(&self, soc: f64) -> BatteryAtSoc {
        BatteryAtSoc {
            losses: self.losses,
            soc,
            v: self.voc_v.eval(soc),
            r_charge: self.r_charge_ohm.eval(soc),
            r_discharge: self.r_discharge_ohm.eval(soc),
        }
    }

    /// Thesis efficiency `P_s / P_batt` (eq. 2.19): < 1 charging, > 1 discharging, 1 at 0.
    pub fn efficiency(&self, terminal_w: f64, soc: f64) -> Result<f64, BatteryLimit> {
        if terminal_w == 0.0 {
            return Ok(1.0);
        }
        Ok(self.internal_from_terminal(terminal_w, soc)? / terminal_w)
    }

    /// The most the cells can give at their terminals at a SOC, whatever the limits: `V²/4R`
    /// behind a resistance, unbounded at a constant efficiency.
    pub fn most_discharge_w(&self, soc: f64) -> f64 {
        match self.losses {
            BatteryLosses::InternalResistance => {
                let v = self.voc_v.eval(soc);
                v * v / (4.0 * self.r_discharge_ohm.eval(soc))
            }
            BatteryLosses::ConstantEfficiency(_) => f64::INFINITY,
        }
    }

    /// Internal power range that the terminal limits allow at a SOC: `(most discharge, most charge)`.
    pub fn internal_range_w(&self, soc: f64) -> Result<(f64, f64), BatteryLimit> {
        Ok((
            self.internal_from_terminal(-self.max_discharge_power_w, soc)?,
            self.internal_from_terminal(self.max_charge_power_w, soc)?,
        ))
    }
}

/// A battery at one SOC ([`BatteryModel::at_soc`]): its conversions are the model's, bit
/// for bit, without looking the voltage and resistances up again for every power.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatteryAtSoc {
    losses: BatteryLosses,
    soc: f64,
    v: f64,
    r_charge: f64,
    r_discharge: f64,
}

impl BatteryAtSoc {
    /// As [`BatteryModel::internal_from_terminal`] at this SOC.
    #[inline]
    pub fn internal_from_terminal(&self, terminal_w: f64) -> Result<f64, BatteryLimit> {
        internal_from_terminal(
            self.losses,
            terminal_w,
            self.soc,
            self.v,
            || self.r_charge,
            || self.r_discharge,
        )
    }

    /// As [`BatteryModel::terminal_from_internal`] at this SOC.
    #[inline]
    pub fn terminal_from_internal(&self, internal_w: f64) -> Result<f64, BatteryLimit> {
        terminal_from_internal(
            self.losses,
            internal_w,
            self.soc,
            self.v,
            || self.r_charge,
            || self.r_discharge,
        )
    }
}

/// Internal power from terminal power at open-circuit voltage `v`, the resistance looked up
/// only for the direction of the flow.
#[inline]
fn internal_from_terminal(
    losses: BatteryLosses,
    terminal_w: f64,
    soc: f64,
    v: f64,
    r_charge: impl FnOnce() -> f64,
    r_discharge: impl FnOnce() -> f64,
) -> Result<f64, BatteryLimit> {
    if let BatteryLosses::ConstantEfficiency(eta) = losses {
        return Ok(if terminal_w >= 0.0 {
            terminal_w * eta
        } else {
            terminal_w / eta
        });
    }
    if terminal_w >= 0.0 {
        let r = r_charge();
        let i = (-v + (v * v + 4.0 * r * terminal_w).sqrt()) / (2.0 * r);
        Ok(v * i)
    } else {
        let r = r_discharge();
        let p_out = -terminal_w;
        let disc = v * v - 4.0 * r * p_out;
        if disc < 0.0 {
            return Err(BatteryLimit::Discriminant {
                requested_w: p_out,
                max_w: v * v / (4.0 * r),
                soc,
            });
        }
        let i = (v - disc.sqrt()) / (2.0 * r);
        Ok(-v * i)
    }
}

/// Terminal power from internal power at open-circuit voltage `v`.
#[inline]
fn terminal_from_internal(
    losses: BatteryLosses,
    internal_w: f64,
    soc: f64,
    v: f64,
    r_charge: impl FnOnce() -> f64,
    r_discharge: impl FnOnce() -> f64,
) -> Result<f64, BatteryLimit> {
    if let BatteryLosses::ConstantEfficiency(eta) = losses {
        return Ok(if internal_w >= 0.0 {
            internal_w / eta
        } else {
            internal_w * eta
        });
    }
    let i = internal_w / v;
    if internal_w >= 0.0 {
        Ok(internal_w + r_charge() * i * i)
    } else {
        let r = r_discharge();
        // Past I = V/2R more internal power gives less at the terminals: never useful.
        let limit = -v * v / (2.0 * r);
        if internal_w < limit {
            return Err(BatteryLimit::PastMaxPower {
                internal_w,
                limit_w: limit,
                soc,
            });
        }
        Ok(internal_w + r * i * i)
    }
}

impl InternalResistanceBattery {
    /// Plausible ranges: beyond them a value is a typo or a unit mix-up, and the optimiser's
    /// grid (one control per `grid_j` of power) would need unbounded memory.
    fn check_ranges(&self) -> Result<(), FieldError> {
        let v = &self.open_circuit_voltage_v;
        check::all_in("open_circuit_voltage_v", v, 1.0, 2000.0, "V")?;
        for (name, r) in [
            ("discharge_resistance_ohm", &self.discharge_resistance_ohm),
            ("charge_resistance_ohm", &self.charge_resistance_ohm),
        ] {
            check::all_in(name, r, 1e-6, 100.0, "Ω")?;
        }
        check::range("capacity_ah", self.capacity_ah, 0.01, 10_000.0, "Ah")?;
        check::range(
            "nominal_voltage_v",
            self.nominal_voltage_v,
            1.0,
            2000.0,
            "V",
        )?;
        if let Some(e) = self.energy_capacity_j {
            check::range("energy_capacity_j", e, 1000.0, 1e10, "J")?;
        }
        for (name, p) in [
            ("max_discharge_power_w", self.max_discharge_power_w),
            ("max_charge_power_w", self.max_charge_power_w),
        ] {
            check::positive_up_to(name, p, MAX_POWER_W, "W")?;
        }
        Ok(())
    }
}

/// A battery's SOC window and start: `soc_min < soc_max` in [0, 1], `soc_initial` within.
pub(crate) fn check_soc_window(min: f64, max: f64, initial: f64) -> Result<(), FieldError> {
    check::within("soc_min", min, 0.0, 1.0)?;
    check::within("soc_max", max, min, 1.0)?;
    if max <= min {
        return Err(FieldError::new(
            "soc_max",
            format!("must be above soc_min {min}"),
            max,
        ));
    }
    check::within("soc_initial", initial, min, max)
}

/// Largest terminal power (W) a battery may declare: beyond any car's (5 MW).
pub const MAX_POWER_W: f64 = 5e6;

impl InternalResistanceBattery {
    /// `n` of this battery in series (a pack of `n` of the module a part describes): open-
    /// circuit and nominal voltage, both resistances, stored energy and power limits × n;
    /// capacity (A·h) and the SOC window unchanged.
    pub fn in_series(&self, n: u32) -> Scaled<Self> {
        let s = f64::from(n);
        Scaled {
            part: Self {
                open_circuit_voltage_v: times(&self.open_circuit_voltage_v, s),
                discharge_resistance_ohm: times(&self.discharge_resistance_ohm, s),
                charge_resistance_ohm: times(&self.charge_resistance_ohm, s),
                nominal_voltage_v: self.nominal_voltage_v * s,
                energy_capacity_j: self.energy_capacity_j.map(|e| e * s),
                max_discharge_power_w: self.max_discharge_power_w * s,
                max_charge_power_w: self.max_charge_power_w * s,
                ..self.clone()
            },
            factor: s,
            what:
                "voltages, resistances, energy and power limits x n (A·h and SOC window unchanged)",
        }
    }
}

#[typetag::serde(name = "internal_resistance_battery")]
impl Battery for InternalResistanceBattery {
    fn validate(&self) -> Result<(), FieldError> {
        self.model().map(|_| ())
    }

    fn scaled(&self, scale: &Scale) -> Result<Scaled<Box<dyn Battery>>, FieldError> {
        match *scale {
            Scale::Modules(n) => {
                let s = self.in_series(n);
                Ok(Scaled {
                    part: Box::new(s.part),
                    factor: s.factor,
                    what: s.what,
                })
            }
            Scale::DisplacementL(_) | Scale::RatedPowerW(_) => {
                Err(scale.refused("internal_resistance_battery"))
            }
        }
    }

    fn model(&self) -> Result<BatteryModel, FieldError> {
        check::breakpoints("soc_breakpoints", &self.soc_breakpoints)?;
        let n = self.soc_breakpoints.len();
        for (i, s) in self.soc_breakpoints.iter().enumerate() {
            check::within(&format!("soc_breakpoints[{i}]"), *s, 0.0, 1.0)?;
        }
        for (name, v) in [
            ("open_circuit_voltage_v", &self.open_circuit_voltage_v),
            ("discharge_resistance_ohm", &self.discharge_resistance_ohm),
            ("charge_resistance_ohm", &self.charge_resistance_ohm),
        ] {
            check::len(name, v.len(), n, "SOC breakpoint")?;
            for (i, x) in v.iter().enumerate() {
                check::positive(&format!("{name}[{i}]"), *x)?;
            }
        }
        check::positive("capacity_ah", self.capacity_ah)?;
        check::positive("nominal_voltage_v", self.nominal_voltage_v)?;
        if let Some(e) = self.energy_capacity_j {
            check::positive("energy_capacity_j", e)?;
        }
        check_soc_window(self.soc_min, self.soc_max, self.soc_initial)?;
        check::positive("max_discharge_power_w", self.max_discharge_power_w)?;
        check::positive("max_charge_power_w", self.max_charge_power_w)?;
        self.check_ranges()?;
        let xs = self.soc_breakpoints.clone();
        let model = BatteryModel {
            voc_v: Curve::new(
                "open_circuit_voltage_v",
                xs.clone(),
                self.open_circuit_voltage_v.clone(),
            )?,
            r_discharge_ohm: Curve::new(
                "discharge_resistance_ohm",
                xs.clone(),
                self.discharge_resistance_ohm.clone(),
            )?,
            r_charge_ohm: Curve::new(
                "charge_resistance_ohm",
                xs,
                self.charge_resistance_ohm.clone(),
            )?,
            energy_capacity_j: self
                .energy_capacity_j
                .unwrap_or(self.capacity_ah * 3600.0 * self.nominal_voltage_v),
            soc_min: self.soc_min,
            soc_max: self.soc_max,
            soc_initial: self.soc_initial,
            max_discharge_power_w: self.max_discharge_power_w,
            max_charge_power_w: self.max_charge_power_w,
            nominal_voltage_v: self.nominal_voltage_v,
            losses: BatteryLosses::InternalResistance,
        };
        // The discharge limit must be reachable everywhere in the window (eq. 2.18).
        for s in [self.soc_min, self.soc_initial, self.soc_max] {
            model
                .internal_from_terminal(-self.max_discharge_power_w, s)
                .map_err(|e| {
                    FieldError::new(
                        "max_discharge_power_w",
                        e.to_string(),
                        self.max_discharge_power_w,
                    )
                })?;
        }
        Ok(model)
    }
}

inventory::submit! {
    Kind { tag: "internal_resistance_battery", role: "battery", summary: "battery as V_oc(SOC) behind R_i(SOC), separate charge/discharge resistance (thesis eq. 2.8-2.19)" }
}
