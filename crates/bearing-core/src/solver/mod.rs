//! ODE solvers for `y' = f(t, y)` on fixed-size states: Dormand-Prince 5(4) with PI
//! step control and dense output ([`Dopri5`]; [`LaneDopri5`] integrates `K`
//! independent trajectories together in SIMD lanes, and `Dopri5` is its one-lane
//! instance, see [`lanes`]), and classical fixed-step RK4 ([`rk4`]) for cross-checks. The solver knows no bearing: a [`System`] writes its derivative
//! into a buffer, and nothing allocates per step.
//!
//! Why hand-written: the rotor's state is four numbers and its right-hand side is
//! cheap, so the solver's own overhead decides the speed goal (1 s of rotor time in
//! 20 ms; the README gives the measured time, `crates/bearing-bench/benches/simulate.rs` measures it),
//! and the Poincaré sections need dense output queried at arbitrary instants
//! `t_0 + k T` with nothing stored per step. Compared with `ode_solvers` 0.6.2's
//! `Dopri5` on that problem with the same tolerances and h_max
//! (`crates/bearing-bench/benches/solver_compare.rs`): the same steps and RHS evaluations, a speed
//! within a few per cent, end states in agreement to within the tolerance where
//! the motion is not chaotic; but its dense output only
//! samples a grid fixed at construction, keeps every sample (or, for arbitrary
//! instants, every step's coefficients, 247 B a step) until the run ends, and gets
//! the last sample wrong, so we keep this one.

mod dopri5;
pub mod lanes;
#[cfg(test)]
mod reference;
mod rk4;

pub use dopri5::{Attempt, Dopri5, Dopri5Params, LaneDopri5};
pub use rk4::rk4;

use std::fmt;
use std::time::Duration;

/// A first-order system `y' = f(t, y)` with `N` states.
pub trait System<const N: usize> {
    /// Write `f(t, y)` into `dy`.
    fn rhs(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]);
}

/// What a run cost.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Stats {
    /// Steps accepted by the error test.
    pub accepted_steps: u64,
    /// Steps rejected by the error test (and retried with a smaller step).
    pub rejected_steps: u64,
    /// Evaluations of the right-hand side, those of rejected steps and of the
    /// initial-step estimate included.
    pub rhs_evals: u64,
    /// Time spent in the solver, serialised as `wall_s` (seconds).
    #[serde(serialize_with = "as_seconds", rename = "wall_s")]
    pub wall: Duration,
}

fn as_seconds<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

impl Stats {
    /// Sum of two runs' costs (e.g. the two trajectories of a Lyapunov estimate).
    pub fn merged(self, other: Stats) -> Stats {
        Stats {
            accepted_steps: self.accepted_steps + other.accepted_steps,
            rejected_steps: self.rejected_steps + other.rejected_steps,
            rhs_evals: self.rhs_evals + other.rhs_evals,
            wall: self.wall + other.wall,
        }
    }
}

impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} steps ({} rejected), {} RHS evaluations, {:.1} ms",
            self.accepted_steps,
            self.rejected_steps,
            self.rhs_evals,
            self.wall.as_secs_f64() * 1e3
        )
    }
}

/// Why a solve failed. (A run that its caller stops has not failed: the code that
/// drives the solver returns such a stop as data.)
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// A tolerance that [`Dopri5Params::new`] refuses.
    #[error("solver: {name} = {value} is not allowed; {allowed}")]
    BadParameter {
        /// The parameter (`rel_tol`, `abs_tol`).
        name: &'static str,
        /// The value given (for `abs_tol`, the first component refused).
        value: f64,
        /// What is allowed, in words.
        allowed: &'static str,
    },
    /// The step control shrank the step to at most 16 machine epsilons of `|t|`,
    /// where `t + h` barely differs from `t`: a singularity, or a stretch too stiff
    /// for an explicit method.
    #[error("solver: step size {h:e} s at t = {t} s fell below the floor of the float resolution")]
    StepTooSmall {
        /// Where the integrator stands, s.
        t: f64,
        /// The step it would have taken, s.
        h: f64,
    },
    /// More accepted steps in one call of [`Dopri5::advance_to`] (or
    /// [`LaneDopri5::advance_lanes_to`]) than [`Dopri5Params::max_steps`], the field.
    #[error("solver: more than {0} steps")]
    TooManySteps(u64),
    /// A step's error estimate and new state are no longer finite numbers: the
    /// solution blew up. The field is the time the step started from, s.
    #[error("solver: the state is no longer finite at t = {0} s")]
    NonFinite(f64),
    /// A state asked for before the start of the last accepted step, which dense
    /// output no longer covers.
    #[error("solver: t = {t} s lies before the last step, which starts at {t_old} s; dense output covers only the last step")]
    BeforeLastStep {
        /// The instant asked for, s.
        t: f64,
        /// The start of the last accepted step, s.
        t_old: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = -y, the harmonic oscillator: y = (cos t, -sin t) from (1, 0).
    struct Oscillator;
    impl System<2> for Oscillator {
        fn rhs(&self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
            dy[0] = y[1];
            dy[1] = -y[0];
        }
    }

    /// y' = -2 t y^2 with y(0) = 1: y = 1 / (1 + t^2), non-linear and non-autonomous.
    struct Riccati;
    impl System<1> for Riccati {
        fn rhs(&self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
            dy[0] = -2.0 * t * y[0] * y[0];
        }
    }

    #[test]
    fn rk4_converges_at_fourth_order() {
        // Halving h must divide the error by 2^4 = 16; the observed order between
        // successive halvings is log2(e(h)/e(h/2)), within 0.1 of 4 once h is small
        // enough for the asymptotic regime and large enough to stay above rounding.
        let exact = 1.0 / (1.0 + 4.0f64);
        let mut errs = vec![];
        for n in [20u64, 40, 80, 160] {
            let h = 2.0 / n as f64;
            let y = rk4(&Riccati, 0.0, [1.0], h, n);
            errs.push((y[0] - exact).abs());
        }
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (order - 4.0).abs() < 0.1,
                "observed order {order}, errors {errs:?}"
            );
        }
    }

    #[test]
    fn dopri5_step_is_fifth_order() {
        // With the step size forced (h_init = h_max = h and tolerances loose enough
        // never to reject), n steps of the 5th-order solution on the linear oscillator
        // have a global error C h^5 (1 + O(h)); the observed order between successive
        // halvings, log2(e(h)/e(h/2)), must be within 0.2 of 5.
        let t_end = 4.0;
        let mut errs = vec![];
        for n in [32u64, 64, 128, 256] {
            let h = t_end / n as f64;
            let params = Dopri5Params::new(1.0, [1.0; 2])
                .unwrap()
                .with_h_max(h)
                .with_h_init(h);
            let mut s = Dopri5::new(&Oscillator, params, 0.0, [1.0, 0.0]);
            for _ in 0..n {
                s.step(&Oscillator).unwrap();
            }
            let t = s.t();
            assert!((t - t_end).abs() < 1e-12);
            errs.push((s.y()[0] - t.cos()).abs().max((s.y()[1] + t.sin()).abs()));
        }
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (order - 5.0).abs() < 0.2,
                "observed order {order}, errors {errs:?}"
            );
        }
    }

    #[test]
    fn dopri5_meets_its_tolerance_and_tightening_pays() {
        // The global error of an adaptive run tracks the tolerance: within 100 x tol
        // over 10 periods (global error accumulates over ~60 steps per period), and
        // tightening tol by 1000 cuts the error by at least 100.
        let mut errs = vec![];
        for tol in [1e-6, 1e-9] {
            let params = Dopri5Params::new(tol, [tol; 2]).unwrap();
            let mut s = Dopri5::new(&Oscillator, params, 0.0, [1.0, 0.0]);
            let t_end = 20.0 * std::f64::consts::PI;
            let y = s.advance_to(&Oscillator, t_end).unwrap();
            let err = (y[0] - t_end.cos()).abs().max((y[1] + t_end.sin()).abs());
            assert!(err < 100.0 * tol, "tol {tol}: error {err}");
            errs.push(err);
        }
        assert!(errs[0] / errs[1] > 100.0, "{errs:?}");
    }

    #[test]
    fn dense_output_is_accurate_between_steps() {
        // Dense output is 4th-order: between the steps of a run at tol 1e-9 its error
        // stays within a small multiple of the step error (here 1e-7 absolute, the
        // steps being about 0.05 long and the interpolant's error ~ h^5 |y^(5)| ~ 3e-7
        // at most).
        let params = Dopri5Params::new(1e-9, [1e-9; 2]).unwrap();
        let mut s = Dopri5::new(&Oscillator, params, 0.0, [1.0, 0.0]);
        let mut worst: f64 = 0.0;
        let mut k = 0;
        while s.t() < 10.0 {
            s.step(&Oscillator).unwrap();
            let (a, b) = s.last_step();
            for j in 1..10 {
                let t = a + (b - a) * f64::from(j) / 10.0;
                let y = s.dense(t);
                worst = worst.max((y[0] - t.cos()).abs());
            }
            k += 1;
        }
        assert!(k > 20, "the run must take many steps to test between them");
        assert!(worst < 1e-7, "dense error {worst}");
    }

    #[test]
    fn dopri5_agrees_with_rk4_on_a_hard_problem() {
        // Cross-check of the two independent implementations: fine RK4 (error ~1e-13)
        // against DOPRI5 at tol 1e-11.
        let t_end = 10.0;
        let fixed = rk4(&Oscillator, 0.0, [1.0, 0.0], t_end / 20000.0, 20000);
        let params = Dopri5Params::new(1e-11, [1e-11; 2]).unwrap();
        let mut s = Dopri5::new(&Oscillator, params, 0.0, [1.0, 0.0]);
        let y = s.advance_to(&Oscillator, t_end).unwrap();
        assert!((y[0] - fixed[0]).abs() < 1e-9 && (y[1] - fixed[1]).abs() < 1e-9);
    }

    #[test]
    fn asking_for_the_past_is_an_error() {
        let params = Dopri5Params::new(1e-9, [1e-9; 2]).unwrap();
        let mut s = Dopri5::new(&Oscillator, params, 0.0, [1.0, 0.0]);
        s.advance_to(&Oscillator, 5.0).unwrap();
        let (t_old, _) = s.last_step();
        assert!(s.advance_to(&Oscillator, t_old).is_ok());
        assert!(matches!(
            s.advance_to(&Oscillator, 1.0),
            Err(SolverError::BeforeLastStep { .. })
        ));
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let err = Dopri5Params::new(-1.0, [1e-9]).unwrap_err().to_string();
        assert!(err.contains("rel_tol") && err.contains("-1"), "{err}");
        let err = Dopri5Params::new(1e-6, [0.0]).unwrap_err().to_string();
        assert!(err.contains("abs_tol"), "{err}");
    }
}

/// The lane kernel against today's one-trajectory solver ([`reference`], the code
/// as it was before the lanes): every lane's steps, states, dense output and
/// statistics, bit for bit.
#[cfg(test)]
mod lane_tests {
    use super::lanes::PerLane;
    use super::reference::Reference;
    use super::*;

    /// Test systems of two states: Van der Pol `x'' = mu (1 - x^2) x' - x`, whose
    /// steps shrink and grow along the relaxation cycle (and are rejected where it
    /// turns, at loose tolerances), and `x' = x^2` from 1, which blows up at t = 1.
    #[derive(Clone, Copy)]
    enum Sys {
        VdP(f64),
        BlowUp,
    }

    impl System<2> for Sys {
        fn rhs(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
            match *self {
                Sys::VdP(mu) => {
                    dy[0] = y[1];
                    dy[1] = mu * (1.0 - y[0] * y[0]) * y[1] - y[0] + 0.1 * t.sin();
                }
                Sys::BlowUp => {
                    dy[0] = y[0] * y[0];
                    dy[1] = -y[1];
                }
            }
        }
    }

    fn params(tol: f64) -> Dopri5Params<2> {
        Dopri5Params::new(tol, [tol * 1e-2, tol]).unwrap()
    }

    #[test]
    fn a_step_bound_or_first_step_that_is_not_a_number_above_0_is_a_panic() {
        // Reference: the bounds themselves; the allowed edge cases pass.
        let p = params(1e-6).with_h_max(f64::INFINITY).with_h_max(1e-3);
        let p = p.with_h_init(1e-9);
        assert_eq!((p.h_max, p.h_init), (1e-3, Some(1e-9)));
        for bad in [0.0, -1e-3, f64::NAN] {
            let h_max = std::panic::catch_unwind(|| params(1e-6).with_h_max(bad));
            assert!(h_max.is_err(), "h_max = {bad} was taken");
        }
        for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            let h_init = std::panic::catch_unwind(|| params(1e-6).with_h_init(bad));
            assert!(h_init.is_err(), "h_init = {bad} was taken");
        }
    }

    fn bits<const N: usize>(y: &[f64; N]) -> [u64; N] {
        y.map(f64::to_bits)
    }

    /// Statistics without the wall time.
    fn counts(s: Stats) -> (u64, u64, u64) {
        (s.accepted_steps, s.rejected_steps, s.rhs_evals)
    }

    #[test]
    fn one_lane_is_the_one_trajectory_solver_of_before_the_lanes() {
        for (sys, tol, h_init) in [
            (Sys::VdP(0.5), 1e-9, None),
            (Sys::VdP(8.0), 1e-4, None),
            (Sys::VdP(3.0), 1e-6, Some(0.3)),
        ] {
            let mut p = params(tol);
            if let Some(h) = h_init {
                p = p.with_h_init(h);
            }
            let (mut a, mut b) = (
                Dopri5::new(&sys, p, 0.1, [2.0, 0.0]),
                Reference::new(&sys, p, 0.1, [2.0, 0.0]),
            );
            let mut rejected = 0;
            for _ in 0..3000 {
                a.step(&sys).unwrap();
                b.step(&sys).unwrap();
                assert_eq!(a.t().to_bits(), b.t().to_bits());
                assert_eq!(bits(a.y()), bits(b.y()));
                assert_eq!(counts(a.stats()), counts(b.stats()));
                let (t0, t1) = b.last_step();
                assert_eq!(a.last_step(), (t0, t1));
                let mid = t0 + 0.37 * (t1 - t0);
                assert_eq!(bits(&a.dense(mid)), bits(&b.dense(mid)));
                rejected = b.stats().rejected_steps;
            }
            if tol >= 1e-4 {
                assert!(rejected > 10, "the loose run must reject steps: {rejected}");
            }
            // advance_to's targets and errors too.
            for k in 1..50 {
                let t = a.t() + 0.013 * f64::from(k);
                assert_eq!(
                    bits(&a.advance_to(&sys, t).unwrap()),
                    bits(&b.advance_to(&sys, t).unwrap())
                );
            }
        }
        let p = params(1e-8);
        let (mut a, mut b) = (
            Dopri5::new(&Sys::BlowUp, p, 0.0, [1.0, 1.0]),
            Reference::new(&Sys::BlowUp, p, 0.0, [1.0, 1.0]),
        );
        let (ea, eb) = (
            a.advance_to(&Sys::BlowUp, 2.0),
            b.advance_to(&Sys::BlowUp, 2.0),
        );
        assert!(eb.is_err(), "{eb:?}");
        assert_eq!(ea, eb);
        assert_eq!(counts(a.stats()), counts(b.stats()));
    }

    /// Four different trajectories in four lanes, stepped attempt by attempt: each
    /// lane's accepted steps are its one-trajectory run's, though its neighbours
    /// accept while it rejects; and one that blows up fails alone.
    #[test]
    fn four_lanes_give_each_lane_its_own_run_bit_for_bit() {
        let systems = [Sys::VdP(8.0), Sys::VdP(0.5), Sys::BlowUp, Sys::VdP(3.0)];
        let ps = [
            params(1e-4),
            params(1e-9),
            params(1e-8),
            params(1e-6).with_h_init(0.2),
        ];
        let t0 = [0.0, 0.25, 0.0, -1.0];
        let y0 = [[2.0, 0.0], [1.0, -1.0], [1.0, 1.0], [0.5, 0.5]];
        let t_end = [6.0, 3.0, 2.0, 9.0];
        let lanes = PerLane(std::array::from_fn(|l| &systems[l]));
        let mut k = LaneDopri5::<2, 4>::new(&lanes, ps, t0, y0);
        let mut solo: Vec<Reference<2>> = (0..4)
            .map(|l| Reference::new(&systems[l], ps[l], t0[l], y0[l]))
            .collect();
        let mut mixed = 0;
        let mut failed = [None, None, None, None];
        loop {
            let go: [bool; 4] = std::array::from_fn(|l| failed[l].is_none() && k.t()[l] < t_end[l]);
            if !go.contains(&true) {
                break;
            }
            let out = k.attempt(&lanes, &go);
            if out.contains(&Attempt::Rejected) && out.contains(&Attempt::Accepted) {
                mixed += 1;
            }
            for l in 0..4 {
                match &out[l] {
                    Attempt::Accepted => {
                        solo[l].step(&systems[l]).unwrap();
                        assert_eq!(k.t()[l].to_bits(), solo[l].t().to_bits(), "lane {l}");
                        assert_eq!(bits(&k.y_lane(l)), bits(solo[l].y()), "lane {l}");
                        assert_eq!(counts(k.stats(l)), counts(solo[l].stats()), "lane {l}");
                        let (a, b) = solo[l].last_step();
                        for theta in [0.1, 0.5, 0.9] {
                            let t = a + theta * (b - a);
                            assert_eq!(bits(&k.dense_lane(l, t)), bits(&solo[l].dense(t)));
                        }
                    }
                    Attempt::Failed(e) => {
                        assert_eq!(solo[l].step(&systems[l]), Err(e.clone()), "lane {l}");
                        failed[l] = Some(e.clone());
                    }
                    Attempt::Rejected => assert!(go[l]),
                    Attempt::Idle => assert!(!go[l]),
                }
            }
        }
        assert!(
            mixed > 10,
            "lanes must have rejected while others accepted: {mixed}"
        );
        assert!(failed[2].is_some() && failed.iter().filter(|f| f.is_some()).count() == 1);
        for l in [0, 1, 3] {
            assert!(k.t()[l] >= t_end[l]);
            assert_eq!(counts(k.stats(l)), counts(solo[l].stats()));
        }
    }

    /// `advance_lanes_to` over schedules of different instants per lane gives each
    /// lane's `advance_to`, and restarting one lane leaves the others' bits alone.
    #[test]
    fn lanes_advance_to_their_own_instants_and_restart_alone() {
        let systems = [Sys::VdP(2.0), Sys::VdP(5.0), Sys::VdP(0.1)];
        let ps = [params(1e-7), params(1e-5), params(1e-10)];
        let lanes = PerLane(std::array::from_fn(|l| &systems[l]));
        let t0 = [0.0, 0.5, 1.0];
        let y0 = [[2.0, 0.0], [-1.0, 1.0], [0.3, 0.0]];
        let mut k = LaneDopri5::<2, 3>::new(&lanes, ps, t0, y0);
        let mut solo: Vec<Reference<2>> = (0..3)
            .map(|l| Reference::new(&systems[l], ps[l], t0[l], y0[l]))
            .collect();
        let dt = [0.05, 0.31, 0.017];
        for n in 1..120 {
            // Lane 1 sits out every third round.
            let active = [true, n % 3 != 0, true];
            let target: [f64; 3] = std::array::from_fn(|l| t0[l] + dt[l] * f64::from(n));
            let out = k.advance_lanes_to(&lanes, &active, &target);
            for l in 0..3 {
                if !active[l] {
                    assert!(out[l].is_none());
                    continue;
                }
                let want = solo[l].advance_to(&systems[l], target[l]).unwrap();
                assert_eq!(
                    bits(out[l].as_ref().unwrap().as_ref().unwrap()),
                    bits(&want),
                    "lane {l} n {n}"
                );
            }
            if n == 60 {
                // Lane 0 starts again from where lane 2 stands, with lane 2's system
                // and tolerances (as a lane taking the next unit of work would).
                let (t, y) = (k.t()[2], k.y_lane(2));
                let mut np = ps;
                np[0] = ps[2];
                let mut ny = y0;
                ny[0] = y;
                let swapped = PerLane([&systems[2], &systems[1], &systems[2]]);
                k.restart(&swapped, &[true, false, false], np, [t, 0.0, 0.0], ny);
                solo[0] = Reference::new(&systems[2], ps[2], t, y);
                for (l, s) in solo.iter().enumerate() {
                    assert_eq!(counts(k.stats(l)), counts(s.stats()), "lane {l}");
                }
                // From here lane 0 follows system 2's schedule shifted to its start.
                let mut rest = Vec::new();
                for m in 1..40 {
                    let active = [true, true, true];
                    let target = [
                        t + 0.011 * f64::from(m),
                        t0[1] + dt[1] * f64::from(n + m),
                        t0[2] + dt[2] * f64::from(n + m),
                    ];
                    let out = k.advance_lanes_to(&swapped, &active, &target);
                    let solo_sys = [&systems[2], &systems[1], &systems[2]];
                    for l in 0..3 {
                        let want = solo[l].advance_to(solo_sys[l], target[l]).unwrap();
                        assert_eq!(
                            bits(out[l].as_ref().unwrap().as_ref().unwrap()),
                            bits(&want),
                            "lane {l} m {m}"
                        );
                    }
                    rest.push(out[0].clone());
                }
                assert_eq!(rest.len(), 39);
                break;
            }
        }
    }
}
