//! Reading CSV and JSON traces into one raw table of named columns, each row with its place
//! in the file; a JSON file holding a whole [`Cycle`] is read as such.

use serde_json::Value;

use crate::columns;
use crate::cycle::Cycle;
use crate::error::{CycleError, Location, Place};

/// Most distinct columns (JSON keys) a trace may have.
const MAX_COLUMNS: usize = 64;

/// Whether the loader has a use for a column called `h`.
fn relevant(h: &str) -> bool {
    columns::is_time(h)
        || columns::speed_unit(h).is_some()
        || columns::is_gear(h)
        || columns::grade_scale(h).is_some()
}

/// One cell as read, before any check.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Cell {
    Text(String),
    Num(f64),
    Missing,
}

impl Cell {
    /// The cell as the user wrote it, for messages.
    pub(crate) fn shown(&self) -> String {
        match self {
            Self::Text(s) => s.clone(),
            Self::Num(x) => x.to_string(),
            Self::Missing => String::new(),
        }
    }
}

#[derive(Debug)]
pub(crate) struct Row {
    pub(crate) at: Location,
    pub(crate) cells: Vec<Cell>,
}

#[derive(Debug)]
pub(crate) struct Table {
    /// Where the header sits, for missing-column messages.
    pub(crate) header_at: Location,
    /// The columns the loader can use (time, speed, gear, grade), in file order; each row
    /// holds one cell per such column. Other columns are not stored, so a file with many
    /// of them costs no memory per row.
    pub(crate) headers: Vec<String>,
    /// Every column the file names, for messages.
    pub(crate) all_headers: Vec<String>,
    pub(crate) rows: Vec<Row>,
    /// A name the file gives itself (JSON `"name"`).
    pub(crate) name: Option<String>,
}

/// What a file turned out to hold.
#[derive(Debug)]
pub(crate) enum Parsed {
    Table(Table),
    Cycle(Box<Cycle>),
}

/// Reads CSV text (BOM already stripped). Comment lines start with `#`; blank lines, also
/// ones holding only separators or spaces, are skipped; `;` or tab separate fields if the
/// header has no comma.
pub(crate) fn read_csv(text: &str, origin: &str) -> Result<Table, CycleError> {
    let first = text
        .lines()
        .find(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let delimiter = match first {
        Some(l) if !l.contains(',') && l.contains(';') => b';',
        Some(l) if !l.contains(',') && l.contains('\t') => b'\t',
        _ => b',',
    };
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let syntax = |e: csv::Error| {
        let line = e.position().map_or(0, |p| p.line() as usize);
        CycleError::Syntax {
            place: Place::new(origin, Location::Line(line.max(1))),
            detail: e.to_string(),
            format: "CSV",
        }
    };
    let header_record = reader.headers().map_err(syntax)?.clone();
    let header_at = Location::Line(header_record.position().map_or(1, |p| p.line() as usize));
    let all_headers: Vec<String> = header_record.iter().map(str::to_owned).collect();
    let keep: Vec<usize> = (0..all_headers.len())
        .filter(|&i| relevant(&all_headers[i]))
        .collect();
    let headers = keep.iter().map(|&i| all_headers[i].clone()).collect();
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(syntax)?;
        if record.iter().all(str::is_empty) {
            continue;
        }
        let line = record.position().map_or(0, |p| p.line() as usize);
        // A short row is caught per column (missing value); a cell beyond the header would
        // be silently dropped, so it is an error (trailing empty cells are only separators).
        if let Some(extra) = record
            .iter()
            .skip(all_headers.len())
            .find(|c| !c.is_empty())
        {
            return Err(CycleError::Syntax {
                place: Place::new(origin, Location::Line(line.max(1))),
                detail: format!(
                    "row has {} cells but the header names {} columns (extra cell '{extra}')",
                    record.len(),
                    all_headers.len()
                ),
                format: "CSV",
            });
        }
        let cells = keep
            .iter()
            .map(|&i| match record.get(i) {
                None | Some("") => Cell::Missing,
                Some(s) => Cell::Text(s.to_owned()),
            })
            .collect();
        rows.push(Row {
            at: Location::Line(line),
            cells,
        });
    }
    Ok(Table {
        header_at,
        headers,
        all_headers,
        rows,
        name: None,
    })
}

fn cell(v: &Value) -> Cell {
    match v {
        Value::Null => Cell::Missing,
        Value::Number(n) => n
            .as_f64()
            .map_or_else(|| Cell::Text(n.to_string()), Cell::Num),
        Value::String(s) => Cell::Text(s.clone()),
        other => Cell::Text(other.to_string()),
    }
}

/// Reads JSON text in one of three shapes: columns (`{"time": [...], "speed_kmh": [...]}`),
/// rows (`[{"t": 0, "speed_kmh": 0}, ...]`), or a whole serialized [`Cycle`] (an object
/// without a time column).
pub(crate) fn read_json(text: &str, origin: &str) -> Result<Parsed, CycleError> {
    let syntax = |e: serde_json::Error| CycleError::Syntax {
        place: Place::new(origin, Location::Line(e.line().max(1))),
        detail: e.to_string(),
        format: "JSON",
    };
    let value: Value = serde_json::from_str(text).map_err(syntax)?;
    let invalid = |at, rule: &str| CycleError::InvalidCycle {
        place: Place::new(origin, at),
        rule: rule.to_owned(),
    };
    match value {
        Value::Object(map) if map.keys().any(|k| columns::is_time(k)) => {
            if map.len() > MAX_COLUMNS {
                return Err(invalid(
                    Location::Whole,
                    &format!("has more than {MAX_COLUMNS} columns (a trace has a few: time, speed, gear, grade)"),
                ));
            }
            let name = map.get("name").and_then(Value::as_str).map(str::to_owned);
            let mut headers = Vec::new();
            let mut all_headers = Vec::new();
            let mut cols = Vec::new();
            for (key, v) in &map {
                if key == "name" {
                    continue;
                }
                let Value::Array(items) = v else {
                    return Err(invalid(
                        Location::Whole,
                        &format!("\"{key}\" is not an array (each column is a list of values)"),
                    ));
                };
                all_headers.push(key.clone());
                if relevant(key) {
                    headers.push(key.clone());
                    cols.push(items);
                }
            }
            let len = cols.iter().map(|c| c.len()).max().unwrap_or(0);
            let rows = (0..len)
                .map(|i| Row {
                    at: Location::Element(i),
                    cells: cols
                        .iter()
                        .map(|c| c.get(i).map_or(Cell::Missing, cell))
                        .collect(),
                })
                .collect();
            Ok(Parsed::Table(Table {
                header_at: Location::Whole,
                headers,
                all_headers,
                rows,
                name,
            }))
        }
        Value::Object(_) => {
            let cycle: Cycle =
                serde_json::from_str(text).map_err(|e| CycleError::InvalidCycle {
                    place: Place::new(origin, Location::Line(e.line().max(1))),
                    rule: format!(
                        "neither a trace with a time column ({}) nor a cycle: {e}",
                        columns::TIME_HINT
                    ),
                })?;
            Ok(Parsed::Cycle(Box::new(cycle)))
        }
        Value::Array(items) => {
            // An index of the keys seen, so many distinct keys cost no quadratic search,
            // and a cap on them, so the rows × keys table below stays small.
            let mut all_headers: Vec<String> = Vec::new();
            let mut seen = std::collections::HashSet::new();
            for (i, item) in items.iter().enumerate() {
                if let Value::Object(m) = item {
                    for k in m.keys() {
                        if seen.insert(k.as_str()) {
                            all_headers.push(k.clone());
                        }
                    }
                }
                if all_headers.len() > MAX_COLUMNS {
                    return Err(invalid(
                        Location::Element(i),
                        &format!(
                            "rows use more than {MAX_COLUMNS} distinct keys (a trace has a \
                             few columns: time, speed, gear, grade)"
                        ),
                    ));
                }
            }
            let headers: Vec<String> = all_headers
                .iter()
                .filter(|h| relevant(h))
                .cloned()
                .collect();
            let mut rows = Vec::with_capacity(items.len());
            for (i, item) in items.iter().enumerate() {
                let Value::Object(m) = item else {
                    return Err(invalid(
                        Location::Element(i),
                        "is not an object (one per row)",
                    ));
                };
                let cells = headers
                    .iter()
                    .map(|h| m.get(h).map_or(Cell::Missing, cell))
                    .collect();
                rows.push(Row {
                    at: Location::Element(i),
                    cells,
                });
            }
            Ok(Parsed::Table(Table {
                header_at: Location::Whole,
                headers,
                all_headers,
                rows,
                name: None,
            }))
        }
        _ => Err(invalid(
            Location::Whole,
            "holds neither an object nor an array (expected columns, rows or a cycle)",
        )),
    }
}
