//! Issue 24, part B: mismatches are errors with the reason, plausible-but-odd values warn,
//! every run is sized before it allocates, and messages read well. Each case is a command a
//! careless user ran, with what it must say.

use serde_json::Value;
use std::path::Path;
use std::process::Command;
use test_support::TempDir;

/// Runs xtask in `dir` under a 2 GiB address-space limit (`ulimit -v`), so a run that once
/// took gigabytes fails here: (success, stdout, stderr).
fn xtask(dir: &Path, args: &[&str]) -> (bool, String, String) {
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 2097152 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("xtask runs");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !err.contains("panicked") && !err.contains("memory allocation"),
        "{args:?}: {err}"
    );
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    (out.status.success(), stdout, err)
}

fn fails_with(dir: &Path, args: &[&str], expected: &[&str]) -> String {
    let (ok, _, err) = xtask(dir, args);
    assert!(!ok, "{args:?} must fail");
    for e in expected {
        assert!(err.contains(e), "{args:?}: expected `{e}` in: {err}");
    }
    err
}

fn vehicle(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../vehicles/{name}.json"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    std::fs::write(dir.join(name), text).unwrap();
    name.to_string()
}

#[test]
fn a_controller_refuses_a_layout_it_cannot_drive() {
    let dir = TempDir::new("mismatch-controllers");
    let d = &dir.0;
    let sim = |v: &str, c: &str| {
        vec![
            "simulate",
            "--vehicle",
            v,
            "--cycle",
            "nedc",
            "--controller",
            c,
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>()
    };
    let run = |args: Vec<String>, expected: &[&str]| {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        fails_with(d, &refs, expected)
    };
    run(
        sim("civic_ima_mt", "ths"),
        &[
            "controller ths cannot drive Honda Civic IMA",
            "engine speed is free of the road speed",
            "`parallel`",
        ],
    );
    run(
        sim("prius_ths", "honda-ima"),
        &[
            "controller honda_ima cannot drive Toyota Prius",
            "stepped gearbox",
            "`power_split`",
        ],
    );
    run(
        sim("civic_ima_cvt", "honda-ima"),
        &["honda_ima cannot drive", "no stepped gearbox"],
    );
    // Rules derived on the Prius, run on the Civic; the Prius itself runs them.
    let (ok, _, err) = xtask(
        d,
        &[
            "derive",
            "--vehicle",
            "prius_ths",
            "--out",
            "prius_rules.json",
        ],
    );
    assert!(ok, "{err}");
    let rules: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("prius_rules.json")).unwrap())
            .unwrap();
    assert_eq!(rules["derived_on"], "power_split");
    run(
        sim("civic_ima_mt", "prius_rules.json"),
        &["derived on a `power_split` layout", "`parallel`", "derive"],
    );
    let (ok, _, err) = xtask(
        d,
        &[
            "simulate",
            "--vehicle",
            "prius_ths",
            "--cycle",
            "nedc",
            "--controller",
            "prius_rules.json",
        ],
    );
    assert!(ok, "{err}");
    // The built-in tables (written by no derivation) and the Prius's own strategy still run.
    for (v, c) in [
        ("civic_ima_cvt", "torque-split"),
        ("prius_ths", "ths"),
        ("civic_ima_mt", "honda-ima"),
    ] {
        let (ok, _, err) = xtask(
            d,
            &[
                "simulate",
                "--vehicle",
                v,
                "--cycle",
                "nedc",
                "--controller",
                c,
            ],
        );
        assert!(ok, "{v} {c}: {err}");
    }
}

#[test]
fn a_trace_with_two_speed_columns_is_refused() {
    let dir = TempDir::new("mismatch-trace");
    let d = &dir.0;
    let f = write(
        d,
        "two.csv",
        "time_s,speed_m_s,speed_kmh\n0,0,0\n1,1,3.6\n2,0,0\n",
    );
    fails_with(
        d,
        &["simulate", "--vehicle", "jazz_1.4_mt", "--cycle", &f],
        &["two.csv line 1: two speed columns, 'speed_m_s' and 'speed_kmh'"],
    );
    let f = write(
        d,
        "two.json",
        r#"{"t": [0, 1, 2], "time_s": [0, 1, 2], "speed_m_s": [0, 1, 0]}"#,
    );
    fails_with(
        d,
        &["simulate", "--vehicle", "jazz_1.4_mt", "--cycle", &f],
        &["two time columns, 't' and 'time_s'"],
    );
}

/// A file name, the edit that makes the vehicle odd, and the warning it must give.
type Edit = (&'static str, fn(&mut Value), &'static str);

#[test]
fn implausible_bodies_and_a_falling_voltage_warn() {
    let dir = TempDir::new("mismatch-warnings");
    let d = &dir.0;
    let edits: [Edit; 3] = [
        (
            "area.json",
            |v| v["body"]["frontal_area_m2"] = 0.01.into(),
            "body.frontal_area_m2: 0.01 m² is below any road vehicle's",
        ),
        (
            "no_load.json",
            |v| {
                v["body"]["drag_coefficient"] = 0.0.into();
                v["body"]["rolling_resistance"] = 0.0.into();
            },
            "no rolling resistance and no air drag",
        ),
        (
            "ocv.json",
            |v| {
                let ocv = v["battery"]["open_circuit_voltage_v"]
                    .as_array_mut()
                    .unwrap();
                ocv.reverse();
            },
            "battery.open_circuit_voltage_v: falls from",
        ),
    ];
    for (name, edit, warning) in edits {
        let mut v = vehicle("civic_ima_mt");
        edit(&mut v);
        let f = write(d, name, &v.to_string());
        let (ok, _, err) = xtask(d, &["validate", &f]);
        assert!(ok && err.contains(warning), "{name}: {err}");
        let (ok, _, err) = xtask(d, &["simulate", "--vehicle", &f, "--cycle", "ece"]);
        assert!(ok && err.contains(warning), "{name}: {err}");
    }
    let (_, _, err) = xtask(
        d,
        &[
            "validate",
            &Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../vehicles/civic_ima_mt.json")
                .display()
                .to_string(),
        ],
    );
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn duplicate_sweep_designs_are_refused() {
    let dir = TempDir::new("mismatch-sweep");
    let d = &dir.0;
    let mut s: Value = serde_json::from_str(include_str!("../../sweeps/example.json")).unwrap();
    s["vehicle"] = "civic_ima_mt".into();
    s["axes"][0]["values"] = serde_json::json!([5000, 10000, 5000]);
    let f = write(d, "values.json", &s.to_string());
    fails_with(
        d,
        &["sweep", &f, "--out", "a"],
        &["axis `motor_rated_w`: values[2] = 5000 repeats values[0]"],
    );
    let mut s: Value = serde_json::from_str(include_str!("../../sweeps/example.json")).unwrap();
    s["vehicle"] = "civic_ima_mt".into();
    let names: Vec<String> = s["axes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["name"].as_str().unwrap().to_string())
        .collect();
    let mut design = serde_json::Map::new();
    for (n, x) in names.iter().zip([5000.0, 20.0, 3.0]) {
        design.insert(n.clone(), x.into());
    }
    for a in s["axes"].as_array_mut().unwrap() {
        a.as_object_mut().unwrap().remove("values");
    }
    s["designs"] = Value::Array(vec![Value::Object(design.clone()), Value::Object(design)]);
    let f = write(d, "designs.json", &s.to_string());
    fails_with(
        d,
        &["sweep", &f, "--out", "b"],
        &["designs[1]: repeats designs[0]"],
    );
}

#[test]
fn best_effort_says_its_shortfall_in_the_text() {
    let dir = TempDir::new("mismatch-best-effort");
    let d = &dir.0;
    for args in [
        vec!["optimize", "--cycle", "us06", "--best-effort"],
        vec![
            "optimize",
            "--cycle",
            "us06",
            "--best-effort",
            "--engine-state",
        ],
        vec![
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "us06",
            "--controller",
            "power-split",
            "--best-effort",
        ],
    ] {
        let (ok, out, err) = xtask(d, &args);
        assert!(ok, "{args:?}: {err}");
        assert!(
            out.contains("best effort: 4 steps beyond the car (t = 299, 573, 576, 577 s)")
                && out.contains("kJ asked of the sources but not delivered"),
            "{args:?}: {out}"
        );
    }
    let (_, out, _) = xtask(d, &["optimize", "--cycle", "nedc", "--best-effort"]);
    assert!(
        out.contains("best effort: every step followed the trace"),
        "{out}"
    );
}

#[test]
fn every_kind_of_run_is_sized_and_refused_before_it_allocates() {
    let dir = TempDir::new("mismatch-sizing");
    let d = &dir.0;
    let modes = [
        "optimize",
        "--cycle",
        "ece",
        "--grid-j",
        "5",
        "--engine-state",
        "--min-on-s",
        "60",
        "--min-off-s",
        "60",
    ];
    fails_with(
        d,
        &modes,
        &["this grid needs", "x 120 modes x", "fewer modes"],
    );
    let mut both = modes.to_vec();
    both.push("--gear-state");
    fails_with(d, &both, &["this grid needs", "x 600 modes x"]);
    fails_with(
        d,
        &[
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "ftp75",
            "--controller",
            "power-split-cs",
            "--repeat",
            "1000",
        ],
        &["ftp75 x 1000 lasts", "at most 1000000 s"],
    );
    // Half the steps of the limit, under the 2 GiB limit: it took 3.8 GB before streaming.
    let (ok, _, err) = xtask(
        d,
        &[
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "ftp75",
            "--controller",
            "power-split-cs",
            "--repeat",
            "250",
        ],
    );
    assert!(ok, "{err}");
    assert!(
        !err.contains("simulate:"),
        "a run this size needs no announcement: {err}"
    );
}

#[test]
fn messages_read_well() {
    let dir = TempDir::new("mismatch-messages");
    let d = &dir.0;
    // A user's number is echoed readably, wherever it is given.
    let mut v = vehicle("civic_ima_mt");
    v["body"]["mass_kg"] = 1e300.into();
    let f = write(d, "heavy.json", &v.to_string());
    fails_with(d, &["validate", &f], &["got 1e300"]);
    fails_with(d, &["optimize", "--grid-j", "1e300"], &["got 1e300"]);
    fails_with(
        d,
        &["optimize", "--model", "VI", "--eta-s", "1e300"],
        &["got 1e300"],
    );
    fails_with(
        d,
        &["accelerate", "--vehicle", "civic_ima_mt", "--dt-s", "1e300"],
        &["dt_s = 1e300"],
    );
    let f = write(d, "fast.csv", "t,speed_m_s\n0,0\n1,1e300\n");
    fails_with(
        d,
        &["simulate", "--vehicle", "jazz_1.4_mt", "--cycle", &f],
        &["speed (m/s) 1e300 is outside"],
    );
    let f = write(
        d,
        "e.json",
        r#"{"type": "ecms", "equivalence_g_per_j": 1e300}"#,
    );
    fails_with(
        d,
        &[
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "nedc",
            "--controller",
            &f,
        ],
        &["got 1e300"],
    );
    // Every number option, given 1e300 or -1e300: refused, the number shown short.
    let options: [&[&str]; 9] = [
        &["optimize", "--grid-j"],
        &["optimize", "--model", "VI", "--eta-s"],
        &["optimize", "--engine-state", "--start-cost-g"],
        &[
            "optimize",
            "--gear",
            "optimal",
            "--gear-state",
            "--shift-cost-g",
        ],
        &["optimize", "--method", "pmp", "--soc-tol"],
        &["optimize", "--method", "pmp", "--s-max-g-per-j"],
        &["derive", "--grid-j"],
        &["accelerate", "--vehicle", "civic_ima_mt", "--dt-s"],
        &["accelerate", "--vehicle", "civic_ima_mt", "--top-speed-m-s"],
    ];
    for opt in options {
        for x in ["1e300", "-1e300"] {
            let mut args = opt.to_vec();
            args.push(x);
            let (ok, _, err) = xtask(d, &args);
            let longest = err.split(|c: char| !c.is_ascii_digit()).map(str::len).max();
            assert!(!ok && longest < Some(21), "{args:?}: {err}");
        }
    }
    // A repeated `type` says so.
    let f = write(
        d,
        "twice.json",
        r#"{"type": "ecms", "type": "ecms", "equivalence_g_per_j": 1e-4}"#,
    );
    fails_with(
        d,
        &[
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "nedc",
            "--controller",
            &f,
        ],
        &["duplicate key `type`"],
    );
    let text = vehicle("civic_ima_mt").to_string().replacen(
        "\"type\":\"parallel\"",
        "\"type\":\"parallel\",\"type\":\"parallel\"",
        1,
    );
    let f = write(d, "twice_vehicle.json", &text);
    fails_with(
        d,
        &["validate", &f],
        &["architecture.type: duplicate key `type`"],
    );
    // A path is named once.
    for args in [
        vec![
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "nedc",
            "--controller",
            "/dev/zero",
        ],
        vec!["sweep", "/dev/zero", "--out", "sw"],
        vec!["optimize", "--vehicle", "/dev/zero"],
    ] {
        let err = fails_with(d, &args, &["/dev/zero: cannot read"]);
        assert_eq!(err.matches("/dev/zero").count(), 1, "{err}");
    }
    // A CSV where JSON is expected, and the reverse.
    let csv = write(d, "trace.csv", "time_s,speed_m_s\n0,0\n1,1\n2,0\n");
    for args in [
        vec!["optimize", "--vehicle", csv.as_str()],
        vec!["validate", csv.as_str()],
        vec![
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "nedc",
            "--controller",
            csv.as_str(),
        ],
        vec!["sweep", csv.as_str(), "--out", "sw"],
    ] {
        fails_with(
            d,
            &args,
            &["trace.csv: expected a JSON file", "looks like CSV"],
        );
    }
    let f = write(d, "vehicle.csv", &vehicle("civic_ima_mt").to_string());
    fails_with(
        d,
        &["optimize", "--cycle", &f],
        &["vehicle.csv: this is JSON, but the name says CSV"],
    );
    let f = write(d, "trace.json", "time_s,speed_m_s\n0,0\n1,1\n2,0\n");
    fails_with(
        d,
        &["optimize", "--cycle", &f],
        &["trace.json: this is CSV, but the name says JSON"],
    );
}
