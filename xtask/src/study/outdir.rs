//! The study's output directory: where it is, whether this program may replace it (its
//! manifest says what it wrote), and the swap that puts a new output in place atomically.

use super::saved::Manifest;
use crate::temps::{self, Temp};
use std::path::{Path, PathBuf};

/// The manifest in every output directory this program writes; its presence and its file
/// list are what allow a later run to replace the directory.
pub const MANIFEST: &str = ".hybrid-ems-study.json";

/// The output directory: the default under the project's own `target/`, else the user's
/// path against the current directory. It must name a directory (not end in `..`), and
/// its parent is resolved, so `X/.` and `a/b/..` cannot reach beyond what they name.
pub fn resolve(arg: Option<&Path>) -> Result<PathBuf, String> {
    let Some(arg) = arg else {
        return Ok(crate::project_root().join("target").join("study"));
    };
    let cwd = std::env::current_dir().map_err(|e| format!("current directory: {e}"))?;
    let abs = cwd.join(arg);
    let (Some(parent), Some(name)) = (abs.parent(), abs.file_name()) else {
        return Err(format!(
            "--out {}: names no directory of its own (it ends in `..` or is the root); \
             name the directory itself",
            arg.display()
        ));
    };
    std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    let parent = parent
        .canonicalize()
        .map_err(|e| format!("{}: {e}", parent.display()))?;
    let out = parent.join(name);
    // A symlink to a directory: the directory is the output, the link stays.
    match std::fs::symlink_metadata(&out) {
        Ok(m) if m.file_type().is_symlink() => out
            .canonicalize()
            .map_err(|e| format!("--out {}: {e}", arg.display())),
        _ => Ok(out),
    }
}

/// What an existing output holds: nothing, or an earlier run of ours (its manifest).
#[derive(Debug)]
pub enum Existing {
    /// No directory, or an empty one.
    Nothing,
    /// One this program wrote, with every file in it listed in its manifest.
    Ours(Manifest),
    /// Foreign content, replaced because the user passed `--force`.
    Forced,
}

/// Whether `files` are exactly what studies wrote before they had a manifest.
fn legacy_layout(files: &[String]) -> bool {
    files.iter().all(|f| {
        matches!(f.as_str(), "REPORT.md" | "summary.json" | "timings.json")
            || (f.starts_with("figures/") && f.ends_with(".svg") && f.matches('/').count() == 1)
            || (f.starts_with("csv/") && f.ends_with(".csv") && f.matches('/').count() == 1)
    })
}

/// Decides whether `out` may be replaced: refused if it is not a directory, or holds any
/// file this program did not write (the manifest lists what it wrote), unless `force`.
/// `legacy` (the default output under the project's `target/`) also accepts an output of
/// the studies before manifests, recognised by its layout.
pub fn check(out: &Path, force: bool, legacy: bool) -> Result<Existing, String> {
    let meta = match std::fs::metadata(out) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Existing::Nothing),
        Err(e) => return Err(format!("{}: {e}", out.display())),
    };
    if !meta.is_dir() {
        return Err(format!(
            "{}: exists and is not a directory; the study writes a directory (choose another --out)",
            out.display()
        ));
    }
    let mut files = Vec::new();
    list_files(out, Path::new(""), &mut files)
        .map_err(|e| format!("{}: cannot read: {e}", out.display()))?;
    if files.is_empty() {
        return Ok(Existing::Nothing);
    }
    let manifest = std::fs::read_to_string(out.join(MANIFEST))
        .ok()
        .and_then(|t| serde_json::from_str::<Manifest>(&t).ok())
        .filter(Manifest::is_sane);
    let foreign = match &manifest {
        Some(m) => {
            let ours = &m.files;
            files
                .iter()
                .find(|f| f.as_str() != MANIFEST && !ours.contains(f))
                .cloned()
        }
        None => files.first().cloned(),
    };
    match (foreign, manifest) {
        (None, Some(m)) => Ok(Existing::Ours(m)),
        (Some(_), None) if legacy && legacy_layout(&files) => Ok(Existing::Nothing),
        (_, _) if force => Ok(Existing::Forced),
        (Some(f), m) => Err(format!(
            "{}: holds `{f}`, which {}; the study replaces only its own output. Choose a new \
             or empty directory for --out, or pass --force to replace it whole",
            out.display(),
            if m.is_some() {
                "an earlier study did not write"
            } else {
                "this program did not write (no manifest)"
            }
        )),
        (None, None) => Err(format!("{}: unreadable manifest", out.display())),
    }
}

/// Every file under `dir` (symlinks count as files), as paths relative to the output.
pub fn list_files(dir: &Path, rel: &Path, out: &mut Vec<String>) -> std::io::Result<()> {
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        let rel = rel.join(e.file_name());
        if e.file_type()?.is_dir() {
            list_files(&e.path(), &rel, out)?;
        } else {
            out.push(rel.to_string_lossy().into_owned());
        }
    }
    out.sort();
    Ok(())
}

fn name_of(out: &Path) -> String {
    out.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "study".into())
}

/// Cleans what killed runs left beside `out`: temporaries of ours (our name, a dead owner,
/// our manifest inside) are removed; an old output moved aside is put back if no output
/// took its place.
pub fn clean_stale(out: &Path) {
    let (Some(parent), name) = (out.parent(), name_of(out)) else {
        return;
    };
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let entry = e.file_name().to_string_lossy().into_owned();
        let Some((kind, pid)) = temps::owner(&entry, &name, &["tmp", "old"]) else {
            continue;
        };
        let path = e.path();
        if temps::alive(pid) || !path.join(MANIFEST).is_file() {
            continue;
        }
        if kind == "old" && std::fs::symlink_metadata(out).is_err() {
            if std::fs::rename(&path, out).is_ok() {
                eprintln!(
                    "study: put back {} (an earlier run was killed while replacing it)",
                    out.display()
                );
            }
        } else if std::fs::remove_dir_all(&path).is_ok() {
            eprintln!("study: removed {} left by a killed run", path.display());
        }
    }
}

/// A fresh temporary output directory beside `out`, removed on error or signal.
pub fn temp_beside(out: &Path) -> Result<Temp, String> {
    let parent = out.parent().unwrap_or(Path::new("."));
    let tmp = Temp::new(parent.join(temps::name_for(&name_of(out), "tmp")));
    let _ = std::fs::remove_dir_all(tmp.path());
    for sub in ["figures", "csv"] {
        std::fs::create_dir_all(tmp.path().join(sub))
            .map_err(|e| format!("{}: {e}", tmp.path().display()))?;
    }
    Ok(tmp)
}

/// Puts the finished `tmp` in place of `out`: the old output is renamed aside, the new one
/// renamed in, then the old one deleted. At every instant one complete output exists under
/// `out` or, killed between the two renames, aside (and the next run puts it back).
pub fn swap(tmp: Temp, out: &Path) -> Result<(), String> {
    let parent = out.parent().unwrap_or(Path::new("."));
    let aside = parent.join(temps::name_for(&name_of(out), "old"));
    let had_old = std::fs::symlink_metadata(out).is_ok();
    let old = temps::critical(|registry| {
        if had_old {
            std::fs::rename(out, &aside)
                .map_err(|e| format!("{}: cannot move aside: {e}", out.display()))?;
            registry.push(aside.clone());
        }
        if let Err(e) = std::fs::rename(tmp.path(), out) {
            if had_old {
                let _ = std::fs::rename(&aside, out);
                registry.retain(|p| *p != aside);
            }
            return Err(format!(
                "{}: cannot put the new output in place: {e}",
                out.display()
            ));
        }
        registry.retain(|p| p != tmp.path());
        Ok(had_old.then(|| aside.clone()))
    })?;
    if let Some(old) = old {
        // Registered above: removed here, or by the signal handler if interrupted now.
        drop(Temp::adopt(old));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::legacy_layout;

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
}
