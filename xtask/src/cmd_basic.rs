//! The small subcommands: cycles, validate, simulate without a controller (through
//! `cmd_rules`), engine.

use crate::output::{check_files, load_vehicle, paths_of, program, write_atomic};
use hybrid_ems::Context;
use std::path::Path;

pub fn cycles(json: bool) -> Result<(), String> {
    let s = hybrid_ems::cycles().map_err(|e| e.to_string())?;
    if json {
        say!(
            "{}",
            serde_json::to_string_pretty(&s).map_err(|e| e.to_string())?
        );
    } else {
        say!("{}", hybrid_ems::cycles_text(&s).trim_end());
    }
    Ok(())
}

/// Checks a vehicle (assembled whole), a component or a controller file.
/// `import fastsim FILE [--out FILE.json]`: the vehicle JSON on stdout, or written atomically
/// to `--out` (refused where it would overwrite the FASTSim file itself).
pub fn import_fastsim(file: &Path, out: Option<&Path>) -> Result<(), String> {
    let inputs = [vec![(
        format!("import fastsim {}", file.display()),
        file.to_path_buf(),
    )]];
    check_files(paths_of(&inputs), &[("--out", out)])?;
    let json = hybrid_ems::import_fastsim(file).map_err(|e| e.to_string())?;
    // The result must load as a vehicle here, so an import never writes a file that fails.
    hybrid_ems::Vehicle::from_json(&json, &file.display().to_string())
        .map_err(|e| e.to_string())?;
    match out {
        Some(path) => {
            write_atomic(path, json.as_bytes())?;
            eprintln!("wrote {}", path.display());
        }
        None => crate::output::say(json.trim_end()),
    }
    Ok(())
}

pub fn validate(file: &Path) -> Result<(), String> {
    let v = hybrid_ems::validate(file).map_err(|e| e.to_string())?;
    eprintln!("{}", v.what);
    for w in &v.warnings {
        eprintln!("warning: {w}");
    }
    say!("ok");
    Ok(())
}

/// Facts of the engine map that SPEC §1 quotes: idle fuel, sweet spot, fuel on the OOL.
pub fn engine(vehicle: &str, json: bool) -> Result<(), String> {
    let v = load_vehicle(vehicle)?;
    let out = hybrid_ems::engine_facts(&v, &Context::new(program())).map_err(|e| e.to_string())?;
    if json {
        say!(
            "{}",
            serde_json::to_string_pretty(&out.result).map_err(|x| x.to_string())?
        );
    } else {
        say!("{}", out.report);
    }
    Ok(())
}
