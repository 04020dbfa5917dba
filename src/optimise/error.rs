//! Why an optimisation cannot start or go on. A failing candidate is not an error: it is
//! recorded as failed with its reason ([`super::evaluate::RunFailure`]) and the search goes on.

use crate::sizing::SizingError;
use std::path::PathBuf;

/// Why an optimisation cannot start or go on.
#[derive(Debug, thiserror::Error)]
pub enum OptimiseError {
    /// The study has no `[optimise]`.
    #[error("{}: the study has no [optimise] table", file.display())]
    NoTable { file: PathBuf },
    /// A setting the study cannot honour (`optimise.<key>`, `variable[i].key`).
    #[error("{}: `{key}`: {message}", file.display())]
    Setting { file: PathBuf, key: String, message: String },
    /// The start design is not a valid study.
    #[error("{}: the start design: {brief}", file.display())]
    StartDesign { file: PathBuf, brief: String },
    /// The start from the sizing failed.
    #[error(transparent)]
    Sizing(#[from] SizingError),
    /// A checkpoint or an output could not be read or written.
    #[error("{}: {source}", file.display())]
    Io { file: PathBuf, source: std::io::Error },
    /// A checkpoint line that is not an evaluation of this study.
    #[error("{}: line {line}: not an evaluation of this study", file.display())]
    CorruptCheckpoint { file: PathBuf, line: usize },
    /// A checkpoint without the fingerprint line.
    #[error(
        "{}: not a checkpoint of this version of heavecomp (no fingerprint on its first line); run without --resume to start afresh",
        file.display()
    )]
    NotACheckpoint { file: PathBuf },
    /// A checkpoint of another optimisation: the keys that differ.
    #[error(
        "{}: the checkpoint was written for a different optimisation ({changed} changed); its evaluations do not hold for this one: run without --resume to start afresh",
        file.display()
    )]
    OtherOptimisation { file: PathBuf, changed: String },
}

impl OptimiseError {
    /// Whether the input is at fault (a study or a `--resume` the optimiser cannot honour), not
    /// the work.
    pub fn is_invalid_input(&self) -> bool {
        matches!(
            self,
            OptimiseError::NoTable { .. }
                | OptimiseError::Setting { .. }
                | OptimiseError::StartDesign { .. }
                | OptimiseError::NotACheckpoint { .. }
                | OptimiseError::OtherOptimisation { .. }
        )
    }
}
