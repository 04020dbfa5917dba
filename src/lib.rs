//! heavecomp: design, sizing and time-domain simulation of offshore hydraulic heave compensation.
//!
//! Layers, from the bottom: [`solver`] (integration, no physics), the components ([`sea`],
//! [`crane`], [`mechanics`], [`hydraulics`], [`control`]), the assembled [`system`]s, the static
//! [`sizing`], and the
//! [`study`] files with their [`output`]s.

pub mod analysis;
pub mod control;
pub mod crane;
pub mod error;
pub mod gas;
pub mod hydraulics;
pub mod mechanics;
pub mod operability;
pub mod operations;
pub mod optimise;
pub mod output;
pub mod report;
pub mod runs;
pub mod sea;
pub mod sensors;
pub mod sizing;
pub mod solver;
pub mod study;
pub mod system;
pub mod tasks;

pub use error::{Error, Result};
