//! `.ci/snapshot-moves` on a throwaway repository: a commit that moves or drops an existing
//! id of the quick-study snapshot fails unless its message names the id (or a `prefix/*`
//! pattern over it); new ids need no mention; without git history the check says so and
//! passes.

use std::path::{Path, PathBuf};
use std::process::Command;
use test_support::TempDir;

const FIXTURE: &str = "xtask/tests/fixtures/quick_summary.json";

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../.ci/snapshot-moves")
}

fn git(dir: &Path, args: &[&str]) {
    let out = Command::new("git")
        .args(["-c", "user.name=t", "-c", "user.email=t@example.invalid"])
        .args(args)
        .current_dir(dir)
        .output()
        .expect("git runs");
    assert!(
        out.status.success(),
        "git {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Writes the fixture with `rows` (id, value) and commits it with `message`.
fn commit(dir: &Path, rows: &[(&str, f64)], message: &str) {
    let rows: Vec<serde_json::Value> = rows
        .iter()
        .map(|(id, v)| serde_json::json!({"id": id, "quantity": "fuel", "unit": "g", "ours": v, "thesis": null}))
        .collect();
    let path = dir.join(FIXTURE);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(&path, serde_json::to_string_pretty(&rows).unwrap()).unwrap();
    git(dir, &["add", "-A"]);
    git(dir, &["commit", "-q", "-m", message]);
}

/// Runs the check in `dir` over `range` (the whole history if `None`): (passed, stdout).
fn check(dir: &Path, range: Option<&str>) -> (bool, String) {
    let out = Command::new("python3")
        .arg(script())
        .args(range)
        .current_dir(dir)
        .output()
        .expect("python3 runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr),
    )
}

#[test]
fn a_commit_moving_an_id_must_name_it() {
    let tmp = TempDir::new("snapshot-moves");
    let dir = &tmp.0;
    git(dir, &["init", "-q"]);
    commit(
        dir,
        &[("5.5/V", 4.6), ("F.ths/nedc/dp", 3.65)],
        "first snapshot",
    );
    commit(
        dir,
        &[("5.5/V", 4.6), ("F.ths/nedc/dp", 3.65), ("states/x", 1.0)],
        "new id states/x only",
    );
    let (ok, out) = check(dir, None);
    assert!(ok, "new ids need no mention: {out}");
    // Moves F.ths/nedc/dp without saying so: the check fails and names the id and the move.
    commit(
        dir,
        &[
            ("5.5/V", 4.6 * (1.0 + 1e-12)),
            ("F.ths/nedc/dp", 3.60),
            ("states/x", 1.0),
        ],
        "refactor, nothing moved",
    );
    let (ok, out) = check(dir, None);
    assert!(!ok, "{out}");
    assert!(out.contains("F.ths/nedc/dp: 3.65 -> 3.6"), "{out}");
    assert!(out.contains("refactor, nothing moved"), "{out}");
    assert!(
        !out.contains("5.5/V"),
        "a move within 1e-9 is no move: {out}"
    );
    // The same move named, and a removal named by a pattern, pass.
    let tmp2 = TempDir::new("snapshot-moves-named");
    let dir = &tmp2.0;
    git(dir, &["init", "-q"]);
    commit(dir, &[("F.ths/nedc/dp", 3.65), ("F.ecvt/a", 1.0)], "first");
    commit(
        dir,
        &[("F.ths/nedc/dp", 3.60)],
        "moves F.ths/nedc/dp; drops F.ecvt/*",
    );
    let (ok, out) = check(dir, None);
    assert!(ok, "{out}");
    // A removal left unnamed fails; the range limits what is checked.
    commit(
        dir,
        &[("F.ths/nedc/dp", 3.60), ("G.1/a", 2.0)],
        "adds G.1/a",
    );
    commit(dir, &[("G.1/a", 2.0)], "tidy");
    let (ok, out) = check(dir, None);
    assert!(!ok && out.contains("F.ths/nedc/dp: removed"), "{out}");
    let (ok, out) = check(dir, Some("HEAD~1"));
    assert!(ok, "HEAD~1 and its ancestors name what they move: {out}");
    let (ok, out) = check(dir, Some("HEAD~1..HEAD"));
    assert!(!ok && out.contains("tidy"), "{out}");
}

#[test]
fn without_history_the_check_says_so_and_passes() {
    let tmp = TempDir::new("snapshot-moves-nogit");
    let (ok, out) = check(&tmp.0, None);
    assert!(
        ok && out.contains("not checked: not a git repository"),
        "{out}"
    );
}

#[test]
fn a_shallow_clone_without_the_parents_says_so_and_passes() {
    let tmp = TempDir::new("snapshot-moves-full");
    let dir = &tmp.0;
    git(dir, &["init", "-q"]);
    commit(dir, &[("5.5/V", 4.6)], "first");
    commit(dir, &[("5.5/V", 4.7)], "moves it unnamed");
    let (ok, _) = check(dir, None);
    assert!(!ok, "the full history fails");
    let shallow = TempDir::new("snapshot-moves-shallow");
    let url = format!("file://{}", dir.display());
    let clone = shallow.0.join("c");
    git(
        &shallow.0,
        &["clone", "-q", "--depth", "1", &url, clone.to_str().unwrap()],
    );
    let (ok, out) = check(&clone, None);
    assert!(ok && out.contains("not checked: shallow clone"), "{out}");
}
