//! The receding-horizon DP (`horizon_dp`) on the DP's own model: the DP itself when the
//! horizon covers the cycle, the same whether the tail is followed or re-solved every step,
//! never below the DP ending at the same SOC, and nearer to it the longer the preview.
//! `cargo test --release -p rules --test horizon_dp -- --nocapture` prints the figures.

use drivetrain::{GearMode, Powertrain, Toggles, VehicleFile};

fn car(preset: &str) -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve(preset).expect("preset")).expect("assemble")
}

fn model_v() -> Toggles {
    Toggles::model("V").expect("model V")
}

fn dp(car: &Powertrain, c: &cycles::Cycle, grid_j: f64) -> problem::Run {
    let spec = problem::Spec {
        toggles: model_v(),
        grid_j,
        ..problem::Spec::default()
    };
    problem::optimize_named(car, c, &spec, "V").expect("DP")
}

/// The horizon DP of `h` seconds on `c`'s DP model at `grid_j`, s₀ from `nedc`'s DP.
fn on_grid(
    car: &Powertrain,
    c: &cycles::Cycle,
    grid_j: f64,
    s0: f64,
    h: f64,
    reuse_tail: bool,
) -> rules::HorizonGridRun {
    let layout = car.layout(&model_v(), GearMode::Cycle);
    let prep = rules::Prepared::new(car, layout.as_ref(), c, &Default::default()).unwrap();
    let mut hd = rules::HorizonDp::new(h, s0);
    hd.grid_j = grid_j;
    hd.reuse_tail = reuse_tail;
    hd.on_grid(&prep).expect("horizon DP")
}

#[test]
#[cfg_attr(debug_assertions, ignore = "DPs at 100 J: run with --release")]
fn covering_the_cycle_the_horizon_dp_is_the_dp() {
    for preset in ["civic_ima_mt", "prius_ths"] {
        let car = car(preset);
        let nedc = cycles::by_name("nedc").unwrap();
        let opt = dp(&car, &nedc, 100.0);
        let s0 = rules::equivalence_from_dp(&opt).unwrap();
        let g = on_grid(&car, &nedc, 100.0, s0, 1200.0, true);
        assert_eq!(g.trace.controls, opt.solution.controls, "{preset}");
        assert_eq!(g.states, opt.solution.states, "{preset}");
        assert_eq!(
            g.trace.planned_fuel_g.to_bits(),
            opt.result.fuel_g.to_bits(),
            "{preset}"
        );
        // Solved once: the window reached the cycle's end at the first step.
        assert_eq!(g.trace.solves, 1, "{preset}");
    }
}

/// Once the window reaches the cycle's end the tail is followed; re-solved at every step
/// instead, the principle of optimality says the cost to go is the same from every state
/// of the tail, so the run's fuel is the same: exactly up to the order the floats are summed
/// in (relative 1e-12), to the same end state. The controls themselves may differ where two
/// paths tie (the forward DP breaks ties by the path that reaches a state, and a re-solve
/// starts the paths later), so they are not compared step by step.
#[test]
#[cfg_attr(debug_assertions, ignore = "DPs at 100 J: run with --release")]
fn following_the_tail_is_re_solving_every_step() {
    for preset in ["civic_ima_mt", "prius_ths"] {
        let car = car(preset);
        let ece = cycles::by_name("ece").unwrap();
        let s0 = rules::equivalence_from_dp(&dp(&car, &ece, 100.0)).unwrap();
        let n = ece.n_steps();
        for h in [60.0, 1000.0] {
            let follow = on_grid(&car, &ece, 100.0, s0, h, true);
            let resolve = on_grid(&car, &ece, 100.0, s0, h, false);
            let differ = (follow.trace.controls.iter())
                .zip(&resolve.trace.controls)
                .filter(|(a, b)| a != b)
                .count();
            eprintln!(
                "{preset} ECE, H {h}: {} windows following the tail, {} re-solving; {:.6} g against {:.6} g, {differ} of {n} controls differ (ties)",
                follow.trace.solves,
                resolve.trace.solves,
                follow.trace.planned_fuel_g,
                resolve.trace.planned_fuel_g
            );
            approx::assert_relative_eq!(
                follow.trace.planned_fuel_g,
                resolve.trace.planned_fuel_g,
                max_relative = 1e-12
            );
            assert_eq!(
                follow.states.last(),
                resolve.states.last(),
                "{preset} H {h}"
            );
            assert!(follow.trace.solves < resolve.trace.solves, "{preset} H {h}");
            assert_eq!(follow.trace.controls.len(), n);
            assert_eq!(resolve.trace.controls.len(), n);
        }
    }
}

/// The grid the preview series runs on: 250 J, so that the 60 s and 120 s windows (a DP
/// of up to 120 steps at every step) keep the test near a minute on the 2-core machine; at
/// the DP's 100 J the series takes ten (measured; the figures are in the crate's README).
const SERIES_GRID_J: f64 = 250.0;

/// On NEDC for both cars, preview 5, 10, 30, 60, 120 s and the whole cycle: every horizon's
/// fuel is at least the DP's ending at the same SOC on the same grid (a path of the DP's
/// own problem costs no less than its optimum: exactly, no tolerance), the whole cycle is
/// that optimum (gap exactly 0), and the gap falls as the preview grows, within the grid's
/// error: the optimum on this grid against the one on a grid twice as fine, measured here.
#[test]
#[cfg_attr(debug_assertions, ignore = "DPs per step: run with --release")]
fn the_gap_to_the_dp_falls_as_the_preview_grows() {
    for preset in ["civic_ima_mt", "prius_ths"] {
        let car = car(preset);
        let nedc = cycles::by_name("nedc").unwrap();
        let opt = dp(&car, &nedc, SERIES_GRID_J);
        let fine = dp(&car, &nedc, SERIES_GRID_J / 2.0);
        let grid_error = (opt.result.fuel_g / fine.result.fuel_g - 1.0).abs();
        let s0 = rules::equivalence_from_dp(&opt).unwrap();
        let end = rules::dp_fuel_by_end_soc(&opt).unwrap();
        let mut gaps = Vec::new();
        for h in [5.0, 10.0, 30.0, 60.0, 120.0, 1200.0] {
            let t0 = std::time::Instant::now();
            let g = on_grid(&car, &nedc, SERIES_GRID_J, s0, h, true);
            let wall_s = t0.elapsed().as_secs_f64();
            let same = end.at(g.soc_end).expect("DP at that end");
            assert!(g.trace.planned_fuel_g >= same, "{preset} H {h}");
            let gap = g.trace.planned_fuel_g / same - 1.0;
            eprintln!(
                "{preset} NEDC, H {h} s: {:.2} g, ΔSOC {:+.4}, {:+.3} % against the DP ending there ({} windows, {:.1} s, {:.2} ms a window)",
                g.trace.planned_fuel_g,
                g.soc_end - g.soc_start,
                gap * 100.0,
                g.trace.solves,
                wall_s,
                wall_s * 1e3 / g.trace.solves as f64
            );
            gaps.push((h, gap));
        }
        eprintln!(
            "{preset}: grid error ({SERIES_GRID_J} J against {} J) {:.3} %",
            SERIES_GRID_J / 2.0,
            grid_error * 100.0
        );
        for w in gaps.windows(2) {
            let ((h0, a), (h1, b)) = (w[0], w[1]);
            assert!(
                b <= a + grid_error,
                "{preset}: {:+.3} % at H {h1} s after {:+.3} % at H {h0} s",
                b * 100.0,
                a * 100.0
            );
        }
        // The preview buys something: the 5 s horizon is above the DP by more than the
        // grid's error.
        assert!(gaps[0].1 > grid_error, "{preset}: {gaps:?}");
        assert_eq!(gaps[gaps.len() - 1].1, 0.0, "{preset}");
    }
}

/// As a controller in a forward run (the plant: the simulator), on NEDC with a 30 s preview
/// on a 1000 J grid: it drives the cycle, sustains the charge to within a few grid steps'
/// energy of the start (the plant does not throw away the power the grid rounds off), its
/// fuel no lower than the 100 J DP's ending at the same SOC less that DP's grid error
/// (against 50 J), and it is read from JSON (a bad horizon refused, naming the field).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "a forward run with a DP per step: run with --release"
)]
fn as_a_controller_it_drives_the_cycle() {
    let car = car("civic_ima_mt");
    let nedc = cycles::by_name("nedc").unwrap();
    let s0 = rules::equivalence_from_dp(&dp(&car, &nedc, 1000.0)).unwrap();
    let json = format!(
        r#"{{"type": "horizon_dp", "horizon_s": 30, "grid_j": 1000, "price": {{"equivalence_g_per_j": {s0}}}}}"#
    );
    let mut c = rules::controller_from_json(&json).unwrap();
    let layout = car.layout(&model_v(), GearMode::Cycle);
    let prep = rules::Prepared::new(&car, layout.as_ref(), &nedc, &Default::default()).unwrap();
    let r = prep.run(c.as_mut()).unwrap();
    eprintln!(
        "civic NEDC, horizon_dp 30 s at 1000 J: {:.1} g, ΔSOC {:+.4}, {} fallbacks",
        r.fuel_g, r.delta_soc, r.fallback_steps
    );
    assert_eq!(r.controller, "horizon_dp");
    assert!(r.delta_soc.abs() < 0.01, "ΔSOC {}", r.delta_soc);
    let opt = dp(&car, &nedc, 100.0);
    let grid_error = (opt.result.fuel_g / dp(&car, &nedc, 50.0).result.fuel_g - 1.0).abs();
    let same = rules::dp_fuel_by_end_soc(&opt)
        .unwrap()
        .at(r.soc_end)
        .unwrap();
    eprintln!(
        "  {:+.3} % against the 100 J DP ending at that SOC (its grid error {:.3} %)",
        (r.fuel_g / same - 1.0) * 100.0,
        grid_error * 100.0
    );
    assert!(
        r.fuel_g >= same * (1.0 - grid_error),
        "{} g against {same} g",
        r.fuel_g
    );
    let bad = rules::controller_from_json(
        r#"{"type": "horizon_dp", "horizon_s": 2.5, "price": {"equivalence_g_per_j": 7e-5}}"#,
    )
    .unwrap_err();
    assert!(bad.to_string().contains("horizon_s"), "{bad}");
}
