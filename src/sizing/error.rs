//! Why a design cannot be sized.

use crate::gas::GasError;
use crate::hydraulics::accumulator::AccumulatorSizingError;

/// Why the sizing of a design (or of the study) has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SizingError {
    /// No design of the study has a `[design.sizing]` table.
    #[error("no design has a [design.sizing] table: nothing to size")]
    NothingToSize,
    /// The study document has no `[[design]]` to patch.
    #[error("the study has no [[design]]")]
    NoDesigns,
    /// A table the design's kind needs.
    #[error("a {kind} design needs [design.{table}]")]
    MissingTable { kind: &'static str, table: &'static str },
    #[error("case `{case}`: depth {depth_m} m is longer than the {capacity_m} m of cable on the drum")]
    DepthBeyondDrum { case: String, depth_m: f64, capacity_m: f64 },
    #[error("the load pressure leaves no pressure drop over the valve")]
    NoValveDrop,
    /// The accumulator's gas at full compression is outside its model's range.
    #[error("accumulator at full compression: {0}")]
    AccumulatorRange(GasError),
    #[error("the precharge {:.1} bar is above the lowest working pressure {:.1} bar", precharge_pa * 1e-5, lowest_pa * 1e-5)]
    PrechargeAboveLowest { precharge_pa: f64, lowest_pa: f64 },
    #[error("none of the {tried} catalogue combinations around the continuous optimum meets the requirements")]
    NoCatalogueFit { tried: usize },
    /// The sized study could not be written as TOML (the serialiser's message).
    #[error("the sized study cannot be written: {0}")]
    Serialise(String),
    #[error(transparent)]
    Accumulator(#[from] AccumulatorSizingError),
    #[error(transparent)]
    Gas(#[from] GasError),
    /// One design's failure, named.
    #[error("design `{design}`: {source}")]
    Design { design: String, source: Box<SizingError> },
}
