//! The names a study's `[[design]]`s and `[[case]]`s give in its file, whether or not their
//! tables resolved. A name another table refers to is looked up here: a design refused for its
//! own reasons has said what failed, and is not said again as "no design named …".

use crate::study::params::KeyError;
use crate::study::schema::RawStudy;

/// What a name names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Named {
    Design,
    Case,
}

/// The names of the study's designs and cases, in file order.
#[derive(Debug, Clone, Default)]
pub struct GivenNames {
    pub designs: Vec<String>,
    pub cases: Vec<String>,
}

impl GivenNames {
    pub fn of(raw: &RawStudy) -> Self {
        GivenNames {
            designs: raw.design.iter().filter_map(|d| d.name.clone()).collect(),
            cases: raw.case.iter().filter_map(|c| c.name.clone()).collect(),
        }
    }

    /// The error at `key` when the study gives no design (or case) named `name`, listing the
    /// names it does give; `None` when it gives one, resolved or not.
    pub fn missing(&self, what: Named, key: impl Into<String>, name: &str) -> Option<KeyError> {
        let (word, names) = match what {
            Named::Design => ("design", &self.designs),
            Named::Case => ("case", &self.cases),
        };
        if names.iter().any(|n| n == name) {
            return None;
        }
        let known = if names.is_empty() {
            format!("the study has no {word}")
        } else {
            format!("the study has {}", names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", "))
        };
        Some(KeyError::value(key, format!("no {word} named `{name}`; {known}")))
    }

    /// [`missing`](Self::missing) pushed into `errs`; true when the name is given.
    pub fn check(&self, what: Named, key: impl Into<String>, name: &str, errs: &mut Vec<KeyError>) -> bool {
        match self.missing(what, key, name) {
            Some(e) => {
                errs.push(e);
                false
            }
            None => true,
        }
    }
}

/// True when an error of `errs` lies at or under `table` (`vessel`, `design[2](motor)`): a
/// check that reads that table is not run, since the table's own error said what failed.
pub fn failed(errs: &[KeyError], table: &str) -> bool {
    errs.iter().any(|e| {
        e.key == table || e.key.strip_prefix(table).is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
    })
}
