//! Loading user traces (CSV or JSON): column lookup, checks, and resampling to 1 s.

use std::path::Path;

use crate::columns::{self, HeaderUnit, SpeedUnit};
use crate::cycle::Cycle;
use crate::error::{CycleError, Location, Place};
use crate::table::{self, Cell, Parsed, Table};

/// Longest trace accepted (s), about 11.6 days: resampling a longer one to 1 s would mostly
/// fill memory, and it more likely has time in milliseconds.
pub const MAX_DURATION_S: f64 = 1e6;

/// Steepest grade accepted (rise over run): the steepest public streets reach about 0.35.
pub const MAX_GRADE: f64 = 0.5;
const GRADE_RANGE: &str = "[-0.5, 0.5] (rise over run; the steepest streets reach 0.35)";
/// Highest speed accepted (m/s), 360 km/h.
pub const MAX_SPEED_M_S: f64 = 100.0;
const SPEED_RANGE: &str = "[0, 100] m/s (360 km/h)";

/// Checks a grade and a speed (m/s) against what roads and cars have.
pub(crate) fn check_plausible(
    place: impl Fn() -> Place,
    grade: f64,
    speed_m_s: f64,
) -> Result<(), CycleError> {
    if grade.abs() > MAX_GRADE {
        return Err(CycleError::Implausible {
            place: place(),
            what: "grade",
            value: grade,
            range: GRADE_RANGE,
        });
    }
    if speed_m_s > MAX_SPEED_M_S {
        return Err(CycleError::Implausible {
            place: place(),
            what: "speed (m/s)",
            value: speed_m_s,
            range: SPEED_RANGE,
        });
    }
    Ok(())
}

/// Largest trace file read (bytes): 10 MB holds a 1 s trace of the longest accepted
/// duration with room to spare, and keeps `/dev/zero` or a wrong file from filling memory.
pub const MAX_FILE_BYTES: u64 = 10_000_000;

/// Reads at most `max` bytes of `path`; a longer file (or an endless one such as
/// `/dev/zero`) is an error that says the limit, before more than `max` bytes are held.
pub fn read_capped(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(max + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "larger than {} MB, the most a file may hold here",
                max / 1_000_000
            ),
        ));
    }
    Ok(bytes)
}

/// How to read a trace.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadOptions {
    /// The unit of the speed column; overrides any unit its header names, and is needed when
    /// the header names none (`speed`, `v`).
    pub speed_unit: Option<SpeedUnit>,
    /// Accept accelerations above `max_accel_m_s2`.
    pub allow_implausible_accel: bool,
    /// Largest acceleration or deceleration accepted (m/s²). The default, 5 m/s² (half of
    /// g), lies beyond every test cycle (US06 peaks at 3.8 m/s², UDDS, HWFET and WLTC stay
    /// below 1.7 m/s²) and everyday driving, so it stops glitches such as a dropped or
    /// spiked sample, and km/h read as m/s, which multiplies accelerations by 3.6.
    pub max_accel_m_s2: f64,
    /// Forward gears of the gearbox a `gear` column is checked against (default 5).
    pub n_gears: u8,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            speed_unit: None,
            allow_implausible_accel: false,
            max_accel_m_s2: 5.0,
            n_gears: 5,
        }
    }
}

/// Loads a trace from a CSV or JSON file, chosen by the extension (`.json`, `.csv`, `.txt`,
/// `.tsv`) or else by the first character of the text.
///
/// A trace has a time column (s) and a speed column named by header (see [`load_str`]),
/// optionally `gear` and `grade`. The cycle is named after the file's stem.
pub fn load(path: &Path, opts: &LoadOptions) -> Result<Cycle, CycleError> {
    let origin = path.display().to_string();
    let bytes = read_capped(path, MAX_FILE_BYTES).map_err(|source| CycleError::Io {
        origin: origin.clone(),
        source,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| CycleError::Syntax {
        place: Place::new(&origin, Location::Whole),
        detail: format!("not UTF-8 text ({e})"),
        format: "CSV or JSON text",
    })?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let json = match ext.as_deref() {
        Some("json") => Some(true),
        Some("csv" | "txt" | "tsv") => Some(false),
        _ => None,
    };
    parse(&text, &origin, json, opts)
}

/// Loads a trace from text; `origin` names it in messages and its stem names the cycle.
///
/// Accepted headers (any case, punctuation ignored): time `time`, `t`, `time_s`, `cycSecs`,
/// `time_seconds`; speed `speed_m_s`, `cycMps`, `speed_kmh`, `speed_mph`, `speed [km/h]`,
/// or a bare `speed` / `v` with [`LoadOptions::speed_unit`]; `gear` (0 = neutral); `grade`
/// (rise/run) or `grade_percent`. Two columns of one kind (`speed_m_s` and `speed_kmh`) are
/// an error. CSV may be separated by `,`, `;` or tabs, with `#` comment lines; a UTF-8
/// byte-order mark, CRLF line endings and blank lines are fine. JSON holds columns
/// (`{"time": [0, 1, 2], "speed_kmh": [0, 3.6, 7.2]}`, optionally with a `"name"`), rows
/// (`[{"t": 0, "speed_kmh": 0}, ...]`) or a serialized [`Cycle`].
///
/// Time may start anywhere; it is shifted to start at 0. Samples not 1 s apart are
/// resampled to whole seconds by linear interpolation of speed and grade, the gear being the
/// one in force at each step's start; the trace ends at its last whole second. A `grade`
/// sample applies half to each neighbouring step, as speed does (the step's grade is the
/// mean of its ends).
pub fn load_str(text: &str, origin: &str, opts: &LoadOptions) -> Result<Cycle, CycleError> {
    parse(text, origin, None, opts)
}

fn parse(
    text: &str,
    origin: &str,
    json: Option<bool>,
    opts: &LoadOptions,
) -> Result<Cycle, CycleError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let looks_json = matches!(text.trim_start().chars().next(), Some('{' | '['));
    // A file whose name says one format and whose text is plainly the other: say so, rather
    // than the parser's complaint at its first byte.
    let mismatch = match json {
        Some(true) => (!looks_json && looks_like_table(text)).then_some(("CSV", "JSON", "csv")),
        Some(false) => looks_json.then_some(("JSON", "CSV", "json")),
        None => None,
    };
    if let Some((is, named, ext)) = mismatch {
        return Err(CycleError::Syntax {
            place: Place::new(origin, Location::Whole),
            detail: format!("this is {is}, but the name says {named}: rename it .{ext}"),
            format: named,
        });
    }
    let json = json.unwrap_or(looks_json);
    let stem = Path::new(origin)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or(origin)
        .to_owned();
    let parsed = if json {
        table::read_json(text, origin)?
    } else {
        Parsed::Table(table::read_csv(text, origin)?)
    };
    let cycle = match parsed {
        Parsed::Cycle(mut c) => {
            c.check_shape(origin)?;
            if let Some(gears) = &c.gear {
                check_gear_range(
                    gears.iter().copied().enumerate(),
                    origin,
                    Location::Step,
                    opts,
                )?;
            }
            check_accel(&c, origin, opts, Location::Step)?;
            *c
        }
        Parsed::Table(t) => {
            let name = t.name.clone().unwrap_or(stem);
            from_table(&t, name, origin, opts)?
        }
    };
    Ok(cycle)
}

/// Whether the first line is a row of separated words, as a CSV table's header is.
fn looks_like_table(text: &str) -> bool {
    let first = text.trim_start().lines().next().unwrap_or_default();
    first.starts_with(|c: char| c.is_alphanumeric() || c == '#') && first.contains([',', ';', '\t'])
}

fn check_gear_range(
    gears: impl Iterator<Item = (usize, u8)>,
    origin: &str,
    at: impl Fn(usize) -> Location,
    opts: &LoadOptions,
) -> Result<(), CycleError> {
    for (i, g) in gears {
        if g > opts.n_gears {
            return Err(CycleError::GearOutOfRange {
                place: Place::new(origin, at(i)),
                gear: g,
                n_gears: opts.n_gears,
            });
        }
    }
    Ok(())
}

fn check_accel(
    cycle: &Cycle,
    origin: &str,
    opts: &LoadOptions,
    at: impl Fn(usize) -> Location,
) -> Result<(), CycleError> {
    if opts.allow_implausible_accel {
        return Ok(());
    }
    match cycle
        .steps()
        .find(|s| s.accel_m_s2.abs() > opts.max_accel_m_s2)
    {
        Some(s) => Err(CycleError::ImplausibleAccel {
            place: Place::new(origin, at(s.k)),
            accel_m_s2: s.accel_m_s2,
            max_m_s2: opts.max_accel_m_s2,
        }),
        None => Ok(()),
    }
}

/// The column whose header satisfies `is`; two such columns are an error, since which one
/// the trace means cannot be known (`speed_m_s` and `speed_kmh` side by side).
fn find(
    t: &Table,
    origin: &str,
    what: &'static str,
    is: impl Fn(&str) -> bool,
) -> Result<Option<usize>, CycleError> {
    let mut found = t.headers.iter().enumerate().filter(|(_, h)| is(h));
    let first = found.next();
    if let (Some((_, a)), Some((_, b))) = (first, found.next()) {
        return Err(CycleError::TwoColumns {
            place: Place::new(origin, t.header_at),
            what,
            first: a.clone(),
            second: b.clone(),
        });
    }
    Ok(first.map(|(i, _)| i))
}

fn missing_column(t: &Table, origin: &str, what: &'static str, expected: &str) -> CycleError {
    CycleError::MissingColumn {
        place: Place::new(origin, t.header_at),
        what,
        expected: expected.to_owned(),
        found: if t.all_headers.is_empty() {
            "nothing".into()
        } else {
            t.all_headers.join(", ")
        },
    }
}

/// Reads a number from column `col` of a row, checking it is there and finite.
fn number(t: &Table, row: &table::Row, col: usize, origin: &str) -> Result<f64, CycleError> {
    let column = || t.headers.get(col).cloned().unwrap_or_default();
    let place = || Place::new(origin, row.at);
    let value = match row.cells.get(col).unwrap_or(&Cell::Missing) {
        Cell::Missing => {
            return Err(CycleError::MissingValue {
                place: place(),
                column: column(),
            })
        }
        Cell::Num(x) => *x,
        Cell::Text(s) => s.parse::<f64>().map_err(|_| CycleError::BadNumber {
            place: place(),
            column: column(),
            text: s.clone(),
        })?,
    };
    if !value.is_finite() {
        return Err(CycleError::NonFinite {
            place: place(),
            column: column(),
            value,
        });
    }
    Ok(value)
}

fn gear_number(t: &Table, row: &table::Row, col: usize, origin: &str) -> Result<u8, CycleError> {
    let bad = || CycleError::BadGear {
        place: Place::new(origin, row.at),
        text: row.cells.get(col).map(Cell::shown).unwrap_or_default(),
    };
    let x = number(t, row, col, origin).map_err(|e| match e {
        CycleError::BadNumber { .. } | CycleError::NonFinite { .. } => bad(),
        other => other,
    })?;
    if x.fract() != 0.0 || !(0.0..=255.0).contains(&x) {
        return Err(bad());
    }
    Ok(x as u8)
}

fn from_table(
    t: &Table,
    name: String,
    origin: &str,
    opts: &LoadOptions,
) -> Result<Cycle, CycleError> {
    let time_col = find(t, origin, "time", columns::is_time)?
        .ok_or_else(|| missing_column(t, origin, "time", columns::TIME_HINT))?;
    let speed_col = find(t, origin, "speed", |h| columns::speed_unit(h).is_some())?
        .ok_or_else(|| missing_column(t, origin, "speed", columns::SPEED_HINT))?;
    let header = t
        .headers
        .get(speed_col)
        .map(String::as_str)
        .unwrap_or_default();
    let unit = match (opts.speed_unit, columns::speed_unit(header)) {
        (Some(u), _) | (None, Some(HeaderUnit::Known(u))) => u,
        (None, _) => {
            return Err(CycleError::NoSpeedUnit {
                place: Place::new(origin, t.header_at),
                column: header.to_owned(),
            })
        }
    };
    let gear_col = find(t, origin, "gear", columns::is_gear)?;
    let grade_col = find(t, origin, "grade", |h| columns::grade_scale(h).is_some())?;
    let grade_scale = grade_col
        .and_then(|c| t.headers.get(c))
        .and_then(|h| columns::grade_scale(h))
        .unwrap_or(1.0);

    let mut time_s = Vec::with_capacity(t.rows.len());
    let mut speed_m_s = Vec::with_capacity(t.rows.len());
    let mut grade = Vec::new();
    let mut gear = Vec::new();
    for row in &t.rows {
        let time = number(t, row, time_col, origin)?;
        if let Some(&previous_s) = time_s.last() {
            if time <= previous_s {
                return Err(CycleError::TimeNotIncreasing {
                    place: Place::new(origin, row.at),
                    time_s: time,
                    previous_s,
                });
            }
        }
        let v = number(t, row, speed_col, origin)?;
        if v < 0.0 {
            return Err(CycleError::NegativeSpeed {
                place: Place::new(origin, row.at),
                value: v,
                unit: unit.symbol(),
            });
        }
        let g = match grade_col {
            Some(c) => number(t, row, c, origin)? * grade_scale,
            None => 0.0,
        };
        check_plausible(|| Place::new(origin, row.at), g, v * unit.to_m_s())?;
        if grade_col.is_some() {
            grade.push(g);
        }
        if let Some(c) = gear_col {
            let g = gear_number(t, row, c, origin)?;
            check_gear_range(std::iter::once((0, g)), origin, |_| row.at, opts)?;
            gear.push(g);
        }
        time_s.push(time);
        speed_m_s.push(v * unit.to_m_s());
    }
    let duration_s = match (time_s.first(), time_s.last()) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    };
    if duration_s < 2.0 {
        let at = t.rows.last().map_or(t.header_at, |r| r.at);
        return Err(CycleError::TooShort {
            place: Place::new(origin, at),
            duration_s,
        });
    }
    if duration_s > MAX_DURATION_S {
        let at = t.rows.last().map_or(t.header_at, |r| r.at);
        return Err(CycleError::TooLong {
            place: Place::new(origin, at),
            duration_s,
            max_s: MAX_DURATION_S,
        });
    }
    let grid = Grid::new(&time_s);
    let cycle = Cycle {
        name,
        speed_m_s: grid.samples(&speed_m_s),
        grade: if grade.is_empty() {
            vec![0.0; grid.n_steps]
        } else {
            grid.samples(&grade)
                .windows(2)
                .map(|w| 0.5 * (w[0] + w[1]))
                .collect()
        },
        gear: (!gear.is_empty()).then(|| grid.held(&gear)),
        phases: Vec::new(),
        soak_s: 0.0,
    };
    // Name the row that ends an offending step, so the user finds it in the file.
    let row_at = |k: usize| {
        let i = grid.first_row_at_or_after(k + 1);
        t.rows.get(i).map_or(Location::Step(k), |r| r.at)
    };
    check_accel(&cycle, origin, opts, row_at)?;
    Ok(cycle)
}

/// Maps the rows' times onto whole seconds from the first row's time.
struct Grid {
    /// Row times relative to the first row.
    t_s: Vec<f64>,
    n_steps: usize,
    uniform: bool,
}

impl Grid {
    /// Times closer than this to a whole second count as on it, so 0.1 s steps summed in
    /// floating point still land on the grid.
    const EPS_S: f64 = 1e-6;

    fn new(time_s: &[f64]) -> Self {
        let t0 = time_s.first().copied().unwrap_or(0.0);
        let t_s: Vec<f64> = time_s.iter().map(|t| t - t0).collect();
        let last = t_s.last().copied().unwrap_or(0.0);
        let uniform = t_s
            .iter()
            .enumerate()
            .all(|(i, t)| (t - i as f64).abs() < Self::EPS_S);
        Self {
            n_steps: (last + Self::EPS_S).floor() as usize,
            t_s,
            uniform,
        }
    }

    fn first_row_at_or_after(&self, t: usize) -> usize {
        self.t_s.partition_point(|&x| x < t as f64 - Self::EPS_S)
    }

    /// `values` (one per row) at each whole second, linearly interpolated.
    fn samples(&self, values: &[f64]) -> Vec<f64> {
        if self.uniform {
            return values.to_vec();
        }
        (0..=self.n_steps)
            .map(|k| {
                let t = k as f64;
                let i = self.first_row_at_or_after(k);
                match (self.t_s.get(i), values.get(i)) {
                    (Some(&ti), Some(&vi)) if (ti - t).abs() < Self::EPS_S || i == 0 => vi,
                    (Some(&ti), Some(&vi)) => {
                        let (tp, vp) = (self.t_s[i - 1], values[i - 1]);
                        interp::lerp(vp, vi, (t - tp) / (ti - tp))
                    }
                    _ => values.last().copied().unwrap_or(0.0),
                }
            })
            .collect()
    }

    /// `values` (one per row) per step: the value in force at the step's start.
    fn held(&self, values: &[u8]) -> Vec<u8> {
        (0..self.n_steps)
            .map(|k| {
                let i = self.t_s.partition_point(|&x| x <= k as f64 + Self::EPS_S);
                values.get(i.saturating_sub(1)).copied().unwrap_or(0)
            })
            .collect()
    }
}
