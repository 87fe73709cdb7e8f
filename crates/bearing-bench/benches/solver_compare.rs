//! The measurement issue 2 asks for: our hand-written Dormand-Prince 5(4)
//! (`bearing_core::solver::Dopri5`) against the `ode_solvers` crate's `Dopri5` on
//! the speed-goal problem. Run with `cargo bench -p bearing-bench --bench solver_compare`.
//!
//! Problem: improved model, paper set, gap 10 um, from the static rest position at
//! rest, 1 s of rotor time, at 3000 rpm (chaotic) and 1200 rpm (periodic). Both
//! solvers get the same tolerances: rel 1e-6 and per-component abs tol `a_i`
//! (positions 1e-12 m, velocities 1e-12 m x contact-mode omega). `ode_solvers` takes
//! one scalar atol, so it integrates the scaled state `y_i / a_i` with atol = 1, which
//! gives the same error weights `a_i + rtol max(|y_i|, |y_new_i|)` exactly. Both use
//! h_max = 1.5 / omega and the same controller constants (safety 0.9, beta 0.04,
//! step ratio in [0.2, 10]).
//!
//! Timing: plain `std::time`, best of 20 repetitions after a warm-up. RHS
//! evaluations are counted by a `Cell` in a wrapper around the model; heap use by a
//! counting global allocator (bytes live at the end of a run, allocations made).

use bearing_core::config::Params;
use bearing_core::dynamics::run::{solver_params, static_equilibrium};
use bearing_core::model::RotorBearing;
use bearing_core::solver::{Dopri5, Dopri5Params, System};
use ode_solvers::continuous_output_model::ContinuousOutputModel;
use ode_solvers::{OutputType, Vector4};
use std::alloc::{GlobalAlloc, Layout};
use std::cell::Cell;
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::{Duration, Instant};

/// The system allocator, counting allocations and live bytes.
struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
static LIVE: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Relaxed);
        LIVE.fetch_add(l.size(), Relaxed);
        unsafe { std::alloc::System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size(), Relaxed);
        unsafe { std::alloc::System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Relaxed);
        LIVE.fetch_add(new, Relaxed);
        LIVE.fetch_sub(l.size(), Relaxed);
        unsafe { std::alloc::System.realloc(p, l, new) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Our solver's view of the model, counting evaluations.
struct Ours<'a> {
    m: &'a RotorBearing,
    n: &'a Cell<u64>,
}

impl System<4> for Ours<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
        self.n.set(self.n.get() + 1);
        self.m.rhs(t, y, dy);
    }
}

/// `ode_solvers`' view: the state scaled by the absolute tolerances, `y_s = y / a`.
struct Theirs<'a> {
    m: &'a RotorBearing,
    a: [f64; 4],
    inv_a: [f64; 4],
    n: &'a Cell<u64>,
}

impl ode_solvers::System<f64, Vector4<f64>> for Theirs<'_> {
    #[inline]
    fn system(&self, t: f64, ys: &Vector4<f64>, dys: &mut Vector4<f64>) {
        self.n.set(self.n.get() + 1);
        let y = std::array::from_fn(|i| ys[i] * self.a[i]);
        let mut dy = [0.0; 4];
        self.m.rhs(t, &y, &mut dy);
        for i in 0..4 {
            dys[i] = dy[i] * self.inv_a[i];
        }
    }
}

/// A row of the table: case, solver and output, the run.
type Case = (&'static str, &'static str, fn(&Setup) -> Run);

struct Setup {
    model: RotorBearing,
    sp: Dopri5Params<4>,
    y0: [f64; 4],
}

fn setup(rpm: u32, extra: &[&str]) -> Setup {
    let mut sets = vec![
        format!("speed_rpm={rpm}"),
        "gap_um=10".into(),
        "model=improved".into(),
    ];
    sets.extend(extra.iter().map(std::string::ToString::to_string));
    let params = Params::paper().with_overrides(&sets).unwrap();
    let model = RotorBearing::from_params(&params);
    let sp = solver_params(&model, &params);
    let q = static_equilibrium(&model, 0.0);
    Setup {
        model,
        sp,
        y0: [q[0], q[1], 0.0, 0.0],
    }
}

/// How a run is sampled.
#[derive(Clone, Copy)]
enum Output {
    /// Ours: the state at the end from dense output. ode_solvers: `Dense` with one
    /// interval `dx = t_end - t0`, which should give the start and the end.
    End,
    /// At `t0 + k / rate` through `t_end`, every sample kept.
    Uniform(f64),
    /// ode_solvers only: `Sparse`, every step kept (its only correct end state).
    EveryStep,
}

struct Run {
    /// The last sample (ours: the dense output at t_end).
    y_end: [f64; 4],
    /// What the run kept, `(t, y)`: ours in the caller's Vec, theirs `x_out`/`y_out`.
    samples: Vec<(f64, [f64; 4])>,
    accepted: u64,
    rejected: u64,
    rhs: u64,
    /// Heap allocations made during the run, and bytes still live at its end.
    allocs: usize,
    live_bytes: isize,
}

fn heap() -> (usize, isize) {
    (ALLOCS.load(Relaxed), LIVE.load(Relaxed) as isize)
}

fn ours(s: &Setup, t_end: f64, out: Output) -> Run {
    ours_at(s, 0.0, t_end, out)
}

/// Ours from the rest state at 0; samples (if any) at `t0 + k / rate`.
fn ours_at(s: &Setup, t0: f64, t_end: f64, out: Output) -> Run {
    let n = Cell::new(0);
    let sys = Ours { m: &s.model, n: &n };
    let (a0, l0) = heap();
    let mut solver = Dopri5::new(&sys, s.sp, 0.0, s.y0);
    let (y_end, samples) = match out {
        Output::End => (solver.advance_to(&sys, t_end).unwrap(), vec![]),
        Output::Uniform(rate) => {
            let k_max = ((t_end - t0) * rate).round() as usize;
            let mut v = Vec::new();
            for k in 0..=k_max {
                let t = t0 + k as f64 / rate;
                v.push((t, solver.advance_to(&sys, t).unwrap()));
            }
            (v[k_max].1, v)
        }
        Output::EveryStep => unreachable!("ours never keeps every step"),
    };
    let (a1, l1) = heap();
    let st = solver.stats();
    Run {
        y_end,
        samples,
        accepted: st.accepted_steps,
        rejected: st.rejected_steps,
        rhs: n.get(),
        allocs: a1 - a0,
        live_bytes: l1 - l0,
    }
}

fn theirs_sys<'a>(s: &'a Setup, n: &'a Cell<u64>) -> Theirs<'a> {
    let a = s.sp.abs_tol;
    Theirs {
        m: &s.model,
        a,
        inv_a: a.map(|x| 1.0 / x),
        n,
    }
}

/// `ode_solvers::Dopri5` with our tolerances, h_max and controller constants.
fn their_solver<'a>(
    s: &'a Setup,
    n: &'a Cell<u64>,
    t0: f64,
    y_start: [f64; 4],
    t_end: f64,
    dx: f64,
    kind: OutputType,
) -> ode_solvers::Dopri5<f64, Vector4<f64>, Theirs<'a>> {
    let a = s.sp.abs_tol;
    ode_solvers::Dopri5::from_param(
        theirs_sys(s, n),
        t0,
        t_end,
        dx,
        Vector4::from_fn(|i, _| y_start[i] / a[i]),
        s.sp.rel_tol,
        1.0,
        0.9,
        0.04,
        0.2,
        10.0,
        s.sp.h_max,
        0.0, // first step from its HINIT, as ours
        u32::MAX,
        1000,
        kind,
    )
}

fn theirs(s: &Setup, t_end: f64, out: Output) -> Run {
    theirs_from(s, 0.0, s.y0, t_end, out)
}

/// ode_solvers from `(t0, y_start)`; its dense output samples at `t0 + k dx`.
fn theirs_from(s: &Setup, t0: f64, y_start: [f64; 4], t_end: f64, out: Output) -> Run {
    let n = Cell::new(0);
    let (dx, kind) = match out {
        Output::End => (t_end - t0, OutputType::Dense),
        Output::Uniform(rate) => (1.0 / rate, OutputType::Dense),
        Output::EveryStep => (t_end - t0, OutputType::Sparse),
    };
    let (a0, l0) = heap();
    let mut solver = their_solver(s, &n, t0, y_start, t_end, dx, kind);
    let st = solver.integrate().unwrap();
    let (a1, l1) = heap();
    let a = s.sp.abs_tol;
    let samples: Vec<(f64, [f64; 4])> = solver
        .x_out()
        .iter()
        .zip(solver.y_out())
        .map(|(t, y)| (*t, std::array::from_fn(|i| y[i] * a[i])))
        .collect();
    Run {
        y_end: samples.last().unwrap().1,
        samples,
        accepted: st.accepted_steps.into(),
        rejected: st.rejected_steps.into(),
        rhs: n.get(),
        allocs: a1 - a0,
        live_bytes: l1 - l0,
    }
}

/// Best wall time of 20 repetitions after one warm-up run.
fn best(f: impl Fn() -> Run) -> (Run, Duration) {
    let r = f();
    let mut t_best = Duration::MAX;
    for _ in 0..20 {
        let start = Instant::now();
        black_box(f());
        t_best = t_best.min(start.elapsed());
    }
    (r, t_best)
}

/// Largest difference in units of the error weight `a_i + rel_tol |y_i|`.
fn weighted_diff(s: &Setup, y: &[f64; 4], z: &[f64; 4]) -> f64 {
    (0..4)
        .map(|i| (y[i] - z[i]).abs() / (s.sp.abs_tol[i] + s.sp.rel_tol * y[i].abs()))
        .fold(0.0, f64::max)
}

/// Weighted difference of two sample sets: worst over all but the last, and the last.
fn sample_diffs(s: &Setup, a: &Run, b: &Run) -> (f64, f64) {
    assert_eq!(a.samples.len(), b.samples.len(), "sample counts differ");
    let d: Vec<f64> = a
        .samples
        .iter()
        .zip(&b.samples)
        .map(|(p, q)| {
            assert!((p.0 - q.0).abs() < 1e-9, "sample times {} vs {}", p.0, q.0);
            weighted_diff(s, &p.1, &q.1)
        })
        .collect();
    let inner = d[..d.len() - 1].iter().copied().fold(0.0, f64::max);
    (inner, d[d.len() - 1])
}

/// A Poincare section, 100 states at `t0 + k T_vc`. Ours: dense output at each
/// instant of one run. ode_solvers: its dense grid starts where the integrator
/// starts, so run to t0 (Sparse, for a correct end state), then restart there with
/// `dx = T_vc` to the last instant.
fn section_ours(s: &Setup, t0: f64, period: f64) -> Run {
    ours_at(s, t0, t0 + 99.0 * period, Output::Uniform(1.0 / period))
}

fn section_theirs(s: &Setup, t0: f64, period: f64) -> Run {
    let first = theirs(s, t0, Output::EveryStep);
    let second = theirs_from(
        s,
        t0,
        first.y_end,
        t0 + 99.0 * period,
        Output::Uniform(1.0 / period),
    );
    Run {
        accepted: first.accepted + second.accepted,
        rejected: first.rejected + second.rejected,
        rhs: first.rhs + second.rhs,
        allocs: first.allocs + second.allocs,
        ..second
    }
}

fn row(case: &str, what: &str, r: &Run, t: Duration) {
    println!(
        "| {case} | {what} | {:.2} ms | {} | {} | {} | {} | {} | {:.1} kB |",
        t.as_secs_f64() * 1e3,
        r.accepted,
        r.rejected,
        r.rhs,
        r.samples.len(),
        r.allocs,
        r.live_bytes as f64 / 1e3
    );
}

fn main() {
    let s3000 = setup(3000, &[]);
    let s1200 = setup(1200, &[]);

    println!(
        "# Our DOPRI5 vs ode_solvers 0.6 Dopri5, same tolerances and h_max, 1 s of rotor time\n"
    );
    println!(
        "| case | solver, output | wall (best of 20) | accepted | rejected | RHS evals | samples kept | heap allocs | heap live at end |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let rows: [Case; 7] = [
        ("3000 rpm", "ours, end state", |s| ours(s, 1.0, Output::End)),
        ("3000 rpm", "ours, 5 kHz samples", |s| {
            ours(s, 1.0, Output::Uniform(5000.0))
        }),
        ("3000 rpm", "ode_solvers, Sparse (every step)", |s| {
            theirs(s, 1.0, Output::EveryStep)
        }),
        ("3000 rpm", "ode_solvers, Dense dx = 0.2 ms (5 kHz)", |s| {
            theirs(s, 1.0, Output::Uniform(5000.0))
        }),
        ("3000 rpm", "ode_solvers, Dense dx = 1 s", |s| {
            theirs(s, 1.0, Output::End)
        }),
        ("1200 rpm", "ours, end state", |s| ours(s, 1.0, Output::End)),
        ("1200 rpm", "ode_solvers, Sparse (every step)", |s| {
            theirs(s, 1.0, Output::EveryStep)
        }),
    ];
    for (case, what, f) in &rows {
        let s = if case.starts_with("3000") {
            &s3000
        } else {
            &s1200
        };
        let (r, t) = best(|| f(s));
        row(case, what, &r, t);
    }

    println!("\n# Agreement of the end states, weighted: max_i |dy_i| / (a_i + rel_tol |y_i|)\n");
    println!("Reference: each solver at rel 1e-12, abs 1e-18 m (ode_solvers: Sparse).\n");
    println!(
        "| case | t_end | ours vs ode_solvers (Sparse), \\|du\\|, \\|dv\\| | weighted | ours vs reference | ode_solvers vs reference | the two references | ode_solvers Dense dx = t_end, end sample vs its last step |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let tight = ["rel_tol=1e-12", "abs_tol_nm=1e-9"];
    for (rpm, t_end) in [(3000, 0.05), (3000, 1.0), (1200, 0.05), (1200, 1.0)] {
        let s = setup(rpm, &[]);
        let st = setup(rpm, &tight);
        let yo = ours(&s, t_end, Output::End).y_end;
        let yt = theirs(&s, t_end, Output::EveryStep).y_end;
        let yd = theirs(&s, t_end, Output::End).y_end;
        let ro = ours(&st, t_end, Output::End).y_end;
        let rt = theirs(&st, t_end, Output::EveryStep).y_end;
        println!(
            "| {rpm} rpm | {t_end} s | {:.1e} m, {:.1e} m | {:.2} | {:.2} | {:.2} | {:.2} | {:.1e} |",
            (yo[0] - yt[0]).abs(),
            (yo[1] - yt[1]).abs(),
            weighted_diff(&s, &yo, &yt),
            weighted_diff(&s, &ro, &yo),
            weighted_diff(&s, &rt, &yt),
            weighted_diff(&s, &ro, &rt),
            weighted_diff(&s, &yt, &yd),
        );
    }

    println!(
        "\n# 5 kHz samples, ours vs ode_solvers Dense (weighted; all but the last, the last)\n"
    );
    for (s, rpm, t_end) in [
        (&s3000, 3000, 0.05),
        (&s1200, 1200, 0.05),
        (&s1200, 1200, 1.0),
    ] {
        let a = ours(s, t_end, Output::Uniform(5000.0));
        let b = theirs(s, t_end, Output::Uniform(5000.0));
        let r = ours(
            &setup(rpm, &["rel_tol=1e-12", "abs_tol_nm=1e-9"]),
            t_end,
            Output::Uniform(5000.0),
        );
        let (inner, last) = sample_diffs(s, &a, &b);
        let (ours_ref, _) = sample_diffs(s, &r, &a);
        let (theirs_ref, _) = sample_diffs(s, &r, &b);
        println!(
            "{rpm} rpm, 0..{t_end} s ({} samples): worst {inner:.2}, last sample {last:.2e}; against the rel 1e-12 reference, worst (all but the last) ours {ours_ref:.2}, ode_solvers {theirs_ref:.2}",
            a.samples.len()
        );
    }

    println!("\n# Poincare section: 100 states at 0.2 s + k T_vc\n");
    println!(
        "| case | solver | wall (best of 20) | accepted | rejected | RHS evals | states kept | heap allocs | heap live at end |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut diffs = vec![];
    for (s, rpm) in [(&s3000, 3000), (&s1200, 1200)] {
        let period = 1.0 / s.model.f_vc();
        let case = format!("{rpm} rpm, T_vc = {:.3} ms", period * 1e3);
        let (a, ta) = best(|| section_ours(s, 0.2, period));
        let (b, tb) = best(|| section_theirs(s, 0.2, period));
        row(&case, "ours, dense output", &a, ta);
        row(&case, "ode_solvers, run to t0 + Dense dx = T_vc", &b, tb);
        diffs.push((rpm, sample_diffs(s, &a, &b)));
    }
    for (rpm, (inner, last)) in diffs {
        println!(
            "\n{rpm} rpm section, ours vs ode_solvers (weighted): worst of the first 99 {inner:.2}, the last {last:.2e}"
        );
    }

    // Long runs: what each keeps of 100 s of rotor time.
    println!("\n# 100 s of rotor time at 3000 rpm (one run each)\n");
    for (what, out) in [
        ("ours, end state", None),
        ("ours, 5 kHz samples", Some((true, Output::Uniform(5000.0)))),
        (
            "ode_solvers, Dense dx = 0.2 ms (5 kHz)",
            Some((false, Output::Uniform(5000.0))),
        ),
        (
            "ode_solvers, Sparse (every step)",
            Some((false, Output::EveryStep)),
        ),
    ] {
        let start = Instant::now();
        let r = match out {
            None => ours(&s3000, 100.0, Output::End),
            Some((true, o)) => ours(&s3000, 100.0, o),
            Some((false, o)) => theirs(&s3000, 100.0, o),
        };
        let t_last = r.samples.last().map_or(100.0, |p| p.0);
        println!(
            "{what}: {:.0} ms, {} steps, {} samples kept (last at t = {t_last:.9} s), {} allocations, {:.1} MB live at the end",
            start.elapsed().as_secs_f64() * 1e3,
            r.accepted,
            r.samples.len(),
            r.allocs,
            r.live_bytes as f64 / 1e6
        );
    }
    // The crate's way to evaluate at arbitrary instants: a ContinuousOutputModel,
    // which keeps every step's five coefficient vectors.
    let n = Cell::new(0);
    let (a0, l0) = heap();
    let mut solver = their_solver(
        &s3000,
        &n,
        0.0,
        s3000.y0,
        10.0,
        10.0,
        OutputType::Continuous,
    );
    let mut model = ContinuousOutputModel::default();
    let st = solver
        .integrate_with_continuous_output_model(&mut model)
        .unwrap();
    let (a1, l1) = heap();
    let bytes = (l1 - l0) as f64;
    println!(
        "ode_solvers, ContinuousOutputModel over 10 s: {} steps, {} allocations, {:.1} MB live ({:.0} B per step; 100 s would keep {:.0} MB)",
        st.accepted_steps,
        a1 - a0,
        bytes / 1e6,
        bytes / f64::from(st.accepted_steps),
        bytes * 10.0 / 1e6
    );
    black_box(model.evaluate(5.0));
}
