//! The errors a task ends with, and the exit code each one means on the command line.

use crate::output::WriteError;
use crate::study::StudyError;

/// Why a task could not deliver.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The study file is not valid (every key error it has).
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A request the study cannot satisfy: a name it lacks, a task without its table, optimiser
    /// settings that contradict the study.
    #[error("{0}")]
    Invalid(String),
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The work itself failed: a design that cannot be analysed, a run that diverged, a figure
    /// that could not be drawn, a checkpoint that cannot be read.
    #[error("{0}")]
    Failed(String),
    /// Stopped by the user (Ctrl-C) or by `--stop-after`; what was finished is kept, and the
    /// message says how to go on.
    #[error("interrupted: {0}")]
    Interrupted(String),
}

impl Error {
    /// The command line's exit code: 2 for invalid input, 1 for failed work, 130 after Ctrl-C.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Study(_) | Error::Invalid(_) => 2,
            Error::Write(_) | Error::Failed(_) => 1,
            Error::Interrupted(_) => 130,
        }
    }
}

/// A result of a task.
pub type Result<T> = std::result::Result<T, Error>;
