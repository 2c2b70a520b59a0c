//! Conventional simulation: the JSON result schema, phase sums, and thesis table 3.1.

mod common;

use approx::{assert_abs_diff_eq, assert_relative_eq};
use drivetrain::{simulate_conventional, SimResult, Toggles};

fn conventional(name: &str) -> SimResult {
    let car = common::car(name);
    let nedc = cycles::by_name("nedc").unwrap();
    let t = Toggles::CONVENTIONAL;
    let (r, points) = simulate_conventional(&car, &nedc, &t).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(points.len(), nedc.n_steps());
    assert!(points
        .iter()
        .all(|p| p.engine_on && p.battery_internal_w == 0.0));
    r
}

#[test]
fn result_json_schema() {
    let r = conventional("jazz_1.4_mt");
    let v = serde_json::to_value(&r).unwrap();
    for key in ["fuel_g", "fuel_l_per_100km", "distance_km"] {
        assert!(
            v[key].as_f64().is_some_and(|x| x > 0.0),
            "{key}: {}",
            v[key]
        );
    }
    let phases = v["phases"].as_object().unwrap();
    assert_eq!(phases.keys().collect::<Vec<_>>(), ["ece", "eudc"]);
    for (name, ph) in phases {
        for key in ["fuel_g", "fuel_l_per_100km", "distance_km"] {
            assert!(ph[key].as_f64().is_some_and(|x| x > 0.0), "{name}.{key}");
        }
    }
    let te = &v["traction_energy_kj"];
    assert!(te["positive"].as_f64().unwrap() > 0.0);
    assert!(te["negative"].as_f64().unwrap() < 0.0);
    assert_eq!(v["vehicle"], r.vehicle.as_str());
    assert_eq!(v["cycle"], "nedc");
}

#[test]
fn phases_add_up_to_the_cycle() {
    let r = conventional("civic_1.3_conventional");
    let (ece, eudc) = (r.phases["ece"], r.phases["eudc"]);
    assert_relative_eq!(ece.fuel_g + eudc.fuel_g, r.fuel_g, max_relative = 1e-12);
    assert_relative_eq!(
        ece.distance_km + eudc.distance_km,
        r.distance_km,
        max_relative = 1e-12
    );
    // NEDC: 4 × 1.013 km ECE + 6.955 km EUDC.
    assert_relative_eq!(r.distance_km, 11.03, max_relative = 0.005);
    let litres = r.fuel_g / 1000.0 / r.fuel_density_kg_l;
    assert_relative_eq!(
        r.fuel_l_per_100km,
        litres / r.distance_km * 100.0,
        max_relative = 1e-12
    );
    // Town driving costs more per km than the extra-urban part.
    assert!(ece.fuel_l_per_100km > eudc.fuel_l_per_100km);
    assert_eq!(r.mode_seconds.values().sum::<usize>(), 1180);
}

/// A consistency check, not a validation: the Willans engine was calibrated on this very
/// car (`vehicles/jazz_1.4_mt.json`: table 3.1's Jazz on NEDC, with the thesis's idle fuel,
/// sweet spot and OOL fuel at 10 kW), so this checks that the assembled model still gives
/// the figures it was fitted to. Within 0.1 l/100 km: the thesis states one decimal (±0.05)
/// and a fit of four targets with the Willans line's few parameters leaves residuals of that
/// order (measured −0.07 / +0.06). The thesis's other conventional cars, which nothing was
/// fitted to, are the validation, and they miss: the Civic 1.3 and 1.6 come out 13–20 %
/// below table 3.1 / 3.2 (REPORT.md §3.1, §3.2 and the uncertainty section say why).
#[test]
fn jazz_reproduces_the_table_3_1_figures_it_was_calibrated_on() {
    // Table 3.1, Jazz 1.4 MT on NEDC: 7.0 (ECE) / 5.0 (EUDC) l/100 km.
    let r = conventional("jazz_1.4_mt");
    let (ece, eudc) = (r.phases["ece"], r.phases["eudc"]);
    assert_abs_diff_eq!(ece.fuel_l_per_100km, 7.0, epsilon = 0.1);
    assert_abs_diff_eq!(eudc.fuel_l_per_100km, 5.0, epsilon = 0.1);
}

/// A validation: the body parameters and the cycle are the thesis's, and nothing was tuned
/// to its drive energy, which our road-load and inertia model reproduces to +0.6 / −0.2 %.
#[test]
fn civic_ima_traction_energy_matches_the_thesis() {
    // SPEC §4: NEDC drive energy of the Civic IMA +3990 / −720 kJ.
    let car = common::car("civic_ima_mt");
    let (r, _) = simulate_conventional(
        &car,
        &cycles::by_name("nedc").unwrap(),
        &Toggles::model("V").unwrap(),
    )
    .unwrap();
    assert_relative_eq!(r.drive_energy_kj.positive, 3990.0, max_relative = 0.03);
    assert_relative_eq!(r.drive_energy_kj.negative, -720.0, max_relative = 0.03);
    assert!(r.traction_energy_kj.positive < r.drive_energy_kj.positive);
    assert_relative_eq!(
        r.drive_energy_kj.negative,
        car.body().ber_fraction * r.traction_energy_kj.negative,
        max_relative = 1e-12
    );
}

/// A car without a battery recovers nothing: its drive energy's negative part is 0, not the
/// body's BER share of its braking energy (issue 26), while its wheels still brake.
#[test]
fn a_car_without_battery_recovers_no_drive_energy() {
    let car = common::car("jazz_1.4_mt");
    assert!(car.battery().is_none());
    let (r, _) = simulate_conventional(
        &car,
        &cycles::by_name("nedc").unwrap(),
        &Toggles::CONVENTIONAL,
    )
    .unwrap();
    assert!(
        r.traction_energy_kj.negative < -100.0,
        "{:?}",
        r.traction_energy_kj
    );
    assert_eq!(r.drive_energy_kj.negative, 0.0);
}
