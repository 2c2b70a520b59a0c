//! `cargo xtask slurm-selftest`: a real one-node Slurm on localhost (munged, slurmctld and
//! slurmd started here with a config in a temporary directory, no systemd) runs the example
//! sweep as the job array `sweep --slurm` writes; the merged table must equal a local run.
//! The daemons it started are stopped by PID and its directory removed, also on Ctrl-C.
//! Without root or the packages it skips, except with `CI=true`, where that is a failure.

use crate::temps;
use outputs::Temp;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const TOOLS: [&str; 7] = [
    "munged",
    "slurmctld",
    "slurmd",
    "sbatch",
    "squeue",
    "sinfo",
    "munge",
];

fn find(tool: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/sbin", "/usr/bin", "/sbin", "/bin"].map(PathBuf::from))
        .map(|d| d.join(tool))
        .find(|p| p.is_file())
}

/// Why the self-test cannot run here, if it cannot.
fn preflight() -> Result<Vec<PathBuf>, String> {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let root = status
        .lines()
        .find(|l| l.starts_with("Uid:"))
        .and_then(|l| l.split_whitespace().nth(1))
        == Some("0");
    if !root {
        return Err("needs root (munged and slurmd run as root here)".into());
    }
    let mut out = Vec::new();
    for t in TOOLS {
        out.push(find(t).ok_or_else(|| {
            format!("`{t}` not found: install the Debian packages slurm-wlm and munge")
        })?);
    }
    Ok(out)
}

/// The daemons started, stopped in reverse order by PID when dropped.
#[derive(Default)]
struct Daemons(Vec<(String, Child)>);

impl Daemons {
    fn start(&mut self, name: &str, cmd: &mut Command, log: &Path) -> Result<u32, String> {
        let out = std::fs::File::create(log).map_err(|e| format!("{}: {e}", log.display()))?;
        let err = out.try_clone().map_err(|e| e.to_string())?;
        let child = cmd
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .spawn()
            .map_err(|e| format!("{name}: {e}"))?;
        let pid = child.id();
        temps::register_child(pid);
        self.0.push((name.to_string(), child));
        Ok(pid)
    }

    /// Fails if a daemon has exited already.
    fn check(&mut self, logs: &Path) -> Result<(), String> {
        for (name, c) in &mut self.0 {
            if let Ok(Some(status)) = c.try_wait() {
                return Err(format!(
                    "{name} exited ({status}); its log:\n{}",
                    tail(&logs.join(format!("{name}.out")))
                ));
            }
        }
        Ok(())
    }
}

impl Drop for Daemons {
    fn drop(&mut self) {
        for (_, c) in self.0.iter_mut().rev() {
            let pid = c.id();
            let _ = Command::new("kill")
                .args(["-TERM", &pid.to_string()])
                .stderr(Stdio::null())
                .status();
            let t = Instant::now();
            while t.elapsed() < Duration::from_secs(10) {
                if let Ok(Some(_)) = c.try_wait() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(100));
            }
            if let Ok(None) = c.try_wait() {
                let _ = c.kill();
                let _ = c.wait();
            }
            temps::forget_child(pid);
        }
    }
}

fn tail(p: &Path) -> String {
    let t = std::fs::read_to_string(p).unwrap_or_default();
    let lines: Vec<&str> = t.lines().collect();
    lines[lines.len().saturating_sub(15)..].join("\n")
}

fn free_port() -> Result<u16, String> {
    let l = std::net::TcpListener::bind("127.0.0.1:0").map_err(|e| e.to_string())?;
    l.local_addr().map(|a| a.port()).map_err(|e| e.to_string())
}

fn wait_for(
    what: &str,
    secs: u64,
    mut ok: impl FnMut() -> Result<bool, String>,
) -> Result<(), String> {
    let t = Instant::now();
    while t.elapsed() < Duration::from_secs(secs) {
        if ok()? {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    Err(format!("{what}: not within {secs} s"))
}

fn output(cmd: &mut Command) -> Result<String, String> {
    let o = cmd.output().map_err(|e| e.to_string())?;
    if !o.status.success() {
        return Err(String::from_utf8_lossy(&o.stderr).trim().to_string());
    }
    Ok(String::from_utf8_lossy(&o.stdout).into_owned())
}

/// The node line from `slurmd -C` (real CPUs, sockets, cores, memory), named localhost.
fn node_line(slurmd: &Path) -> Result<String, String> {
    let c = output(Command::new(slurmd).arg("-C"))?;
    let first = c.lines().next().unwrap_or("");
    let fields: Vec<&str> = first
        .split_whitespace()
        .filter(|f| !f.starts_with("NodeName=") && !f.starts_with("UpTime="))
        .collect();
    if !fields.iter().any(|f| f.starts_with("CPUs=")) {
        return Err(format!("slurmd -C printed no CPUs: {first}"));
    }
    Ok(format!(
        "NodeName=localhost NodeAddr=127.0.0.1 {} State=UNKNOWN",
        fields.join(" ")
    ))
}

fn config(dir: &Path, node: &str, ports: (u16, u16)) -> String {
    let d = dir.display();
    format!(
        "ClusterName=hybridems\nSlurmctldHost=localhost(127.0.0.1)\nSlurmctldPort={}\nSlurmdPort={}\n\
         AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket={d}/munge/munge.sock\n\
         SlurmUser=root\nSlurmdUser=root\nStateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
         SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
         SlurmctldLogFile={d}/slurmctld.log\nSlurmdLogFile={d}/slurmd.log\n\
         ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSelectType=select/cons_tres\n\
         SelectTypeParameters=CR_Core\nJobAcctGatherType=jobacct_gather/none\n\
         AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\nMpiDefault=none\n\
         ReturnToService=2\nMailProg=/bin/true\nMinJobAge=600\n{node}\n\
         PartitionName=selftest Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n",
        ports.0, ports.1
    )
}

fn start_munge(tools: &[PathBuf], d: &mut Daemons, dir: &Path) -> Result<PathBuf, String> {
    use std::os::unix::fs::PermissionsExt;
    let m = dir.join("munge");
    std::fs::create_dir_all(&m).map_err(|e| e.to_string())?;
    std::fs::set_permissions(&m, std::fs::Permissions::from_mode(0o755))
        .map_err(|e| e.to_string())?;
    let mut key = vec![0u8; 1024];
    std::fs::File::open("/dev/urandom")
        .and_then(|mut f| f.read_exact(&mut key))
        .map_err(|e| format!("/dev/urandom: {e}"))?;
    let key_file = m.join("munge.key");
    std::fs::write(&key_file, &key).map_err(|e| e.to_string())?;
    std::fs::set_permissions(&key_file, std::fs::Permissions::from_mode(0o400))
        .map_err(|e| e.to_string())?;
    let sock = m.join("munge.sock");
    let arg = |k: &str, p: &Path| format!("--{k}={}", p.display());
    d.start(
        "munged",
        Command::new(&tools[0]).args([
            "-F".to_string(),
            "-f".to_string(),
            arg("socket", &sock),
            arg("key-file", &key_file),
            arg("log-file", &m.join("munged.log")),
            arg("pid-file", &m.join("munged.pid")),
            arg("seed-file", &m.join("munged.seed")),
        ]),
        &dir.join("munged.out"),
    )?;
    wait_for("munged's socket", 15, || {
        d.check(dir)?;
        Ok(sock.exists())
    })?;
    Ok(sock)
}

pub fn run(keep: bool) -> Result<(), String> {
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    let tools = match preflight() {
        Ok(t) => t,
        Err(why) if ci => return Err(format!("slurm-selftest: cannot run (CI=true): {why}")),
        Err(why) => {
            eprintln!("SKIP: slurm-selftest: {why}");
            return Ok(());
        }
    };
    // Named as every temporary of this program, so a run killed with it is cleaned up by
    // the next (its journal lists it).
    let dir = Temp::new(
        std::env::temp_dir().join(outputs::name_for("slurm-selftest", outputs::Kind::Tmp)),
    );
    for sub in ["state", "spool"] {
        std::fs::create_dir_all(dir.path().join(sub)).map_err(|e| e.to_string())?;
    }
    let result = {
        let mut daemons = Daemons::default();
        cluster(&tools, &mut daemons, dir.path())
    };
    if keep {
        // Leave it: renamed out of the registry's reach.
        let kept = std::env::temp_dir().join(format!(
            "hybrid-ems-slurm-selftest-{}.kept",
            std::process::id()
        ));
        let _ = std::fs::rename(dir.path(), &kept);
        eprintln!("kept {}", kept.display());
    }
    drop(dir);
    let (designs, rows, secs) = result?;
    say!(
        "slurm-selftest: ok: {designs} designs in 3 array tasks and an afterok merge gave the same {rows} rows as the local run ({secs:.1} s in Slurm); daemons stopped, files removed"
    );
    Ok(())
}

/// Starts the cluster, runs the sweep locally and through Slurm, compares.
fn cluster(tools: &[PathBuf], d: &mut Daemons, dir: &Path) -> Result<(usize, usize, f64), String> {
    start_munge(tools, d, dir)?;
    let conf = dir.join("slurm.conf");
    let text = config(dir, &node_line(&tools[2])?, (free_port()?, free_port()?));
    std::fs::write(&conf, text).map_err(|e| e.to_string())?;
    let f = conf.display().to_string();
    d.start(
        "slurmctld",
        Command::new(&tools[1]).args(["-D", "-f", &f]),
        &dir.join("slurmctld.out"),
    )?;
    d.start(
        "slurmd",
        Command::new(&tools[2]).args(["-D", "-N", "localhost", "-f", &f]),
        &dir.join("slurmd.out"),
    )?;
    wait_for("the node to come up idle", 60, || {
        d.check(dir)?;
        let s = Command::new(&tools[5])
            .args(["-h", "-o", "%T"])
            .env("SLURM_CONF", &conf)
            .output();
        Ok(s.is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle"))
    })?;
    let sweep_file = crate::project_root().join("sweeps").join("example.json");
    let s = sweep::Sweep::load(&sweep_file).map_err(|e| e.to_string())?;
    let local = dir.join("local");
    sweep::run(
        &s,
        &local,
        sweep::Shard::ALL,
        &sweep::PlainWriter,
        &|_, _| {},
    )
    .map_err(|e| e.to_string())?;
    let job = dir.join("job");
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    let said = output(
        Command::new(&exe)
            .arg("sweep")
            .arg(&sweep_file)
            .args(["--slurm", "--array-size", "3", "--submit", "--out"])
            .arg(&job)
            .env("SLURM_CONF", &conf),
    )
    .map_err(|e| format!("sweep --slurm --submit: {e}"))?;
    eprintln!("slurm-selftest: {}", said.trim());
    wait_for("the array and the merge job to finish", 300, || {
        d.check(dir)?;
        let q = output(
            Command::new(&tools[4])
                .args(["-h", "-t", "all", "-o", "%i %T"])
                .env("SLURM_CONF", &conf),
        )?;
        let states: Vec<&str> = q
            .lines()
            .filter_map(|l| l.split_whitespace().nth(1))
            .collect();
        if let Some(bad) = states.iter().find(|s| {
            !matches!(
                **s,
                "PENDING" | "RUNNING" | "CONFIGURING" | "COMPLETING" | "COMPLETED"
            )
        }) {
            return Err(format!(
                "a job ended {bad}:\n{q}\nlogs:\n{}",
                tail(&job.join("slurm").join("merge.out"))
            ));
        }
        Ok(states.len() >= 4 && states.iter().all(|s| *s == "COMPLETED"))
    })?;
    let secs = t0.elapsed().as_secs_f64();
    let read = |p: &Path| -> Result<Vec<Vec<String>>, String> {
        let t = std::fs::read_to_string(p.join("results.csv"))
            .map_err(|e| format!("{}: {e}", p.display()))?;
        sweep::table::without_timings(&t)
    };
    let (a, b) = (read(&local)?, read(&job)?);
    if a != b {
        return Err(format!(
            "the merged Slurm table differs from the local run ({} against {} lines)",
            b.len(),
            a.len()
        ));
    }
    Ok((s.n_designs(), a.len() - 1, secs))
}
