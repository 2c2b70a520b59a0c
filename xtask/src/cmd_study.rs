//! `cargo xtask study`: the options of the thesis study, a spinner per experiment on a
//! terminal (plain lines otherwise), and the summary table; the study itself is the `study`
//! crate.

use clap::Args;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;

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

/// The study's progress on stderr: a spinner per running experiment on a terminal, a line as
/// each starts and ends otherwise; warnings as every command prints them.
struct Progress {
    terminal: bool,
    multi: MultiProgress,
    style: ProgressStyle,
    bars: Mutex<BTreeMap<String, ProgressBar>>,
}

impl Progress {
    fn new() -> Self {
        let terminal = std::io::stderr().is_terminal();
        Self {
            terminal,
            multi: MultiProgress::with_draw_target(if terminal {
                ProgressDrawTarget::stderr()
            } else {
                ProgressDrawTarget::hidden()
            }),
            style: ProgressStyle::with_template("{spinner} {prefix:>8} {wide_msg} {elapsed}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            bars: Mutex::new(BTreeMap::new()),
        }
    }

    fn show(&self, e: study::Event<'_>) {
        let mut bars = self
            .bars
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        match e {
            study::Event::Replacing { out } => eprintln!(
                "study: --force: {} will be replaced whole, files this program did not write included",
                out.display()
            ),
            study::Event::Started { id, title } => {
                let bar = self.multi.add(ProgressBar::new_spinner());
                bar.set_style(self.style.clone());
                bar.set_prefix(id.to_string());
                bar.set_message(title.to_string());
                bar.enable_steady_tick(std::time::Duration::from_millis(200));
                bars.insert(id.to_string(), bar);
                if !self.terminal {
                    eprintln!("study: {id} {title} ...");
                }
            }
            study::Event::Finished {
                id,
                title,
                ok,
                seconds,
            } => {
                let verdict = if ok { "done" } else { "FAILED" };
                if let Some(bar) = bars.remove(id) {
                    bar.finish_with_message(format!("{title}: {verdict}"));
                }
                if !self.terminal {
                    eprintln!("study: {id} {verdict} in {seconds:.2} s");
                }
            }
            study::Event::Warning(w) => {
                let _ = self.multi.println(format!("warning: {w}"));
                if !self.terminal {
                    eprintln!("warning: {w}");
                }
            }
        }
    }
}

/// Runs the study; an experiment that failed makes the command fail after the output is
/// written (the report says why).
pub fn study(a: &StudyArgs) -> Result<(), String> {
    let request = study::StudyRequest {
        out: a.out.clone(),
        force: a.force,
        only: a.only.clone(),
        quick: a.quick,
        fine: a.fine,
        caller: study::Caller {
            program: crate::output::program().record(),
            command: command_line(a),
            spelling: study::Spelling {
                out: "--out",
                force: "--force",
                only: "--only",
            },
        },
    };
    let progress = Progress::new();
    let outcome = study::run(&request, &|e| progress.show(e)).map_err(|e| e.to_string())?;
    say!("{}", outcome.table());
    eprintln!(
        "study: {} experiments in {:.1} s{}; report at {}",
        outcome.ran,
        outcome.total_seconds,
        if outcome.kept > 0 {
            format!(", {} sections kept from the earlier output", outcome.kept)
        } else {
            String::new()
        },
        outcome.out.join("REPORT.md").display()
    );
    outcome.failure().map_or(Ok(()), Err)
}
