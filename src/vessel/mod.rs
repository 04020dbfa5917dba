//! The vessel at the crane base: its motion (heave, roll, pitch and their rates) from a sea
//! realisation or a measured MRU record, and the rigid-body kinematics that carry it to any point
//! of the base (section 1.4).

pub mod kinematics;
pub mod motion;
pub mod mru_file;
pub mod spectral;

pub use motion::{Calm, MruSample, VesselMotion};
pub use mru_file::MruRecord;
pub use spectral::SpectralSea;
