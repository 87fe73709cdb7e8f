//! The lane kernel (issue 20, part 1), run with `cargo bench -p bearing-bench --bench lanes`:
//! can trajectories integrated together in SIMD lanes reach the 2.5x?
//!
//! 1. Sixteen cells of a `map speed gap` (1500, 3000, 4500, 6000 rpm × 5, 10, 20,
//!    40 µm; the paper's set, improved model, paper tolerances), each integrated
//!    for 1 rotor-second from its static rest position: one after the other
//!    (`lanes 1`, the one-trajectory [`Dopri5`]), and in 4 and 8 lanes of
//!    [`LaneDopri5`] (8 = two f64x4 per operation on AVX2), a lane that finishes
//!    taking the next cell. The end states must be the same bits in every variant
//!    (checked).
//! 2. The same for the tangent system the Lyapunov exponents integrate (the state
//!    and two tangent vectors, 12 components, the model's pass over the balls with
//!    its Jacobian), 0.25 rotor-second per cell (no renormalisation: the vectors
//!    grow, which costs nothing).
//! 3. The right-hand side alone, per trajectory evaluated: the scalar
//!    [`System::rhs`] and [`RotorLanes`] at 1, 4 and 8 lanes, on a state with three
//!    balls loaded.
//!
//! Each variant of 1 and 2 runs `LANES_BENCH_RUNS` times (default 7), round-robin;
//! printed: the wall time min/median/max, the ratio of the medians to lanes 1, and
//! how full the lanes were (the share of lane-attempts that held a cell).
//! `LANES_BENCH_ONLY=1` (or 4, 8) runs only those variants, unchecked, and
//! `LANES_BENCH_PART=main` (or `tangent`) only that part, for `perf record`.

use bearing_core::config::Params;
use bearing_core::dynamics::exponents::{tangent_params, tangent_start, Tangent};
use bearing_core::dynamics::lyapunov::rotor_scale;
use bearing_core::dynamics::run::{solver_params, static_equilibrium};
use bearing_core::model::{RotorBearing, RotorLanes, RotorTangentLanes};
use bearing_core::solver::lanes::{native_lanes, LaneSystem};
use bearing_core::solver::{Attempt, Dopri5, Dopri5Params, LaneDopri5, System};
use std::hint::black_box;
use std::time::Instant;

/// One cell's model and its start in a system of `N` states.
struct Cell<const N: usize> {
    model: RotorBearing,
    params: Dopri5Params<N>,
    y0: [f64; N],
}

fn models() -> Vec<(String, Params, RotorBearing)> {
    let mut out = vec![];
    for gap in ["5", "10", "20", "40"] {
        for speed in ["1500", "3000", "4500", "6000"] {
            let p = Params::paper()
                .with_overrides(&[
                    &format!("speed_rpm={speed}"),
                    &format!("gap_um={gap}"),
                    "model=improved",
                ])
                .unwrap();
            let m = RotorBearing::from_params(&p);
            out.push((format!("{speed} rpm {gap} um"), p, m));
        }
    }
    out
}

fn main_cells() -> Vec<Cell<4>> {
    models()
        .into_iter()
        .map(|(_, p, model)| {
            let q = static_equilibrium(&model, 0.0);
            Cell {
                params: solver_params(&model, &p),
                model,
                y0: [q[0], q[1], 0.0, 0.0],
            }
        })
        .collect()
}

fn tangent_cells() -> Vec<Cell<12>> {
    main_cells()
        .into_iter()
        .map(|c| {
            let scale = rotor_scale(&c.model);
            Cell {
                params: tangent_params(&c.params, &scale).unwrap(),
                y0: tangent_start(&c.y0, &scale),
                model: c.model,
            }
        })
        .collect()
}

/// A group of lanes over the models of some cells, whose lanes can take new ones.
trait Group<'a, const N: usize, const K: usize>: LaneSystem<N, K> {
    fn of(models: &[&'a RotorBearing]) -> Self;
    fn put(&mut self, l: usize, m: &'a RotorBearing);
}

impl<'a, const K: usize> Group<'a, 4, K> for RotorLanes<K> {
    fn of(models: &[&'a RotorBearing]) -> Self {
        RotorLanes::new(models).unwrap()
    }
    fn put(&mut self, l: usize, m: &'a RotorBearing) {
        self.replace(l, m).unwrap();
    }
}

impl<'a, const K: usize> Group<'a, 12, K> for RotorTangentLanes<K> {
    fn of(models: &[&'a RotorBearing]) -> Self {
        RotorTangentLanes(RotorLanes::new(models).unwrap())
    }
    fn put(&mut self, l: usize, m: &'a RotorBearing) {
        self.0.replace(l, m).unwrap();
    }
}

/// The cells one after the other, each with its one-trajectory system: end states
/// and accepted steps.
fn one_by_one<const N: usize, S: System<N>>(
    cells: &[Cell<N>],
    systems: &[S],
    t_end: f64,
) -> (Vec<[f64; N]>, Vec<u64>) {
    cells
        .iter()
        .zip(systems)
        .map(|(c, sys)| {
            let mut s = Dopri5::new(sys, c.params, 0.0, c.y0);
            let y = s.advance_to(sys, t_end).unwrap();
            (y, s.stats().accepted_steps)
        })
        .unzip()
}

/// The cells in `K` lanes, each lane taking the next cell when its own is done:
/// end states, and the share of lane-attempts that held a cell.
fn in_lanes<'a, const N: usize, const K: usize, G: Group<'a, N, K>>(
    cells: &'a [Cell<N>],
    t_end: f64,
) -> (Vec<[f64; N]>, f64) {
    let first: Vec<&RotorBearing> = cells.iter().take(K).map(|c| &c.model).collect();
    let mut group = G::of(&first);
    let pick = |l: usize| &cells[l.min(cells.len() - 1)];
    let mut k = LaneDopri5::<N, K>::new(
        &group,
        std::array::from_fn(|l| pick(l).params),
        [0.0; K],
        std::array::from_fn(|l| pick(l).y0),
    );
    let mut cell: [Option<usize>; K] = std::array::from_fn(|l| (l < cells.len()).then_some(l));
    let mut next = K.min(cells.len());
    let mut out = vec![[f64::NAN; N]; cells.len()];
    let (mut busy, mut attempts) = (0usize, 0usize);
    loop {
        let go: [bool; K] = std::array::from_fn(|l| cell[l].is_some());
        if !go.contains(&true) {
            break;
        }
        let done = k.attempt(&group, &go);
        attempts += 1;
        busy += go.iter().filter(|&&g| g).count();
        for l in 0..K {
            let Some(c) = cell[l] else { continue };
            assert!(!matches!(done[l], Attempt::Failed(_)), "{:?}", done[l]);
            if k.t()[l] < t_end {
                continue;
            }
            out[c] = k.dense_lane(l, t_end);
            cell[l] = None;
            if next < cells.len() {
                let n = &cells[next];
                group.put(l, &n.model);
                let mut which = [false; K];
                which[l] = true;
                k.restart(&group, &which, [n.params; K], [0.0; K], [n.y0; K]);
                cell[l] = Some(next);
                next += 1;
            }
        }
    }
    (out, busy as f64 / (K * attempts) as f64)
}

fn stats(v: &[f64]) -> (f64, f64, f64) {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2], v[v.len() - 1])
}

type Run<'a, const N: usize> = Box<dyn Fn() -> (Vec<[f64; N]>, f64) + 'a>;

/// Run the variants round-robin and print their times against the first.
fn compare<const N: usize>(what: &str, variants: &[(&str, Run<'_, N>)]) {
    let runs: usize = std::env::var("LANES_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7);
    let only = std::env::var("LANES_BENCH_ONLY").ok();
    // The bits every variant must give (a profile run, of one variant, checks
    // nothing, so that the profile is that variant's alone).
    let want = if only.is_none() {
        variants[0].1().0
    } else {
        vec![]
    };
    let mut wall = vec![vec![]; variants.len()];
    let mut full = vec![0.0; variants.len()];
    for _ in 0..runs {
        for (i, (name, run)) in variants.iter().enumerate() {
            if only
                .as_ref()
                .is_some_and(|o| name.split(' ').nth(1) != Some(o))
            {
                continue;
            }
            let t = Instant::now();
            let (ends, busy) = run();
            wall[i].push(t.elapsed().as_secs_f64() * 1e3);
            full[i] = busy;
            for (e, w) in ends.iter().zip(&want) {
                assert_eq!(
                    e.map(f64::to_bits),
                    w.map(f64::to_bits),
                    "{what}, {name}: not the bits of lanes 1"
                );
            }
        }
    }
    if only.is_some() {
        return;
    }
    let base = stats(&wall[0]).1;
    for (i, (name, _)) in variants.iter().enumerate() {
        let (w0, w1, w2) = stats(&wall[i]);
        println!(
            "{what}, {name}: wall min/median/max {w0:.1}/{w1:.1}/{w2:.1} ms over {runs} runs; \
             lanes 1 / this (medians) {:.2}x; lanes busy {:.0} %",
            base / w1,
            100.0 * full[i]
        );
    }
}

fn trajectories() {
    let names: Vec<String> = models().into_iter().map(|(n, _, _)| n).collect();
    let cells = main_cells();
    let systems: Vec<RotorBearing> = cells.iter().map(|c| c.model.clone()).collect();
    let profile = std::env::var("LANES_BENCH_ONLY").is_ok();
    let (_, steps) = if profile {
        (vec![], vec![0; cells.len()])
    } else {
        one_by_one(&cells, &systems, 1.0)
    };
    println!(
        "# {} cells, accepted steps in 1 rotor-second: {}",
        cells.len(),
        names
            .iter()
            .zip(&steps)
            .map(|(n, s)| format!("{n} {s}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("# machine width {} lanes (f64)", native_lanes());
    // LANES_BENCH_PART=main or tangent runs one part (for a profile).
    let part = std::env::var("LANES_BENCH_PART").ok();
    let variants: [(&str, Run<'_, 4>); 3] = [
        (
            "lanes 1",
            Box::new(|| (one_by_one(&cells, &systems, 1.0).0, 1.0)),
        ),
        (
            "lanes 4",
            Box::new(|| in_lanes::<4, 4, RotorLanes<4>>(&cells, 1.0)),
        ),
        (
            "lanes 8",
            Box::new(|| in_lanes::<4, 8, RotorLanes<8>>(&cells, 1.0)),
        ),
    ];
    if part.as_deref() != Some("tangent") {
        compare("1 rotor-second", &variants);
    }
    if part.as_deref() == Some("main") {
        return;
    }

    let cells = tangent_cells();
    let systems: Vec<Tangent<RotorBearing, 4, 12>> =
        cells.iter().map(|c| Tangent(c.model.clone())).collect();
    let variants: [(&str, Run<'_, 12>); 3] = [
        (
            "lanes 1",
            Box::new(|| (one_by_one(&cells, &systems, 0.25).0, 1.0)),
        ),
        (
            "lanes 4",
            Box::new(|| in_lanes::<12, 4, RotorTangentLanes<4>>(&cells, 0.25)),
        ),
        (
            "lanes 8",
            Box::new(|| in_lanes::<12, 8, RotorTangentLanes<8>>(&cells, 0.25)),
        ),
    ];
    compare("tangent, 0.25 rotor-second", &variants);
}

/// ns per trajectory evaluated by `f`, which evaluates `per_call` of them, over
/// `iters` calls (min of 5 batches).
fn per_eval(per_call: usize, iters: u32, mut f: impl FnMut(u32)) -> f64 {
    (0..5)
        .map(|_| {
            let t = Instant::now();
            for n in 0..iters {
                f(n);
            }
            t.elapsed().as_secs_f64() * 1e9 / (f64::from(iters) * per_call as f64)
        })
        .fold(f64::INFINITY, f64::min)
}

fn rhs_lanes<const K: usize>(cells: &[Cell<4>]) -> f64 {
    let models: Vec<&RotorBearing> = cells.iter().take(K).map(|c| &c.model).collect();
    let lanes = RotorLanes::<K>::new(&models).unwrap();
    let y = [[1.0e-6; K], [-5.5e-6; K], [1e-3; K], [2e-4; K]];
    let mut dy = [[0.0; K]; 4];
    per_eval(K, 200_000, |n| {
        let t = [1e-6 * f64::from(n); K];
        lanes.rhs_lanes(&[true; K], black_box(&t), black_box(&y), &mut dy);
        black_box(&dy);
    })
}

fn right_hand_side() {
    let cells = main_cells();
    let m = &cells[1].model;
    let y = [1.0e-6, -5.5e-6, 1e-3, 2e-4];
    let mut dy = [0.0; 4];
    let scalar = per_eval(1, 200_000, |n| {
        m.rhs(black_box(1e-6 * f64::from(n)), black_box(&y), &mut dy);
        black_box(&dy);
    });
    println!(
        "rhs per trajectory evaluated (min of 5 batches): scalar {scalar:.1} ns, \
         lanes 1 {:.1} ns, lanes 4 {:.1} ns, lanes 8 {:.1} ns",
        rhs_lanes::<1>(&cells),
        rhs_lanes::<4>(&cells),
        rhs_lanes::<8>(&cells)
    );
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    trajectories();
    if std::env::var("LANES_BENCH_ONLY").is_err() {
        right_hand_side();
    }
}
