//! The files a run reads, named as the user gave them: a vehicle file and the part files it
//! references, a cycle trace, a controller file (a preset or a built-in name reads none). The
//! front ends compare their outputs with these before anything runs (`outputs::RunPaths`), so
//! no output lands on an input.

use drivetrain::{dir_of, LIBRARY, PRESETS, SLOTS};
use std::path::{Path, PathBuf};

/// A file a run reads: how messages name it (`--vehicle v.json`), and its path.
pub type Input = (String, PathBuf);

/// The vehicle file `arg` names (none for a preset, or a path that does not exist, which the
/// loader reports) and every part file it references, each named after `option`.
pub fn vehicle(option: &str, arg: &str) -> Vec<Input> {
    let path = Path::new(arg);
    if PRESETS.iter().any(|(n, _)| *n == arg) || !path.exists() {
        return Vec::new();
    }
    let mut files = vec![(format!("{option} {arg}"), path.to_path_buf())];
    for (slot, part) in part_files(path) {
        let shown = format!("part `{slot}` of {option} {arg} ({})", part.display());
        files.push((shown, part));
    }
    files
}

/// The part files a vehicle file references (`{"part": "../parts/e.json"}`), against its
/// directory as the loader resolves them; library parts are none. An unreadable file lists
/// none (the loader reports it).
pub fn part_files(path: &Path) -> Vec<(&'static str, PathBuf)> {
    let Ok(text) = drivetrain::read_text(path) else {
        return Vec::new();
    };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Vec::new();
    };
    SLOTS
        .iter()
        .filter_map(|slot| {
            let name = v.get(*slot)?.get("part")?.as_str()?;
            let library = LIBRARY.iter().any(|(n, _)| *n == name);
            (!library).then(|| (*slot, dir_of(path).join(name)))
        })
        .collect()
}

/// The trace file `arg` names, unless it is a built-in cycle (which wins over a file of its
/// name, as `cycles::resolve` reads it).
pub fn cycle(option: &str, arg: &str) -> Vec<Input> {
    if cycles::builtin_names().contains(&arg) || !Path::new(arg).exists() {
        return Vec::new();
    }
    vec![(format!("{option} {arg}"), PathBuf::from(arg))]
}

/// The controller file `arg` names, unless it is a built-in controller.
pub fn controller(option: &str, arg: &str) -> Vec<Input> {
    let name = arg.trim().to_ascii_lowercase().replace('_', "-");
    if rules::CONTROLLER_NAMES.contains(&name.as_str()) || !Path::new(arg).exists() {
        return Vec::new();
    }
    vec![(format!("{option} {arg}"), PathBuf::from(arg))]
}
