//! What a path given for an output really is: a regular file (existing or not) that
//! is replaced by a rename, or an existing device, FIFO or descriptor that is written
//! into; and its identity, to tell when two spellings name one file.
//!
//! Symlinks are followed by hand, one link at a time, so that the rename lands on
//! the link's target (the link stays a link) and a dangling link names the file it
//! would create. Identity is (device, inode) for an existing file, which also catches
//! hard links, and the canonical directory plus the name for one not yet made.

use std::ffi::OsString;
use std::fs::{self, Metadata};
use std::io;
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Path, PathBuf};

/// Links followed before giving up (Linux's own limit, `MAXSYMLINKS`).
const MAX_LINKS: usize = 40;

/// Which file a path names, as far as "the same file" goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Identity {
    /// An existing file: (device, inode).
    Inode(u64, u64),
    /// A file not made yet: canonical directory joined with the name.
    Path(PathBuf),
}

/// How an output is written.
#[derive(Debug)]
pub(crate) enum Kind {
    /// A regular file (or none yet) in `dir`, replaced by renaming a temporary
    /// written beside it; `existing` is the file it replaces.
    Replace {
        dir: PathBuf,
        name: OsString,
        existing: Option<Metadata>,
    },
    /// A device, a FIFO or a descriptor alias (`/dev/stdout`, `/proc/self/fd/N`):
    /// opened and written into, never replaced. Descriptor aliases are opened for
    /// appending so that `--out /dev/stdout >> log` adds to the log instead of
    /// overwriting it from the start.
    Through {
        path: PathBuf,
        append: bool,
        char_device: bool,
    },
}

#[derive(Debug)]
pub(crate) struct Resolved {
    pub kind: Kind,
    pub identity: Identity,
}

impl Resolved {
    /// Where the bytes end up (the renamed-over path or the written-into one).
    pub fn target(&self) -> PathBuf {
        match &self.kind {
            Kind::Replace { dir, name, .. } => dir.join(name),
            Kind::Through { path, .. } => path.clone(),
        }
    }
}

/// Why a path cannot be an output (the caller adds which output it is).
#[derive(Debug)]
pub(crate) enum Problem {
    NoFileName,
    MissingDirectory(PathBuf),
    NotADirectory(PathBuf),
    IsDirectory,
    Socket,
    TooManyLinks,
    Io(io::Error),
}

impl From<io::Error> for Problem {
    fn from(e: io::Error) -> Self {
        Problem::Io(e)
    }
}

/// Resolve an output path (see the module docs).
pub(crate) fn output(given: &Path) -> Result<Resolved, Problem> {
    let mut p = given.to_path_buf();
    for _ in 0..MAX_LINKS {
        let name = p.file_name().ok_or(Problem::NoFileName)?.to_os_string();
        let parent = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let dir = match fs::canonicalize(&parent) {
            Ok(d) => d,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                return Err(Problem::MissingDirectory(parent))
            }
            Err(e) if e.kind() == io::ErrorKind::NotADirectory => {
                return Err(Problem::NotADirectory(parent))
            }
            Err(e) => return Err(Problem::Io(e)),
        };
        if !dir.is_dir() {
            return Err(Problem::NotADirectory(parent));
        }
        let full = dir.join(&name);
        if is_kernel_dir(&dir) {
            // /proc/self/fd/1 and the like: "links" that name open descriptors, and
            // kernel files that cannot be renamed over. Write into what they open.
            let meta = fs::metadata(&full)?;
            return Ok(Resolved {
                identity: Identity::Inode(meta.dev(), meta.ino()),
                kind: Kind::Through {
                    path: full,
                    append: true,
                    char_device: meta.file_type().is_char_device(),
                },
            });
        }
        let meta = match fs::symlink_metadata(&full) {
            Ok(m) => m,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                return Ok(Resolved {
                    identity: Identity::Path(full),
                    kind: Kind::Replace {
                        dir,
                        name,
                        existing: None,
                    },
                })
            }
            Err(e) => return Err(Problem::Io(e)),
        };
        let ft = meta.file_type();
        if ft.is_symlink() {
            // A relative link is relative to the link's own directory.
            p = dir.join(fs::read_link(&full)?);
            continue;
        }
        let identity = Identity::Inode(meta.dev(), meta.ino());
        let kind = if ft.is_file() {
            Kind::Replace {
                dir,
                name,
                existing: Some(meta),
            }
        } else if ft.is_dir() {
            return Err(Problem::IsDirectory);
        } else if ft.is_socket() {
            return Err(Problem::Socket);
        } else {
            Kind::Through {
                path: full,
                append: false,
                char_device: ft.is_char_device(),
            }
        };
        return Ok(Resolved { kind, identity });
    }
    Err(Problem::TooManyLinks)
}

/// The identity of an input file, when it exists (one that does not cannot be
/// overwritten, and its loader reports it).
pub(crate) fn input(path: &Path) -> Option<Identity> {
    fs::metadata(path)
        .ok()
        .map(|m| Identity::Inode(m.dev(), m.ino()))
}

/// Directories of kernel files: nothing there is a file to replace.
fn is_kernel_dir(dir: &Path) -> bool {
    dir.starts_with("/proc") || dir.starts_with("/sys")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::symlink;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("bd-resolve-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn replace_target(r: &Resolved) -> PathBuf {
        match &r.kind {
            Kind::Replace { .. } => r.target(),
            k => panic!("expected a regular file, got {k:?}"),
        }
    }

    #[test]
    fn spellings_of_one_file_have_one_identity() {
        let d = scratch("spell");
        let f = d.join("p.toml");
        fs::write(&f, "x").unwrap();
        fs::create_dir(d.join("sub")).unwrap();
        symlink(&f, d.join("link.toml")).unwrap();
        fs::hard_link(&f, d.join("hard.toml")).unwrap();
        let want = output(&f).unwrap().identity;
        for other in ["./p.toml", "sub/../p.toml", "link.toml", "hard.toml"] {
            let spelled = d.join(other);
            assert_eq!(output(&spelled).unwrap().identity, want, "{other}");
            assert_eq!(input(&spelled), Some(want.clone()), "{other}");
        }
        // Not yet existing: the canonical directory decides.
        let a = output(&d.join("new.csv")).unwrap().identity;
        let b = output(&d.join("sub/../new.csv")).unwrap().identity;
        assert_eq!(a, b);
        assert_ne!(a, output(&d.join("other.csv")).unwrap().identity);
        fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn a_symlink_is_followed_to_where_the_rename_must_land() {
        let d = scratch("link");
        fs::create_dir(d.join("real")).unwrap();
        fs::write(d.join("real/t.csv"), "old").unwrap();
        symlink("real/t.csv", d.join("rel")).unwrap();
        symlink(d.join("rel"), d.join("chain")).unwrap();
        symlink("real/none.csv", d.join("dangling")).unwrap();
        let real = fs::canonicalize(d.join("real")).unwrap();
        assert_eq!(
            replace_target(&output(&d.join("chain")).unwrap()),
            real.join("t.csv")
        );
        let dangling = output(&d.join("dangling")).unwrap();
        assert_eq!(replace_target(&dangling), real.join("none.csv"));
        assert_eq!(dangling.identity, Identity::Path(real.join("none.csv")));
        symlink("loop2", d.join("loop1")).unwrap();
        symlink("loop1", d.join("loop2")).unwrap();
        assert!(matches!(
            output(&d.join("loop1")),
            Err(Problem::TooManyLinks)
        ));
        fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn special_files_are_written_through_and_bad_places_refused() {
        let null = output(Path::new("/dev/null")).unwrap();
        assert!(matches!(
            null.kind,
            Kind::Through {
                char_device: true,
                append: false,
                ..
            }
        ));
        // /dev/stdout -> /proc/self/fd/1: a descriptor, appended to.
        let stdout = output(Path::new("/dev/stdout")).unwrap();
        assert!(matches!(stdout.kind, Kind::Through { append: true, .. }));
        let d = scratch("bad");
        fs::write(d.join("afile"), "x").unwrap();
        assert!(matches!(output(&d), Err(Problem::IsDirectory)));
        assert!(matches!(
            output(&d.join("missing/x.csv")),
            Err(Problem::MissingDirectory(m)) if m == d.join("missing")
        ));
        assert!(matches!(
            output(&d.join("afile/x.csv")),
            Err(Problem::NotADirectory(_))
        ));
        assert!(matches!(output(&d.join("..")), Err(Problem::NoFileName)));
        fs::remove_dir_all(d).unwrap();
    }
}
