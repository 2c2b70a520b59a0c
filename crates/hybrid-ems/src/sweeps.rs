//! `sweep`: a design sweep (sizing) read and checked, run on all cores into its output
//! directory (resumable, one shard of it, stoppable between designs), its shards merged, and
//! the Slurm job array that runs it on a cluster.

use crate::{Context, DesignResult, Designs, Merged, Note, Result, Row, Shard};
use std::path::{Path, PathBuf};

/// A sweep, read and checked: its axes and designs, cycles, methods and base vehicle.
#[derive(Debug, Clone)]
pub struct Sweep(sweep::Sweep);

impl Sweep {
    /// Reads a sweep file (against the current directory; the paths it names against its
    /// own directory).
    pub fn load(path: &Path) -> Result<Self> {
        Ok(Self(sweep::Sweep::load(path)?))
    }

    /// A sweep from JSON text named `origin` in messages; its relative paths resolve
    /// against `dir`.
    pub fn from_json(origin: &str, text: &str, dir: &Path) -> Result<Self> {
        Ok(Self(sweep::Sweep::from_json(origin, text, dir)?))
    }

    /// Its name (the default output directory's).
    pub fn name(&self) -> &str {
        &self.0.file.name
    }

    /// Designs in all.
    pub fn n_designs(&self) -> usize {
        self.0.n_designs()
    }

    /// Cycles each design runs.
    pub fn n_cycles(&self) -> usize {
        self.0.cycles.len()
    }

    /// Methods each design runs on each cycle.
    pub fn n_methods(&self) -> usize {
        self.0.methods.len()
    }

    /// The files the sweep file names (vehicle, traces, controllers), each with its field
    /// (`cycles[1]`): what an output may not land on.
    pub fn inputs(&self) -> &[(String, PathBuf)] {
        &self.0.inputs
    }

    /// The axes' names, in the tables' order.
    pub fn axes(&self) -> Vec<String> {
        self.0.file.axes.iter().map(|a| a.name.clone()).collect()
    }

    /// The designs: a grid of the axes' values, or a list.
    pub fn designs(&self) -> &Designs {
        &self.0.designs
    }

    /// Runs design `id` on every cycle and method (no files written): its rows.
    pub fn run_design(&self, id: usize) -> DesignResult {
        self.0.run_design(id)
    }
}

/// What a sweep run did.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutcome {
    /// Designs of this shard.
    pub designs: usize,
    /// Designs run now.
    pub ran: usize,
    /// Designs an earlier run had finished.
    pub resumed: usize,
    /// Rows in the tables.
    pub rows: usize,
    /// Design files that could not be used and were run again.
    pub notes: Vec<Note>,
}

/// Runs `shard` of `sweep` on all cores into `dir` (`results.csv`, `results.jsonl`,
/// `settings.json`, `designs/`); a rerun into it resumes. Progress is `(designs done,
/// designs)`; a cancelled context stops before the next design (the finished ones stay).
pub fn run_sweep(
    sweep: &Sweep,
    dir: &Path,
    shard: Shard,
    ctx: &Context<'_>,
) -> Result<SweepOutcome> {
    let o = sweep::run_until(
        &sweep.0,
        dir,
        shard,
        &sweep::PlainWriter,
        &|done, total| ctx.report(done, total),
        &|| ctx.cancelled(),
    )?;
    Ok(SweepOutcome {
        designs: o.designs,
        ran: o.ran,
        resumed: o.resumed,
        rows: o.rows,
        notes: o
            .unusable
            .iter()
            .map(|p| Note::Unusable(sweep::unusable_note(p)))
            .collect(),
    })
}

/// Gathers the shard directories into one table in `out`; refuses duplicate or missing
/// designs.
pub fn merge_sweeps(out: &Path, shards: &[PathBuf]) -> Result<Merged> {
    Ok(sweep::merge(out, shards, &sweep::PlainWriter)?)
}

/// The rows of a design's result as a table (CSV bytes), axes first.
pub fn sweep_table_csv(axes: &[String], rows: &[Row]) -> Result<Vec<u8>> {
    sweep::table::csv(axes, rows).map_err(crate::Error::Internal)
}

/// A results table without its timing columns (to compare two runs of one sweep).
pub fn sweep_rows_without_timings(csv_text: &str) -> Result<Vec<Vec<String>>> {
    sweep::table::without_timings(csv_text).map_err(crate::Error::Input)
}

/// The Slurm job of a sweep: one array task per shard, a merge job after it.
#[derive(Debug, Clone, PartialEq)]
pub struct SlurmJob {
    /// The program each task runs (absolute).
    pub program: PathBuf,
    /// The sweep file (absolute).
    pub sweep_file: PathBuf,
    /// The job directory (as given; made absolute once it is created).
    pub dir: PathBuf,
    /// Array tasks (shards).
    pub shards: usize,
    /// Cores per task.
    pub cpus_per_task: usize,
    /// Slurm partition.
    pub partition: Option<String>,
    /// Time limit per task (Slurm syntax).
    pub time: Option<String>,
}

/// The job's scripts, to be written into `DIR/slurm/`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlurmScripts {
    /// The job directory, absolute.
    pub dir: PathBuf,
    /// `array.sbatch`.
    pub array: String,
    /// `merge.sbatch`.
    pub merge: String,
    /// The sbatch line that submits both (also `submit.sh`'s).
    pub submit_line: String,
}

impl SlurmScripts {
    /// `submit.sh`.
    pub fn submit_script(&self) -> String {
        format!("#!/bin/sh\nset -e\n{}\n", self.submit_line)
    }
}

/// Marks `job.dir` as this sweep's merged output (written by `sweep --slurm`) and gives the
/// job's scripts.
pub fn slurm_job(sweep: &Sweep, job: &SlurmJob) -> Result<SlurmScripts> {
    let marker = sweep::store::Marker {
        written_by: Some(outputs::Owner::new("sweep --slurm")),
        ..sweep::store::marker_for(&sweep.0, "merged")
    };
    sweep::store::open(&job.dir, &marker, &sweep::PlainWriter)?;
    let dir = job
        .dir
        .canonicalize()
        .map_err(|e| crate::Error::Output(format!("{}: {e}", job.dir.display())))?;
    let j = sweep::slurm::Job {
        name: &sweep.0.file.name,
        program: &job.program,
        sweep_file: &job.sweep_file,
        dir: &dir,
        shards: job.shards,
        cpus_per_task: job.cpus_per_task,
        partition: job.partition.as_deref(),
        time: job.time.as_deref(),
    };
    Ok(SlurmScripts {
        dir: dir.clone(),
        array: sweep::slurm::array_script(&j),
        merge: sweep::slurm::merge_script(&j),
        submit_line: sweep::slurm::submit_line(&j),
    })
}
