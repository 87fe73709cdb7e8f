//! ODE solvers for `y' = f(t, y)` on fixed-size states: Dormand-Prince 5(4) with PI
//! step control and dense output ([`Dopri5`]), and classical fixed-step RK4 ([`rk4`])
//! for cross-checks. The solver knows no bearing: a [`System`] writes its derivative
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
mod rk4;

pub use dopri5::{Dopri5, Dopri5Params};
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
    pub accepted_steps: u64,
    pub rejected_steps: u64,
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
    #[error("solver: {name} = {value} is not allowed; {allowed}")]
    BadParameter {
        name: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("solver: step size {h:e} s at t = {t} s fell below the floor of the float resolution")]
    StepTooSmall { t: f64, h: f64 },
    #[error("solver: more than {0} steps")]
    TooManySteps(u64),
    #[error("solver: the state is no longer finite at t = {0} s")]
    NonFinite(f64),
    #[error("solver: t = {t} s lies before the last step, which starts at {t_old} s; dense output covers only the last step")]
    BeforeLastStep { t: f64, t_old: f64 },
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
