//! `cvt`: engine and machine on one shaft into a CVT whose ratio keeps the engine on its
//! optimal operating line (thesis Appendix G). The optimiser sets the ratio per control
//! (for the engine power after the split); a controller sees the ratio chosen before the
//! split, for the engine covering the whole drive power.

use super::{collect_steps, ChargeRange, MachineCandidate, Query, StepModel, StepView, Steps};
use super::{engine_states, with_electric, Architecture, Cheapest, Layout, LayoutFactory};
use crate::electric::ElectricPath;
use crate::model::{GearMode, Toggles};
use crate::point::OperatingPoint;
use crate::powertrain::Parts;
use crate::shaft::{Demand, Shaft};
use crate::Infeasible;
use components::{FieldError, Kind, Ool, Ratios};
use cycles::{Cycle, CycleError, Step};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// Iterations of the CVT's ratio ↔ engine-power fixed point; the ratio moves little after 3.
pub const CVT_ITERATIONS: usize = 6;
/// Ratios tried across the whole range at full throttle (beside the OOL's): 1/47 of the
/// range apart, which puts the engine within about 1 % of its best speed.
const FULL_THROTTLE_RATIOS: usize = 48;

/// Engine and machine on one shaft driving a CVT whose ratio keeps the engine on its
/// optimal operating line (thesis Appendix G).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CvtOol {}

#[typetag::serde(name = "cvt")]
impl Architecture for CvtOol {
    fn check(&self, parts: &Parts) -> Result<(), FieldError> {
        let Ratios::Continuous { max, .. } = parts.transmission.ratios() else {
            return Err(FieldError::new(
                "transmission.type",
                "the cvt layout needs a continuously variable transmission",
                "a stepped gearbox",
            ));
        };
        parts.check_single_machine()?;
        let launch = parts.road_speed_kmh(parts.engine.min_speed_rad_s(), max);
        if launch > 25.0 {
            return Err(FieldError::new(
                "drivetrain.transmission.ratio_max",
                format!("holds the engine's minimum speed only above {launch:.1} km/h"),
                max,
            ));
        }
        Ok(())
    }

    fn assemble<'a>(&self, parts: &'a Parts, t: &Toggles, _gear: GearMode) -> Box<dyn Layout + 'a> {
        with_electric(parts, t, Factory { parts, t: *t })
    }
}

inventory::submit! {
    Kind { tag: "cvt", role: "architecture", summary: "engine + motor on one shaft into a CVT; engine speed on its optimal operating line within the ratio range" }
}

struct Factory<'a> {
    parts: &'a Parts,
    t: Toggles,
}

impl<'a> LayoutFactory<'a> for Factory<'a> {
    fn make<E: ElectricPath + 'a>(self, bus: E) -> Box<dyn Layout + 'a> {
        let (min, max) = match self.parts.transmission.ratios() {
            Ratios::Continuous { min, max } => (min, max),
            Ratios::Discrete(_) | Ratios::Planetary { .. } => (1.0, 1.0),
        };
        Box::new(CvtLayout {
            shaft: Shaft::new(self.parts, bus, &self.t),
            ool: &self.parts.ool,
            min,
            max,
        })
    }
}

#[derive(Debug)]
struct CvtLayout<'a, E> {
    shaft: Shaft<'a, E>,
    ool: &'a Ool,
    min: f64,
    max: f64,
}

impl<'a, E: ElectricPath> CvtLayout<'a, E> {
    /// For a moving step, the ratio that runs the engine on its OOL for `engine_w`, within
    /// the CVT's range and, where that range allows, the engine's speed range.
    fn ool_ratio(&self, step: &Step, engine_w: f64) -> f64 {
        let s = &self.shaft;
        let w_out =
            (step.speed_m_s / s.body.wheel_radius_m * s.transmission.final_drive_ratio()).max(1e-9);
        let (lo, hi) = self.ratio_range(step);
        (self.ool.speed_for_power(engine_w.max(0.0)) / w_out).clamp(lo, hi)
    }

    /// The ratio range at `step`: the CVT's, narrowed to the engine's speed range where
    /// that range allows (as [`Self::ool_ratio`] clamps).
    fn ratio_range(&self, step: &Step) -> (f64, f64) {
        let s = &self.shaft;
        let w_out =
            (step.speed_m_s / s.body.wheel_radius_m * s.transmission.final_drive_ratio()).max(1e-9);
        let hi = self
            .max
            .min(s.engine.max_speed_rad_s() / w_out)
            .max(self.min);
        let lo = self.min.max(s.engine.min_speed_rad_s() / w_out).min(hi);
        (lo, hi)
    }

    fn make(&self, step: Step) -> CvtStep<'_, 'a, E> {
        CvtStep {
            layout: self,
            step,
            natural: self.controller_demand(&step),
            across: OnceLock::new(),
        }
    }

    fn demand(&self, step: &Step, ratio: f64) -> Result<Demand<E::AtSpeed>, Infeasible> {
        self.shaft.demand(step, Some((0, ratio)))
    }

    /// The demand a controller decides on: the ratio for the engine covering the drive
    /// power alone (chosen before the split, so the controller's own machine power does
    /// not move it).
    fn controller_demand(&self, step: &Step) -> Result<Demand<E::AtSpeed>, Infeasible> {
        if step.is_standstill() {
            return self.shaft.demand(step, None);
        }
        let mut ratio = self.ool_ratio(step, 0.0);
        let mut d = self.demand(step, ratio)?;
        for _ in 0..CVT_ITERATIONS {
            ratio = self.ool_ratio(step, d.shaft_demand_w);
            d = self.demand(step, ratio)?;
        }
        Ok(d)
    }

    /// The point for one control with the ratio following the engine power after the split.
    fn point(
        &self,
        step: &Step,
        internal_w: f64,
        engine_on: bool,
        soc: f64,
    ) -> Result<OperatingPoint, Infeasible> {
        let mut ratio = self.ool_ratio(step, 0.0);
        let mut last = Err(Infeasible::NoGear { k: step.k });
        for _ in 0..CVT_ITERATIONS {
            let d = self.demand(step, ratio)?;
            let p = self.shaft.evaluate(&d, internal_w, engine_on, soc);
            let engine_w = match &p {
                Ok(p) => p.engine_w,
                Err(_) => d.shaft_demand_w.max(0.0),
            };
            last = p;
            ratio = self.ool_ratio(step, engine_w);
        }
        last
    }
}

impl<E: ElectricPath> Layout for CvtLayout<'_, E> {
    fn prepare_cycle(&self, cycle: &Cycle) -> Result<Cycle, CycleError> {
        Ok(cycle.clone())
    }

    fn step_of(&self, step: Step, _gear: Option<u8>) -> Box<dyn StepModel + '_> {
        Box::new(self.make(step))
    }

    fn steps(&self, cycle: &Cycle) -> Box<dyn Steps + '_> {
        collect_steps(cycle, |s, _| self.make(s))
    }

    fn machine_slots(&self) -> &'static [&'static str] {
        self.shaft.machine_slots()
    }

    fn internal_range_w(&self, soc: f64) -> Result<(f64, f64), components::BatteryLimit> {
        self.shaft.bus.internal_range_w(soc)
    }

    fn standstill_charge(&self, engine_w: f64, speed_rad_s: f64, soc: f64) -> Option<(f64, f64)> {
        self.shaft.standstill_charge(engine_w, speed_rad_s, soc)
    }

    fn charge_range(&self) -> ChargeRange {
        self.shaft.charge_range()
    }
}

#[derive(Debug)]
struct CvtStep<'s, 'a, E: ElectricPath> {
    layout: &'s CvtLayout<'a, E>,
    step: Step,
    /// The demand at the controller's ratio.
    natural: Result<Demand<E::AtSpeed>, Infeasible>,
    /// The demands across the ratio range, made when full throttle first asks.
    across: OnceLock<Vec<Result<Demand<E::AtSpeed>, Infeasible>>>,
}

impl<E: ElectricPath> StepModel for CvtStep<'_, '_, E> {
    fn k(&self) -> usize {
        self.step.k
    }

    fn view(&self) -> Result<StepView, Infeasible> {
        self.natural
            .as_ref()
            .map(|d| self.layout.shaft.view(d))
            .map_err(|e| *e)
    }

    fn best(&self, internal_w: f64, q: &Query) -> Result<OperatingPoint, Infeasible> {
        let shaft = &self.layout.shaft;
        let standstill = self.step.is_standstill();
        let mut cheapest = Cheapest::default();
        for on in engine_states(q, shaft.engine_off_allowed(standstill)) {
            // At standstill the controller's demand is the step's only one (clutch open).
            let res = if standstill {
                self.at(internal_w, on, q.soc)
            } else {
                self.layout.point(&self.step, internal_w, on, q.soc)
            };
            cheapest.consider(res, q.max_waste_w);
        }
        cheapest.finish(Infeasible::NoGear { k: self.step.k })
    }

    fn at(&self, internal_w: f64, engine_on: bool, soc: f64) -> Result<OperatingPoint, Infeasible> {
        let d = self.natural.as_ref().map_err(|e| *e)?;
        self.layout.shaft.evaluate(d, internal_w, engine_on, soc)
    }

    fn internal_for_machine(&self, machine_w: f64, on: bool, soc: f64) -> Result<f64, Infeasible> {
        let d = self.natural.as_ref().map_err(|e| *e)?;
        self.layout
            .shaft
            .internal_for_machine(d, machine_w, on, soc)
    }

    /// One pass on the shaft: the battery at `soc`, the machine and the engine at the
    /// shaft's speed looked up once for every machine power.
    fn machine_sweep(
        &self,
        machine_w: &[f64],
        engine_on: bool,
        soc: f64,
        out: &mut Vec<Option<MachineCandidate>>,
    ) {
        match &self.natural {
            Ok(d) => self
                .layout
                .shaft
                .machine_sweep(d, machine_w, engine_on, soc, out),
            Err(_) => {
                out.clear();
                out.resize(machine_w.len(), None);
            }
        }
    }

    /// The controller's ratio and ratios evenly across the whole range.
    fn full_throttle(&self, internal_w: f64, soc: f64) -> Result<OperatingPoint, Infeasible> {
        let layout = self.layout;
        if self.step.is_standstill() {
            return self.at(internal_w, true, soc);
        }
        let across = self.across.get_or_init(|| {
            let (lo, hi) = layout.ratio_range(&self.step);
            let n = FULL_THROTTLE_RATIOS;
            (0..n)
                .map(|i| layout.demand(&self.step, lo + (hi - lo) * i as f64 / (n - 1) as f64))
                .collect()
        });
        let mut cheapest = Cheapest::default();
        // The controller's ratio first: where nothing drives the step, its reason is the
        // one to report.
        cheapest.consider(self.at(internal_w, true, soc), f64::INFINITY);
        for d in across {
            let res = match d {
                Ok(d) => layout.shaft.evaluate(d, internal_w, true, soc),
                Err(e) => Err(*e),
            };
            cheapest.consider(res, f64::INFINITY);
        }
        cheapest.finish(Infeasible::NoGear { k: self.step.k })
    }

    fn downshifts(&self) -> Vec<Box<dyn StepModel + '_>> {
        Vec::new()
    }

    /// Gearless: the ratio follows each control, so there is no gear to hold.
    fn gears(&self) -> Vec<Box<dyn StepModel + '_>> {
        Vec::new()
    }

    fn capped(&self, drive_w: f64) -> Option<Box<dyn StepModel + '_>> {
        let mut d = self.natural.as_ref().ok()?.clone();
        d.shaft_demand_w = drive_w;
        Some(Box::new(CvtStep {
            layout: self.layout,
            step: self.step,
            natural: Ok(d),
            across: OnceLock::new(),
        }))
    }
}
