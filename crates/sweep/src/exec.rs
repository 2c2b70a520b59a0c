//! Running a shard on all cores with resume, and merging shards into one table.

use crate::error::SweepError;
use crate::run::{DesignResult, Row};
use crate::setup::Sweep;
use crate::store::{self, Marker, Shard, Writer};
use crate::table;
use rayon::prelude::*;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Designs of this shard.
    pub designs: usize,
    /// Designs run now.
    pub ran: usize,
    /// Designs found finished by an earlier run.
    pub resumed: usize,
    /// Design files that could not be used and were rerun.
    pub unusable: Vec<PathBuf>,
    /// Rows in the tables.
    pub rows: usize,
}

/// The settings of a run: the sweep as read, what it was read from, the shard.
pub fn settings(sweep: &Sweep, shard: &str) -> Value {
    json!({
        "command": "sweep",
        "sweep_file": sweep.origin,
        "fingerprint": sweep.fingerprint,
        "sweep": sweep.file,
        "vehicle": {"given": sweep.file.vehicle, "loaded_as": sweep.base_label, "sha256": sweep.vehicle_sha256},
        "cycles": sweep.cycles.iter().map(|c| json!({"given": c.label, "sha256": c.sha256})).collect::<Vec<_>>(),
        "n_designs": sweep.n_designs(),
        "shard": shard,
        "sharding": "design i belongs to shard (i mod N) + 1",
        "program": {"name": "hybrid-ems sweep", "version": env!("CARGO_PKG_VERSION")},
    })
}

/// Runs the designs of `shard` not finished yet into `dir`, on every core, then writes
/// the tables. `on_done(done, total)` is called after each design's file is written.
pub fn run(
    sweep: &Sweep,
    dir: &Path,
    shard: Shard,
    w: &dyn Writer,
    on_done: &(dyn Fn(usize, usize) + Sync),
) -> Result<Outcome, SweepError> {
    run_until(sweep, dir, shard, w, on_done, &|| false)
}

/// [`run`], stopping between designs once `stop()` says so: the designs running then
/// finish and are written (a rerun resumes after them), no other starts, no table is
/// written, and the result is [`SweepError::Stopped`]. The Python package's Ctrl-C.
pub fn run_until(
    sweep: &Sweep,
    dir: &Path,
    shard: Shard,
    w: &dyn Writer,
    on_done: &(dyn Fn(usize, usize) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Outcome, SweepError> {
    let marker = store::marker_for(sweep, &shard.to_string());
    store::open(dir, &marker, w)?;
    let ids = shard.ids(sweep.n_designs());
    let (done, unusable) = store::finished(dir, &sweep.fingerprint)?;
    let todo: Vec<usize> = ids
        .iter()
        .copied()
        .filter(|i| !done.contains_key(i))
        .collect();
    let resumed = ids.len() - todo.len();
    let count = AtomicUsize::new(resumed);
    on_done(resumed, ids.len());
    todo.par_iter().try_for_each(|id| {
        if stop() {
            return Err(SweepError::Stopped {
                done: count.load(Ordering::Relaxed),
                total: ids.len(),
            });
        }
        let r = sweep.run_design(*id);
        store::write_design(dir, &r, w)?;
        on_done(count.fetch_add(1, Ordering::Relaxed) + 1, ids.len());
        Ok::<(), SweepError>(())
    })?;
    let rows = finish(dir, &marker, &ids, &settings(sweep, &shard.to_string()), w)?;
    Ok(Outcome {
        designs: ids.len(),
        ran: todo.len(),
        resumed,
        unusable,
        rows,
    })
}

/// Writes the tables of `dir` from its design files, which must hold exactly `ids`.
fn finish(
    dir: &Path,
    marker: &Marker,
    ids: &[usize],
    settings: &Value,
    w: &dyn Writer,
) -> Result<usize, SweepError> {
    let (done, _) = store::finished(dir, &marker.fingerprint)?;
    let mut rows: Vec<Row> = Vec::new();
    for id in ids {
        let r = done.get(id).ok_or_else(|| SweepError::Store {
            path: store::design_path(dir, *id),
            detail: "missing after the run".into(),
        })?;
        rows.extend(r.rows.iter().cloned());
    }
    write_tables(dir, marker, &rows, settings, w)?;
    Ok(rows.len())
}

fn write_tables(
    dir: &Path,
    marker: &Marker,
    rows: &[Row],
    settings: &Value,
    w: &dyn Writer,
) -> Result<(), SweepError> {
    let err = |detail: String| SweepError::Store {
        path: dir.to_path_buf(),
        detail,
    };
    let csv = table::csv(&marker.axes, rows).map_err(err)?;
    let jsonl = table::jsonl(&marker.sweep, &marker.fingerprint, rows).map_err(err)?;
    let settings = serde_json::to_vec_pretty(settings).map_err(|e| err(e.to_string()))?;
    w.write(&[
        (&dir.join("results.csv"), &csv),
        (&dir.join("results.jsonl"), &jsonl),
        (&dir.join("settings.json"), &settings),
    ])
    .map_err(err)
}

/// What the CLI says of a design file a rerun could not use.
pub fn unusable_note(path: &Path) -> String {
    format!(
        "{} was unreadable or of another sweep; its design was run again",
        path.display()
    )
}

/// What a merge gathered.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// Designs in all.
    pub designs: usize,
    /// Rows in all.
    pub rows: usize,
}

/// Gathers the design files of `shards` into `out`'s tables: refused if the shards belong
/// to different sweeps, if a design is in two shards, or if any design is missing.
pub fn merge(out: &Path, shards: &[PathBuf], w: &dyn Writer) -> Result<Merged, SweepError> {
    if shards.is_empty() {
        return Err(SweepError::Merge("no shard directories given".into()));
    }
    let mut first: Option<(Marker, &PathBuf)> = None;
    let mut all: BTreeMap<usize, (DesignResult, &PathBuf)> = BTreeMap::new();
    for dir in shards {
        let m = store::read_marker(dir)?.ok_or_else(|| {
            SweepError::Merge(format!(
                "{}: not a sweep output (no {})",
                dir.display(),
                store::MARKER
            ))
        })?;
        if let Some((f, fdir)) = &first {
            if f.fingerprint != m.fingerprint {
                return Err(SweepError::Merge(format!(
                    "{} and {} hold different sweeps (`{}` and `{}`, or one edited between runs)",
                    fdir.display(),
                    dir.display(),
                    f.sweep,
                    m.sweep
                )));
            }
        }
        let (done, _) = store::finished(dir, &m.fingerprint)?;
        for (id, r) in done {
            if let Some((_, other)) = all.get(&id) {
                return Err(SweepError::Merge(format!(
                    "design {id} is in both {} and {}: give each shard once",
                    other.display(),
                    dir.display()
                )));
            }
            all.insert(id, (r, dir));
        }
        if first.is_none() {
            first = Some((m, dir));
        }
    }
    let Some((m, fdir)) = first else {
        return Err(SweepError::Merge("no shard directories given".into()));
    };
    let missing: Vec<usize> = (0..m.n_designs).filter(|i| !all.contains_key(i)).collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(usize::to_string).collect();
        let shard_n = Shard::parse(&m.shard).map(|s| s.n).unwrap_or(1);
        let mut which: Vec<usize> = missing.iter().map(|i| i % shard_n + 1).collect();
        which.dedup();
        which.sort_unstable();
        which.dedup();
        return Err(SweepError::Merge(format!(
            "{} of {} designs missing (design {}{}); they belong to shard(s) {} of {shard_n}: run or rerun those, or give their directories",
            missing.len(),
            m.n_designs,
            shown.join(", "),
            if missing.len() > 10 { ", …" } else { "" },
            which.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")
        )));
    }
    let merged = Marker {
        shard: "merged".into(),
        written_by: Some(outputs::Owner::new("sweep merge")),
        ..m.clone()
    };
    if shards.iter().any(|s| same_dir(s, out)) {
        return Err(SweepError::Merge(format!(
            "--out {} is one of the shards: merge into a directory of its own",
            out.display()
        )));
    }
    store::open(out, &merged, w)?;
    let mut settings: Value = std::fs::read(fdir.join("settings.json"))
        .ok()
        .and_then(|b| serde_json::from_slice(&b).ok())
        .unwrap_or_else(|| json!({"fingerprint": m.fingerprint}));
    settings["shard"] = json!("merged");
    settings["merged_from"] = json!(shards
        .iter()
        .map(|s| s.display().to_string())
        .collect::<Vec<_>>());
    let rows: Vec<Row> = all.into_values().flat_map(|(r, _)| r.rows).collect();
    write_tables(out, &merged, &rows, &settings, w)?;
    Ok(Merged {
        designs: m.n_designs,
        rows: rows.len(),
    })
}

fn same_dir(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}
