//! Test helpers: the one way a test reaches `../shared` beside the repository, and the
//! peak memory of a piece of work measured in a child process ([`peak`]), and the scan for
//! non-finite numbers in what the program writes ([`finite`]).
//!
//! A fresh clone has no `../shared`, and the README's `cargo test --workspace --release` must
//! pass there: a test that needs it calls [`shared`], which returns the path when it exists and
//! otherwise prints `SKIP: <test>: needs ../shared/<rel>` to stderr and returns `None`. CI sets
//! `HYBRID_EMS_REQUIRE_SHARED=1` (`.ci/run`), and then a missing file is a failure, so those
//! tests really run there.
//!
//! ```no_run
//! let Some(path) = test_support::shared("cycles/us06.csv") else { return };
//! let text = std::fs::read_to_string(path).unwrap();
//! ```

pub mod finite;
pub mod peak;

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The environment variable that turns a skip into a failure.
pub const REQUIRE_VAR: &str = "HYBRID_EMS_REQUIRE_SHARED";

/// The workspace root (this crate is `crates/test-support`).
pub fn workspace_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| here.to_path_buf())
}

/// A file of the repository itself, e.g. `data/advisor/FC_INSIGHT.json`.
pub fn project_file(rel: &str) -> PathBuf {
    workspace_root().join(rel)
}

/// `../shared/<rel>` when it exists; otherwise a visible skip (`None`), or a panic when
/// `HYBRID_EMS_REQUIRE_SHARED=1`.
pub fn shared(rel: &str) -> Option<PathBuf> {
    let require = std::env::var(REQUIRE_VAR).is_ok_and(|v| v.trim() == "1");
    let test = std::thread::current()
        .name()
        .unwrap_or("this test")
        .to_owned();
    match locate(&workspace_root().join("..").join("shared"), rel, require) {
        Ok(path) => Some(path),
        Err(why) => {
            // Straight to the stderr handle, not `eprintln!`: the test harness captures the
            // macros' output of a passing test, and a skip must be seen.
            let _ = writeln!(std::io::stderr(), "SKIP: {test}: {why}");
            None
        }
    }
}

/// The path of `rel` in `dir` if it exists; else why not (`Err`), or a panic if `require`.
pub fn locate(dir: &Path, rel: &str, require: bool) -> Result<PathBuf, String> {
    let path = dir.join(rel);
    if path.exists() {
        return Ok(path);
    }
    assert!(
        !require,
        "needs ../shared/{rel} ({} is missing) and {REQUIRE_VAR}=1 is set",
        path.display()
    );
    Err(format!(
        "needs ../shared/{rel} (not found beside the repository)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn present_file_is_returned() {
        let dir = workspace_root();
        assert_eq!(locate(&dir, "Cargo.toml", true), Ok(dir.join("Cargo.toml")));
    }

    #[test]
    fn missing_file_skips_without_the_requirement() {
        let why = locate(&workspace_root(), "no/such/file.json", false).unwrap_err();
        assert!(why.contains("needs ../shared/no/such/file.json"), "{why}");
    }

    #[test]
    #[should_panic(expected = "needs ../shared/no/such/file.json")]
    fn missing_file_fails_with_the_requirement() {
        let _ = locate(&workspace_root(), "no/such/file.json", true);
    }
}

/// A fresh directory of a test's own under the system's temporary directory, named by `tag`
/// and the process id, emptied if an earlier run left it, removed when dropped.
#[derive(Debug)]
pub struct TempDir(pub PathBuf);

impl TempDir {
    /// Creates the directory (panics if it cannot: a test's setup failing).
    pub fn new(tag: &str) -> Self {
        let p = std::env::temp_dir().join(format!("hybrid-ems-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("temporary directory");
        TempDir(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
