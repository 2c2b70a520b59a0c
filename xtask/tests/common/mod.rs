//! Helpers the command-line tests share.

use std::process::Command;

/// Runs the built `xtask` with `args`: whether it succeeded, its stdout and its stderr.
#[allow(dead_code)]
pub fn xtask(args: &[&str]) -> (bool, String, String) {
    outcome(Command::new(env!("CARGO_BIN_EXE_xtask")).args(args))
}

/// Runs the built `xtask` in `dir` with `args`, its state directory (the journals of its
/// temporaries) in `dir/state` so nothing reaches the user's: success, stdout, stderr.
#[allow(dead_code)]
pub fn xtask_at(dir: &std::path::Path, args: &[&str]) -> (bool, String, String) {
    outcome(
        Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(args)
            .current_dir(dir)
            .env("XDG_STATE_HOME", dir.join("state")),
    )
}

/// Runs the built `xtask` with `args` and the environment variables `env` set.
#[allow(dead_code)]
pub fn xtask_env(args: &[&str], env: &[(&str, &str)]) -> (bool, String, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_xtask"));
    cmd.args(args);
    for (k, v) in env {
        cmd.env(k, v);
    }
    outcome(&mut cmd)
}

/// Runs the built `xtask` with `args`, which must succeed and print JSON: the JSON.
#[allow(dead_code)]
pub fn xtask_json(args: &[&str]) -> serde_json::Value {
    let (ok, out, err) = xtask(args);
    assert!(ok, "xtask {}: {err}", args.join(" "));
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("xtask {}: not JSON: {e}", args.join(" ")))
}

fn outcome(cmd: &mut Command) -> (bool, String, String) {
    let out = cmd.output().expect("xtask runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every file under `dir` with its bytes (`dir/state` left out), to tell that nothing changed.
#[allow(dead_code)]
pub fn snapshot(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    fn walk(
        root: &std::path::Path,
        d: &std::path::Path,
        out: &mut std::collections::BTreeMap<String, Vec<u8>>,
    ) {
        let Ok(entries) = std::fs::read_dir(d) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p == root.join("state") {
                continue;
            }
            let meta = std::fs::symlink_metadata(&p).unwrap();
            if meta.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().display().to_string();
                out.insert(rel, std::fs::read(&p).unwrap_or_default());
            }
        }
    }
    let mut out = std::collections::BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Every entry under `dir` named as a temporary of this program, and every journal left in
/// `dir/state`.
#[allow(dead_code)]
pub fn leftovers(dir: &std::path::Path) -> Vec<String> {
    fn walk(d: &std::path::Path, out: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(d) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if e.file_name().to_string_lossy().contains("-hybrid-ems-") {
                out.push(p.display().to_string());
            }
            if std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_dir()) {
                walk(&p, out);
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, &mut out);
    if let Ok(journals) = std::fs::read_dir(dir.join("state/hybrid-ems/temps")) {
        out.extend(journals.flatten().map(|e| e.path().display().to_string()));
    }
    out
}
