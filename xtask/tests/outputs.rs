//! Issue 11, data loss: the study replaces only its own output, atomically; single-file
//! writers go through symlinks and into special files; nothing temporary is left behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn xtask_in(dir: &Path, args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("xtask runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh scratch directory for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("xtask-out-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn thesis_folder(dir: &Path) -> PathBuf {
    let t = dir.join("thesis");
    std::fs::create_dir_all(t.join("sub")).unwrap();
    std::fs::write(t.join("thesis.docx"), "my thesis").unwrap();
    std::fs::write(t.join("sub/data.csv"), "1,2\n").unwrap();
    t
}

fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("-hybrid-ems-"))
        .collect()
}

const QUICK: [&str; 4] = ["study", "--quick", "--only", "3.1"];

#[test]
fn study_refuses_a_folder_it_did_not_write_and_force_replaces_it() {
    let dir = scratch("foreign");
    let t = thesis_folder(&dir);
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "thesis"]].concat());
    assert!(!ok, "must refuse");
    assert!(
        err.contains("did not write") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(t.join("thesis.docx")).unwrap(),
        "my thesis"
    );
    assert_eq!(
        std::fs::read_to_string(t.join("sub/data.csv")).unwrap(),
        "1,2\n"
    );
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    let (ok, _, err) = xtask_in(
        &dir,
        &[&QUICK[..], &["--out", "thesis", "--force"]].concat(),
    );
    assert!(ok, "{err}");
    assert!(t.join("REPORT.md").is_file() && !t.join("thesis.docx").exists());
}

#[test]
fn a_file_added_to_the_study_output_blocks_its_replacement() {
    let dir = scratch("added");
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "out"]].concat());
    assert!(ok, "{err}");
    std::fs::write(dir.join("out/figures/my_notes.txt"), "mine").unwrap();
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "out"]].concat());
    assert!(!ok);
    assert!(err.contains("figures/my_notes.txt"), "{err}");
    assert!(dir.join("out/figures/my_notes.txt").is_file());
}

#[test]
fn relative_out_resolves_against_the_current_directory() {
    let dir = scratch("relative");
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "vehicles"]].concat());
    assert!(ok, "{err}");
    assert!(dir.join("vehicles/REPORT.md").is_file());
    let checkout = Path::new(env!("CARGO_MANIFEST_DIR")).join("../vehicles/civic_ima_mt.json");
    assert!(
        checkout.is_file(),
        "the checkout's vehicles/ must be untouched"
    );
}

#[test]
fn out_paths_that_name_no_directory_of_their_own_are_refused() {
    let dir = scratch("dotdot");
    let t = thesis_folder(&dir);
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "thesis/sub/.."]].concat());
    assert!(!ok && err.contains("names no directory"), "{err}");
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", ".."]].concat());
    assert!(!ok && err.contains("names no directory"), "{err}");
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "thesis/."]].concat());
    assert!(!ok && err.contains("did not write"), "{err}");
    assert!(t.join("thesis.docx").is_file() && t.join("sub/data.csv").is_file());
}

#[test]
fn an_empty_only_is_an_error_and_leaves_the_output() {
    let dir = scratch("empty-only");
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "out"]].concat());
    assert!(ok, "{err}");
    let before = std::fs::read_to_string(dir.join("out/REPORT.md")).unwrap();
    for only in [",", "", " , "] {
        let (ok, _, err) = xtask_in(&dir, &["study", "--quick", "--only", only, "--out", "out"]);
        assert!(!ok, "--only {only:?} must fail");
        assert!(err.contains("names no experiment"), "{err}");
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("out/REPORT.md")).unwrap(),
        before
    );
}

#[test]
fn only_updates_its_own_sections_and_keeps_the_others() {
    let dir = scratch("merge");
    let run = |only: &str| {
        let (ok, _, err) = xtask_in(&dir, &["study", "--quick", "--only", only, "--out", "out"]);
        assert!(ok, "{err}");
    };
    run("5.5");
    run("3.1");
    let report = std::fs::read_to_string(dir.join("out/REPORT.md")).unwrap();
    assert!(
        report.contains("## 3.1") && report.contains("## 5.5"),
        "{report}"
    );
    assert!(report.contains("from an earlier run: `cargo xtask study --quick --only 5.5`"));
    assert!(dir.join("out/figures/power_split_V.svg").is_file());
    assert!(dir.join("out/csv/dp_nedc_model_V.csv").is_file());
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    let summary = doc["rows"]
        .as_array()
        .expect("summary.json: {settings, rows}");
    let ids: Vec<&str> = summary.iter().map(|r| r["id"].as_str().unwrap()).collect();
    assert!(
        ids.contains(&"5.5/V") && ids.contains(&"3.1/jazz_mt/city"),
        "{ids:?}"
    );
    // Rerunning 3.1 again keeps 5.5 once, in experiment order.
    run("3.1");
    let report = std::fs::read_to_string(dir.join("out/REPORT.md")).unwrap();
    assert_eq!(report.matches("## 5.5").count(), 1);
    assert!(report.find("## 3.1") < report.find("## 5.5"));
}

#[test]
fn stale_temporaries_of_killed_runs_are_cleaned_and_an_old_output_put_back() {
    let dir = scratch("stale");
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "out"]].concat());
    assert!(ok, "{err}");
    // A killed run (pid 4194303 is above Linux's default pid_max... and never ours) left a
    // temporary output and had moved the old one aside.
    let dead = 4_194_303;
    let tmp = dir.join(format!(".out.tmp-hybrid-ems-{dead}"));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::copy(
        dir.join("out/.hybrid-ems.json"),
        tmp.join(".hybrid-ems.json"),
    )
    .unwrap();
    let aside = dir.join(format!(".out.old-hybrid-ems-{dead}"));
    std::fs::rename(dir.join("out"), &aside).unwrap();
    // Without a manifest inside, a dead run's temporary goes too (issue 24: it is ours by its
    // name and its dead owner); a live process's (this test's) stays.
    let manifestless = dir.join(format!(".out.tmp-hybrid-ems-{}", dead - 1));
    std::fs::create_dir_all(&manifestless).unwrap();
    let live = dir.join(format!(".out.tmp-hybrid-ems-{}", std::process::id()));
    std::fs::create_dir_all(&live).unwrap();
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "out"]].concat());
    assert!(ok, "{err}");
    assert!(err.contains("put back"), "{err}");
    assert!(!tmp.exists() && !aside.exists() && !manifestless.exists() && live.exists());
    assert!(dir.join("out/REPORT.md").is_file());
}

#[test]
fn ctrl_c_leaves_the_old_output_and_no_temporary() {
    let dir = scratch("sigint");
    let (ok, _, err) = xtask_in(&dir, &[&QUICK[..], &["--out", "out"]].concat());
    assert!(ok, "{err}");
    let before = std::fs::read_to_string(dir.join("out/REPORT.md")).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["study", "--quick", "--out", "out"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    assert_eq!(
        std::fs::read_to_string(dir.join("out/REPORT.md")).unwrap(),
        before
    );
}

const TRAJ: [&str; 6] = [
    "simulate",
    "--vehicle",
    "jazz_1.4_mt",
    "--cycle",
    "ece",
    "--trajectory",
];

#[test]
fn single_file_writers_write_through_symlinks() {
    let dir = scratch("symlink");
    std::fs::write(dir.join("real.csv"), "old").unwrap();
    std::os::unix::fs::symlink("real.csv", dir.join("link.csv")).unwrap();
    let (ok, _, err) = xtask_in(&dir, &[&TRAJ[..], &["link.csv"]].concat());
    assert!(ok, "{err}");
    let link = std::fs::symlink_metadata(dir.join("link.csv")).unwrap();
    assert!(link.file_type().is_symlink(), "the link must stay a link");
    let csv = std::fs::read_to_string(dir.join("real.csv")).unwrap();
    assert_eq!(csv.lines().count(), 781, "header + 780 steps of the ECE");
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
}

#[test]
fn stale_single_file_temporaries_are_cleaned_and_foreign_ones_kept() {
    let dir = scratch("stale-file");
    let stale = dir.join(".traj.csv.tmp-hybrid-ems-4194303");
    let live = dir.join(format!(".traj.csv.tmp-hybrid-ems-{}", std::process::id()));
    let other = dir.join(".traj.csv.tmp4194303"); // not our naming
    for f in [&stale, &live, &other] {
        std::fs::write(f, "half").unwrap();
    }
    let (ok, _, err) = xtask_in(&dir, &[&TRAJ[..], &["traj.csv"]].concat());
    assert!(ok, "{err}");
    assert!(!stale.exists(), "a dead run's temporary is removed");
    assert!(
        live.exists() && other.exists(),
        "a live run's and a foreign file stay"
    );
}

#[test]
fn single_file_writers_write_into_special_files() {
    let dir = scratch("special");
    let (ok, out, err) = xtask_in(&dir, &[&TRAJ[..], &["/dev/stdout"]].concat());
    assert!(ok, "{err}");
    assert!(out.starts_with("time_s,"), "the CSV goes to stdout: {out}");
    let (ok, _, err) = xtask_in(&dir, &[&TRAJ[..], &["/dev/null"]].concat());
    assert!(ok, "{err}");
    let null = std::fs::metadata("/dev/null").unwrap();
    assert!(!null.is_file(), "/dev/null must stay a device");
    let fifo = dir.join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let (ok, _, err) = xtask_in(&dir, &[&TRAJ[..], &["fifo"]].concat());
    assert!(ok, "{err}");
    assert_eq!(reader.join().unwrap().lines().count(), 781);
    let meta = std::fs::symlink_metadata(&fifo).unwrap();
    assert!(!meta.is_file(), "the FIFO must stay a FIFO");
}

#[test]
fn files_written_together_are_all_new_or_all_old() {
    let dir = scratch("together");
    std::fs::write(dir.join("traj.csv"), "old").unwrap();
    std::fs::create_dir_all(dir.join("cost.json")).unwrap(); // cannot be written
    let (ok, _, err) = xtask_in(
        &dir,
        &[
            "optimize",
            "--grid-j",
            "1000",
            "--trajectory",
            "traj.csv",
            "--export-cost-matrix",
            "cost.json",
        ],
    );
    assert!(!ok && err.contains("cost.json"), "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("traj.csv")).unwrap(),
        "old"
    );
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
}

#[test]
fn output_closed_early_exits_quietly() {
    for args in [
        &["derive", "--grid-j", "1000"][..],
        &["cycles"][..],
        &["kinds"][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // `| head -0`: the reader is gone before any write
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
