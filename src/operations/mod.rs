//! Marine operations: what the crane is told to do besides holding the load still. The winch's
//! pay-out profile for lowering and hoisting (`payout`) and the load on a cable of changing
//! length that follows it, through the splash zone (`lowering`).

pub mod lowering;
pub mod payout;

pub use lowering::{Lowering, WinchDrum};
pub use payout::{PayoutProfile, PayoutSpec, PayoutState};
