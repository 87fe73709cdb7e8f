//! Writing outputs so that no run ever loses a user's file or leaves a half-written
//! one. Every writer of the program (simulate, sweep, figures, the dashboard's save
//! and export) goes through one type, the output set:
//!
//! 1. **Declare** ([`OutputPlan`]): the files a run will write, with the flag that
//!    named each (`--out`), and the files it reads (`--params`).
//! 2. **Preflight** ([`OutputPlan::prepare`], before any work): each output is
//!    resolved (symlinks followed to the file they name) and refused, with exit code
//!    2 at the command line ([`PreflightError`]), when its directory is missing or
//!    not a directory (a file's directory is never made; only output directories
//!    proper are, [`create_output_dir`]), when it is a directory itself, when it is
//!    the same file as an input or as another output (by device and inode, which
//!    also catches hard links, or by canonical directory and name for a file not
//!    made yet), when it is named as another output's lock file or temporary
//!    (`--summary .x.csv.lock` beside `--out x.csv`), when it exists and is
//!    read-only for the user, or when its directory does not take the run's
//!    temporary: the temporary's actual name (the longest the run makes beside the
//!    output) is created and removed, so a name too long for the file system
//!    ([`PreflightError::NameTooLong`]) or an unwritable directory is found before
//!    the work, not at the commit.
//!
//!    **Read-only outputs.** An existing regular output is refused
//!    ([`PreflightError::ReadOnly`]) when its mode bits give the user no write
//!    permission (the owner's, group's or others' bit, whichever applies; for root,
//!    when no write bit is set at all, as for mode 0444): the user marked it so, and
//!    `cp` and a shell's `>` would refuse it too, though a rename could replace it.
//!    To replace it, remove it or change its mode.
//!
//!    Stale temporaries of killed runs are removed, under a strict rule (see
//!    `temp`): only the temporaries of this run's own output names, only those
//!    named with this host's id ([`host_id`]: machine id, host name and pid
//!    namespace), and only when their writer's pid is dead. Files of other names,
//!    of other hosts or pid namespaces (a cluster's shared file system, containers),
//!    of earlier versions (no host id) and of other programs are never touched.
//!
//!    Each regular output gets an advisory lock (a `.<name>.lock` file beside it),
//!    taken in one global order so two runs cannot deadlock, and held until the set
//!    is written or dropped: a second run writing the same file waits for the whole
//!    first run, saying for whom, and its files land after the first's, never mixed
//!    with them. The lock file is never followed as a symbolic link; a link, a hard
//!    link, a FIFO, a directory or a file of someone else's content at its name is
//!    refused ([`PreflightError::LockNotOurs`]) and left as it is, and so is a lock
//!    file written by a run on another host or by an earlier version, which cannot
//!    be judged from here (see `lock`). Lock and temporary names are built from the
//!    output name's raw bytes, so names that are not UTF-8 are names like others.
//! 3. **Write** ([`OutputSet::commit`]): every regular file goes into a temporary
//!    of its own beside it (`.<name>.tmp-<host>-<pid>-<n>`, synced to disk); then devices,
//!    FIFOs and descriptors (`/dev/null`, `/dev/stdout`) are written into, as a
//!    shell's `>` would (`>>` for a descriptor); they cannot be replaced, and must
//!    not be: renaming a file over `/dev/null` breaks the machine, and no file is
//!    derived from their names ([`written_through`]: a command's files named after
//!    `--out /dev/null` must be named instead). Only when all of
//!    that succeeded are the temporaries renamed over their targets. A replaced file
//!    keeps its permissions (and, when run as root, its owner).
//! 4. **Clean up**: on any error, and when an [`OutputSet`] is dropped uncommitted,
//!    every temporary is removed and no file of the set changes; a rename that fails
//!    halfway puts back the files already renamed (from hard-link backups). Once
//!    [`crate::interrupt::install`] has run (the binary and the dashboard call it),
//!    SIGINT, SIGTERM, SIGHUP and SIGQUIT remove the temporaries and held lock files
//!    through the process-wide registry ([`end_of_process`]) before the exit.
//!
//! What this cannot promise: a set written into several devices or FIFOs is not
//! atomic (a stream cannot be taken back); after a SIGKILL during the renames the set
//! may be mixed (the renames of one set take microseconds); replacing a file by
//! rename gives it a new inode, so other hard links to it keep the old content; the
//! temporaries and lock files a SIGKILL leaves on another host, in another pid
//! namespace or from an earlier version stay until the user removes them (a lock
//! file of those is refused, saying so); and `flock` is only as good as the file
//! system's (a shared file system that keeps locks per node lets two nodes write
//! the same output).

mod lock;
mod resolve;
mod temp;

pub use temp::{end_of_process, host_id};

use resolve::{Identity, Kind, Problem, Resolved};
use std::ffi::OsStr;
use std::fmt;
use std::fs::{self, File};
use std::io::{self, Write};
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};

/// Which declared output a piece of content is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputId(usize);

/// What to do when another process holds the lock on an output.
#[derive(Clone, Copy, Debug)]
pub enum Contention {
    /// Wait for it, telling the function once ("waiting for pid N, which is
    /// writing X").
    Wait(fn(&str)),
    /// Give up at once with [`PreflightError::Busy`] (the dashboard, which must not
    /// freeze).
    Refuse,
}

/// Tell the user on stderr (the command line's [`Contention::Wait`]).
pub fn tell_on_stderr(message: &str) {
    eprintln!("{message}");
}

/// A path and the flag that named it, as the user wrote both.
#[derive(Clone, Debug)]
struct Named {
    label: String,
    path: PathBuf,
}

impl fmt::Display for Named {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.label.is_empty() {
            write!(f, "{}", self.path.display())
        } else {
            write!(f, "{} {}", self.label, self.path.display())
        }
    }
}

/// The files one run reads and writes, declared before it starts.
#[derive(Debug, Default)]
pub struct OutputPlan {
    inputs: Vec<Named>,
    outputs: Vec<Named>,
}

impl OutputPlan {
    /// A plan with no inputs and no outputs yet.
    pub fn new() -> OutputPlan {
        OutputPlan::default()
    }

    /// A file the run reads, which no output may overwrite; `label` is the flag that
    /// named it (`--params`), or "".
    pub fn input(&mut self, label: &str, path: &Path) -> &mut Self {
        self.inputs.push(Named {
            label: label.into(),
            path: path.into(),
        });
        self
    }

    /// A file the run writes.
    pub fn output(&mut self, label: &str, path: &Path) -> OutputId {
        self.outputs.push(Named {
            label: label.into(),
            path: path.into(),
        });
        OutputId(self.outputs.len() - 1)
    }

    /// Preflight (see the module docs): check and lock every output.
    ///
    /// # Errors
    ///
    /// An output that cannot be written, is an input or another output, or whose
    /// lock another run holds (when `contention` does not wait) ([`PreflightError`]).
    pub fn prepare(self, contention: Contention) -> Result<OutputSet, PreflightError> {
        let mut sets = prepare_all(vec![self], contention)?;
        Ok(sets.pop().expect("one plan, one set"))
    }
}

/// Why a run's outputs were refused before it started (bad input: exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum PreflightError {
    /// The output's directory does not exist.
    #[error("cannot write {output}: directory {} does not exist (outputs are not put in new directories: make it first)", dir.display())]
    MissingDirectory {
        /// The output, as declared (its label, then its path).
        output: String,
        /// The directory the output would be written in.
        dir: PathBuf,
    },
    /// What should be the output's directory is something else.
    #[error("cannot write {output}: {} is not a directory", dir.display())]
    NotADirectory {
        /// The output, as declared.
        output: String,
        /// The path that is no directory.
        dir: PathBuf,
    },
    /// The output is a directory.
    #[error("cannot write {output}: it is a directory")]
    IsDirectory {
        /// The output, as declared.
        output: String,
    },
    /// The output is a socket.
    #[error("cannot write {output}: it is a socket")]
    Socket {
        /// The output, as declared.
        output: String,
    },
    /// The output's path ends in no file name (`..`, `/`).
    #[error("cannot write {output}: it names no file")]
    NoFileName {
        /// The output, as declared.
        output: String,
    },
    /// Resolving the output's symbolic links did not end.
    #[error("cannot write {output}: too many levels of symbolic links")]
    TooManyLinks {
        /// The output, as declared.
        output: String,
    },
    /// The output's directory does not take the run's temporary.
    #[error("cannot write {output}: cannot create files in {}: {error}", dir.display())]
    NotWritable {
        /// The output, as declared.
        output: String,
        /// The output's directory.
        dir: PathBuf,
        /// Why creating the temporary there failed.
        error: io::Error,
    },
    /// Another failure of the file system while checking the output.
    #[error("cannot write {output}: {error}")]
    Io {
        /// The output, as declared.
        output: String,
        /// The failure.
        error: io::Error,
    },
    /// The output is the same file as one of the run's inputs.
    #[error("{output} is the same file as {input}: refusing to overwrite an input")]
    SameAsInput {
        /// The output, as declared.
        output: String,
        /// The input it would overwrite, as declared.
        input: String,
    },
    /// Two outputs of the run are the same file.
    #[error("{first} and {second} are the same file: one run cannot write it twice")]
    SameOutput {
        /// The output declared first.
        first: String,
        /// The output declared later, naming the same file.
        second: String,
    },
    /// Another process holds the output's lock, and [`Contention::Refuse`] was asked.
    #[error("cannot write {output} now: {holder}")]
    Busy {
        /// The output, as declared.
        output: String,
        /// Who holds the lock ("pid N is writing X").
        holder: String,
    },
    /// An output directory could not be made ([`create_output_dir`]).
    #[error("cannot make the output directory {}: {error}", dir.display())]
    OutputDirectory {
        /// The directory.
        dir: PathBuf,
        /// Why making it failed.
        error: io::Error,
    },
    /// What is at the output's lock-file name is no lock file of this program's
    /// runs on this host (see the module docs); it is left alone.
    #[error("cannot write {output}: {} {why}; bearing leaves it alone: remove or rename it if it is not needed", lock.display())]
    LockNotOurs {
        /// The output, as declared.
        output: String,
        /// The lock file's path.
        lock: PathBuf,
        /// What it is instead ("is a symbolic link", ...).
        why: String,
    },
    /// The output is named as another output's lock file or temporary.
    #[error("cannot write {output}: that name is the {what} of {other}")]
    Reserved {
        /// The output, as declared.
        output: String,
        /// The other output, as declared.
        other: String,
        /// Which of its files the name is ("lock file", "temporary").
        what: &'static str,
    },
    /// The temporary written beside the output would have a name longer than its
    /// file system takes.
    #[error("cannot write {output}: its name is too long for the file system (the temporary written beside it, {} bytes, is longer than the {max} bytes a name may have there): shorten it by {} bytes", temp_len, temp_len - max)]
    NameTooLong {
        /// The output, as declared.
        output: String,
        /// The length of the temporary's name, in bytes.
        temp_len: usize,
        /// The longest name the output's directory takes, in bytes.
        max: usize,
    },
    /// The output exists and its mode bits give the user no write permission.
    #[error("cannot write {output}: it is read-only (mode {mode:04o}{for_whom}); remove it or change its mode")]
    ReadOnly {
        /// The output, as declared.
        output: String,
        /// Its permission bits.
        mode: u32,
        /// Whose write bit is missing, as words added to the message: "" when no
        /// write bit is set, else ", owner uid N, not writable by uid M".
        for_whom: String,
    },
}

/// A write that failed after the preflight (a full disk, a device that refuses):
/// nothing of the set was changed, except devices and FIFOs already written into.
#[derive(Debug, thiserror::Error)]
#[error("writing {}: {error}", path.display())]
pub struct WriteError {
    /// The file being written.
    pub path: PathBuf,
    /// The failure.
    pub error: io::Error,
}

/// Either failure of a one-call write ([`write_atomic`]).
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The output was refused before anything was written.
    #[error(transparent)]
    Preflight(#[from] PreflightError),
    /// Writing it failed.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Make an output directory (and its parents) if missing: for outputs that are
/// directories by nature (`figures --out DIR`), unlike a file's directory.
///
/// # Errors
///
/// The directory or a parent cannot be made ([`PreflightError::OutputDirectory`]).
pub fn create_output_dir(dir: &Path) -> Result<(), PreflightError> {
    fs::create_dir_all(dir).map_err(|error| PreflightError::OutputDirectory {
        dir: dir.to_path_buf(),
        error,
    })
}

/// One output, checked.
#[derive(Debug)]
struct Prepared {
    named: Named,
    resolved: Resolved,
    /// The temporary a regular output is written into (its name was tried by the
    /// preflight; the file is made by the commit).
    temp: Option<PathBuf>,
}

/// A run's outputs after the preflight: checked, locked, not yet written. Dropping
/// it uncommitted removes whatever it made and releases the locks.
#[derive(Debug)]
pub struct OutputSet {
    outputs: Vec<Prepared>,
    /// Temporaries made and not yet renamed (removed on drop).
    temps: Vec<PathBuf>,
    _locks: Vec<lock::Lock>,
}

/// Preflight several plans at once (the figures: one set per figure), so that no
/// two of them write the same file and their locks are taken in one order.
///
/// # Errors
///
/// As [`OutputPlan::prepare`], over the outputs of all the plans together (two
/// plans writing the same file: [`PreflightError::SameOutput`]).
pub fn prepare_all(
    plans: Vec<OutputPlan>,
    contention: Contention,
) -> Result<Vec<OutputSet>, PreflightError> {
    let mut resolved: Vec<Vec<Prepared>> = Vec::with_capacity(plans.len());
    for plan in &plans {
        resolved.push(check_plan(plan)?);
    }
    check_distinct(resolved.iter().flatten())?;
    check_reserved(resolved.iter().flatten())?;
    let mut by_dir: Vec<(&Path, &OsStr)> = resolved
        .iter()
        .flatten()
        .filter_map(|p| match &p.resolved.kind {
            Kind::Replace { dir, name, .. } => Some((dir.as_path(), name.as_os_str())),
            Kind::Through { .. } => None,
        })
        .collect();
    by_dir.sort();
    for group in by_dir.chunk_by(|a, b| a.0 == b.0) {
        let names: Vec<&OsStr> = group.iter().map(|(_, n)| *n).collect();
        temp::remove_stale(group[0].0, &names);
    }
    for p in resolved.iter_mut().flatten() {
        p.temp = probe(p)?;
    }
    let mut locks = take_locks(&resolved, contention)?;
    Ok(resolved
        .into_iter()
        .zip(locks.iter_mut())
        .map(|(outputs, l)| OutputSet {
            outputs,
            temps: Vec::new(),
            _locks: std::mem::take(l),
        })
        .collect())
}

/// Resolve one plan's outputs and refuse any that is an input or cannot be written.
fn check_plan(plan: &OutputPlan) -> Result<Vec<Prepared>, PreflightError> {
    let inputs: Vec<(&Named, Identity)> = plan
        .inputs
        .iter()
        .filter_map(|n| Some((n, resolve::input(&n.path)?)))
        .collect();
    let mut out = Vec::with_capacity(plan.outputs.len());
    for named in &plan.outputs {
        let output = named.to_string();
        let resolved = resolve::output(&named.path).map_err(|p| refused(&output, p))?;
        if let Some((input, _)) = inputs.iter().find(|(_, id)| *id == resolved.identity) {
            return Err(PreflightError::SameAsInput {
                output,
                input: input.to_string(),
            });
        }
        match &resolved.kind {
            Kind::Through { path, .. } => {
                writable(path).map_err(|error| PreflightError::Io { output, error })?;
            }
            Kind::Replace {
                existing: Some(m), ..
            } => read_only(&output, m)?,
            Kind::Replace { .. } => {}
        }
        out.push(Prepared {
            named: named.clone(),
            resolved,
            temp: None,
        });
    }
    Ok(out)
}

fn refused(output: &str, problem: Problem) -> PreflightError {
    let output = output.to_string();
    match problem {
        Problem::NoFileName => PreflightError::NoFileName { output },
        Problem::MissingDirectory(dir) => PreflightError::MissingDirectory { output, dir },
        Problem::NotADirectory(dir) => PreflightError::NotADirectory { output, dir },
        Problem::IsDirectory => PreflightError::IsDirectory { output },
        Problem::Socket => PreflightError::Socket { output },
        Problem::TooManyLinks => PreflightError::TooManyLinks { output },
        Problem::Io(error) => PreflightError::Io { output, error },
    }
}

/// An existing regular output the user may not write is refused, as `cp` and a
/// shell's `>` would refuse it (though a rename could replace it): judged by its
/// mode bits, not `access(2)`, so that root too is refused a file nobody may write
/// (mode 0444), while it may write one that anybody may.
fn read_only(output: &str, m: &fs::Metadata) -> Result<(), PreflightError> {
    let mode = m.mode() & 0o7777;
    // SAFETY: geteuid and getegid cannot fail.
    let (uid, gid) = unsafe { (libc::geteuid(), libc::getegid()) };
    let bit = if uid == 0 {
        0o222
    } else if m.uid() == uid {
        0o200
    } else if m.gid() == gid || in_groups(m.gid()) {
        0o020
    } else {
        0o002
    };
    if mode & bit != 0 {
        return Ok(());
    }
    let for_whom = if mode & 0o222 == 0 {
        String::new()
    } else {
        format!(", owner uid {}, not writable by uid {uid}", m.uid())
    };
    Err(PreflightError::ReadOnly {
        output: output.to_string(),
        mode,
        for_whom,
    })
}

/// Whether `gid` is one of this process's supplementary groups.
fn in_groups(gid: libc::gid_t) -> bool {
    // SAFETY: a size of 0 only asks for the count.
    let n = unsafe { libc::getgroups(0, std::ptr::null_mut()) };
    if n <= 0 {
        return false;
    }
    let mut groups = vec![0 as libc::gid_t; n as usize];
    // SAFETY: the buffer holds `n` entries.
    let n = unsafe { libc::getgroups(n, groups.as_mut_ptr()) };
    n > 0 && groups[..n as usize].contains(&gid)
}

/// Try the name of the temporary of a regular output (see [`temp::probe`]).
fn probe(p: &Prepared) -> Result<Option<PathBuf>, PreflightError> {
    let Kind::Replace { dir, name, .. } = &p.resolved.kind else {
        return Ok(None);
    };
    let path = temp::new_name(dir, name);
    match temp::probe(&path) {
        Ok(()) => Ok(Some(path)),
        Err(error)
            if error.raw_os_error() == Some(libc::ENAMETOOLONG)
                && name_max(dir).is_some_and(|max| temp_len(&path) > max) =>
        {
            Err(PreflightError::NameTooLong {
                output: p.named.to_string(),
                temp_len: temp_len(&path),
                max: name_max(dir).unwrap_or(0),
            })
        }
        Err(error) => Err(PreflightError::NotWritable {
            output: p.named.to_string(),
            dir: dir.clone(),
            error,
        }),
    }
}

fn temp_len(path: &Path) -> usize {
    path.file_name().map_or(0, std::ffi::OsStr::len)
}

/// The longest file name the file system of `dir` takes (`pathconf(_PC_NAME_MAX)`).
fn name_max(dir: &Path) -> Option<usize> {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
    // SAFETY: `c` is a valid NUL-terminated string for the duration of the call.
    let n = unsafe { libc::pathconf(c.as_ptr(), libc::_PC_NAME_MAX) };
    usize::try_from(n).ok().filter(|&n| n > 0)
}

/// Whether `path` is an existing device, FIFO or descriptor (`/dev/null`,
/// `/dev/stdout`), which an output set writes into instead of replacing: nothing
/// may be put beside it (no file is derived from its name).
pub fn written_through(path: &Path) -> bool {
    matches!(
        resolve::output(path),
        Ok(Resolved {
            kind: Kind::Through { .. },
            ..
        })
    )
}

/// `access(W_OK)` for a device or FIFO (opening a FIFO to test it would block).
fn writable(path: &Path) -> io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(path.as_os_str().as_bytes()).map_err(io::Error::other)?;
    // SAFETY: `c` is a valid NUL-terminated string for the duration of the call.
    if unsafe { libc::access(c.as_ptr(), libc::W_OK) } == 0 {
        Ok(())
    } else {
        Err(io::Error::last_os_error())
    }
}

/// No two outputs may be one file. Character devices are the exception: writing
/// `--out /dev/null --summary /dev/null` loses nothing.
fn check_distinct<'a>(all: impl Iterator<Item = &'a Prepared>) -> Result<(), PreflightError> {
    let all: Vec<&Prepared> = all.collect();
    for (i, a) in all.iter().enumerate() {
        for b in &all[..i] {
            let devices = [a, b].iter().all(|p| {
                matches!(
                    p.resolved.kind,
                    Kind::Through {
                        char_device: true,
                        ..
                    }
                )
            });
            if a.resolved.identity == b.resolved.identity && !devices {
                return Err(PreflightError::SameOutput {
                    first: b.named.to_string(),
                    second: a.named.to_string(),
                });
            }
        }
    }
    Ok(())
}

/// No output may be another's lock file or temporary (`--summary .x.csv.lock`
/// beside `--out x.csv`): the lock would be written over it and removed at the end.
fn check_reserved<'a>(all: impl Iterator<Item = &'a Prepared>) -> Result<(), PreflightError> {
    use std::os::unix::ffi::OsStrExt;
    let regular: Vec<(&Prepared, &Path, &OsStr)> = all
        .filter_map(|p| match &p.resolved.kind {
            Kind::Replace { dir, name, .. } => Some((p, dir.as_path(), name.as_os_str())),
            Kind::Through { .. } => None,
        })
        .collect();
    for (a, dir_a, name_a) in &regular {
        for (b, dir_b, name_b) in &regular {
            if dir_a != dir_b {
                continue;
            }
            let what = if *name_b == lock::name_for(name_a) {
                "lock file"
            } else if name_b
                .as_bytes()
                .starts_with(temp::prefix(name_a).as_bytes())
            {
                "temporary"
            } else {
                continue;
            };
            return Err(PreflightError::Reserved {
                output: b.named.to_string(),
                other: a.named.to_string(),
                what,
            });
        }
    }
    Ok(())
}

/// Lock every regular output of every plan, in the order of the lock files' paths
/// (the same order in every process, so two runs cannot each hold what the other
/// waits for). Returns the locks of each plan.
fn take_locks(
    plans: &[Vec<Prepared>],
    contention: Contention,
) -> Result<Vec<Vec<lock::Lock>>, PreflightError> {
    let mut wanted: Vec<(PathBuf, usize, &Prepared)> = Vec::new();
    for (i, outputs) in plans.iter().enumerate() {
        for p in outputs {
            if let Kind::Replace { dir, name, .. } = &p.resolved.kind {
                wanted.push((lock::path_for(dir, name), i, p));
            }
        }
    }
    wanted.sort_by(|a, b| a.0.cmp(&b.0));
    let writing: Vec<String> = plans
        .iter()
        .map(|outputs| {
            let names: Vec<String> = outputs
                .iter()
                .map(|p| p.resolved.target().display().to_string())
                .collect();
            names.join(", ")
        })
        .collect();
    let mut locks: Vec<Vec<lock::Lock>> = plans.iter().map(|_| Vec::new()).collect();
    let mut told = false;
    for (path, i, p) in wanted {
        let mut holder = None;
        let mut busy = |who: &str| match contention {
            Contention::Refuse => {
                holder = Some(who.to_string());
                false
            }
            Contention::Wait(tell) => {
                if !std::mem::replace(&mut told, true) {
                    tell(&format!("waiting for {who}"));
                }
                true
            }
        };
        let output = p.named.to_string();
        match lock::acquire(&path, &writing[i], &mut busy) {
            Ok(Some(l)) => locks[i].push(l),
            Ok(None) => {
                return Err(PreflightError::Busy {
                    output,
                    holder: holder.unwrap_or_default(),
                })
            }
            Err(lock::LockError::NotOurs(why)) => {
                return Err(PreflightError::LockNotOurs {
                    output,
                    lock: path,
                    why,
                })
            }
            Err(lock::LockError::Io(error)) => {
                let Kind::Replace { dir, .. } = &p.resolved.kind else {
                    unreachable!("only regular files are locked")
                };
                return Err(PreflightError::NotWritable {
                    output,
                    dir: dir.clone(),
                    error,
                });
            }
        }
    }
    Ok(locks)
}

impl OutputSet {
    /// Write the set: `contents` gives the bytes of every declared output (in any
    /// order). On an error
    /// nothing of the set has changed, except devices and FIFOs already written.
    ///
    /// # Errors
    ///
    /// A write or rename that failed (a full disk) ([`WriteError`]).
    ///
    /// # Panics
    /// If an output is given twice, or one is missing: the caller declared it.
    pub fn commit(mut self, contents: &[(OutputId, &[u8])]) -> Result<(), WriteError> {
        let mut bytes: Vec<Option<&[u8]>> = vec![None; self.outputs.len()];
        for (OutputId(i), b) in contents {
            assert!(bytes[*i].replace(b).is_none(), "output {i} given twice");
        }
        let bytes: Vec<&[u8]> = bytes
            .into_iter()
            .enumerate()
            .map(|(i, b)| b.unwrap_or_else(|| panic!("no content for {}", self.outputs[i].named)))
            .collect();
        let mut plan = Vec::new();
        for (p, b) in self.outputs.iter().zip(&bytes) {
            if let Kind::Replace {
                dir,
                name,
                existing,
            } = &p.resolved.kind
            {
                let tmp = p.temp.clone().expect("the preflight named the temporary");
                let file = temp::create(&tmp).map_err(|e| fail(p, e))?;
                self.temps.push(tmp.clone());
                fill(file, existing.as_ref(), b).map_err(|e| fail(p, e))?;
                plan.push(Rename {
                    tmp,
                    target: p.resolved.target(),
                    existed: existing.is_some(),
                    dir,
                    name,
                });
            }
        }
        for (p, b) in self.outputs.iter().zip(&bytes) {
            if let Kind::Through { path, append, .. } = &p.resolved.kind {
                write_through(path, *append, b).map_err(|e| fail(p, e))?;
            }
        }
        rename_all(&plan)?;
        self.temps.clear();
        let mut dirs: Vec<&Path> = plan.iter().map(|r| r.dir).collect();
        dirs.sort();
        dirs.dedup();
        for d in dirs {
            // The renames themselves reach the disk (best effort: not every
            // filesystem can sync a directory).
            let _ = File::open(d).and_then(|f| f.sync_all());
        }
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        for t in &self.temps {
            temp::discard(t);
        }
    }
}

fn fail(p: &Prepared, error: io::Error) -> WriteError {
    WriteError {
        path: p.named.path.clone(),
        error,
    }
}

/// Fill a new temporary: the replaced file's permissions (and owner, where allowed),
/// the bytes, synced to disk.
fn fill(mut file: File, existing: Option<&fs::Metadata>, bytes: &[u8]) -> io::Result<()> {
    if let Some(m) = existing {
        file.set_permissions(fs::Permissions::from_mode(m.mode() & 0o7777))?;
        // Only root may give a file away; for anyone else the owner is already them.
        let _ = std::os::unix::fs::fchown(&file, Some(m.uid()), Some(m.gid()));
    }
    file.write_all(bytes)?;
    file.sync_all()
}

/// Write into a device, FIFO or descriptor, as `>` (or `>>`, for a descriptor) would.
fn write_through(path: &Path, append: bool, bytes: &[u8]) -> io::Result<()> {
    let mut f = fs::OpenOptions::new()
        .write(!append)
        .append(append)
        .open(path)?;
    f.write_all(bytes)?;
    f.flush()
}

struct Rename<'a> {
    tmp: PathBuf,
    target: PathBuf,
    existed: bool,
    dir: &'a Path,
    name: &'a std::ffi::OsStr,
}

/// Rename every temporary over its target, under the registry's mutex (a signal
/// waits for the whole set). A failure halfway puts the earlier targets back: each
/// replaced file was hard-linked to a backup first (where the filesystem allows;
/// without one, the new file is left rather than losing the file altogether).
fn rename_all(plan: &[Rename]) -> Result<(), WriteError> {
    let mut reg = temp::registry();
    let backups: Vec<Option<PathBuf>> = plan
        .iter()
        .map(|r| {
            r.existed
                .then(|| temp::backup(&mut reg, &r.target, r.dir, r.name).ok())
                .flatten()
        })
        .collect();
    for (i, r) in plan.iter().enumerate() {
        if let Err(error) = fs::rename(&r.tmp, &r.target) {
            for (done, backup) in plan[..i].iter().zip(&backups) {
                match backup {
                    Some(b) => {
                        let _ = fs::rename(b, &done.target);
                    }
                    None if !done.existed => {
                        let _ = fs::remove_file(&done.target);
                    }
                    None => {}
                }
            }
            for b in backups.iter().flatten() {
                temp::discard_held(&mut reg, b);
            }
            return Err(WriteError {
                path: r.target.clone(),
                error,
            });
        }
        temp::forget(&mut reg, &r.tmp);
    }
    for b in backups.iter().flatten() {
        temp::discard_held(&mut reg, b);
    }
    Ok(())
}

/// Write one file atomically: [`OutputPlan`] with one output, waiting for a lock
/// if another process holds it.
///
/// # Errors
///
/// The preflight refused the path, or the write failed ([`OutputError`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut plan = OutputPlan::new();
    let id = plan.output("", path);
    plan.prepare(Contention::Wait(tell_on_stderr))?
        .commit(&[(id, bytes)])?;
    Ok(())
}

#[cfg(test)]
mod tests;
