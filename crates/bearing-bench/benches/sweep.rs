//! Speed goal of the analysis (issue 3), run with `cargo bench -p bearing-bench --bench sweep`: the
//! full Fig. 4 sweep, 0-6000 rpm step 50, improved model, gap 10 µm, 100 Poincaré
//! samples per speed (VC section) after the sweep's default transient, on all cores;
//! goal ≤ 10 s wall. Timed once per direction setting (a sweep is seconds long, so
//! criterion's repetitions would add nothing but minutes); the best of `REPEATS`.

use bearing_core::config::Params;
use bearing_core::dynamics::lanes::default_lanes;
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{run_sweep, Direction, SweepParameter, SweepSpec};

const REPEATS: usize = 2;

fn main() {
    // `cargo bench` passes --bench; a filter argument selects nothing here.
    let params = Params::paper().set("gap_um", "10").unwrap();
    for direction in [Direction::Up, Direction::Both] {
        let spec = SweepSpec {
            parameter: SweepParameter::SPEED,
            from: 0.0,
            to: 6000.0,
            step: 50.0,
            direction,
            transient_s: bearing_core::dynamics::sweep::DEFAULT_TRANSIENT_S,
            samples: 100,
            section: SectionPeriod::Vc,
            block_size: bearing_core::dynamics::sweep::DEFAULT_BLOCK_SIZE,
            load_follows_weight: false,
        };
        let mut best = f64::INFINITY;
        let mut last = None;
        for _ in 0..REPEATS {
            let r = run_sweep(&params, &spec, default_lanes(), &|_, _| {}).unwrap();
            best = best.min(r.wall.as_secs_f64());
            last = Some(r);
        }
        let r = last.unwrap();
        println!(
            "fig04 sweep, direction {:<4}: {} points, best wall {:.2} s over {REPEATS} runs, {} threads; solver {}",
            direction.name(),
            r.points.len(),
            best,
            r.threads,
            r.stats
        );
    }
}
