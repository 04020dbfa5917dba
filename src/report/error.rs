//! Why a figure or the report could not be made.

use crate::output::WriteError;
use crate::sizing::SizingError;
use std::path::PathBuf;

/// Why a figure could not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// plotters could not draw (its message).
    #[error("plot: {0}")]
    Draw(String),
    /// A figure file could not be written or renamed.
    #[error("{}: {source}", file.display())]
    Io { file: PathBuf, source: std::io::Error },
    /// A run's spilled rows could not be read back.
    #[error("cannot read back the rows of {dir:?}: {source}")]
    Rows { dir: PathBuf, source: std::io::Error },
    /// A column the figure plots is not among the run's outputs.
    #[error("the run has no column {0}")]
    NoColumn(String),
    #[error(transparent)]
    Write(#[from] WriteError),
}

impl FigureError {
    /// plotters' drawing error.
    pub fn draw(e: impl std::fmt::Display) -> Self {
        FigureError::Draw(e.to_string())
    }
}

/// Why the report could not be written or its references checked.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error(transparent)]
    Write(#[from] WriteError),
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// A figure to inline into the HTML could not be read.
    #[error("{}: {source}", file.display())]
    Read { file: PathBuf, source: std::io::Error },
    /// The sizing a `[[reference]]` reads could not be made.
    #[error(transparent)]
    Sizing(#[from] SizingError),
    /// A `[[reference]]` metric its source does not write.
    #[error("{}: `reference[{index}].metric`: `{metric}` is not a figure of the {source_name}; it has {known}", file.display())]
    Reference { file: PathBuf, index: usize, metric: String, source_name: &'static str, known: String },
}

impl ReportError {
    /// Whether the study (the input) is at fault, not the work.
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, ReportError::Reference { .. })
    }
}
