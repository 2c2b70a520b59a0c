//! One run of the study: the experiments chosen, run in parallel (the uncertainty experiment
//! after the others, on their rows), merged with the sections an `only` run keeps, and the
//! output written beside the target and swapped in whole.

use crate::experiments::{self, Ctx, Entry, UNCERTAINTY};
use crate::moves;
use crate::request::{Error, Event, StudyOutcome, StudyRequest};
use crate::row::{Row, WALL_CLOCK_S};
use crate::saved::{self, Saved};
use crate::thesis::Data;
use crate::{outdir, report};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

type Outcome = (String, String, Result<crate::row::Section, String>, f64);

/// The events callback of a run.
type Events<'a> = &'a (dyn Fn(Event<'_>) + Sync);

/// What every experiment of a run shares (each gets its own data besides, in its [`Ctx`]).
struct Shared<'a> {
    quick: bool,
    fine: bool,
    grid_j: f64,
    figures_dir: &'a Path,
    baseline: &'a [Row],
    events: Events<'a>,
}

/// Runs the chosen experiments in parallel, each on its data (`data`, in
/// [`experiments::entries()`] order) and announced to `events` as it starts and ends; each
/// section's rows are compared with the published numbers of its data.
fn run_all(chosen: &[&Entry], data: &[Data], shared: &Shared<'_>) -> Vec<Outcome> {
    chosen
        .par_iter()
        .map(|e| {
            let (id, title) = (e.id, e.title);
            let at = experiments::entries().iter().position(|x| x.id == id);
            let Some(data) = at.and_then(|i| data.get(i)) else {
                return (
                    id.into(),
                    title.into(),
                    Err(format!("no data of {id}")),
                    0.0,
                );
            };
            let ctx = Ctx {
                quick: shared.quick,
                fine: shared.fine,
                grid_j: shared.grid_j,
                figures_dir: shared.figures_dir,
                baseline: shared.baseline,
                events: shared.events,
                data,
            };
            (ctx.events)(Event::Started { id, title });
            let t = Instant::now();
            let res = (e.run)(&ctx).and_then(|mut s| {
                data.fill(&mut s.rows, !ctx.quick)?;
                Ok(s)
            });
            let seconds = t.elapsed().as_secs_f64();
            let ok = res.is_ok();
            (ctx.events)(Event::Finished {
                id,
                title,
                ok,
                seconds,
            });
            (id.to_string(), title.to_string(), res, seconds)
        })
        .collect()
}

/// The sections of the new output in report order: the fresh ones, and with `only` the
/// earlier output's other sections (their files copied into `tmp`).
fn merge(
    fresh: Vec<Saved>,
    earlier: Option<&[Saved]>,
    out: &Path,
    tmp: &Path,
) -> Result<Vec<Saved>, String> {
    let Some(kept) = earlier else {
        return Ok(fresh);
    };
    let mut all = Vec::new();
    for e in experiments::entries() {
        if let Some(s) = fresh.iter().find(|s| s.id == e.id) {
            all.push(s.clone());
        } else if let Some(s) = kept.iter().find(|s| s.id == e.id) {
            s.copy_files(out, tmp)?;
            all.push(s.clone());
        }
    }
    Ok(all)
}

/// The output directory, checked (its paths against the repository's files the study reads,
/// then whether the study may replace it), the temporary the new output is built in, and
/// with `only` the sections of the earlier output to keep.
fn prepare(
    a: &StudyRequest,
    events: Events<'_>,
) -> Result<(PathBuf, outputs::Temp, Option<Vec<Saved>>), String> {
    let spelling = &a.caller.spelling;
    let out = outdir::resolve(a.out.as_deref(), spelling)?;
    let root = outdir::repository();
    let mut paths = outputs::RunPaths::new();
    let shown = a.out.as_deref().unwrap_or(&out);
    paths.output_dir(format!("{} {}", spelling.out, shown.display()), &out);
    for dir in ["studies", "sweeps"] {
        let path = root.join(dir);
        paths.input_dir(
            format!("the repository's {dir}/ ({})", path.display()),
            &path,
        );
    }
    paths.check().map_err(|e| e.to_string())?;
    outputs::clean_beside(&out);
    let existing = outdir::check(&out, spelling, a.force, a.out.is_none())?;
    let earlier = match &existing {
        outputs::Existing::Ours(m) => match saved::sections(m, &out, spelling) {
            Ok(kept) => a.only.is_some().then_some(kept),
            Err(_) if a.force => None,
            Err(e) => return Err(e),
        },
        outputs::Existing::Forced(_) => {
            events(Event::Replacing { out: &out });
            None
        }
        outputs::Existing::Nothing => None,
    };
    let tmp = outputs::temp_beside(&out).map_err(|e| e.to_string())?;
    for sub in ["figures", "csv"] {
        std::fs::create_dir_all(tmp.path().join(sub))
            .map_err(|e| format!("{}: {e}", tmp.path().display()))?;
    }
    Ok((out, tmp, earlier))
}

/// Runs the study `a` asks for; `events` hears each experiment start and end and every
/// warning (from the threads the experiments run on).
///
/// The output directory is replaced only if it is empty, missing, or a study's own output
/// (its manifest lists every file in it), or with `force`; with `only`, the sections not
/// rerun are kept from it. The new output is built beside it and swapped in whole, so an
/// error, or a callback that unwinds to stop the run, leaves the old output as it was and
/// no temporary behind. Experiments that fail are in [`StudyOutcome::failed`]; the output is
/// written all the same.
pub fn run(a: &StudyRequest, events: Events<'_>) -> Result<StudyOutcome, Error> {
    let started = Instant::now();
    let chosen =
        experiments::select(a.only.as_deref(), a.caller.spelling.only).map_err(Error::Selection)?;
    let data = experiments::data().map_err(Error::Data)?;
    let (out, tmp, earlier) = prepare(a, events).map_err(Error::Output)?;
    let grid_j = if a.quick { 1000.0 } else { 100.0 };
    let figures_dir = tmp.path().join("figures");
    let ctx = |baseline| Shared {
        quick: a.quick,
        fine: a.fine,
        grid_j,
        figures_dir: &figures_dir,
        baseline,
        events,
    };
    // The uncertainty experiment varies the others' thesis numbers: it runs after them, on
    // their fresh rows or, with `only`, on those the earlier output keeps.
    let (last, first): (Vec<_>, Vec<_>) = chosen.into_iter().partition(|e| e.id == UNCERTAINTY);
    let mut results = run_all(&first, &data, &ctx(&[]));
    if !last.is_empty() {
        let fresh = results.iter().filter_map(|(_, _, r, _)| r.as_ref().ok());
        let mut baseline: Vec<Row> = fresh.flat_map(|s| s.rows.iter().cloned()).collect();
        for s in earlier.iter().flatten() {
            if !results.iter().any(|(id, _, _, _)| *id == s.id) {
                baseline.extend(s.rows.iter().cloned());
            }
        }
        results.extend(run_all(&last, &data, &ctx(&baseline)));
    }
    let total = started.elapsed().as_secs_f64();
    let sections = write(a, &results, earlier.as_deref(), &out, tmp, (grid_j, total))
        .map_err(Error::Output)?;
    let failed = results
        .iter()
        .filter_map(|(id, _, r, _)| r.as_ref().err().map(|e| (id.clone(), e.clone())))
        .collect();
    let rows = sections
        .iter()
        .flat_map(|s| s.rows.iter())
        .filter(|r| r.unit != WALL_CLOCK_S)
        .cloned()
        .collect();
    Ok(StudyOutcome {
        out,
        rows,
        ran: results.len(),
        kept: sections.len() - results.len(),
        total_seconds: total,
        failed,
    })
}

/// Writes the output of `results` (and the sections kept from `earlier`) into `tmp` and
/// swaps it in for `out`; returns the sections of the report.
fn write(
    a: &StudyRequest,
    results: &[Outcome],
    earlier: Option<&[Saved]>,
    out: &Path,
    tmp: outputs::Temp,
    (grid_j, total): (f64, f64),
) -> Result<Vec<Saved>, String> {
    let run = &a.caller.command;
    let mut fresh = Vec::new();
    for (id, title, res, secs) in results {
        if let Ok(sec) = res {
            for (file, bytes) in &sec.csv {
                std::fs::write(tmp.path().join("csv").join(file), bytes)
                    .map_err(|e| format!("{file}: {e}"))?;
            }
        }
        fresh.push(Saved::new(id, title, run, *secs, res));
    }
    let sections = merge(fresh, earlier, out, tmp.path())?;
    let rows: Vec<&Row> = sections.iter().flat_map(|s| s.rows.iter()).collect();
    // Rows in seconds are the optimiser's wall-clock times, which vary run to run: they go to
    // timings.json with the experiments' times, so two runs write byte-identical summaries.
    let (timed, rows): (Vec<&Row>, Vec<&Row>) =
        rows.into_iter().partition(|r| r.unit == WALL_CLOCK_S);
    let settings = crate::settings::study(
        a.quick,
        a.fine,
        a.only.as_deref(),
        grid_j,
        &a.caller.program,
    );
    let summary = serde_json::json!({ "settings": settings, "rows": rows });
    let summary = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    std::fs::write(tmp.path().join("summary.json"), summary).map_err(|e| e.to_string())?;
    let timings: Vec<serde_json::Value> = results
        .iter()
        .map(|(id, _, _, secs)| serde_json::json!({ "id": id, "seconds": secs }))
        .collect();
    let timings = serde_json::json!({ "total_seconds": total, "dp_kernel": hybrid_ems::dp_kernel_in_use(), "experiments": timings, "rows": timed });
    let timings = serde_json::to_string_pretty(&timings).map_err(|e| e.to_string())?;
    std::fs::write(tmp.path().join("timings.json"), timings).map_err(|e| e.to_string())?;
    let md = report::markdown(&sections, run, results.len(), total) + &moves::section(&sections)?;
    std::fs::write(tmp.path().join("REPORT.md"), md).map_err(|e| e.to_string())?;
    // The manifest lists every file now in the output, whoever among the experiments and
    // the report wrote it: exactly what a later run may replace.
    let mut files =
        outputs::list_files(tmp.path()).map_err(|e| format!("{}: {e}", tmp.path().display()))?;
    files.retain(|f| f != outputs::MANIFEST);
    outputs::Manifest::new(outdir::NAME, files, saved::record(&sections))
        .write(tmp.path())
        .map_err(|e| e.to_string())?;
    outputs::swap(tmp, out).map_err(|e| e.to_string())?;
    Ok(sections)
}
