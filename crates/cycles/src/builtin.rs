//! The built-in cycles (NEDC and its parts, UDDS, FTP-75, HWFET, US06, WLTC class 3b), lookup
//! by name or path,
//! and the listing `cargo xtask cycles` prints.

use std::fmt::Write as _;
use std::path::Path;

use crate::cycle::{Cycle, CycleSummary, Phase};
use crate::error::CycleError;
use crate::load::{load, load_str, LoadOptions};
use crate::nedc::nedc;

/// EPA traces from the crates.io package fastsim-core 3.1.0 (see `data/ORIGIN.md`).
const UDDS_CSV: &str = include_str!("../data/udds.csv");
const HWFET_CSV: &str = include_str!("../data/hwfet.csv");
/// US06 (EPA) and WLTC class 3b (UN GTR 15) from NREL FASTSim's `fastsim-2` branch, copied
/// byte for byte (the WLTC keeps its byte-order mark and CRLF line ends; see `data/ORIGIN.md`).
const US06_CSV: &str = include_str!("../data/us06.csv");
const WLTC_3B_CSV: &str = include_str!("../data/wltc_3b.csv");

/// Names [`by_name`] knows.
const NAMES: [&str; 8] = [
    "nedc", "ece", "eudc", "udds", "ftp75", "hwfet", "us06", "wltc_3b",
];

/// FTP-75's cold transient phase: the UDDS's first 505 s, driven again hot after the soak.
const FTP_TRANSIENT_S: usize = 505;
/// FTP-75's engine-off soak between the UDDS and the hot transient (s).
pub const FTP_SOAK_S: f64 = 600.0;

/// The built-in cycle names: `nedc`, `ece`, `eudc`, `udds`, `ftp75`, `hwfet`, `us06`,
/// `wltc_3b`.
pub fn builtin_names() -> &'static [&'static str] {
    &NAMES
}

/// A built-in cycle by name (any case; `ftp-75` also works).
///
/// `ece` and `eudc` are the NEDC's urban part (the four ECE-15 cycles, 780 s, "city") and
/// extra-urban part (400 s, "highway"), with their gears; `ftp75` leaves the soak out (see
/// [`ftp75_with`]).
pub fn by_name(name: &str) -> Result<Cycle, CycleError> {
    match name.trim().to_ascii_lowercase().as_str() {
        "nedc" => Ok(nedc()),
        part @ ("ece" | "eudc") => {
            let cycle = nedc();
            Ok(cycle.phase(part).map(|p| cycle.slice(p)).unwrap_or(cycle))
        }
        "udds" => csv_trace(UDDS_CSV, "udds"),
        "hwfet" => csv_trace(HWFET_CSV, "hwfet"),
        "us06" => csv_trace(US06_CSV, "us06"),
        "wltc_3b" | "wltc-3b" => csv_trace(WLTC_3B_CSV, "wltc_3b"),
        "ftp75" | "ftp-75" => ftp75_with(&FtpOptions::default()),
        _ => Err(unknown(name)),
    }
}

fn unknown(name: &str) -> CycleError {
    CycleError::UnknownCycle {
        name: name.to_owned(),
        known: NAMES.join(", "),
    }
}

/// A shipped CSV trace, loaded as a user file would be, under its built-in name.
fn csv_trace(text: &str, name: &str) -> Result<Cycle, CycleError> {
    let mut cycle = load_str(
        text,
        &format!("built-in {name}.csv"),
        &LoadOptions::default(),
    )?;
    cycle.name = name.to_owned();
    Ok(cycle)
}

/// A built-in cycle if `name_or_path` names one, else the trace in that file, loaded with
/// default options. A built-in name wins over a file of that name; write `./nedc` for the file.
pub fn resolve(name_or_path: &str) -> Result<Cycle, CycleError> {
    match by_name(name_or_path) {
        Err(CycleError::UnknownCycle { .. }) => {
            let path = Path::new(name_or_path);
            if path.exists() {
                load(path, &LoadOptions::default())
            } else {
                Err(unknown(name_or_path))
            }
        }
        found => found,
    }
}

/// How to build FTP-75.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FtpOptions {
    /// Drive the 600 s engine-off soak as standstill (phase `soak`) instead of only
    /// reporting it in [`Cycle::soak_s`].
    pub include_soak: bool,
}

/// FTP-75: the UDDS (phases `ftp_transient_cold`, steps 0..505, and `ftp_stabilized`,
/// 505..1369), then its first 505 s again (`ftp_transient_hot`, 1369..1874). The 600 s soak
/// between is reported in `soak_s`, or driven as standstill if `opts.include_soak`.
pub fn ftp75_with(opts: &FtpOptions) -> Result<Cycle, CycleError> {
    let udds = by_name("udds")?;
    let cold = Phase::new("ftp_transient_cold", 0, FTP_TRANSIENT_S);
    let hot = udds.slice(&cold);
    let mut ftp = udds;
    let stabilized = Phase::new("ftp_stabilized", FTP_TRANSIENT_S, ftp.n_steps());
    ftp.name = "ftp75".into();
    ftp.phases = vec![cold, stabilized];
    if opts.include_soak {
        let start = ftp.n_steps();
        let soak = FTP_SOAK_S as usize;
        let v_end = ftp.speed_m_s.last().copied().unwrap_or(0.0);
        ftp.speed_m_s.resize(ftp.speed_m_s.len() + soak, v_end);
        ftp.grade.resize(ftp.grade.len() + soak, 0.0);
        ftp.phases.push(Phase::new("soak", start, start + soak));
    } else {
        ftp.soak_s = FTP_SOAK_S;
    }
    let start = ftp.n_steps();
    ftp.speed_m_s
        .extend_from_slice(hot.speed_m_s.get(1..).unwrap_or_default());
    ftp.grade.extend_from_slice(&hot.grade);
    ftp.phases.push(Phase::new(
        "ftp_transient_hot",
        start,
        start + hot.n_steps(),
    ));
    Ok(ftp)
}

/// FTP-75 with the soak driven as 600 s of standstill (phase `soak`, steps 1369..1969).
pub fn ftp75_with_soak() -> Result<Cycle, CycleError> {
    ftp75_with(&FtpOptions { include_soak: true })
}

/// The summary of every built-in cycle, in [`builtin_names`] order.
pub fn builtin_summaries() -> Result<Vec<CycleSummary>, CycleError> {
    NAMES
        .iter()
        .map(|n| by_name(n).map(|c| c.summary()))
        .collect()
}

/// The listing `cargo xtask cycles` prints: one line per cycle with its duration, distance,
/// top speed and idle share. For `--json`, serialize the summaries themselves.
pub fn format_summaries(summaries: &[CycleSummary]) -> String {
    let mut out = format!(
        "{:<12} {:>10} {:>13} {:>15} {:>6}\n",
        "cycle", "duration s", "distance km", "max speed km/h", "idle"
    );
    for s in summaries {
        // Writing to a String cannot fail.
        let _ = writeln!(
            out,
            "{:<12} {:>10.0} {:>13.3} {:>15.1} {:>5.1}%",
            s.name,
            s.duration_s,
            s.distance_km,
            s.max_speed_kmh,
            100.0 * s.idle_share
        );
    }
    out
}
