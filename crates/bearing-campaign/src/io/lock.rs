//! Advisory locks on outputs, so that two runs writing the same files take turns
//! and never leave a mixed set (one file from each).
//!
//! Each output `dir/name` has its lock file `dir/.name.lock` (the name's raw bytes:
//! two names that differ only in bytes that are not UTF-8 have two lock files). The
//! output itself cannot carry the lock: the commit replaces its inode. The lock is
//! `flock` (`std::fs::File::lock`), which the kernel releases when the process ends,
//! however it ends. The holder writes `bearing pid N host H writing FILES` into the
//! lock file (`H` is [`temp::host_id`]), so a second run can say whom it waits for.
//!
//! A lock file is never trusted blindly, since anyone who can write the directory
//! can put something at its name (a `1777` directory, a root run): it is opened
//! without following a symbolic link (`O_NOFOLLOW`) and without blocking, and the run
//! is refused (exit code 2, nothing touched) when what is there is not a regular file
//! with one link, or, once locked, when its content is not ours: empty (made by a run
//! killed before it wrote) or `bearing pid ... host H ...` with `H` this host's id.
//! A lock file written on another host or pid namespace, or by an earlier version
//! (no host id), cannot be judged from here and is left for the user to remove.
//!
//! Lock files are removed when released, which is safe with one rule on each side:
//! a lock file is only ever removed by a process that holds its lock, and a process
//! that has just been granted a lock checks that the path still names the file it
//! locked (else the holder removed it meanwhile, and it starts again). Without the
//! check, a waiter granted the lock on a removed file and a newcomer locking the new
//! file at that path would both think they held it.

use super::temp;
use std::ffi::{OsStr, OsString};
use std::fs::{self, File, OpenOptions, TryLockError};
use std::io::{self, Read, Seek, Write};
use std::os::unix::fs::{MetadataExt, OpenOptionsExt};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// What a lock file of ours starts with.
const MARK: &str = "bearing pid ";

/// Content of a lock file larger than this is not ours (ours is one line).
const MAX_LEN: u64 = 1 << 20;

/// A held lock; dropping it removes the lock file and releases the lock.
#[derive(Debug)]
pub(crate) struct Lock {
    path: PathBuf,
    _file: File,
}

/// Why a lock could not be taken.
#[derive(Debug)]
pub(crate) enum LockError {
    /// Something is at the lock file's name that is not a lock of ours (what, in
    /// words: "is a symbolic link"); it was left as it was.
    NotOurs(String),
    Io(io::Error),
}

impl From<io::Error> for LockError {
    fn from(e: io::Error) -> Self {
        LockError::Io(e)
    }
}

/// The lock file's name of output `name`: `.<name>.lock`, raw bytes.
pub(crate) fn name_for(name: &OsStr) -> OsString {
    let mut s = OsString::from(".");
    s.push(name);
    s.push(".lock");
    s
}

/// The lock file of output `dir/name`.
pub(crate) fn path_for(dir: &Path, name: &OsStr) -> PathBuf {
    dir.join(name_for(name))
}

/// Open (or make) the lock file at `path`, refusing anything but a regular file
/// with one link, and never following a symbolic link.
fn open(path: &Path) -> Result<File, LockError> {
    if let Ok(m) = fs::symlink_metadata(path) {
        not_ours_by_type(&m)?; // never open a FIFO or a device, even briefly
    }
    let file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_NOCTTY)
        .open(path)
        .map_err(|e| match e.raw_os_error() {
            Some(libc::ELOOP) => LockError::NotOurs("is a symbolic link".into()),
            _ => LockError::Io(e),
        })?;
    // Checked again on what was opened: the name may have changed in between.
    not_ours_by_type(&file.metadata()?)?;
    Ok(file)
}

fn not_ours_by_type(m: &fs::Metadata) -> Result<(), LockError> {
    let ft = m.file_type();
    let why = if ft.is_symlink() {
        "is a symbolic link"
    } else if !ft.is_file() {
        "is not a regular file"
    } else if m.nlink() > 1 {
        "has other hard links"
    } else {
        return Ok(());
    };
    Err(LockError::NotOurs(why.into()))
}

/// Whether the content of a lock file we hold is ours to overwrite: empty, or
/// written by a run of this host (see the module docs).
fn check_content(file: &mut File) -> Result<(), LockError> {
    let len = file.metadata()?.len();
    if len == 0 {
        return Ok(());
    }
    if len > MAX_LEN {
        return Err(LockError::NotOurs(
            "holds something else than a lock of bearing".into(),
        ));
    }
    let mut text = Vec::new();
    file.rewind()?;
    file.read_to_end(&mut text)?;
    let text = String::from_utf8_lossy(&text);
    let Some(rest) = text.strip_prefix(MARK) else {
        return Err(LockError::NotOurs(
            "holds something else than a lock of bearing".into(),
        ));
    };
    let (pid, host) = parse(rest);
    match (host, temp::host_id()) {
        (Some(h), Some(me)) if h == me => Ok(()),
        (h, _) => Err(LockError::NotOurs(format!(
            "was left by bearing pid {pid} {}, which cannot be checked from here",
            match h {
                Some(h) => format!("on another host or pid namespace (host id {h})"),
                None => "of an earlier version, or of a host not known".into(),
            }
        ))),
    }
}

/// The pid and host id of a lock file's text after [`MARK`].
fn parse(rest: &str) -> (&str, Option<&str>) {
    let pid = rest.split(' ').next().unwrap_or("");
    let host = rest
        .strip_prefix(pid)
        .and_then(|r| r.strip_prefix(" host "))
        .and_then(|r| r.split(' ').next());
    (pid, host)
}

/// Take the lock at `path`, saying it is for `writing`. When another process holds
/// it, `busy` is told who ("pid N, which is writing X") and answers whether to wait
/// (`true`) or give up (`Ok(None)`).
pub(crate) fn acquire(
    path: &Path,
    writing: &str,
    busy: &mut dyn FnMut(&str) -> bool,
) -> Result<Option<Lock>, LockError> {
    loop {
        // Create, try and register under the registry's mutex, so that a signal
        // arriving meanwhile finds the new lock file registered (and removes it) or
        // not yet made; it can never be left behind unregistered.
        let mut reg = temp::registry();
        let mut file = open(path)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                // Someone else holds it: wait without the mutex, then register
                // under it.
                drop(reg);
                if !busy(&holder(path)) {
                    return Ok(None);
                }
                file.lock()?;
                reg = temp::registry();
            }
            Err(TryLockError::Error(e)) => return Err(e.into()),
        }
        if !names_file(path, &file) {
            continue; // its holder removed it while we waited: lock the new one
        }
        check_content(&mut file)?;
        file.set_len(0)?;
        file.rewind()?;
        file.write_all(
            format!(
                "{MARK}{} host {} writing {writing}\n",
                std::process::id(),
                temp::host_id().unwrap_or("unknown")
            )
            .as_bytes(),
        )?;
        reg.locks.push(path.to_path_buf());
        return Ok(Some(Lock {
            path: path.to_path_buf(),
            _file: file,
        }));
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Removed while held (the file closes after this body), and forgotten under
        // the registry's mutex so the signal path cannot remove it a second time,
        // when the path may already be another process's lock file.
        let mut reg = temp::registry();
        let _ = fs::remove_file(&self.path);
        reg.locks.retain(|p| p != &self.path);
    }
}

/// Whether `path` still names the open `file`.
fn names_file(path: &Path, file: &File) -> bool {
    match (fs::symlink_metadata(path), file.metadata()) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Who holds the lock at `path`, from what the holder wrote into it. The holder
/// writes right after it is granted the lock, so an empty file is read again for a
/// moment before giving up on naming it.
fn holder(path: &Path) -> String {
    for _ in 0..20 {
        let text = read_small(path);
        if let Some((head, what)) = text
            .trim_end()
            .strip_prefix(MARK)
            .and_then(|rest| rest.split_once(" writing "))
        {
            let (pid, host) = parse(head);
            let elsewhere = match (host, temp::host_id()) {
                (Some(h), Some(me)) if h != me => format!(" on host {h}"),
                _ => String::new(),
            };
            return format!("pid {pid}{elsewhere}, which is writing {what}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    format!("another process, which holds {}", path.display())
}

/// A lock file's text, read without following a link or blocking, at most
/// [`MAX_LEN`] bytes.
fn read_small(path: &Path) -> String {
    let Ok(f) = OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK)
        .open(path)
    else {
        return String::new();
    };
    let mut v = Vec::new();
    let _ = f.take(MAX_LEN).read_to_end(&mut v);
    String::from_utf8_lossy(&v).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::ffi::OsStrExt;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("bd-lock-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn take(path: &Path) -> Result<Option<Lock>, LockError> {
        acquire(path, "x.csv", &mut |h| panic!("free, yet held by {h}"))
    }

    #[test]
    fn a_held_lock_is_refused_with_its_holder_and_removed_when_released() {
        let d = scratch("held");
        let path = d.join(".x.csv.lock");
        let lock = take(&path).unwrap().unwrap();
        let text = fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            format!(
                "bearing pid {} host {} writing x.csv\n",
                std::process::id(),
                temp::host_id().unwrap()
            )
        );
        // flock is per open file: a second open in this process conflicts like
        // another process would.
        let mut told = String::new();
        let second = acquire(&path, "x.csv", &mut |h| {
            told = h.to_string();
            false
        })
        .unwrap();
        assert!(second.is_none());
        assert_eq!(
            told,
            format!("pid {}, which is writing x.csv", std::process::id())
        );
        drop(lock);
        assert!(!path.exists());
        fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn a_waiter_granted_a_removed_lock_file_takes_the_new_one() {
        let d = scratch("wait");
        let path = d.join(".x.csv.lock");
        let first = take(&path).unwrap().unwrap();
        let p2 = path.clone();
        let waiter = std::thread::spawn(move || {
            let mut waited = false;
            let lock = acquire(&p2, "x.csv (second)", &mut |_| {
                waited = true;
                true
            })
            .unwrap()
            .unwrap();
            (waited, fs::read_to_string(&p2).unwrap(), lock)
        });
        std::thread::sleep(Duration::from_millis(100));
        drop(first); // removes the file the waiter has open, then releases
        let (waited, text, lock) = waiter.join().unwrap();
        assert!(waited);
        assert!(text.ends_with("writing x.csv (second)\n"), "{text}");
        assert!(
            names_file(&path, &lock._file),
            "the waiter holds the file at the path"
        );
        drop(lock);
        fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn a_stale_lock_of_this_host_is_taken_over_and_removed() {
        let d = scratch("stale");
        let path = d.join(".x.csv.lock");
        let host = temp::host_id().unwrap();
        for left in [
            String::new(), // killed before it wrote
            format!("bearing pid 999999 host {host} writing x.csv\n"),
        ] {
            fs::write(&path, &left).unwrap();
            drop(take(&path).unwrap().unwrap());
            assert!(!path.exists(), "{left:?}");
        }
        fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn what_is_not_our_lock_file_is_refused_and_left_as_it_was() {
        let d = scratch("foreign");
        let victim = d.join("victim");
        fs::write(&victim, "precious").unwrap();
        let path = d.join(".x.csv.lock");
        let not_ours = |why: &str| {
            let r = take(&path);
            match r {
                Err(LockError::NotOurs(w)) => assert!(w.contains(why), "{w}"),
                other => panic!("{why}: {other:?}"),
            }
        };
        // A symbolic link, to a file or dangling.
        std::os::unix::fs::symlink(&victim, &path).unwrap();
        not_ours("symbolic link");
        fs::remove_file(&path).unwrap();
        std::os::unix::fs::symlink(d.join("none"), &path).unwrap();
        not_ours("symbolic link");
        assert!(!d.join("none").exists(), "a dangling link made its target");
        fs::remove_file(&path).unwrap();
        // A hard link to someone's file.
        fs::hard_link(&victim, &path).unwrap();
        not_ours("hard links");
        fs::remove_file(&path).unwrap();
        // A FIFO (opening it must not block) and a directory.
        let c = std::ffi::CString::new(path.as_os_str().as_bytes()).unwrap();
        // SAFETY: a valid path string; mkfifo only creates a file.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        not_ours("not a regular file");
        fs::remove_file(&path).unwrap();
        fs::create_dir(&path).unwrap();
        not_ours("not a regular file");
        fs::remove_dir(&path).unwrap();
        // A user's file of that name, and locks this host cannot judge.
        for (text, why) in [
            ("my notes\n", "something else"),
            ("bearing pid 12 writing x.csv\n", "earlier version"),
            (
                "bearing pid 12 host 000000000000 writing x.csv\n",
                "another host",
            ),
        ] {
            fs::write(&path, text).unwrap();
            not_ours(why);
            assert_eq!(fs::read_to_string(&path).unwrap(), text, "touched");
        }
        assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
        fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn lock_names_keep_the_bytes_of_a_name_that_is_not_utf8() {
        let a = name_for(OsStr::from_bytes(b"a\xff.csv"));
        let b = name_for(OsStr::from_bytes(b"a\xfe.csv"));
        assert_eq!(a.as_bytes(), b".a\xff.csv.lock");
        assert_ne!(a, b);
    }
}
