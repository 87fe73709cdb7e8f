//! Speed goals of the simulator (issue 2), run with `cargo bench -p bearing-bench --bench simulate`:
//! - 1 s of rotor time, improved model, paper set, 3000 rpm, gap 10 µm, at the
//!   paper tolerance (rel 1e-6, abs 1e-3 nm) on one core: goal ≤ 20 ms;
//! - the same tenfold tighter, for the cost of accuracy;
//! - one evaluation of the right-hand side (8 balls), in ns.
//!
//! And of the defect model (issue 12): the same second and the same right-hand
//! side with a 50 µm spall (2 degrees on a race at the bottom, 20 degrees on a
//! ball), beside the healthy ones run the same way: goals ≤ 2 x the healthy second,
//! ≤ 1.3 x the healthy right-hand side.

use bearing_core::config::Params;
use bearing_core::dynamics::run::{solver_params, static_equilibrium, Simulation};
use bearing_core::model::{DefectKind, DefectParams, RotorBearing};
use bearing_core::solver::{Dopri5, System};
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
            });
        });
        let mut sim = Simulation::new(&p);
        sim.advance_to(1.0).unwrap();
        eprintln!("{name}: {}", sim.stats());
    }
    g.finish();
}

/// The paper set at 3000 rpm with a 50 µm spall of `kind` (none: healthy).
fn spalled(kind: DefectKind, slip_fraction: f64) -> RotorBearing {
    let mut m = RotorBearing::from_params(&at_3000(&[]));
    let width_deg: f64 = if kind == DefectKind::Ball { 20.0 } else { 2.0 };
    m.set_defect(&DefectParams {
        kind,
        depth_m: 50e-6,
        width_rad: width_deg.to_radians(),
        position_rad: 270f64.to_radians(),
        slip_fraction,
        seed: 1,
    })
    .unwrap();
    m
}

fn one_second_with_a_spall(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate_1s_3000rpm_spall");
    g.sample_size(30);
    let p = at_3000(&[]);
    for kind in DefectKind::ALL {
        let m = spalled(kind, 0.0);
        let q = static_equilibrium(&m, 0.0);
        let run = || {
            let mut s = Dopri5::new(&m, solver_params(&m, &p), 0.0, [q[0], q[1], 0.0, 0.0]);
            s.advance_to(&m, 1.0).unwrap();
            s
        };
        g.bench_function(kind.name(), |b| b.iter(|| black_box(run().y()[1])));
        eprintln!("{kind}: {}", run().stats());
    }
    g.finish();
}

fn rhs(c: &mut Criterion) {
    let y = [1.0e-6, -5.5e-6, 1e-3, 2e-4];
    let mut dy = [0.0; 4];
    for model in ["improved", "traditional"] {
        let p = Params::paper()
            .with_overrides(&["speed_rpm=3000", "gap_um=10", &format!("model={model}")])
            .unwrap();
        let m = RotorBearing::from_params(&p);
        let mut t = 0.0;
        c.bench_function(&format!("rhs_{model}"), |b| {
            b.iter(|| {
                t += 1e-6;
                m.rhs(black_box(t), black_box(&y), &mut dy);
                black_box(dy)
            });
        });
    }
    // The rotor sits low (v = -5.5 µm, three balls loaded), the spall at the bottom:
    // as t advances the balls cross it as they do in a run.
    for (kind, slip) in [
        (DefectKind::Outer, 0.0),
        (DefectKind::Outer, 0.01),
        (DefectKind::Inner, 0.0),
        (DefectKind::Ball, 0.0),
    ] {
        let m = spalled(kind, slip);
        let mut t = 0.0;
        let name = format!(
            "rhs_improved_{kind}{}",
            if slip > 0.0 { "_slip" } else { "" }
        );
        c.bench_function(&name, |b| {
            b.iter(|| {
                t += 1e-6;
                m.rhs(black_box(t), black_box(&y), &mut dy);
                black_box(dy)
            });
        });
    }
}

criterion_group!(benches, one_second, one_second_with_a_spall, rhs);
criterion_main!(benches);
