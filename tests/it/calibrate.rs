//! `bearing calibrate` through the real binary, on a few cheap claims (point runs
//! only, a fraction of a second per evaluation): the result is byte-identical at 1 and
//! 2 threads; a search interrupted and resumed ends byte for byte where an
//! uninterrupted one does; bad input exits 2, names the problem and leaves DIR alone.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const ONLY: &str = "fig06-vc-strongest,fig06-no-fr,fig07-fr-appears,fig05-900-periodic";
const FREE: &str = "damping_ns_per_m=log:100..600,eccentricity_um=2..30";

fn bearing(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bearing"))
        .args(args)
        .output()
        .expect("run bearing")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bd-cal-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Every file of DIR with its bytes.
fn contents(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .map(|rd| {
            rd.map(|e| {
                let e = e.unwrap();
                (
                    e.file_name().to_string_lossy().into_owned(),
                    std::fs::read(e.path()).unwrap(),
                )
            })
            .collect()
        })
        .unwrap_or_default()
}

/// A small search into `dir` with extra arguments; must succeed.
fn search(dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "calibrate",
        "--free",
        FREE,
        "--only",
        ONLY,
        "--budget",
        "14",
        "--design",
        "4",
        "--seed",
        "3",
        // CMA-ES evaluates a generation in parallel and in any order: the hardest case
        // for thread-independence and resuming.
        "--method",
        "cmaes",
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = bearing(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn one_and_two_threads_give_the_same_bytes() {
    let (a, b) = (scratch("t1"), scratch("t2"));
    search(&a, &["--threads", "1"]);
    search(&b, &["--threads", "2"]);
    let (ca, cb) = (contents(&a), contents(&b));
    for f in [
        "evaluations.csv",
        "best.toml",
        "pareto.csv",
        "conflicts.csv",
        "groups.csv",
        "search.json",
        "checkpoint.log",
    ] {
        assert!(ca.contains_key(f), "{f} missing");
    }
    assert_eq!(ca.keys().collect::<Vec<_>>(), cb.keys().collect::<Vec<_>>());
    for (name, bytes) in &ca {
        assert!(bytes == &cb[name], "{name} differs between 1 and 2 threads");
    }
    // 14 evaluations: 4 design, 2 CMA-ES generations of 4 + 3 ln 2 = 6, and none left.
    let csv = String::from_utf8_lossy(&ca["evaluations.csv"]).into_owned();
    assert_eq!(csv.lines().count(), 1 + 14, "{csv}");
    assert_eq!(csv.lines().filter(|l| l.contains(",design,")).count(), 4);
    let conflicts = String::from_utf8_lossy(&ca["conflicts.csv"]).into_owned();
    assert_eq!(conflicts.lines().count(), 1 + 4, "a row per claim");
    for d in [a, b] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn a_resumed_search_ends_where_an_uninterrupted_one_does() {
    let (whole, cut) = (scratch("whole"), scratch("cut"));
    search(&whole, &[]);
    let out = search(&cut, &["--stop-after", "7"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--resume"), "{err}");
    assert!(
        !cut.join("evaluations.csv").exists(),
        "outputs only at the end"
    );
    let logged = std::fs::read_to_string(cut.join("checkpoint.log")).unwrap();
    assert_eq!(
        logged.lines().count(),
        7,
        "every evaluation is logged at once"
    );
    // A second interruption, then the end.
    search(&cut, &["--resume", "--stop-after", "3"]);
    search(&cut, &["--resume"]);
    let (cw, cc) = (contents(&whole), contents(&cut));
    assert_eq!(cw.keys().collect::<Vec<_>>(), cc.keys().collect::<Vec<_>>());
    for (name, bytes) in &cw {
        assert!(bytes == &cc[name], "{name} differs after resuming");
    }
    for d in [whole, cut] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

/// `bearing calibrate ARGS --out DIR`: exit 2, every needle in stderr, DIR as before.
fn refused(dir: &Path, args: &[&str], needles: &[&str]) {
    let before = contents(dir);
    let mut all = vec!["calibrate", "--out", dir.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = bearing(&all);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
    assert!(contents(dir) == before, "{args:?}: DIR changed");
}

#[test]
fn bad_input_is_named_and_leaves_the_directory_alone() {
    let dir = scratch("bad");
    let base = ["--budget", "10", "--seed", "1"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut v: Vec<&str> = base.to_vec();
        v.extend_from_slice(extra);
        v
    };
    refused(
        &dir,
        &with(&["--free", FREE, "--only", "fig06-vc-strongest,nosuch-claim"]),
        &["nosuch-claim", "not known"],
    );
    refused(
        &dir,
        &with(&["--free", ""]),
        &["--free", "no free parameter"],
    );
    refused(
        &dir,
        &with(&["--free", "gap_um=20..10"]),
        &["gap_um=20..10", "below HI"],
    );
    refused(
        &dir,
        &with(&["--free", "gap_mm=1..2"]),
        &["gap_mm", "not a parameter"],
    );
    refused(
        &dir,
        &with(&["--free", "speed_rpm=100..900"]),
        &["speed_rpm", "every claims run"],
    );
    refused(
        &dir,
        &with(&["--free", "mass_kg=0..2"]),
        &["mass_kg", "0.001"],
    );
    refused(
        &dir,
        &["--free", FREE, "--budget", "0", "--seed", "1"],
        &["--budget = 0"],
    );
    refused(
        &dir,
        &with(&["--free", FREE, "--reading", "regime=strict|fuzzy"]),
        &["regime=strict|fuzzy", "fuzzy"],
    );
    refused(
        &dir,
        &with(&["--free", FREE, "--profile", "fast"]),
        &["fast", "quick", "paper"],
    );
    refused(
        &dir,
        &with(&["--free", FREE, "--resume"]),
        &["holds no search"],
    );
    assert!(!dir.exists() || contents(&dir).is_empty());
    // A finished search, then a different one into the same DIR.
    search(&dir, &[]);
    let common = [
        "--only", ONLY, "--design", "4", "--budget", "14", "--method", "cmaes",
    ];
    let mut other_seed: Vec<&str> = common.to_vec();
    other_seed.extend_from_slice(&["--free", FREE, "--seed", "4", "--resume"]);
    refused(&dir, &other_seed, &["different search", "seed"]);
    let mut other_free: Vec<&str> = common.to_vec();
    other_free.extend_from_slice(&[
        "--free",
        "damping_ns_per_m=log:100..700,eccentricity_um=2..30",
        "--seed",
        "3",
        "--resume",
    ]);
    refused(&dir, &other_free, &["different search", "space"]);
    let mut again: Vec<&str> = common.to_vec();
    again.extend_from_slice(&["--free", FREE, "--seed", "3"]);
    refused(&dir, &again, &["already holds a search", "--resume"]);
    std::fs::remove_dir_all(dir).unwrap();
}

/// A design that spends the whole budget (or all but less than Nelder-Mead's first
/// simplex) is a finished search: no panic in the refinement (argmin's Nelder-Mead
/// unwraps the costs of its initial simplex), and a resumed finished search says so.
#[test]
fn a_design_that_spends_the_budget_is_a_finished_search() {
    for (budget, design) in [("4", "4"), ("1", "1"), ("3", "2")] {
        let dir = scratch(&format!("spent-{budget}-{design}"));
        let args = |resume: bool| {
            let mut a = vec![
                "calibrate",
                "--free",
                "gap_um=5..15",
                "--budget",
                budget,
                "--design",
                design,
                "--seed",
                "1",
                "--only",
                "fig05-900-periodic",
                "--out",
                dir.to_str().unwrap(),
            ];
            if resume {
                a.push("--resume");
            }
            a
        };
        let out = bearing(&args(false));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "budget {budget}: {err}");
        let log = std::fs::read_to_string(dir.join("checkpoint.log")).unwrap();
        assert_eq!(
            log.lines().count(),
            budget.parse::<usize>().unwrap(),
            "{log}"
        );
        let first = contents(&dir);
        let out = bearing(&args(true));
        let said = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{said}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(said.contains("already finished"), "{said}");
        assert_eq!(
            contents(&dir),
            first,
            "a resumed finished search changes nothing"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
