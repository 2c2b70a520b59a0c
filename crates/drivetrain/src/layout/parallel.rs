//! `parallel`: engine and machine on one shaft, launch clutch and stepped gearbox (the
//! Honda IMA, thesis ch. 2). The gear is the cycle's (or a schedule's), one lower where the
//! engine cannot deliver in it, or under [`GearMode::Optimal`] the cheapest per control.

use super::{collect_steps, ChargeRange, MachineCandidate, Query, StepModel, StepView, Steps};
use super::{engine_states, with_electric, Architecture, Cheapest, Layout, LayoutFactory};
use crate::electric::ElectricPath;
use crate::model::{GearMode, Toggles};
use crate::point::OperatingPoint;
use crate::powertrain::Parts;
use crate::shaft::{Demand, Shaft};
use crate::Infeasible;
use components::{FieldError, Kind, Ratios};
use cycles::{Cycle, CycleError, GearSchedule, Step};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// Engine and machine on one shaft, clutch and stepped gearbox (the Honda IMA).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parallel {}

#[typetag::serde(name = "parallel")]
impl Architecture for Parallel {
    fn check(&self, parts: &Parts) -> Result<(), FieldError> {
        let Ratios::Discrete(g) = parts.transmission.ratios() else {
            return Err(FieldError::new(
                "transmission.type",
                "the parallel layout needs a stepped gearbox (use architecture \"cvt\" for a CVT)",
                "a continuous transmission",
            ));
        };
        if parts.clutch.is_none() {
            return Err(FieldError::new(
                "drivetrain.clutch",
                "a stepped gearbox needs a launch clutch",
                "none",
            ));
        }
        parts.check_single_machine()?;
        let (first, top) = (g[0], g[g.len() - 1]);
        let launch = parts.road_speed_kmh(parts.engine.min_speed_rad_s(), first);
        if launch > 25.0 {
            return Err(FieldError::new(
                "drivetrain.transmission.gear_ratios[0]",
                format!("first gear holds the engine's minimum speed only above {launch:.1} km/h (must be <= 25)"),
                first,
            ));
        }
        let vmax = parts.road_speed_kmh(parts.engine.max_speed_rad_s(), top);
        if vmax < 50.0 {
            return Err(FieldError::new(
                format!("drivetrain.transmission.gear_ratios[{}]", g.len() - 1),
                format!("top gear reaches only {vmax:.1} km/h at the engine's maximum speed"),
                top,
            ));
        }
        Ok(())
    }

    fn assemble<'a>(&self, parts: &'a Parts, t: &Toggles, gear: GearMode) -> Box<dyn Layout + 'a> {
        with_electric(parts, t, Factory { parts, t: *t, gear })
    }
}

inventory::submit! {
    Kind { tag: "parallel", role: "architecture", summary: "engine + motor on one shaft, clutch, stepped gearbox (Honda IMA); shaft speed from the gear" }
}

struct Factory<'a> {
    parts: &'a Parts,
    t: Toggles,
    gear: GearMode,
}

impl<'a> LayoutFactory<'a> for Factory<'a> {
    fn make<E: ElectricPath + 'a>(self, bus: E) -> Box<dyn Layout + 'a> {
        let ratios = match self.parts.transmission.ratios() {
            Ratios::Discrete(g) => g,
            Ratios::Continuous { .. } | Ratios::Planetary { .. } => Vec::new(),
        };
        Box::new(ParallelLayout {
            shaft: Shaft::new(self.parts, bus, &self.t),
            ratios,
            gear: self.gear,
        })
    }
}

/// The parallel layout of one vehicle under one model.
#[derive(Debug)]
struct ParallelLayout<'a, E> {
    shaft: Shaft<'a, E>,
    ratios: Vec<f64>,
    gear: GearMode,
}

impl<'a, E: ElectricPath> ParallelLayout<'a, E> {
    /// The step model of `step` with `gear` prescribed.
    fn make(&self, step: Step, gear: Option<u8>) -> ParallelStep<'_, 'a, E> {
        let k = step.k;
        let prescribed = gear.and_then(|g| self.gear(g));
        let natural = if prescribed.is_none() && !step.is_standstill() && step.gear.is_none() {
            Err(Infeasible::NoGear { k })
        } else {
            self.shaft.demand(&step, prescribed)
        };
        ParallelStep {
            layout: self,
            step,
            prescribed,
            natural,
            candidates: OnceLock::new(),
            every_gear: OnceLock::new(),
        }
    }

    fn n_gears(&self) -> u8 {
        u8::try_from(self.ratios.len()).unwrap_or(u8::MAX)
    }

    /// Gear `g` (1-based) with its ratio.
    fn gear(&self, g: u8) -> Option<(u8, f64)> {
        let i = usize::from(g).checked_sub(1)?;
        self.ratios.get(i).map(|r| (g, *r))
    }

    /// The gears a step may be driven in, in the order they are tried.
    fn candidates(&self, prescribed: Option<(u8, f64)>, step: &Step) -> Vec<Option<(u8, f64)>> {
        match (self.gear, prescribed) {
            (GearMode::Optimal, Some(_)) if !step.is_standstill() => {
                (1..=self.n_gears()).map(|g| self.gear(g)).collect()
            }
            (_, Some((g, _))) => (1..=g).rev().map(|h| self.gear(h)).collect(),
            (_, None) => vec![prescribed],
        }
    }
}

impl<E: ElectricPath> Layout for ParallelLayout<'_, E> {
    /// The cycle's own gears where it prescribes them for a gearbox with as many gears as
    /// this one; otherwise the default schedule, its gears capped at this gearbox's top gear
    /// (a single fixed ratio drives every step in it).
    fn prepare_cycle(&self, cycle: &Cycle) -> Result<Cycle, CycleError> {
        let n = self.n_gears();
        let own = cycle
            .gear
            .as_ref()
            .is_some_and(|g| g.iter().copied().max() == Some(n));
        let mut c = if own {
            cycle.clone()
        } else {
            cycle.with_gears(&GearSchedule::default())
        };
        if let Some(gears) = c.gear.as_mut() {
            for g in gears.iter_mut() {
                *g = (*g).min(n);
            }
        }
        c.validate_gears(n)?;
        Ok(c)
    }

    fn step_of(&self, step: Step, gear: Option<u8>) -> Box<dyn StepModel + '_> {
        Box::new(self.make(step, gear))
    }

    fn steps(&self, cycle: &Cycle) -> Box<dyn Steps + '_> {
        collect_steps(cycle, |s, g| self.make(s, g))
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

    fn freedoms(&self) -> super::Freedoms {
        super::Freedoms {
            gears: true,
            engine_speed: false,
        }
    }

    fn charge_range(&self) -> ChargeRange {
        self.shaft.charge_range()
    }
}

/// The demands of one step in the gears it may be driven in, in the order they are tried.
type Candidates<A> = Vec<Result<Demand<A>, Infeasible>>;

/// One step of the parallel layout: the demand in the prescribed gear, and (computed when
/// the optimiser first asks) in every gear the model may use.
#[derive(Debug)]
struct ParallelStep<'s, 'a, E: ElectricPath> {
    layout: &'s ParallelLayout<'a, E>,
    step: Step,
    prescribed: Option<(u8, f64)>,
    natural: Result<Demand<E::AtSpeed>, Infeasible>,
    candidates: OnceLock<Candidates<E::AtSpeed>>,
    /// The demands in every gear, made when full throttle first asks.
    every_gear: OnceLock<Candidates<E::AtSpeed>>,
}

impl<E: ElectricPath> ParallelStep<'_, '_, E> {
    /// The step held in one gear's demand.
    fn only(&self, d: Demand<E::AtSpeed>) -> Box<dyn StepModel + '_> {
        Box::new(ParallelStep {
            layout: self.layout,
            step: self.step,
            prescribed: (d.gear > 0).then_some((d.gear, d.ratio)),
            natural: Ok(d.clone()),
            candidates: OnceLock::from(vec![Ok(d)]),
            every_gear: OnceLock::new(),
        })
    }

    fn candidates(&self) -> &Candidates<E::AtSpeed> {
        self.candidates.get_or_init(|| {
            let shaft = &self.layout.shaft;
            self.layout
                .candidates(self.prescribed, &self.step)
                .into_iter()
                .map(|e| shaft.demand(&self.step, e))
                .collect()
        })
    }
}

impl<E: ElectricPath> StepModel for ParallelStep<'_, '_, E> {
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
        let off_allowed = shaft.engine_off_allowed(self.step.is_standstill());
        let mut cheapest = Cheapest::default();
        let candidates = self.candidates();
        let n = candidates.len();
        for (gi, d) in candidates.iter().enumerate() {
            let (mut gear_ok, mut wot) = (false, false);
            for on in engine_states(q, off_allowed) {
                let res = match d {
                    Ok(d) => shaft.evaluate(d, internal_w, on, q.soc),
                    Err(e) => Err(*e),
                };
                wot |= res.as_ref().is_err_and(Infeasible::is_above_wot);
                gear_ok |= cheapest.consider(res, q.max_waste_w);
            }
            // With the prescribed gear, lower gears are only a fallback when the engine
            // cannot deliver in it; with optimal gears every gear competes.
            if self.layout.gear == GearMode::Cycle && (gear_ok || !(wot || q.relaxed)) && gi + 1 < n
            {
                break;
            }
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

    /// Every gear the engine's speed allows, whatever the gear mode (at a standstill the
    /// clutch is open and the step's own demand is the only one).
    fn full_throttle(&self, internal_w: f64, soc: f64) -> Result<OperatingPoint, Infeasible> {
        let shaft = &self.layout.shaft;
        if self.step.is_standstill() {
            return self.at(internal_w, true, soc);
        }
        let every = self.every_gear.get_or_init(|| {
            (1..=self.layout.n_gears())
                .filter_map(|g| self.layout.gear(g))
                .map(|e| shaft.demand(&self.step, Some(e)))
                .collect()
        });
        let mut cheapest = Cheapest::default();
        let mut step_level = Infeasible::NoGear { k: self.step.k };
        for d in every {
            match d {
                // A gear the engine cannot turn in says least about the step's limit.
                Err(r) => step_level = *r,
                Ok(d) => {
                    cheapest.consider(shaft.evaluate(d, internal_w, true, soc), f64::INFINITY);
                }
            }
        }
        cheapest.finish(step_level)
    }

    fn downshifts(&self) -> Vec<Box<dyn StepModel + '_>> {
        let Ok(d) = &self.natural else {
            return Vec::new();
        };
        (1..d.gear)
            .rev()
            .filter_map(|g| {
                let e = self.layout.gear(g)?;
                let dl = self.layout.shaft.demand(&self.step, Some(e)).ok()?;
                Some(self.only(dl))
            })
            .collect()
    }

    fn capped(&self, drive_w: f64) -> Option<Box<dyn StepModel + '_>> {
        let mut d = self.natural.as_ref().ok()?.clone();
        d.shaft_demand_w = drive_w;
        Some(self.only(d))
    }

    fn gears(&self) -> Vec<Box<dyn StepModel + '_>> {
        let mut held: Vec<_> = self
            .candidates()
            .iter()
            .filter_map(|d| d.as_ref().ok().filter(|d| d.gear > 0))
            .map(|d| (d.gear, self.only(d.clone())))
            .collect();
        held.sort_by_key(|h| h.0);
        held.into_iter().map(|h| h.1).collect()
    }
}
