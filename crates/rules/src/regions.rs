//! Mode regions on one axis (drive power or gearbox-input torque) with a linear law inside
//! each: the shared core of the power-split and torque-split controllers (thesis §6.1–6.2).

use crate::context::{Context, Decision};
use crate::error::RulesError;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// What a region of the driving range does. Braking (BER) and standstill (IS) are not
/// regions: every controller recovers braking power and stops the engine at standstill.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RegionMode {
    /// M: the motor covers the whole drive power.
    MotorOnly,
    /// CH: the engine drives and charges through the motor by the region's law.
    Charge,
    /// E: engine only.
    Engine,
    /// MA: the motor assists the engine by the region's law.
    Assist,
}

impl RegionMode {
    /// The thesis's short name.
    pub fn name(self) -> &'static str {
        match self {
            RegionMode::MotorOnly => "M",
            RegionMode::Charge => "CH",
            RegionMode::Engine => "E",
            RegionMode::Assist => "MA",
        }
    }

    /// Whether the region's motor power follows its linear law.
    pub fn has_law(self) -> bool {
        matches!(self, RegionMode::Charge | RegionMode::Assist)
    }
}

/// One region: it applies up to (excluding) `below`, from the previous region's bound.
///
/// In a `charge` or `assist` region the motor delivers `slope · x + intercept` (x the axis
/// value, the result in the axis's unit: W on the power axis, N·m of motor torque on the
/// torque axis), clamped to the motor's range and, for charging, to ≤ 0, for assist to ≥ 0.
/// The thesis's charge law `P_em = −0.4 (P_v − 1000 W)` is slope −0.4, intercept 400 W.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Upper bound (exclusive); absent on the last region, which runs to infinity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub below: Option<f64>,
    /// The mode.
    pub mode: RegionMode,
    /// Law slope (charge and assist only).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub slope: f64,
    /// Law intercept in the axis's unit (charge and assist only).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub intercept: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl Region {
    /// A region without a law.
    pub fn new(mode: RegionMode, below: Option<f64>) -> Self {
        Self {
            below,
            mode,
            slope: 0.0,
            intercept: 0.0,
        }
    }

    /// A region with the law `slope · x + intercept`.
    pub fn with_law(mode: RegionMode, below: Option<f64>, slope: f64, intercept: f64) -> Self {
        Self {
            below,
            mode,
            slope,
            intercept,
        }
    }
}

/// Which quantity the regions are laid on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// Drive power at the gearbox input P_v (W); laws give motor power (W).
    Power,
    /// Torque at the gearbox input T_mt (N·m); laws give motor torque (N·m).
    Torque,
}

impl Axis {
    /// The axis value of a step.
    pub fn value(self, ctx: &Context) -> f64 {
        match self {
            Axis::Power => ctx.drive_w,
            Axis::Torque => ctx.torque_nm,
        }
    }

    /// A law's output in motor power (W).
    pub fn to_motor_w(self, ctx: &Context, y: f64) -> f64 {
        match self {
            Axis::Power => y,
            Axis::Torque => y * ctx.shaft_speed_rad_s,
        }
    }

    /// The unit, for listings.
    pub fn unit(self) -> &'static str {
        match self {
            Axis::Power => "W",
            Axis::Torque => "N·m",
        }
    }

    /// The symbol, for listings.
    pub fn symbol(self) -> &'static str {
        match self {
            Axis::Power => "P_v",
            Axis::Torque => "T_mt",
        }
    }
}

/// Checks a region list: finite numbers, bounds strictly increasing, only the last unbounded.
pub(crate) fn validate(kind: &'static str, regions: &[Region]) -> Result<(), RulesError> {
    let err = |i: usize, f: &str, rule: &str| RulesError::Parameter {
        kind,
        field: format!("regions[{i}].{f}"),
        rule: rule.to_string(),
    };
    if regions.is_empty() {
        return Err(RulesError::Parameter {
            kind,
            field: "regions".into(),
            rule: "needs at least one region".into(),
        });
    }
    let mut last = f64::NEG_INFINITY;
    for (i, r) in regions.iter().enumerate() {
        if !(r.slope.is_finite() && r.intercept.is_finite()) {
            return Err(err(i, "slope", "slope and intercept must be finite"));
        }
        match (r.below, i + 1 == regions.len()) {
            (Some(b), _) if !b.is_finite() => return Err(err(i, "below", "must be finite")),
            (Some(b), _) if b <= last => {
                return Err(err(i, "below", "bounds must increase strictly"))
            }
            (Some(b), _) => last = b,
            (None, false) => return Err(err(i, "below", "only the last region may be unbounded")),
            (None, true) => {}
        }
    }
    Ok(())
}

/// The region for axis value `x` (the last one above every bound).
pub(crate) fn lookup(regions: &[Region], x: f64) -> Option<&Region> {
    regions
        .iter()
        .find(|r| r.below.is_none_or(|b| x < b))
        .or(regions.last())
}

/// The decision of a region table for a step: IS at standstill, BER when braking, else the
/// region of the axis value and its law.
pub(crate) fn decide(regions: &[Region], axis: Axis, ctx: &Context) -> Decision {
    if ctx.standstill {
        return Decision::idle_stop(ctx);
    }
    if ctx.braking || ctx.drive_w < 0.0 {
        return Decision::ber(ctx);
    }
    let x = axis.value(ctx);
    let Some(r) = lookup(regions, x) else {
        return Decision::engine(ctx);
    };
    let law = || axis.to_motor_w(ctx, r.slope * x + r.intercept);
    match r.mode {
        RegionMode::MotorOnly => Decision::motor_only(ctx),
        RegionMode::Engine => Decision::engine(ctx),
        RegionMode::Charge => Decision::charge(ctx, law()),
        RegionMode::Assist => Decision::assist(ctx, law()),
    }
}

/// A listing like the thesis's: one line per region.
/// Rules derived on layout kind `derived_on` drive that kind only.
pub(crate) fn fits(derived_on: Option<&str>, layout: &crate::LayoutFacts) -> Result<(), String> {
    match derived_on {
        Some(kind) if kind != layout.kind => Err(format!(
            "these rules were derived on a `{kind}` layout, and their regions and laws hold on \
             that drive line only; this car's layout is `{}` (derive rules on it: `cargo xtask \
             derive --vehicle ...`)",
            layout.kind
        )),
        _ => Ok(()),
    }
}

pub(crate) fn describe(title: &str, regions: &[Region], axis: Axis) -> String {
    let (sym, unit) = (axis.symbol(), axis.unit());
    let scale = |x: f64| match axis {
        Axis::Power => format!("{:.0}", x),
        Axis::Torque => format!("{:.1}", x),
    };
    let mut out = format!("{title}\n  standstill: IS (engine off)\n  braking ({sym} < 0): BER, motor takes what it can\n");
    let mut from: Option<f64> = None;
    for r in regions {
        // A region open at an end says so in words: no infinity in a report.
        let range = match (from, r.below) {
            (Some(lo), Some(hi)) => format!("{} <= {sym} < {} {unit}", scale(lo), scale(hi)),
            (None, Some(hi)) => format!("{sym} < {} {unit} (no lower limit)", scale(hi)),
            (Some(lo), None) => format!("{sym} >= {} {unit} (no upper limit)", scale(lo)),
            (None, None) => format!("any {sym} (no limit)"),
        };
        let law = match r.mode {
            RegionMode::MotorOnly => "P_em = P_v".to_string(),
            RegionMode::Engine => "P_em = 0".to_string(),
            RegionMode::Charge | RegionMode::Assist => {
                let q = match axis {
                    Axis::Power => "P_em",
                    Axis::Torque => "T_em",
                };
                format!("{q} = {:.3} {sym} {:+.1} {unit}", r.slope, r.intercept)
            }
        };
        let _ = writeln!(out, "  {range}: {:<2} {law}", r.mode.name());
        from = r.below;
    }
    out
}
