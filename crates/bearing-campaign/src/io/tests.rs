//! The output set in one process: what a preflight refuses, what a commit does to
//! regular files, symlinks, devices and FIFOs, and that a failure at any step leaves
//! every file of the set as it was and no temporary behind. (Signals, locks between
//! processes and stale files of killed runs are tested through the binary, in
//! tests/it/outputs.rs.)

use super::*;
use std::os::unix::fs::{symlink, FileTypeExt};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bd-io-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

/// Every name in `dir`, sorted (temporaries and lock files start with a dot).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn wait() -> Contention {
    Contention::Wait(|m| panic!("nobody else writes here, yet: {m}"))
}

#[test]
fn replaces_whole_file_and_leaves_no_temporary() {
    let dir = scratch("whole");
    let path = dir.join("out.csv");
    write_atomic(&path, b"first").unwrap();
    write_atomic(&path, b"second").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"second");
    assert_eq!(names(&dir), ["out.csv"]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_replaced_file_keeps_its_permissions() {
    let dir = scratch("mode");
    let path = dir.join("private.toml");
    fs::write(&path, "old").unwrap();
    fs::set_permissions(&path, fs::Permissions::from_mode(0o600)).unwrap();
    write_atomic(&path, b"new").unwrap();
    assert_eq!(fs::metadata(&path).unwrap().mode() & 0o7777, 0o600);
    assert_eq!(fs::read(&path).unwrap(), b"new");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_symlink_is_followed_and_stays_a_link() {
    let dir = scratch("link");
    fs::create_dir(dir.join("data")).unwrap();
    fs::write(dir.join("data/run.csv"), "old").unwrap();
    symlink("data/run.csv", dir.join("latest.csv")).unwrap();
    write_atomic(&dir.join("latest.csv"), b"new").unwrap();
    let link = fs::symlink_metadata(dir.join("latest.csv")).unwrap();
    assert!(link.file_type().is_symlink(), "the link was replaced");
    assert_eq!(fs::read(dir.join("data/run.csv")).unwrap(), b"new");
    assert_eq!(names(&dir.join("data")), ["run.csv"]);
    // A dangling link makes the file it names.
    symlink("data/made.csv", dir.join("dangling")).unwrap();
    write_atomic(&dir.join("dangling"), b"made").unwrap();
    assert_eq!(fs::read(dir.join("data/made.csv")).unwrap(), b"made");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn devices_are_written_into_not_replaced() {
    write_atomic(Path::new("/dev/null"), b"gone").unwrap();
    let null = fs::metadata("/dev/null").unwrap();
    assert!(null.file_type().is_char_device(), "/dev/null was replaced");
    let err = write_atomic(Path::new("/dev/full"), b"x").unwrap_err();
    assert!(matches!(err, OutputError::Write(_)), "{err}");
    assert!(err.to_string().contains("/dev/full"), "{err}");
    assert!(fs::metadata("/dev/full")
        .unwrap()
        .file_type()
        .is_char_device());
}

#[test]
fn a_fifo_is_written_into_and_stays_a_fifo() {
    let dir = scratch("fifo");
    let fifo = dir.join("pipe");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid path string; mkfifo only creates a file.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read(fifo).unwrap())
    };
    write_atomic(&fifo, b"through the pipe").unwrap();
    assert_eq!(reader.join().unwrap(), b"through the pipe");
    assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(names(&dir), ["pipe"]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failing_device_leaves_the_regular_files_of_its_set_unchanged() {
    let dir = scratch("full");
    let csv = dir.join("run.csv");
    fs::write(&csv, "precious").unwrap();
    let mut plan = OutputPlan::new();
    let a = plan.output("out", &csv);
    let b = plan.output("summary", Path::new("/dev/full"));
    let set = plan.prepare(wait()).unwrap();
    let err = set.commit(&[(a, b"new"), (b, b"new")]).unwrap_err();
    assert_eq!(err.path, Path::new("/dev/full"));
    assert_eq!(fs::read(&csv).unwrap(), b"precious");
    assert_eq!(names(&dir), ["run.csv"]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn outputs_that_are_an_input_or_each_other_are_refused_naming_both() {
    let dir = scratch("same");
    let params = dir.join("p.toml");
    fs::write(&params, "x").unwrap();
    symlink("p.toml", dir.join("link.toml")).unwrap();
    fs::hard_link(&params, dir.join("hard.toml")).unwrap();
    for spelled in ["p.toml", "./p.toml", "link.toml", "hard.toml"] {
        let mut plan = OutputPlan::new();
        plan.input("params", &params);
        plan.output("out", &dir.join(spelled));
        let e = plan.prepare(wait()).unwrap_err();
        assert!(
            matches!(e, PreflightError::SameAsInput { .. }),
            "{spelled}: {e}"
        );
        let e = e.to_string();
        assert!(
            e.contains("out") && e.contains(spelled) && e.contains("params"),
            "{e}"
        );
    }
    // Two outputs, one not existing yet, spelled differently.
    let mut plan = OutputPlan::new();
    plan.output("out", &dir.join("a.csv"));
    plan.output("table", &dir.join("./a.csv"));
    let e = plan.prepare(wait()).unwrap_err().to_string();
    assert!(
        e.contains("out") && e.contains("table") && e.contains("same file"),
        "{e}"
    );
    // Across the sets of one run (the figures).
    let plans = (0..2)
        .map(|_| {
            let mut p = OutputPlan::new();
            p.output("", &dir.join("fig.svg"));
            p
        })
        .collect();
    assert!(matches!(
        prepare_all(plans, wait()),
        Err(PreflightError::SameOutput { .. })
    ));
    // /dev/null twice loses nothing.
    let mut plan = OutputPlan::new();
    plan.output("out", Path::new("/dev/null"));
    plan.output("summary", Path::new("/dev/null"));
    assert!(plan.prepare(wait()).is_ok());
    assert_eq!(
        names(&dir),
        ["hard.toml", "link.toml", "p.toml"],
        "nothing made"
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_output_is_checked_before_any_is_written() {
    let dir = scratch("check");
    fs::create_dir(dir.join("d.json")).unwrap();
    fs::write(dir.join("afile"), "x").unwrap();
    type Is = fn(&PreflightError) -> bool;
    let cases: [(&str, Is); 3] = [
        ("d.json", |e| {
            matches!(e, PreflightError::IsDirectory { .. })
        }),
        (
            "nodir/x.csv",
            |e| matches!(e, PreflightError::MissingDirectory { dir, .. } if dir.ends_with("nodir")),
        ),
        ("afile/x.csv", |e| {
            matches!(e, PreflightError::NotADirectory { .. })
        }),
    ];
    for (bad, is) in cases {
        let mut plan = OutputPlan::new();
        plan.output("out", &dir.join("good.csv"));
        plan.output("summary", &dir.join(bad));
        let e = plan.prepare(wait()).unwrap_err();
        assert!(is(&e), "{bad}: {e}");
    }
    assert_eq!(
        names(&dir),
        ["afile", "d.json"],
        "nothing made, no lock left"
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unwritable_directory_is_refused_before_the_work() {
    let dir = scratch("ro");
    let ro = dir.join("ro");
    fs::create_dir(&ro).unwrap();
    fs::set_permissions(&ro, fs::Permissions::from_mode(0o500)).unwrap();
    // Root may write anywhere: the check must then pass, not be skipped.
    let probe = File::create(ro.join("probe")).is_ok();
    let mut plan = OutputPlan::new();
    plan.output("out", &ro.join("x.csv"));
    let r = plan.prepare(wait());
    assert_eq!(r.is_ok(), probe, "{r:?}");
    if let Err(e) = r {
        assert!(matches!(e, PreflightError::NotWritable { .. }), "{e}");
    }
    fs::set_permissions(&ro, fs::Permissions::from_mode(0o700)).unwrap();
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_dropped_set_leaves_nothing_and_a_busy_one_is_named() {
    let dir = scratch("drop");
    let mut plan = OutputPlan::new();
    plan.output("out", &dir.join("x.csv"));
    let held = plan.prepare(wait()).unwrap();
    assert_eq!(names(&dir), [".x.csv.lock"]);
    let mut second = OutputPlan::new();
    second.output("out", &dir.join("x.csv"));
    let e = second.prepare(Contention::Refuse).unwrap_err().to_string();
    let pid = format!("pid {}", std::process::id());
    assert!(e.contains(&pid) && e.contains("x.csv"), "{e}");
    drop(held);
    assert!(names(&dir).is_empty());
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_rename_failing_halfway_puts_back_the_files_already_renamed() {
    let dir = scratch("rollback");
    let (a, b, c) = (dir.join("a.csv"), dir.join("b.csv"), dir.join("c.json"));
    fs::write(&a, "old a").unwrap();
    let mut plan = OutputPlan::new();
    let ia = plan.output("", &a);
    let ib = plan.output("", &b);
    let ic = plan.output("", &c);
    let set = plan.prepare(wait()).unwrap();
    // After the preflight, something makes the third target unrenamable-over: a
    // directory that is not empty.
    fs::create_dir_all(c.join("inside")).unwrap();
    let err = set
        .commit(&[(ia, b"new a"), (ib, b"new b"), (ic, b"new c")])
        .unwrap_err();
    assert_eq!(err.path, c);
    assert_eq!(fs::read(&a).unwrap(), b"old a", "a not put back");
    assert!(!b.exists(), "b did not exist before and must not now");
    assert_eq!(names(&dir), ["a.csv", "c.json"]);
    fs::remove_dir_all(&dir).unwrap();
}

// ---- issue 17: planted files, odd names, read-only outputs -----------------------

#[test]
fn a_symlink_at_the_lock_name_is_refused_and_its_target_untouched() {
    let dir = scratch("locklink");
    fs::write(dir.join("victim"), "precious").unwrap();
    symlink(dir.join("victim"), dir.join(".result.csv.lock")).unwrap();
    let mut plan = OutputPlan::new();
    plan.output("out", &dir.join("result.csv"));
    let e = plan.prepare(wait()).unwrap_err();
    assert!(matches!(e, PreflightError::LockNotOurs { .. }), "{e}");
    assert!(e.to_string().contains("symbolic link"), "{e}");
    assert_eq!(fs::read_to_string(dir.join("victim")).unwrap(), "precious");
    assert!(fs::symlink_metadata(dir.join(".result.csv.lock"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(names(&dir), [".result.csv.lock", "victim"]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_users_file_named_like_a_lock_is_neither_truncated_nor_deleted() {
    let dir = scratch("lockfile");
    fs::write(dir.join(".y.csv.lock"), "my own notes\n").unwrap();
    let mut plan = OutputPlan::new();
    plan.output("out", &dir.join("y.csv"));
    let e = plan.prepare(wait()).unwrap_err();
    assert!(matches!(e, PreflightError::LockNotOurs { .. }), "{e}");
    assert_eq!(
        fs::read_to_string(dir.join(".y.csv.lock")).unwrap(),
        "my own notes\n"
    );
    assert_eq!(names(&dir), [".y.csv.lock"]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_output_named_as_another_outputs_lock_or_temporary_is_refused() {
    let dir = scratch("reserved");
    for (name, what) in [
        (".x.csv.lock", "lock file"),
        (".x.csv.tmp-1-2", "temporary"),
    ] {
        let mut plan = OutputPlan::new();
        plan.output("out", &dir.join("x.csv"));
        plan.output("summary", &dir.join(name));
        let e = plan.prepare(wait()).unwrap_err();
        assert!(matches!(e, PreflightError::Reserved { .. }), "{e}");
        let e = e.to_string();
        assert!(
            e.contains(&format!("summary {}", dir.join(name).display()))
                && e.contains(what)
                && e.contains("out"),
            "{e}"
        );
    }
    // Elsewhere, or for no output of the run, such a name is a name like any other.
    let mut plan = OutputPlan::new();
    let id = plan.output("summary", &dir.join(".x.csv.lock"));
    plan.prepare(wait())
        .unwrap()
        .commit(&[(id, b"{}")])
        .unwrap();
    assert_eq!(names(&dir), [".x.csv.lock"]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_preflight_sweeps_only_this_runs_own_stale_temporaries() {
    let dir = scratch("sweep");
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let host = host_id().unwrap();
    let ours = format!(".run.csv.tmp-{host}-{dead}-0");
    let kept = [
        ".notes.tmp-99999999".to_string(),
        ".draft.tmp-4000000-1".to_string(),
        ".other.lock".to_string(),
        format!(".run.csv.tmp-{dead}-0"), // an earlier version's, host unknown
        format!(".run.csv.tmp-0123456789ab-{dead}-0"), // another host's
        format!(".other.csv.tmp-{host}-{dead}-0"), // not an output of this run
    ];
    for n in kept.iter().chain([&ours]) {
        fs::write(dir.join(n), "").unwrap();
    }
    write_atomic(&dir.join("run.csv"), b"new").unwrap();
    let mut want: Vec<String> = kept.to_vec();
    want.push("run.csv".into());
    want.sort();
    assert_eq!(names(&dir), want);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn names_that_are_not_utf8_have_locks_and_temporaries_of_their_own() {
    use std::os::unix::ffi::OsStrExt;
    let dir = scratch("bytes");
    let a = dir.join(OsStr::from_bytes(b"a\xff.csv"));
    let b = dir.join(OsStr::from_bytes(b"a\xfe.csv"));
    let mut plan = OutputPlan::new();
    let ia = plan.output("out", &a);
    let ib = plan.output("summary", &b);
    // Refuse rather than wait: were the two lock names one, this run would be
    // busy with itself.
    let set = plan.prepare(Contention::Refuse).unwrap();
    set.commit(&[(ia, b"a"), (ib, b"b")]).unwrap();
    assert_eq!(fs::read(&a).unwrap(), b"a");
    assert_eq!(fs::read(&b).unwrap(), b"b");
    let mut want: Vec<Vec<u8>> = vec![b"a\xfe.csv".to_vec(), b"a\xff.csv".to_vec()];
    want.sort();
    let mut got: Vec<Vec<u8>> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().as_bytes().to_vec())
        .collect();
    got.sort();
    assert_eq!(got, want);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_name_too_long_for_its_temporary_is_refused_at_the_preflight() {
    let dir = scratch("long");
    let long = format!("{}.csv", "n".repeat(241)); // 245 bytes: the lock fits, the temporary not
    let mut plan = OutputPlan::new();
    plan.output("out", &dir.join(&long));
    let e = plan.prepare(wait()).unwrap_err();
    assert!(matches!(e, PreflightError::NameTooLong { .. }), "{e}");
    assert!(e.to_string().contains("shorten it by"), "{e}");
    assert!(names(&dir).is_empty(), "{:?}", names(&dir));
    // 200 bytes fit.
    write_atomic(&dir.join(format!("{}.csv", "n".repeat(196))), b"x").unwrap();
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_read_only_output_is_refused_and_kept() {
    let dir = scratch("readonly");
    let path = dir.join("ro.csv");
    fs::write(&path, "kept").unwrap();
    fs::set_permissions(&path, fs::Permissions::from_mode(0o444)).unwrap();
    let e = write_atomic(&path, b"new").unwrap_err();
    assert!(
        matches!(e, OutputError::Preflight(PreflightError::ReadOnly { .. })),
        "{e}"
    );
    assert!(
        e.to_string().contains("read-only (mode 0444)")
            && e.to_string().contains("remove it or change its mode"),
        "{e}"
    );
    assert_eq!(fs::read_to_string(&path).unwrap(), "kept");
    assert_eq!(fs::metadata(&path).unwrap().mode() & 0o7777, 0o444);
    assert_eq!(names(&dir), ["ro.csv"]);
    // Through a symlink too; and once writable by its owner it is replaced.
    symlink("ro.csv", dir.join("link.csv")).unwrap();
    assert!(write_atomic(&dir.join("link.csv"), b"new").is_err());
    fs::set_permissions(&path, fs::Permissions::from_mode(0o644)).unwrap();
    write_atomic(&dir.join("link.csv"), b"new").unwrap();
    assert_eq!(fs::read_to_string(&path).unwrap(), "new");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn streams_are_told_from_files_for_the_names_derived_from_them() {
    let dir = scratch("through");
    symlink("/dev/null", dir.join("null.csv")).unwrap();
    fs::write(dir.join("file.csv"), "x").unwrap();
    for p in ["/dev/null", "/dev/stdout", "/proc/self/fd/2"] {
        assert!(written_through(Path::new(p)), "{p}");
    }
    assert!(written_through(&dir.join("null.csv")));
    assert!(!written_through(&dir.join("file.csv")));
    assert!(!written_through(&dir.join("new.csv")));
    assert!(!written_through(&dir.join("nodir/new.csv")));
    fs::remove_dir_all(&dir).unwrap();
}
