//! Temporary files and the process-wide registry of what this process has on disk
//! that is not (yet) an output: its temporaries and the lock files it holds.
//!
//! The registry is what the signal path cleans ([`end_of_process`]). Every temporary
//! is created and entered under the registry's mutex, and the commit's renames run
//! under it too, so a signal either finds a temporary in the registry or finds none
//! on disk, and never interrupts a set halfway through its renames. The signal path
//! keeps the mutex until the process is gone, so nothing new is made after it
//! cleaned.
//!
//! Temporaries are named `.<name>.tmp-<pid>-<n>` beside their target (`n` counts
//! within the process, so two sets of one process never share a name). After a
//! SIGKILL nobody removes them; the next run that writes into the same directory
//! does ([`remove_stale`]), once it has checked that their writer is dead.

use super::lock;
use std::ffi::OsStr;
use std::fs::{self, File};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

#[derive(Default)]
pub(crate) struct Registry {
    /// Temporaries this process made and has not renamed or removed.
    pub temps: Vec<PathBuf>,
    /// Lock files this process holds (removed while held: see `lock`).
    pub locks: Vec<PathBuf>,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    temps: Vec::new(),
    locks: Vec::new(),
});

/// The registry, locked. A panic while it was held leaves it usable: its lists are
/// only ever pushed to and removed from whole.
pub(crate) fn registry() -> MutexGuard<'static, Registry> {
    REGISTRY.lock().unwrap_or_else(PoisonError::into_inner)
}

static NEXT: AtomicU64 = AtomicU64::new(0);

/// Create a new, empty temporary for `name` in `dir`, registered.
pub(crate) fn create(dir: &Path, name: &OsStr) -> io::Result<(PathBuf, File)> {
    let path = name_in(dir, name);
    let mut reg = registry();
    let file = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&path)?;
    reg.temps.push(path.clone());
    Ok((path, file))
}

/// Remove a temporary (if still there) and forget it.
pub(crate) fn discard(path: &Path) {
    discard_held(&mut registry(), path);
}

/// Forget a temporary that has become an output (called with the registry held,
/// right after its rename).
pub(crate) fn forget(reg: &mut Registry, path: &Path) {
    reg.temps.retain(|p| p != path);
}

/// Remove a temporary (if still there) and forget it, the registry already held.
pub(crate) fn discard_held(reg: &mut Registry, path: &Path) {
    let _ = fs::remove_file(path);
    reg.temps.retain(|p| p != path);
}

/// Hard-link `target` (in `dir`, named `name`) to a new registered temporary: a
/// backup to put back if the commit fails halfway.
pub(crate) fn backup(
    reg: &mut Registry,
    target: &Path,
    dir: &Path,
    name: &OsStr,
) -> io::Result<PathBuf> {
    let path = name_in(dir, name);
    fs::hard_link(target, &path)?;
    reg.temps.push(path.clone());
    Ok(path)
}

fn name_in(dir: &Path, name: &OsStr) -> PathBuf {
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(
        ".{}.tmp-{}-{n}",
        name.to_string_lossy(),
        std::process::id()
    ))
}

/// The signal path: remove every registered temporary and held lock file, and keep
/// the registry locked for the rest of the process's life (it is about to exit).
/// Waits for a commit in progress to finish its renames. Returns how many
/// temporaries were removed.
pub fn end_of_process() -> usize {
    let reg = registry();
    let mut removed = 0;
    for p in &reg.temps {
        if fs::remove_file(p).is_ok() {
            removed += 1;
        }
    }
    for p in &reg.locks {
        // Held by this process, so removing it is safe (see `lock`).
        let _ = fs::remove_file(p);
    }
    std::mem::forget(reg);
    removed
}

/// The pid in a temporary's name: `.<name>.tmp-<pid>-<n>`, or `.<name>.tmp-<pid>`
/// as earlier versions named them.
pub(crate) fn writer_pid(file_name: &str) -> Option<u32> {
    if !file_name.starts_with('.') {
        return None;
    }
    let (_, tail) = file_name.rsplit_once(".tmp-")?;
    let (pid, n) = match tail.split_once('-') {
        Some((pid, n)) => (pid, Some(n)),
        None => (tail, None),
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if !digits(pid) || !n.is_none_or(digits) {
        return None;
    }
    pid.parse().ok()
}

/// Whether process `pid` is gone: `kill(pid, 0)` fails with ESRCH. (EPERM means it
/// exists under another user: alive.)
pub(crate) fn is_dead(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return false;
    };
    if pid <= 0 {
        return false;
    }
    // SAFETY: kill with signal 0 sends nothing; it only checks the pid.
    let r = unsafe { libc::kill(pid, 0) };
    r == -1 && io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH)
}

/// Remove, in `dir`, the temporaries of processes that are dead (killed before they
/// could clean up) and lock files nobody holds. Errors are ignored: this is
/// housekeeping, not the run's work. Returns what was removed.
pub(crate) fn remove_stale(dir: &Path) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    let Ok(entries) = fs::read_dir(dir) else {
        return removed;
    };
    let me = std::process::id();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let path = entry.path();
        if let Some(pid) = writer_pid(name) {
            let is_file = entry.file_type().is_ok_and(|t| t.is_file());
            if pid != me && is_dead(pid) && is_file && fs::remove_file(&path).is_ok() {
                removed.push(path);
            }
        } else if name.starts_with('.') && name.ends_with(".lock") && lock::remove_if_free(&path) {
            removed.push(path);
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_carry_the_pid() {
        assert_eq!(writer_pid(".fig04.svg.tmp-1234-7"), Some(1234));
        assert_eq!(writer_pid(".fig04.svg.tmp-1234"), Some(1234)); // earlier versions
        assert_eq!(writer_pid(".a.tmp-1.tmp-99-0"), Some(99));
        for not in [
            "fig04.svg.tmp-1234",
            ".fig04.svg.tmp-",
            ".fig04.svg.tmp-12a",
            ".fig04.svg.tmp-12-",
            ".notes.tmp",
        ] {
            assert_eq!(writer_pid(not), None, "{not}");
        }
    }

    #[test]
    fn a_dead_process_is_told_from_a_live_one() {
        assert!(!is_dead(std::process::id()));
        assert!(!is_dead(1), "pid 1 always exists (EPERM counts as alive)");
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap(); // reaped: the pid is free
        assert!(is_dead(pid));
    }

    #[test]
    fn stale_temporaries_of_dead_writers_go_and_live_ones_stay() {
        let dir = std::env::temp_dir().join(format!("bd-stale-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let me = std::process::id();
        let names = [
            format!(".x.csv.tmp-{dead}-3"),
            format!(".x.csv.tmp-{dead}"),
            format!(".x.csv.tmp-{me}-0"),
            ".x.csv.tmp-1-0".to_string(),
            "x.csv".to_string(),
        ];
        for n in &names {
            fs::write(dir.join(n), "x").unwrap();
        }
        let removed = remove_stale(&dir);
        assert_eq!(removed.len(), 2, "{removed:?}");
        for n in &names[..2] {
            assert!(!dir.join(n).exists(), "{n} kept");
        }
        for n in &names[2..] {
            assert!(dir.join(n).exists(), "{n} removed");
        }
        fs::remove_dir_all(dir).unwrap();
    }
}
