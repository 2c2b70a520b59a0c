//! `cargo xtask sweep`: a design sweep on all cores (or one shard of it), its merge, and
//! the Slurm job array that runs it on a cluster.

use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `sweep FILE …` or `sweep merge …`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// The sweep file (JSON; see README "Sweeps and clusters").
    #[arg(required = true)]
    pub file: Option<PathBuf>,
    /// Output directory (default target/sweeps/NAME); a rerun into it resumes.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only shard K of N (design i belongs to shard i mod N + 1).
    #[arg(long, value_name = "K/N", conflicts_with = "slurm")]
    pub shard: Option<String>,
    /// Write a Slurm job array (one task per shard) and a merge job into --out, and print
    /// the sbatch line; nothing runs here unless --submit.
    #[arg(long)]
    pub slurm: bool,
    /// Array tasks (shards); default one per design, at most 100.
    #[arg(long, requires = "slurm")]
    pub array_size: Option<usize>,
    /// Cores per array task.
    #[arg(long, requires = "slurm", default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Slurm partition.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// Time limit per task (Slurm syntax, e.g. 02:00:00).
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// Submit with sbatch (the array, then the merge after it).
    #[arg(long, requires = "slurm")]
    pub submit: bool,
}

#[derive(Debug, Subcommand)]
pub enum SweepAction {
    /// Gather shard directories into one table; refuses duplicate or missing designs.
    Merge {
        /// Where the merged tables go.
        #[arg(long)]
        out: PathBuf,
        /// The shard directories.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
}

/// A path the user typed, against the current directory (it must name a directory of its
/// own, not `..`); none: target/sweeps/NAME.
fn out_dir(given: Option<&Path>, name: &str) -> Result<PathBuf, String> {
    match given {
        Some(p) => {
            outputs::resolve_dir(p, "--out").map_err(|e| e.to_string())?;
            let cwd = std::env::current_dir().map_err(|e| format!("current directory: {e}"))?;
            Ok(cwd.join(p))
        }
        None => Ok(crate::project_root()
            .join("target")
            .join("sweeps")
            .join(name)),
    }
}

/// Refuses, before anything runs, an output directory that holds the sweep file or a file
/// it names (the sweep never deletes, but its folder holds nothing but its own).
fn check_paths(
    file: &Path,
    s: &sweep::Sweep,
    given: Option<&Path>,
    dir: &Path,
) -> Result<(), String> {
    let mut paths = outputs::RunPaths::new();
    paths.input(format!("the sweep file {}", file.display()), file);
    for (field, path) in &s.inputs {
        paths.input(
            format!("`{field}` of {} ({})", file.display(), path.display()),
            path,
        );
    }
    paths.output_dir_additive(format!("--out {}", given.unwrap_or(dir).display()), dir);
    paths.check().map_err(|e| e.to_string())
}

pub fn sweep(a: &SweepArgs) -> Result<(), String> {
    if let Some(SweepAction::Merge { out, shards }) = &a.action {
        return merge(out, shards);
    }
    let file = a.file.as_deref().ok_or("sweep: give a sweep file")?;
    let s = sweep::Sweep::load(file).map_err(|e| e.to_string())?;
    let dir = out_dir(a.out.as_deref(), &s.file.name)?;
    check_paths(file, &s, a.out.as_deref(), &dir)?;
    if a.slurm {
        return crate::slurm::write_job(a, file, &s, &dir);
    }
    let shard = match &a.shard {
        Some(t) => sweep::Shard::parse(t)?,
        None => sweep::Shard::ALL,
    };
    let per = s.cycles.len() * s.methods.len();
    eprintln!(
        "sweep {}: {} designs x {} cycles x {} methods{}; into {}",
        s.file.name,
        s.n_designs(),
        s.cycles.len(),
        s.methods.len(),
        if shard == sweep::Shard::ALL {
            String::new()
        } else {
            format!(", shard {shard}")
        },
        dir.display()
    );
    let started = Instant::now();
    let progress = Progress::new();
    let abort_after = test_hook_abort_after();
    let on_done = |done: usize, total: usize| {
        progress.tick(done, total);
        if let Some((n, first)) = &abort_after {
            if done >= first.get().copied().unwrap_or(done) + *n {
                // Test hook: die here as a kill would, mid-run, without cleaning up.
                std::process::abort();
            }
            let _ = first.set(done);
        }
    };
    let o =
        sweep::run(&s, &dir, shard, &sweep::PlainWriter, &on_done).map_err(|e| e.to_string())?;
    progress.finish();
    for p in &o.unusable {
        eprintln!("note: {}", sweep::unusable_note(p));
    }
    let secs = started.elapsed().as_secs_f64();
    say!(
        "{} designs ({} run now, {} finished before) x {per} = {} rows in {:.1} s; {} and {}",
        o.designs,
        o.ran,
        o.resumed,
        o.rows,
        secs,
        dir.join("results.csv").display(),
        dir.join("results.jsonl").display()
    );
    Ok(())
}

/// `HYBRID_EMS_SWEEP_ABORT_AFTER=N`: abort the process after N designs of this run (the
/// tests' stand-in for a killed job); with the first count seen, to count from it.
fn test_hook_abort_after() -> Option<(usize, std::sync::OnceLock<usize>)> {
    let n = std::env::var("HYBRID_EMS_SWEEP_ABORT_AFTER")
        .ok()?
        .parse()
        .ok()?;
    Some((n, std::sync::OnceLock::new()))
}

fn merge(given: &Path, shards: &[PathBuf]) -> Result<(), String> {
    let cwd = std::env::current_dir().map_err(|e| format!("current directory: {e}"))?;
    let out = out_dir(Some(given), "")?;
    let mut paths = outputs::RunPaths::new();
    for s in shards {
        paths.input_dir(format!("the shard {}", s.display()), s);
    }
    paths.output_dir_additive(format!("--out {}", given.display()), &out);
    paths.check().map_err(|e| e.to_string())?;
    let shards: Vec<PathBuf> = shards.iter().map(|s| cwd.join(s)).collect();
    let m = sweep::merge(&out, &shards, &sweep::PlainWriter).map_err(|e| e.to_string())?;
    say!(
        "merged {} shards: {} designs, {} rows into {}",
        shards.len(),
        m.designs,
        m.rows,
        out.join("results.csv").display()
    );
    Ok(())
}

/// A bar on a terminal; elsewhere (a Slurm log) a line per tenth.
struct Progress {
    bar: indicatif::ProgressBar,
    terminal: bool,
    printed: std::sync::atomic::AtomicUsize,
    started: Instant,
}

impl Progress {
    fn new() -> Self {
        let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
        let bar = indicatif::ProgressBar::new(0);
        if terminal {
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "designs {bar:40} {pos}/{len} {elapsed}/{eta}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
        } else {
            bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
        }
        Self {
            bar,
            terminal,
            printed: std::sync::atomic::AtomicUsize::new(0),
            started: Instant::now(),
        }
    }

    fn tick(&self, done: usize, total: usize) {
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
        let tenth = done * 10 / total.max(1);
        let before = self
            .printed
            .fetch_max(tenth + 1, std::sync::atomic::Ordering::Relaxed);
        if !self.terminal && before < tenth + 1 {
            eprintln!(
                "sweep: {done}/{total} designs after {:.0} s",
                self.started.elapsed().as_secs_f64()
            );
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
