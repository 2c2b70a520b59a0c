//! Shaft speed per step: the gear from the cycle or a schedule, or the CVT ratio on the OOL.

use crate::architecture::SpeedPolicy;
use crate::model::Toggles;
use crate::point::OperatingPoint;
use crate::powertrain::Powertrain;
use crate::{Infeasible, StepError};
use components::{EngineLimit, Ratios};
use cycles::{Cycle, GearSchedule, Step};

/// Iterations of the CVT's ratio ↔ engine-power fixed point; the ratio moves little after 3.
pub const CVT_ITERATIONS: usize = 6;

/// An operating point or why the step or point is infeasible.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PointError {
    /// The step itself cannot be driven.
    #[error(transparent)]
    Step(#[from] StepError),
    /// This control at this step breaks a limit.
    #[error(transparent)]
    Point(#[from] Infeasible),
}

impl Powertrain {
    /// The cycle as this vehicle drives it: a stepped gearbox gets the cycle's gears, or the
    /// default [`GearSchedule`] where the cycle prescribes none; gears are checked against
    /// the gearbox.
    pub fn prepare_cycle(&self, cycle: &Cycle) -> Result<Cycle, cycles::CycleError> {
        match (&self.ratios, self.policy) {
            (Ratios::Discrete(_), SpeedPolicy::Gear) => {
                let c = if cycle.gear.is_some() {
                    cycle.clone()
                } else {
                    cycle.with_gears(&GearSchedule::default())
                };
                c.validate_gears(self.n_gears())?;
                Ok(c)
            }
            _ => Ok(cycle.clone()),
        }
    }

    /// Gear and ratio engaged at step `k` of a prepared cycle (`None`: neutral or CVT).
    pub fn engaged(&self, cycle: &Cycle, k: usize) -> Option<(u8, f64)> {
        if self.policy != SpeedPolicy::Gear {
            return None;
        }
        let g = cycle.traction_gear(k)?;
        Some((g, self.gear_ratio(g)?))
    }

    /// For a CVT at a moving step, the ratio that runs the engine on its OOL for `engine_w`,
    /// within the CVT's range and, where that range allows, the engine's speed range;
    /// `None` for a stepped gearbox or at standstill.
    pub fn ool_ratio(&self, step: &Step, engine_w: f64) -> Option<f64> {
        let Ratios::Continuous { min, max } = self.ratios else {
            return None;
        };
        if self.policy != SpeedPolicy::EngineOol || step.is_standstill() {
            return None;
        }
        let w_out = (step.speed_m_s / self.body.wheel_radius_m
            * self.transmission.final_drive_ratio())
        .max(1e-9);
        let hi = max.min(self.engine.max_speed_rad_s() / w_out).max(min);
        let lo = min.max(self.engine.min_speed_rad_s() / w_out).min(hi);
        Some((self.ool.speed_for_power(engine_w.max(0.0)) / w_out).clamp(lo, hi))
    }

    /// The operating point at step `k` for a battery internal power, whatever the layout:
    /// the prescribed gear, or for a CVT the ratio that puts the engine on its OOL.
    pub fn point(
        &self,
        cycle: &Cycle,
        k: usize,
        internal_w: f64,
        engine_on: bool,
        t: &Toggles,
    ) -> Result<OperatingPoint, PointError> {
        let step = cycle.step(k);
        match (self.policy, &self.ratios) {
            (SpeedPolicy::EngineOol, Ratios::Continuous { .. }) if !step.is_standstill() => {
                let ool = |engine_w: f64| self.ool_ratio(&step, engine_w).unwrap_or(1.0);
                let mut ratio = ool(0.0);
                let mut last = None;
                for _ in 0..CVT_ITERATIONS {
                    let d = self.demand(&step, Some((0, ratio)), t)?;
                    let p = self.evaluate(&d, internal_w, engine_on, t);
                    let engine_w = match &p {
                        Ok(p) => p.engine_w,
                        Err(_) => d.shaft_demand_w.max(0.0),
                    };
                    last = Some(p);
                    ratio = ool(engine_w);
                }
                match last {
                    Some(p) => Ok(p?),
                    None => Err(StepError::NoGear { k }.into()),
                }
            }
            _ => {
                let engaged = self.engaged(cycle, k);
                if engaged.is_none()
                    && !step.is_standstill()
                    && self.policy == SpeedPolicy::Gear
                    && cycle.gear.is_none()
                {
                    return Err(StepError::NoGear { k }.into());
                }
                let d = self.demand(&step, engaged, t)?;
                Ok(self.evaluate(&d, internal_w, engine_on, t)?)
            }
        }
    }

    /// As [`Powertrain::point`], but where the engine cannot deliver in the prescribed gear
    /// a lower gear is tried, as a driver would (and the regulation allows): the gear used is
    /// in the returned point.
    pub fn point_with_downshift(
        &self,
        cycle: &Cycle,
        k: usize,
        internal_w: f64,
        engine_on: bool,
        t: &Toggles,
    ) -> Result<OperatingPoint, PointError> {
        let first = self.point(cycle, k, internal_w, engine_on, t);
        let Err(PointError::Point(Infeasible::Engine {
            limit: EngineLimit::AboveWot { .. },
            ..
        })) = &first
        else {
            return first;
        };
        let Some((g, _)) = self.engaged(cycle, k) else {
            return first;
        };
        let step = cycle.step(k);
        for lower in (1..g).rev() {
            let Some(ratio) = self.gear_ratio(lower) else {
                continue;
            };
            let Ok(d) = self.demand(&step, Some((lower, ratio)), t) else {
                continue;
            };
            if let Ok(p) = self.evaluate(&d, internal_w, engine_on, t) {
                return Ok(p);
            }
        }
        first
    }
}
