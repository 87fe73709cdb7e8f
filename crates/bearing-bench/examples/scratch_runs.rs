use bearing_core::config::Params;
use bearing_paper::claims::{ClaimSet, Profile};
fn cpu_s() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap();
    let rest = &stat[stat.rfind(')').map_or(0, |i| i + 1)..];
    let f: Vec<f64> = rest
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|x| x.parse().ok())
        .collect();
    f.iter().sum::<f64>() / 100.0
}
fn main() {
    let params = Params::paper();
    let set = ClaimSet::embedded();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    pool.install(|| {
        for name in set.runs_needed() {
            let spec = set.run_spec(&name, Profile::Quick).unwrap();
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                let c = cpu_s();
                let t = std::time::Instant::now();
                spec.execute(&name, &params).unwrap();
                best = best.min(t.elapsed().as_secs_f64());
                let _ = c;
            }
            let n = set
                .claims
                .iter()
                .filter(|c| c.check.runs(&c.run).contains(&name.as_str()))
                .count();
            println!("{name:<22} {best:6.3} s  claims {n}");
        }
    });
}
