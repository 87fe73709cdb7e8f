//! Writes through the real binary (issue 9, items 1-6): nothing the program writes
//! may lose a user's file or leave part of one. Each test names the case it guards:
//! special files written into, outputs equal to an input or to each other refused,
//! every output checked before the work, signals that leave nothing behind, stale
//! files of killed runs removed, two runs on the same outputs taking turns, and
//! missing directories refused. (The dashboard's terminal on a signal: tests/it/tui_e2e.rs.)

use crate::util::{bearing_command, bearing_in, stderr, Scratch};

use std::fs;
use std::os::unix::fs::{symlink, FileTypeExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Start in `dir`, stderr captured.
fn start_in(dir: &Path, args: &[&str]) -> Child {
    bearing_command()
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start bearing")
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

fn paper_params(dir: &Path) -> PathBuf {
    let p = dir.join("p.toml");
    fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("paper/params.toml"),
        &p,
    )
    .unwrap();
    p
}

/// Wait (up to a minute: a loaded machine) until `dir` has a name for which `want` holds.
fn wait_for_name(dir: &Path, want: impl Fn(&str) -> bool) -> String {
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(60) {
        if let Some(n) = names(dir).into_iter().find(|n| want(n)) {
            return n;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    panic!(
        "no such file appeared in {}: {:?}",
        dir.display(),
        names(dir)
    );
}

fn signal(child: &Child, sig: i32) {
    // SAFETY: sends a signal to our own child, which has not been waited for.
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, sig) }, 0);
}

const SHORT: [&str; 4] = ["--transient-s", "0.1", "--duration-s", "0.1"];

// ---- 1. special files ------------------------------------------------------------

#[test]
fn dev_null_and_dev_full_are_written_into_never_replaced() {
    let dir = Scratch::new("outputs", "dev");
    let mut args = SHORT.to_vec();
    args.extend(["--out", "/dev/null", "--summary", "/dev/null"]);
    let out = bearing_in(
        &dir,
        &["simulate"].into_iter().chain(args).collect::<Vec<_>>(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());

    // /dev/full refuses the bytes: a failure (exit 1) that names it, and the
    // regular file of the same set is left as it was.
    fs::write(dir.join("run.csv"), "precious").unwrap();
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "run.csv", "--summary", "/dev/full"]);
    let out = bearing_in(&dir, &args);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("/dev/full"), "{}", stderr(&out));
    assert!(fs::metadata("/dev/full")
        .unwrap()
        .file_type()
        .is_char_device());
    assert_eq!(fs::read_to_string(dir.join("run.csv")).unwrap(), "precious");
    assert_eq!(names(&dir), ["run.csv"]);
}

#[test]
fn a_fifo_gets_the_bytes_and_stays_a_fifo() {
    let dir = Scratch::new("outputs", "fifo");
    let fifo = dir.join("pipe.csv");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid path string; mkfifo only creates a file.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read_to_string(fifo).unwrap())
    };
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "pipe.csv"]);
    let out = bearing_in(&dir, &args);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = reader.join().unwrap();
    assert!(
        text.starts_with("t_s,u_m,v_m,"),
        "{}",
        &text[..text.len().min(80)]
    );
    assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(names(&dir), ["pipe.csv"]);
}

#[test]
fn a_symlink_output_replaces_its_target_and_stays_a_link() {
    let dir = Scratch::new("outputs", "link");
    fs::create_dir(dir.join("runs")).unwrap();
    fs::write(dir.join("runs/today.csv"), "old").unwrap();
    symlink("runs/today.csv", dir.join("latest.csv")).unwrap();
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "latest.csv"]);
    let out = bearing_in(&dir, &args);
    assert!(out.status.success(), "{}", stderr(&out));
    let link = fs::symlink_metadata(dir.join("latest.csv")).unwrap();
    assert!(
        link.file_type().is_symlink(),
        "the link was replaced by a file"
    );
    let text = fs::read_to_string(dir.join("runs/today.csv")).unwrap();
    assert!(text.starts_with("t_s,"), "target not written");
    assert_eq!(names(&dir.join("runs")), ["today.csv"]);
}

#[test]
fn dev_stdout_appends_to_what_the_shell_opened() {
    // `--summary /dev/stdout >> log` must add to the log, not replace or overwrite it.
    let dir = Scratch::new("outputs", "stdout");
    let log = dir.join("log.txt");
    fs::write(&log, "earlier line\n").unwrap();
    let file = fs::OpenOptions::new().append(true).open(&log).unwrap();
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--summary", "/dev/stdout"]);
    let status = bearing_command()
        .current_dir(&dir)
        .args(&args)
        .stdout(file)
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let text = fs::read_to_string(&log).unwrap();
    assert!(
        text.starts_with("earlier line\n{"),
        "{}",
        &text[..text.len().min(80)]
    );
    assert!(text.contains("\"f_vc_hz\""));
    assert_eq!(names(&dir), ["log.txt"]);
}

/// `bearing COMMAND ... --out /dev/stdout > f`, the shell's `>` (no O_APPEND on the
/// descriptor): the data lands whole, and the human report goes to stderr, where it
/// cannot be written over the data at offset 0 (issue 17, item 4).
fn data_on_stdout_is_intact(dir: &Path, args: &[&str], starts: &str) {
    let captured = dir.join("captured.out");
    let file = fs::File::create(&captured).unwrap();
    let out = bearing_command()
        .current_dir(dir)
        .args(args)
        .stdout(file)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let text = fs::read_to_string(&captured).unwrap();
    assert!(
        text.starts_with(starts),
        "{args:?}: stdout starts {:?}",
        &text[..text.len().min(120)]
    );
    assert!(
        !stderr(&out).is_empty(),
        "{args:?}: the report went nowhere"
    );
}

#[test]
fn data_written_to_dev_stdout_is_not_overwritten_by_the_report() {
    let dir = Scratch::new("outputs", "stdout-data");
    // A record long enough for the envelope to tell the impact rates apart (1 s).
    let args = [
        "simulate",
        "--transient-s",
        "0.1",
        "--duration-s",
        "1",
        "--sample-rate-hz",
        "5000",
        "--out",
        "run.csv",
    ];
    let made = bearing_in(&dir, &args);
    assert!(made.status.success(), "{}", stderr(&made));
    data_on_stdout_is_intact(
        &dir,
        &[
            "envelope",
            "--in",
            "run.csv",
            "--params",
            concat!(env!("CARGO_MANIFEST_DIR"), "/paper/params.toml"),
            "--out",
            "/dev/stdout",
        ],
        "freq_hz,",
    );
    data_on_stdout_is_intact(
        &dir,
        &[
            "envelope",
            "--in",
            "run.csv",
            "--params",
            concat!(env!("CARGO_MANIFEST_DIR"), "/paper/params.toml"),
            "--summary",
            "/dev/stdout",
        ],
        "{",
    );
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "/dev/stdout"]);
    data_on_stdout_is_intact(&dir, &args, "t_s,");
}

// ---- 2. an output that is an input, or another output ----------------------------

/// Run `args` in a directory holding p.toml (with a symlink and a hard link to it);
/// expect exit 2, every needle in stderr, p.toml unchanged and nothing else made.
fn refused_same(name: &str, args: &[&str], needles: &[&str]) {
    let dir = Scratch::new("outputs", name);
    let params = paper_params(&dir);
    let before = fs::read(&params).unwrap();
    symlink("p.toml", dir.join("link.toml")).unwrap();
    fs::hard_link(&params, dir.join("hard.toml")).unwrap();
    let out = bearing_in(&dir, args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
    assert!(!err.contains("solver:"), "{args:?}: the run started: {err}");
    assert_eq!(
        fs::read(&params).unwrap(),
        before,
        "{args:?}: p.toml changed"
    );
    assert_eq!(
        names(&dir),
        ["hard.toml", "link.toml", "p.toml"],
        "{args:?}"
    );
}

#[test]
fn simulate_refuses_to_overwrite_its_parameter_file() {
    for (flag, spelled) in [
        ("--out", "p.toml"),
        ("--summary", "./p.toml"),
        ("--out", "link.toml"),
        ("--summary", "hard.toml"),
    ] {
        refused_same(
            "sim-same",
            &["simulate", "--params", "p.toml", flag, spelled],
            &[flag, spelled, "--params p.toml", "same file"],
        );
    }
    // Through a symlinked --params too.
    refused_same(
        "sim-same-link",
        &["simulate", "--params", "link.toml", "--out", "p.toml"],
        &["--out p.toml", "--params link.toml"],
    );
}

#[test]
fn sweep_refuses_to_overwrite_its_parameter_file() {
    let base = [
        "sweep", "speed", "--from", "100", "--to", "200", "--step", "50", "--params", "p.toml",
    ];
    for (flag, spelled) in [
        ("--out", "./p.toml"),
        ("--table", "link.toml"),
        ("--provenance", "hard.toml"),
    ] {
        let mut args = base.to_vec();
        args.extend([flag, spelled]);
        refused_same("sweep-same", &args, &[flag, spelled, "--params p.toml"]);
    }
}

#[test]
fn two_outputs_of_one_run_that_are_one_file_are_refused() {
    let sweep = [
        "sweep", "speed", "--from", "100", "--to", "200", "--step", "50",
    ];
    let mut a = sweep.to_vec();
    a.extend(["--out", "a.csv", "--table", "./a.csv"]);
    refused_same(
        "two-a",
        &a,
        &["--out a.csv", "--table ./a.csv", "same file"],
    );
    // The provenance defaults to OUT with .json: --out x.json is both.
    let mut b = sweep.to_vec();
    b.extend(["--out", "x.json"]);
    refused_same("two-b", &b, &["--out x.json", "--provenance x.json"]);
    refused_same(
        "two-c",
        &["simulate", "--out", "p.toml", "--summary", "hard.toml"],
        &["--out p.toml", "--summary hard.toml", "same file"],
    );
}

// ---- 3. every output checked before the work, and a failed write leaves nothing --

#[test]
fn a_directory_in_the_way_is_refused_up_front_and_nothing_is_left() {
    // The case: `d.json` is a directory, so the sweep's provenance cannot be
    // written; before, the CSVs were written and the run failed at the end.
    let dir = Scratch::new("outputs", "dirway");
    fs::create_dir(dir.join("d.json")).unwrap();
    let out = bearing_in(
        &dir,
        &[
            "sweep", "speed", "--from", "100", "--to", "200", "--step", "50", "--out", "d.csv",
        ],
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("d.json") && err.contains("is a directory"),
        "{err}"
    );
    assert_eq!(names(&dir), ["d.json"]);
    // --summary DIR leaves no CSV.
    fs::create_dir(dir.join("sum")).unwrap();
    let out = bearing_in(&dir, &["simulate", "--out", "run.csv", "--summary", "sum"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(names(&dir), ["d.json", "sum"]);
}

// ---- 4. signals, and what a SIGKILL leaves ---------------------------------------

#[test]
fn sigint_while_writing_a_200_mb_csv_leaves_nothing() {
    let dir = Scratch::new("outputs", "bigint");
    // 20 s at 100 kHz: 2 000 001 rows, about 196 MB.
    let child = start_in(
        &dir,
        &[
            "simulate",
            "--duration-s",
            "20",
            "--sample-rate-hz",
            "100000",
            "--out",
            "big.csv",
            "--summary",
            "big.json",
        ],
    );
    let temp = wait_for_name(&dir, |n| n.starts_with(".big.csv.tmp-"));
    signal(&child, libc::SIGINT);
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("stopped by SIGINT"),
        "{}",
        stderr(&out)
    );
    assert!(
        names(&dir).is_empty(),
        "left after SIGINT (temp was {temp}): {:?}",
        names(&dir)
    );
}

#[test]
fn sigterm_and_sighup_during_a_sweep_exit_143_and_129_leaving_nothing() {
    for (sig, code) in [(libc::SIGTERM, 143), (libc::SIGHUP, 129)] {
        let dir = Scratch::new("outputs", &format!("sweep-sig{sig}"));
        fs::write(dir.join("s.csv"), "earlier sweep").unwrap();
        let child = start_in(
            &dir,
            &[
                "sweep", "speed", "--from", "100", "--to", "6000", "--step", "10", "--out", "s.csv",
            ],
        );
        // The lock files appear at the preflight, before the sweep starts.
        wait_for_name(&dir, |n| n == ".s.csv.lock");
        std::thread::sleep(Duration::from_millis(200));
        signal(&child, sig);
        let out = child.wait_with_output().unwrap();
        assert_eq!(
            out.status.code(),
            Some(code),
            "signal {sig}: {}",
            stderr(&out)
        );
        assert_eq!(names(&dir), ["s.csv"], "signal {sig}");
        assert_eq!(
            fs::read_to_string(dir.join("s.csv")).unwrap(),
            "earlier sweep"
        );
    }
}

#[test]
fn sigint_during_figures_leaves_whole_sets_and_no_temporaries() {
    // The case: `.figNN.svg.tmp-PID` left in 4 of 6 tries. Interrupt at
    // several moments of a run; each figure ends up with all three files or none,
    // and nothing else is left.
    let mut interrupted = 0;
    for delay_ms in [0, 150, 300, 450, 600, 900] {
        let dir = Scratch::new("outputs", &format!("figs-{delay_ms}"));
        let child = start_in(&dir, &["figures", "--profile", "quick", "--out", "out"]);
        fs::create_dir_all(dir.join("out")).unwrap();
        wait_for_name(&dir.join("out"), |n| n.ends_with(".lock"));
        std::thread::sleep(Duration::from_millis(delay_ms));
        signal(&child, libc::SIGINT);
        let out = child.wait_with_output().unwrap();
        let code = out.status.code();
        assert!(
            code == Some(130) || code == Some(0),
            "{code:?}: {}",
            stderr(&out)
        );
        interrupted += usize::from(code == Some(130));
        let left = names(&dir.join("out"));
        // The run log (figures/.run-log.json, git-ignored) is the one dot-file a
        // finished run leaves; temporaries and locks are not.
        assert!(
            left.iter()
                .all(|n| !n.starts_with('.') || n == bearing_paper::figures::RUN_LOG),
            "after {delay_ms} ms: {left:?}"
        );
        for svg in left.iter().filter(|n| n.ends_with(".svg")) {
            let id = svg.trim_end_matches(".svg");
            for ext in ["csv", "json"] {
                assert!(
                    left.contains(&format!("{id}.{ext}")),
                    "{id}: no {ext}: {left:?}"
                );
            }
        }
        let figure_files = left.iter().filter(|n| !n.starts_with('.')).count();
        assert_eq!(figure_files % 3, 0, "{left:?}");
    }
    // The whole quick set takes about a second: the signal at 0 ms always lands.
    assert!(
        interrupted > 0,
        "no run was interrupted: the test tested nothing"
    );
}

#[test]
fn after_a_sigkill_the_next_run_removes_the_stale_temporary_and_locks() {
    let dir = Scratch::new("outputs", "kill");
    // 20 s at 25 kHz: a 50 MB CSV, long enough to be caught while writing.
    let mut child = start_in(
        &dir,
        &[
            "simulate",
            "--duration-s",
            "20",
            "--sample-rate-hz",
            "25000",
            "--out",
            "run.csv",
            "--summary",
            "run.json",
        ],
    );
    // The preflight makes and removes a probe of the temporary's name before it
    // takes the lock: wait for the lock, then for the data's own temporary.
    wait_for_name(&dir, |n| n == ".run.csv.lock");
    let temp = wait_for_name(&dir, |n| n.starts_with(".run.csv.tmp-"));
    child.kill().unwrap(); // SIGKILL: nothing can clean up
    child.wait().unwrap();
    let left = names(&dir);
    assert!(left.contains(&temp), "{left:?}");
    assert!(left.contains(&".run.csv.lock".to_string()), "{left:?}");
    // A temporary whose writer is alive (this test) is not touched.
    let live = format!(".run.json.tmp-{}-0", std::process::id());
    fs::write(dir.join(&live), "in progress").unwrap();

    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "run.csv", "--summary", "run.json"]);
    let out = bearing_in(&dir, &args);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut want = vec![live.clone(), "run.csv".into(), "run.json".into()];
    want.sort();
    assert_eq!(names(&dir), want);
}

// ---- 5. two runs on the same outputs ---------------------------------------------

/// Whether run.csv and run.json come from one run: the CSV's time step is the
/// summary's 1 / sample rate (each run below uses its own rate).
fn rate_of_pair(dir: &Path) -> f64 {
    let csv = fs::read_to_string(dir.join("run.csv")).unwrap();
    let t: Vec<f64> = csv
        .lines()
        .skip(1)
        .take(2)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    let rate = json["run"]["sample_rate_hz"].as_f64().unwrap();
    // The samples spread the window (whole forcing periods) evenly, so the step is
    // 1/rate within ~1e-4; the runs' rates differ by a factor 2, so 1 % tells them apart.
    assert!(
        ((t[1] - t[0]) * rate - 1.0).abs() < 1e-2,
        "mixed pair: CSV step {} s, summary rate {rate} Hz",
        t[1] - t[0]
    );
    rate
}

fn simulate_pair(dir: &Path, rate: &str, duration: &str) -> Child {
    start_in(
        dir,
        &[
            "simulate",
            "--transient-s",
            "0.1",
            "--duration-s",
            duration,
            "--sample-rate-hz",
            rate,
            "--out",
            "run.csv",
            "--summary",
            "run.json",
        ],
    )
}

#[test]
fn a_second_run_waits_for_the_first_and_says_for_whom() {
    let dir = Scratch::new("outputs", "wait");
    let first = simulate_pair(&dir, "20000", "10");
    wait_for_name(&dir, |n| n == ".run.json.lock");
    let second = simulate_pair(&dir, "10000", "0.1");
    let first_pid = first.id();
    let a = first.wait_with_output().unwrap();
    let b = second.wait_with_output().unwrap();
    assert!(
        a.status.success() && b.status.success(),
        "{}{}",
        stderr(&a),
        stderr(&b)
    );
    let told = stderr(&b);
    let want = format!("waiting for pid {first_pid}, which is writing ");
    assert_eq!(told.matches(&want).count(), 1, "told once: {told}");
    assert!(
        told.contains("run.csv") && told.contains("run.json"),
        "{told}"
    );
    // The second waited, so its pair is the one left, whole.
    assert_eq!(rate_of_pair(&dir), 10000.0);
    assert_eq!(names(&dir), ["run.csv", "run.json"]);
}

#[test]
fn a_waiting_run_stopped_by_sigint_leaves_the_holders_lock_alone() {
    // Only a holder may remove a lock file: a waiter that is interrupted must not,
    // or a third run could write alongside the first.
    let dir = Scratch::new("outputs", "waitint");
    let first = simulate_pair(&dir, "20000", "10");
    wait_for_name(&dir, |n| n == ".run.json.lock");
    let lock = fs::read_to_string(dir.join(".run.csv.lock")).unwrap();
    let mut second = bearing_command()
        .current_dir(&dir)
        .args(["simulate", "--out", "run.csv", "--summary", "run.json"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // It says it waits, then blocks; read that line before interrupting it.
    let mut line = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(second.stderr.take().unwrap()),
        &mut line,
    )
    .unwrap();
    assert!(line.starts_with("waiting for pid "), "{line}");
    signal(&second, libc::SIGINT);
    assert_eq!(second.wait().unwrap().code(), Some(130));
    assert_eq!(fs::read_to_string(dir.join(".run.csv.lock")).unwrap(), lock);
    let a = first.wait_with_output().unwrap();
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(rate_of_pair(&dir), 20000.0);
    assert_eq!(names(&dir), ["run.csv", "run.json"]);
}

// ---- 6. a missing directory ------------------------------------------------------

#[test]
fn a_missing_output_directory_is_refused_and_not_made() {
    let dir = Scratch::new("outputs", "nodir");
    let out = bearing_in(&dir, &["simulate", "--out", "nodir/run.csv"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("directory nodir does not exist"), "{err}");
    let out = bearing_in(
        &dir,
        &[
            "sweep",
            "speed",
            "--from",
            "100",
            "--to",
            "200",
            "--step",
            "50",
            "--out",
            "a/b/s.csv",
        ],
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("directory a/b does not exist"), "{err}");
    assert!(names(&dir).is_empty());
    // An output directory proper is still made.
    let out = bearing_in(
        &dir,
        &[
            "figures",
            "--profile",
            "quick",
            "--only",
            "fig01",
            "--out",
            "new/figs",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        names(&dir.join("new/figs")),
        [".run-log.json", "fig01.csv", "fig01.json", "fig01.svg"]
    );
}

// ---- 7. planted files and odd names (issue 17, items 1, 2, 9-12) ----------------

use std::ffi::{OsStr, OsString};
use std::os::unix::ffi::OsStrExt;

/// Run `bearing args` in `dir` with a deadline: a run that hangs fails the test
/// instead of the suite.
fn run_within(dir: &Path, args: &[OsString], limit: Duration) -> Output {
    let mut child = bearing_command()
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start bearing");
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > limit {
            child.kill().unwrap();
            let out = child.wait_with_output().unwrap();
            panic!("{args:?} still running after {limit:?}: {}", stderr(&out));
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.wait_with_output().unwrap()
}

fn os_args(args: &[&str]) -> Vec<OsString> {
    args.iter().map(OsString::from).collect()
}

#[test]
fn a_symlink_planted_at_the_lock_name_is_refused_and_its_target_kept() {
    // Item 1: `ln -s /etc/victim DIR/.result.csv.lock`, then a (root) run writing
    // DIR/result.csv must not write through the link.
    let dir = Scratch::new("outputs", "planted");
    fs::write(dir.join("victim"), "precious\n").unwrap();
    symlink(dir.join("victim"), dir.join(".result.csv.lock")).unwrap();
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "result.csv"]);
    let out = bearing_in(&dir, &args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(".result.csv.lock") && err.contains("symbolic link"),
        "{err}"
    );
    assert_eq!(
        fs::read_to_string(dir.join("victim")).unwrap(),
        "precious\n"
    );
    assert_eq!(names(&dir), [".result.csv.lock", "victim"]);
}

#[test]
fn a_file_named_like_a_lock_is_kept_and_an_output_at_a_lock_name_refused() {
    let dir = Scratch::new("outputs", "lockname");
    // A user's file of that name: neither truncated nor deleted.
    fs::write(dir.join(".y.csv.lock"), "not bearing's\n").unwrap();
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "y.csv"]);
    let out = bearing_in(&dir, &args);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(
        fs::read_to_string(dir.join(".y.csv.lock")).unwrap(),
        "not bearing's\n"
    );
    // An output that is another output's lock file would be removed at the end.
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "x.csv", "--summary", ".x.csv.lock"]);
    let out = bearing_in(&dir, &args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--summary .x.csv.lock") && err.contains("lock file of --out x.csv"),
        "{err}"
    );
    assert_eq!(names(&dir), [".y.csv.lock"]);
}

#[test]
fn only_this_runs_own_stale_temporaries_of_this_host_are_swept() {
    // Item 2: none of these is a stale temporary of this run's outputs written on
    // this host, so all stay.
    let dir = Scratch::new("outputs", "sweepown");
    let mut child = Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let host = bearing_campaign::io::host_id().expect("a host id on Linux");
    let kept = [
        ".notes.tmp-99999999".to_string(),
        ".draft.tmp-4000000-1".to_string(),
        ".other.lock".to_string(),
        // Earlier versions' names carry no host: the writer may be on another node.
        format!(".run.csv.tmp-{dead}-0"),
        // Another node's (or pid namespace's) writer, whose pid is dead here.
        format!(".run.csv.tmp-0123456789ab-{dead}-0"),
    ];
    for n in &kept {
        fs::write(dir.join(n), "someone's data").unwrap();
    }
    // This host's, of a dead writer: stale, removed.
    let stale = format!(".run.csv.tmp-{host}-{dead}-0");
    fs::write(dir.join(&stale), "half").unwrap();
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "run.csv"]);
    let out = bearing_in(&dir, &args);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut want: Vec<String> = kept.to_vec();
    want.push("run.csv".into());
    want.sort();
    assert_eq!(names(&dir), want);
    for n in &kept {
        assert_eq!(fs::read_to_string(dir.join(n)).unwrap(), "someone's data");
    }
}

#[test]
fn names_that_are_not_utf8_are_written_and_never_hang() {
    // Item 9: both lock names collapsed to one lossy string, and the run waited for
    // itself.
    let dir = Scratch::new("outputs", "bytes");
    fs::create_dir(dir.join("o")).unwrap();
    let mut args = os_args(&["simulate"]);
    args.extend(os_args(&SHORT));
    args.push("--out".into());
    args.push(OsStr::from_bytes(b"o/a\xff.csv").into());
    args.push("--summary".into());
    args.push(OsStr::from_bytes(b"o/a\xfe.csv").into());
    let out = run_within(&dir, &args, Duration::from_secs(60));
    assert!(out.status.success(), "{}", stderr(&out));
    let csv = fs::read(dir.join(OsStr::from_bytes(b"o/a\xff.csv"))).unwrap();
    assert!(csv.starts_with(b"t_s,"));
    let json = fs::read(dir.join(OsStr::from_bytes(b"o/a\xfe.csv"))).unwrap();
    assert!(json.starts_with(b"{"));
    assert_eq!(fs::read_dir(dir.join("o")).unwrap().count(), 2);
}

#[test]
fn a_name_too_long_for_the_file_system_is_refused_before_the_run() {
    // Item 10: the lock name (251 bytes) fits, the temporary does not; found out
    // at the commit, after the whole run, it cost the run.
    let dir = Scratch::new("outputs", "long");
    let long = format!("{}.csv", "n".repeat(241));
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", &long]);
    let out = bearing_in(&dir, &args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("too long") && err.contains("shorten it by"),
        "{err}"
    );
    assert!(!err.contains("solver:"), "the run started: {err}");
    assert!(names(&dir).is_empty(), "{:?}", names(&dir));
}

#[test]
fn a_device_as_out_spawns_no_files_beside_it() {
    // Item 11: the table, provenance and run log are named after OUT; beside a
    // device they would be made in /dev (as root) or refused as unwritable.
    let dir = Scratch::new("outputs", "devout");
    symlink("/dev/null", dir.join("null.csv")).unwrap();
    let sweep = [
        "sweep", "speed", "--from", "100", "--to", "200", "--step", "50",
    ];
    for out in ["/dev/null", "null.csv"] {
        let mut args = sweep.to_vec();
        args.extend(["--out", out]);
        let run = bearing_in(&dir, &args);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{out}: {err}");
        assert!(
            err.contains("--table FILE, --provenance FILE, --run-log FILE"),
            "{out}: {err}"
        );
        // A shard's part file too.
        let mut args = sweep.to_vec();
        args.extend(["--out", out, "--shard", "0/1"]);
        let run = bearing_in(&dir, &args);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{out}: {err}");
        assert!(err.contains("--part FILE"), "{out}: {err}");
    }
    for made in [
        "/dev/null-table.csv",
        "/dev/null.json",
        "/dev/null.run.json",
        "/dev/null.part-0-of-1.json",
    ] {
        assert!(!Path::new(made).exists(), "{made} was made");
    }
    assert_eq!(names(&dir), ["null.csv"]);
    // Named, they are written where the user says.
    let mut args = sweep.to_vec();
    args.extend([
        "--out",
        "null.csv",
        "--table",
        "t.csv",
        "--provenance",
        "/dev/null",
        "--run-log",
        "/dev/null",
    ]);
    let run = bearing_in(&dir, &args);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(names(&dir), ["null.csv", "t.csv"]);
}

#[test]
fn a_read_only_output_is_refused_and_left_as_it_was() {
    // Item 12: as `cp` and `>` would, even for root (judged by the mode bits).
    let dir = Scratch::new("outputs", "readonly");
    fs::write(dir.join("ro.csv"), "kept\n").unwrap();
    fs::set_permissions(
        dir.join("ro.csv"),
        std::os::unix::fs::PermissionsExt::from_mode(0o444),
    )
    .unwrap();
    let mut args = vec!["simulate"];
    args.extend(SHORT);
    args.extend(["--out", "ro.csv"]);
    let out = bearing_in(&dir, &args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(
            "cannot write --out ro.csv: it is read-only (mode 0444); remove it or change its mode"
        ),
        "{err}"
    );
    assert_eq!(fs::read_to_string(dir.join("ro.csv")).unwrap(), "kept\n");
    assert_eq!(names(&dir), ["ro.csv"]);
}

mod names_props {
    use super::*;
    use proptest::prelude::*;

    /// File-name bytes: short or long (about the file system's limit), any byte but
    /// NUL (no argument can hold it) and `/`; some put in a directory that exists
    /// (`o/`) or not (`none/`). Always relative: the run stays in its scratch
    /// directory.
    fn name_bytes() -> impl Strategy<Value = Vec<u8>> {
        let byte = prop_oneof![1u8..=46, 48u8..=255, Just(b'.')];
        let name = prop_oneof![
            proptest::collection::vec(byte.clone(), 1..24),
            proptest::collection::vec(byte, 230..270),
        ];
        (
            name,
            prop_oneof![Just(&b""[..]), Just(&b"o/"[..]), Just(&b"none/"[..])],
        )
            .prop_map(|(n, dir)| [dir, &n[..]].concat())
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

        /// Any bytes for --out and --summary: exit 0 or 2, never a panic or a hang,
        /// and nothing of the run's own (lock, temporary) left behind.
        #[test]
        fn any_output_name_exits_0_or_2(out in name_bytes(), summary in name_bytes()) {
            let dir = Scratch::new("outputs", "names-prop");
            fs::create_dir(dir.join("o")).unwrap();
            let mut args = os_args(&["simulate"]);
            args.extend(os_args(&SHORT));
            for (flag, bytes) in [("--out=", &out), ("--summary=", &summary)] {
                let mut a = OsString::from(flag);
                a.push(OsStr::from_bytes(bytes));
                args.push(a);
            }
            let run = run_within(&dir, &args, Duration::from_secs(60));
            let code = run.status.code();
            prop_assert!(code == Some(0) || code == Some(2), "{:?}: {}", code, stderr(&run));
            let left: Vec<String> = names(&dir)
                .into_iter()
                .chain(names(&dir.join("o")))
                .filter(|n| n.contains(".tmp-") || n.ends_with(".lock"))
                .collect();
            prop_assert!(left.is_empty(), "{:?}", left);
        }
    }
}
