//! Numerical building blocks shared by the layers above: interpolation, a content digest.

pub mod digest;
pub mod intern;
pub mod interpolation;
