//! Marine operations: what the crane is told to do besides holding the load still. This part
//! holds the winch's pay-out profile for lowering and hoisting (`payout`); the system that
//! follows it with a changing cable length is not built yet.

pub mod payout;

pub use payout::{PayoutProfile, PayoutSpec, PayoutState};
