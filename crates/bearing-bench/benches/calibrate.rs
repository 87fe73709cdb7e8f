//! Calibration throughput (issue 20), run with `cargo bench -p bearing-bench --bench
//! calibrate`: sets evaluated per hour at the quick profile, every claim of
//! `paper/claims.toml`, in each phase of a search:
//!
//! - the design: the first `DESIGN` Sobol points of the three-parameter problem of the
//!   measured comparison of methods (`paper/CALIBRATION.md`), evaluated whole and in
//!   parallel (pruning never applies there; timed with it on and off all the same,
//!   as a check);
//! - the refinement, `REFINE` evaluations after a design of `KNOWN` points of that
//!   problem (evaluated once, before the timing, and answered from its records as a
//!   resumed search answers them), by Nelder-Mead (the default method; its first
//!   `free + 1` are its simplex, evaluated whole) and by the Sobol sequence continued.
//!   (The Sobol sequence continued from `paper/calibration2/`'s committed design, a
//!   long search's incumbent, would prune more, but sets of its 12-dimension space
//!   cost tens of seconds each: the replay below says what pruning leaves there.)
//!
//! Each with pruning and with `--no-prune`: the search visits the same sets either
//! way, so the two are the same work but for the claims pruning leaves out.
//!
//! Each is run `RUNS` times, alternating the modes, and reported as min / median /
//! max of sets per hour of wall time, with the CPU seconds per set (user + system,
//! from /proc/self/stat: on a machine shared with other work the wall time says
//! little, the CPU time is what a set costs) and the load average before and after.
//! A search is seconds long, so criterion's repetitions would add nothing but minutes.
//!
//! Then, without integrating anything, how much pruning would leave out of a long
//! search: the committed `paper/calibration2` (256 design points, 128 of Nelder-Mead)
//! replayed from its checkpoint, each set's claims taken stage by stage as the
//! search now takes them (stages and their costs in estimated solver steps at the
//! paper's parameter set). For the refinement: the sets Nelder-Mead's rule prunes
//! and the share of the cost they leave, and, for comparison, what stopping at the
//! incumbent would leave (a rule that would change the search's path); for the
//! design taken in order as if it were the Sobol sequence continued, what stopping at
//! the incumbent (the rule of that method) leaves.

use bearing_core::config::Params;
use bearing_paper::calibrate::evaluator::{read_checkpoint, Need, Record, Scored};
use bearing_paper::calibrate::methods::{nelder_mead_core, reflect};
use bearing_paper::calibrate::{self, methods::Method, space::Space, Search};
use bearing_paper::claims::{self, ClaimSet, Profile};
use std::collections::HashSet;
use std::time::Instant;

const DESIGN: usize = 2;
const KNOWN: usize = 16;
const REFINE: usize = 6;
const RUNS: usize = 5;
const SEED: u32 = 1;

/// CPU seconds (user + system) this process has used ([`bearing_bench::cpu_s`]).
fn cpu_s() -> f64 {
    bearing_bench::cpu_s().0
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "?".into())
}

/// One timed search: (sets per hour of wall, CPU seconds per set, sets pruned).
fn timed(
    search: &Search,
    set: &ClaimSet,
    known: &[Record],
    prune: bool,
    dir: &std::path::Path,
) -> ((f64, f64, usize), Vec<Record>) {
    let _ = std::fs::remove_dir_all(dir);
    let (t, c) = (Instant::now(), cpu_s());
    let f = calibrate::run(
        dir,
        search,
        set,
        known.to_vec(),
        calibrate::Effort {
            prune,
            ..calibrate::Effort::default()
        },
        None,
        &|_, _| {},
    )
    .unwrap();
    let (wall, cpu) = (t.elapsed().as_secs_f64(), cpu_s() - c);
    eprintln!(
        "  ({} {}: {} sets in {wall:.1} s)",
        search.method.name(),
        if prune { "pruning" } else { "whole" },
        f.fresh
    );
    let _ = std::fs::remove_dir_all(dir);
    assert!(!f.interrupted);
    let n = f.fresh as f64;
    let pruned = f.entries.iter().filter(|e| e.record.pruned()).count();
    let records = f.entries.into_iter().map(|e| e.record).collect();
    ((3600.0 * n / wall, cpu / n, pruned), records)
}

/// The records as checkpoint lines (bit for bit, NaN included).
fn lines(records: &[Record]) -> Vec<String> {
    records.iter().map(Record::to_line).collect()
}

fn summary(name: &str, runs: &[(f64, f64, usize)]) {
    let mut rate: Vec<f64> = runs.iter().map(|r| r.0).collect();
    let mut cpu: Vec<f64> = runs.iter().map(|r| r.1).collect();
    rate.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    let mid = rate.len() / 2;
    println!(
        "  {name:<22} sets/hour min {:6.0}  median {:6.0}  max {:6.0}   CPU s/set min {:.2} median {:.2} max {:.2}   pruned {}",
        rate[0],
        rate[mid],
        rate[rate.len() - 1],
        cpu[0],
        cpu[mid],
        cpu[cpu.len() - 1],
        runs[0].2
    );
}

/// `paper/calibration2/`: its search.json and its checkpoint's records.
fn calibration2() -> (serde_json::Value, Vec<Record>) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../paper/calibration2");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("search.json")).unwrap()).unwrap();
    let s = &json["search"];
    let dims = s["space"]["dims"].as_array().unwrap().len();
    let claims = s["claims"].as_array().unwrap().len();
    let records = read_checkpoint(&dir.join("checkpoint.log"), dims, claims).unwrap();
    (json, records)
}

fn main() {
    let params = Params::paper();
    let set = ClaimSet::embedded();
    let strings = |v: &[&str]| -> Vec<String> { v.iter().map(|x| (*x).to_string()).collect() };
    let small = Space::parse(
        &strings(&[
            "damping_ns_per_m=log:100..600",
            "eccentricity_um=2..30",
            "hertz_constant=log:5e9..2e10",
        ]),
        &[],
        &params,
        &set,
    )
    .unwrap();
    let (json, committed) = calibration2();
    let search = |space: &Space, method, design, budget| Search {
        space: space.clone(),
        claims: set.claims.iter().map(|c| c.id.clone()).collect(),
        seed: SEED,
        budget,
        design,
        method,
        profile: Profile::Quick,
        params: params.clone(),
    };
    let root = std::env::temp_dir().join(format!("bd-bench-calibrate-{}", std::process::id()));
    println!(
        "calibration throughput, quick profile, {} claims, {} threads; load average before: {}",
        set.claims.len(),
        rayon::current_num_threads(),
        load()
    );
    let design = search(&small, Method::Sobol, DESIGN, DESIGN);
    let (_, known) = timed(
        &search(&small, Method::Sobol, KNOWN, KNOWN),
        &set,
        &[],
        true,
        &root.join("known"),
    );
    let refines = [
        (
            "Nelder-Mead",
            search(&small, Method::NelderMead, KNOWN, KNOWN + REFINE),
        ),
        (
            "Sobol continued",
            search(&small, Method::Sobol, KNOWN, KNOWN + REFINE),
        ),
    ];
    // [mode]: 0 with pruning, 1 without.
    let mut design_runs = [vec![], vec![]];
    let mut refine_runs = [[vec![], vec![]], [vec![], vec![]]];
    let mut refined: [[Option<Vec<Record>>; 2]; 2] = Default::default();
    for run in 0..RUNS {
        // Alternate which mode goes first.
        for m in [run % 2, 1 - run % 2] {
            let prune = m == 0;
            let (d, _) = timed(&design, &set, &[], prune, &root.join("design"));
            design_runs[m].push(d);
            for (k, (_, refine)) in refines.iter().enumerate() {
                let (r, records) = timed(refine, &set, &known, prune, &root.join("refine"));
                refine_runs[k][m].push(r);
                // Every run of a mode gives the same records (the search is
                // deterministic).
                match &refined[k][m] {
                    Some(before) => {
                        assert!(lines(before) == lines(&records), "a run gave other records");
                    }
                    None => refined[k][m] = Some(records),
                }
            }
        }
    }
    println!("design, {DESIGN} sets per run, 3 free, {RUNS} runs per mode:");
    summary("pruning on", &design_runs[0]);
    summary("pruning off", &design_runs[1]);
    for (k, (name, _)) in refines.iter().enumerate() {
        // The same search either way: the sets evaluated whole with pruning are the
        // no-prune search's records of those sets.
        let with = refined[k][0].as_ref().unwrap();
        let without = refined[k][1].as_ref().unwrap();
        assert_eq!(with.len(), without.len());
        for (a, b) in with.iter().zip(without) {
            assert_eq!(a.u, b.u, "pruning changed the search");
            if !a.pruned() {
                assert_eq!(a.to_line(), b.to_line(), "a set evaluated whole differs");
            }
        }
        println!("refinement ({name}), {REFINE} sets after {KNOWN}, 3 free, {RUNS} runs per mode:");
        summary("pruning on", &refine_runs[k][0]);
        summary("pruning off (--no-prune)", &refine_runs[k][1]);
    }
    println!("load average after: {}", load());
    replay(&json, &committed);
}

/// The committed search replayed (see the module docs).
fn replay(json: &serde_json::Value, records: &[Record]) {
    let s = &json["search"];
    let dims = s["space"]["dims"].as_array().unwrap().len();
    let design = s["design"].as_u64().unwrap() as usize;
    let budget = s["budget"].as_u64().unwrap() as usize;
    // The search ran before Fig. 3's second speed moved from 2970 to 2940 rpm.
    let ids: Vec<String> = s["claims"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap().replace("2970", "2940"))
        .collect();
    let set = ClaimSet::embedded().select(&ids).unwrap();
    let params = Params::paper();
    let stages = claims::stages(&set, &params, Profile::Quick).unwrap();
    let cost: Vec<f64> = stages
        .iter()
        .map(|st| {
            st.iter()
                .map(|r| {
                    set.run_spec(r, Profile::Quick)
                        .unwrap()
                        .estimated_steps(r, &params)
                })
                .sum()
        })
        .collect();
    let total: f64 = cost.iter().sum();
    let stage_of: Vec<usize> = set
        .claims
        .iter()
        .map(|c| {
            c.check
                .runs(&c.run)
                .iter()
                .map(|r| {
                    stages
                        .iter()
                        .position(|s| s.contains(&r.to_string()))
                        .unwrap()
                })
                .max()
                .unwrap()
        })
        .collect();
    println!(
        "replay of paper/calibration2 ({} claims; stages, share of the estimated steps: {}):",
        ids.len(),
        stages
            .iter()
            .zip(&cost)
            .map(|(s, c)| format!(
                "{} {:.0} %",
                if s.len() > 1 {
                    format!("{} runs", s.len())
                } else {
                    s[0].clone()
                },
                100.0 * c / total
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
    // The share of a set's cost an evaluation that stops as `need` says spends.
    let spent = |r: &Record, need: Need| -> f64 {
        let (mut failed, mut spent) = (0, 0.0);
        for (k, c) in cost.iter().enumerate() {
            spent += c;
            failed += (0..ids.len())
                .filter(|&i| stage_of[i] == k && r.claims[i].is_some_and(|c| !c.pass))
                .count();
            if k + 1 < cost.len() && need.stops(failed) {
                return spent / total;
            }
        }
        1.0
    };
    let report = |what: &str, shares: &[f64]| {
        let pruned = shares.iter().filter(|&&x| x < 1.0).count();
        let mean = shares.iter().sum::<f64>() / shares.len() as f64;
        println!(
            "  {what:<58} {pruned:>3} of {} sets pruned, {:.0} % of the cost spent ({:.2}x the sets per hour)",
            shares.len(),
            100.0 * mean,
            1.0 / mean
        );
    };
    // The design as if it were the Sobol sequence continued: each set against the
    // best before it.
    let mut best: Option<usize> = None;
    let mut shares = vec![];
    for r in &records[..design] {
        shares.push(best.map_or(1.0, |b| spent(r, Need::Outrank { failed: b })));
        best = Some(best.map_or(r.failed(), |b| b.min(r.failed())));
    }
    report(
        "design as the Sobol sequence continued (incumbent)",
        &shares,
    );
    // Nelder-Mead as the search runs it, answered from the checkpoint.
    let bits = |u: &[f64]| u.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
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
    let mut seen: HashSet<Vec<u64>> = records[..design].iter().map(|r| bits(&r.u)).collect();
    let mut incumbent = records[..design].iter().map(Record::failed).min().unwrap();
    let (mut rule, mut at_incumbent) = (vec![], vec![]);
    let mut cost_fn = |x: &[f64], need: Need| -> Option<Scored> {
        if seen.len() == budget {
            return None;
        }
        let u: Vec<f64> = x.iter().map(|v| reflect(*v)).collect();
        let r = records.iter().find(|r| bits(&r.u) == bits(&u))?;
        if seen.insert(bits(&u)) {
            rule.push(spent(r, need));
            at_incumbent.push(spent(r, Need::Outrank { failed: incumbent }));
            incumbent = incumbent.min(r.failed());
        }
        Some(Scored {
            score: r.score(),
            failed: r.failed(),
            pruned: false,
        })
    };
    nelder_mead_core(simplex, 10 * budget as u64, &mut cost_fn);
    assert_eq!(
        rule.len(),
        budget - design,
        "the replay left the committed search"
    );
    report("refinement, Nelder-Mead's rule (the search's)", &rule);
    report(
        "refinement, stopping at the incumbent (changes the path)",
        &at_incumbent,
    );
}
