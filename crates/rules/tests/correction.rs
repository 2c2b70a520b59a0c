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
    // 216 kJ (the thesis's power-split deficit) costs tens of grams (thesis: 15.9 g).
    let g = soc_correction_g(-216e3, &cp);
    assert!(g > 10.0 && g < 40.0, "{g}");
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
