//! Sea state and vessel motion (sections 1.4–1.5).

pub mod motion;
pub mod mru_file;
pub mod realisation;
pub mod spectrum;
pub mod surface;

pub use motion::{Calm, MruSample, VesselMotion};
pub use mru_file::MruRecord;
pub use realisation::{Harmonics, SpectralSea};
pub use spectrum::Spectrum;
