//! PMP's shooting on both layouts: it ends within 0.005 of the starting SOC on every built-in
//! cycle, near the DP ending at the same SOC, also where the final SOC jumps across the start
//! at the costate (the Prius on NEDC) and where a probe empties the battery before a step
//! the car cannot drive without it (the Prius on WLTC 3b).
//! `cargo test --release -p rules --test pmp_shooting -- --nocapture` prints the figures.

use drivetrain::{GearMode, Powertrain, Toggles, VehicleFile};

const CYCLES: [&str; 6] = ["nedc", "ftp75", "udds", "hwfet", "wltc_3b", "us06"];
const CARS: [&str; 2] = ["civic_ima_mt", "prius_ths"];
/// The costate bracket (g/J) the study uses.
const S_MAX: f64 = 1e-3;

fn car(preset: &str) -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve(preset).expect("preset")).expect("assemble")
}

fn model_v() -> Toggles {
    Toggles::model("V").expect("model V")
}

fn with_prepared<T>(car: &Powertrain, name: &str, f: impl FnOnce(&rules::Prepared<'_>) -> T) -> T {
    let c = cycles::by_name(name).expect("built-in cycle");
    let layout = car.layout(&model_v(), GearMode::Cycle);
    let opts = rules::SimOptions {
        best_effort: name == "us06",
        ..Default::default()
    };
    let prep = rules::Prepared::new(car, layout.as_ref(), &c, &opts).expect("prepare");
    f(&prep)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "twelve shootings: run with --release")]
fn pmp_ends_within_0_005_of_its_start_on_six_cycles_and_both_layouts() {
    for preset in CARS {
        let car = car(preset);
        for name in CYCLES {
            let found = with_prepared(&car, name, |prep| rules::pmp(prep, S_MAX, 0.005))
                .unwrap_or_else(|e| panic!("{preset} {name}: {e}"));
            eprintln!(
                "{preset} {name}: s = {:.5e} g/J after {} runs, ΔSOC {:+.4}, switch {:?}",
                found.equivalence_g_per_j,
                found.iterations,
                found.run.delta_soc,
                found.switch.map(|s| s.step)
            );
            let found = found
                .into_converged()
                .unwrap_or_else(|e| panic!("{preset} {name}: {e}"));
            assert!(found.run.delta_soc.abs() <= 0.005, "{preset} {name}");
        }
    }
}

/// PMP is an optimality condition on the same model: its fuel lies within the DP's own
/// error of the DP that ends where it does (the 100 J grid rounds small battery powers, about
/// 0.4 % of fuel on NEDC against 25 J; PMP's machine powers are continuous), so within 1 %
/// either way.
#[test]
#[cfg_attr(debug_assertions, ignore = "four DPs at 100 J: run with --release")]
fn pmp_is_within_one_percent_of_the_dp_ending_at_the_same_soc() {
    for preset in CARS {
        let car = car(preset);
        for name in ["nedc", "wltc_3b"] {
            let spec = problem::Spec {
                toggles: model_v(),
                grid_j: 100.0,
                ..problem::Spec::default()
            };
            let c = cycles::by_name(name).expect("cycle");
            let dp = problem::optimize_named(&car, &c, &spec, "V").expect("DP");
            let end = rules::dp_fuel_by_end_soc(&dp).expect("end costs");
            let found = with_prepared(&car, name, |prep| rules::pmp(prep, S_MAX, 0.005))
                .and_then(rules::PmpRun::into_converged)
                .unwrap_or_else(|e| panic!("{preset} {name}: {e}"));
            let same = end.at(found.run.soc_end).expect("DP at that end");
            let gap = found.run.fuel_g / same - 1.0;
            eprintln!(
                "{preset} {name}: PMP {:+.2} % against the DP ending there",
                gap * 100.0
            );
            assert!(gap.abs() < 0.01, "{preset} {name}: {gap}");
        }
    }
}

/// The Prius on NEDC: at the costate a 70 km/h cruise's steps tie between driving
/// electrically and charging, and the final SOC jumps from below the start to above it;
/// the switch between the two sides closes the gap.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "a shooting on the Prius: run with --release"
)]
fn where_the_final_soc_jumps_the_switch_closes_the_gap() {
    let car = car("prius_ths");
    let found = with_prepared(&car, "nedc", |prep| rules::pmp(prep, S_MAX, 0.005)).unwrap();
    let switch = found.switch.expect("NEDC needs the switch on the Prius");
    assert!(switch.before_g_per_j > switch.after_g_per_j);
    approx::assert_relative_eq!(
        switch.before_g_per_j,
        switch.after_g_per_j,
        max_relative = 1e-6
    );
    assert!(found.converged, "{:?}", found.unconverged_reason);
}

/// A run that empties the Prius's battery cannot drive WLTC 3b's t = 770 s without it (no
/// fallback exists there: the engine alone falls short), and the error says where and at
/// what SOC; PMP's shooting reads such a probe as "factor too low" and goes on.
#[test]
#[cfg_attr(debug_assertions, ignore = "shooting on the Prius: run with --release")]
fn a_probe_that_empties_the_battery_steers_the_shooting() {
    let car = car("prius_ths");
    let drain = with_prepared(&car, "wltc_3b", |prep| {
        prep.run(&mut rules::Ecms {
            equivalence_g_per_j: 0.0,
        })
    });
    match drain {
        Err(rules::RulesError::NoFeasiblePoint { k, soc, .. }) => {
            eprintln!("ECMS at s = 0 on WLTC 3b stops at t = {k} s, SOC {soc:.4}");
            let b = car.battery().expect("battery");
            assert!(soc < b.soc_min + 0.005, "SOC {soc}");
        }
        other => panic!("expected the run to stop with an empty battery, got {other:?}"),
    }
    let found = with_prepared(&car, "wltc_3b", |prep| rules::pmp(prep, S_MAX, 0.005))
        .and_then(rules::PmpRun::into_converged)
        .expect("PMP converges on WLTC 3b");
    assert!(found.run.delta_soc.abs() <= 0.005);
}
