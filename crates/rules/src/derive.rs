//! Deriving a rule table from the DP optimum (thesis §6.1–6.2, done there by eye with
//! histograms): classify the DP's steps, segment the axis by majority, fit the laws by least
//! squares ([`crate::segment`]), then refine by compass search on fuel ([`crate::refine`]).

use crate::compare::{dp_energy_price, dp_fuel_at_end_soc};
use crate::controller::Controller;
use crate::error::RulesError;
use crate::power_split::PowerSplit;
use crate::refine::{compass, params, steps, with_params, Compass};
use crate::regions::{Axis, Region, RegionMode};
use crate::segment::{
    fit_laws, histogram, region_agreement, region_mode, segment, segment_ordered, Bin, Sample,
    THESIS_STRUCTURE,
};
use crate::simulate::{Prepared, RuleRun, SimOptions};
use crate::torque_split::TorqueSplit;
use cycles::Cycle;
use drivetrain::{GearMode, Powertrain, Toggles};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Which controller to derive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RuleKind {
    /// Regions on drive power ([`PowerSplit`]).
    PowerSplit,
    /// Regions on gearbox-input torque ([`TorqueSplit`]).
    TorqueSplit,
}

impl RuleKind {
    /// The axis the regions lie on.
    pub fn axis(self) -> Axis {
        match self {
            RuleKind::PowerSplit => Axis::Power,
            RuleKind::TorqueSplit => Axis::Torque,
        }
    }

    /// The controller with these regions, derived on layout kind `derived_on` (see
    /// [`Powertrain::layout_kind`](drivetrain::Powertrain::layout_kind)).
    pub fn controller(self, regions: Vec<Region>, derived_on: &str) -> Box<dyn Controller> {
        let derived_on = Some(derived_on.to_string());
        match self {
            RuleKind::PowerSplit => Box::new(PowerSplit {
                regions,
                derived_on,
            }),
            RuleKind::TorqueSplit => Box::new(TorqueSplit {
                regions,
                derived_on,
            }),
        }
    }

    /// The JSON tag.
    pub fn tag(self) -> &'static str {
        match self {
            RuleKind::PowerSplit => "power_split",
            RuleKind::TorqueSplit => "torque_split",
        }
    }
}

impl std::str::FromStr for RuleKind {
    type Err = String;
    /// `power-split` / `power_split` / `torque-split` / `torque_split`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().replace('-', "_").as_str() {
            "power_split" => Ok(RuleKind::PowerSplit),
            "torque_split" => Ok(RuleKind::TorqueSplit),
            _ => Err(format!(
                "unknown controller kind `{s}` (known: power-split, torque-split)"
            )),
        }
    }
}

/// How to derive.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeriveOptions {
    /// Histogram bin width on the axis; `None`: 500 W (power) or 2.5 N·m (torque).
    pub bin_width: Option<f64>,
    /// The modes of the regions in order of increasing axis value (the thesis's M, CH, E,
    /// MA by default); `None`: free, each region takes the mode that agrees best.
    pub structure: Option<Vec<RegionMode>>,
    /// Most regions of the driving range (free structure only).
    pub max_regions: usize,
    /// Steps of agreement a region must be worth to be kept (against noise).
    pub region_penalty_steps: f64,
    /// Refine by compass search on the training cycle's fuel (see [`DeriveOptions::price`]).
    pub refine: bool,
    /// Simulations the refinement may run.
    pub max_evaluations: usize,
    /// |ΔSOC| the refinement accepts freely; beyond it the objective adds ten times the
    /// correction of the excess, so the search cannot buy fuel with a battery left empty
    /// or full.
    pub soc_tolerance: f64,
    /// The price of the end-of-cycle energy difference in the refinement's objective.
    pub price: Price,
}

/// How the refinement prices a run's change of stored energy ΔE: objective = fuel − price·ΔE.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Price {
    /// The fig. 6.4 price, as the reported SOC-corrected fuel ([`crate::charging_optimum`]).
    ChargingOptimum,
    /// The DP's own marginal price on the training cycle ([`crate::dp_energy_price`]): the
    /// objective is then, to first order, the fuel above the DP optimum that ends at the same
    /// SOC, so no charging price can flatter a surplus (two more DP solves).
    Dp,
    /// A given price in g/J.
    Fixed(f64),
}

impl Default for DeriveOptions {
    fn default() -> Self {
        Self {
            bin_width: None,
            structure: Some(THESIS_STRUCTURE.to_vec()),
            max_regions: 5,
            region_penalty_steps: 5.0,
            refine: true,
            max_evaluations: 3000,
            soc_tolerance: 0.02,
            price: Price::Dp,
        }
    }
}

/// How well a rule table does on the training cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fit {
    /// Raw fuel (g).
    pub fuel_g: f64,
    /// SOC-corrected fuel (g).
    pub fuel_corrected_g: f64,
    /// Raw l/100 km.
    pub fuel_l_per_100km: f64,
    /// SOC-corrected l/100 km.
    pub fuel_corrected_l_per_100km: f64,
    /// End SOC minus start SOC.
    pub delta_soc: f64,
    /// Share of all steps whose simulated mode equals the DP's.
    pub mode_agreement: f64,
    /// Share of the DP's driving steps whose mode the rules' regions give at the DP's own
    /// operating points (classification accuracy).
    pub region_agreement: f64,
    /// SOC-corrected fuel over the DP's, minus one.
    pub gap_to_dp: f64,
    /// The DP optimum that ends at this run's end SOC ([`crate::dp_fuel_at_end_soc`], g).
    pub dp_same_soc_fuel_g: f64,
    /// Raw fuel over that DP optimum, minus one: the gap with no price of energy involved.
    pub gap_same_soc: f64,
}

/// A derived controller and how it was found.
#[derive(Debug, Clone, Serialize)]
pub struct Derived {
    /// Which kind.
    pub kind: RuleKind,
    /// The final rules (write this as rules.json).
    pub controller: Box<dyn Controller>,
    /// The rules before refinement (majority segmentation + least squares).
    pub initial: Box<dyn Controller>,
    /// Fit of the initial rules.
    pub initial_fit: Fit,
    /// Fit of the final rules.
    pub fit: Fit,
    /// The DP's fuel on the training cycle (g) and per distance.
    pub dp_fuel_g: f64,
    /// DP l/100 km.
    pub dp_fuel_l_per_100km: f64,
    /// Simulations the refinement ran.
    pub evaluations: usize,
    /// The histogram behind the segmentation.
    pub histogram: Vec<Bin>,
    /// The forward run of the final rules on the training cycle.
    pub run: RuleRun,
    /// Text report: rules, agreement, fuel.
    pub report: String,
}

/// Derives `kind` from the DP optimum `dp` of `cycle` (the training cycle).
///
/// 1. Every step of the optimum is classified by its mode (E / M / MA / CH / BER / IS, as the
///    optimiser names them); braking and standstill are fixed rules (BER, IS), the driving
///    steps (P_v ≥ 0) are placed on the axis with the context the controller will see (the
///    prescribed gear).
/// 2. A histogram of the driving steps per mode (bins of `bin_width`) is cut into at most
///    `max_regions` contiguous regions, each given one mode, maximising the number of steps
///    whose DP mode is their region's mode minus `region_penalty_steps` per region (an exact
///    dynamic programme over the bin edges) — the thesis's "majority per histogram bin",
///    made deterministic and robust to noise.
/// 3. In each charge and assist region the motor quantity is fitted by least squares to the
///    DP's steps of that mode in it.
/// 4. Compass search on bounds and laws minimises the fuel of forward runs on the training
///    cycle, the end-of-cycle energy difference priced by [`DeriveOptions::price`] (the DP's
///    own marginal price by default) and |ΔSOC| beyond [`DeriveOptions::soc_tolerance`]
///    penalised.
///
/// The report gives the rules, the share of steps whose mode matches the DP's, and the fuel
/// raw, SOC-corrected (fig. 6.4) and against the DP optimum ending at the same SOC.
///
/// ```no_run
/// use drivetrain::{Powertrain, Toggles, VehicleFile};
/// let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap();
/// let nedc = cycles::by_name("nedc").unwrap();
/// let t = Toggles::model("V").unwrap();
/// let spec = problem::Spec { toggles: t, ..problem::Spec::default() };
/// let dp = problem::optimize_named(&car, &nedc, &spec, "V").unwrap();
/// let d = rules::derive(&car, &nedc, &dp, rules::RuleKind::TorqueSplit, &t, &Default::default()).unwrap();
/// println!("{}", d.report);
/// std::fs::write("rules.json", serde_json::to_string_pretty(&d.controller).unwrap()).unwrap();
/// ```
pub fn derive(
    car: &Powertrain,
    cycle: &Cycle,
    dp: &problem::Run,
    kind: RuleKind,
    t: &Toggles,
    opts: &DeriveOptions,
) -> Result<Derived, RulesError> {
    let layout = car.layout(t, GearMode::Cycle);
    let prep = Prepared::new(car, layout.as_ref(), cycle, &SimOptions::default())?;
    if dp.points.len() != prep.cycle().n_steps()
        || dp.problem.cycle.speed_m_s != prep.cycle().speed_m_s
    {
        return Err(RulesError::Derive(format!(
            "the DP run is of {} ({} steps), not of {} ({} steps)",
            dp.problem.cycle.name,
            dp.points.len(),
            prep.cycle().name,
            prep.cycle().n_steps()
        )));
    }
    let axis = kind.axis();
    let contexts = prep.contexts(&dp.soc);
    let samples: Vec<Sample> = contexts
        .iter()
        .zip(&dp.points)
        .filter(|(c, _)| !c.standstill && !c.braking && c.drive_w >= 0.0)
        .filter_map(|(c, p)| {
            let mode = region_mode(p.mode)?;
            let y = match axis {
                Axis::Power => p.machines_mech_w(),
                Axis::Torque => p.machines_mech_w() / c.shaft_speed_rad_s.max(1e-9),
            };
            Some(Sample {
                x: axis.value(c),
                mode,
                y,
            })
        })
        .collect();
    if samples.len() < 10 {
        return Err(RulesError::Derive(format!(
            "only {} driving steps in E/M/MA/CH on the optimum",
            samples.len()
        )));
    }
    let width = opts.bin_width.unwrap_or(match axis {
        Axis::Power => 500.0,
        Axis::Torque => 2.5,
    });
    if !(width.is_finite() && width > 0.0) {
        return Err(RulesError::Setting {
            field: "bin_width",
            rule: "must be finite and > 0",
            value: width,
        });
    }
    let (histogram, counts) = histogram(&samples, width);
    let segs = match &opts.structure {
        Some(order) if !order.is_empty() => segment_ordered(&counts, order),
        _ => segment(&counts, opts.max_regions.max(1), opts.region_penalty_steps),
    };
    let initial_regions = fit_laws(&segs, width, &samples);
    let on = prep.car().layout_kind();
    let dp_fuel = dp.result.fuel_g;
    let fit_of = |regs: &[Region], run: &RuleRun| -> Result<Fit, RulesError> {
        let same = dp_fuel_at_end_soc(dp, run.soc_end)?;
        Ok(Fit {
            dp_same_soc_fuel_g: same,
            gap_same_soc: run.fuel_g / same - 1.0,
            fuel_g: run.fuel_g,
            fuel_corrected_g: run.fuel_corrected_g,
            fuel_l_per_100km: run.fuel_l_per_100km,
            fuel_corrected_l_per_100km: run.fuel_corrected_l_per_100km,
            delta_soc: run.delta_soc,
            mode_agreement: mode_agreement(run, dp),
            region_agreement: region_agreement(regs, &samples),
            gap_to_dp: run.fuel_corrected_g / dp_fuel - 1.0,
        })
    };
    let initial_run = prep.run(kind.controller(initial_regions.clone(), on).as_mut())?;
    let initial_fit = fit_of(&initial_regions, &initial_run)?;
    let price = match opts.price {
        Price::ChargingOptimum => prep.charge_point().fuel_g_per_j,
        Price::Dp => dp_energy_price(dp, 0.01)?,
        Price::Fixed(p) if p.is_finite() && p >= 0.0 => p,
        Price::Fixed(p) => {
            return Err(RulesError::Setting {
                field: "price",
                rule: "must be finite and >= 0 g/J",
                value: p,
            })
        }
    };
    let (final_regions, evaluations) = if opts.refine {
        refine(&prep, kind, &initial_regions, width, opts, price)?
    } else {
        (initial_regions.clone(), 0)
    };
    let run = prep.run(kind.controller(final_regions.clone(), on).as_mut())?;
    let fit = fit_of(&final_regions, &run)?;
    let controller = kind.controller(final_regions, on);
    let initial = kind.controller(initial_regions, on);
    let report = report(
        kind,
        cycle,
        dp,
        &*initial,
        &initial_fit,
        &*controller,
        &fit,
        &run,
        evaluations,
    );
    Ok(Derived {
        kind,
        controller,
        initial,
        initial_fit,
        fit,
        dp_fuel_g: dp_fuel,
        dp_fuel_l_per_100km: dp.result.fuel_l_per_100km,
        evaluations,
        histogram,
        run,
        report,
    })
}

/// Share of steps whose simulated mode is the DP's.
fn mode_agreement(run: &RuleRun, dp: &problem::Run) -> f64 {
    let same = run
        .points
        .iter()
        .zip(&dp.points)
        .filter(|(a, b)| a.mode == b.mode)
        .count();
    same as f64 / run.points.len().max(1) as f64
}

/// Compass search from the initial table.
fn refine(
    prep: &Prepared<'_>,
    kind: RuleKind,
    initial: &[Region],
    width: f64,
    opts: &DeriveOptions,
    price: f64,
) -> Result<(Vec<Region>, usize), RulesError> {
    let intercept_step = match kind.axis() {
        Axis::Power => 500.0,
        Axis::Torque => 5.0,
    };
    let x0 = params(initial);
    let s0 = steps(initial, 4.0 * width, intercept_step);
    let tol = opts.soc_tolerance.max(0.0);
    let e_cap = prep.car().battery().map_or(1.0, |b| b.energy_capacity_j);
    let objective = |p: &[f64]| -> Result<f64, RulesError> {
        let Some(regs) = with_params(initial, p) else {
            return Ok(f64::INFINITY);
        };
        let run = prep.run(kind.controller(regs, prep.car().layout_kind()).as_mut())?;
        let excess_j = (run.delta_soc.abs() - tol).max(0.0) * e_cap;
        Ok(run.fuel_g - price * run.delta_energy_j + 10.0 * price * excess_j)
    };
    let (best, _, evals) = compass(
        x0,
        &s0,
        Compass {
            max_evaluations: opts.max_evaluations.max(1),
            halvings: 6,
        },
        objective,
    )?;
    let regs = with_params(initial, &best).unwrap_or_else(|| initial.to_vec());
    Ok((regs, evals))
}

#[allow(clippy::too_many_arguments)]
fn report(
    kind: RuleKind,
    cycle: &Cycle,
    dp: &problem::Run,
    initial: &dyn Controller,
    initial_fit: &Fit,
    controller: &dyn Controller,
    fit: &Fit,
    run: &RuleRun,
    evaluations: usize,
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} derived from the DP optimum on {} ({} steps)",
        kind.tag(),
        cycle.name,
        dp.points.len()
    );
    let line = |out: &mut String, name: &str, f: &Fit| {
        let _ = writeln!(
            out,
            "  {name:<9} fuel {:.1} g ({:.3} l/100 km), SOC-corrected {:.1} g ({:.3} l/100 km, {:+.2} % vs DP), dSOC {:+.4} ({:+.2} % vs the DP ending there), modes as DP {:.1} % of steps, regions as DP {:.1} % of driving steps",
            f.fuel_g,
            f.fuel_l_per_100km,
            f.fuel_corrected_g,
            f.fuel_corrected_l_per_100km,
            100.0 * f.gap_to_dp,
            f.delta_soc,
            100.0 * f.gap_same_soc,
            100.0 * f.mode_agreement,
            100.0 * f.region_agreement
        );
    };
    let _ = writeln!(
        out,
        "  DP        fuel {:.1} g ({:.3} l/100 km)",
        dp.result.fuel_g, dp.result.fuel_l_per_100km
    );
    line(&mut out, "initial", initial_fit);
    line(&mut out, "refined", fit);
    let _ = writeln!(out, "  refinement: {evaluations} forward simulations");
    let _ = writeln!(out, "initial rules:\n{}", initial.describe());
    let _ = writeln!(out, "final rules:\n{}", controller.describe());
    let modes = |m: &BTreeMap<String, usize>| {
        m.iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(out, "modes (s): rules {}", modes(&run.mode_seconds));
    let _ = writeln!(
        out,
        "           DP    {}",
        modes(&dp.result.detail.mode_seconds)
    );
    let _ = writeln!(
        out,
        "fallback steps: {} ({})",
        run.fallback_steps,
        modes(&run.fallbacks)
    );
    out
}
