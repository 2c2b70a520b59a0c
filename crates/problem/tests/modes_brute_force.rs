//! The engine and gear states (the study's `states/*` rows) against an enumeration: on a
//! short trace, every sequence of battery power, engine state (or held gear) is costed from
//! the step models alone, start and shift costs added by hand, and the cheapest sequence
//! that ends at the starting SOC is the DP's optimum, its fuel and penalties split the same.

use drivetrain::{GearMode, Powertrain, Query, Toggles, VehicleFile};
use problem::{optimize_modes, EngineState, GearState, ModeSpec, Spec};

/// A coarse grid keeps the controls few (internal powers −12, −6, 0, +6 kW) and the
/// enumeration small.
const GRID_J: f64 = 6000.0;

fn civic() -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap()
}

fn trace(speeds_m_s: &[f64]) -> cycles::Cycle {
    let mut csv = String::from("time,speed_m_s\n");
    for (t, v) in speeds_m_s.iter().enumerate() {
        csv.push_str(&format!("{t},{v}\n"));
    }
    cycles::load_str(&csv, "short.csv", &Default::default()).unwrap()
}

/// The depth-first enumeration: every step's class and control, the cheapest complete
/// sequence whose controls sum to zero kept.
struct Search<'a> {
    /// `cost[k][class][u]`, infinite where infeasible.
    cost: &'a [Vec<Vec<f64>>],
    /// Each control in grid steps (the battery energy it moves per step).
    units: &'a [i64],
    /// The cost of class `a` at one step and `b` at the next.
    switch: &'a dyn Fn(usize, usize) -> f64,
    best: f64,
    best_path: Vec<usize>,
}

impl Search<'_> {
    fn go(&mut self, k: usize, offset: i64, total: f64, path: &mut Vec<usize>) {
        if k == self.cost.len() {
            if offset == 0 && total < self.best {
                self.best = total;
                self.best_path = path.clone();
            }
            return;
        }
        let most = self.units.iter().map(|u| u.abs()).max().unwrap_or(0);
        if offset.abs() > most * (self.cost.len() - k) as i64 {
            return; // the end cannot be reached from here
        }
        for c in 0..self.cost[k].len() {
            let sw = path.last().map_or(0.0, |&p| (self.switch)(p, c));
            for j in 0..self.units.len() {
                let fuel = self.cost[k][c][j];
                if fuel.is_finite() {
                    path.push(c);
                    self.go(k + 1, offset + self.units[j], total + fuel + sw, path);
                    path.pop();
                }
            }
        }
    }
}

/// Cheapest total over every sequence of (class, control) whose controls sum to zero:
/// (total, the classes of that sequence).
fn enumerate(
    cost: &[Vec<Vec<f64>>],
    units: &[i64],
    switch: &dyn Fn(usize, usize) -> f64,
) -> (f64, Vec<usize>) {
    let mut s = Search {
        cost,
        units,
        switch,
        best: f64::INFINITY,
        best_path: Vec::new(),
    };
    s.go(0, 0, 0.0, &mut Vec::new());
    (s.best, s.best_path)
}

/// `fuel(k, class, u, relaxed)` for every step, class and control: plain first, relaxed only
/// where nothing drives the step plainly (as the DP's rows are found).
fn costs(
    n_steps: usize,
    classes: usize,
    controls: &[f64],
    fuel: &dyn Fn(usize, usize, f64, bool) -> Option<f64>,
) -> Vec<Vec<Vec<f64>>> {
    (0..n_steps)
        .map(|k| {
            let table = |relaxed: bool| -> Vec<Vec<f64>> {
                (0..classes)
                    .map(|c| {
                        controls
                            .iter()
                            .map(|&u| fuel(k, c, u, relaxed).unwrap_or(f64::INFINITY))
                            .collect()
                    })
                    .collect()
            };
            let plain = table(false);
            if plain.iter().flatten().any(|c| c.is_finite()) {
                plain
            } else {
                table(true)
            }
        })
        .collect()
}

fn spec(engine_off: bool, gear: GearMode) -> Spec {
    Spec {
        toggles: Toggles {
            engine_off_unloaded: engine_off,
            ..Toggles::model("V").unwrap()
        },
        grid_j: GRID_J,
        gear,
        best_effort: false,
    }
}

fn query(s: &Spec, soc: f64, relaxed: bool, engine_on: Option<bool>) -> Query {
    Query {
        relaxed,
        engine_on,
        max_waste_w: s.grid_j * (1.0 + 1e-9),
        ..Query::at_soc(soc)
    }
}

/// Stop, pull away, cruise, brake, stop, pull away again: the engine may stop twice.
const STOP_AND_GO: [f64; 10] = [0.0, 0.0, 1.5, 3.0, 3.0, 1.5, 0.0, 0.0, 1.5, 3.0];

#[test]
fn engine_state_optimum_is_the_cheapest_enumerated_sequence() {
    let car = civic();
    let c = trace(&STOP_AND_GO);
    let s = spec(true, GearMode::Cycle);
    let soc = car.battery().unwrap().soc_initial;
    let layout = car.layout(&s.toggles, s.gear);
    for start_cost_g in [0.0, 0.02, 0.05, 0.1, 2.0, 20.0] {
        let m = ModeSpec {
            engine: Some(EngineState {
                start_cost_g,
                min_on_steps: 1,
                min_off_steps: 1,
            }),
            gear: None,
        };
        let run = optimize_modes(&car, &c, &s, &m, "V", None).unwrap();
        let p = &run.run.problem;
        let units: Vec<i64> = p
            .controls_w
            .iter()
            .map(|u| (u / GRID_J).round() as i64)
            .collect();
        let prepared = &p.cycle;
        let fuel = |k: usize, class: usize, u: f64, relaxed: bool| {
            let q = query(&s, soc, relaxed, Some(class == 1));
            layout
                .step(prepared, k)
                .best(u, &q)
                .ok()
                .map(|pt| pt.fuel_g_s)
        };
        let table = costs(prepared.n_steps(), 2, &p.controls_w, &fuel);
        let switch = |a: usize, b: usize| if a == 0 && b == 1 { start_cost_g } else { 0.0 };
        let (best, classes) = enumerate(&table, &units, &switch);
        let starts = classes
            .windows(2)
            .filter(|w| w[0] == 0 && w[1] == 1)
            .count();
        eprintln!(
            "start cost {start_cost_g} g: DP {:.6} g ({} starts), enumeration {best:.6} g ({starts} starts)",
            run.modes.total_cost_g, run.modes.engine_starts
        );
        approx::assert_relative_eq!(run.modes.total_cost_g, best, max_relative = 1e-12);
        approx::assert_relative_eq!(
            run.modes.total_cost_g,
            run.modes.fuel_g + run.modes.engine_starts as f64 * start_cost_g,
            max_relative = 1e-12
        );
        assert_eq!(run.modes.fuel_g, run.run.result.fuel_g);
    }
}

#[test]
fn gear_state_optimum_is_the_cheapest_enumerated_sequence() {
    let car = civic();
    let c = trace(&[4.0, 6.0, 8.0, 10.0, 10.0, 9.0]);
    let s = spec(false, GearMode::Optimal);
    let soc = car.battery().unwrap().soc_initial;
    let layout = car.layout(&s.toggles, s.gear);
    for shift_cost_g in [0.0, 0.1, 0.5, 2.0] {
        let m = ModeSpec {
            engine: None,
            gear: Some(GearState {
                shift_cost_g,
                adjacent_only: false,
            }),
        };
        let run = optimize_modes(&car, &c, &s, &m, "V", None).unwrap();
        let p = &run.run.problem;
        let units: Vec<i64> = p
            .controls_w
            .iter()
            .map(|u| (u / GRID_J).round() as i64)
            .collect();
        let prepared = &p.cycle;
        let gears: Vec<u8> = (1..=5).collect();
        let fuel = |k: usize, g: usize, u: f64, relaxed: bool| {
            let step = layout.step(prepared, k);
            let held = step.gears();
            let q = query(&s, soc, relaxed, None);
            if held.is_empty() {
                return step.best(u, &q).ok().map(|pt| pt.fuel_g_s);
            }
            let h = held
                .iter()
                .find(|h| h.view().is_ok_and(|v| v.gear == gears[g]))?;
            h.best(u, &q).ok().map(|pt| pt.fuel_g_s)
        };
        let table = costs(prepared.n_steps(), gears.len(), &p.controls_w, &fuel);
        let switch = |a: usize, b: usize| if a == b { 0.0 } else { shift_cost_g };
        let (best, classes) = enumerate(&table, &units, &switch);
        let shifts = classes.windows(2).filter(|w| w[0] != w[1]).count();
        eprintln!(
            "shift cost {shift_cost_g} g: DP {:.6} g ({} shifts), enumeration {best:.6} g ({shifts} shifts)",
            run.modes.total_cost_g, run.modes.gear_shifts
        );
        approx::assert_relative_eq!(run.modes.total_cost_g, best, max_relative = 1e-12);
        approx::assert_relative_eq!(
            run.modes.total_cost_g,
            run.modes.fuel_g + run.modes.gear_shifts as f64 * shift_cost_g,
            max_relative = 1e-12
        );
    }
}
