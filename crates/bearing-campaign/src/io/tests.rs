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
    let a = plan.output("--out", &csv);
    let b = plan.output("--summary", Path::new("/dev/full"));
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
        plan.input("--params", &params);
        plan.output("--out", &dir.join(spelled));
        let e = plan.prepare(wait()).unwrap_err();
        assert!(
            matches!(e, PreflightError::SameAsInput { .. }),
            "{spelled}: {e}"
        );
        let e = e.to_string();
        assert!(
            e.contains("--out") && e.contains(spelled) && e.contains("--params"),
            "{e}"
        );
    }
    // Two outputs, one not existing yet, spelled differently.
    let mut plan = OutputPlan::new();
    plan.output("--out", &dir.join("a.csv"));
    plan.output("--table", &dir.join("./a.csv"));
    let e = plan.prepare(wait()).unwrap_err().to_string();
    assert!(
        e.contains("--out") && e.contains("--table") && e.contains("same file"),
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
    plan.output("--out", Path::new("/dev/null"));
    plan.output("--summary", Path::new("/dev/null"));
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
        plan.output("--out", &dir.join("good.csv"));
        plan.output("--summary", &dir.join(bad));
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
    plan.output("--out", &ro.join("x.csv"));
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
    plan.output("--out", &dir.join("x.csv"));
    let held = plan.prepare(wait()).unwrap();
    assert_eq!(names(&dir), [".x.csv.lock"]);
    let mut second = OutputPlan::new();
    second.output("--out", &dir.join("x.csv"));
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
