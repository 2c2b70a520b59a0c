//! A loaded drive cycle: built in, from a trace file, from JSON text or from arrays, read by
//! the one loader (so the same checks and messages everywhere), with the record a result's
//! settings give of it and the file it was read from.

use crate::{settings, Error, Input, Result, Trace};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A drive cycle on a 1 s time base, and where it came from.
#[derive(Debug, Clone)]
pub struct Cycle {
    trace: Trace,
    source: Value,
    /// The trace file (as named, and absolute), if one was read.
    file: Option<(String, PathBuf)>,
}

impl Cycle {
    /// What the CLI's `--cycle` takes: a built-in name (which wins over a file of its name),
    /// else a trace file (against the current directory).
    pub fn load(name_or_path: &str) -> Result<Self> {
        let trace = cycles::resolve(name_or_path)?;
        let file = crate::cycle_inputs("", name_or_path)
            .into_iter()
            .next()
            .map(|_| (name_or_path.to_owned(), absolute(Path::new(name_or_path))));
        Ok(Self {
            trace,
            source: settings::cycle(name_or_path),
            file,
        })
    }

    /// A built-in cycle ([`cycles`](crate::cycles) lists them).
    pub fn builtin(name: &str) -> Result<Self> {
        Ok(Self {
            trace: cycles::by_name(name)?,
            source: settings::cycle(name),
            file: None,
        })
    }

    /// A CSV or JSON trace file, read with the loader's default options.
    pub fn from_file(path: &Path) -> Result<Self> {
        let trace = cycles::load(path, &cycles::LoadOptions::default())?;
        let bytes =
            std::fs::read(path).map_err(|e| Error::Input(format!("{}: {e}", path.display())))?;
        let shown = path.display().to_string();
        Ok(Self {
            trace,
            source: json!({"file": shown, "sha256": settings::sha256(&bytes)}),
            file: Some((shown, absolute(path))),
        })
    }

    /// A trace from JSON text: columns, rows or a serialized cycle; `name` labels it.
    pub fn from_json(text: &str, name: &str) -> Result<Self> {
        let trace = cycles::load_str(text, name, &cycles::LoadOptions::default())?;
        Ok(Self {
            trace,
            source: json!({"dict": name, "sha256": settings::sha256(text.as_bytes())}),
            file: None,
        })
    }

    /// A trace from samples: time (s), speed (m/s), optionally a gear and a grade per sample;
    /// resampled to whole seconds and checked as a trace file is.
    pub fn from_arrays(
        time_s: &[f64],
        speed_m_s: &[f64],
        gear: Option<&[f64]>,
        grade: Option<&[f64]>,
        name: &str,
    ) -> Result<Self> {
        finite("time_s", time_s)?;
        finite("speed_m_s", speed_m_s)?;
        let mut text = format!(
            "{{\"name\":{},\"time_s\":{},\"speed_m_s\":{}",
            Value::from(name),
            json_array(time_s),
            json_array(speed_m_s)
        );
        for (key, col) in [("gear", gear), ("grade", grade)] {
            if let Some(xs) = col {
                finite(key, xs)?;
                let _ = write!(text, ",\"{key}\":{}", json_array(xs));
            }
        }
        text.push('}');
        let mut trace = cycles::load_str(&text, name, &cycles::LoadOptions::default())?;
        trace.name = name.to_owned();
        Ok(Self {
            trace,
            source: json!({"arrays": name, "sha256": settings::sha256(text.as_bytes())}),
            file: None,
        })
    }

    /// A cycle of `trace` as it is (a slice, a repeat, an edit of a loaded one), its settings
    /// naming `source`.
    pub fn from_trace(trace: Trace, source: Value) -> Self {
        Self {
            trace,
            source,
            file: None,
        }
    }

    /// The speed trace, grades, gears and phases.
    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    /// The trace, owned.
    pub fn into_trace(self) -> Trace {
        self.trace
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.trace.name
    }

    /// What the settings of a result say about it.
    pub fn source(&self) -> &Value {
        &self.source
    }

    /// The trace file it was read from, if any, named `option FILE` in messages, its path
    /// made absolute when it was loaded.
    pub fn inputs(&self, option: &str) -> Vec<Input> {
        self.file
            .iter()
            .map(|(shown, abs)| (format!("{option} {shown}"), abs.clone()))
            .collect()
    }
}

fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

/// `name[i]` of the first value that is not finite, as an error.
fn finite(name: &str, xs: &[f64]) -> Result<()> {
    match xs.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::Input(format!(
            "{name}[{i}]: {} is not a finite number",
            xs[i]
        ))),
    }
}

/// A JSON array of numbers, whole numbers written as integers (gears).
fn json_array(xs: &[f64]) -> String {
    let mut s = String::from("[");
    for (i, x) in xs.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        if x.fract() == 0.0 && x.abs() < 1e15 {
            let _ = write!(s, "{}", *x as i64);
        } else {
            let _ = write!(s, "{x:?}");
        }
    }
    s.push(']');
    s
}
