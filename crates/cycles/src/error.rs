//! Errors of this crate: every message names where (file and line, or cycle and step) and
//! which rule was broken.

use interp::Shown;
use std::fmt;

/// Where in its source a problem sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// A line of a text file, counting from 1 (the header is line 1 of a plain CSV file).
    Line(usize),
    /// An element of a JSON array, counting from 0 as JSON indices do.
    Element(usize),
    /// A step (1 s interval) of a cycle, counting from 0.
    Step(usize),
    /// The source as a whole.
    Whole,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Line(n) => write!(f, " line {n}"),
            Self::Element(i) => write!(f, " element {i}"),
            Self::Step(k) => write!(f, " step {k}"),
            Self::Whole => Ok(()),
        }
    }
}

/// A source (a file path, or `cycle 'name'` for a cycle in memory) and a location in it;
/// displays as e.g. `udds_bad.csv line 14`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    /// The file as the user named it, or `cycle 'name'`.
    pub origin: String,
    /// Where in `origin`.
    pub at: Location,
}

impl Place {
    pub(crate) fn new(origin: &str, at: Location) -> Self {
        Self {
            origin: origin.to_owned(),
            at,
        }
    }
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.origin, self.at)
    }
}

/// Everything that can go wrong when building, loading or checking a cycle.
#[derive(Debug, thiserror::Error)]
pub enum CycleError {
    /// The file could not be read.
    #[error("{origin}: cannot read the file ({source})")]
    Io {
        /// The file.
        origin: String,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The text is not well-formed CSV or JSON.
    #[error("{place}: {detail} (the file must be well-formed {format})")]
    Syntax {
        /// Where the parser gave up.
        place: Place,
        /// The parser's complaint.
        detail: String,
        /// "CSV" or "JSON".
        format: &'static str,
    },
    /// A required column is absent.
    #[error("{place}: no {what} column (expected one of {expected}; found {found})")]
    MissingColumn {
        /// The header.
        place: Place,
        /// "time" or "speed".
        what: &'static str,
        /// The accepted names.
        expected: String,
        /// The names present.
        found: String,
    },
    /// Two columns hold the same quantity, and which one the trace means is unknown.
    #[error(
        "{place}: two {what} columns, '{first}' and '{second}' (keep the one the trace means)"
    )]
    TwoColumns {
        /// The header.
        place: Place,
        /// "time", "speed", "gear" or "grade".
        what: &'static str,
        /// The first column's name.
        first: String,
        /// The second column's name.
        second: String,
    },
    /// The speed column's name carries no unit and none was given.
    #[error(
        "{place}: speed column '{column}' names no unit (call it speed_m_s, speed_kmh or \
         speed_mph, or give the unit explicitly)"
    )]
    NoSpeedUnit {
        /// The header.
        place: Place,
        /// The column's name.
        column: String,
    },
    /// A row lacks a value in a column it needs.
    #[error("{place}: no value in column '{column}' (every row needs one)")]
    MissingValue {
        /// The row.
        place: Place,
        /// The column.
        column: String,
    },
    /// A cell does not hold a number.
    #[error("{place}: '{text}' in column '{column}' is not a number")]
    BadNumber {
        /// The row.
        place: Place,
        /// The column.
        column: String,
        /// The cell as written.
        text: String,
    },
    /// A number is infinite or NaN.
    #[error("{place}: {column} is {} (values must be finite)", Shown(*.value))]
    NonFinite {
        /// The row.
        place: Place,
        /// The column.
        column: String,
        /// The value read.
        value: f64,
    },
    /// Time does not increase from one row to the next.
    #[error(
        "{place}: time {} s is not after the previous {} s (time must increase)", Shown(*.time_s), Shown(*.previous_s)
    )]
    TimeNotIncreasing {
        /// The row.
        place: Place,
        /// This row's time.
        time_s: f64,
        /// The previous row's time.
        previous_s: f64,
    },
    /// A speed is below zero.
    #[error("{place}: speed {} {unit} is negative (speed must be at least 0)", Shown(*.value))]
    NegativeSpeed {
        /// The row.
        place: Place,
        /// The speed as written.
        value: f64,
        /// Its unit.
        unit: &'static str,
    },
    /// The trace is too short to be a cycle.
    #[error("{place}: the trace lasts {} s (a cycle needs at least 2 s)", Shown(*.duration_s))]
    TooShort {
        /// The last row, or the file.
        place: Place,
        /// Its duration.
        duration_s: f64,
    },
    /// The trace lasts longer than any drive worth resampling to 1 s.
    #[error("{place}: the trace lasts {} s (at most {} s is accepted; is time in seconds?)", Shown(*.duration_s), Shown(*.max_s))]
    TooLong {
        /// The last row.
        place: Place,
        /// Its duration.
        duration_s: f64,
        /// The limit.
        max_s: f64,
    },
    /// A gear cell is not a whole number from 0 to 255.
    #[error(
        "{place}: '{text}' in column 'gear' is not a gear number (a whole number, 0 = neutral)"
    )]
    BadGear {
        /// The row.
        place: Place,
        /// The cell as written.
        text: String,
    },
    /// A gear the gearbox does not have.
    #[error(
        "{place}: gear {gear} is outside the {n_gears}-speed gearbox (gears 0 to {n_gears}, \
         0 = neutral)"
    )]
    GearOutOfRange {
        /// The row or step.
        place: Place,
        /// The gear asked for.
        gear: u8,
        /// Forward gears of the gearbox.
        n_gears: u8,
    },
    /// An acceleration no car on a test cycle reaches.
    #[error(
        "{place}: acceleration {} m/s² exceeds the plausible {} m/s² \
         (a unit mix-up or a glitch in the trace? set allow_implausible_accel to accept it)", Shown::fixed(*.accel_m_s2, 3), Shown(*.max_m_s2)
    )]
    ImplausibleAccel {
        /// The row ending the step.
        place: Place,
        /// The acceleration found (signed).
        accel_m_s2: f64,
        /// The limit in force.
        max_m_s2: f64,
    },
    /// A value beyond what roads and cars have (it would give nonsense, not an error, later).
    #[error("{place}: {what} {} is outside the plausible range {range}", Shown(*.value))]
    Implausible {
        /// The row or step.
        place: Place,
        /// The quantity (`grade`, `speed`).
        what: &'static str,
        /// The value, in the unit of `range`.
        value: f64,
        /// The range accepted, with its unit and why.
        range: &'static str,
    },
    /// A cycle read whole (JSON) is inconsistent.
    #[error("{place}: {rule}")]
    InvalidCycle {
        /// The file and field.
        place: Place,
        /// The rule broken.
        rule: String,
    },
    /// Neither a built-in cycle nor an existing file.
    #[error("'{name}' is neither a built-in cycle ({known}) nor an existing file")]
    UnknownCycle {
        /// What was asked for.
        name: String,
        /// The built-in names.
        known: String,
    },
    /// A gear schedule breaks a rule.
    #[error("gear schedule: {rule}")]
    InvalidSchedule {
        /// The rule broken.
        rule: String,
    },
}
