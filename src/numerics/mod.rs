//! Numerical building blocks shared by the layers above: interpolation, a content digest, the
//! dialects of delimited text, the Gaussian distribution and the extremes of Gaussian processes.

pub mod delimited;
pub mod digest;
pub mod gaussian;
pub mod intern;
pub mod interpolation;
