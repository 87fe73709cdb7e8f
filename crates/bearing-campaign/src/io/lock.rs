//! Advisory locks on outputs, so that two runs writing the same files take turns
//! and never leave a mixed set (one file from each).
//!
//! Each output `dir/name` has its lock file `dir/.name.lock` (the output itself
//! cannot carry the lock: the commit replaces its inode). The lock is `flock`
//! (`std::fs::File::lock`), which the kernel releases when the process ends, however
//! it ends. The holder writes `bearing pid N writing FILES` into the lock file, so a
//! second run can say whom it waits for.
//!
//! Lock files are removed when released, which is safe with one rule on each side:
//! a lock file is only ever removed by a process that holds its lock, and a process
//! that has just been granted a lock checks that the path still names the file it
//! locked (else the holder removed it meanwhile, and it starts again). Without the
//! check, a waiter granted the lock on a removed file and a newcomer locking the new
//! file at that path would both think they held it.

use super::temp;
use std::fs::{self, File, OpenOptions, TryLockError};
use std::io::{self, Read, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// What a lock file of ours starts with (others' `.lock` files are left alone).
const MARK: &str = "bearing pid ";

/// A held lock; dropping it removes the lock file and releases the lock.
#[derive(Debug)]
pub(crate) struct Lock {
    path: PathBuf,
    _file: File,
}

/// The lock file of output `dir/name`.
pub(crate) fn path_for(dir: &Path, name: &std::ffi::OsStr) -> PathBuf {
    dir.join(format!(".{}.lock", name.to_string_lossy()))
}

/// Take the lock at `path`, saying it is for `writing`. When another process holds
/// it, `busy` is told who ("pid N, which is writing X") and answers whether to wait
/// (`true`) or give up (`Ok(None)`).
pub(crate) fn acquire(
    path: &Path,
    writing: &str,
    busy: &mut dyn FnMut(&str) -> bool,
) -> io::Result<Option<Lock>> {
    loop {
        // Create, try and register under the registry's mutex, so that a signal
        // arriving meanwhile finds the new lock file registered (and removes it) or
        // not yet made; it can never be left behind unregistered.
        let mut reg = temp::registry();
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                // Someone else holds it (so the file is theirs): wait without the
                // mutex, then register under it.
                drop(reg);
                if !busy(&holder(path)) {
                    return Ok(None);
                }
                file.lock()?;
                reg = temp::registry();
            }
            Err(TryLockError::Error(e)) => return Err(e),
        }
        if !names_file(path, &file) {
            continue; // its holder removed it while we waited: lock the new one
        }
        file.set_len(0)?;
        (&file)
            .write_all(format!("{MARK}{} writing {writing}\n", std::process::id()).as_bytes())?;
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

/// Remove a lock file of ours that nobody holds (left by a killed run).
pub(crate) fn remove_if_free(path: &Path) -> bool {
    let Ok(mut file) = OpenOptions::new().read(true).write(true).open(path) else {
        return false;
    };
    // Ours: it starts with the mark, or is empty (made, but killed before the mark
    // was written).
    let mut head = [0u8; MARK.len()];
    let empty = file.metadata().is_ok_and(|m| m.len() == 0);
    if !empty && (file.read_exact(&mut head).is_err() || head != MARK.as_bytes()) {
        return false;
    }
    file.try_lock().is_ok() && names_file(path, &file) && fs::remove_file(path).is_ok()
}

/// Whether `path` still names the open `file`.
fn names_file(path: &Path, file: &File) -> bool {
    match (fs::metadata(path), file.metadata()) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Who holds the lock at `path`, from what the holder wrote into it. The holder
/// writes right after it is granted the lock, so an empty file is read again for a
/// moment before giving up on naming it.
fn holder(path: &Path) -> String {
    for _ in 0..20 {
        let text = fs::read_to_string(path).unwrap_or_default();
        if let Some((pid, what)) = text
            .trim_end()
            .strip_prefix(MARK)
            .and_then(|rest| rest.split_once(" writing "))
        {
            return format!("pid {pid}, which is writing {what}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    format!("another process, which holds {}", path.display())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("bd-lock-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_held_lock_is_refused_with_its_holder_and_removed_when_released() {
        let d = scratch("held");
        let path = d.join(".x.csv.lock");
        let lock = acquire(&path, "x.csv", &mut |_| panic!("free"))
            .unwrap()
            .unwrap();
        let text = fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            format!("bearing pid {} writing x.csv\n", std::process::id())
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
        assert!(!remove_if_free(&path), "a held lock is not stale");
        drop(lock);
        assert!(!path.exists());
        fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn a_waiter_granted_a_removed_lock_file_takes_the_new_one() {
        let d = scratch("wait");
        let path = d.join(".x.csv.lock");
        let first = acquire(&path, "x.csv", &mut |_| panic!("free"))
            .unwrap()
            .unwrap();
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
    fn only_our_free_lock_files_are_stale() {
        let d = scratch("stale");
        let ours = d.join(".x.csv.lock");
        fs::write(&ours, "bearing pid 999999 writing x.csv\n").unwrap();
        let theirs = d.join(".other.lock");
        fs::write(&theirs, "some other tool\n").unwrap();
        assert!(remove_if_free(&ours) && !ours.exists());
        assert!(!remove_if_free(&theirs) && theirs.exists());
        fs::remove_dir_all(d).unwrap();
    }
}
