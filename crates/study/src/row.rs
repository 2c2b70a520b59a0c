//! What an experiment produces: rows of the summary (ours beside the thesis's), and its
//! section of the report (what was run, notes, figures, CSVs).

use serde::{Deserialize, Serialize};

/// One row of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    /// Stable id, e.g. `5.5/V`.
    pub id: String,
    /// What is measured.
    pub quantity: String,
    /// Unit of `ours` and `thesis`.
    pub unit: String,
    /// Our figure.
    pub ours: f64,
    /// The thesis's figure, where it gives one (filled from `studies/thesis/` by the
    /// study after the experiment ran).
    pub thesis: Option<f64>,
}

impl Row {
    /// Fuel in l/100 km.
    pub fn fuel(id: impl Into<String>, ours: f64) -> Self {
        Self::other(id, "fuel", "l/100km", ours)
    }
    /// Fuel in grams.
    pub fn grams(id: impl Into<String>, ours: f64) -> Self {
        Self::other(id, "fuel", "g", ours)
    }
    /// Anything else.
    pub fn other(id: impl Into<String>, quantity: &str, unit: &str, ours: f64) -> Self {
        Row {
            id: id.into(),
            quantity: quantity.into(),
            unit: unit.into(),
            ours,
            thesis: None,
        }
    }

    /// The same row compared with a published number given elsewhere than
    /// `studies/thesis/` (Appendix F's `steps.json`).
    #[must_use]
    pub fn compared(mut self, thesis: Option<f64>) -> Self {
        self.thesis = thesis;
        self
    }
}

/// The unit of a row that is a wall-clock time (it varies run to run, so it goes to
/// timings.json, not summary.json); simulated times such as a 0–100 km/h time are in `s`.
pub const WALL_CLOCK_S: &str = "s (wall clock)";

/// What one experiment produced.
#[derive(Debug, Default)]
pub struct Section {
    /// Rows for the report table and summary.json.
    pub rows: Vec<Row>,
    /// What was run, for the report.
    pub what: String,
    /// Assumptions that explain gaps.
    pub notes: Vec<String>,
    /// Figures written: (file name under figures/, caption).
    pub figures: Vec<(String, String)>,
    /// CSV files: (file name under csv/, contents).
    pub csv: Vec<(String, Vec<u8>)>,
}
