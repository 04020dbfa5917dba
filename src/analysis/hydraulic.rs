//! The hydraulic mode of a valve-controlled actuator, linearised at its operating point
//! (3.19, 3.29), and the (5.4) stability limit of the valve–actuator loop.

use crate::hydraulics::Actuator;
pub use crate::hydraulics::mode::{HydraulicMode, mode};
use crate::system::HeaveSystem;

/// The hydraulic mode of `sys` at its initial state (valve centred, cable and load excluded:
/// they form a much softer spring).
pub fn hydraulic_mode<A: Actuator>(sys: &HeaveSystem<A>) -> HydraulicMode {
    sys.hydraulic_mode()
}
