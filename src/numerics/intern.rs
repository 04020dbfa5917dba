//! Names read back from a file as the `&'static str` the plants use for their columns and
//! pressures: each distinct name is stored once for the life of the process.

use std::collections::BTreeSet;
use std::sync::Mutex;

static NAMES: Mutex<BTreeSet<&'static str>> = Mutex::new(BTreeSet::new());

/// `name` as a `&'static str`; the same text gives the same pointer. Memory grows only with the
/// number of distinct names (a few dozen column names).
pub fn intern(name: &str) -> &'static str {
    let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(n) = names.get(name) {
        return n;
    }
    let leaked: &'static str = Box::leak(name.to_owned().into_boxed_str());
    names.insert(leaked);
    leaked
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_name_is_stored_once() {
        let a = intern(&String::from("piston_pressure_bar"));
        let b = intern("piston_pressure_bar");
        assert_eq!(a, "piston_pressure_bar");
        assert!(std::ptr::eq(a, b));
        assert!(!std::ptr::eq(intern("x_m"), a));
    }
}
