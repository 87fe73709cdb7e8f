//! Speed goals of the simulator (issue 2), run with `cargo bench --bench simulate`:
//! - 1 s of rotor time, improved model, paper set, 3000 rpm, gap 10 µm, at the
//!   paper tolerance (rel 1e-6, abs 1e-3 nm) on one core: goal ≤ 20 ms;
//! - the same tenfold tighter, for the cost of accuracy;
//! - one evaluation of the right-hand side (8 balls), in ns.

use bearing_dynamics::analysis::run::Simulation;
use bearing_dynamics::config::Params;
use bearing_dynamics::model::RotorBearing;
use bearing_dynamics::solver::System;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn at_3000(extra: &[&str]) -> Params {
    let mut sets = vec!["speed_rpm=3000", "gap_um=10", "model=improved"];
    sets.extend_from_slice(extra);
    Params::paper().with_overrides(&sets).unwrap()
}

fn one_second(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate_1s_3000rpm");
    g.sample_size(30);
    for (name, extra) in [
        ("paper_tol", vec![]),
        ("tol_div10", vec!["rel_tol=1e-7", "abs_tol_nm=1e-4"]),
    ] {
        let p = at_3000(&extra);
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = Simulation::new(&p);
                black_box(sim.advance_to(1.0).unwrap())
            })
        });
        let mut sim = Simulation::new(&p);
        sim.advance_to(1.0).unwrap();
        eprintln!("{name}: {}", sim.stats());
    }
    g.finish();
}

fn rhs(c: &mut Criterion) {
    for model in ["improved", "traditional"] {
        let p = at_3000(&[&format!("model={model}")]);
        let m = RotorBearing::from_params(&p);
        let y = [1.0e-6, -5.5e-6, 1e-3, 2e-4];
        let mut dy = [0.0; 4];
        let mut t = 0.0;
        c.bench_function(&format!("rhs_{model}"), |b| {
            b.iter(|| {
                t += 1e-6;
                m.rhs(black_box(t), black_box(&y), &mut dy);
                black_box(dy)
            })
        });
    }
}

criterion_group!(benches, one_second, rhs);
criterion_main!(benches);
