//! Development example: one rotor-second of the paper's set at 3000 rpm (gap 10 µm,
//! improved model, paper tolerances), `N` times (default 20), through the
//! one-trajectory path ([`Simulation`]): the wall time min/median/max. For a
//! before/after comparison of the solver on a loaded machine, run it under
//! `valgrind --tool=cachegrind` (instruction counts do not depend on the load):
//! `cargo run --release -p bearing-bench --example one_second -- 3`.

use bearing_core::config::Params;
use bearing_core::dynamics::run::Simulation;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let p = Params::paper()
        .with_overrides(&["speed_rpm=3000", "gap_um=10", "model=improved"])
        .unwrap();
    let mut ms = vec![];
    let mut stats = None;
    for _ in 0..n.max(1) {
        let t = Instant::now();
        let mut sim = Simulation::new(&p);
        black_box(sim.advance_to(1.0).unwrap());
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        stats = Some(sim.stats());
    }
    ms.sort_by(f64::total_cmp);
    println!(
        "one rotor-second x {}: min {:.2} ms, median {:.2} ms, max {:.2} ms; {}",
        ms.len(),
        ms[0],
        ms[ms.len() / 2],
        ms[ms.len() - 1],
        stats.unwrap()
    );
}
