//! Study files: schema, loading and checking, and assembly into systems.

pub mod build;
pub mod load;
pub mod params;
pub mod schema;

pub use load::{Case, Design, RigDef, Study, StudyError, load, parse};
