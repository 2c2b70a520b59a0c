//! Issue 11, inputs that exhaust the machine and wrong results with exit 0: each bad file or
//! command of the issue, with the exact outcome expected. Commands that once took gigabytes
//! run under a 2 GiB address-space limit (`ulimit -v`), so a regression fails here.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Runs xtask in `dir` under an address-space limit; returns (success, stdout, stderr).
fn xtask(dir: &Path, args: &[&str]) -> (bool, String, String) {
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg("ulimit -v 2097152 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(dir);
    let out = cmd.output().expect("xtask runs");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !err.contains("panicked") && !err.contains("memory allocation"),
        "{args:?}: {err}"
    );
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        err,
    )
}

fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("xtask-in-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn civic() -> Value {
    serde_json::from_str(include_str!("../../vehicles/civic_ima_mt.json")).unwrap()
}

fn write_json(dir: &Path, name: &str, v: &Value) -> String {
    std::fs::write(dir.join(name), serde_json::to_string(v).unwrap()).unwrap();
    name.to_string()
}

/// The command fails, and its message holds every one of `expected`.
fn fails_with(dir: &Path, args: &[&str], expected: &[&str]) {
    let (ok, _, err) = xtask(dir, args);
    assert!(!ok, "{args:?} must fail");
    for e in expected {
        assert!(err.contains(e), "{args:?}: expected `{e}` in: {err}");
    }
}

#[test]
fn map_rows_are_checked_before_the_matrix_is_allocated() {
    let dir = scratch("map2");
    let n = 20_000;
    let bps: Vec<f64> = (1..=n).map(f64::from).collect();
    let engine = json!({
        "type": "tabulated_engine",
        "speed_breakpoints_rad_s": bps, "torque_breakpoints_nm": bps,
        "fuel_map_g_s": vec![vec![0.1]; n as usize],
        "wot_torque_nm": [100, 100], "drag_torque_nm": [10, 12],
        "inertia_kg_m2": 0.1, "idle_speed_rad_s": 100
    });
    let f = write_json(&dir, "engine.json", &engine);
    fails_with(
        &dir,
        &["validate", &f],
        &[
            "fuel_map_g_s[0]",
            "one value per torque_breakpoints_nm breakpoint (20000)",
        ],
    );
}

#[test]
fn battery_power_is_bounded_and_a_huge_grid_is_refused_before_allocating() {
    let dir = scratch("battery");
    for p in [1e13, 1e19] {
        let mut v = civic();
        v["battery"]["max_charge_power_w"] = json!(p);
        let f = write_json(&dir, "big.json", &v);
        fails_with(
            &dir,
            &["optimize", "--vehicle", &f],
            &[
                "battery.max_charge_power_w",
                "plausible range (0, 5000000] W",
            ],
        );
    }
    let mut v = civic();
    v["battery"]["max_charge_power_w"] = json!(4e6);
    let f = write_json(&dir, "4mw.json", &v);
    fails_with(
        &dir,
        &["optimize", "--vehicle", &f, "--grid-j", "1"],
        &["this grid needs 12.9 GB", "choose a coarser grid_j"],
    );
}

#[test]
fn a_big_grid_says_what_it_needs_up_front_and_reports_progress_without_a_terminal() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["optimize", "--grid-j", "3"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    assert!(
        first.starts_with("grid: 516668 states x 7031 controls x 1180 steps: needs up to")
            && first.contains("GB and roughly"),
        "{first}"
    );
    let second = lines.next().unwrap().unwrap();
    assert!(
        second.starts_with("solving: 10 % (118/1180 steps) after"),
        "{second}"
    );
    child.kill().unwrap();
    let _ = child.wait();
}

#[test]
fn json_rows_with_many_keys_are_refused_fast_and_long_valid_rows_load() {
    let dir = scratch("rows");
    // 6.4 MB of rows, each with its own key: once 48 s in a quadratic search.
    let rows: Vec<String> = (0..200_000)
        .map(|i| format!("{{\"t\": {i}, \"speed_m_s\": 0, \"k{i}\": 1}}"))
        .collect();
    std::fs::write(dir.join("keys.json"), format!("[{}]", rows.join(","))).unwrap();
    let t = std::time::Instant::now();
    fails_with(
        &dir,
        &[
            "simulate",
            "--vehicle",
            "jazz_1.4_mt",
            "--cycle",
            "keys.json",
        ],
        &["keys.json element 62", "more than 64 distinct keys"],
    );
    assert!(t.elapsed().as_secs() < 30, "{:?}", t.elapsed());
    let rows: Vec<String> = (0..200_000)
        .map(|i| format!("{{\"t\": {i}, \"speed_m_s\": 0}}"))
        .collect();
    std::fs::write(dir.join("long.json"), format!("[{}]", rows.join(","))).unwrap();
    let (ok, out, err) = xtask(
        &dir,
        &[
            "simulate",
            "--vehicle",
            "jazz_1.4_mt",
            "--cycle",
            "long.json",
        ],
    );
    assert!(ok, "{err}");
    assert!(out.contains("over 0.000 km"), "{out}");
}

#[test]
fn a_serialized_cycle_obeys_the_length_limit() {
    let dir = scratch("cycle-json");
    let speeds = vec!["0"; 1_000_002].join(",");
    std::fs::write(
        dir.join("c.json"),
        format!("{{\"name\": \"long\", \"speed_m_s\": [{speeds}]}}"),
    )
    .unwrap();
    fails_with(
        &dir,
        &["simulate", "--vehicle", "jazz_1.4_mt", "--cycle", "c.json"],
        &["c.json: the trace lasts 1000001 s", "at most 1000000 s"],
    );
}

#[test]
fn endless_or_huge_input_files_are_refused_with_the_limit() {
    let dir = scratch("zero");
    let limit = "larger than 10 MB";
    fails_with(
        &dir,
        &[
            "simulate",
            "--vehicle",
            "jazz_1.4_mt",
            "--cycle",
            "/dev/zero",
        ],
        &["/dev/zero", limit],
    );
    fails_with(&dir, &["optimize", "--vehicle", "/dev/zero"], &[limit]);
    fails_with(&dir, &["validate", "/dev/zero"], &[limit]);
    fails_with(
        &dir,
        &[
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "nedc",
            "--controller",
            "/dev/zero",
        ],
        &[limit],
    );
}

fn trace(dir: &Path, name: &str, header: &str, grade: &str) -> String {
    std::fs::write(
        dir.join(name),
        format!("time,speed_m_s,{header}\n0,0,0\n1,1,{grade}\n2,2,0\n3,2,0\n"),
    )
    .unwrap();
    name.to_string()
}

#[test]
fn grades_beyond_roads_and_non_finite_grades_are_refused() {
    let dir = scratch("grade");
    for (header, g) in [
        ("grade", "1e308"),
        ("grade", "1.4e154"),
        ("grade", "0.6"),
        ("grade_percent", "-1e6"),
    ] {
        let f = trace(&dir, "g.csv", header, g);
        fails_with(
            &dir,
            &["simulate", "--vehicle", "jazz_1.4_mt", "--cycle", &f],
            &["g.csv line 3: grade", "plausible range [-0.5, 0.5]"],
        );
    }
    let f = trace(&dir, "nan.csv", "grade", "NaN");
    fails_with(
        &dir,
        &["simulate", "--vehicle", "jazz_1.4_mt", "--cycle", &f],
        &["nan.csv line 3: grade is NaN (values must be finite)"],
    );
    let f = trace(&dir, "ok.csv", "grade", "0.35");
    let (ok, _, err) = xtask(
        &dir,
        &["simulate", "--vehicle", "jazz_1.4_mt", "--cycle", &f],
    );
    assert!(ok, "the steepest streets are fine: {err}");
}

#[test]
fn absurd_parameters_name_their_plausible_range() {
    let dir = scratch("params");
    let cases: [(&str, &str, Value, &str); 4] = [
        (
            "motor",
            "max_torque_nm",
            json!([1e300, 62, 62, 31.83, 15.92]),
            "motor.max_torque_nm[0]: must be in the plausible range [0, 10000] N·m",
        ),
        (
            "engine",
            "pumping_mep_pa_per_rad_s",
            json!(1e300),
            "engine.pumping_mep_pa_per_rad_s: must be in the plausible range [0, 10000] Pa/(rad/s)",
        ),
        (
            "body",
            "mass_kg",
            json!(1e9),
            "body.mass_kg: must be in the plausible range [50, 50000] kg",
        ),
        (
            "transmission",
            "final_drive_ratio",
            json!(1e5),
            "transmission.final_drive_ratio: must be in the plausible range [0.1, 50]",
        ),
    ];
    for (role, field, value, message) in cases {
        let mut v = civic();
        if role == "motor" {
            let n = v["motor"]["speed_breakpoints_rad_s"]
                .as_array()
                .unwrap()
                .len();
            let mut t = vec![json!(62.0); n];
            t[0] = value[0].clone();
            v[role][field] = json!(t);
        } else {
            v[role][field] = value;
        }
        let f = write_json(&dir, "v.json", &v);
        fails_with(&dir, &["validate", &f], &[message]);
        fails_with(
            &dir,
            &["optimize", "--vehicle", &f, "--grid-j", "1000"],
            &[message],
        );
    }
    let engine = json!({"type": "tabulated_engine",
        "speed_breakpoints_rad_s": [100, 200], "torque_breakpoints_nm": [0, 100],
        "fuel_map_g_s": [[0.1, 1.0], [0.2, 1.7e308]], "wot_torque_nm": [100, 100],
        "drag_torque_nm": [10, 12], "inertia_kg_m2": 0.1, "idle_speed_rad_s": 100});
    // 1.8e308 as the user wrote it (beyond f64, which serde reads as an error too).
    let text = serde_json::to_string(&engine)
        .unwrap()
        .replace("1.7e308", "1.8e308");
    std::fs::write(dir.join("huge.json"), text).unwrap();
    let (ok, _, err) = xtask(&dir, &["validate", "huge.json"]);
    assert!(!ok && err.contains("fuel_map_g_s[1][1]"), "{err}");
    let f = write_json(&dir, "e.json", &engine);
    fails_with(
        &dir,
        &["validate", &f],
        &["fuel_map_g_s[1][1]: must be in the plausible range [0, 1000] g/s, got 1.7e308"],
    );
}

#[test]
fn the_vehicle_loader_rejects_trailing_content() {
    let dir = scratch("trailing");
    let one = include_str!("../../vehicles/civic_ima_mt.json");
    for (name, text) in [
        ("two.json", format!("{one}{one}")),
        ("junk.json", format!("{one}\nx")),
    ] {
        std::fs::write(dir.join(name), text).unwrap();
        fails_with(
            &dir,
            &["validate", name],
            &["trailing content after the JSON value"],
        );
        fails_with(
            &dir,
            &["optimize", "--vehicle", name],
            &["trailing content after the JSON value"],
        );
    }
    std::fs::write(dir.join("ws.json"), format!("{one}\n\n  \n")).unwrap();
    let (ok, out, err) = xtask(&dir, &["validate", "ws.json"]);
    assert!(ok && out.trim() == "ok", "{err}");
}

#[test]
fn validate_runs_the_whole_assembly_and_knows_controllers() {
    let dir = scratch("validate");
    let mut no_battery = civic();
    no_battery.as_object_mut().unwrap().remove("battery");
    // No battery (the paper's S*): valid, with a warning that the motor stays idle.
    let f = write_json(&dir, "v.json", &no_battery);
    let (ok, out, err) = xtask(&dir, &["validate", &f]);
    assert!(ok && out.trim() == "ok", "{err}");
    assert!(err.contains("motor: no battery feeds it"), "{err}");
    let mut no_clutch = civic();
    no_clutch.as_object_mut().unwrap().remove("clutch");
    let mut short = civic();
    short["transmission"]["final_drive_ratio"] = json!(0.5);
    for (v, message) in [
        (no_clutch, "drivetrain.clutch: a stepped gearbox needs a launch clutch"),
        (short, "drivetrain.transmission.gear_ratios[0]: first gear holds the engine's minimum speed only above"),
    ] {
        let f = write_json(&dir, "v.json", &v);
        fails_with(&dir, &["validate", &f], &[message]);
    }
    let f = write_json(&dir, "rules.json", &json!({"type": "power_split"}));
    let (ok, out, err) = xtask(&dir, &["validate", &f]);
    assert!(ok && out.trim() == "ok", "{err}");
    assert!(err.contains("controller power_split"), "{err}");
    let f = write_json(&dir, "bad.json", &json!({"type": "power_split", "x": 1}));
    fails_with(&dir, &["validate", &f], &["bad.json", "unknown field `x`"]);
    let (ok, _, err) = xtask(
        &dir,
        &["derive", "--grid-j", "1000", "--out", "derived.json"],
    );
    assert!(ok, "{err}");
    let (ok, out, err) = xtask(&dir, &["validate", "derived.json"]);
    assert!(ok && out.trim() == "ok", "{err}");
    assert!(err.contains("controller torque_split"), "{err}");
}

#[test]
fn conflicting_toggles_are_errors() {
    let dir = scratch("toggles");
    fails_with(
        &dir,
        &[
            "optimize",
            "--engine-off",
            "--set",
            "engine_off_unloaded=off",
        ],
        &["contradicts --engine-off"],
    );
    fails_with(
        &dir,
        &["optimize", "--set", "ber=on", "--set", "ber=off"],
        &["--set ber is given both on and off"],
    );
}

#[test]
fn a_grid_that_misses_the_start_soc_says_where_it_starts() {
    let dir = scratch("snap");
    let (ok, out, err) = xtask(&dir, &["optimize", "--grid-j", "100000"]);
    assert!(ok, "{err}");
    assert!(out.contains("SOC 0.494 -> 0.494"), "{out}");
    assert!(
        err.contains("SOC 0.5 is not on the 100000 J grid")
            && err.contains("nearest node, SOC 0.4935"),
        "{err}"
    );
    let (ok, _, err) = xtask(&dir, &["optimize", "--grid-j", "1000"]);
    assert!(ok && !err.contains("not on the"), "{err}");
}

#[test]
fn l_per_100km_over_no_distance_is_undefined() {
    let dir = scratch("zero-distance");
    std::fs::write(
        dir.join("still.csv"),
        "time,speed_m_s\n0,0\n1,0\n2,0\n3,0\n",
    )
    .unwrap();
    let undefined = "l/100km undefined (no distance driven)";
    for args in [
        &[
            "simulate",
            "--vehicle",
            "jazz_1.4_mt",
            "--cycle",
            "still.csv",
        ][..],
        &[
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "still.csv",
            "--controller",
            "power-split",
        ][..],
        &["optimize", "--cycle", "still.csv"][..],
    ] {
        let (ok, out, err) = xtask(&dir, args);
        assert!(ok, "{err}");
        assert!(out.contains(undefined), "{args:?}: {out}");
        assert!(!out.contains("0.00 l/100km"), "{out}");
        let json_args = [args, &["--json"][..]].concat();
        let (ok, out, err) = xtask(&dir, &json_args);
        assert!(ok, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert!(v["fuel_l_per_100km"].is_null(), "{out}");
        assert!(v["fuel_g"].as_f64().unwrap() >= 0.0);
        assert!(err.contains("l/100 km is undefined"), "{err}");
    }
}
