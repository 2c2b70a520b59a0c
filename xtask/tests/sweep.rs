//! `cargo xtask sweep` from the command line: a run killed midway (the abort test hook)
//! and rerun completes with every design once; bad input names the axis; merge refuses gaps.

use std::path::{Path, PathBuf};
use std::process::Command;
use test_support::TempDir;

fn xtask() -> Command {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
}

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("sweeps")
        .join("example.json")
}

fn design_ids(csv: &str) -> Vec<String> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect()
}

#[test]
fn a_killed_run_resumes_and_every_design_appears_once() {
    let t = TempDir::new("kill");
    let out = t.0.join("out");
    let killed = xtask()
        .arg("sweep")
        .arg(example())
        .arg("--out")
        .arg(&out)
        .env("HYBRID_EMS_SWEEP_ABORT_AFTER", "3")
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap();
    assert!(!killed.status.success(), "the hook must abort the run");
    assert!(
        !out.join("results.csv").exists(),
        "no table from a killed run"
    );
    let finished = std::fs::read_dir(out.join("designs")).unwrap().count();
    assert!((3..9).contains(&finished), "{finished} design files");
    let rerun = xtask()
        .arg("sweep")
        .arg(example())
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&rerun.stdout);
    assert!(
        rerun.status.success(),
        "{}",
        String::from_utf8_lossy(&rerun.stderr)
    );
    assert!(said.contains("finished before"), "{said}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let ids = design_ids(&csv);
    let want: Vec<String> = (0..9)
        .flat_map(|i| [i.to_string(), i.to_string()])
        .collect();
    assert_eq!(ids, want);
    let jsonl = std::fs::read_to_string(out.join("results.jsonl")).unwrap();
    assert_eq!(jsonl.lines().count(), 18);
    // Nothing but our files: no temporaries left beside the tables or the designs.
    for d in [out.clone(), out.join("designs")] {
        for e in std::fs::read_dir(&d).unwrap() {
            let n = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!n.contains("tmp"), "left behind: {n}");
        }
    }
}

#[test]
fn bad_axis_and_missing_shards_fail_with_their_names() {
    let t = TempDir::new("bad");
    let text = std::fs::read_to_string(example()).unwrap().replace(
        "/transmission/final_drive_ratio",
        "/transmission/final_drive",
    );
    let f = t.0.join("bad.json");
    std::fs::write(&f, text).unwrap();
    let o = xtask().arg("sweep").arg(&f).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("axis `final_drive`: path /transmission/final_drive"),
        "{err}"
    );
    let shard = t.0.join("s1");
    let o = xtask()
        .arg("sweep")
        .arg(example())
        .args(["--shard", "1/2", "--out"])
        .arg(&shard)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = xtask()
        .args(["sweep", "merge", "--out"])
        .arg(t.0.join("m"))
        .arg(&shard)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("4 of 9 designs missing"), "{err}");
}

#[test]
fn slurm_scripts_are_written_not_submitted() {
    let t = TempDir::new("slurm");
    let o = xtask()
        .arg("sweep")
        .arg(example())
        .args([
            "--slurm",
            "--array-size",
            "4",
            "--partition",
            "short",
            "--out",
        ])
        .arg(t.0.join("job"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(
        line.contains("sbatch --parsable") && line.contains("afterok"),
        "{line}"
    );
    let array = std::fs::read_to_string(t.0.join("job/slurm/array.sbatch")).unwrap();
    assert!(array.contains("#SBATCH --array=1-4"), "{array}");
    assert!(
        array.contains("--shard \"$SLURM_ARRAY_TASK_ID\"/4"),
        "{array}"
    );
    assert!(!t.0.join("job/shards").exists(), "nothing ran");
}
