//! Speed goals of the claims evaluation (issue 10), run with `cargo bench -p bearing-bench --bench
//! claims`: one evaluation of every claim of `paper/claims.toml` with the paper's
//! parameter set, at the quick profile (goal ≤ 3 s wall on 2 cores; the calibration
//! search runs this once per candidate) and at the paper profile (goal ≤ 30 s). Each is
//! timed whole (its runs in parallel on all cores), the best of `REPEATS`; then each
//! run alone on one thread, to say where the time goes. An evaluation is seconds
//! long, so criterion's repetitions would add nothing but minutes. Beside the wall
//! time, the process's CPU time (user + system, from /proc/self/stat on Linux): on a
//! machine shared with other work the wall time says little, the CPU time is what an
//! evaluation costs.

use bearing_core::config::Params;
use bearing_core::dynamics::lanes::default_lanes;
use bearing_paper::claims::{self, ClaimSet, Profile, Readings};
use std::time::Instant;

const REPEATS: usize = 3;

/// CPU seconds (user + system) this process has used ([`bearing_bench::cpu_s`]).
fn cpu_s() -> f64 {
    bearing_bench::cpu_s().0
}

fn main() {
    let params = Params::paper();
    let set = ClaimSet::embedded();
    for profile in [Profile::Quick, Profile::Paper] {
        let (mut best, mut best_cpu) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..REPEATS {
            let (t, c) = (Instant::now(), cpu_s());
            let e = claims::evaluate(&set, &params, profile, Readings::default(), default_lanes())
                .unwrap();
            best = best.min(t.elapsed().as_secs_f64());
            best_cpu = best_cpu.min(cpu_s() - c);
            assert_eq!(e.claims.len(), set.claims.len());
        }
        println!(
            "claims, {profile} profile: {} claims, {} runs, best wall {best:.2} s, best CPU {best_cpu:.2} s over {REPEATS} evaluations, {} threads",
            set.claims.len(),
            set.runs_needed().len(),
            rayon::current_num_threads()
        );
        // Where the time goes: each run alone, on one thread.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let mut times: Vec<(String, f64)> = pool.install(|| {
            set.runs_needed()
                .into_iter()
                .map(|name| {
                    let spec = set.run_spec(&name, profile).unwrap();
                    let c = cpu_s();
                    spec.execute(&name, &params, default_lanes()).unwrap();
                    (name, cpu_s() - c)
                })
                .collect()
        });
        let total: f64 = times.iter().map(|(_, t)| t).sum();
        times.sort_by(|a, b| b.1.total_cmp(&a.1));
        println!("  one thread, CPU time: {total:.2} s in all");
        for (name, t) in times {
            println!("  {name:<22} {t:6.2} s  {:4.1} %", 100.0 * t / total);
        }
    }
}
