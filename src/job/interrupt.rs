//! Stop requests from outside (SIGINT, SIGTERM): the command line's signal handler
//! records the signal here ([`request`]); the time loop asks at every step
//! ([`requested`]), finishes the step it is in, writes every record so far with
//! `status = "interrupted"` and returns, and a sweep starts no further run. Only atomics,
//! so that a signal handler may call [`request`].

use std::sync::atomic::{AtomicI32, Ordering};

/// The signal of the first stop request (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Records a stop request by signal `sig` (the first one is kept); returns whether one
/// was already pending (a second signal: the caller exits at once).
pub fn request(sig: i32) -> bool {
    SIGNAL
        .compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst)
        .is_err()
}

/// The signal of the pending stop request, if any.
pub fn requested() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// Forgets a handled stop request (a program that goes on after an interrupted run, as a
/// test that resumes it does).
pub fn clear() {
    SIGNAL.store(0, Ordering::SeqCst);
}

/// The signal's name for messages (`SIGINT`, `SIGTERM`, else its number).
pub fn name(sig: i32) -> String {
    match sig {
        2 => "SIGINT".into(),
        15 => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}
