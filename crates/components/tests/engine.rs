//! Engine maps: exact on breakpoints, linear between, limits as errors, the OOL, Willans trends.

mod common;

use approx::assert_relative_eq;
use common::advisor;
use components::{Engine, EngineLimit, EngineMap, WillansEngine};
use serde_json::Value;

fn map_of(v: Value) -> EngineMap {
    let e: Box<dyn Engine> = serde_json::from_value(v).expect("engine parses");
    e.map().expect("engine is valid")
}

/// Checks the map against the table it was loaded from: exact at every breakpoint at or
/// below WOT, an error above it, and linear between neighbouring breakpoints.
fn check_against_table(m: &EngineMap, ws: &[f64], ts: &[f64], fuel: &[Vec<f64>], wot: &[f64]) {
    let mut inside = 0;
    for (i, w) in ws.iter().enumerate() {
        assert_relative_eq!(m.max_torque_nm(*w).unwrap(), wot[i]);
        for (j, t) in ts.iter().enumerate() {
            if *t <= wot[i] {
                assert_eq!(m.fuel_rate_g_s(*w, *t).unwrap(), fuel[i][j], "({i}, {j})");
                inside += 1;
            } else {
                assert!(
                    matches!(m.fuel_rate_g_s(*w, *t), Err(EngineLimit::AboveWot { .. })),
                    "({i}, {j}) above WOT must not be clamped"
                );
            }
        }
    }
    assert!(inside >= 4);
    for i in 0..ws.len() - 1 {
        for j in 0..ts.len() - 1 {
            let wot_lo = wot[i].min(wot[i + 1]);
            if ts[j + 1] > wot_lo {
                continue;
            }
            let (w0, w1, t0, t1) = (ws[i], ws[i + 1], ts[j], ts[j + 1]);
            let f = |w, t| m.fuel_rate_g_s(w, t).unwrap();
            // Along torque at a breakpoint speed, along speed at a breakpoint torque.
            let tq = 0.75 * t0 + 0.25 * t1;
            let wq = 0.25 * w0 + 0.75 * w1;
            let tol = 1e-12 * fuel[i + 1][j + 1].max(1.0);
            assert_relative_eq!(
                f(w0, tq),
                0.75 * fuel[i][j] + 0.25 * fuel[i][j + 1],
                epsilon = tol
            );
            assert_relative_eq!(
                f(wq, t0),
                0.25 * fuel[i][j] + 0.75 * fuel[i + 1][j],
                epsilon = tol
            );
            // At a cell centre the mean of the four corners.
            let corners = fuel[i][j] + fuel[i][j + 1] + fuel[i + 1][j] + fuel[i + 1][j + 1];
            assert_relative_eq!(
                f(0.5 * (w0 + w1), 0.5 * (t0 + t1)),
                corners / 4.0,
                epsilon = tol
            );
        }
    }
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn small_tabulated_engine_interpolates_exactly() {
    let v = common::small_engine();
    let m = map_of(v.clone());
    let fuel: Vec<Vec<f64>> = v["fuel_map_g_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(f64s)
        .collect();
    check_against_table(
        &m,
        &f64s(&v["speed_breakpoints_rad_s"]),
        &f64s(&v["torque_breakpoints_nm"]),
        &fuel,
        &f64s(&v["wot_torque_nm"]),
    );
    // Idle fuel defaults to the map at zero torque and idle speed.
    assert_eq!(m.idle_fuel_g_s, fuel[0][0]);
    // Cylinder idling scales the drag curve.
    assert_relative_eq!(m.drag_torque_nm(200.0, false), 8.0);
    assert_relative_eq!(m.drag_torque_nm(200.0, true), 8.0 * 0.6);
    assert_relative_eq!(m.drag_torque_nm(250.0, false), 10.0);
}

#[test]
fn points_outside_the_map_are_errors_not_clamped() {
    let m = map_of(common::small_engine());
    match m.fuel_rate_g_s(150.0, 95.0) {
        Err(EngineLimit::AboveWot {
            torque_nm, wot_nm, ..
        }) => {
            assert_eq!(torque_nm, 95.0);
            assert_relative_eq!(wot_nm, 90.0);
        }
        other => panic!("expected AboveWot, got {other:?}"),
    }
    let msg = m.fuel_rate_g_s(150.0, 95.0).unwrap_err().to_string();
    assert!(
        msg.contains("95.0 N·m") && msg.contains("WOT 90.0 N·m"),
        "{msg}"
    );
    assert!(matches!(
        m.fuel_rate_g_s(99.0, 10.0),
        Err(EngineLimit::SpeedBelow { .. })
    ));
    assert!(matches!(
        m.fuel_rate_g_s(301.0, 10.0),
        Err(EngineLimit::SpeedAbove { .. })
    ));
    assert!(matches!(
        m.fuel_rate_g_s(f64::NAN, 10.0),
        Err(EngineLimit::SpeedBelow { .. })
    ));
    assert!(matches!(
        m.fuel_rate_g_s(150.0, -1.0),
        Err(EngineLimit::OutsideMap { .. })
    ));
    assert!(m.max_torque_nm(400.0).is_err());
}

#[test]
fn efficiency_and_bsfc_follow_eq_2_4() {
    let m = map_of(common::small_engine());
    let (w, t) = (180.0, 40.0);
    let f = m.fuel_rate_g_s(w, t).unwrap();
    let eta = m.efficiency(w, t).unwrap();
    assert_relative_eq!(eta * f * m.lhv_j_g, w * t, max_relative = 1e-12);
    assert_relative_eq!(
        m.bsfc_g_kwh(w, t).unwrap() * eta * m.lhv_j_g,
        3.6e6,
        max_relative = 1e-12
    );
}

#[test]
fn advisor_insight_map_swaps_in_through_json() {
    let fc = advisor::insight_engine(false);
    // Without a zero-torque column the idle fuel must be given: a clear error, not a guess.
    let e: Box<dyn Engine> = serde_json::from_value(fc.clone()).unwrap();
    let err = e.validate().expect_err("no idle fuel");
    assert_eq!(err.path, "idle_fuel_g_s");
    let m = map_of(advisor::insight_engine(true));
    let ws = advisor::nums(&fc, "speed_breakpoints_rad_s");
    let ts = advisor::nums(&fc, "torque_breakpoints_nm");
    check_against_table(
        &m,
        &ws,
        &ts,
        &advisor::table(&fc, "fuel_map_g_s"),
        &advisor::nums(&fc, "wot_torque_nm"),
    );
    assert_relative_eq!(m.lhv_j_g, fc["lhv_j_g"].as_f64().unwrap());
    // Below the map's lowest torque is outside the map (no zero-torque column).
    assert!(matches!(
        m.fuel_rate_g_s(ws[3], 0.5 * ts[0]),
        Err(EngineLimit::OutsideMap { .. })
    ));
    // Peak brake efficiency on the breakpoints is plausible for an SI engine.
    let best = ws
        .iter()
        .flat_map(|w| ts.iter().map(move |t| (*w, *t)))
        .filter_map(|(w, t)| m.efficiency(w, t).ok())
        .fold(0.0, f64::max);
    assert!(best > 0.3 && best < 0.45, "{best}");
    check_ool(&m);
}

/// OOL: fuel never falls as power rises, each point is on the map, no cheaper speed exists.
fn check_ool(m: &EngineMap) {
    let ool = m.ool(60, 80);
    assert!(ool.points().len() >= 30, "{} points", ool.points().len());
    for pair in ool.points().windows(2) {
        assert!(pair[1].power_w > pair[0].power_w);
        assert!(pair[1].fuel_g_s >= pair[0].fuel_g_s, "{pair:?}");
    }
    for p in ool.points() {
        assert_relative_eq!(
            m.fuel_rate_g_s(p.speed_rad_s, p.torque_nm).unwrap(),
            p.fuel_g_s
        );
        assert_relative_eq!(p.speed_rad_s * p.torque_nm, p.power_w, max_relative = 1e-12);
        for k in 0..=20 {
            let w = m.min_speed_rad_s()
                + (m.max_speed_rad_s() - m.min_speed_rad_s()) * f64::from(k) / 20.0;
            if let Ok(f) = m.fuel_rate_g_s(w, p.power_w / w) {
                assert!(
                    f >= p.fuel_g_s * (1.0 - 0.05),
                    "{w} rad/s beats the OOL at {p:?}"
                );
            }
        }
        let w = ool.speed_for_power(p.power_w);
        assert_relative_eq!(w, p.speed_rad_s, max_relative = 1e-12);
    }
}

fn civic_willans() -> (WillansEngine, EngineMap) {
    let mut v = common::preset("civic_ima_mt")["engine"].clone();
    let m = map_of(v.clone());
    v.as_object_mut().unwrap().remove("type");
    (serde_json::from_value(v).unwrap(), m)
}

#[test]
fn willans_engine_meets_its_rated_figures() {
    let (e, m) = civic_willans();
    assert_relative_eq!(e.wot_torque_nm(e.max_torque_speed_rad_s), e.max_torque_nm);
    assert_relative_eq!(
        e.wot_torque_nm(e.max_power_speed_rad_s) * e.max_power_speed_rad_s,
        e.max_power_w,
        max_relative = 1e-12
    );
    assert_relative_eq!(m.max_power_w(), e.max_power_w, max_relative = 0.01);
    assert_relative_eq!(
        m.max_torque_nm(e.min_speed_rad_s).unwrap(),
        e.max_torque_nm * e.min_speed_torque_fraction,
        max_relative = 1e-9
    );
    // A larger engine of the same design has proportionally more torque.
    let mut big = e.clone();
    big.reference_displacement_l = Some(e.displacement_l);
    big.displacement_l = e.displacement_l * 1.2;
    assert_relative_eq!(
        big.wot_torque_nm(300.0),
        1.2 * e.wot_torque_nm(300.0),
        max_relative = 1e-12
    );
}

#[test]
fn willans_trends() {
    let (e, m) = civic_willans();
    for k in 0..10 {
        let w = m.min_speed_rad_s() + 60.0 * f64::from(k);
        // More torque always costs more fuel; brake efficiency stays under indicated.
        let mut last = 0.0;
        for j in 0..=10 {
            let t = m.max_torque_nm(w).unwrap() * f64::from(j) / 10.0;
            let f = m.fuel_rate_g_s(w, t).unwrap();
            assert!(f > last, "{w} rad/s, {t} N·m");
            last = f;
            let eta = m.efficiency(w, t).unwrap();
            assert!((0.0..e.indicated_efficiency).contains(&eta), "{eta}");
        }
        // Drag resists, cylinder idling lowers it, and it grows with speed.
        let (drag, cis) = (m.drag_torque_nm(w, false), m.drag_torque_nm(w, true));
        assert!(drag > 0.0 && cis < drag && cis > 0.0);
        assert!(m.drag_torque_nm(w + 50.0, false) > drag);
    }
    assert_relative_eq!(m.idle_fuel_g_s, e.fuel_g_s(e.idle_speed_rad_s, 0.0));
    check_ool(&m);
}

#[test]
fn below_the_map_the_willans_line_continues_each_row_to_zero_torque() {
    let mut fc = advisor::insight_engine(true);
    let ws = advisor::nums(&fc, "speed_breakpoints_rad_s");
    let ts = advisor::nums(&fc, "torque_breakpoints_nm");
    let fuel = advisor::table(&fc, "fuel_map_g_s");
    fc["fuel_below_map"] = "extrapolated".into();
    let m = map_of(fc.clone());
    for (i, w) in ws.iter().enumerate() {
        let slope = (fuel[i][1] - fuel[i][0]) / (ts[1] - ts[0]);
        let zero = (fuel[i][0] - slope * ts[0]).max(0.0);
        assert_relative_eq!(m.fuel_rate_g_s(*w, 0.0).unwrap(), zero, epsilon = 1e-12);
        // Halfway down: on the line where it stays above zero, the chord to zero otherwise.
        let half = m.fuel_rate_g_s(*w, 0.5 * ts[0]).unwrap();
        assert_relative_eq!(half, 0.5 * (zero + fuel[i][0]), epsilon = 1e-12);
        assert!(half >= 0.0 && half <= fuel[i][0] + 1e-12);
        // The measured cells are unchanged.
        for (j, t) in ts.iter().enumerate() {
            if m.fuel_rate_g_s(*w, *t).is_ok() {
                assert_eq!(m.fuel_rate_g_s(*w, *t).unwrap(), fuel[i][j]);
            }
        }
    }
    // The default keeps the map as given: below it nothing runs.
    fc["fuel_below_map"] = "as_given".into();
    assert!(matches!(
        map_of(fc).fuel_rate_g_s(ws[3], 0.5 * ts[0]),
        Err(EngineLimit::OutsideMap { .. })
    ));
}
