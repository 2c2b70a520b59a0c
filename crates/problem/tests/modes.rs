//! The engine and gear as DP states on the Civic IMA: free at zero cost, monotone in the
//! costs, the limits kept, and the penalties adding up.

use approx::assert_relative_eq;
use drivetrain::{GearMode, Powertrain, Toggles, VehicleFile};
use problem::{optimize, optimize_modes, EngineState, GearState, ModeRun, ModeSpec, Spec};

fn car(name: &str) -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve(name).unwrap()).unwrap()
}

fn spec(engine_off: bool, gear: GearMode, grid_j: f64) -> Spec {
    let mut toggles = Toggles::model("V").unwrap();
    toggles.engine_off_unloaded = engine_off;
    Spec {
        toggles,
        grid_j,
        gear,
        ..Spec::default()
    }
}

fn engine(start_cost_g: f64) -> EngineState {
    EngineState {
        start_cost_g,
        min_on_steps: 1,
        min_off_steps: 1,
    }
}

fn gear(shift_cost_g: f64, adjacent_only: bool) -> GearState {
    GearState {
        shift_cost_g,
        adjacent_only,
    }
}

fn run(s: &Spec, m: ModeSpec) -> ModeRun {
    let nedc = cycles::by_name("nedc").unwrap();
    optimize_modes(&car("civic_ima_mt"), &nedc, s, &m, "V", None).unwrap()
}

/// With zero costs and no limits the states change nothing: the optimum is today's, for
/// each state alone and both together.
#[test]
fn zero_costs_give_the_one_state_optimum() {
    let nedc = cycles::by_name("nedc").unwrap();
    let civic = car("civic_ima_mt");
    let cases = [
        (spec(true, GearMode::Cycle, 100.0), Some(engine(0.0)), None),
        (
            spec(true, GearMode::Optimal, 100.0),
            None,
            Some(gear(0.0, false)),
        ),
        (
            spec(true, GearMode::Optimal, 100.0),
            Some(engine(0.0)),
            Some(gear(0.0, false)),
        ),
        (
            spec(false, GearMode::Optimal, 200.0),
            Some(engine(0.0)),
            Some(gear(0.0, false)),
        ),
    ];
    for (s, e, g) in cases {
        let one = optimize(&civic, &nedc, &s).unwrap().result.fuel_g;
        let m = run(&s, ModeSpec { engine: e, gear: g });
        assert!(
            (m.run.result.fuel_g - one).abs() <= 1e-9,
            "{e:?} {g:?}: {} vs {one}",
            m.run.result.fuel_g
        );
        assert_eq!(m.modes.total_cost_g, m.modes.fuel_g);
    }
}

/// Fuel rises and starts fall with the start cost; fuel rises and shifts fall with the
/// shift cost (NEDC, 500 J).
#[test]
fn costs_trade_fuel_for_starts_and_shifts_monotonically() {
    let s = spec(true, GearMode::Optimal, 500.0);
    let mut last = (0.0, usize::MAX);
    for c in [0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0] {
        let m = run(
            &s,
            ModeSpec {
                engine: Some(engine(c)),
                gear: None,
            },
        );
        let now = (m.modes.fuel_g, m.modes.engine_starts);
        assert!(
            now.0 >= last.0 - 1e-9 && now.1 <= last.1,
            "start cost {c}: {now:?} after {last:?}"
        );
        assert_relative_eq!(
            m.modes.total_cost_g,
            m.modes.fuel_g + m.modes.start_penalty_g,
            max_relative = 1e-12
        );
        last = now;
    }
    assert!(
        last.1
            < run(
                &s,
                ModeSpec {
                    engine: Some(engine(0.5)),
                    gear: None
                }
            )
            .modes
            .engine_starts
    );
    let mut last = (0.0, usize::MAX);
    let mut counts = Vec::new();
    for c in [0.0, 0.1, 0.2, 0.5, 1.0, 2.0] {
        let m = run(
            &s,
            ModeSpec {
                engine: None,
                gear: Some(gear(c, false)),
            },
        );
        let now = (m.modes.fuel_g, m.modes.gear_shifts);
        assert!(
            now.0 >= last.0 - 1e-9 && now.1 <= last.1,
            "shift cost {c}: {now:?} after {last:?}"
        );
        assert_relative_eq!(
            m.modes.total_cost_g,
            m.modes.fuel_g + m.modes.shift_penalty_g,
            max_relative = 1e-12
        );
        counts.push(now.1);
        last = now;
    }
    assert!(
        counts[1] > counts[5],
        "shift costs change nothing: {counts:?}"
    );
}

/// Minimum on and off times hold along the optimum, and shifts are of one gear at most.
#[test]
fn limits_are_kept() {
    let s = spec(true, GearMode::Optimal, 500.0);
    let e = EngineState {
        start_cost_g: 0.0,
        min_on_steps: 5,
        min_off_steps: 4,
    };
    let m = run(
        &s,
        ModeSpec {
            engine: Some(e),
            gear: Some(gear(0.0, true)),
        },
    );
    let on = &m.engine_on;
    let mut k = 0;
    while k < on.len() {
        let len = on[k..].iter().take_while(|v| **v == on[k]).count();
        let (inner, need) = (k > 0 && k + len < on.len(), if on[k] { 5 } else { 4 });
        assert!(
            !inner || len >= need,
            "run of {len} at {k} (engine on: {})",
            on[k]
        );
        k += len;
    }
    assert!(m.gear_state.windows(2).all(|w| w[0].abs_diff(w[1]) <= 1));
    assert!(m.gear_state.iter().all(|g| (1..=5).contains(g)));
    let free = run(&s, ModeSpec::default());
    assert!(m.run.result.fuel_g >= free.run.result.fuel_g - 1e-9);
}

/// The engine state works on a gearless layout; a gear state there is an error.
#[test]
fn engine_state_on_the_cvt_and_no_gear_state_there() {
    let nedc = cycles::by_name("nedc").unwrap();
    let cvt = car("civic_ima_cvt");
    let s = spec(false, GearMode::Cycle, 500.0);
    let one = optimize(&cvt, &nedc, &s).unwrap().result.fuel_g;
    let m = optimize_modes(
        &cvt,
        &nedc,
        &s,
        &ModeSpec {
            engine: Some(engine(0.0)),
            gear: None,
        },
        "V",
        None,
    )
    .unwrap();
    assert!((m.run.result.fuel_g - one).abs() <= 1e-9);
    let dear = optimize_modes(
        &cvt,
        &nedc,
        &s,
        &ModeSpec {
            engine: Some(engine(5.0)),
            gear: None,
        },
        "V",
        None,
    )
    .unwrap();
    assert!(dear.modes.engine_starts <= m.modes.engine_starts && dear.run.result.fuel_g >= one);
    let s = spec(false, GearMode::Optimal, 500.0);
    let e = optimize_modes(
        &cvt,
        &nedc,
        &s,
        &ModeSpec {
            engine: None,
            gear: Some(gear(0.1, false)),
        },
        "V",
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("no gears"), "{e}");
}
