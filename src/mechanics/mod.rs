//! Payload and hoisting mechanism (chapter 2).

pub mod cable;
pub mod drum;
pub mod load;
pub mod splash;
pub mod suspension;

pub use cable::{Cable, CableSpan};
pub use drum::{Drum, DrumState};
pub use load::Load;
pub use splash::{SplashBody, SplashForces};
pub use suspension::{CableForces, Suspension, SuspensionState};
