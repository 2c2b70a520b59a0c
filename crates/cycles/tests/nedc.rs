//! The NEDC against the regulation's figures and its table of operations (SPEC §5).

use approx::assert_relative_eq;
use cycles::{by_name, Cycle, Phase, ECE15_STEPS};

/// The regulation's table, transcribed again here so a slip in the crate's copy shows:
/// (duration s, speed at the end km/h, gear; 0 = idle, "K" or "gc").
const ECE15: [(usize, f64, u8); 25] = [
    (11, 0.0, 0),
    (4, 15.0, 1),
    (8, 15.0, 1),
    (2, 10.0, 1),
    (3, 0.0, 0),
    (21, 0.0, 0),
    (5, 15.0, 1),
    (2, 15.0, 0),
    (5, 32.0, 2),
    (24, 32.0, 2),
    (8, 10.0, 2),
    (3, 0.0, 0),
    (21, 0.0, 0),
    (5, 15.0, 1),
    (2, 15.0, 0),
    (9, 35.0, 2),
    (2, 35.0, 0),
    (8, 50.0, 3),
    (12, 50.0, 3),
    (8, 35.0, 3),
    (13, 35.0, 3),
    (2, 35.0, 0),
    (7, 10.0, 2),
    (3, 0.0, 0),
    (7, 0.0, 0),
];

const EUDC: [(usize, f64, u8); 21] = [
    (20, 0.0, 0),
    (5, 15.0, 1),
    (2, 15.0, 0),
    (9, 35.0, 2),
    (2, 35.0, 0),
    (8, 50.0, 3),
    (2, 50.0, 0),
    (13, 70.0, 4),
    (50, 70.0, 5),
    (8, 50.0, 4),
    (69, 50.0, 4),
    (13, 70.0, 4),
    (50, 70.0, 5),
    (35, 100.0, 5),
    (30, 100.0, 5),
    (20, 120.0, 5),
    (10, 120.0, 5),
    (16, 80.0, 5),
    (8, 50.0, 5),
    (10, 0.0, 0),
    (20, 0.0, 0),
];

fn nedc() -> Cycle {
    by_name("nedc").expect("nedc is built in")
}

fn first_ece() -> Cycle {
    nedc().slice(&Phase::new("ece15", 0, ECE15_STEPS))
}

fn gear_seconds(cycle: &Cycle, gear: u8) -> usize {
    cycle
        .gear
        .as_ref()
        .expect("NEDC prescribes gears")
        .iter()
        .filter(|&&g| g == gear)
        .count()
}

#[test]
fn duration_distance_and_top_speed() {
    let c = nedc();
    assert_eq!(c.n_steps(), 1180);
    assert_relative_eq!(c.duration_s(), 1180.0);
    assert_relative_eq!(c.distance_m(), 11_007.0, max_relative = 0.005);
    assert_relative_eq!(c.summary().max_speed_kmh, 120.0, max_relative = 1e-12);
    assert_eq!(c.soak_s, 0.0);
}

#[test]
fn ece_and_eudc_parts() {
    let ece = by_name("ece").unwrap();
    let eudc = by_name("eudc").unwrap();
    assert_eq!((ece.n_steps(), eudc.n_steps()), (780, 400));
    // Gear changes held at constant speed: 1.018 km per ECE-15 (regulation: 1.013 km).
    assert_relative_eq!(ece.distance_m(), 4.0 * 1018.33, max_relative = 1e-4);
    assert_relative_eq!(ece.distance_m(), 4.0 * 1013.0, max_relative = 0.006);
    assert_relative_eq!(eudc.distance_m(), 6955.0, max_relative = 1e-3);
    assert_relative_eq!(first_ece().distance_m(), 1018.33, max_relative = 1e-4);
    assert!(ece.gear.is_some() && eudc.gear.is_some());
    let c = nedc();
    assert_eq!(c.phase("ece"), Some(&Phase::new("ece", 0, 780)));
    assert_eq!(c.phase("eudc"), Some(&Phase::new("eudc", 780, 1180)));
    assert_relative_eq!(
        ece.distance_m() + eudc.distance_m(),
        c.distance_m(),
        max_relative = 1e-12
    );
}

#[test]
fn idle_time() {
    let standstill = |c: &Cycle| c.steps().filter(|s| s.is_standstill()).count();
    assert_eq!(standstill(&first_ece()), 60);
    assert_eq!(standstill(&by_name("eudc").unwrap()), 40);
    assert_eq!(standstill(&nedc()), 4 * 60 + 40);
    assert_relative_eq!(nedc().summary().idle_share, 280.0 / 1180.0);
}

#[test]
fn ece_gear_seconds() {
    let ece = first_ece();
    assert_eq!(gear_seconds(&ece, 1), 24);
    assert_eq!(gear_seconds(&ece, 2), 53);
    assert_eq!(gear_seconds(&ece, 3), 41);
    // Idle 60 s, clutch disengaged 9 s, gear changes 8 s.
    assert_eq!(gear_seconds(&ece, 0), 60 + 9 + 8);
}

/// Each operation ends at the table's speed and every one of its steps has the table's gear.
#[test]
fn every_operation_matches_the_table() {
    let c = nedc();
    let gears = c.gear.as_ref().unwrap();
    let ops = ECE15
        .iter()
        .cycle()
        .take(4 * ECE15.len())
        .chain(EUDC.iter());
    let mut k = 0;
    for (i, &(secs, end_kmh, gear)) in ops.enumerate() {
        assert!(
            gears[k..k + secs].iter().all(|&g| g == gear),
            "operation {i} at step {k}"
        );
        k += secs;
        assert_relative_eq!(c.speed_m_s[k] * 3.6, end_kmh, epsilon = 1e-9);
    }
    assert_eq!(k, 1180);
}

#[test]
fn gear_changes_hold_speed_and_drive_on_in_the_next_gear() {
    let c = nedc();
    // The ECE's second hill: 0->15 in 1st (steps 49..54), gc (54..56), 15->32 in 2nd.
    for k in 54..56 {
        let s = c.step(k);
        assert_eq!(s.gear, Some(0));
        assert_relative_eq!(s.speed_m_s * 3.6, 15.0, epsilon = 1e-9);
        assert_eq!(c.traction_gear(k), Some(2));
    }
    // Clutch disengaged while stopping from 10 km/h after 1st gear (steps 25..28).
    assert_eq!(c.traction_gear(26), Some(1));
    assert_eq!(c.traction_gear(5), None);
    assert_eq!(c.traction_gear(70), Some(2));
    assert_eq!(c.traction_gear(100), None);
    assert_eq!(c.traction_gear(94), Some(2)); // "K" after 2nd gear
}
