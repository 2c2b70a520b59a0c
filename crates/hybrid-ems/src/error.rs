//! The one error of the API: what went wrong, as a variant a caller can match, with the
//! message the CLI prints after `error: ` (and the Python package raises) as its Display.

use crate::{GridSize, RunSize};

/// Why a job could not be done. Display is the message for a person, the same from every
/// front end; the variant says what kind of cause it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// An option is unknown, out of range, or contradicts another option or the vehicle; the
    /// message names it as the command line spells it (`--grid-j`), the Python keywords being
    /// the same names in snake case.
    #[error("{0}")]
    Option(String),
    /// An input cannot be read or is invalid: a vehicle, part, cycle, controller, sweep or
    /// component file, a preset or built-in name that does not exist, or a vehicle that does
    /// not suit the job (no battery to optimise).
    #[error("{0}")]
    Input(String),
    /// The vehicle cannot do what is asked on this cycle: a step beyond its limits, no
    /// feasible path through the grid, a controller with no feasible decision.
    #[error("{0}")]
    Infeasible(String),
    /// The DP grid asked for would need more memory than allowed
    /// ([`MAX_GRID_BYTES`](crate::MAX_GRID_BYTES)); refused before anything is allocated.
    #[error("{message}")]
    TooBig {
        /// The grid asked for.
        size: GridSize,
        /// What is said.
        message: String,
    },
    /// A forward run (`simulate`, PMP) would need more memory than allowed
    /// ([`MAX_GRID_BYTES`](crate::MAX_GRID_BYTES)); refused before it starts.
    #[error("{message}")]
    RunTooBig {
        /// The run asked for.
        size: RunSize,
        /// What is said.
        message: String,
    },
    /// A number of a result is NaN or infinite: the message names where it arose.
    #[error("{0}")]
    NonFinite(String),
    /// The job was cancelled through its [`Context`](crate::Context) (a sweep says how far
    /// it got).
    #[error("{0}")]
    Interrupted(String),
    /// An output could not be written (a sweep's directory, its tables).
    #[error("{0}")]
    Output(String),
    /// A broken invariant of the library (a bug), reported instead of a panic.
    #[error("{0}")]
    Internal(String),
}

/// The API's result.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// The error of an interrupted job.
    pub(crate) fn interrupted() -> Self {
        Error::Interrupted("interrupted".into())
    }

    /// The error with `prefix: ` put before its message (the input as the user named it).
    pub(crate) fn within(self, prefix: &str) -> Self {
        let p = |m: String| format!("{prefix}: {m}");
        match self {
            Error::Option(m) => Error::Option(p(m)),
            Error::Input(m) => Error::Input(p(m)),
            Error::Infeasible(m) => Error::Infeasible(p(m)),
            Error::TooBig { size, message } => Error::TooBig {
                size,
                message: p(message),
            },
            Error::RunTooBig { size, message } => Error::RunTooBig {
                size,
                message: p(message),
            },
            Error::NonFinite(m) => Error::NonFinite(p(m)),
            Error::Interrupted(m) => Error::Interrupted(p(m)),
            Error::Output(m) => Error::Output(p(m)),
            Error::Internal(m) => Error::Internal(p(m)),
        }
    }
}

impl From<drivetrain::LoadError> for Error {
    fn from(e: drivetrain::LoadError) -> Self {
        Error::Input(e.to_string())
    }
}

impl From<cycles::CycleError> for Error {
    fn from(e: cycles::CycleError) -> Self {
        Error::Input(e.to_string())
    }
}

impl From<components::FieldError> for Error {
    fn from(e: components::FieldError) -> Self {
        Error::Input(e.to_string())
    }
}

impl From<problem::ProblemError> for Error {
    fn from(e: problem::ProblemError) -> Self {
        use problem::ProblemError as P;
        let message = e.to_string();
        match e {
            P::NotHybrid(_) => Error::Input(message),
            P::Setting { .. } => Error::Option(message),
            P::Cycle(_) | P::Infeasible { .. } => Error::Infeasible(message),
            P::TooBig { size } => Error::TooBig { size, message },
        }
    }
}

impl From<problem::OptimizeError> for Error {
    fn from(e: problem::OptimizeError) -> Self {
        use problem::OptimizeError as O;
        match e {
            O::Problem(p) => p.into(),
            O::Solver { .. } => Error::Infeasible(e.to_string()),
            O::Reconstruct { .. } => Error::Internal(e.to_string()),
        }
    }
}

impl From<rules::RulesError> for Error {
    fn from(e: rules::RulesError) -> Self {
        use rules::RulesError as R;
        let message = e.to_string();
        match e {
            R::NotHybrid(_) | R::Parameter { .. } | R::Load { .. } | R::Mismatch { .. } => {
                Error::Input(message)
            }
            R::Setting { .. } => Error::Option(message),
            R::Cycle(_) | R::Step { .. } | R::NoFeasiblePoint { .. } | R::Derive(_) | R::Pmp(_) => {
                Error::Infeasible(message)
            }
            R::Optimize(_) => Error::Internal(message),
        }
    }
}

impl From<drivetrain::SimError> for Error {
    fn from(e: drivetrain::SimError) -> Self {
        match e {
            drivetrain::SimError::Infeasible { .. } => Error::Infeasible(e.to_string()),
            drivetrain::SimError::Cycle(c) => c.into(),
        }
    }
}

impl From<performance::AccelError> for Error {
    fn from(e: performance::AccelError) -> Self {
        use performance::AccelError as A;
        match e {
            A::Setting { .. } => Error::Option(e.to_string()),
            A::CannotStart { .. } | A::Unbounded { .. } => Error::Infeasible(e.to_string()),
        }
    }
}

impl From<sweep::SweepError> for Error {
    fn from(e: sweep::SweepError) -> Self {
        use sweep::SweepError as S;
        let message = e.to_string();
        match e {
            S::File { .. } | S::Axis { .. } | S::Field { .. } | S::Merge(_) => {
                Error::Input(message)
            }
            S::Store { .. } | S::Output(_) => Error::Output(message),
            S::Stopped { .. } => Error::Interrupted(message),
        }
    }
}

impl From<outputs::OutputError> for Error {
    fn from(e: outputs::OutputError) -> Self {
        Error::Output(e.to_string())
    }
}

impl From<serde_json::Error> for Error {
    fn from(e: serde_json::Error) -> Self {
        Error::Internal(e.to_string())
    }
}
