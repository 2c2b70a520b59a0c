//! A-ECMS sustains the charge by design: one set of gains, no knowledge of the cycle, both
//! layouts, every built-in cycle within 0.02 of the starting SOC.
//!
//! The gains: k_i = 0.02 /s as before; the kinetic-energy target's stop at 1 m/s², set
//! beforehand (a typical stop, not fitted); k_p calibrated on one cycle, WLTC 3b: doubled
//! from 10 until WLTC 3b ended within 0.01 on both cars (10: −0.023 / −0.026, 20: −0.012 /
//! −0.015, 40: −0.005 / −0.007, Civic / Prius). The other five cycles are validation.
//! `cargo test --release -p rules --test a_ecms_cs -- --nocapture` prints the figures.

use drivetrain::{GearMode, Powertrain, Toggles, VehicleFile};

const CYCLES: [&str; 6] = ["nedc", "ftp75", "udds", "hwfet", "wltc_3b", "us06"];
const CARS: [&str; 2] = ["civic_ima_mt", "prius_ths"];

fn car(preset: &str) -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve(preset).expect("preset")).expect("assemble")
}

fn model_v() -> Toggles {
    Toggles::model("V").expect("model V")
}

/// s₀ as the study sets it: the DP costate on NEDC (100 J grid).
fn s0_from_nedc(car: &Powertrain) -> f64 {
    let spec = problem::Spec {
        toggles: model_v(),
        grid_j: 100.0,
        ..problem::Spec::default()
    };
    let nedc = cycles::by_name("nedc").expect("NEDC");
    let dp = problem::optimize_named(car, &nedc, &spec, "V").expect("DP");
    rules::equivalence_from_dp(&dp).expect("costate")
}

/// A-ECMS's run on a built-in cycle (US06 best effort: neither car follows it everywhere).
fn run(car: &Powertrain, name: &str, ctl: &mut rules::AEcms) -> rules::RuleRun {
    let c = cycles::by_name(name).expect("built-in cycle");
    let layout = car.layout(&model_v(), GearMode::Cycle);
    let opts = rules::SimOptions {
        best_effort: name == "us06",
        ..Default::default()
    };
    let prep = rules::Prepared::new(car, layout.as_ref(), &c, &opts).expect("prepare");
    prep.run(ctl).expect("A-ECMS run")
}

#[test]
#[cfg_attr(debug_assertions, ignore = "two DPs at 100 J: run with --release")]
fn a_ecms_ends_within_0_02_of_its_start_on_six_cycles_and_both_layouts() {
    let mut misses = Vec::new();
    for preset in CARS {
        let car = car(preset);
        let s0 = s0_from_nedc(&car);
        for name in CYCLES {
            let r = run(&car, name, &mut rules::AEcms::new(s0));
            eprintln!(
                "{preset} {name}: ΔSOC {:+.4}, {:.1} g, {} fallback steps",
                r.delta_soc, r.fuel_g, r.fallback_steps
            );
            if r.delta_soc.abs() > 0.02 {
                misses.push(format!("{preset} {name}: ΔSOC {:+.4}", r.delta_soc));
            }
        }
    }
    assert!(misses.is_empty(), "{}", misses.join("; "));
}

/// The same gains without the kinetic-energy target: the last stop's recovery stays in the
/// battery (what the target is for), so this must fail the 0.02 somewhere.
#[test]
#[cfg_attr(debug_assertions, ignore = "a DP at 100 J: run with --release")]
fn without_the_kinetic_target_the_last_stop_overfills_the_battery() {
    let car = car("civic_ima_mt");
    let mut a = rules::AEcms::new(s0_from_nedc(&car));
    a.kinetic_target = false;
    let r = run(&car, "nedc", &mut a);
    eprintln!(
        "civic_ima_mt nedc, no kinetic target: ΔSOC {:+.4}",
        r.delta_soc
    );
    assert!(r.delta_soc > 0.02, "ΔSOC {}", r.delta_soc);
}

/// The energy a stop returns: nothing at a standstill, more from higher speeds, never more
/// than the share of the car's kinetic energy that may go back through the drivetrain.
#[test]
fn a_stop_returns_at_most_the_recoverable_share_of_the_kinetic_energy() {
    for preset in CARS {
        let car = car(preset);
        let layout = car.layout(&model_v(), GearMode::Cycle);
        let nedc = cycles::by_name("nedc").expect("NEDC");
        let prep = rules::Prepared::new(&car, layout.as_ref(), &nedc, &Default::default()).unwrap();
        let r = rules::Recovery::of(&prep.start(), 1.0, prep.soc_start()).unwrap();
        let body = car.body();
        assert_eq!(r.at(0.0), 0.0, "{preset}");
        let mut last = 0.0;
        for i in 1..=50 {
            let v = f64::from(i);
            let e = r.at(v);
            assert!(e >= last, "{preset}: {e} J at {v} m/s after {last} J");
            // Rotating parts add at most a few per cent to the car's kinetic energy.
            let bound = body.ber_fraction * 0.5 * body.mass_kg * 1.1 * v * v;
            assert!(e <= bound, "{preset}: {e} J at {v} m/s, bound {bound} J");
            last = e;
        }
        assert!(r.at(30.0) > 0.0, "{preset}: nothing recovered from 30 m/s");
    }
}
