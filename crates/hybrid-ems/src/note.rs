//! What a job says besides its result: the lines the CLI prints on stderr (and the Python
//! package gives as warnings), each a variant so a front end can place it.

use std::fmt;

/// What is said (after `note: `) when a result's consumption per distance is undefined.
pub const UNDEFINED_PER_DISTANCE: &str =
    "the trace drives no distance: l/100 km is undefined (null in the JSON)";

/// A note on a job. Display is the whole line as the CLI prints it on stderr, its prefix
/// (`grid: `, `note: `, `warning: `) included.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Note {
    /// What a grid that takes long or much memory will need, said before it is solved.
    Grid(String),
    /// What a forward run (`simulate`, PMP) that takes long or much memory will need, said
    /// before it starts; the prefix is the job (`simulate`, `pmp`).
    Run(&'static str, String),
    /// The grid cannot hold the battery's start SOC exactly: the DP ran from and back to the
    /// nearest node.
    SocSnap(String),
    /// The trace drives no distance, so every `*_l_per_100km` of the result JSON is null
    /// (the text output says "undefined" in place of the number).
    UndefinedPerDistance,
    /// PMP's shooting found no costate that ends within the tolerance of the start SOC.
    PmpUnconverged(String),
    /// A sweep's design file could not be used and the design was run again.
    Unusable(String),
}

impl Note {
    /// The text after the prefix.
    pub fn text(&self) -> &str {
        match self {
            Note::Grid(s)
            | Note::Run(_, s)
            | Note::SocSnap(s)
            | Note::PmpUnconverged(s)
            | Note::Unusable(s) => s,
            Note::UndefinedPerDistance => UNDEFINED_PER_DISTANCE,
        }
    }

    /// The prefix the CLI puts before it: `grid`, the job, `note` or `warning`.
    pub fn prefix(&self) -> &'static str {
        match self {
            Note::Grid(_) => "grid",
            Note::Run(job, _) => job,
            Note::SocSnap(_) | Note::UndefinedPerDistance | Note::Unusable(_) => "note",
            Note::PmpUnconverged(_) => "warning",
        }
    }
}

impl fmt::Display for Note {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.prefix(), self.text())
    }
}
