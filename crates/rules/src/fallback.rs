//! Turning a controller's decision into a feasible operating point: the decision as asked,
//! else the nearest thing the car can do, and a note saying which fallback was taken.

use crate::context::{Context, Decision};
use components::BatteryModel;
use drivetrain::{Infeasible, OperatingPoint, StepModel};
use serde::Serialize;

/// Which fallback produced a step's operating point (none: the decision as asked).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Fallback {
    /// The motor power was clipped to the motor's or battery's range at this speed.
    MotorLimit,
    /// The battery power was cut back so the SOC stays inside its window.
    SocWindow,
    /// The engine had to run (engine off could not cover the demand or is not allowed).
    EngineOn,
    /// The engine could not deliver in the prescribed gear: a lower gear, same motor power.
    Downshift,
    /// The engine could not deliver: the motor assists as much as it can.
    MaxAssist,
    /// The decision broke a motor or battery limit: engine only.
    EngineOnly,
    /// Nothing near the decision worked: the battery power nearest to it that is feasible.
    Search,
    /// The car cannot follow the trace here (engine at full load plus the motor fall short):
    /// the shaft gets what they can give, the rest of the demand is unmet (best-effort runs
    /// only).
    Unmet,
}

impl Fallback {
    /// Short name for the per-step mode column.
    pub fn name(self) -> &'static str {
        match self {
            Fallback::MotorLimit => "motor_limit",
            Fallback::SocWindow => "soc_window",
            Fallback::EngineOn => "engine_on",
            Fallback::Downshift => "downshift",
            Fallback::MaxAssist => "max_assist",
            Fallback::EngineOnly => "engine_only",
            Fallback::Search => "search",
            Fallback::Unmet => "unmet",
        }
    }
}

/// Below this (W) a clipped motor power counts as the decision itself.
const CLIP_TOL_W: f64 = 1.0;
/// Battery power step of the last-resort search (W).
const SEARCH_STEP_W: f64 = 100.0;
/// Shares of the most a step's view offers that a best-effort step is cut to when no motor
/// power drives it, largest first: the DP's (`problem`'s best effort), so both drive such a
/// step at about the same power.
const UNMET_SHARES: [f64; 11] = [
    1.0 - 1e-6,
    0.995,
    0.99,
    0.98,
    0.97,
    0.95,
    0.9,
    0.8,
    0.7,
    0.6,
    0.5,
];

/// What the resolver needs about the battery.
pub(crate) struct Resolver<'a> {
    pub soc: f64,
    /// Internal battery power range that keeps the SOC in its window over this step.
    pub window_w: (f64, f64),
    /// The battery, for the range its terminal limits allow at this SOC.
    pub battery: &'a BatteryModel,
    /// Whether a step the car cannot follow gets what engine and motor can give.
    pub best_effort: bool,
}

type Attempt = Result<(OperatingPoint, Option<Fallback>), Infeasible>;

/// A step's machine power range, as its view gives it.
fn range_of(step: &dyn StepModel) -> (f64, f64) {
    step.view()
        .map_or((0.0, 0.0), |v| (v.machine_min_w, v.machine_max_w))
}

impl Resolver<'_> {
    fn attempt(
        &self,
        step: &dyn StepModel,
        range: (f64, f64),
        motor_w: f64,
        engine_on: bool,
    ) -> Attempt {
        let m = motor_w.clamp(range.0, range.1);
        let clipped = (m - motor_w).abs() > CLIP_TOL_W;
        let internal = step.internal_for_machine(m, engine_on, self.soc)?;
        let cut = internal.clamp(self.window_w.0, self.window_w.1);
        let p = step.at(cut, engine_on, self.soc)?;
        let note = if cut != internal {
            Some(Fallback::SocWindow)
        } else if clipped {
            Some(Fallback::MotorLimit)
        } else {
            None
        };
        Ok((p, note))
    }

    /// The operating point for `dec`, or the first fallback that is feasible; the error is
    /// the limit the decision itself broke.
    pub fn resolve(&self, step: &dyn StepModel, ctx: &Context, dec: &Decision) -> Attempt {
        let range = (ctx.motor_min_w, ctx.motor_max_w);
        let reason = match self.attempt(step, range, dec.motor_w, dec.engine_on) {
            Ok(ok) => return Ok(ok),
            Err(e) => e,
        };
        let mut wot = reason.is_above_wot();
        if !dec.engine_on {
            match self.attempt(step, range, dec.motor_w, true) {
                Ok((p, _)) => return Ok((p, Some(Fallback::EngineOn))),
                Err(e) => wot |= e.is_above_wot(),
            }
        }
        if wot {
            // As a driver would: a lower gear first, then all the motor can give.
            let lower = step.downshifts();
            for dl in &lower {
                if let Ok((p, _)) =
                    self.attempt(dl.as_ref(), range_of(dl.as_ref()), dec.motor_w, true)
                {
                    return Ok((p, Some(Fallback::Downshift)));
                }
            }
            for (dl, rl) in std::iter::once((step, range))
                .chain(lower.iter().map(|dl| (dl.as_ref(), range_of(dl.as_ref()))))
            {
                if let Ok((p, _)) = self.attempt(dl, rl, rl.1, true) {
                    return Ok((p, Some(Fallback::MaxAssist)));
                }
            }
        }
        if let Ok((p, _)) = self.attempt(step, range, 0.0, true) {
            return Ok((p, Some(Fallback::EngineOnly)));
        }
        if let Some(found) = self.search(step) {
            return Ok(found);
        }
        if self.best_effort {
            if let Some(found) = self.unmet(step, range) {
                return Ok(found);
            }
        }
        Err(reason)
    }

    /// The demand cut to what the engine at full load and the motor at its most can give
    /// (less where the SOC window holds the motor back), in the gear where they give the
    /// most (the step's own or a lower one), or to shares of the step's demand
    /// ([`Resolver::unmet_at_most`]), whichever delivers more; the point's
    /// `shaft_demand_w` then says what was delivered.
    fn unmet(
        &self,
        step: &dyn StepModel,
        range: (f64, f64),
    ) -> Option<(OperatingPoint, Option<Fallback>)> {
        let by_sources = self.unmet_by_sources(step, range);
        let by_shares = self.unmet_at_most(step);
        match (by_sources, by_shares) {
            (Some(a), Some(b)) if b.0.shaft_demand_w > a.0.shaft_demand_w => Some(b),
            (Some(a), _) => Some(a),
            (None, b) => b,
        }
    }

    /// The demand cut to shares of the engine's full load plus the motor's most.
    fn unmet_by_sources(
        &self,
        step: &dyn StepModel,
        range: (f64, f64),
    ) -> Option<(OperatingPoint, Option<Fallback>)> {
        let lower = step.downshifts();
        let mut options: Vec<(&dyn StepModel, (f64, f64), f64)> = std::iter::once((step, range))
            .chain(lower.iter().map(|d| (d.as_ref(), range_of(d.as_ref()))))
            .filter_map(|(s, r)| {
                let engine_w = s.view().ok()?.engine_max_w;
                (engine_w > 0.0).then_some((s, r, engine_w))
            })
            .collect();
        options.sort_by(|a, b| (b.2 + b.1 .1).total_cmp(&(a.2 + a.1 .1)));
        for (s, r, engine_w) in options {
            for motor_w in [r.1, 0.0] {
                for frac in [1.0 - 1e-6, 0.99, 0.97, 0.95, 0.9, 0.8, 0.6, 0.4, 0.2, 0.0] {
                    let capped = s.capped(frac * engine_w + motor_w)?;
                    if let Ok((p, _)) = self.attempt(capped.as_ref(), r, motor_w, true) {
                        return Some((p, Some(Fallback::Unmet)));
                    }
                }
            }
        }
        None
    }

    /// The demand cut to shares of the most the step's view offers, as the DP's best effort
    /// cuts it, each driven at the battery power nearest zero that works. A power split's
    /// engine power reaches the wheels through its machines, so engine maximum plus machine
    /// maximum overstates what they deliver, and [`Resolver::unmet_by_sources`] ends far
    /// below what the car gives there.
    fn unmet_at_most(&self, step: &dyn StepModel) -> Option<(OperatingPoint, Option<Fallback>)> {
        let v = step.view().ok()?;
        let most = (v.engine_max_w + v.machine_max_w).min(v.drive_w);
        UNMET_SHARES.iter().find_map(|share| {
            let capped = step.capped(share * most)?;
            let s = capped.as_ref();
            self.nearest_feasible(|p_s| s.at(p_s, true, self.soc))
                .map(|p| (p, Some(Fallback::Unmet)))
        })
    }

    /// The battery powers the last-resort searches try: from zero outwards, in steps of
    /// [`SEARCH_STEP_W`], inside the SOC window and the battery's range.
    fn search_powers(&self) -> Vec<f64> {
        let Ok((b_lo, b_hi)) = self.battery.internal_range_w(self.soc) else {
            return Vec::new();
        };
        let lo = b_lo.max(self.window_w.0);
        let hi = b_hi.min(self.window_w.1);
        let n = ((hi - lo).max(0.0) / SEARCH_STEP_W).ceil().min(1e5) as usize;
        let mut powers: Vec<f64> = (0..=n)
            .map(|i| (lo + i as f64 * SEARCH_STEP_W).min(hi))
            .collect();
        powers.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
        powers
    }

    /// The first feasible point `eval` gives over [`Resolver::search_powers`].
    fn nearest_feasible(
        &self,
        eval: impl Fn(f64) -> Result<OperatingPoint, Infeasible>,
    ) -> Option<OperatingPoint> {
        self.search_powers()
            .into_iter()
            .find_map(|p_s| eval(p_s).ok())
    }

    /// Last resort: battery powers from zero outwards inside the window and the battery's
    /// range, engine on, the prescribed gear then lower ones.
    fn search(&self, step: &dyn StepModel) -> Option<(OperatingPoint, Option<Fallback>)> {
        let lower = step.downshifts();
        std::iter::once(step)
            .chain(lower.iter().map(|d| d.as_ref()))
            .find_map(|dl| self.nearest_feasible(|p_s| dl.at(p_s, true, self.soc)))
            .map(|p| (p, Some(Fallback::Search)))
    }
}
