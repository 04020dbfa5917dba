//! Hydraulic components (chapter 3): oil, orifice, valve, cylinder, motor, relief valve, and the
//! anti-cavitation make-up check valves.

pub mod accumulator;
pub mod actuator;
pub mod cylinder;
pub mod fluid;
pub mod makeup;
pub mod mode;
pub mod motor;
pub mod orifice;
pub mod power;
pub mod relief;
pub mod supply;
pub mod valve;

pub use actuator::{Actuator, EndStop};
pub use cylinder::Cylinder;
pub use fluid::Fluid;
pub use makeup::MakeUp;
pub use motor::Motor;
pub use power::PowerUnit;
pub use relief::Relief;
pub use valve::{Valve, ValveFlows};
