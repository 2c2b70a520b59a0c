//! Every kind of DP run is sized before it allocates: the estimate of each kind (the
//! one-state problem, engine and gear states with their counters, the SOC-dependent
//! battery) bounds the peak memory of a real run from above, and by no more than a stated
//! factor; a run past the limit is refused before anything is allocated.

use drivetrain::{GearMode, Powertrain, Toggles, VehicleFile};
use problem::{EngineState, GearState, GridSize, ModeSpec, Spec};
use test_support::peak;

/// How far above the measured peak an estimate may lie. The estimates take every mode's
/// layers and checkpoints at the grid's full width; the one-state and gear-state runs come
/// within 1.6 times of that, but an engine mode with its counters is live on a fraction
/// of the grid (measured: 5.2 times on ECE at 200 J and 6.5 times on NEDC at 100 J with
/// minimum times of 10 s), which no bound that knows only the grid can see.
const FACTOR: f64 = 8.0;

fn car() -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap()
}

fn spec(grid_j: f64, gear: GearMode) -> Spec {
    Spec {
        toggles: Toggles::model("V").unwrap(),
        grid_j,
        gear,
        ..Spec::default()
    }
}

fn engine(min_s: usize) -> ModeSpec {
    ModeSpec {
        engine: Some(EngineState {
            start_cost_g: 0.77,
            min_on_steps: min_s,
            min_off_steps: min_s,
        }),
        gear: None,
    }
}

fn gears() -> ModeSpec {
    ModeSpec {
        engine: None,
        gear: Some(GearState {
            shift_cost_g: 0.5,
            adjacent_only: false,
        }),
    }
}

/// The cases: (name, cycle, what runs); each returns its estimate, then runs.
const CASES: [&str; 6] = [
    "one_state_20j",
    "engine_state_min_10s_200j",
    "engine_state_min_10s_nedc_100j",
    "engine_state_100j",
    "gear_state_200j",
    "soc_dependent_500j",
];

fn size_and_run(case: &str, run: bool) -> GridSize {
    let (car, nedc) = (car(), cycles::by_name("nedc").unwrap());
    let ece = cycles::by_name("ece").unwrap();
    let opt = |s: &Spec, m: &ModeSpec, c: &cycles::Cycle| {
        let size = problem::mode_grid_size(&car, c, s, m).unwrap();
        if run {
            problem::optimize_modes(&car, c, s, m, "V", None).unwrap();
        }
        size
    };
    match case {
        "one_state_20j" => {
            let s = spec(20.0, GearMode::Cycle);
            let size = problem::grid_size(&car, &nedc, &s).unwrap();
            if run {
                problem::optimize(&car, &nedc, &s).unwrap();
            }
            size
        }
        "engine_state_min_10s_200j" => opt(&spec(200.0, GearMode::Cycle), &engine(10), &ece),
        "engine_state_min_10s_nedc_100j" => opt(&spec(100.0, GearMode::Cycle), &engine(10), &nedc),
        "engine_state_100j" => opt(&spec(100.0, GearMode::Cycle), &engine(1), &nedc),
        "gear_state_200j" => opt(&spec(200.0, GearMode::Optimal), &gears(), &nedc),
        "soc_dependent_500j" => {
            let s = spec(500.0, GearMode::Cycle);
            let size = problem::soc_dependent_size(&car, &nedc, &s, 6).unwrap();
            if run {
                problem::optimize_soc_dependent(&car, &nedc, &s, 6, "V").unwrap();
            }
            size
        }
        other => panic!("no case {other}"),
    }
}

/// The child: runs one case alone and reports its peak.
#[test]
fn child() {
    let Some(case) = peak::child_case() else {
        return;
    };
    size_and_run(&case, true);
    peak::report();
}

#[test]
fn every_kind_of_dp_run_is_sized_from_above_within_a_factor() {
    for case in CASES {
        let size = size_and_run(case, false);
        let Some(measured) = peak::of("child", case).map(|p| p.peak) else {
            return;
        };
        eprintln!(
            "{case}: {}: estimate {:.0} MB, measured peak {:.0} MB",
            size.shape(),
            size.bytes / 1e6,
            measured / 1e6
        );
        assert!(
            size.bytes >= measured,
            "{case}: the estimate {:.0} MB is below the peak {:.0} MB",
            size.bytes / 1e6,
            measured / 1e6
        );
        assert!(
            size.bytes <= FACTOR * measured,
            "{case}: the estimate {:.0} MB is more than {FACTOR} times the peak {:.0} MB",
            size.bytes / 1e6,
            measured / 1e6
        );
    }
}

/// `optimize --cycle ece --grid-j 5 --engine-state --min-on-s 60 --min-off-s 60` aborted
/// with an allocation failure while its one-state estimate said 0.30 GB: the mode run's own
/// estimate refuses it, and so does the library, before anything is allocated.
#[test]
fn a_mode_run_past_the_limit_is_refused_before_it_allocates() {
    let (car, ece) = (car(), cycles::by_name("ece").unwrap());
    let s = spec(5.0, GearMode::Cycle);
    let one = problem::grid_size(&car, &ece, &s).unwrap();
    assert!(one.bytes < problem::MAX_GRID_BYTES, "{}", one.bytes);
    for m in [
        engine(60),
        ModeSpec {
            gear: gears().gear,
            ..engine(60)
        },
    ] {
        let s = Spec {
            gear: if m.gear.is_some() {
                GearMode::Optimal
            } else {
                GearMode::Cycle
            },
            ..s
        };
        let e = problem::mode_grid_size(&car, &ece, &s, &m).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("modes") && msg.contains("GB"), "{msg}");
        let e = problem::optimize_modes(&car, &ece, &s, &m, "V", None).unwrap_err();
        assert!(e.to_string().contains("at most 8 GB"), "{e}");
    }
    let s = spec(2.0, GearMode::Cycle);
    let big = problem::soc_dependent_size(&car, &ece, &s, 50).unwrap();
    assert!(big.bytes > problem::MAX_GRID_BYTES, "{}", big.bytes);
    let e = problem::optimize_soc_dependent(&car, &ece, &s, 50, "V").unwrap_err();
    assert!(e.to_string().contains("SOC nodes"), "{e}");
}
