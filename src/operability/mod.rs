//! Operability: for what fraction of a site's time (its sea states, [`crate::sea::scatter`]) a
//! design can do the job: `criteria` judge a run, `assess` runs the designs on the occupied cells
//! of the site's scatter table and judges them, `windows` finds the workable spells in the record.

pub mod assess;
pub mod criteria;
pub mod windows;

pub use windows::{Windows, windows};
