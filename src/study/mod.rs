//! Study files: schema, loading and checking, and assembly into systems.

pub mod assemble;
pub mod budget;
pub mod build;
pub mod catalogue;
pub mod checks;
mod design_tables;
pub mod keypath;
pub mod load;
mod merge;
pub mod model;
pub mod params;
pub mod relocate;
pub mod schema;
pub mod statics;
mod type_errors;
pub mod uncertainty;

pub use load::{StudyError, from_document, load, parse};
pub use model::{Case, Design, RigDef, Study};

/// The study-file reference (Markdown), generated from the parameter declarations; it is
/// `docs/study-reference.md` (regenerate with `heavecomp reference > docs/study-reference.md`).
pub fn reference_document() -> String {
    let head = "# Study-file reference\n\n\
Generated from the parameter declarations by `heavecomp reference > docs/study-reference.md`; a test\n\
keeps it current. Pressures are absolute. A key without a default is required. `[[design]]`,\n\
`[[case]]` and `[[rig]]` are arrays of tables; an entry may start from an earlier one with\n\
`based_on = \"name\"` and override any key, and leave out inherited tables or keys with\n\
`drop`, dotted paths inside the entry (a design based on a pumped one goes back to the ideal\n\
source with `drop = [\"pump\", \"hpu_accumulator\"]` and `supply.kind = \"ideal\"`). Unknown keys are errors, so a misspelt key or a key in the wrong unit\n\
(`stroke_mm` for `stroke_m`) is reported, never ignored. What else is checked before any work,\n\
and what only warns: `docs/checks.md`.\n\n";
    format!("{head}{}", params::reference_markdown(&schema::all_tables()))
}
