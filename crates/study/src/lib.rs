//! `cargo xtask study`: every experiment of the thesis (SPEC §4), compared, with figures.

mod bars;
mod colour_map;
mod contour;
mod experiments;
pub(crate) mod figures;
pub(crate) mod outdir;
mod plots;
mod report;
pub(crate) mod saved;
mod tornado;

use clap::Args;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use saved::Saved;
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of the study.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Output directory, against the current directory (default: the project's
    /// `target/study`). Replaced at the end of a run only if it is empty or a study's own
    /// output; `--only` keeps the sections it does not rerun.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace `--out` even if it holds files the study did not write (they are deleted).
    #[arg(long)]
    pub force: bool,
    /// Comma-separated experiment ids to run (e.g. `5.5,6.2`); default all.
    #[arg(long)]
    pub only: Option<String>,
    /// A reduced study: coarse grid (1000 J), NEDC only.
    #[arg(long)]
    pub quick: bool,
    /// Add the 10 J grid to the grid-convergence series (about a minute more).
    #[arg(long)]
    pub fine: bool,
}

/// One row of `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    /// Stable id, e.g. `5.5/V`.
    pub id: String,
    /// What is measured.
    pub quantity: String,
    /// Unit of `ours` and `thesis`.
    pub unit: String,
    /// Our figure.
    pub ours: f64,
    /// The thesis's figure, where it gives one.
    pub thesis: Option<f64>,
}

impl Row {
    /// Fuel in l/100 km.
    pub fn fuel(id: impl Into<String>, ours: f64, thesis: Option<f64>) -> Self {
        Row {
            id: id.into(),
            quantity: "fuel".into(),
            unit: "l/100km".into(),
            ours,
            thesis,
        }
    }
    /// Fuel in grams.
    pub fn grams(id: impl Into<String>, ours: f64, thesis: Option<f64>) -> Self {
        Row {
            id: id.into(),
            quantity: "fuel".into(),
            unit: "g".into(),
            ours,
            thesis,
        }
    }
    /// Anything else.
    pub fn other(
        id: impl Into<String>,
        quantity: &str,
        unit: &str,
        ours: f64,
        thesis: Option<f64>,
    ) -> Self {
        Row {
            id: id.into(),
            quantity: quantity.into(),
            unit: unit.into(),
            ours,
            thesis,
        }
    }
}

/// What one experiment produced.
#[derive(Debug, Default)]
pub struct Section {
    /// Rows for the report table and summary.json.
    pub rows: Vec<Row>,
    /// What was run, for the report.
    pub what: String,
    /// Assumptions that explain gaps.
    pub notes: Vec<String>,
    /// Figures written: (file name under figures/, caption).
    pub figures: Vec<(String, String)>,
    /// CSV files: (file name under csv/, contents).
    pub csv: Vec<(String, Vec<u8>)>,
}

/// Shared settings of a run.
#[derive(Debug)]
pub struct Ctx {
    /// Reduced study.
    pub quick: bool,
    /// 10 J grid too.
    pub fine: bool,
    /// Grid for single runs.
    pub grid_j: f64,
    /// Where figures go (inside the temporary output directory).
    pub figures_dir: PathBuf,
    /// The rows of the experiments run before this one (the uncertainty experiment varies
    /// their thesis numbers); empty for those.
    pub baseline: Vec<Row>,
}

type Run = fn(&Ctx) -> Result<Section, String>;

/// Every experiment: id, title, runner.
pub const EXPERIMENTS: &[(&str, &str, Run)] = &[
    (
        "3.1",
        "Conventional Jazz and Civic 1.3, manual (table 3.1)",
        experiments::conventional_31,
    ),
    (
        "3.2",
        "Engine downsizing: Civic 1.6 (table 3.2)",
        experiments::conventional_32,
    ),
    (
        "G.1",
        "Conventional cars with CVT (table G.1)",
        experiments::conventional_g1,
    ),
    (
        "traction",
        "Traction energy of the Civic (§5.6)",
        experiments::traction,
    ),
    (
        "5.4",
        "Grid step, model I (table 5.4)",
        experiments::grid_54,
    ),
    (
        "5.5",
        "Influence of the components, models I–V (table 5.5)",
        experiments::components_55,
    ),
    (
        "5.7",
        "Constant efficiency of battery + motor, model VI (figure 5.7)",
        experiments::eta_s_57,
    ),
    (
        "5.6",
        "Hybrid modes, models VII–XI, and FTP-75 (tables 5.2, 5.6)",
        experiments::modes_56,
    ),
    (
        "6.3",
        "Engine off in motor-only and braking modes (§6.3)",
        experiments::engine_off_63,
    ),
    ("G.2", "CVT hybrid, DP (table G.2)", experiments::cvt_g2),
    (
        "G.3",
        "CVT hybrid without BER (table G.3)",
        experiments::cvt_g3,
    ),
    (
        "grid",
        "Grid convergence, model V",
        experiments::grid_series,
    ),
    (
        "beyond",
        "Beyond the thesis: optimal gears",
        experiments::beyond,
    ),
    (
        "states",
        "Beyond the thesis: engine and gear as DP states",
        experiments::states,
    ),
    (
        "robustness",
        "DP optimum on other cycles",
        experiments::robustness_dp,
    ),
    (
        "6.1",
        "Power-split rule-based controller (§6.1)",
        experiments::power_split_61,
    ),
    (
        "6.2",
        "Torque-split rules derived from DP (§6.2) and their robustness",
        experiments::torque_split_62,
    ),
    (
        "F.ths",
        "The Toyota Prius power split (Appendix F): DP, THS baseline, E-CVT efficiency",
        experiments::prius,
    ),
    (
        "F.table3",
        "Appendix F's cross-technology exchange (Table 3): fuel steps 1–6 and 0–100 km/h",
        experiments::table3,
    ),
    (
        "sizing",
        "Component sizing: motor power x battery modules (DP, NEDC)",
        experiments::sizing,
    ),
    (
        "strategies",
        "Strategy comparison: DP, PMP, ECMS, A-ECMS and rules on six cycles",
        experiments::strategies,
    ),
    (
        UNCERTAINTY,
        "What each unknown of the thesis does to each of its numbers",
        experiments::uncertainty,
    ),
];

/// The unit of a row that is a wall-clock time (it varies run to run, so it goes to
/// timings.json, not summary.json); simulated times such as a 0–100 km/h time are in `s`.
pub const WALL_CLOCK_S: &str = "s (wall clock)";

/// The experiment that runs after the others, on their rows.
const UNCERTAINTY: &str = "uncertainty";

/// The experiments `--only` names (all without it); an empty or unknown selection is an error.
fn select(only: Option<&str>) -> Result<Vec<&'static (&'static str, &'static str, Run)>, String> {
    let known = || {
        EXPERIMENTS
            .iter()
            .map(|(e, _, _)| *e)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(only) = only else {
        return Ok(EXPERIMENTS.iter().collect());
    };
    let wanted: Vec<&str> = only
        .split(',')
        .map(str::trim)
        .filter(|x| !x.is_empty())
        .collect();
    if wanted.is_empty() {
        return Err(format!(
            "--only `{only}` names no experiment (known: {})",
            known()
        ));
    }
    // A chapter's letter names all of its experiments: `F` is `F.ths` and `F.table3`.
    let picks = |w: &str, e: &str| e == w || e.strip_prefix(w).is_some_and(|r| r.starts_with('.'));
    if let Some(id) = wanted
        .iter()
        .find(|id| !EXPERIMENTS.iter().any(|(e, _, _)| picks(id, e)))
    {
        return Err(format!(
            "--only: unknown experiment `{id}` (known: {})",
            known()
        ));
    }
    Ok(EXPERIMENTS
        .iter()
        .filter(|(id, _, _)| wanted.iter().any(|w| picks(w, id)))
        .collect())
}

/// The command line that reproduces this run, for the report and the manifest.
fn command_line(a: &StudyArgs) -> String {
    format!(
        "cargo xtask study{}{}{}",
        if a.quick { " --quick" } else { "" },
        if a.fine { " --fine" } else { "" },
        a.only
            .as_ref()
            .map(|o| format!(" --only {o}"))
            .unwrap_or_default(),
    )
}

type Outcome = (String, String, Result<Section, String>, f64);

/// Runs the chosen experiments in parallel, with a spinner each on a terminal and plain
/// lines otherwise.
fn run_all(chosen: &[&(&str, &str, Run)], ctx: &Ctx) -> Vec<Outcome> {
    let terminal = std::io::stderr().is_terminal();
    let multi = MultiProgress::with_draw_target(if terminal {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    });
    let style = ProgressStyle::with_template("{spinner} {prefix:>8} {wide_msg} {elapsed}")
        .unwrap_or_else(|_| ProgressStyle::default_spinner());
    chosen
        .par_iter()
        .map(|(id, title, run)| {
            let bar = multi.add(ProgressBar::new_spinner());
            bar.set_style(style.clone());
            bar.set_prefix(id.to_string());
            bar.set_message(title.to_string());
            bar.enable_steady_tick(std::time::Duration::from_millis(200));
            if !terminal {
                eprintln!("study: {id} {title} ...");
            }
            let t = Instant::now();
            let res = run(ctx);
            let secs = t.elapsed().as_secs_f64();
            let verdict = if res.is_ok() { "done" } else { "FAILED" };
            bar.finish_with_message(format!("{title}: {verdict}"));
            if !terminal {
                eprintln!("study: {id} {verdict} in {secs:.2} s");
            }
            (id.to_string(), title.to_string(), res, secs)
        })
        .collect()
}

/// The sections of the new output in report order: the fresh ones, and with `--only` the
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
    for (id, _, _) in EXPERIMENTS {
        if let Some(s) = fresh.iter().find(|s| s.id == *id) {
            all.push(s.clone());
        } else if let Some(s) = kept.iter().find(|s| s.id == *id) {
            s.copy_files(out, tmp)?;
            all.push(s.clone());
        }
    }
    Ok(all)
}

/// The output directory, checked (its paths against the repository's files the study reads,
/// then whether the study may replace it), the temporary the new output is built in, and
/// with `--only` the sections of the earlier output to keep.
fn prepare(a: &StudyArgs) -> Result<(PathBuf, outputs::Temp, Option<Vec<Saved>>), String> {
    let out = outdir::resolve(a.out.as_deref())?;
    let root = crate::project_root();
    let mut paths = outputs::RunPaths::new();
    let shown = a.out.as_deref().unwrap_or(&out);
    paths.output_dir(format!("--out {}", shown.display()), &out);
    for dir in ["studies", "sweeps"] {
        let path = root.join(dir);
        paths.input_dir(
            format!("the repository's {dir}/ ({})", path.display()),
            &path,
        );
    }
    paths.check().map_err(|e| e.to_string())?;
    outputs::clean_beside(&out);
    let existing = outdir::check(&out, a.force, a.out.is_none())?;
    let earlier = match &existing {
        outputs::Existing::Ours(m) => match saved::sections(m, &out) {
            Ok(kept) => a.only.is_some().then_some(kept),
            Err(_) if a.force => None,
            Err(e) => return Err(e),
        },
        outputs::Existing::Forced(_) => {
            eprintln!(
                "study: --force: {} will be replaced whole, files this program did not write included",
                out.display()
            );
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

/// Runs the study; returns the process's success.
///
/// The output directory is replaced only if it is empty, missing, or a study's own output
/// (its manifest lists every file in it), or with `--force`; with `--only`, the sections
/// not rerun are kept from it. The new output is built beside it and swapped in whole.
pub fn study(a: &StudyArgs) -> Result<(), String> {
    let started = Instant::now();
    let chosen = select(a.only.as_deref())?;
    let (out, tmp, earlier) = prepare(a)?;
    let mut ctx = Ctx {
        quick: a.quick,
        fine: a.fine,
        grid_j: if a.quick { 1000.0 } else { 100.0 },
        figures_dir: tmp.path().join("figures"),
        baseline: Vec::new(),
    };
    // The uncertainty experiment varies the others' thesis numbers: it runs after them, on
    // their fresh rows or, with --only, on those the earlier output keeps.
    let (last, first): (Vec<_>, Vec<_>) = chosen.into_iter().partition(|e| e.0 == UNCERTAINTY);
    let mut results = run_all(&first, &ctx);
    if !last.is_empty() {
        let fresh = results.iter().filter_map(|(_, _, r, _)| r.as_ref().ok());
        ctx.baseline = fresh.flat_map(|s| s.rows.iter().cloned()).collect();
        for s in earlier.iter().flatten() {
            if !results.iter().any(|(id, _, _, _)| *id == s.id) {
                ctx.baseline.extend(s.rows.iter().cloned());
            }
        }
        results.extend(run_all(&last, &ctx));
    }
    let total = started.elapsed().as_secs_f64();
    let run = command_line(a);
    let mut fresh = Vec::new();
    for (id, title, res, secs) in &results {
        if let Ok(sec) = res {
            for (file, bytes) in &sec.csv {
                std::fs::write(tmp.path().join("csv").join(file), bytes)
                    .map_err(|e| format!("{file}: {e}"))?;
            }
        }
        fresh.push(Saved::new(id, title, &run, *secs, res));
    }
    let sections = merge(fresh, earlier.as_deref(), &out, tmp.path())?;
    let rows: Vec<&Row> = sections.iter().flat_map(|s| s.rows.iter()).collect();
    // Rows in seconds are the optimiser's wall-clock times, which vary run to run: they go to
    // timings.json with the experiments' times, so two runs write byte-identical summaries.
    let (timed, rows): (Vec<&Row>, Vec<&Row>) =
        rows.into_iter().partition(|r| r.unit == WALL_CLOCK_S);
    let settings = crate::settings::study(a.quick, a.fine, a.only.as_deref(), ctx.grid_j);
    let summary = serde_json::json!({ "settings": settings, "rows": rows });
    let summary = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    std::fs::write(tmp.path().join("summary.json"), summary).map_err(|e| e.to_string())?;
    let timings: Vec<serde_json::Value> = results
        .iter()
        .map(|(id, _, _, secs)| serde_json::json!({ "id": id, "seconds": secs }))
        .collect();
    let timings =
        serde_json::json!({ "total_seconds": total, "experiments": timings, "rows": timed });
    let timings = serde_json::to_string_pretty(&timings).map_err(|e| e.to_string())?;
    std::fs::write(tmp.path().join("timings.json"), timings).map_err(|e| e.to_string())?;
    let md = report::markdown(&sections, &run, results.len(), total);
    std::fs::write(tmp.path().join("REPORT.md"), md).map_err(|e| e.to_string())?;
    // The manifest lists every file now in the output, whoever among the experiments and
    // the report wrote it: exactly what a later run may replace.
    let mut files =
        outputs::list_files(tmp.path()).map_err(|e| format!("{}: {e}", tmp.path().display()))?;
    files.retain(|f| f != outputs::MANIFEST);
    outputs::Manifest::new(outdir::COMMAND.name, files, saved::record(&sections))
        .write(tmp.path())
        .map_err(|e| e.to_string())?;
    outputs::swap(tmp, &out).map_err(|e| e.to_string())?;
    say!("{}", report::summary_table(&rows));
    let failed: Vec<String> = results
        .iter()
        .filter_map(|(id, _, r, _)| r.as_ref().err().map(|e| format!("{id}: {e}")))
        .collect();
    let kept = sections.len() - results.len();
    eprintln!(
        "study: {} experiments in {total:.1} s{}; report at {}",
        results.len(),
        if kept > 0 {
            format!(", {kept} sections kept from the earlier output")
        } else {
            String::new()
        },
        out.join("REPORT.md").display()
    );
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} experiment(s) failed (see the report):\n  {}",
            failed.len(),
            failed.join("\n  ")
        ))
    }
}
