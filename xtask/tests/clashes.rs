//! Issue 24, item 2: before anything runs, every output path of a run is resolved (symlinks
//! followed, hard links caught by device and inode) and compared with every input and every
//! other output; a clash is an error naming both, and nothing is written.

mod common;

use common::{leftovers, snapshot, xtask_at};
use serde_json::Value;
use std::path::Path;
use test_support::TempDir;

fn civic() -> Value {
    let text = std::fs::read_to_string(test_support::project_file("vehicles/civic_ima_mt.json"));
    serde_json::from_str(&text.unwrap()).unwrap()
}

/// `args` run in `dir` must fail naming `output` and `input`, and leave every file as it was.
fn clash(dir: &Path, args: &[&str], output: &str, input: &str) {
    let before = snapshot(dir);
    let (ok, _, err) = xtask_at(dir, args);
    assert!(!ok, "{args:?} must be refused");
    assert!(
        err.contains(output) && err.contains(input),
        "{args:?}: {err}"
    );
    assert!(err.contains("nothing was written"), "{args:?}: {err}");
    assert_eq!(snapshot(dir), before, "{args:?} wrote something");
    assert!(leftovers(dir).is_empty(), "{:?}", leftovers(dir));
}

/// A trapezoid trace: 10 s up to 10 m/s, 10 s at it, 10 s down.
fn trace(dir: &Path) {
    let mut csv = String::from("time_s,speed_m_s\n");
    for t in 0..=30 {
        let v = f64::from(t.min(10).min(30 - t));
        csv.push_str(&format!("{t},{v}\n"));
    }
    std::fs::write(dir.join("c.csv"), csv).unwrap();
}

#[test]
fn an_output_on_an_input_is_refused_and_nothing_is_written() {
    let t = TempDir::new("clash-input");
    let d = &t.0;
    std::fs::write(d.join("v.json"), civic().to_string()).unwrap();
    std::fs::hard_link(d.join("v.json"), d.join("hard.json")).unwrap();
    std::os::unix::fs::symlink("v.json", d.join("soft.json")).unwrap();
    trace(d);
    std::fs::write(
        d.join("ctl.json"),
        r#"{"type": "ecms", "equivalence_g_per_j": 7.1e-5}"#,
    )
    .unwrap();
    let opt = [
        "optimize",
        "--grid-j",
        "1000",
        "--vehicle",
        "v.json",
        "--trajectory",
    ];
    clash(
        d,
        &[&opt[..], &["v.json"]].concat(),
        "--trajectory v.json",
        "--vehicle v.json",
    );
    clash(
        d,
        &[&opt[..], &["hard.json"]].concat(),
        "--trajectory hard.json",
        "--vehicle v.json",
    );
    clash(
        d,
        &[&opt[..], &["soft.json"]].concat(),
        "--trajectory soft.json",
        "--vehicle v.json",
    );
    clash(
        d,
        &[
            "optimize",
            "--grid-j",
            "1000",
            "--vehicle",
            "v.json",
            "--export-cost-matrix",
            "v.json",
        ],
        "--export-cost-matrix v.json",
        "--vehicle v.json",
    );
    clash(
        d,
        &[
            "derive",
            "--grid-j",
            "1000",
            "--vehicle",
            "v.json",
            "--out",
            "v.json",
        ],
        "--out v.json",
        "--vehicle v.json",
    );
    clash(
        d,
        &[
            "simulate",
            "--vehicle",
            "jazz_1.4_mt",
            "--cycle",
            "c.csv",
            "--trajectory",
            "c.csv",
        ],
        "--trajectory c.csv",
        "--cycle c.csv",
    );
    clash(
        d,
        &[
            "optimize",
            "--grid-j",
            "1000",
            "--cycle",
            "./c.csv",
            "--trajectory",
            "c.csv",
        ],
        "--trajectory c.csv",
        "--cycle ./c.csv",
    );
    clash(
        d,
        &[
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "ece",
            "--controller",
            "ctl.json",
            "--trajectory",
            "ctl.json",
        ],
        "--trajectory ctl.json",
        "--controller ctl.json",
    );
}

#[test]
fn an_output_on_a_part_file_a_vehicle_names_is_refused() {
    let t = TempDir::new("clash-part");
    let d = &t.0;
    let mut v = civic();
    std::fs::create_dir_all(d.join("parts")).unwrap();
    std::fs::create_dir_all(d.join("car")).unwrap();
    std::fs::write(d.join("parts/e.json"), v["engine"].to_string()).unwrap();
    v["engine"] = serde_json::json!({"part": "../parts/e.json"});
    std::fs::write(d.join("car/v.json"), v.to_string()).unwrap();
    let (ok, _, err) = xtask_at(d, &["validate", "car/v.json"]);
    assert!(ok, "the vehicle with a part file must be valid: {err}");
    clash(
        d,
        &[
            "optimize",
            "--grid-j",
            "1000",
            "--vehicle",
            "car/v.json",
            "--trajectory",
            "parts/e.json",
        ],
        "--trajectory parts/e.json",
        "part `engine` of --vehicle car/v.json",
    );
    clash(
        d,
        &["accelerate", "--vehicle", "car/v.json", "--out", "parts"],
        "--out parts",
        "part `engine` of --vehicle car/v.json",
    );
}

#[test]
fn two_outputs_of_one_run_on_one_file_are_refused() {
    let t = TempDir::new("clash-two");
    let d = &t.0;
    std::fs::write(d.join("P"), "old").unwrap();
    std::fs::hard_link(d.join("P"), d.join("Q")).unwrap();
    let opt = [
        "optimize",
        "--grid-j",
        "1000",
        "--trajectory",
        "P",
        "--export-cost-matrix",
    ];
    clash(
        d,
        &[&opt[..], &["P"]].concat(),
        "--trajectory P",
        "--export-cost-matrix P",
    );
    clash(
        d,
        &[&opt[..], &["Q"]].concat(),
        "--trajectory P",
        "--export-cost-matrix Q",
    );
    assert_eq!(std::fs::read_to_string(d.join("P")).unwrap(), "old");
    // Special files are written into, never replaced: two outputs into one stay allowed.
    let (ok, _, err) = xtask_at(
        d,
        &[
            &opt[..4],
            &["/dev/null", "--export-cost-matrix", "/dev/null"],
        ]
        .concat(),
    );
    assert!(ok, "{err}");
}

#[test]
fn an_output_directory_holding_an_input_is_refused_even_with_force() {
    let t = TempDir::new("clash-dir");
    let d = &t.0;
    std::fs::create_dir_all(d.join("D")).unwrap();
    std::fs::write(d.join("D/v.json"), civic().to_string()).unwrap();
    for force in [&[][..], &["--force"][..]] {
        clash(
            d,
            &[
                &["accelerate", "--vehicle", "D/v.json", "--out", "D"][..],
                force,
            ]
            .concat(),
            "--out D",
            "--vehicle D/v.json",
        );
    }
    // A sweep file inside the sweep's own output directory.
    std::fs::create_dir_all(d.join("W")).unwrap();
    let spec = std::fs::read_to_string(test_support::project_file("sweeps/example.json")).unwrap();
    std::fs::write(d.join("W/spec.json"), spec).unwrap();
    clash(
        d,
        &["sweep", "W/spec.json", "--out", "W"],
        "--out W",
        "the sweep file W/spec.json",
    );
    // A cycle the sweep file names, inside the output directory.
    trace(d);
    let mut s: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("W/spec.json")).unwrap()).unwrap();
    s["cycles"] = serde_json::json!(["out/c.csv"]);
    std::fs::create_dir_all(d.join("out")).unwrap();
    std::fs::rename(d.join("c.csv"), d.join("out/c.csv")).unwrap();
    std::fs::write(d.join("s.json"), s.to_string()).unwrap();
    clash(
        d,
        &["sweep", "s.json", "--out", "out"],
        "--out out",
        "`cycles[0]` of s.json",
    );
    // The repository's own files the study reads.
    let sweeps = test_support::project_file("sweeps");
    let sweeps = sweeps.display().to_string();
    let before = snapshot(Path::new(&sweeps));
    let (ok, _, err) = xtask_at(d, &["study", "--quick", "--only", "3.1", "--out", &sweeps]);
    assert!(!ok && err.contains("the repository's sweeps/"), "{err}");
    assert_eq!(snapshot(Path::new(&sweeps)), before);
}
