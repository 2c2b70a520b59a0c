//! The front ends come in through one door: the CLI (xtask), the Python package and the study
//! crate depend on the project's library crates only through `hybrid-ems` (plus `outputs`,
//! the file-writing rules, and `study`); no command module imports another. Read from the
//! Cargo.toml files and the sources, so the rule cannot silently erode.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The crates below the front door: a front end names none of them.
const LOWER: [&str; 11] = [
    "api",
    "components",
    "cycles",
    "fastsim",
    "drivetrain",
    "interp",
    "problem",
    "dp",
    "rules",
    "performance",
    "sweep",
];

/// The modules of xtask that are not commands: the entry point, the rendering helpers and the
/// temporary-file journal.
const NOT_COMMANDS: [&str; 3] = ["main", "output", "temps"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

/// The crate names of a manifest's `[dependencies]` table (`name.workspace = true`,
/// `name = { ... }`, `name = "1"`).
fn dependencies(manifest: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut inside = false;
    for line in manifest.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            inside = line == "[dependencies]";
            continue;
        }
        if !inside || line.is_empty() || line.starts_with('#') {
            continue;
        }
        let name: String = line
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '-' || *c == '_')
            .collect();
        if !name.is_empty() {
            out.insert(name);
        }
    }
    out
}

/// The lower crates `manifest` depends on beyond `allowed`.
fn lower_in(manifest: &Path, allowed: &[&str]) -> Vec<String> {
    let text =
        std::fs::read_to_string(manifest).unwrap_or_else(|e| panic!("{}: {e}", manifest.display()));
    dependencies(&text)
        .into_iter()
        .filter(|d| LOWER.contains(&d.as_str()) && !allowed.contains(&d.as_str()))
        .collect()
}

#[test]
fn front_ends_depend_on_no_lower_crate() {
    let r = root();
    let mut bad = Vec::new();
    for manifest in [
        r.join("xtask/Cargo.toml"),
        r.join("crates/python/Cargo.toml"),
        r.join("crates/study/Cargo.toml"),
    ] {
        for d in lower_in(&manifest, &[]) {
            bad.push(format!(
                "{}: [dependencies] names `{d}`",
                manifest.display()
            ));
        }
    }
    assert!(
        bad.is_empty(),
        "front ends go through hybrid-ems:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_check_sees_a_lower_crate() {
    let manifest = "[package]\nname = \"x\"\n[dependencies]\nhybrid-ems.workspace = true\n\
                    # a comment\nrules = { path = \"../rules\" }\n[dev-dependencies]\ndp.workspace = true\n";
    let found: Vec<String> = dependencies(manifest)
        .into_iter()
        .filter(|d| LOWER.contains(&d.as_str()))
        .collect();
    assert_eq!(found, ["rules"], "dev-dependencies are the tests' own");
}

/// Every `.rs` file under `dir`.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The names `use hybrid_ems::bench::{...}` brings into a file: the curated parts the bench
/// times, re-exported by hybrid-ems under the lower crates' names.
fn bench_names(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut rest = text;
    while let Some(i) = rest.find("use hybrid_ems::bench::") {
        rest = &rest[i + "use hybrid_ems::bench::".len()..];
        let end = rest.find(';').unwrap_or(rest.len());
        for name in rest[..end].split(|c: char| !(c.is_alphanumeric() || c == '_')) {
            out.insert(name.to_owned());
        }
    }
    out
}

/// The modules `text` declares (`mod sweep;`): a path from one of them is local.
fn local_modules(text: &str) -> BTreeSet<String> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("mod ")?.strip_suffix(';'))
        .map(str::to_owned)
        .collect()
}

/// The lower crates `text` names as a path root (`rules::simulate`, `use drivetrain::X`).
fn lower_paths(text: &str) -> BTreeSet<&'static str> {
    let mut allowed = bench_names(text);
    allowed.extend(local_modules(text));
    let mut out = BTreeSet::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or_default();
        for name in LOWER {
            let pat = format!("{name}::");
            let mut from = 0;
            while let Some(i) = code[from..].find(&pat) {
                let at = from + i;
                let before = code[..at].chars().next_back();
                let rooted = before.is_none_or(|c| !(c.is_alphanumeric() || c == '_' || c == ':'));
                if rooted && !allowed.contains(name) {
                    out.insert(name);
                }
                from = at + pat.len();
            }
        }
    }
    out
}

#[test]
fn commands_the_python_package_and_the_study_name_no_lower_crate() {
    let r = root();
    let mut files = Vec::new();
    sources(&r.join("xtask/src"), &mut files);
    sources(&r.join("crates/python/src"), &mut files);
    sources(&r.join("crates/study/src"), &mut files);
    assert!(files.len() > 50, "the sources were found: {}", files.len());
    let mut bad = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).expect("readable");
        for name in lower_paths(&text) {
            bad.push(format!("{}: names `{name}::`", f.display()));
        }
    }
    assert!(
        bad.is_empty(),
        "commands go through hybrid_ems:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_source_check_sees_a_lower_path() {
    assert_eq!(
        lower_paths("let r = rules::simulate(x);"),
        BTreeSet::from(["rules"])
    );
    assert!(lower_paths("use hybrid_ems::Powertrain; // drivetrain::X").is_empty());
    assert!(
        lower_paths("use hybrid_ems::bench::{dp, problem};\nproblem::build(); dp::solve();")
            .is_empty()
    );
    assert!(lower_paths("hybrid_ems::fuzz::all()").is_empty());
    assert!(lower_paths("mod sweep;\nwrap(sweep::sweep)").is_empty());
}

/// The command modules of xtask: its top-level files and folders, less [`NOT_COMMANDS`].
fn command_modules(src: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(src).expect("xtask/src").flatten() {
        let name = e
            .file_name()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if !NOT_COMMANDS.contains(&name.as_str()) {
            out.push(name);
        }
    }
    out.sort();
    out
}

#[test]
fn no_command_imports_another() {
    let src = root().join("xtask/src");
    let commands = command_modules(&src);
    assert!(commands.len() >= 8, "{commands:?}");
    let mut bad = Vec::new();
    for c in &commands {
        let mut files = Vec::new();
        let file = src.join(format!("{c}.rs"));
        if file.exists() {
            files.push(file);
        }
        sources(&src.join(c), &mut files);
        for f in files {
            let text = std::fs::read_to_string(&f).expect("readable");
            for other in commands.iter().filter(|o| *o != c) {
                if text.contains(&format!("crate::{other}::"))
                    || text.contains(&format!("crate::{other};"))
                {
                    bad.push(format!("{}: imports the command `{other}`", f.display()));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
