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
//! Temporaries are named `.<name>.tmp-<host>-<pid>-<n>` beside their target, built
//! from the name's raw bytes (a name that is not UTF-8 keeps its own bytes): `host`
//! is this host's id ([`host_id`]: 12 hex digits of a hash of the machine id, the
//! host name and the pid namespace), `pid` the writer's pid, and `n` counts within
//! the process (two sets of one process never share a name). After a SIGKILL nobody
//! removes them; the next run that writes the same output does ([`remove_stale`]),
//! under a strict rule, because a directory may be shared (a cluster's file system,
//! containers with their own pid numbers, other programs' files):
//!
//! - only temporaries of the outputs of this run are looked at, never other files
//!   of the directory, whatever their names;
//! - only those whose name carries this host's id (same machine, same host name,
//!   same pid namespace: a pid means the same process), and
//! - whose writer's pid is dead here (`kill(pid, 0)` fails with ESRCH).
//!
//! So a temporary of another node, of another pid namespace, of an earlier version
//! (`.<name>.tmp-<pid>-<n>`, no host id) or of another program is never removed;
//! when the host id cannot be told (no machine id nor host name, no
//! `/proc/self/ns/pid`), nothing is.

use std::ffi::{OsStr, OsString};
use std::fs::{self, File};
use std::io;
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, OnceLock, PoisonError};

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

/// A new temporary's path for `name` in `dir` (not made yet): the name a commit
/// will create, which the preflight tries first ([`probe`]).
pub(crate) fn new_name(dir: &Path, name: &OsStr) -> PathBuf {
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    let mut s = prefix(name);
    s.push(format!(
        "{}-{}-{n}",
        host_id().unwrap_or("nohost"),
        std::process::id()
    ));
    dir.join(s)
}

/// What every temporary of `name` starts with: `.<name>.tmp-` (raw bytes).
pub(crate) fn prefix(name: &OsStr) -> OsString {
    let mut s = OsString::from(".");
    s.push(name);
    s.push(".tmp-");
    s
}

/// Create the new, empty temporary `path` (from [`new_name`]), registered.
pub(crate) fn create(path: &Path) -> io::Result<File> {
    let mut reg = registry();
    let file = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    reg.temps.push(path.to_path_buf());
    Ok(file)
}

/// The preflight's test that the file system takes the temporary `path` (its name
/// is the longest the run makes beside the output, so a name too long for the file
/// system, a full inode table or an unwritable directory fail here, before the
/// work): create it and remove it again.
pub(crate) fn probe(path: &Path) -> io::Result<()> {
    drop(create(path)?);
    discard(path);
    Ok(())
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
    let path = new_name(dir, name);
    fs::hard_link(target, &path)?;
    reg.temps.push(path.clone());
    Ok(path)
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

/// This host's id as temporaries and lock files carry it: 12 hex digits of a
/// 64-bit FNV-1a hash of the machine id (`/etc/machine-id`), the host name and the
/// pid namespace (device and inode of `/proc/self/ns/pid`), so that two processes
/// with the same id read each other's pids the same way. `None` when it cannot be
/// told (no pid namespace to read, or neither a machine id nor a host name): then
/// nothing is ever judged stale.
pub fn host_id() -> Option<&'static str> {
    static ID: OnceLock<Option<String>> = OnceLock::new();
    ID.get_or_init(|| {
        let machine = ["/etc/machine-id", "/var/lib/dbus/machine-id"]
            .iter()
            .find_map(|p| fs::read_to_string(p).ok())
            .map(|s| s.trim().to_string())
            .unwrap_or_default();
        let ns = {
            use std::os::unix::fs::MetadataExt;
            let m = fs::metadata("/proc/self/ns/pid").ok()?;
            (m.dev(), m.ino())
        };
        host_id_of(&machine, &host_name(), ns)
    })
    .as_deref()
}

/// The host id of a machine id, host name and pid namespace (see [`host_id`]).
pub(crate) fn host_id_of(machine: &str, host: &[u8], pid_ns: (u64, u64)) -> Option<String> {
    if machine.is_empty() && host.is_empty() {
        return None;
    }
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let ns = format!("{}:{}", pid_ns.0, pid_ns.1);
    for part in [machine.as_bytes(), host, ns.as_bytes()] {
        for &b in part.iter().chain(&[0u8]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    Some(format!("{:012x}", h >> 16))
}

fn host_name() -> Vec<u8> {
    let mut buf = [0u8; 256];
    // SAFETY: the buffer is valid for its length; gethostname writes at most that.
    if unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) } != 0 {
        return Vec::new();
    }
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    buf[..end].to_vec()
}

/// The writer's pid of a temporary of ours: `tail` is what follows
/// `.<name>.tmp-` in its file name, and must be `<host>-<pid>-<n>` with `host`
/// exactly this host's id. Anything else (another host, the earlier
/// `.<name>.tmp-<pid>-<n>` without a host id, another program's file) is `None`.
pub(crate) fn our_writer(tail: &[u8], host: &str) -> Option<u32> {
    let rest = tail.strip_prefix(host.as_bytes())?.strip_prefix(b"-")?;
    let dash = rest.iter().position(|&b| b == b'-')?;
    let (pid, n) = (&rest[..dash], &rest[dash + 1..]);
    let digits = |s: &[u8]| !s.is_empty() && s.iter().all(u8::is_ascii_digit);
    if !digits(pid) || !digits(n) {
        return None;
    }
    std::str::from_utf8(pid).ok()?.parse().ok()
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

/// Remove, in `dir`, the stale temporaries of the outputs `names` (see the module
/// docs for the rule: this host's id, a dead writer, a regular file). Errors are
/// ignored: this is housekeeping, not the run's work. Returns what was removed.
pub(crate) fn remove_stale(dir: &Path, names: &[&OsStr]) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    let Some(host) = host_id() else {
        return removed;
    };
    let Ok(entries) = fs::read_dir(dir) else {
        return removed;
    };
    let prefixes: Vec<OsString> = names.iter().map(|n| prefix(n)).collect();
    let me = std::process::id();
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let bytes = file_name.as_bytes();
        let pid = prefixes.iter().find_map(|p| {
            let tail = bytes.strip_prefix(p.as_bytes())?;
            our_writer(tail, host)
        });
        let Some(pid) = pid else { continue };
        let path = entry.path();
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if pid != me && is_dead(pid) && is_file && fs::remove_file(&path).is_ok() {
            removed.push(path);
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_temporaries_named_with_this_host_tell_their_writer() {
        let h = "0123456789ab";
        assert_eq!(our_writer(b"0123456789ab-1234-7", h), Some(1234));
        for not in [
            "1234-7",                // earlier versions: no host id
            "1234",                  // older still
            "ba9876543210-1234-7",   // another host or pid namespace
            "0123456789ab-1234",     // no counter
            "0123456789ab-12a-7",    // not a pid
            "0123456789ab-1234-7-x", // something else
            "0123456789ab-1234-",    // truncated
            "0123456789abc-1234-7",  // a longer id
        ] {
            assert_eq!(our_writer(not.as_bytes(), h), None, "{not}");
        }
        let made = new_name(Path::new("/d"), OsStr::new("x.csv"));
        let tail = made.file_name().unwrap().as_bytes()[b".x.csv.tmp-".len()..].to_vec();
        if let Some(h) = host_id() {
            assert_eq!(our_writer(&tail, h), Some(std::process::id()));
        }
    }

    #[test]
    fn the_host_id_differs_by_machine_name_and_pid_namespace() {
        let ns = (4, 4026531836);
        let a = host_id_of("m1", b"node1", ns).unwrap();
        assert_eq!(a.len(), 12);
        assert_eq!(host_id_of("m1", b"node1", ns).unwrap(), a, "stable");
        assert_ne!(host_id_of("m2", b"node1", ns).unwrap(), a);
        assert_ne!(host_id_of("m1", b"node2", ns).unwrap(), a);
        assert_ne!(host_id_of("m1", b"node1", (4, 4026532000)).unwrap(), a);
        assert_eq!(host_id_of("", b"", ns), None, "unknown: nothing is stale");
        assert!(
            host_id().is_some(),
            "Linux has a host name and /proc/self/ns/pid"
        );
    }

    #[test]
    fn a_non_utf8_name_keeps_its_bytes() {
        let a = new_name(Path::new("d"), OsStr::from_bytes(b"a\xff.csv"));
        let b = new_name(Path::new("d"), OsStr::from_bytes(b"a\xfe.csv"));
        assert!(a
            .file_name()
            .unwrap()
            .as_bytes()
            .starts_with(b".a\xff.csv.tmp-"));
        assert!(b
            .file_name()
            .unwrap()
            .as_bytes()
            .starts_with(b".a\xfe.csv.tmp-"));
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
    fn only_this_runs_stale_temporaries_of_this_host_go() {
        let dir = std::env::temp_dir().join(format!("bd-stale-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let me = std::process::id();
        let host = host_id().unwrap();
        let other = host_id_of("elsewhere", b"node7", (1, 2)).unwrap();
        let names = [
            // Ours and stale: these two go.
            format!(".x.csv.tmp-{host}-{dead}-3"),
            format!(".y.json.tmp-{host}-{dead}-0"),
            // Everything else stays.
            format!(".x.csv.tmp-{host}-{me}-0"),    // alive
            format!(".x.csv.tmp-{other}-{dead}-3"), // another host's pid
            format!(".x.csv.tmp-{dead}-3"),         // an earlier version's: unknown host
            format!(".x.csv.tmp-{dead}"),
            format!(".z.csv.tmp-{host}-{dead}-3"), // not an output of this run
            ".notes.tmp-99999999".to_string(),
            ".draft.tmp-4000000-1".to_string(),
            ".other.lock".to_string(),
            "x.csv".to_string(),
        ];
        for n in &names {
            fs::write(dir.join(n), "x").unwrap();
        }
        let own = [OsStr::new("x.csv"), OsStr::new("y.json")];
        let removed = remove_stale(&dir, &own);
        assert_eq!(removed.len(), 2, "{removed:?}");
        for n in &names[..2] {
            assert!(!dir.join(n).exists(), "{n} kept");
        }
        for n in &names[2..] {
            assert!(dir.join(n).exists(), "{n} removed");
        }
        // A directory or a link with a stale name is not a temporary.
        let link = format!(".x.csv.tmp-{host}-{dead}-9");
        std::os::unix::fs::symlink("x.csv", dir.join(&link)).unwrap();
        let sub = format!(".x.csv.tmp-{host}-{dead}-8");
        fs::create_dir(dir.join(&sub)).unwrap();
        assert!(remove_stale(&dir, &own).is_empty());
        assert!(dir.join(&sub).exists() && fs::symlink_metadata(dir.join(&link)).is_ok());
        fs::remove_dir_all(dir).unwrap();
    }
}
