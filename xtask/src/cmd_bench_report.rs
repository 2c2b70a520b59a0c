//! The figures of `cargo xtask bench`: each entry prints its line of text and records its
//! figures under flat keys, the unit last in the name (`dp_100j_solve_s`, `ecms_nedc_ms`,
//! `fast_path_step_share`); `--json` prints them on stdout as one object beside `settings`
//! (the lines go to stderr then). An entry added later records its own keys the same way.

use serde_json::{json, Map, Value};

/// The lines and figures of one bench run.
#[derive(Debug)]
pub struct Report {
    json: bool,
    figures: Map<String, Value>,
    load_start: Option<[f64; 3]>,
}

/// The load averages (1, 5, 15 min) from `/proc/loadavg` (Linux).
fn load_average() -> Option<[f64; 3]> {
    let s = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut it = s.split_whitespace().map(|v| v.parse::<f64>().ok());
    Some([it.next()??, it.next()??, it.next()??])
}

/// The CPU's model name (Linux), as `/proc/cpuinfo` gives it.
fn cpu_model() -> Option<String> {
    let s = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let line = s.lines().find(|l| l.starts_with("model name"))?;
    Some(line.split_once(':')?.1.trim().to_string())
}

impl Report {
    /// A report printing text (`json == false`) or collecting the figures for one object.
    pub fn new(json: bool) -> Self {
        Report {
            json,
            figures: Map::new(),
            load_start: load_average(),
        }
    }

    /// One line of the text output (on stderr under `--json`, so stdout stays one object).
    pub fn line(&self, text: &str) {
        if self.json {
            eprintln!("{text}");
        } else {
            say!("{text}");
        }
    }

    /// Records a figure; a number that is not finite is recorded as `null`.
    pub fn set(&mut self, key: &str, value: f64) {
        debug_assert!(!self.figures.contains_key(key), "bench figure {key} twice");
        let v = serde_json::Number::from_f64(value).map_or(Value::Null, Value::Number);
        self.figures.insert(key.to_string(), v);
    }

    /// Prints the object (under `--json`): the figures, then `settings` with what made them:
    /// the machine (cores, CPU, load averages before and after), the problem and the runs.
    pub fn finish(self, mut settings: Map<String, Value>) -> Result<(), String> {
        if !self.json {
            return Ok(());
        }
        let cores = std::thread::available_parallelism().map_or(0, usize::from);
        settings.insert("program".into(), crate::settings::program());
        settings.insert(
            "machine".into(),
            json!({
                "cores": cores,
                "rayon_threads": rayon::current_num_threads(),
                "cpu": cpu_model(),
                "load_average_start": self.load_start,
                "load_average_end": load_average(),
            }),
        );
        let mut out = self.figures;
        out.insert("settings".into(), Value::Object(settings));
        let text = serde_json::to_string_pretty(&Value::Object(out)).map_err(|e| e.to_string())?;
        say!("{text}");
        Ok(())
    }
}
