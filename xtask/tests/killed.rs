//! Issue 24, items 3 and 4: killed runs leave nothing for long. Every temporary is journaled
//! in the state directory while it exists; the next run of any command cleans what a dead
//! process's journal lists (wherever it is, with or without a manifest inside), puts back an
//! old output moved aside when no output took its place, and never touches a live process's.

mod common;

use common::{leftovers, snapshot, xtask_at};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use test_support::TempDir;

/// A PID above Linux's largest (`pid_max` is at most 2^22): never a live process.
const DEAD: u32 = 4_194_303;

fn journals(dir: &Path) -> PathBuf {
    dir.join("state/hybrid-ems/temps")
}

/// Writes a journal for process `pid`/`start` listing `paths`.
fn journal(dir: &Path, pid: u32, start: u64, paths: &[&Path]) {
    std::fs::create_dir_all(journals(dir)).unwrap();
    let lines: String = paths
        .iter()
        .map(|p| format!("{}\n", serde_json::Value::from(p.display().to_string())))
        .collect();
    std::fs::write(journals(dir).join(format!("{pid}-{start}")), lines).unwrap();
}

/// This process's start time, as `/proc/self/stat` gives it (field 22).
fn my_start() -> u64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap();
    let rest = &stat[stat.rfind(')').unwrap() + 1..];
    rest.split_whitespace().nth(19).unwrap().parse().unwrap()
}

#[test]
fn any_command_cleans_a_dead_run_s_journal_and_puts_an_old_output_back() {
    let t = TempDir::new("killed-journal");
    let d = &t.0;
    let far = d.join("elsewhere");
    std::fs::create_dir_all(&far).unwrap();
    let tag = format!("hybrid-ems-{DEAD}-7");
    // Killed between the two renames of a swap: `out` moved aside, the new one beside it.
    let aside = far.join(format!(".out.old-{tag}"));
    std::fs::create_dir_all(&aside).unwrap();
    std::fs::write(aside.join("REPORT.md"), "old").unwrap();
    let tmp = far.join(format!(".out.tmp-{tag}"));
    std::fs::create_dir_all(tmp.join("csv")).unwrap(); // no manifest inside
    let file_tmp = far.join(format!(".t.csv.tmp-{tag}"));
    std::fs::write(&file_tmp, "half").unwrap();
    // Killed after a swap: the new output in place, the old one still aside.
    std::fs::create_dir_all(far.join("q")).unwrap();
    std::fs::write(far.join("q/new.txt"), "new").unwrap();
    let q_aside = far.join(format!(".q.old-{tag}"));
    std::fs::create_dir_all(&q_aside).unwrap();
    // Listed but not named as that process's temporaries: never touched.
    let keep = far.join("keep.txt");
    std::fs::write(&keep, "mine").unwrap();
    let other = far.join(format!(".x.tmp-hybrid-ems-{}-7", DEAD - 1));
    std::fs::write(&other, "another run's").unwrap();
    journal(
        d,
        DEAD,
        7,
        &[&aside, &tmp, &file_tmp, &q_aside, &keep, &other],
    );
    let (ok, _, err) = xtask_at(d, &["cycles"]);
    assert!(ok, "{err}");
    assert!(err.contains("put back"), "{err}");
    assert_eq!(
        std::fs::read_to_string(far.join("out/REPORT.md")).unwrap(),
        "old"
    );
    assert!(!aside.exists() && !tmp.exists() && !file_tmp.exists() && !q_aside.exists());
    assert_eq!(
        std::fs::read_to_string(far.join("q/new.txt")).unwrap(),
        "new"
    );
    assert!(keep.exists() && other.exists());
    assert!(!journals(d).join(format!("{DEAD}-7")).exists());
}

#[test]
fn a_live_process_s_temporaries_stay_and_a_reused_pid_is_not_their_owner() {
    let t = TempDir::new("killed-live");
    let d = &t.0;
    let (pid, start) = (std::process::id(), my_start());
    let live = d.join(format!(".a.tmp-hybrid-ems-{pid}-{start}"));
    // An earlier process that had this PID: another start time.
    let reused = d.join(format!(".b.tmp-hybrid-ems-{pid}-{}", start + 1));
    for p in [&live, &reused] {
        std::fs::write(p, "x").unwrap();
    }
    journal(d, pid, start, &[&live]);
    journal(d, pid, start + 1, &[&reused]);
    let (ok, _, err) = xtask_at(d, &["cycles"]);
    assert!(ok, "{err}");
    assert!(live.exists() && journals(d).join(format!("{pid}-{start}")).exists());
    assert!(!reused.exists() && !journals(d).join(format!("{pid}-{}", start + 1)).exists());
    // Beside a path being written, the same rule.
    let live_file = d.join(format!(".traj.csv.tmp-hybrid-ems-{pid}-{start}"));
    let stale_file = d.join(format!(".traj.csv.tmp-hybrid-ems-{pid}-{}", start + 1));
    let stale_dir = d.join(format!(".traj.csv.tmp-hybrid-ems-{DEAD}"));
    std::fs::write(&live_file, "x").unwrap();
    std::fs::write(&stale_file, "x").unwrap();
    std::fs::create_dir_all(stale_dir.join("sub")).unwrap();
    let sim = [
        "simulate",
        "--vehicle",
        "jazz_1.4_mt",
        "--cycle",
        "ece",
        "--trajectory",
        "traj.csv",
    ];
    let (ok, _, err) = xtask_at(d, &sim);
    assert!(ok, "{err}");
    assert!(live_file.exists() && !stale_file.exists() && !stale_dir.exists());
}

/// A small deterministic generator (xorshift64*) for the kill delays.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) % n.max(1)
    }
}

/// Whether `dir` holds a whole output: its manifest lists exactly the files there (the
/// manifest of earlier versions too, so this test says what it finds on them).
fn whole(dir: &Path) -> bool {
    let name = [".hybrid-ems.json", ".hybrid-ems-study.json"]
        .into_iter()
        .find(|n| dir.join(n).is_file());
    let Some(name) = name else {
        return false;
    };
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    let m: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut listed: Vec<String> = m["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    listed.push(name.into());
    listed.sort();
    let there: Vec<String> = snapshot(dir).into_keys().collect();
    there == listed
}

/// Runs `args` in `d` and kills it with SIGKILL after `delay` (if it still runs then).
fn kill_after(d: &Path, args: &[&str], delay: Duration) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(d)
        .env("XDG_STATE_HOME", d.join("state"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(delay);
    let _ = child.kill();
    child.wait().unwrap();
}

/// Kills `args` at random moments of its run; after each kill one run of another command
/// (`cycles`) must leave no temporary and no journal anywhere, and `check` must hold of the
/// output; a last run of `args` must succeed. Returns how many kills found temporaries.
fn kill_at_random(
    d: &Path,
    args: &[&str],
    kills: usize,
    rng: &mut Rng,
    check: &dyn Fn(&Path),
) -> usize {
    let started = Instant::now();
    let (ok, _, err) = xtask_at(d, args);
    assert!(ok, "{args:?}: {err}");
    let full = started.elapsed().as_millis() as u64;
    let mut found = 0;
    for _ in 0..kills {
        let delay = Duration::from_millis(rng.below(full * 5 / 4 + 1));
        kill_after(d, args, delay);
        if !leftovers(d).is_empty() {
            found += 1;
        }
        let (ok, _, err) = xtask_at(d, &["cycles"]);
        assert!(ok, "{err}");
        assert!(
            leftovers(d).is_empty(),
            "{args:?} killed after {delay:?}: {:?}",
            leftovers(d)
        );
        check(d);
    }
    let (ok, _, err) = xtask_at(d, args);
    assert!(ok, "{args:?} after the kills: {err}");
    check(d);
    found
}

#[test]
fn sigkill_at_random_moments_leaves_no_temporary_and_every_output_whole() {
    let t = TempDir::new("killed-random");
    let d = &t.0;
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let study = ["study", "--quick", "--only", "5.5", "--out", "O"];
    let found = kill_at_random(d, &study, 8, &mut rng, &|d| {
        assert!(whole(&d.join("O")), "the study's output is not whole");
    });
    // The study's temporary lives through almost all of its run.
    assert!(
        found >= 1,
        "no kill of the study found a temporary to clean"
    );
    let accel = ["accelerate", "--vehicle", "prius_ths", "--out", "A"];
    kill_at_random(d, &accel, 6, &mut rng, &|d| {
        assert!(whole(&d.join("A")), "accelerate's output is not whole");
    });
    let opt = [
        "optimize",
        "--grid-j",
        "1000",
        "--trajectory",
        "T.csv",
        "--export-cost-matrix",
        "C.json",
    ];
    kill_at_random(d, &opt, 6, &mut rng, &|d| {
        let csv = std::fs::read_to_string(d.join("T.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1181, "header + 1180 steps of NEDC");
        let cost = std::fs::read_to_string(d.join("C.json")).unwrap();
        serde_json::from_str::<serde_json::Value>(&cost).expect("a whole cost matrix");
    });
    let example = test_support::project_file("sweeps/example.json");
    let sweep = ["sweep", example.to_str().unwrap(), "--out", "W"];
    kill_at_random(d, &sweep, 6, &mut rng, &|d| {
        for e in std::fs::read_dir(d.join("W/designs")).unwrap().flatten() {
            let text = std::fs::read_to_string(e.path()).unwrap();
            serde_json::from_str::<serde_json::Value>(&text).expect("a whole design file");
        }
    });
}
