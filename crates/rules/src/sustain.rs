//! `charge_sustaining`: wraps any controller with the SOC guard of thesis §6.1.2.

use crate::context::{Context, Decision};
use crate::controller::Controller;
use crate::error::RulesError;
use components::Kind;
use serde::{Deserialize, Serialize};

/// The SOC guard of thesis §6.1.2 around another controller.
///
/// Once the SOC falls to `soc_low` the guard latches (the thesis's boolean *a*): motor-only
/// and assist decisions (motor power > 0 while driving) become charging at `charge_w`
/// until the SOC is back at `soc_release`; E, CH, BER and IS pass unchanged. At or above
/// `soc_high` the engine does not charge (CH becomes E); braking energy is still recovered
/// until the battery's own window stops it (with the thesis's 0.8 = `soc_max` the two
/// coincide, and a lower `soc_high` should not throw free energy away). Defaults:
/// 0.3 / 0.35 / 0.8 and 3.6 kW, the mean charging power of the DP's charge-only model X
/// (thesis §5.5).
///
/// Reaching `soc_low` counts with a 10⁻⁶ margin: the simulator stops the SOC exactly at the
/// window's end, and that must trigger the guard.
///
/// ```
/// use rules::{ChargeSustaining, Controller, PowerSplit};
/// let cs = ChargeSustaining::new(Box::new(PowerSplit::default()));
/// let json = serde_json::to_string(&(Box::new(cs) as Box<dyn Controller>)).unwrap();
/// assert!(json.contains(r#""inner":{"type":"power_split""#));
/// ```
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChargeSustaining {
    /// The controller guarded.
    pub inner: Box<dyn Controller>,
    /// SOC at which recovery starts.
    #[serde(default = "default_low")]
    pub soc_low: f64,
    /// SOC at which recovery ends.
    #[serde(default = "default_release")]
    pub soc_release: f64,
    /// SOC from which no charging is allowed.
    #[serde(default = "default_high")]
    pub soc_high: f64,
    /// Charging power during recovery (mechanical, W, positive number).
    #[serde(default = "default_charge")]
    pub charge_w: f64,
    /// The latch (runtime state, not part of the description).
    #[serde(skip)]
    recovering: bool,
}

fn default_low() -> f64 {
    0.3
}
fn default_release() -> f64 {
    0.35
}
fn default_high() -> f64 {
    0.8
}
fn default_charge() -> f64 {
    3_600.0
}

/// Margin by which the SOC counts as having reached `soc_low`.
const REACHED: f64 = 1e-6;

impl ChargeSustaining {
    /// The thesis's guard around `inner`.
    pub fn new(inner: Box<dyn Controller>) -> Self {
        Self {
            inner,
            soc_low: default_low(),
            soc_release: default_release(),
            soc_high: default_high(),
            charge_w: default_charge(),
            recovering: false,
        }
    }

    /// Whether the guard is recovering now.
    pub fn recovering(&self) -> bool {
        self.recovering
    }
}

impl Clone for ChargeSustaining {
    fn clone(&self) -> Self {
        Self {
            inner: self.inner.clone_box(),
            soc_low: self.soc_low,
            soc_release: self.soc_release,
            soc_high: self.soc_high,
            charge_w: self.charge_w,
            recovering: self.recovering,
        }
    }
}

#[typetag::serde(name = "charge_sustaining")]
impl Controller for ChargeSustaining {
    fn decide(&mut self, ctx: &Context, step: &dyn drivetrain::StepModel) -> Decision {
        if ctx.soc <= self.soc_low + REACHED {
            self.recovering = true;
        } else if ctx.soc >= self.soc_release {
            self.recovering = false;
        }
        let d = self.inner.decide(ctx, step);
        let driving = !ctx.standstill && !ctx.braking;
        if self.recovering && driving && d.motor_w > 0.0 {
            return Decision::charge(ctx, -self.charge_w);
        }
        if ctx.soc >= self.soc_high - REACHED && driving && d.motor_w < 0.0 {
            return Decision::engine(ctx);
        }
        d
    }
    fn reset(&mut self) {
        self.recovering = false;
        self.inner.reset();
    }
    fn prepare(&mut self, start: &crate::RunStart<'_>) -> Result<(), RulesError> {
        self.inner.prepare(start)
    }
    fn validate(&self) -> Result<(), RulesError> {
        let err = |field: &str, rule: &str| RulesError::Parameter {
            kind: "charge_sustaining",
            field: field.to_string(),
            rule: rule.to_string(),
        };
        let ok = |x: f64| x.is_finite() && (0.0..=1.0).contains(&x);
        if !(ok(self.soc_low) && ok(self.soc_release) && ok(self.soc_high)) {
            return Err(err("soc_low", "SOC thresholds must be in [0, 1]"));
        }
        if !(self.soc_low < self.soc_release && self.soc_release < self.soc_high) {
            return Err(err("soc_release", "needs soc_low < soc_release < soc_high"));
        }
        if !(self.charge_w.is_finite() && self.charge_w >= 0.0) {
            return Err(err("charge_w", "must be finite and >= 0"));
        }
        self.inner
            .validate()
            .map_err(|e| err("inner", &e.to_string()))
    }
    fn fits(&self, layout: &crate::LayoutFacts) -> Result<(), String> {
        self.inner.fits(layout)
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
    fn tag(&self) -> &'static str {
        "charge_sustaining"
    }
    fn describe(&self) -> String {
        format!(
            "{}charge sustaining: at SOC {} no M/MA (charge {:.0} W instead) until SOC {}; from SOC {} no charging\n",
            self.inner.describe(),
            self.soc_low,
            self.charge_w,
            self.soc_release,
            self.soc_high
        )
    }
}

inventory::submit! {
    Kind { tag: "charge_sustaining", role: "controller", summary: "SOC guard around any controller: recover at 3.6 kW from SOC 0.3 to 0.35, no charging above 0.8 (thesis 6.1.2)" }
}
