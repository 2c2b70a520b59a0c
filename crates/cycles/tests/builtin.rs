//! The EPA cycles, FTP-75's assembly, lookup by name or path, and the cycle operations.

use approx::assert_relative_eq;
use cycles::{
    builtin_names, builtin_summaries, by_name, format_summaries, ftp75_with_soak, resolve,
    CycleError, Phase, FTP_SOAK_S,
};

#[test]
fn udds_and_hwfet() {
    let udds = by_name("udds").unwrap();
    assert_eq!((udds.name.as_str(), udds.n_steps()), ("udds", 1369));
    assert_relative_eq!(udds.distance_m(), 11_990.0, max_relative = 0.001);
    assert!(udds.gear.is_none());
    let hwfet = by_name("hwfet").unwrap();
    assert_eq!(hwfet.n_steps(), 765);
    assert_relative_eq!(hwfet.distance_m(), 16_510.0, max_relative = 0.001);
    assert_relative_eq!(hwfet.summary().max_speed_kmh, 96.4, max_relative = 0.001);
}

#[test]
fn ftp75_drives_udds_then_its_first_505_s() {
    let ftp = by_name("ftp75").unwrap();
    let udds = by_name("udds").unwrap();
    assert_eq!(ftp.n_steps(), 1874);
    assert_relative_eq!(ftp.duration_s(), 1874.0);
    assert_relative_eq!(ftp.distance_m(), 17_770.0, max_relative = 0.005);
    assert_relative_eq!(ftp.soak_s, FTP_SOAK_S);
    let spans: Vec<_> = ftp
        .phases
        .iter()
        .map(|p| (p.name.as_str(), p.start_step, p.end_step))
        .collect();
    assert_eq!(
        spans,
        [
            ("ftp_transient_cold", 0, 505),
            ("ftp_stabilized", 505, 1369),
            ("ftp_transient_hot", 1369, 1874)
        ]
    );
    let cold = ftp.slice(ftp.phase("ftp_transient_cold").unwrap());
    let hot = ftp.slice(ftp.phase("ftp_transient_hot").unwrap());
    assert_eq!(cold.speed_m_s, hot.speed_m_s);
    assert_eq!(&ftp.speed_m_s[..=1369], &udds.speed_m_s[..]);
}

#[test]
fn ftp75_with_soak_stands_still_for_600_s() {
    let ftp = ftp75_with_soak().unwrap();
    assert_eq!(ftp.n_steps(), 1874 + 600);
    assert_eq!(ftp.soak_s, 0.0);
    assert_eq!(ftp.phase("soak"), Some(&Phase::new("soak", 1369, 1969)));
    assert_eq!(
        ftp.phase("ftp_transient_hot"),
        Some(&Phase::new("ftp_transient_hot", 1969, 2474))
    );
    assert!((1369..1969).all(|k| ftp.step(k).is_standstill()));
    assert_relative_eq!(
        ftp.distance_m(),
        by_name("ftp75").unwrap().distance_m(),
        max_relative = 1e-12
    );
}

#[test]
fn names_resolve_and_unknown_ones_are_refused() {
    assert_eq!(
        builtin_names(),
        ["nedc", "ece", "eudc", "udds", "ftp75", "hwfet", "us06", "wltc_3b"]
    );
    for name in builtin_names() {
        assert_eq!(&resolve(name).unwrap().name, name);
    }
    assert_eq!(by_name("FTP-75").unwrap().name, "ftp75");
    let err = resolve("no_such_cycle.csv").unwrap_err();
    assert!(matches!(err, CycleError::UnknownCycle { .. }));
    assert!(err.to_string().contains("no_such_cycle.csv"), "{err}");
    assert!(err.to_string().contains("nedc, ece"), "{err}");
    let wltc = concat!(env!("CARGO_MANIFEST_DIR"), "/data/wltc_3b.csv");
    assert_eq!(resolve(wltc).unwrap().n_steps(), 1800);
    assert_eq!(by_name("WLTC-3b").unwrap().name, "wltc_3b");
}

#[test]
fn us06_and_wltc_3b() {
    // SOURCES.md of the traces: 600 s / 12.89 km / 129.2 km/h and 1800 s / 23.27 km / 131.3 km/h.
    let us06 = by_name("us06").unwrap();
    assert_eq!((us06.name.as_str(), us06.n_steps()), ("us06", 600));
    assert_relative_eq!(us06.distance_m(), 12_890.0, max_relative = 0.001);
    assert_relative_eq!(us06.summary().max_speed_kmh, 129.2, max_relative = 0.001);
    let wltc = by_name("wltc_3b").unwrap();
    assert_eq!((wltc.name.as_str(), wltc.n_steps()), ("wltc_3b", 1800));
    assert_relative_eq!(wltc.distance_m(), 23_270.0, max_relative = 0.001);
    assert_relative_eq!(wltc.summary().max_speed_kmh, 131.3, max_relative = 0.001);
    assert!(us06.gear.is_none() && wltc.gear.is_none());
}

/// The shipped traces are the shared ones: bytes for the two copied as they are, speeds and
/// grades for UDDS and HWFET (shipped from fastsim-core 3.1.0, whose columns are named
/// differently). Skips without `../shared`.
#[test]
fn shipped_traces_equal_the_shared_ones() {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    for name in ["us06", "wltc_3b"] {
        let Some(shared) = test_support::shared(&format!("cycles/{name}.csv")) else {
            return;
        };
        let ours = std::fs::read(data.join(format!("{name}.csv"))).unwrap();
        assert_eq!(ours, std::fs::read(shared).unwrap(), "{name}.csv");
    }
    for name in ["udds", "hwfet"] {
        let Some(shared) = test_support::shared(&format!("cycles/{name}.csv")) else {
            return;
        };
        let theirs = cycles::load(&shared, &cycles::LoadOptions::default()).unwrap();
        let ours = by_name(name).unwrap();
        assert_eq!(ours.speed_m_s, theirs.speed_m_s, "{name}");
        assert_eq!(ours.grade, theirs.grade, "{name}");
    }
}

#[test]
fn listing_and_its_json() {
    let summaries = builtin_summaries().unwrap();
    assert_eq!(summaries.len(), builtin_names().len());
    let json: serde_json::Value = serde_json::to_value(&summaries).unwrap();
    let first = json[0].as_object().unwrap();
    let mut keys: Vec<_> = first.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "distance_km",
            "duration_s",
            "idle_share",
            "max_speed_kmh",
            "name"
        ]
    );
    assert_eq!(json[0]["name"], "nedc");
    assert_eq!(json[0]["duration_s"], 1180.0);
    let table = format_summaries(&summaries);
    println!("{table}");
    assert_eq!(table.lines().count(), 1 + builtin_names().len());
    assert!(
        table.lines().nth(5).unwrap().starts_with("ftp75 "),
        "{table}"
    );
}

#[test]
fn repeat_renames_phases_and_adds_up() {
    let nedc = by_name("nedc").unwrap();
    let three = nedc.repeat(3);
    assert_eq!(three.n_steps(), 3 * 1180);
    assert_relative_eq!(
        three.distance_m(),
        3.0 * nedc.distance_m(),
        max_relative = 1e-12
    );
    let names: Vec<_> = three.phases.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["ece", "eudc", "ece#2", "eudc#2", "ece#3", "eudc#3"]);
    assert_eq!(
        three.phase("eudc#3"),
        Some(&Phase::new("eudc#3", 2 * 1180 + 780, 3 * 1180))
    );
    assert_eq!(three.gear.as_ref().unwrap().len(), 3 * 1180);
    assert_eq!(
        three.slice(three.phase("ece#2").unwrap()).speed_m_s,
        by_name("ece").unwrap().speed_m_s
    );
    assert_eq!(nedc.repeat(0), nedc.repeat(1));
    let ftp = by_name("ftp75").unwrap().repeat(2);
    assert_relative_eq!(ftp.soak_s, 2.0 * FTP_SOAK_S);
}

#[test]
fn slice_clips_to_the_cycle() {
    let nedc = by_name("nedc").unwrap();
    let tail = nedc.slice(&Phase::new("tail", 1100, 5000));
    assert_eq!(tail.n_steps(), 80);
    assert_eq!(tail.phases, [Phase::new("eudc", 0, 80)]);
    assert_eq!(nedc.slice(&Phase::new("none", 9000, 9999)).n_steps(), 0);
}

#[test]
fn steps_and_gear_validation() {
    let nedc = by_name("nedc").unwrap();
    let s = nedc.step(11); // first step of 0 -> 15 km/h in 4 s
    assert_relative_eq!(s.accel_m_s2, 15.0 / 3.6 / 4.0, epsilon = 1e-12);
    assert_relative_eq!(s.speed_m_s, 15.0 / 3.6 / 8.0, epsilon = 1e-12);
    assert_relative_eq!(s.distance_m, s.speed_m_s);
    assert_eq!(s.gear, Some(1));
    assert!(nedc.validate_gears(5).is_ok());
    let err = nedc.validate_gears(4).unwrap_err();
    assert!(matches!(
        err,
        CycleError::GearOutOfRange {
            gear: 5,
            n_gears: 4,
            ..
        }
    ));
    // EUDC's first step in 5th: 780 + 20 + 5 + 2 + 9 + 2 + 8 + 2 + 13.
    assert_eq!(
        err.to_string(),
        "cycle 'nedc' step 841: gear 5 is outside the 4-speed gearbox (gears 0 to 4, 0 = neutral)"
    );
}

#[test]
fn cycles_round_trip_through_json() {
    let ftp = by_name("ftp75").unwrap();
    let text = serde_json::to_string(&ftp).unwrap();
    let back: cycles::Cycle = serde_json::from_str(&text).unwrap();
    assert_eq!(back, ftp);
    assert!(
        serde_json::from_str::<cycles::Cycle>(r#"{"name":"x","speed_m_s":[0,1,0],"extra":1}"#)
            .is_err()
    );
}
