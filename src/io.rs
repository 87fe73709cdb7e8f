//! Output files are written whole or not at all: into a temporary file beside the
//! target, then renamed over it, so an interrupted run never leaves a truncated CSV
//! or SVG and an earlier good file stays until the new one is complete.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Write `bytes` to `path` atomically (same-directory temporary file, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_all_atomic(&[(path, bytes)])
}

/// Write several files as one: every temporary file is written first, and only
/// when all are complete are they renamed over their targets, so an error (a full
/// disk, a directory that is a file) leaves none of the new files behind.
pub fn write_all_atomic(files: &[(&Path, &[u8])]) -> std::io::Result<()> {
    let mut temps: Vec<(PathBuf, &Path)> = Vec::with_capacity(files.len());
    let written = (|| {
        for (path, bytes) in files {
            let tmp = temporary_beside(path)?;
            temps.push((tmp.clone(), path));
            let mut f = fs::File::create(&tmp)?;
            f.write_all(bytes)?;
            f.sync_all()?;
        }
        Ok(())
    })();
    let result = written.and_then(|()| {
        for (tmp, path) in &temps {
            fs::rename(tmp, path)?;
        }
        Ok(())
    });
    if result.is_err() {
        for (tmp, _) in &temps {
            let _ = fs::remove_file(tmp);
        }
    }
    result
}

/// Check, before any work, that `path` can be written: its directory exists (or is
/// made) and a file can be created in it.
pub fn check_writable(path: &Path) -> std::io::Result<()> {
    let tmp = temporary_beside(path)?;
    fs::File::create(&tmp)?;
    fs::remove_file(&tmp)
}

/// `.<name>.tmp-<pid>` in the directory of `path` (made if missing).
fn temporary_beside(path: &Path) -> std::io::Result<PathBuf> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&dir)?;
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other(format!("{} has no file name", path.display())))?;
    Ok(dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_whole_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("bd-io-{}", std::process::id()));
        let path = dir.join("out.csv");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        let leftovers: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .filter(|e| e.as_ref().unwrap().file_name() != "out.csv")
            .collect();
        assert!(leftovers.is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failing_file_leaves_none_of_the_set() {
        let dir = std::env::temp_dir().join(format!("bd-io-set-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let blocker = dir.join("afile");
        fs::write(&blocker, "x").unwrap();
        let good = dir.join("good.csv");
        let bad = blocker.join("bad.json"); // a directory that is a file
        assert!(write_all_atomic(&[(&good, b"1"), (&bad, b"2")]).is_err());
        assert!(!good.exists());
        assert!(check_writable(&bad).is_err() && check_writable(&good).is_ok());
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("afile")]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
