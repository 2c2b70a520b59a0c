//! The receding-horizon DP as a user meets it: `simulate --controller FILE.json` with a
//! `horizon_dp` file, `--horizon-s` in place of its horizon, and every controller kind the
//! registry lists (`kinds --json`) known to the controller loader.

mod common;
use common::xtask;
use test_support::TempDir;

fn write(dir: &TempDir, name: &str, v: &serde_json::Value) -> String {
    let p = dir.0.join(name);
    std::fs::write(&p, v.to_string()).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn a_horizon_dp_file_drives_the_car_and_horizon_s_replaces_its_horizon() {
    let dir = TempDir::new("horizon-cli");
    let file = write(
        &dir,
        "h.json",
        &serde_json::json!({
            "type": "horizon_dp", "horizon_s": 10, "grid_j": 1000,
            "price": {"equivalence_g_per_j": 7.0e-5}
        }),
    );
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "ece",
            "--controller",
            &file,
        ];
        args.extend_from_slice(extra);
        xtask(&args)
    };
    let (ok, out, err) = run(&["--json"]);
    assert!(ok, "{err}");
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(r["controller"], "horizon_dp");
    assert!(r["settings"]["controller"]["horizon_s"].is_null(), "{out}");
    let (ok, out, err) = run(&["--horizon-s", "20", "--json"]);
    assert!(ok, "{err}");
    let r20: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(r20["settings"]["controller"]["horizon_s"], 20.0);
    assert_ne!(r20["fuel_g"], r["fuel_g"], "the option changed nothing");
    // Refused: a horizon that is not whole seconds, a horizon for a controller that has
    // none, a horizon with no controller.
    let (ok, _, err) = run(&["--horizon-s", "2.5"]);
    assert!(!ok && err.contains("horizon_s"), "{err}");
    let (ok, _, err) = xtask(&[
        "simulate",
        "--vehicle",
        "civic_ima_mt",
        "--cycle",
        "ece",
        "--controller",
        "power-split",
        "--horizon-s",
        "20",
    ]);
    assert!(!ok && err.contains("only a horizon_dp"), "{err}");
    let (ok, _, err) = xtask(&[
        "simulate",
        "--vehicle",
        "civic_ima_mt",
        "--cycle",
        "ece",
        "--horizon-s",
        "20",
    ]);
    assert!(!ok && err.contains("--controller"), "{err}");
}

/// The list of controllers is the registry's: each `controller` kind `kinds --json` gives
/// (the horizon DP among them) is a type the controller loader knows; an empty object of it
/// passes or misses a field, never "unknown variant".
#[test]
fn every_listed_controller_kind_is_known_to_the_loader() {
    let dir = TempDir::new("horizon-kinds");
    let (ok, out, err) = xtask(&["kinds", "--json"]);
    assert!(ok, "{err}");
    let kinds: Vec<serde_json::Value> = serde_json::from_str(&out).unwrap();
    let tags: Vec<&str> = kinds
        .iter()
        .filter(|k| k["role"] == "controller")
        .map(|k| k["tag"].as_str().unwrap())
        .collect();
    assert!(tags.contains(&"horizon_dp"), "{tags:?}");
    for tag in tags {
        let f = write(&dir, "c.json", &serde_json::json!({ "type": tag }));
        let (ok, _, err) = xtask(&["validate", &f]);
        assert!(!err.contains("unknown variant"), "{tag}: {err}");
        assert!(ok || err.contains("missing field"), "{tag}: {err}");
    }
}
