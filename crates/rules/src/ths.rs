//! `ths`: the Toyota Hybrid System's own strategy as ADVISOR 2003 models the 1997 Prius
//! (`PTC_PRIUS_JPN`), a baseline for the DP and the derived rules on a power split.
//!
//! Below `electric_below_m_s` and while the power asked (plus the charging wish) stays under
//! `engine_min_w`, the car drives electrically, unless the SOC is below `engine_on_soc`.
//! Otherwise the engine runs and covers the drive power plus a charging wish that grows
//! linearly as the SOC falls below `soc_target` (negative above it: the battery assists),
//! never below `engine_min_w`; the machines take or give the difference. Braking recovers
//! what the layout lets through; at a standstill the engine stops where allowed.
//!
//! Reference: ADVISOR 2003 data file `PTC_PRIUS_JPN.m` (NREL): `cs_electric_launch_spd`
//! 45 km/h, `cs_min_pwr` 6 kW, `cs_eng_on_soc` 0.5, `cs_target_soc` 0.6, `cs_lo_soc` 0.45,
//! `cs_hi_soc` 0.75.

use crate::context::{Context, Decision};
use crate::controller::Controller;
use crate::error::RulesError;
use components::Kind;
use drivetrain::{Mode, StepModel};
use serde::{Deserialize, Serialize};

fn d_launch() -> f64 {
    12.5
}
fn d_min_w() -> f64 {
    6000.0
}
fn d_on_soc() -> f64 {
    0.5
}
fn d_target() -> f64 {
    0.6
}
fn d_gain() -> f64 {
    // 15 kW (about the pack's power) at cs_lo_soc, 0.15 below the target.
    100_000.0
}

/// The THS baseline (thresholds of ADVISOR's `PTC_PRIUS_JPN`).
///
/// ```
/// let c: Box<dyn rules::Controller> = serde_json::from_str(r#"{"type": "ths"}"#).unwrap();
/// assert_eq!(c.tag(), "ths");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ths {
    /// Speed below which the car may drive electrically (`cs_electric_launch_spd`).
    #[serde(default = "d_launch")]
    pub electric_below_m_s: f64,
    /// Least engine power: below it the engine is off where allowed (`cs_min_pwr`).
    #[serde(default = "d_min_w")]
    pub engine_min_w: f64,
    /// Below this SOC the engine must run (`cs_eng_on_soc`).
    #[serde(default = "d_on_soc")]
    pub engine_on_soc: f64,
    /// The SOC the charging wish steers to (`cs_target_soc`).
    #[serde(default = "d_target")]
    pub soc_target: f64,
    /// Charging wish per unit of SOC below the target (W); ADVISOR's file names no gain, so
    /// the default reaches about the pack's 15 kW at `cs_lo_soc` (0.45).
    #[serde(default = "d_gain")]
    pub charge_w_per_soc: f64,
}

impl Default for Ths {
    fn default() -> Self {
        Self {
            electric_below_m_s: d_launch(),
            engine_min_w: d_min_w(),
            engine_on_soc: d_on_soc(),
            soc_target: d_target(),
            charge_w_per_soc: d_gain(),
        }
    }
}

#[typetag::serde(name = "ths")]
impl Controller for Ths {
    fn decide(&mut self, ctx: &Context, _step: &dyn StepModel) -> Decision {
        if ctx.standstill {
            return Decision::idle_stop(ctx);
        }
        if ctx.braking || ctx.drive_w < 0.0 {
            return Decision::ber(ctx);
        }
        let wish = self.charge_w_per_soc * (self.soc_target - ctx.soc);
        let engine_w = ctx.drive_w + wish;
        let electric = ctx.speed_m_s < self.electric_below_m_s
            && engine_w < self.engine_min_w
            && ctx.soc >= self.engine_on_soc
            && ctx.engine_off_allowed;
        if electric {
            return Decision::motor_only(ctx);
        }
        let motor_w =
            (ctx.drive_w - engine_w.max(self.engine_min_w)).clamp(ctx.motor_min_w, ctx.motor_max_w);
        Decision {
            mode: if motor_w > 0.0 {
                Mode::MA
            } else if motor_w < 0.0 {
                Mode::CH
            } else {
                Mode::E
            },
            motor_w,
            engine_on: true,
        }
    }
    fn validate(&self) -> Result<(), RulesError> {
        let check = |field: &str, v: f64, lo: f64, hi: f64, unit: &str| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(RulesError::Parameter {
                    kind: "ths",
                    field: field.to_string(),
                    rule: format!("must be in [{lo}, {hi}] {unit}, got {}", interp::Shown(v)),
                })
            }
        };
        check(
            "electric_below_m_s",
            self.electric_below_m_s,
            0.0,
            60.0,
            "m/s",
        )?;
        check("engine_min_w", self.engine_min_w, 0.0, 200e3, "W")?;
        check("engine_on_soc", self.engine_on_soc, 0.0, 1.0, "")?;
        check("soc_target", self.soc_target, 0.0, 1.0, "")?;
        check("charge_w_per_soc", self.charge_w_per_soc, 0.0, 1e7, "W")
    }
    fn fits(&self, layout: &crate::LayoutFacts) -> Result<(), String> {
        if layout.freedoms.engine_speed {
            return Ok(());
        }
        Err(format!(
            "the THS strategy sets the engine's power and leaves its speed to the power split's \
             generator, so it needs a layout whose engine speed is free of the road speed; the \
             `{}` layout ties the engine to the wheels (use the car's own strategy or derive one)",
            layout.kind
        ))
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
    fn tag(&self) -> &'static str {
        "ths"
    }
    fn describe(&self) -> String {
        format!(
            "THS baseline (ADVISOR PTC_PRIUS_JPN): electric below {} m/s and {} W, engine on below SOC {}, charging {} W per unit SOC below {}",
            self.electric_below_m_s, self.engine_min_w, self.engine_on_soc, self.charge_w_per_soc, self.soc_target
        )
    }
}

inventory::submit! {
    Kind { tag: "ths", role: "controller", summary: "Toyota THS baseline (ADVISOR PTC_PRIUS_JPN): electric at low speed and power, engine on below a SOC, charging towards a target" }
}
