//! Reading an input file with a stated size cap: every file the program reads
//! (parameter files, part files, `envelope --in`, a claims report, a search's
//! records) goes through [`read_capped`], so no input can make it read until memory
//! runs out.
//!
//! An input must be a regular file or a pipe (a FIFO, a process substitution such as
//! `<(zcat run.csv.gz)`); a device (`/dev/zero`, a terminal), a directory or a
//! socket is refused before it is read. At most `cap` bytes are read
//! (`Read::take(cap + 1)`: one byte more tells a file of exactly `cap` bytes from a
//! longer one), and a regular file longer than the cap is refused from its size,
//! without reading it. A pipe that never ends is read up to the cap, then refused.

use std::io::Read;
use std::path::Path;

/// The cap of a parameter file, a part file and the other small inputs: 64 MiB
/// (a parameter file is a few hundred bytes, a part file of a large map a few MB).
pub const TEXT_CAP_BYTES: u64 = 64 << 20;

/// Why an input was not read; always the input's fault (exit code 2).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{path}: {}", self.reason())]
pub struct ReadError {
    /// The input, as named.
    pub path: String,
    /// What was wrong with it.
    pub why: Why,
}

/// What was wrong with an input ([`ReadError`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Why {
    /// Neither a regular file nor a pipe: what it is instead (`a directory`).
    NotAFile(&'static str),
    /// Larger than the cap.
    TooLarge {
        /// The cap, bytes.
        cap: u64,
    },
    /// Not UTF-8 text.
    NotText {
        /// The byte offset of the first invalid byte.
        offset: usize,
    },
    /// The file system refused.
    Io {
        /// Its message.
        reason: String,
        /// Whether the file does not exist.
        not_found: bool,
    },
}

impl ReadError {
    /// Whether the file does not exist (some readers treat that as empty).
    #[cfg(test)]
    pub(crate) fn is_not_found(&self) -> bool {
        matches!(
            self.why,
            Why::Io {
                not_found: true,
                ..
            }
        )
    }

    /// The message without the path (for messages that name the file already).
    pub fn reason(&self) -> String {
        match &self.why {
            Why::NotAFile(kind) => format!("{kind}, not a regular file or a pipe"),
            Why::TooLarge { cap } => {
                format!("larger than the cap of {} for this input", bytes(*cap))
            }
            Why::NotText { offset } => format!("not UTF-8 text (invalid byte at offset {offset})"),
            Why::Io { reason, .. } => format!("cannot be read: {reason}"),
        }
    }
}

/// `n` bytes for a message: `64 MiB (67108864 bytes)`.
pub fn bytes(n: u64) -> String {
    const MIB: u64 = 1 << 20;
    if n >= MIB && n.is_multiple_of(MIB) {
        format!("{} MiB ({n} bytes)", n / MIB)
    } else {
        format!("{n} bytes")
    }
}

/// What a file that is not regular nor a pipe is, for a message.
fn kind_of(t: std::fs::FileType) -> Option<&'static str> {
    use std::os::unix::fs::FileTypeExt;
    if t.is_file() || t.is_fifo() {
        None
    } else if t.is_dir() {
        Some("a directory")
    } else if t.is_char_device() {
        Some("a character device")
    } else if t.is_block_device() {
        Some("a block device")
    } else if t.is_socket() {
        Some("a socket")
    } else {
        Some("not a file")
    }
}

/// The bytes of `path`, a regular file or a pipe, at most `cap` of them (module
/// docs).
/// # Errors
///
/// A path that is no regular file or pipe, larger than `cap` bytes, or that
/// cannot be read ([`ReadError`]).
///
pub fn read_capped(path: &Path, cap: u64) -> Result<Vec<u8>, ReadError> {
    let fail = |why: Why| ReadError {
        path: path.display().to_string(),
        why,
    };
    let io = |e: std::io::Error| {
        fail(Why::Io {
            reason: e.to_string(),
            not_found: e.kind() == std::io::ErrorKind::NotFound,
        })
    };
    let check = |m: &std::fs::Metadata| -> Result<(), ReadError> {
        if let Some(kind) = kind_of(m.file_type()) {
            return Err(fail(Why::NotAFile(kind)));
        }
        if m.is_file() && m.len() > cap {
            return Err(fail(Why::TooLarge { cap }));
        }
        Ok(())
    };
    // Before opening: a device is not even opened (opening one can block or act).
    check(&std::fs::metadata(path).map_err(io)?)?;
    let file = std::fs::File::open(path).map_err(io)?;
    // And what was opened (the name may have been replaced meanwhile).
    let meta = file.metadata().map_err(io)?;
    check(&meta)?;
    let mut buf = Vec::with_capacity(meta.len().min(cap) as usize + 1);
    file.take(cap + 1).read_to_end(&mut buf).map_err(io)?;
    if buf.len() as u64 > cap {
        return Err(fail(Why::TooLarge { cap }));
    }
    Ok(buf)
}

/// [`read_capped`], as UTF-8 text.
/// # Errors
///
/// As [`read_capped`], and bytes that are not UTF-8 ([`Why::NotText`]).
///
pub fn read_capped_text(path: &Path, cap: u64) -> Result<String, ReadError> {
    String::from_utf8(read_capped(path, cap)?).map_err(|e| ReadError {
        path: path.display().to_string(),
        why: Why::NotText {
            offset: e.utf8_error().valid_up_to(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("bd-read-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_file_is_read_up_to_its_cap_and_refused_beyond() {
        let d = scratch("cap");
        let f = d.join("f");
        std::fs::write(&f, b"0123456789").unwrap();
        assert_eq!(read_capped(&f, 10).unwrap(), b"0123456789");
        let e = read_capped(&f, 9).unwrap_err();
        assert_eq!(e.why, Why::TooLarge { cap: 9 }, "{e}");
        assert!(e.to_string().contains("9 bytes"), "{e}");
        assert!(read_capped(&d.join("none"), 9).unwrap_err().is_not_found());
        let e = read_capped(&d, 9).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        std::fs::write(&f, b"ab\xffc").unwrap();
        let e = read_capped_text(&f, 100).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("{}: not UTF-8 text (invalid byte at offset 2)", f.display())
        );
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn devices_are_refused_and_endless_sources_stop_at_the_cap() {
        let e = read_capped(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert!(e.to_string().contains("a character device"), "{e}");
        // /proc files are regular with a size of 0: read through the cap.
        assert!(read_capped(Path::new("/proc/self/status"), 1 << 20).is_ok());
        // A pipe whose writer never stops: read to the cap, then refused.
        let d = scratch("fifo");
        let fifo = d.join("fifo");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let w = fifo.clone();
        let writer = std::thread::spawn(move || {
            use std::io::Write;
            let mut f = std::fs::OpenOptions::new().write(true).open(w).unwrap();
            while f.write_all(&[0u8; 1 << 16]).is_ok() {}
        });
        let e = read_capped(&fifo, 1 << 20).unwrap_err();
        assert!(matches!(e.why, Why::TooLarge { .. }), "{e}");
        writer.join().unwrap();
        // A pipe that ends is read whole.
        let w = fifo.clone();
        let writer = std::thread::spawn(move || std::fs::write(w, b"x = 1\n").unwrap());
        assert_eq!(read_capped(&fifo, 1 << 20).unwrap(), b"x = 1\n");
        writer.join().unwrap();
        std::fs::remove_dir_all(d).unwrap();
        assert_eq!(bytes(64 << 20), "64 MiB (67108864 bytes)");
        assert_eq!(bytes(1000), "1000 bytes");
    }
}
