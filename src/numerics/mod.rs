//! Numerical building blocks shared by the physics above: interpolation.

pub mod interpolation;
