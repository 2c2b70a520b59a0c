//! Forward simulation: modes, fuel, the SOC window, fallbacks, determinism.

mod common;

use drivetrain::{Mode, Toggles};
use rules::{
    simulate, trajectory_csv, ChargeSustaining, Controller, PowerSplit, RuleRun, SimOptions,
    TorqueSplit,
};

fn run(c: &mut dyn Controller, cycle: &str, t: &Toggles, opts: &SimOptions) -> RuleRun {
    let car = common::civic();
    simulate(&car, &common::cycle(cycle), c, t, opts).unwrap()
}

/// Every point feasible: finite, non-negative fuel, SOC inside the window.
fn assert_feasible(r: &RuleRun) {
    let car = common::civic();
    let b = car.battery().unwrap();
    assert_eq!(r.points.len() + 1, r.soc.len());
    for (k, p) in r.points.iter().enumerate() {
        assert!(p.fuel_g_s.is_finite() && p.fuel_g_s >= 0.0, "k {k}: {p:?}");
        assert!(
            p.engine_w.is_finite() && p.motor().mech_w.is_finite(),
            "k {k}"
        );
    }
    for s in &r.soc {
        assert!(
            *s >= b.soc_min - 1e-12 && *s <= b.soc_max + 1e-12,
            "SOC {s}"
        );
    }
    assert!(r.fuel_g.is_finite() && r.fuel_corrected_g.is_finite());
}

#[test]
fn power_split_reaches_every_mode_on_nedc() {
    let r = run(
        &mut PowerSplit::default(),
        "nedc",
        &common::model_v(),
        &SimOptions::default(),
    );
    for m in ["E", "M", "MA", "CH", "BER", "IS"] {
        let s = r.mode_seconds.get(m).copied().unwrap_or(0);
        assert!(s > 0, "mode {m} never used: {:?}", r.mode_seconds);
    }
    let total: usize = r.mode_seconds.values().sum();
    assert_eq!(total, r.points.len());
}

/// The study's `6.1/power_split/*` rows by hand from the run's own steps: each step burns
/// what the engine map gives at its speed and torque, the run what its steps burn, l/100 km
/// is that over the fuel's density and the trace's distance. (Thesis: 4.42 raw, 4.62
/// SOC-corrected; ours 4.24 / 4.80, REPORT.md §6.1 says why.)
#[test]
fn power_split_on_nedc_burns_what_its_steps_burn_and_discharges() {
    let r = run(
        &mut PowerSplit::default(),
        "nedc",
        &common::model_v(),
        &SimOptions::default(),
    );
    assert_feasible(&r);
    let car = common::civic();
    let e = car.engine();
    let mut grams = 0.0;
    for p in &r.points {
        let by_map = if p.engine_on && p.engine_w > 0.0 {
            e.fuel_rate_g_s(p.engine_speed_rad_s, p.engine_torque_nm)
                .unwrap()
        } else {
            p.fuel_g_s
        };
        approx::assert_relative_eq!(p.fuel_g_s, by_map, max_relative = 1e-12);
        assert!(
            p.engine_on || p.fuel_g_s == 0.0,
            "k {}: off but burning",
            p.k
        );
        grams += by_map;
    }
    approx::assert_relative_eq!(grams, r.fuel_g, max_relative = 1e-12);
    let nedc = common::cycle("nedc");
    let metres: f64 = nedc
        .steps()
        .map(|s| (s.v_start_m_s + s.v_end_m_s) / 2.0)
        .sum();
    approx::assert_relative_eq!(
        r.fuel_l_per_100km,
        grams / (e.fuel_density_kg_l * 1000.0) / (metres / 1e5),
        max_relative = 1e-9
    );
    assert!(
        r.delta_soc < 0.0,
        "the thesis's power split discharges on the NEDC"
    );
    assert!(r.fuel_corrected_g > r.fuel_g);
    assert!(r.fuel_corrected_l_per_100km > r.fuel_l_per_100km);
    let cp = r.charge_point;
    assert!((r.correction_g + r.delta_energy_j * cp.fuel_g_per_j).abs() < 1e-9);
}

#[test]
fn no_controller_gets_an_infeasible_point() {
    let t = common::model_v();
    let opts = SimOptions::default();
    let mut all: Vec<Box<dyn Controller>> = vec![
        Box::new(PowerSplit::default()),
        Box::new(TorqueSplit::default()),
        Box::new(ChargeSustaining::new(Box::new(PowerSplit::default()))),
    ];
    // Deliberately bad rules: motor only everywhere, charging and assist without limits.
    for json in [
        r#"{"type":"power_split","regions":[{"mode":"motor_only"}]}"#,
        r#"{"type":"power_split","regions":[{"mode":"charge","slope":-5}]}"#,
        r#"{"type":"torque_split","regions":[{"mode":"assist","slope":3}]}"#,
    ] {
        all.push(rules::controller_from_json(json).unwrap());
    }
    for c in &mut all {
        for cycle in ["nedc", "ftp75"] {
            let r = run(c.as_mut(), cycle, &t, &opts);
            assert_feasible(&r);
            let labels = r.mode_labels();
            let marked = labels.iter().filter(|l| l.contains('!')).count();
            assert_eq!(
                marked, r.fallback_steps,
                "every fallback is marked in the mode column"
            );
            assert_eq!(r.fallbacks.values().sum::<usize>(), r.fallback_steps);
        }
    }
    // Motor only everywhere cannot be done: the engine must step in, and says so.
    let mut m =
        rules::controller_from_json(r#"{"type":"power_split","regions":[{"mode":"motor_only"}]}"#)
            .unwrap();
    let r = run(m.as_mut(), "nedc", &t, &opts);
    assert!(r.fallback_steps > 50, "{:?}", r.fallbacks);
    assert!(r.soc_min_reached <= 0.3 + 1e-9);
}

#[test]
fn charge_sustaining_holds_the_soc_over_five_nedc() {
    let t = common::model_v();
    let mut cs = ChargeSustaining::new(Box::new(PowerSplit::default()));
    let opts = SimOptions {
        repeat: 5,
        ..Default::default()
    };
    let r = run(&mut cs, "nedc", &t, &opts);
    assert_feasible(&r);
    assert_eq!(r.points.len(), 5 * 1180);
    assert!(r.soc_min_reached >= 0.3 - 1e-6, "{}", r.soc_min_reached);
    // The guard recovers: after first touching 0.3 the SOC climbs back to 0.35.
    let first = r
        .soc
        .iter()
        .position(|s| *s <= 0.3 + 1e-6)
        .expect("reaches 0.3");
    assert!(r.soc[first..].iter().any(|s| *s >= 0.35 - 1e-6));
    // The plain power split over the same five cycles sits on the window's end instead.
    let plain = run(&mut PowerSplit::default(), "nedc", &t, &opts);
    let at_min = |r: &RuleRun| r.soc.iter().filter(|s| **s <= 0.3 + 1e-6).count();
    assert!(at_min(&r) < at_min(&plain));
}

#[test]
fn forward_simulation_is_deterministic() {
    let t = common::model_v();
    let mut a = TorqueSplit::default();
    let r1 = run(&mut a, "nedc", &t, &SimOptions::default());
    let r2 = run(&mut a, "nedc", &t, &SimOptions::default());
    assert_eq!(r1, r2);
    let mut cs = ChargeSustaining::new(Box::new(PowerSplit::default()));
    let opts = SimOptions {
        repeat: 2,
        ..Default::default()
    };
    let c1 = run(&mut cs, "nedc", &t, &opts);
    let c2 = run(&mut cs, "nedc", &t, &opts);
    assert_eq!(c1, c2, "reset clears the hysteresis between runs");
}

#[test]
fn engine_off_variant_switches_the_engine_off_and_saves_fuel() {
    let v = common::model_v();
    let off = Toggles {
        engine_off_unloaded: true,
        ..v
    };
    let idle = run(
        &mut PowerSplit::default(),
        "nedc",
        &v,
        &SimOptions::default(),
    );
    let r = run(
        &mut PowerSplit::default(),
        "nedc",
        &off,
        &SimOptions::default(),
    );
    assert_feasible(&r);
    for (p, n) in r.points.iter().zip(&r.notes) {
        if matches!(n.intended, Mode::M | Mode::BER) && n.fallback.is_none() {
            assert!(!p.engine_on, "k {}: {:?}", p.k, p.mode);
        }
    }
    // Thesis §6.3: 173 s BER and 312 s M without idling save 36.8 g.
    assert!(
        r.fuel_g < idle.fuel_g - 10.0,
        "{} vs {}",
        r.fuel_g,
        idle.fuel_g
    );
}

#[test]
fn an_untraceable_step_fails_or_is_met_best_effort() {
    let car = common::civic();
    let t = common::model_v();
    // 0 to 100 km/h in 5 s: no engine of 61 kW and motor of 10 kW can follow.
    let mut v = vec![0.0; 5];
    v.extend((1..=5).map(|i| f64::from(i) * 100.0 / 3.6 / 5.0));
    v.extend(vec![100.0 / 3.6; 10]);
    v.extend((0..=10).rev().map(|i| f64::from(i) * 10.0 / 3.6));
    v.extend(vec![0.0; 3]);
    let cycle = cycles::Cycle {
        name: "dragstrip".into(),
        grade: vec![0.0; v.len() - 1],
        speed_m_s: v,
        gear: None,
        phases: vec![],
        soak_s: 0.0,
    };
    let mut ps = PowerSplit::default();
    let strict = simulate(&car, &cycle, &mut ps, &t, &SimOptions::default());
    assert!(strict.is_err());
    let opts = SimOptions {
        best_effort: true,
        ..Default::default()
    };
    let r = simulate(&car, &cycle, &mut ps, &t, &opts).unwrap();
    assert!(r.unmet_energy_j > 0.0);
    assert!(r.fallbacks.get("unmet").copied().unwrap_or(0) > 0);
    assert!(r.points.iter().all(|p| p.fuel_g_s.is_finite()));
}

#[test]
fn trajectory_csv_has_the_optimisers_columns_and_marks_fallbacks() {
    let t = common::model_v();
    let r = run(
        &mut PowerSplit::default(),
        "nedc",
        &t,
        &SimOptions::default(),
    );
    let csv = trajectory_csv(&r);
    let mut lines = csv.lines();
    let head = lines.next().unwrap();
    assert!(head.starts_with("time_s,speed_m_s,wheel_w,gear,clutch,mode,"));
    assert!(head.ends_with(",soc,friction_brake_w,intended_mode,fallback"));
    assert_eq!(csv.lines().count(), r.points.len() + 1);
    let cols = head.split(',').count();
    assert!(csv.lines().all(|l| l.split(',').count() == cols));
    assert!(r.fallback_steps > 0);
    assert!(csv.contains("!soc_window,"));
}

#[test]
fn a_cvt_hybrid_is_simulated_on_its_optimal_line() {
    let car = drivetrain::Powertrain::assemble(
        drivetrain::VehicleFile::resolve("civic_ima_cvt").unwrap(),
    )
    .unwrap();
    let t = common::model_v();
    let r = simulate(
        &car,
        &common::cycle("nedc"),
        &mut TorqueSplit::default(),
        &t,
        &SimOptions::default(),
    )
    .unwrap();
    assert!(r
        .points
        .iter()
        .all(|p| p.fuel_g_s.is_finite() && p.gear == 0));
    assert!(
        r.fuel_l_per_100km > 3.0 && r.fuel_l_per_100km < 7.0,
        "{}",
        r.fuel_l_per_100km
    );
}

#[test]
fn a_conventional_car_is_refused() {
    let car =
        drivetrain::Powertrain::assemble(drivetrain::VehicleFile::resolve("jazz_1.4_mt").unwrap())
            .unwrap();
    let e = simulate(
        &car,
        &common::cycle("nedc"),
        &mut PowerSplit::default(),
        &common::model_v(),
        &SimOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, rules::RulesError::NotHybrid(_)), "{e}");
}
