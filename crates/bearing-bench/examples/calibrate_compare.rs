//! The measured comparison of refinement methods behind `bearing calibrate` (see
//! paper/CALIBRATION.md): for each seed one Sobol design, then each method with the
//! same budget from that design; best score after every evaluation.
//! `cargo run --release -p bearing-bench --example calibrate_compare -- DESIGN REFINE SEED...`

use bearing_core::config::Params;
use bearing_paper::calibrate::{self, evaluator, methods::Method, space::Space, Search};
use bearing_paper::claims::{ClaimSet, Profile};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let design: usize = args[0].parse().unwrap();
    let refine: usize = args[1].parse().unwrap();
    let seeds: Vec<u32> = args[2..].iter().map(|s| s.parse().unwrap()).collect();
    let params = Params::paper();
    let set = ClaimSet::embedded();
    let free: Vec<String> = [
        "damping_ns_per_m=log:100..600",
        "eccentricity_um=2..30",
        "hertz_constant=log:5e9..2e10",
    ]
    .iter()
    .map(std::string::ToString::to_string)
    .collect();
    let space = Space::parse(&free, &[], &params, &set).unwrap();
    let root = std::env::temp_dir().join("bd-calibrate-compare");
    for seed in seeds {
        let search = |method, budget| Search {
            space: space.clone(),
            claims: set.claims.iter().map(|c| c.id.clone()).collect(),
            seed,
            budget,
            design,
            method,
            profile: Profile::Quick,
            params: params.clone(),
        };
        let dir = root.join(format!("design-{seed}"));
        let _ = std::fs::remove_dir_all(&dir);
        let t = std::time::Instant::now();
        let d = calibrate::run(
            &dir,
            &search(Method::Sobol, design),
            &set,
            vec![],
            calibrate::Effort::default(),
            None,
            &|_, _| {},
        )
        .unwrap();
        eprintln!(
            "seed {seed}: design of {design} in {:.0} s",
            t.elapsed().as_secs_f64()
        );
        let known: Vec<evaluator::Record> = d.entries.iter().map(|e| e.record.clone()).collect();
        for method in Method::ALL {
            let dir = root.join(format!("{}-{seed}", method.name()));
            let _ = std::fs::remove_dir_all(&dir);
            let t = std::time::Instant::now();
            let f = calibrate::run(
                &dir,
                &search(method, design + refine),
                &set,
                known.clone(),
                calibrate::Effort::default(),
                None,
                &|_, _| {},
            )
            .unwrap();
            // Best (failed, distance) after each evaluation of the refinement.
            let mut best: Option<(usize, f64)> = None;
            let mut trace = vec![];
            for e in &f.entries {
                let r = e.record.rank();
                if best.is_none_or(|(bf, bd)| r.0 < bf || (r.0 == bf && r.1 < bd)) {
                    best = Some(r);
                }
                trace.push(best.unwrap());
            }
            let at = |n: usize| trace.get(n - 1).or(trace.last()).copied().unwrap();
            let marks: Vec<String> = [
                design,
                design + refine / 4,
                design + refine / 2,
                design + refine,
            ]
            .iter()
            .map(|&n| {
                let (f, d) = at(n);
                format!("{n}: {f} / {d:.2}")
            })
            .collect();
            println!(
                "seed {seed} {:<12} {} evaluations, {:.0} s: {}",
                method.name(),
                f.entries.len(),
                t.elapsed().as_secs_f64(),
                marks.join(" | ")
            );
        }
    }
}
