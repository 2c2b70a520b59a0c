//! The SOC correction (thesis fig. 6.4): zero at ΔSOC = 0, growing with |ΔSOC|.

mod common;

use rules::{charging_curve, charging_optimum, soc_correction_g};

#[test]
fn charging_optimum_is_plausible() {
    let car = common::civic();
    let t = common::model_v();
    let cp = charging_optimum(&car, &t).unwrap();
    // Engine + motor + battery: each well below 1, the product near 0.2 (thesis fig. 6.4).
    assert!(cp.efficiency > 0.1 && cp.efficiency < 0.35, "{cp:?}");
    assert!(
        cp.engine_w > 0.0 && cp.engine_w <= 10_000.0 + 1e-9,
        "{cp:?}"
    );
    assert!(cp.stored_w < cp.engine_w);
    assert!((cp.fuel_g_per_j - cp.fuel_g_s / cp.stored_w).abs() < 1e-15);
    let curve = charging_curve(&car, &t).unwrap();
    assert!(curve.iter().all(|p| p.efficiency <= cp.efficiency + 1e-15));
    // Charging at a few hundred watts is far worse than at the optimum (idle fuel dominates).
    assert!(curve[0].efficiency < 0.5 * cp.efficiency);
}

#[test]
fn correction_is_zero_at_zero_and_grows_with_the_difference() {
    let car = common::civic();
    let cp = charging_optimum(&car, &common::model_v()).unwrap();
    let e_cap = car.battery().unwrap().energy_capacity_j;
    assert_eq!(soc_correction_g(0.0, &cp), 0.0);
    let mut last = 0.0;
    for i in 1..=20 {
        let dsoc = 0.01 * f64::from(i);
        let deficit = soc_correction_g(-dsoc * e_cap, &cp);
        let surplus = soc_correction_g(dsoc * e_cap, &cp);
        assert!(deficit > last, "deficit correction must grow");
        assert!(
            (surplus + deficit).abs() < 1e-9,
            "a surplus is credited symmetrically"
        );
        last = deficit;
    }
}

/// The correction of the thesis's power-split deficit (216 kJ), by hand both ways. The
/// thesis's own method (§6.1: charging at 10 kW and 0.737 g/s, all 10 kW counted as stored)
/// gives its 15.9 g; ours prices the joule at the charging optimum found from the maps,
/// whose fuel and stored power are computed here again from the engine, motor and battery
/// alone, so the correction is what those parts say, not a band.
#[test]
fn correction_of_216_kj_by_hand_the_thesiss_way_and_ours() {
    let thesis = rules::ChargePoint {
        engine_w: 10_000.0,
        speed_rad_s: 0.0,
        fuel_g_s: 0.737,
        stored_w: 10_000.0,
        efficiency: 0.0,
        fuel_g_per_j: 0.737 / 10_000.0,
    };
    // 216e3 × 0.737 / 1e4 = 15.92 g: the thesis's figure to its 0.1 g.
    approx::assert_abs_diff_eq!(soc_correction_g(-216e3, &thesis), 15.9, epsilon = 0.05);
    let car = common::civic();
    let cp = charging_optimum(&car, &common::model_v()).unwrap();
    // At standstill the engine drives the motor alone (IMA: one shaft, clutch open).
    let (w, t) = (cp.speed_rad_s, cp.engine_w / cp.speed_rad_s);
    let fuel = car.engine().fuel_rate_g_s(w, t).unwrap();
    let electrical = car.motor().unwrap().electrical_power_w(w, -t).unwrap();
    let b = car.battery().unwrap();
    let stored = b
        .internal_from_terminal(-electrical, b.soc_initial)
        .unwrap();
    approx::assert_relative_eq!(cp.fuel_g_s, fuel, max_relative = 1e-12);
    approx::assert_relative_eq!(cp.stored_w, stored, max_relative = 1e-12);
    let g = soc_correction_g(-216e3, &cp);
    approx::assert_relative_eq!(g, 216e3 * fuel / stored, max_relative = 1e-12);
    eprintln!(
        "216 kJ: {g:.2} g at {:.1} kW, {:.0} rpm, {:.3} g/s, {:.0} W stored (thesis 15.9 g, all 10 kW stored)",
        cp.engine_w / 1e3,
        w * 30.0 / std::f64::consts::PI,
        fuel,
        stored
    );
    // Less than the engine's power is stored: the motor's and the battery's losses make the
    // joule dearer than the thesis's price.
    assert!(stored < cp.engine_w && cp.fuel_g_per_j > cp.fuel_g_s / cp.engine_w);
}

#[test]
fn coarse_to_fine_charging_optimum_is_the_exhaustive_one() {
    for vehicle in ["civic_ima_mt", "civic_ima_cvt"] {
        let car =
            drivetrain::Powertrain::assemble(drivetrain::VehicleFile::resolve(vehicle).unwrap())
                .unwrap();
        for model in ["I", "II", "III", "IV", "V"] {
            let t = drivetrain::Toggles::model(model).unwrap();
            let fast = rules::charging_optimum(&car, &t).unwrap();
            let full = rules::charging_optimum_exhaustive(&car, &t).unwrap();
            assert_eq!(fast, full, "{vehicle} model {model}");
        }
    }
}
