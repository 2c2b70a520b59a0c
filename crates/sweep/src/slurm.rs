//! Slurm job-array scripts for a sweep: one array task per shard, and a merge job that
//! runs after all of them succeeded (`afterok`).

use std::path::Path;

/// What the scripts need.
#[derive(Debug, Clone)]
pub struct Job<'a> {
    /// Job name (the sweep's).
    pub name: &'a str,
    /// The program to run (absolute).
    pub program: &'a Path,
    /// The sweep file (absolute).
    pub sweep_file: &'a Path,
    /// The job directory (absolute): shards in `shards/K`, scripts and logs in `slurm/`,
    /// merged tables at the top.
    pub dir: &'a Path,
    /// Array tasks = shards.
    pub shards: usize,
    /// Cores per task.
    pub cpus_per_task: usize,
    /// `--partition`, if any.
    pub partition: Option<&'a str>,
    /// `--time` per task, if any.
    pub time: Option<&'a str>,
}

/// Quotes `s` for a POSIX shell.
pub fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"/._-+=:,@%".contains(&b))
    {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', "'\\''"))
}

fn q(p: &Path) -> String {
    quote(&p.display().to_string())
}

fn head(job: &Job<'_>, name: &str, log: &str) -> String {
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!("#SBATCH --job-name={}\n", quote(name)));
    s.push_str(&format!(
        "#SBATCH --output={}\n",
        q(&job.dir.join("slurm").join(log))
    ));
    s.push_str(&format!("#SBATCH --chdir={}\n", q(job.dir)));
    if let Some(p) = job.partition {
        s.push_str(&format!("#SBATCH --partition={}\n", quote(p)));
    }
    if let Some(t) = job.time {
        s.push_str(&format!("#SBATCH --time={}\n", quote(t)));
    }
    s
}

/// The array script: task K runs shard K/N into `shards/K` (resuming if requeued).
pub fn array_script(job: &Job<'_>) -> String {
    let mut s = head(job, job.name, "shard-%a.out");
    s.push_str(&format!("#SBATCH --array=1-{}\n", job.shards));
    s.push_str("#SBATCH --ntasks=1\n");
    s.push_str(&format!("#SBATCH --cpus-per-task={}\n", job.cpus_per_task));
    s.push_str("#SBATCH --requeue\n");
    s.push_str("set -euo pipefail\n");
    s.push_str(&format!(
        "export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-{}}}\"\n",
        job.cpus_per_task
    ));
    s.push_str(&format!(
        "exec {} sweep {} --out {}/\"$SLURM_ARRAY_TASK_ID\" --shard \"$SLURM_ARRAY_TASK_ID\"/{}\n",
        q(job.program),
        q(job.sweep_file),
        q(&job.dir.join("shards")),
        job.shards
    ));
    s
}

/// The merge script: every shard's designs into the job directory's tables.
pub fn merge_script(job: &Job<'_>) -> String {
    let mut s = head(job, &format!("{}-merge", job.name), "merge.out");
    s.push_str("#SBATCH --ntasks=1\n");
    s.push_str("set -euo pipefail\n");
    let shards: Vec<String> = (1..=job.shards)
        .map(|k| q(&job.dir.join("shards").join(k.to_string())))
        .collect();
    s.push_str(&format!(
        "exec {} sweep merge --out {} {}\n",
        q(job.program),
        q(job.dir),
        shards.join(" ")
    ));
    s
}

/// The shell line that submits both, the merge after the array succeeded.
pub fn submit_line(job: &Job<'_>) -> String {
    let slurm = job.dir.join("slurm");
    format!(
        "jid=$(sbatch --parsable {}) && sbatch --parsable --dependency=afterok:\"${{jid%%;*}}\" {}",
        q(&slurm.join("array.sbatch")),
        q(&slurm.join("merge.sbatch"))
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_name_every_shard_and_quote_paths() {
        let job = Job {
            name: "ima",
            program: Path::new("/opt/x task/xtask"),
            sweep_file: Path::new("/home/me/s.json"),
            dir: Path::new("/scratch/run"),
            shards: 3,
            cpus_per_task: 2,
            partition: Some("short"),
            time: Some("01:00:00"),
        };
        let a = array_script(&job);
        assert!(a.contains("#SBATCH --array=1-3\n"), "{a}");
        assert!(
            a.contains("'/opt/x task/xtask' sweep /home/me/s.json"),
            "{a}"
        );
        assert!(a.contains("--shard \"$SLURM_ARRAY_TASK_ID\"/3"), "{a}");
        assert!(a.contains("#SBATCH --partition=short"), "{a}");
        let m = merge_script(&job);
        assert!(
            m.contains("/scratch/run/shards/1 /scratch/run/shards/2 /scratch/run/shards/3"),
            "{m}"
        );
        assert!(submit_line(&job).contains("afterok"));
        assert_eq!(quote("it's"), "'it'\\''s'");
    }
}
