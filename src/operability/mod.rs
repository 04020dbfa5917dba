//! Operability: for what fraction of a site's time a design can do the job. This part holds the
//! site's sea states (an hourly record and its scatter table) and the weather windows of a
//! criterion in the record; `criteria` and `assess` run the designs
//! on its cells and judge them.

pub mod assess;
pub mod criteria;
pub mod scatter;
pub mod windows;

pub use scatter::{Bins, PeriodKind, RecordError, ScatterTable, SeaStateRecord};
pub use windows::{Windows, hours, windows};
