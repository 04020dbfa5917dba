//! The request to stop (Ctrl-C): set once by the command line, read by every long loop.
//!
//! The run loop checks it every few hundred steps and ends an unfinished run with
//! [`crate::system::Divergence::Interrupted`]; the layers above discard what such a run gave
//! (a run, a sweep point, an optimiser evaluation) and write nothing of it. It is process-wide:
//! one request stops every run on every thread. Library users that never call [`request`] are
//! never stopped.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks every run in the process to stop at its next check (about every 256 integration steps).
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Withdraws a stop request, so that the next run goes on: for a host that lives on after a
/// stop (the Python package, after its `KeyboardInterrupt`). Never call it while runs go on.
pub fn clear() {
    REQUESTED.store(false, Ordering::SeqCst);
}

/// Whether a stop was asked for.
#[inline]
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}
