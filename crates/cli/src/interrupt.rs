//! Stopping cleanly on Ctrl-C (SIGINT) or SIGTERM, shared by `rlpath train` and
//! `rlpath compare`.
//!
//! [`install`] replaces the default action of both signals (which kills the process at
//! once, mid-write) with a flag the training loops poll at every episode boundary
//! ([`requested`]): runs then end as if their budget were spent, write their checkpoint and
//! a summary marked incomplete, and the command exits with [`exit_code`], 128 + the
//! signal's number as a shell reports a process killed by it (130 for SIGINT, 143 for
//! SIGTERM). A second signal while stopping exits at once with that status: every file
//! is written atomically, so nothing is left half-written even then.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;

use signal_hook::consts::signal::{SIGINT, SIGTERM};
use signal_hook::flag;

/// The signal received (0: none). Static, so the handlers can borrow it for ever.
static SIGNAL: AtomicUsize = AtomicUsize::new(0);
/// Set by the first signal; arms the immediate exit on the second.
static ARMED: AtomicBool = AtomicBool::new(false);

/// Installs the handlers for SIGINT and SIGTERM (once per process; later calls return the
/// first one's result).
///
/// # Errors
/// When the operating system refuses a handler (the message names the signal).
pub fn install() -> Result<(), String> {
    static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();
    INSTALLED
        .get_or_init(|| {
            for (sig, name) in [(SIGINT, "SIGINT"), (SIGTERM, "SIGTERM")] {
                let status = 128 + sig;
                // Order matters: the exit runs first and only once the flag is armed.
                flag::register_conditional_shutdown(sig, status, &ARMED)
                    .and_then(|_| flag::register(sig, &ARMED))
                    .and_then(|_| flag::register_usize(sig, &SIGNAL, sig as usize))
                    .map_err(|e| format!("cannot install a handler for {name}: {e}"))?;
            }
            Ok(())
        })
        .clone()
}

/// The signal received since [`install`], if any (`SIGINT` = 2, `SIGTERM` = 15).
pub fn requested() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => i32::try_from(s).ok(),
    }
}

/// The exit status for a command stopped by `signal`: 128 + its number.
pub fn exit_code(signal: i32) -> u8 {
    u8::try_from(128 + signal).unwrap_or(1)
}

/// The signal's name, for messages.
pub fn signal_name(signal: i32) -> &'static str {
    match signal {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_follow_the_shell_convention() {
        assert_eq!(exit_code(SIGINT), 130);
        assert_eq!(exit_code(SIGTERM), 143);
        assert_eq!(signal_name(SIGTERM), "SIGTERM");
    }
}
