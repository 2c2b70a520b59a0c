//! The gear schedule: its default against the NEDC's prescribed gears, hysteresis, and
//! the rules a schedule must keep.

use cycles::{by_name, load_str, Cycle, CycleError, GearSchedule, LoadOptions};

/// A trace through the given speeds (km/h), one per second.
fn trace(kmh: &[f64]) -> Cycle {
    let rows: String = kmh
        .iter()
        .enumerate()
        .map(|(t, v)| format!("{t},{v}\n"))
        .collect();
    load_str(
        &format!("t,speed_kmh\n{rows}"),
        "synthetic.csv",
        &LoadOptions::default(),
    )
    .unwrap()
}

#[test]
fn default_is_a_documented_5_speed() {
    let s = GearSchedule::default();
    assert_eq!(s.n_gears(), 5);
    let kmh = |v: &[f64]| {
        v.iter()
            .map(|x| (x * 3.6 * 1e9).round() / 1e9)
            .collect::<Vec<_>>()
    };
    assert_eq!(kmh(s.upshift_m_s()), [16.0, 35.0, 51.0, 70.0]);
    assert_eq!(kmh(s.downshift_m_s()), [10.0, 25.0, 40.0, 55.0]);
}

#[test]
fn standstill_is_neutral_and_moving_is_geared() {
    let s = GearSchedule::default();
    for name in ["udds", "hwfet", "ftp75", "nedc"] {
        let c = by_name(name).unwrap();
        let gears = s.gears(&c);
        assert_eq!(gears.len(), c.n_steps());
        for (step, g) in c.steps().zip(&gears) {
            assert_eq!(step.is_standstill(), *g == 0, "{name} step {}", step.k);
            assert!(*g <= 5);
        }
        assert!(
            gears.contains(&5) || name == "udds",
            "{name} never reaches 5th"
        );
    }
}

#[test]
fn hysteresis_keeps_the_gear_near_a_threshold() {
    // Up to 39 km/h (3rd), then wobbling 33..37 km/h around the 35 km/h upshift speed.
    let mut kmh: Vec<f64> = (0..=13).map(|i| 3.0 * f64::from(i)).collect();
    kmh.extend((0..60).map(|i| if i % 4 < 2 { 33.0 } else { 37.0 }));
    let gears = GearSchedule::default().gears(&trace(&kmh));
    // Step 11 (33 -> 36 km/h) is the last in 2nd.
    assert!(gears[12..].iter().all(|&g| g == 3), "{gears:?}");
    let shifts = gears.windows(2).filter(|w| w[0] != w[1]).count();
    assert_eq!(shifts, 2, "{gears:?}"); // 1 -> 2 -> 3 only
                                        // Without a gap between the thresholds the same wobble would chatter.
    let tight =
        GearSchedule::new(vec![16.0 / 3.6, 35.0 / 3.6], vec![10.0 / 3.6, 34.9 / 3.6]).unwrap();
    let gears = tight.gears(&trace(&kmh));
    assert!(gears.windows(2).filter(|w| w[0] != w[1]).count() > 20);
}

#[test]
fn speed_jumps_shift_several_gears_at_once() {
    let s = GearSchedule::default();
    let opts = LoadOptions {
        allow_implausible_accel: true,
        ..LoadOptions::default()
    };
    let c = load_str(
        "t,speed_kmh\n0,0\n1,0\n2,80\n3,80\n4,20\n",
        "jump.csv",
        &opts,
    )
    .unwrap();
    // 80 -> 20 km/h averages 50 km/h: below 5th's 55 km/h, not below 4th's 40 km/h.
    assert_eq!(s.gears(&c), [0, 3, 5, 4]);
}

/// On the NEDC's driven steps with a gear engaged the schedule is never more than one gear
/// off the regulation, and matches it on almost all of them.
#[test]
fn default_reproduces_the_nedc_gears() {
    let nedc = by_name("nedc").unwrap();
    let chosen = GearSchedule::default().gears(&nedc);
    let prescribed = nedc.gear.as_ref().unwrap();
    let engaged: Vec<usize> = (0..nedc.n_steps()).filter(|&k| prescribed[k] > 0).collect();
    let off_by_more = engaged
        .iter()
        .filter(|&&k| chosen[k].abs_diff(prescribed[k]) > 1)
        .count();
    let exact = engaged
        .iter()
        .filter(|&&k| chosen[k] == prescribed[k])
        .count();
    println!(
        "NEDC: {exact} of {} engaged steps in the prescribed gear",
        engaged.len()
    );
    assert_eq!(off_by_more, 0);
    assert!(
        exact as f64 >= 0.95 * engaged.len() as f64,
        "{exact} of {}",
        engaged.len()
    );
}

#[test]
fn traces_without_gears_get_them_and_keep_prescribed_ones() {
    let s = GearSchedule::default();
    for name in ["udds", "hwfet", "ftp75"] {
        let c = by_name(name).unwrap().with_gears(&s);
        assert!(c.validate_gears(5).is_ok());
        for step in c.steps() {
            assert_eq!(
                c.traction_gear(step.k).is_some(),
                !step.is_standstill(),
                "{name} step {}",
                step.k
            );
        }
    }
    let nedc = by_name("nedc").unwrap();
    assert_eq!(nedc.with_gears(&s).gear, nedc.gear);
}

#[test]
fn schedules_must_be_consistent() {
    let bad = |up: Vec<f64>, down: Vec<f64>| match GearSchedule::new(up, down) {
        Err(CycleError::InvalidSchedule { rule }) => rule,
        other => panic!("accepted: {other:?}"),
    };
    assert!(bad(vec![5.0, 10.0], vec![3.0]).contains("2 upshift and 1 downshift"));
    assert!(bad(vec![5.0, 10.0], vec![6.0, 8.0])
        .contains("downshift 2->1 at 6 m/s is not below upshift 1->2 at 5 m/s"));
    assert!(bad(vec![10.0, 5.0], vec![3.0, 4.0]).contains("upshift speeds must rise"));
    assert!(bad(vec![5.0, 10.0], vec![4.0, 3.0]).contains("downshift speeds must rise"));
    assert!(bad(vec![f64::NAN], vec![1.0]).contains("finite"));
    assert!(bad(vec![5.0], vec![-1.0]).contains("at least 0"));
    let json = r#"{"upshift_m_s": [5, 10], "downshift_m_s": [6, 8]}"#;
    let err = serde_json::from_str::<GearSchedule>(json).unwrap_err();
    assert!(err.to_string().contains("not below upshift"), "{err}");
    let default = GearSchedule::default();
    let back: GearSchedule =
        serde_json::from_str(&serde_json::to_string(&default).unwrap()).unwrap();
    assert_eq!(back.n_gears(), 5);
}
