//! Beyond the thesis: the engine's on/off state and the gear as DP states beside the battery
//! energy, with a cost per engine start and per gear shift and optional limits on how the
//! states may change (minimum on and off times, shifts of one gear per step). Built only
//! through the `Layout` / `StepModel` interface, so any layout whose steps allow the engine
//! off has an engine state, and any whose steps list [`StepModel::gears`] has a gear state.
//!
//! A mode is (engine sub-mode, gear). An engine sub-mode is off or on with the steps since
//! the last change counted up to the minimum time (`on_1 … on_N`: a stop is allowed only
//! from `on_N`); the counters share the off or on costs, so minimum times cost modes but
//! no cost evaluations. Without a state the engine (or gear) is chosen freely per cell, as
//! in the one-state problem.

use crate::build::{best_effort, query, Spec};
use drivetrain::{no_control, GearMode, OperatingPoint, Query, StepError, StepModel};
use serde::Serialize;

/// Default engine-start cost, in seconds of the engine's own idle fuel flow: idle-reduction
/// guidance puts a warm restart at about the fuel of 10 s of idling (the restart's extra
/// fuel, enrichment and the starter's energy together). For the Civic IMA's 0.0772 g/s
/// idle (`cargo xtask engine`) that is 0.77 g.
pub const DEFAULT_START_IDLE_S: f64 = 10.0;

/// Default gear-shift cost in g: shifting burns no fuel of its own (the clutch slip of the
/// launch is in the model), so this is a drivability weight, the middle of the 0–2 g range
/// the study sweeps.
pub const DEFAULT_SHIFT_COST_G: f64 = 0.5;

/// The engine's on/off state as a DP state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EngineState {
    /// Cost of each start (off → on), g of fuel equivalent.
    pub start_cost_g: f64,
    /// Steps (s) the engine runs at least once started (1: no limit).
    pub min_on_steps: usize,
    /// Steps (s) the engine stays off at least once stopped (1: no limit).
    pub min_off_steps: usize,
}

/// The gear as a DP state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GearState {
    /// Cost of each gear change, g of fuel equivalent.
    pub shift_cost_g: f64,
    /// Shifts of at most one gear per step.
    pub adjacent_only: bool,
}

/// Which extra states the DP carries; both `None` is the one-state problem.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ModeSpec {
    /// Engine on/off as a state.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineState>,
    /// Gear as a state.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gear: Option<GearState>,
}

/// Most modes a problem may have (engine sub-modes × gears): min times of 60 s each with
/// 10 gears.
pub const MAX_MODES: usize = 1200;

/// The engine sub-modes: `(on, cost class)` per sub-mode, off ones first.
fn engine_submodes(e: Option<&EngineState>) -> Vec<Option<bool>> {
    match e {
        None => vec![None],
        Some(e) => std::iter::repeat_n(Some(false), e.min_off_steps.max(1))
            .chain(std::iter::repeat_n(Some(true), e.min_on_steps.max(1)))
            .collect(),
    }
}

/// The engine sub-mode transitions `(from, to, cost)` and the settled sub-modes to start in.
fn engine_graph(e: Option<&EngineState>) -> (Vec<(usize, usize, f64)>, Vec<usize>) {
    let Some(e) = e else {
        return (vec![(0, 0, 0.0)], vec![0]);
    };
    let (n_off, n_on) = (e.min_off_steps.max(1), e.min_on_steps.max(1));
    let mut t = Vec::new();
    for i in 0..n_off {
        t.push((i, (i + 1).min(n_off - 1), 0.0));
    }
    for i in 0..n_on {
        t.push((n_off + i, n_off + (i + 1).min(n_on - 1), 0.0));
    }
    t.push((n_off - 1, n_off, e.start_cost_g));
    t.push((n_off + n_on - 1, 0, 0.0));
    (t, vec![n_off - 1, n_off + n_on - 1])
}

/// The modes of a problem: engine sub-modes × held gears (one free "gear" without a gear
/// state), their cost classes `(engine on?, gear index)` and the solver's graph.
#[derive(Debug, Clone)]
pub struct ModeSet {
    /// The engine state of each engine sub-mode (`None`: free).
    pub engine: Vec<Option<bool>>,
    /// The gears held (empty: no gear state).
    pub gears: Vec<u8>,
    /// The solver's mode graph; mode = engine sub-mode · n_g + gear index.
    pub graph: dp::ModeGraph,
    /// Engine classes: `None` (free) or off, on.
    pub engine_classes: Vec<Option<bool>>,
}

impl ModeSet {
    /// The modes of `spec` with `gears` the gears the cycle's steps may be held in.
    pub fn new(spec: &ModeSpec, gears: Vec<u8>) -> ModeSet {
        let engine = engine_submodes(spec.engine.as_ref());
        let engine_classes = match spec.engine {
            None => vec![None],
            Some(_) => vec![Some(false), Some(true)],
        };
        let n_g = gears.len().max(1);
        let e_class = |e: Option<bool>| usize::from(e == Some(true));
        let class = engine
            .iter()
            .flat_map(|e| (0..n_g).map(move |g| e_class(*e) * n_g + g))
            .collect();
        let (e_trans, e_start) = engine_graph(spec.engine.as_ref());
        let mut transitions = Vec::new();
        for &(a, b, ce) in &e_trans {
            for g in 0..n_g {
                for h in 0..n_g {
                    let shift = match spec.gear {
                        Some(gs) if g != h => {
                            if gs.adjacent_only && g.abs_diff(h) > 1 {
                                continue;
                            }
                            gs.shift_cost_g
                        }
                        _ => 0.0,
                    };
                    transitions.push(dp::Transition {
                        from: a * n_g + g,
                        to: b * n_g + h,
                        cost: ce + shift,
                    });
                }
            }
        }
        let start = e_start
            .iter()
            .flat_map(|e| (0..n_g).map(move |g| e * n_g + g))
            .collect();
        ModeSet {
            engine,
            gears,
            graph: dp::ModeGraph {
                class,
                transitions,
                start,
            },
            engine_classes,
        }
    }

    /// Number of cost classes.
    pub fn n_classes(&self) -> usize {
        self.engine_classes.len() * self.gears.len().max(1)
    }

    /// The class's engine state and gear index.
    pub fn class(&self, c: usize) -> (Option<bool>, usize) {
        let n_g = self.gears.len().max(1);
        (self.engine_classes[c / n_g], c % n_g)
    }
}

/// How a step's costs were found, so that its points are found again the same way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Found {
    /// As the model chooses.
    Plain,
    /// With the alternatives a driver takes only when nothing else drives the step.
    Relaxed,
    /// Cut to the most the sources give (best effort).
    BestEffort,
}

/// The step held in gear `gears[g]`, or the step itself where it has no choice of gear (or
/// there is no gear state); `None` when the step cannot be held in that gear.
fn held<'s>(
    step: &'s dyn StepModel,
    held: &'s [Box<dyn StepModel + 's>],
    gears: &[u8],
    g: usize,
) -> Option<&'s dyn StepModel> {
    if gears.is_empty() || held.is_empty() {
        return Some(step);
    }
    held.iter()
        .find(|s| s.view().is_ok_and(|v| v.gear == gears[g]))
        .map(|b| b.as_ref())
}

fn engine_query(spec: &Spec, soc: f64, relaxed: bool, on: Option<bool>) -> Query {
    Query {
        engine_on: on,
        ..query(spec, soc, relaxed)
    }
}

/// The point of one control in one class at one step, found as its cost was.
pub(crate) fn class_point(
    step: &dyn StepModel,
    modes: &ModeSet,
    class: usize,
    internal_w: f64,
    (spec, soc, found): (&Spec, f64, Found),
) -> Option<OperatingPoint> {
    let (on, g) = modes.class(class);
    match found {
        Found::Plain | Found::Relaxed => {
            let hs = if modes.gears.is_empty() {
                Vec::new()
            } else {
                step.gears()
            };
            let s = held(step, &hs, &modes.gears, g)?;
            let q = engine_query(spec, soc, found == Found::Relaxed, on);
            s.best(internal_w, &q).ok()
        }
        Found::BestEffort => {
            let q = engine_query(spec, soc, false, on);
            best_effort(step, |capped| capped.best(internal_w, &q).ok()).map(|p| p.0)
        }
    }
}

/// One step's costs, class after class (`n_classes · n_u`), how they were found and the
/// power left unmet (best effort), or why no control drives the step.
pub(crate) fn mode_row(
    step: &dyn StepModel,
    modes: &ModeSet,
    controls_w: &[f64],
    spec: &Spec,
    soc: f64,
) -> Result<(Vec<f64>, Found, f64), StepError> {
    let n_u = controls_w.len();
    let n_c = modes.n_classes();
    let mut costs = vec![f64::INFINITY; n_c * n_u];
    let hs = if modes.gears.is_empty() {
        Vec::new()
    } else {
        step.gears()
    };
    for found in [Found::Plain, Found::Relaxed] {
        for c in 0..n_c {
            let (on, g) = modes.class(c);
            let Some(s) = held(step, &hs, &modes.gears, g) else {
                continue;
            };
            let q = engine_query(spec, soc, found == Found::Relaxed, on);
            for (j, u) in controls_w.iter().enumerate() {
                costs[c * n_u + j] = s.best(*u, &q).map_or(f64::INFINITY, |p| p.fuel_g_s);
            }
        }
        if costs.iter().any(|c| c.is_finite()) {
            return Ok((costs, found, 0.0));
        }
        if spec.gear != GearMode::Cycle {
            break;
        }
    }
    if spec.best_effort {
        let fill = |capped: &dyn StepModel| {
            let mut row = vec![f64::INFINITY; n_c * n_u];
            for c in 0..n_c {
                let q = engine_query(spec, soc, false, modes.class(c).0);
                for (j, u) in controls_w.iter().enumerate() {
                    row[c * n_u + j] = capped.best(*u, &q).map_or(f64::INFINITY, |p| p.fuel_g_s);
                }
            }
            row.iter().any(|c| c.is_finite()).then_some(row)
        };
        if let Some((row, unmet_w)) = best_effort(step, fill) {
            return Ok((row, Found::BestEffort, unmet_w));
        }
    }
    // The one-state row says why, with the reason at the least battery use.
    let q = query(spec, soc, false);
    let zero = controls_w.iter().position(|u| *u == 0.0).unwrap_or(0);
    let reason = step
        .best(controls_w[zero], &q)
        .err()
        .unwrap_or(drivetrain::Infeasible::NoGear { k: step.k() });
    Err(no_control(step, reason))
}
