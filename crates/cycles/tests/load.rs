//! Loading user traces: the shipped WLTC file (with its BOM), accepted formats, and one test per
//! class of bad input, each checking the error names file, line and rule.

use std::path::PathBuf;

use approx::assert_relative_eq;
use cycles::{load, CycleError, LoadOptions, SpeedUnit};

/// Writes `text` to a fresh file under Cargo's per-target temp dir.
fn file(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cycles-load");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn load_default(name: &str, text: &str) -> Result<cycles::Cycle, CycleError> {
    load(&file(name, text), &LoadOptions::default())
}

/// Loads and expects an error whose message starts with the file's path and the location.
fn error(name: &str, text: &str, opts: &LoadOptions) -> (CycleError, String) {
    let path = file(name, text);
    let err = load(&path, opts).expect_err("the trace is bad");
    let msg = err.to_string();
    assert!(msg.starts_with(&path.display().to_string()), "{msg}");
    (err, msg)
}

#[test]
fn wltc_class_3b_with_byte_order_mark() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/wltc_3b.csv");
    let bytes = std::fs::read(&path).unwrap();
    assert!(
        bytes.starts_with(b"\xEF\xBB\xBF"),
        "the test is meant to read a BOM"
    );
    let c = load(&path, &LoadOptions::default()).unwrap();
    assert_eq!(c.name, "wltc_3b");
    println!("{}", cycles::format_summaries(&[c.summary()]));
    assert_eq!(c.n_steps(), 1800);
    assert_relative_eq!(c.distance_m(), 23_270.0, max_relative = 0.005);
    assert_relative_eq!(c.summary().max_speed_kmh, 131.3, max_relative = 0.001);
}

#[test]
fn crlf_blank_lines_units_gear_and_grade() {
    let text = "t,speed_kmh,gear,grade_percent,note\r\n0,0,0,0,a\r\n1,3.6,1,1,b\r\n2,7.2,1,3,c\r\n3,7.2,2,1,d\r\n\r\n\r\n";
    let c = load_default("kmh.csv", text).unwrap();
    assert_eq!(c.n_steps(), 3);
    assert_relative_eq!(c.speed_m_s[..], [0.0, 1.0, 2.0, 2.0][..], epsilon = 1e-12);
    assert_eq!(c.gear, Some(vec![0, 1, 1]));
    assert_relative_eq!(c.grade[..], [0.005, 0.02, 0.02][..], epsilon = 1e-12);
    assert_relative_eq!(c.distance_m(), 0.5 + 1.5 + 2.0, epsilon = 1e-12);

    let c = load_default("mph.csv", "time,speed_mph\n0,0\n1,1\n2,0\n").unwrap();
    assert_relative_eq!(c.speed_m_s[1], 0.44704, epsilon = 1e-12);
    let c = load_default(
        "semi.csv",
        "# a comment\nTime [s];Speed [km/h]\n10;36\n11;36\n12;36\n",
    )
    .unwrap();
    assert_relative_eq!(c.speed_m_s[..], [10.0, 10.0, 10.0][..], epsilon = 1e-12);
}

#[test]
fn explicit_unit_names_a_bare_speed_column_and_overrides_the_header() {
    let opts = LoadOptions {
        speed_unit: Some(SpeedUnit::KilometresPerHour),
        ..LoadOptions::default()
    };
    let c = load(&file("bare.csv", "time,speed\n0,0\n1,3.6\n2,0\n"), &opts).unwrap();
    assert_relative_eq!(c.speed_m_s[1], 1.0, epsilon = 1e-12);
    let c = load(
        &file("override.csv", "time,speed_m_s\n0,0\n1,3.6\n2,0\n"),
        &opts,
    )
    .unwrap();
    assert_relative_eq!(c.speed_m_s[1], 1.0, epsilon = 1e-12);
    let (err, msg) = error(
        "bare2.csv",
        "time,speed\n0,0\n1,3.6\n2,0\n",
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::NoSpeedUnit { .. }));
    assert!(
        msg.contains("line 1: speed column 'speed' names no unit"),
        "{msg}"
    );
}

#[test]
fn uneven_time_steps_are_resampled_linearly() {
    // v = 2 t, sampled unevenly from t = 5 s: the 1 s samples are 2 k after shifting to 0.
    let c = load_default(
        "uneven.csv",
        "time,speed_m_s,gear\n5,0,1\n5.5,1,1\n7,4,2\n8.5,7,3\n9,8,3\n9.7,9.4,4\n",
    )
    .unwrap();
    assert_eq!(c.n_steps(), 4);
    assert_relative_eq!(
        c.speed_m_s[..],
        [0.0, 2.0, 4.0, 6.0, 8.0][..],
        epsilon = 1e-12
    );
    assert_eq!(c.gear, Some(vec![1, 1, 2, 2]));
    // Tenths of a second summed in floating point still land on whole seconds.
    let rows: String = (0..=30)
        .map(|i| format!("{},{}\n", f64::from(i) * 0.1, f64::from(i) * 0.1))
        .collect();
    let c = load_default("tenths.csv", &format!("t,speed_m_s\n{rows}")).unwrap();
    assert_relative_eq!(c.speed_m_s[..], [0.0, 1.0, 2.0, 3.0][..], epsilon = 1e-9);
}

#[test]
fn json_columns_rows_and_whole_cycles() {
    let c = load_default(
        "cols.json",
        r#"{"name": "mine", "time": [0, 1, 2], "speed_kmh": [0, 3.6, 0]}"#,
    )
    .unwrap();
    assert_eq!(c.name, "mine");
    assert_relative_eq!(c.speed_m_s[1], 1.0, epsilon = 1e-12);
    let c = load_default(
        "rows.json",
        r#"[{"t": 0, "cycMps": 0}, {"t": 1, "cycMps": 1}, {"t": 2, "cycMps": 0}]"#,
    )
    .unwrap();
    assert_eq!((c.name.as_str(), c.n_steps()), ("rows", 2));
    let nedc = cycles::by_name("nedc").unwrap();
    let c = load_default("nedc_copy.json", &serde_json::to_string(&nedc).unwrap()).unwrap();
    // serde_json's default float parsing may land one ulp off.
    assert_relative_eq!(c.speed_m_s[..], nedc.speed_m_s[..], max_relative = 1e-15);
    assert!(c.gear == nedc.gear && c.phases == nedc.phases && c.name == nedc.name);
    // Sniffed when the extension says nothing.
    assert_eq!(
        load_default(
            "cols.trace",
            r#"{"time": [0, 1, 2], "speed_m_s": [0, 1, 0]}"#
        )
        .unwrap()
        .n_steps(),
        2
    );
}

#[test]
fn time_must_increase() {
    let (err, msg) = error(
        "udds_bad.csv",
        "t,speed_m_s\n0,0\n1,1\n2,1\n3,1\n2,0\n",
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::TimeNotIncreasing { .. }));
    assert!(
        msg.ends_with(
            "udds_bad.csv line 6: time 2 s is not after the previous 3 s (time must increase)"
        ),
        "{msg}"
    );
    let (_, msg) = error(
        "same.csv",
        "t,speed_m_s\n0,0\n1,1\n1,1\n3,0\n",
        &LoadOptions::default(),
    );
    assert!(
        msg.contains("same.csv line 4: time 1 s is not after the previous 1 s"),
        "{msg}"
    );
}

#[test]
fn speed_must_be_finite_and_not_negative() {
    let (err, msg) = error(
        "neg.csv",
        "t,speed_kmh\n0,0\n1,-3\n2,0\n",
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::NegativeSpeed { .. }));
    assert!(
        msg.contains("neg.csv line 3: speed -3 km/h is negative"),
        "{msg}"
    );
    for bad in ["NaN", "inf"] {
        let (err, msg) = error(
            "nan.csv",
            &format!("t,speed_kmh\n0,0\n1,{bad}\n2,0\n"),
            &LoadOptions::default(),
        );
        assert!(matches!(err, CycleError::NonFinite { .. }), "{msg}");
        assert!(msg.contains("nan.csv line 3: speed_kmh is"), "{msg}");
    }
}

#[test]
fn missing_columns_and_values() {
    let (err, msg) = error(
        "notime.csv",
        "secs_since,speed_m_s\n0,0\n1,1\n2,0\n",
        &LoadOptions::default(),
    );
    assert!(matches!(
        err,
        CycleError::MissingColumn { what: "time", .. }
    ));
    assert!(
        msg.contains("notime.csv line 1: no time column (expected one of"),
        "{msg}"
    );
    assert!(msg.contains("found secs_since, speed_m_s"), "{msg}");
    let (err, _) = error(
        "nospeed.json",
        r#"{"time": [0, 1, 2], "power": [0, 1, 0]}"#,
        &LoadOptions::default(),
    );
    assert!(matches!(
        err,
        CycleError::MissingColumn { what: "speed", .. }
    ));
    let (err, msg) = error(
        "hole.csv",
        "t,speed_m_s\n0,0\n1,\n2,0\n",
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::MissingValue { .. }));
    assert!(
        msg.contains("hole.csv line 3: no value in column 'speed_m_s'"),
        "{msg}"
    );
    let (_, msg) = error(
        "short_col.json",
        r#"{"time": [0, 1, 2], "speed_m_s": [0, 1]}"#,
        &LoadOptions::default(),
    );
    assert!(
        msg.contains("short_col.json element 2: no value in column 'speed_m_s'"),
        "{msg}"
    );
}

#[test]
fn numbers_must_parse() {
    let (err, msg) = error(
        "text.csv",
        "t,speed_m_s\n0,0\n1,fast\n2,0\n",
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::BadNumber { .. }));
    assert!(
        msg.contains("text.csv line 3: 'fast' in column 'speed_m_s' is not a number"),
        "{msg}"
    );
    let (err, msg) = error(
        "syntax.json",
        "{\"time\": [0, 1,\n 2,, 3]}",
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::Syntax { .. }));
    assert!(msg.contains("syntax.json line 2:"), "{msg}");
}

#[test]
fn traces_shorter_than_2_s_are_refused() {
    let (err, msg) = error(
        "short.csv",
        "t,speed_m_s\n0,0\n1.5,1\n",
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::TooShort { .. }));
    assert!(
        msg.contains("short.csv line 3: the trace lasts 1.5 s (a cycle needs at least 2 s)"),
        "{msg}"
    );
    let (err, _) = error("empty.csv", "t,speed_m_s\n", &LoadOptions::default());
    assert!(matches!(err, CycleError::TooShort { .. }));
    let (err, _) = error(
        "short_cycle.json",
        r#"{"name": "x", "speed_m_s": [0, 1]}"#,
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::TooShort { .. }));
}

#[test]
fn traces_in_milliseconds_are_refused_not_resampled() {
    let (err, msg) = error(
        "ms.csv",
        "t,speed_m_s\n0,0\n5e6,1\n",
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::TooLong { .. }));
    assert!(
        msg.contains("ms.csv line 3: the trace lasts 5000000 s"),
        "{msg}"
    );
}

#[test]
fn empty_files_name_what_is_missing() {
    for text in ["", "\u{feff}", "\n\n"] {
        let (err, msg) = error("blank.csv", text, &LoadOptions::default());
        println!("{msg}");
        assert!(
            matches!(err, CycleError::MissingColumn { what: "time", .. }),
            "{msg}"
        );
    }
}

#[test]
fn gears_must_exist_in_the_gearbox() {
    let (err, msg) = error(
        "gear6.csv",
        "t,speed_m_s,gear\n0,0,0\n1,1,1\n2,2,6\n3,2,5\n",
        &LoadOptions::default(),
    );
    assert!(matches!(
        err,
        CycleError::GearOutOfRange {
            gear: 6,
            n_gears: 5,
            ..
        }
    ));
    assert!(
        msg.contains("gear6.csv line 4: gear 6 is outside the 5-speed gearbox"),
        "{msg}"
    );
    let (err, msg) = error(
        "gear_half.csv",
        "t,speed_m_s,gear\n0,0,0\n1,1,2.5\n2,2,3\n",
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::BadGear { .. }));
    assert!(
        msg.contains("gear_half.csv line 3: '2.5' in column 'gear' is not a gear number"),
        "{msg}"
    );
    let json = r#"{"name": "x", "speed_m_s": [0, 1, 0], "gear": [1, 7]}"#;
    let (err, msg) = error("gear_cycle.json", json, &LoadOptions::default());
    assert!(matches!(err, CycleError::GearOutOfRange { gear: 7, .. }));
    assert!(msg.contains("gear_cycle.json step 1: gear 7"), "{msg}");
    let six = LoadOptions {
        n_gears: 6,
        ..LoadOptions::default()
    };
    assert!(load(
        &file("gear6b.csv", "t,speed_m_s,gear\n0,0,0\n1,1,1\n2,2,6\n"),
        &six
    )
    .is_ok());
}

#[test]
fn implausible_accelerations_are_refused_unless_allowed() {
    // A speed of 36 reads as 36 m/s: 36 m/s² in one second.
    let text = "t,speed_m_s\n0,0\n1,1\n2,36\n3,36\n";
    let (err, msg) = error("spike.csv", text, &LoadOptions::default());
    assert!(matches!(err, CycleError::ImplausibleAccel { .. }));
    assert!(
        msg.contains("spike.csv line 4: acceleration 35.000 m/s² exceeds the plausible 5 m/s²"),
        "{msg}"
    );
    let allow = LoadOptions {
        allow_implausible_accel: true,
        ..LoadOptions::default()
    };
    assert!(load(&file("spike2.csv", text), &allow).is_ok());
    let strict = LoadOptions {
        max_accel_m_s2: 0.5,
        ..LoadOptions::default()
    };
    assert!(load(&file("gentle.csv", "t,speed_m_s\n0,0\n1,1\n2,1\n"), &strict).is_err());
}

#[test]
fn unreadable_files_and_inconsistent_cycles() {
    let missing = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cycles-load/nope.csv");
    let err = load(&missing, &LoadOptions::default()).unwrap_err();
    assert!(matches!(err, CycleError::Io { .. }));
    assert!(
        err.to_string().contains("nope.csv: cannot read the file"),
        "{err}"
    );
    let json = r#"{"name": "x", "speed_m_s": [0, 1, 0], "phases": [{"name": "p", "start_step": 0, "end_step": 3}]}"#;
    let (err, msg) = error("phase.json", json, &LoadOptions::default());
    assert!(matches!(err, CycleError::InvalidCycle { .. }));
    assert!(
        msg.contains("phase 'p' spans steps 0..3, outside the cycle's 0..2"),
        "{msg}"
    );
    let (err, _) = error(
        "extra.json",
        r#"{"name": "x", "speed_m_s": [0, 1, 0], "colour": 1}"#,
        &LoadOptions::default(),
    );
    assert!(matches!(err, CycleError::InvalidCycle { .. }));
}
