//! `bearing calibrate` through the real binary, on a few cheap claims (point runs
//! only, a fraction of a second per evaluation): the result is byte-identical at 1 and
//! 2 threads; a search interrupted and resumed ends byte for byte where an
//! uninterrupted one does; bad input exits 2, names the problem and leaves DIR alone.
//! With a cheap sweep beside the points (two stages, so that a set can be pruned):
//! pruning changes neither the sets searched, nor the best, nor the ranking of the
//! sets evaluated whole; a pruned set says so; a pruned search resumes exactly.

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
    // CMA-ES (every set whole), then the Sobol sequence continued with sets pruned
    // against the incumbent before and after each interruption.
    for (name, run) in [
        ("cmaes", search as fn(&Path, &[&str]) -> Output),
        ("pruned", pruning_search_sobol),
    ] {
        let (whole, cut) = (
            scratch(&format!("whole-{name}")),
            scratch(&format!("cut-{name}")),
        );
        run(&whole, &[]);
        let out = run(&cut, &["--stop-after", "7"]);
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
        run(&cut, &["--resume", "--stop-after", "5"]);
        let logged = std::fs::read_to_string(cut.join("checkpoint.log")).unwrap();
        let pruned_before = logged.lines().filter(|l| is_pruned_line(l)).count();
        run(&cut, &["--resume"]);
        let (cw, cc) = (contents(&whole), contents(&cut));
        assert_eq!(cw.keys().collect::<Vec<_>>(), cc.keys().collect::<Vec<_>>());
        for (file, bytes) in &cw {
            assert!(bytes == &cc[file], "{name}: {file} differs after resuming");
        }
        if name == "pruned" {
            let log = String::from_utf8_lossy(&cw["checkpoint.log"]).into_owned();
            let pruned = log.lines().filter(|l| is_pruned_line(l)).count();
            assert!(
                pruned > 0,
                "the search pruned nothing: the case tests nothing"
            );
            assert!(
                pruned_before > 0,
                "no pruned set before the second interruption"
            );
        }
        for d in [whole, cut] {
            std::fs::remove_dir_all(d).unwrap();
        }
    }
}

/// Point claims and one cheap sweep (the mass sweep of Fig. 13): two stages.
const STAGED: &str =
    "fig06-vc-strongest,fig06-no-fr,fig07-fr-appears,fig10-vc-not-dominant,fig13-few-stable-windows";

/// A small search of the STAGED claims with `method` and `seed`; must succeed.
fn pruning_search(dir: &Path, method: &str, seed: &str, extra: &[&str]) -> Output {
    let mut args = vec![
        "calibrate",
        "--free",
        FREE,
        "--only",
        STAGED,
        "--budget",
        "16",
        "--design",
        "4",
        "--seed",
        seed,
        "--method",
        method,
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

/// The Sobol sequence continued, its refinement batches in order (one thread, so
/// that which sets an interruption leaves done is known).
fn pruning_search_sobol(dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["--threads", "1"];
    args.extend_from_slice(extra);
    pruning_search(dir, "sobol", "3", &args)
}

/// A checkpoint line with a claim the evaluation did not judge.
fn is_pruned_line(line: &str) -> bool {
    line.split('|')
        .nth(1)
        .is_some_and(|c| c.split(' ').any(|x| x == "-"))
}

/// One row of evaluations.csv: its cells.
fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn pruning_changes_neither_the_sets_searched_nor_the_best_nor_the_ranking() {
    // Seeds where each method prunes at least one set (Nelder-Mead, which compares
    // a point with a vertex near the best, seldom does).
    for (method, seed) in [("sobol", "3"), ("nelder-mead", "2")] {
        let (on, off) = (
            scratch(&format!("prune-{method}")),
            scratch(&format!("noprune-{method}")),
        );
        let said = pruning_search(&on, method, seed, &[]);
        pruning_search(&off, method, seed, &["--no-prune"]);
        let (con, coff) = (contents(&on), contents(&off));
        let text =
            |c: &BTreeMap<String, Vec<u8>>, f: &str| String::from_utf8_lossy(&c[f]).into_owned();
        let (a, b) = (
            rows(&text(&con, "evaluations.csv")),
            rows(&text(&coff, "evaluations.csv")),
        );
        let header = &a[0];
        assert_eq!(header, &b[0]);
        let col = |name: &str| header.iter().position(|h| h == name).unwrap();
        let (pruned, failed, distance) = (col("pruned"), col("failed"), col("distance"));
        assert_eq!(a.len(), b.len(), "{method}: as many sets");
        let mut whole = vec![];
        let mut n_pruned = 0;
        for (ra, rb) in a[1..].iter().zip(&b[1..]) {
            // The same set at the same place: index, phase and free values.
            assert_eq!(ra[..2], rb[..2], "{method}");
            assert_eq!(ra[3..5], rb[3..5], "{method}: another set at {}", ra[0]);
            assert_eq!(rb[pruned], "0", "--no-prune prunes nothing");
            if ra[pruned] == "1" {
                n_pruned += 1;
                assert_eq!(ra[1], "refine", "{method}: the design is never pruned");
                // What it judged, it judged as the whole evaluation did; it has failed
                // more claims than... at least one more than the best set.
                for (i, (x, y)) in ra.iter().zip(rb).enumerate().skip(distance + 1) {
                    assert!(x.is_empty() || x == y, "{method}: set {} cell {i}", ra[0]);
                }
                assert!(ra.iter().skip(distance + 1).any(String::is_empty));
                let (fa, fb): (usize, usize) =
                    (ra[failed].parse().unwrap(), rb[failed].parse().unwrap());
                assert!(
                    fa <= fb,
                    "{method}: a pruned set's failed claims are a lower bound"
                );
            } else {
                assert_eq!(ra, rb, "{method}: a set evaluated whole differs");
                whole.push(ra.clone());
            }
        }
        // The ranking of the sets evaluated whole (failed, distance, index) is the
        // one the unpruned search gives them, and the best is the same set.
        let rank = |rows: &mut Vec<Vec<String>>| {
            rows.sort_by(|x, y| {
                let key = |r: &Vec<String>| {
                    (
                        r[failed].parse::<usize>().unwrap(),
                        r[distance].parse::<f64>().unwrap(),
                        r[0].parse::<usize>().unwrap(),
                    )
                };
                let (kx, ky) = (key(x), key(y));
                kx.0.cmp(&ky.0)
                    .then(kx.1.total_cmp(&ky.1))
                    .then(kx.2.cmp(&ky.2))
            });
            rows.iter().map(|r| r[0].clone()).collect::<Vec<_>>()
        };
        let ranked_on = rank(&mut whole);
        let mut all_off: Vec<Vec<String>> = b[1..].to_vec();
        let ranked_off: Vec<String> = rank(&mut all_off)
            .into_iter()
            .filter(|i| ranked_on.contains(i))
            .collect();
        assert_eq!(
            ranked_on, ranked_off,
            "{method}: the ranking of the sets evaluated whole"
        );
        assert_eq!(
            text(&con, "best.toml"),
            text(&coff, "best.toml"),
            "{method}: the best set"
        );
        let json =
            |c| -> serde_json::Value { serde_json::from_str(&text(c, "search.json")).unwrap() };
        let (ja, jb) = (json(&con), json(&coff));
        assert_eq!(ja["result"]["best"], jb["result"]["best"]);
        // A pruned set is recorded as pruned: in the CSV, the checkpoint, the JSON and
        // the report.
        let log = text(&con, "checkpoint.log");
        assert_eq!(log.lines().filter(|l| is_pruned_line(l)).count(), n_pruned);
        assert_eq!(ja["result"]["pruned"], n_pruned);
        assert_eq!(jb["result"]["pruned"], 0);
        let err = String::from_utf8_lossy(&said.stderr);
        assert!(
            err.contains(&format!("{n_pruned} of {} evaluations pruned", a.len() - 1)),
            "{err}"
        );
        assert!(
            n_pruned > 0,
            "{method}: nothing was pruned: the case tests nothing"
        );
        for d in [on, off] {
            std::fs::remove_dir_all(d).unwrap();
        }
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

/// The committed 12-dimension search (`paper/calibration2`: 256 design points, then
/// 128 evaluations of argmin's Nelder-Mead, as the search ran it then) replayed from
/// its checkpoint: the Nelder-Mead of the search now (`nelder_mead_core`, which
/// prunes) asks for exactly the points the committed search evaluated, in its order.
#[test]
fn nelder_mead_retraces_the_committed_search() {
    use bearing_paper::calibrate::evaluator::{read_checkpoint, Need, Scored};
    use bearing_paper::calibrate::methods::{nelder_mead_core, reflect};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("paper/calibration2");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("search.json")).unwrap()).unwrap();
    let s = &json["search"];
    assert_eq!(s["method"], "nelder-mead");
    let dims = s["space"]["dims"].as_array().unwrap().len();
    let claims = s["claims"].as_array().unwrap().len();
    let design = s["design"].as_u64().unwrap() as usize;
    let budget = s["budget"].as_u64().unwrap() as usize;
    let records = read_checkpoint(&dir.join("checkpoint.log"), dims, claims).unwrap();
    assert_eq!(records.len(), budget);
    let bits = |u: &[f64]| u.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    // The start: the best design point (the first of the best).
    let start = records[..design]
        .iter()
        .min_by(|a, b| a.score().total_cmp(&b.score()))
        .unwrap()
        .u
        .clone();
    let mut simplex = vec![start.clone()];
    for d in 0..dims {
        let mut v = start.clone();
        v[d] = if v[d] > 0.5 { v[d] - 0.2 } else { v[d] + 0.2 };
        simplex.push(v);
    }
    let mut asked: Vec<Vec<u64>> = vec![];
    let mut seen: Vec<Vec<u64>> = records[..design].iter().map(|r| bits(&r.u)).collect();
    let mut cost = |x: &[f64], _: Need| -> Option<Scored> {
        if seen.len() == budget {
            return None;
        }
        let u: Vec<f64> = x.iter().map(|v| reflect(*v)).collect();
        let r = records.iter().find(|r| bits(&r.u) == bits(&u))?;
        if !seen.contains(&bits(&u)) {
            seen.push(bits(&u));
            asked.push(bits(&u));
        }
        Some(Scored {
            score: r.score(),
            failed: r.failed(),
            pruned: false,
        })
    };
    nelder_mead_core(simplex, 10 * budget as u64, &mut cost);
    let committed: Vec<Vec<u64>> = records[design..].iter().map(|r| bits(&r.u)).collect();
    assert_eq!(
        asked.len(),
        committed.len(),
        "the replay left the committed points"
    );
    assert!(
        asked == committed,
        "the points differ from the committed search's"
    );
}

/// A search of the cheap claims of `claims::LANES_CLAIMS` (a sweep of 16 blocks
/// and a point), two free parameters: a design of 3 and one set of the Sobol
/// sequence continued (the refinement, where pruning applies).
fn lanes_search() -> (
    bearing_paper::calibrate::Search,
    bearing_paper::claims::ClaimSet,
) {
    use bearing_paper::calibrate::{methods::Method, space::Space, Search};
    use bearing_paper::claims::{ClaimSet, Profile};
    let set = ClaimSet::parse(super::claims::LANES_CLAIMS, "test").unwrap();
    let params = bearing_core::config::Params::paper();
    let free: Vec<String> = FREE.split(',').map(str::to_string).collect();
    let space = Space::parse(&free, &[], &params, &set).unwrap();
    let search = Search {
        space,
        claims: set.claims.iter().map(|c| c.id.clone()).collect(),
        seed: 3,
        budget: 4,
        design: 3,
        method: Method::Sobol,
        profile: Profile::Quick,
        params,
    };
    (search, set)
}

#[test]
fn searches_and_design_shards_are_the_same_bits_at_any_lanes_and_threads() {
    use bearing_paper::calibrate::{self, shard, Effort};
    let (search, set) = lanes_search();
    let dir = crate::util::Scratch::new("cal", "lanes");
    // The checkpoint's lines (every claim's distance and value, bit for bit) of the
    // search run at `threads` and `lanes`.
    let at = |threads: usize, lanes: usize| -> String {
        let out = dir.join(format!("t{threads}-l{lanes}"));
        let effort = Effort { prune: true, lanes };
        let f = crate::util::on_threads(threads, || {
            calibrate::run(&out, &search, &set, vec![], effort, None, &|_, _| {})
        })
        .unwrap();
        assert_eq!(f.fresh, 4);
        calibrate::evaluator::canonical_checkpoint(&f.entries)
    };
    let want = at(1, 1);
    assert_eq!(want.lines().count(), 4, "{want}");
    for threads in [1, 2] {
        for lanes in [1, 4, 8] {
            assert!(
                at(threads, lanes) == want,
                "{threads} threads, {lanes} lanes"
            );
        }
    }
    // The design in two shards at 8 lanes: each piece's checkpoint line is the
    // whole search's.
    let design: Vec<&str> = want.lines().take(3).collect();
    for units in [&[0, 2][..], &[1]] {
        for piece in shard::design_pieces(&search, &set, 8, units, &|_, _| {}) {
            assert_eq!(
                piece.texts[1].trim_end(),
                design[piece.unit],
                "unit {}",
                piece.unit
            );
        }
    }
}
