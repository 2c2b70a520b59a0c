//! `cargo xtask sweep FILE --slurm`: the job array and merge scripts in the job directory,
//! the sbatch line, and with `--submit` the submission.

use crate::cmd_sweep::SweepArgs;
use std::path::Path;
use std::process::Command;

fn absolute(p: &Path) -> Result<std::path::PathBuf, String> {
    p.canonicalize()
        .map_err(|e| format!("{}: {e}", p.display()))
}

/// Writes `DIR/slurm/{array,merge}.sbatch` and `submit.sh`; submits with `--submit`.
pub fn write_job(a: &SweepArgs, file: &Path, s: &sweep::Sweep, dir: &Path) -> Result<(), String> {
    let n = s.n_designs();
    let shards = a.array_size.unwrap_or(n.min(100));
    if shards == 0 || shards > n.max(1) {
        return Err(format!(
            "--array-size {shards}: must be 1 to the number of designs ({n})"
        ));
    }
    if a.cpus_per_task == 0 || a.cpus_per_task > 1024 {
        return Err(format!(
            "--cpus-per-task {}: must be 1 to 1024",
            a.cpus_per_task
        ));
    }
    let marker = sweep::store::Marker {
        written_by: Some(outputs::Owner::new("sweep --slurm")),
        ..sweep::store::marker_for(s, "merged")
    };
    sweep::store::open(dir, &marker, &sweep::PlainWriter).map_err(|e| e.to_string())?;
    let dir = absolute(dir)?;
    let program = std::env::current_exe().map_err(|e| format!("this program's path: {e}"))?;
    let sweep_file = absolute(file)?;
    let job = sweep::slurm::Job {
        name: &s.file.name,
        program: &program,
        sweep_file: &sweep_file,
        dir: &dir,
        shards,
        cpus_per_task: a.cpus_per_task,
        partition: a.partition.as_deref(),
        time: a.time.as_deref(),
    };
    let slurm = dir.join("slurm");
    std::fs::create_dir_all(&slurm).map_err(|e| format!("{}: {e}", slurm.display()))?;
    let line = sweep::slurm::submit_line(&job);
    let array = sweep::slurm::array_script(&job);
    let merge = sweep::slurm::merge_script(&job);
    let submit = format!("#!/bin/sh\nset -e\n{line}\n");
    crate::output::write_files(&[
        (&slurm.join("array.sbatch"), array.as_bytes()),
        (&slurm.join("merge.sbatch"), merge.as_bytes()),
        (&slurm.join("submit.sh"), submit.as_bytes()),
    ])?;
    eprintln!(
        "sweep {}: {n} designs in {shards} array tasks of {} core(s); results in {}",
        s.file.name,
        a.cpus_per_task,
        dir.join("results.csv").display()
    );
    if !a.submit {
        say!("{line}");
        return Ok(());
    }
    let (array_id, merge_id) = submit_job(&slurm)?;
    say!("submitted array job {array_id} ({shards} tasks) and merge job {merge_id} (afterok)");
    Ok(())
}

fn sbatch(args: &[&str]) -> Result<String, String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .map_err(|e| format!("sbatch: {e} (is Slurm installed here?)"))?;
    if !out.status.success() {
        return Err(format!(
            "sbatch {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    // `--parsable` prints `ID` or `ID;CLUSTER`.
    Ok(text.trim().split(';').next().unwrap_or("").to_string())
}

/// Submits the array, then the merge depending on it; returns both job ids.
pub fn submit_job(slurm: &Path) -> Result<(String, String), String> {
    let array = slurm.join("array.sbatch").display().to_string();
    let merge = slurm.join("merge.sbatch").display().to_string();
    let id = sbatch(&[&array])?;
    let dep = format!("--dependency=afterok:{id}");
    let merge_id = sbatch(&[&dep, &merge])?;
    Ok((id, merge_id))
}
