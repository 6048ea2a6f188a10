//! Command-line tools that die quietly when their reader goes away.
//!
//! Rust ignores SIGPIPE, so `println!` to a closed pipe (`edmd-bench --latency
//! | head -3`) panics with "failed printing to stdout: Broken pipe". Filters
//! on Unix are expected to stop silently instead, as with the default action
//! of SIGPIPE, which [`restore_default`] puts back. Files are written
//! atomically elsewhere (temporary file, then rename), so a run stopped this
//! way leaves no partial output behind.

/// Restores the default action of SIGPIPE (terminate). Call first in `main`.
pub fn restore_default() {
    #[cfg(unix)]
    // SAFETY: signal(2) with SIG_DFL installs no handler, so no code runs
    // in signal context; called at the start of main, before any thread.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
