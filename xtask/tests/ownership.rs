//! Issue 24, item 1: one ownership rule for every command that writes a folder. Its
//! manifest names the command and version; a command replaces (or, the sweep, adds to) only a
//! folder that is new, empty or its own, and otherwise stops, naming the file in the way and
//! the command that wrote the folder. Each pair of writers is tried both ways, and folders of
//! earlier versions are recognised by what they hold.

mod common;

use common::{snapshot, xtask_at};
use serde_json::Value;
use std::path::Path;
use test_support::TempDir;

fn example() -> String {
    test_support::project_file("sweeps/example.json")
        .display()
        .to_string()
}

fn study(out: &str) -> Vec<String> {
    ["study", "--quick", "--only", "3.1", "--out", out]
        .map(String::from)
        .to_vec()
}

fn accelerate(out: &str) -> Vec<String> {
    ["accelerate", "--vehicle", "civic_ima_mt", "--out", out]
        .map(String::from)
        .to_vec()
}

fn sweep(out: &str) -> Vec<String> {
    vec!["sweep".into(), example(), "--out".into(), out.into()]
}

fn run(dir: &Path, args: &[String]) -> (bool, String) {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (ok, _, err) = xtask_at(dir, &args);
    (ok, err)
}

fn ok(dir: &Path, args: &[String]) {
    let (ok, err) = run(dir, args);
    assert!(ok, "{args:?}: {err}");
}

/// `args` must fail, name `file` and `writer`, speak of `command`, and leave `folder` as it was.
fn refused(dir: &Path, args: &[String], folder: &str, file: &str, writer: &str, command: &str) {
    let before = snapshot(&dir.join(folder));
    let (ok, err) = run(dir, args);
    assert!(!ok, "{args:?} must be refused");
    assert!(err.contains(&format!("holds `{file}`")), "{args:?}: {err}");
    assert!(
        err.contains(&format!("written by `{writer}`")),
        "{args:?}: {err}"
    );
    assert!(err.contains(&format!("`{command}` ")), "{args:?}: {err}");
    assert_eq!(
        snapshot(&dir.join(folder)),
        before,
        "{args:?} changed {folder}"
    );
}

fn manifest(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join(".hybrid-ems.json")).unwrap()).unwrap()
}

#[test]
fn study_and_accelerate_refuse_each_other_s_folder_both_ways() {
    let t = TempDir::new("own-study-accel");
    let d = &t.0;
    ok(d, &study("S"));
    ok(d, &accelerate("A"));
    refused(d, &accelerate("S"), "S", "REPORT.md", "study", "accelerate");
    refused(
        d,
        &study("A"),
        "A",
        "accelerate.json",
        "accelerate",
        "study",
    );
    let full_quick: Vec<String> = ["study", "--quick", "--out", "A"]
        .map(String::from)
        .to_vec();
    refused(
        d,
        &full_quick,
        "A",
        "accelerate.json",
        "accelerate",
        "study",
    );
    for (folder, command) in [("S", "study"), ("A", "accelerate")] {
        let m = manifest(&d.join(folder));
        assert_eq!(m["written_by"]["command"], command, "{m}");
        assert_eq!(m["written_by"]["version"], env!("CARGO_PKG_VERSION"), "{m}");
    }
    // Each replaces its own.
    ok(d, &accelerate("A"));
    ok(d, &study("S"));
    // --force replaces the other's whole, and the manifest then names the new writer.
    ok(d, &[accelerate("S"), vec!["--force".into()]].concat());
    assert!(d.join("S/accelerate.json").is_file() && !d.join("S/REPORT.md").exists());
    assert_eq!(
        manifest(&d.join("S"))["written_by"]["command"],
        "accelerate"
    );
}

#[test]
fn the_sweep_and_the_folder_writers_refuse_each_other_both_ways() {
    let t = TempDir::new("own-sweep");
    let d = &t.0;
    ok(d, &sweep("W"));
    ok(d, &study("S"));
    ok(d, &accelerate("A"));
    refused(
        d,
        &study("W"),
        "W",
        "designs/0000000.json",
        "sweep",
        "study",
    );
    refused(
        d,
        &accelerate("W"),
        "W",
        "designs/0000000.json",
        "sweep",
        "accelerate",
    );
    refused(d, &sweep("S"), "S", "REPORT.md", "study", "sweep");
    refused(
        d,
        &sweep("A"),
        "A",
        "accelerate.json",
        "accelerate",
        "sweep",
    );
    let marker: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("W/.hybrid-ems-sweep.json")).unwrap())
            .unwrap();
    assert_eq!(marker["written_by"]["command"], "sweep", "{marker}");
    // The sweep resumes its own.
    let (ok_, err) = run(d, &sweep("W"));
    assert!(ok_, "{err}");
}

#[test]
fn a_slurm_job_directory_takes_its_merge_and_nothing_else() {
    let t = TempDir::new("own-slurm");
    let d = &t.0;
    let slurm: Vec<String> = [
        sweep("J"),
        ["--slurm", "--array-size", "2"].map(String::from).to_vec(),
    ]
    .concat();
    ok(d, &slurm);
    for k in 1..=2 {
        let shard = format!("{k}/2");
        ok(
            d,
            &[
                sweep(&format!("J/shards/{k}")),
                vec!["--shard".into(), shard],
            ]
            .concat(),
        );
    }
    ok(
        d,
        &["sweep", "merge", "--out", "J", "J/shards/1", "J/shards/2"].map(String::from),
    );
    assert!(d.join("J/results.csv").is_file());
    // Rewriting the scripts is the same command; a shard run or the study is not.
    ok(d, &slurm);
    let (ok_, err) = run(d, &sweep("J"));
    assert!(!ok_ && err.contains("written by `sweep --slurm`"), "{err}");
    refused(d, &study("J"), "J", "results.csv", "sweep --slurm", "study");
}

/// Rewrites `dir`'s manifest as the study and `accelerate` wrote it before manifests named
/// their command (`.hybrid-ems-study.json`, format 1, the study's sections at the top).
fn make_legacy(dir: &Path) {
    let m = manifest(dir);
    let sections = m["record"]["sections"].clone();
    let old = serde_json::json!({
        "written_by": "cargo xtask study (hybrid-ems)",
        "format": 1,
        "files": m["files"],
        "sections": if sections.is_null() { Value::Array(Vec::new()) } else { sections },
    });
    std::fs::remove_file(dir.join(".hybrid-ems.json")).unwrap();
    std::fs::write(dir.join(".hybrid-ems-study.json"), old.to_string()).unwrap();
}

#[test]
fn folders_of_earlier_versions_are_recognised_by_what_they_hold() {
    let t = TempDir::new("own-legacy");
    let d = &t.0;
    ok(d, &accelerate("A"));
    make_legacy(&d.join("A"));
    refused(
        d,
        &study("A"),
        "A",
        "accelerate.json",
        "accelerate",
        "study",
    );
    ok(d, &accelerate("A"));
    assert!(!d.join("A/.hybrid-ems-study.json").exists());
    assert_eq!(
        manifest(&d.join("A"))["written_by"]["command"],
        "accelerate"
    );

    let only_55: Vec<String> = ["study", "--quick", "--only", "5.5", "--out", "S"]
        .map(String::from)
        .to_vec();
    ok(d, &only_55);
    make_legacy(&d.join("S"));
    refused(d, &accelerate("S"), "S", "REPORT.md", "study", "accelerate");
    ok(d, &study("S"));
    let report = std::fs::read_to_string(d.join("S/REPORT.md")).unwrap();
    assert!(
        report.contains("## 3.1") && report.contains("## 5.5"),
        "{report}"
    );

    ok(d, &sweep("W"));
    let marker = d.join("W/.hybrid-ems-sweep.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&marker).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("written_by");
    std::fs::write(&marker, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    refused(
        d,
        &study("W"),
        "W",
        "designs/0000000.json",
        "sweep",
        "study",
    );
    let (ok_, out, err) = xtask_at(
        d,
        &sweep("W").iter().map(String::as_str).collect::<Vec<_>>(),
    );
    assert!(ok_ && out.contains("finished before"), "{err}");
}
