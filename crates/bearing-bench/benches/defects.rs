//! Speed goals of the defect model through the parameter file's `[defect]` keys
//! (issue 12), run with `cargo bench -p bearing-bench --bench defects`:
//! - one evaluation of the right-hand side with a 50 µm spall (outer race at the
//!   bottom, with and without 1 % slip; inner race; a 20° ball spall) beside the
//!   healthy one: goal ≤ 1.3 x the healthy right-hand side;
//! - 1 s of rotor time at 3000 rpm (paper set, gap 10 µm, paper tolerances) with
//!   each spall, from the static rest position through `Simulation`, as `bearing
//!   simulate` runs it: goal ≤ 2 x the healthy second.
//!
//! The spalls are those of `simulate.rs`, which builds them on the model
//! directly; here they come from `--set`-style keys, so the bench also covers the
//! wiring (`RotorBearing::from_params`).

use bearing_core::config::Params;
use bearing_core::dynamics::run::Simulation;
use bearing_core::model::RotorBearing;
use bearing_core::solver::System;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

/// The cases: name and the `[defect]` keys.
const CASES: [(&str, &[&str]); 5] = [
    ("healthy", &[]),
    (
        "outer",
        &[
            "defect_kind=outer",
            "defect_depth_um=50",
            "defect_width_deg=2",
            "defect_position_deg=270",
        ],
    ),
    (
        "outer_slip",
        &[
            "defect_kind=outer",
            "defect_depth_um=50",
            "defect_width_deg=2",
            "defect_position_deg=270",
            "defect_slip_percent=1",
        ],
    ),
    (
        "inner",
        &[
            "defect_kind=inner",
            "defect_depth_um=50",
            "defect_width_deg=2",
            "defect_position_deg=270",
        ],
    ),
    (
        "ball",
        &[
            "defect_kind=ball",
            "defect_depth_um=50",
            "defect_width_deg=20",
            "defect_position_deg=270",
        ],
    ),
];

fn at_3000(extra: &[&str]) -> Params {
    let mut sets = vec!["speed_rpm=3000", "gap_um=10", "model=improved"];
    sets.extend_from_slice(extra);
    Params::paper().with_overrides(&sets).unwrap()
}

fn rhs(c: &mut Criterion) {
    let mut g = c.benchmark_group("defect_rhs");
    g.measurement_time(Duration::from_secs(3));
    // The rotor sits low (v = -5.5 µm, three balls loaded), the spall at the
    // bottom: as t advances the balls cross it as they do in a run.
    let y = [1.0e-6, -5.5e-6, 1e-3, 2e-4];
    let mut dy = [0.0; 4];
    for (name, keys) in CASES {
        let m = RotorBearing::from_params(&at_3000(keys));
        let mut t = 0.0;
        g.bench_function(name, |b| {
            b.iter(|| {
                t += 1e-6;
                m.rhs(black_box(t), black_box(&y), &mut dy);
                black_box(dy)
            });
        });
    }
    g.finish();
}

fn one_second(c: &mut Criterion) {
    let mut g = c.benchmark_group("defect_1s_3000rpm");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(5));
    for (name, keys) in CASES {
        let p = at_3000(keys);
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = Simulation::new(&p);
                black_box(sim.advance_to(1.0).unwrap())
            });
        });
        let mut sim = Simulation::new(&p);
        sim.advance_to(1.0).unwrap();
        eprintln!("{name}: {}", sim.stats());
    }
    g.finish();
}

criterion_group!(benches, rhs, one_second);
criterion_main!(benches);
