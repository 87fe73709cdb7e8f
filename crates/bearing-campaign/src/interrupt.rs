//! Ending on a signal: SIGINT, SIGTERM, SIGHUP and SIGQUIT stop the process after it
//! has removed what it had half-written, and run the hooks of whatever must be put
//! back (the dashboard's terminal).
//!
//! A signal handler may do almost nothing (no allocation, no locks), so the handler
//! that `signal-hook` installs only wakes a thread of ours, which does the work in
//! ordinary code: it takes the output registry ([`crate::io::end_of_process`]) —
//! waiting for a set in the middle of its renames, so a set is never left half
//! renamed — removes every temporary and held lock file, keeps the registry so no
//! new temporary is made, runs the hooks, and hands the process to the binary's
//! `end_process` ([`install`]), which says what happened and exits (the binary
//! chooses the exit code; `bearing`'s is 128 + the signal's number, as a shell
//! reports a process its signal ended).
//!
//! The work of the main thread is not waited for: a 200 MB write in progress goes
//! on into a temporary that is already unlinked, until the exit ends it. SIGKILL
//! cannot be caught; what it leaves, the next run removes (see [`crate::io`]).

use signal_hook::consts::{SIGHUP, SIGINT, SIGQUIT, SIGTERM};
use signal_hook::iterator::Signals;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, PoisonError};

/// The signals that end the process this way.
pub const ENDING: [i32; 4] = [SIGINT, SIGTERM, SIGHUP, SIGQUIT];

type Hook = Box<dyn Fn() + Send>;

static HOOKS: Mutex<Vec<(u64, Hook)>> = Mutex::new(Vec::new());
static NEXT_HOOK: AtomicU64 = AtomicU64::new(0);

/// What a signal ended: the signal and how much was cleaned up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ending {
    /// The signal's number.
    pub signal: i32,
    /// Its name, `SIGINT`, `SIGTERM`, `SIGHUP` or `SIGQUIT`.
    pub name: &'static str,
    /// Unfinished files removed.
    pub removed: usize,
}

/// Start handling [`ENDING`] signals (once per process; later calls do nothing):
/// on one, clean up, run the hooks, then call `end_process`, which must end the
/// process. A library never calls this on its own: the binary does.
///
/// # Errors
///
/// The signal handlers cannot be registered, or the thread that waits for
/// them cannot be started.
pub fn install(end_process: fn(&Ending) -> !) -> std::io::Result<()> {
    static INSTALLED: Mutex<bool> = Mutex::new(false);
    let mut installed = INSTALLED.lock().unwrap_or_else(PoisonError::into_inner);
    if *installed {
        return Ok(());
    }
    let mut signals = Signals::new(ENDING)?;
    std::thread::Builder::new()
        .name("bearing-signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                end_process(&clean_up(signal))
            }
        })?;
    *installed = true;
    Ok(())
}

/// A hook run when a signal ends the process; removed when this is dropped.
#[must_use = "the hook is removed when this is dropped"]
pub struct OnSignal(u64);

/// Run `hook` if a signal ends the process while the returned guard lives.
pub fn on_signal(hook: impl Fn() + Send + 'static) -> OnSignal {
    let id = NEXT_HOOK.fetch_add(1, Ordering::Relaxed);
    HOOKS
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .push((id, Box::new(hook)));
    OnSignal(id)
}

impl Drop for OnSignal {
    fn drop(&mut self) {
        HOOKS
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .retain(|(id, _)| *id != self.0);
    }
}

/// Remove what is half-written and run the hooks.
fn clean_up(signal: i32) -> Ending {
    let removed = crate::io::end_of_process();
    for (_, hook) in HOOKS.lock().unwrap_or_else(PoisonError::into_inner).iter() {
        hook();
    }
    let name = match signal {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        SIGHUP => "SIGHUP",
        _ => "SIGQUIT",
    };
    Ending {
        signal,
        name,
        removed,
    }
}
