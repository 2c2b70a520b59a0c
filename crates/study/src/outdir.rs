//! The study's output directory: the default under the project's own `target/`, the layout
//! of studies from before manifests, and the study as a command of the `outputs` rules (it
//! replaces only a folder that is new, empty or its own earlier output).

use crate::request::Spelling;
use std::path::{Path, PathBuf};

/// The study as its manifest names it: a study's output is any front end's to replace.
pub const NAME: &str = "study";

/// The study, as its messages (in the caller's `spelling`) and its manifest name it.
pub fn command(spelling: &Spelling) -> outputs::Command<'static> {
    outputs::Command {
        name: NAME,
        option: spelling.out,
        force: Some(spelling.force),
    }
}

/// The repository the study was built from (its `studies/`, `sweeps/` and `target/`).
pub fn repository() -> PathBuf {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    crate_dir
        .parent()
        .and_then(Path::parent)
        .unwrap_or(crate_dir)
        .to_path_buf()
}

/// The output directory: the default under the repository's own `target/`, else the
/// user's path against the current directory (`outputs::resolve_dir`).
pub fn resolve(arg: Option<&Path>, spelling: &Spelling) -> Result<PathBuf, String> {
    match arg {
        None => Ok(repository().join("target").join("study")),
        Some(a) => outputs::resolve_dir(a, spelling.out).map_err(|e| e.to_string()),
    }
}

/// Whether `files` are exactly what studies wrote before they had a manifest.
fn legacy_layout(files: &[String]) -> bool {
    files.iter().all(|f| {
        matches!(f.as_str(), "REPORT.md" | "summary.json" | "timings.json")
            || (f.starts_with("figures/") && f.ends_with(".svg") && f.matches('/').count() == 1)
            || (f.starts_with("csv/") && f.ends_with(".csv") && f.matches('/').count() == 1)
    })
}

/// Decides whether the study may replace `out` (see `outputs::check_replace`); `legacy`
/// (the default output under the project's `target/`) also accepts an output of the studies
/// before manifests, recognised by its layout.
pub fn check(
    out: &Path,
    spelling: &Spelling,
    force: bool,
    legacy: bool,
) -> Result<outputs::Existing, String> {
    outputs::check_replace(out, &command(spelling), force, &|files| {
        legacy && legacy_layout(files)
    })
    .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::{legacy_layout, repository};

    #[test]
    fn only_the_pre_manifest_layout_counts_as_an_old_study() {
        let files = |f: &[&str]| f.iter().map(|s| (*s).to_string()).collect::<Vec<_>>();
        assert!(legacy_layout(&files(&[
            "REPORT.md",
            "summary.json",
            "figures/soc_V.svg",
            "csv/dp_nedc_model_V.csv"
        ])));
        assert!(!legacy_layout(&files(&["REPORT.md", "thesis.docx"])));
        assert!(!legacy_layout(&files(&["figures/sub/x.svg"])));
        assert!(!legacy_layout(&files(&["csv/data.xlsx"])));
    }

    #[test]
    fn the_repository_is_the_workspace_root() {
        let root = repository();
        assert!(root.join("Cargo.toml").is_file() && root.join("crates/study").is_dir());
    }
}
