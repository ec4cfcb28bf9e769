//! SIGINT and SIGTERM during `cranesim run` (issue 7): the first signal
//! sets the stop flag to the exit code (130 for SIGINT, 143 for SIGTERM, the
//! shell convention 128 + signal number); the runner starts no new cycle,
//! lets the cycles in flight finish, saves them and returns. A second signal
//! exits at once with the same code.

use signal_hook::consts::{SIGINT, SIGTERM};
use std::sync::atomic::{AtomicBool, AtomicUsize};
use std::sync::Arc;

/// Exit code after SIGINT.
pub const SIGINT_EXIT: usize = 130;
/// Exit code after SIGTERM.
pub const SIGTERM_EXIT: usize = 143;

/// Installs the handlers; `stop` becomes the exit code on the first signal.
pub fn install(stop: &Arc<AtomicUsize>) -> Result<(), String> {
    let seen = Arc::new(AtomicBool::new(false));
    for (signal, code) in [(SIGINT, SIGINT_EXIT), (SIGTERM, SIGTERM_EXIT)] {
        let err = |e: std::io::Error| format!("cannot install the handler of signal {signal}: {e}");
        // Order matters: the shutdown test runs before the flag is set, so
        // only a second signal exits at once.
        signal_hook::flag::register_conditional_shutdown(signal, code as i32, Arc::clone(&seen))
            .map_err(err)?;
        signal_hook::flag::register(signal, Arc::clone(&seen)).map_err(err)?;
        signal_hook::flag::register_usize(signal, Arc::clone(stop), code).map_err(err)?;
    }
    Ok(())
}
