//! Dormand-Prince 5(4) with FSAL, PI step-size control and 4th-order dense output,
//! after Hairer, Norsett & Wanner, *Solving ODEs I*, section II.4-II.6 (`DOPRI5`).
//!
//! Each step evaluates six new stages (the seventh is the first of the next step),
//! estimates the local error as the difference of the 5th- and 4th-order solutions,
//! weighted per component by `abs_tol[i] + rel_tol * max(|y_i|, |y_new_i|)` in the RMS
//! norm, and accepts when that norm is at most 1. The next step is
//! `h * clamp(0.9 * err^-(0.2 - 0.75 beta) * err_prev^beta)` with `beta = 0.04`.
//! After each accepted step [`Dopri5::dense`] evaluates the continuous extension
//! anywhere on that step.
//!
//! One implementation, [`LaneDopri5`], integrates `K` independent trajectories in
//! lanes ([`super::lanes`]): each lane has its own time, step, error history,
//! tolerances and statistics, and accepts or rejects its own steps; one attempt
//! evaluates the stages of every active lane together, and a lane that rejects
//! retries on the next attempt while the others go on. [`Dopri5`] is its one-lane
//! instance, so a lane gives, bit for bit, what the one-trajectory run of its
//! system gives (the tests check it).

use super::lanes::{self, LaneSystem, Lanes, One};
use super::{SolverError, Stats, System};
use std::time::Instant;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;

/// Tolerances and limits of a [`Dopri5`] run; validated by [`Dopri5Params::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Params<const N: usize> {
    /// Relative tolerance of the local error, the same for every component.
    pub rel_tol: f64,
    /// Absolute tolerance of the local error per component, in its unit.
    pub abs_tol: [f64; N],
    /// Largest step, s (infinite by default).
    pub h_max: f64,
    /// First step; chosen from the problem (Hairer's `HINIT`) when `None`.
    pub h_init: Option<f64>,
    /// Steps allowed per call of [`Dopri5::advance_to`].
    pub max_steps: u64,
}

impl<const N: usize> Dopri5Params<N> {
    /// The tolerances, with no step bound, the first step chosen from the problem
    /// and 10^8 steps allowed per call.
    ///
    /// # Errors
    ///
    /// [`SolverError::BadParameter`] for a `rel_tol` or a component of `abs_tol`
    /// that is not a finite number > 0.
    pub fn new(rel_tol: f64, abs_tol: [f64; N]) -> Result<Self, SolverError> {
        if !(rel_tol.is_finite() && rel_tol > 0.0) {
            return Err(SolverError::BadParameter {
                name: "rel_tol",
                value: rel_tol,
                allowed: "a finite number > 0",
            });
        }
        if let Some(a) = abs_tol.iter().find(|a| !(a.is_finite() && **a > 0.0)) {
            return Err(SolverError::BadParameter {
                name: "abs_tol",
                value: *a,
                allowed: "finite numbers > 0 for every component",
            });
        }
        Ok(Dopri5Params {
            rel_tol,
            abs_tol,
            h_max: f64::INFINITY,
            h_init: None,
            max_steps: 100_000_000,
        })
    }

    /// With the largest step `h_max`, s (infinite: no bound).
    ///
    /// # Panics
    ///
    /// If `h_max` is not a number > 0 (a negative bound would integrate backwards,
    /// a NaN would drop the bound): a caller's mistake, not an input's.
    pub fn with_h_max(mut self, h_max: f64) -> Self {
        assert!(h_max > 0.0, "h_max = {h_max}: must be a number > 0");
        self.h_max = h_max;
        self
    }

    /// With the first step `h`, s, in place of Hairer's estimate (still bounded by
    /// [`Self::h_max`]).
    ///
    /// # Panics
    ///
    /// If `h` is not a finite number > 0, as [`Self::with_h_max`].
    pub fn with_h_init(mut self, h: f64) -> Self {
        assert!(
            h > 0.0 && h.is_finite(),
            "h_init = {h}: must be a finite number > 0"
        );
        self.h_init = Some(h);
        self
    }
}

/// What one attempted step did in a lane.
#[derive(Debug, Clone, PartialEq)]
pub enum Attempt {
    /// The lane was not asked to step.
    Idle,
    /// The step was accepted: the lane stands at its end, with its dense output.
    Accepted,
    /// The step was rejected: the lane stays, with a smaller step for next time.
    Rejected,
    /// The lane cannot go on (its step underflowed or its state is not finite).
    Failed(SolverError),
}

/// `K` Dormand-Prince integrators in lanes (see the module docs), lane `l`
/// positioned at `(t[l], y[l])` with the dense output of its last accepted step.
#[derive(Debug, Clone)]
pub struct LaneDopri5<const N: usize, const K: usize> {
    params: [Dopri5Params<N>; K],
    /// The tolerances of the lanes, component-major, for the error norm.
    rel_tol: Lanes<K>,
    abs_tol: [Lanes<K>; N],
    t: Lanes<K>,
    y: [Lanes<K>; N],
    /// f(t, y): the first stage of the next step (FSAL).
    f: [Lanes<K>; N],
    h: Lanes<K>,
    t_old: Lanes<K>,
    h_old: Lanes<K>,
    /// Coefficients of the continuous extension on `[t_old, t]`.
    cont: [[Lanes<K>; N]; 5],
    err_old: Lanes<K>,
    last_rejected: [bool; K],
    stats: [Stats; K],
}

impl<const N: usize, const K: usize> LaneDopri5<N, K> {
    /// Start lane `l` at `(t0[l], y0[l])` with `params[l]`.
    pub fn new<S: LaneSystem<N, K>>(
        sys: &S,
        params: [Dopri5Params<N>; K],
        t0: Lanes<K>,
        y0: [[f64; N]; K],
    ) -> Self {
        let mut s = LaneDopri5 {
            params,
            rel_tol: [0.0; K],
            abs_tol: [[0.0; K]; N],
            t: [0.0; K],
            y: [[0.0; K]; N],
            f: [[0.0; K]; N],
            h: [0.0; K],
            t_old: [0.0; K],
            h_old: [0.0; K],
            cont: [[[0.0; K]; N]; 5],
            err_old: [0.0; K],
            last_rejected: [false; K],
            stats: [Stats::default(); K],
        };
        s.restart(sys, &[true; K], params, t0, y0);
        s
    }

    /// Start the lanes in `which` afresh at `(t0[l], y0[l])` with `params[l]`, as
    /// [`Self::new`] would (the others keep going; their entries are ignored).
    pub fn restart<S: LaneSystem<N, K>>(
        &mut self,
        sys: &S,
        which: &[bool; K],
        params: [Dopri5Params<N>; K],
        t0: Lanes<K>,
        y0: [[f64; N]; K],
    ) {
        for l in (0..K).filter(|&l| which[l]) {
            let p = params[l];
            self.params[l] = p;
            self.rel_tol[l] = p.rel_tol;
            for i in 0..N {
                self.abs_tol[i][l] = p.abs_tol[i];
                self.y[i][l] = y0[l][i];
                self.cont[0][i][l] = y0[l][i];
                for c in &mut self.cont[1..] {
                    c[i][l] = 0.0;
                }
            }
            self.t[l] = t0[l];
            self.t_old[l] = t0[l];
            self.h[l] = 0.0;
            self.h_old[l] = 0.0;
            self.err_old[l] = 1e-4;
            self.last_rejected[l] = false;
            self.stats[l] = Stats {
                rhs_evals: 1,
                ..Stats::default()
            };
        }
        let mut f = self.f;
        sys.rhs_lanes(which, &self.t, &self.y, &mut f);
        for l in (0..K).filter(|&l| which[l]) {
            for (mine, new) in self.f.iter_mut().zip(&f) {
                mine[l] = new[l];
            }
        }
        let hinit: [bool; K] = std::array::from_fn(|l| which[l] && params[l].h_init.is_none());
        let mut h = [0.0; K];
        if hinit.contains(&true) {
            h = self.initial_step(sys, &hinit);
        }
        for l in (0..K).filter(|&l| which[l]) {
            let p = &self.params[l];
            self.h[l] = p.h_init.unwrap_or(h[l]).min(p.h_max);
        }
    }

    /// Each lane's time, s: the end of its last accepted step.
    pub fn t(&self) -> &Lanes<K> {
        &self.t
    }

    /// The state of lane `l`.
    pub fn y_lane(&self, l: usize) -> [f64; N] {
        std::array::from_fn(|i| self.y[i][l])
    }

    /// `[t_old, t]` of lane `l`'s last accepted step.
    pub fn last_step(&self, l: usize) -> (f64, f64) {
        (self.t_old[l], self.t[l])
    }

    /// Lane `l`'s statistics so far.
    pub fn stats(&self, l: usize) -> Stats {
        self.stats[l]
    }

    /// Add `wall` to lane `l`'s solver time (the time of an attempt is shared out
    /// by whoever drives the lanes).
    pub fn add_wall(&mut self, l: usize, wall: std::time::Duration) {
        self.stats[l].wall += wall;
    }

    /// Lane `l`'s tolerances and limits.
    pub fn params(&self, l: usize) -> &Dopri5Params<N> {
        &self.params[l]
    }

    /// The continuous extension of lane `l` at `t` in its `[t_old, t]` (4th order).
    #[inline]
    pub fn dense_lane(&self, l: usize, t: f64) -> [f64; N] {
        if self.h_old[l] == 0.0 {
            return self.y_lane(l);
        }
        let theta = (t - self.t_old[l]) / self.h_old[l];
        let theta1 = 1.0 - theta;
        let c = &self.cont;
        let mut out = [0.0; N];
        for i in 0..N {
            out[i] = c[0][i][l]
                + theta
                    * (c[1][i][l]
                        + theta1 * (c[2][i][l] + theta * (c[3][i][l] + theta1 * c[4][i][l])));
        }
        out
    }

    /// One attempted step of every lane in `active`: the stages of all of them
    /// evaluated together, then each lane's own error test. What each lane did.
    pub fn attempt<S: LaneSystem<N, K>>(&mut self, sys: &S, active: &[bool; K]) -> [Attempt; K] {
        #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
        if lanes::use_avx2::<K>() {
            // SAFETY: the CPU has AVX2 (use_avx2 detected it at run time).
            return unsafe { self.attempt_avx2(sys, active) };
        }
        self.attempt_body(sys, active)
    }

    /// [`Self::attempt_body`] compiled for AVX2 (see [`lanes`]).
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    #[target_feature(enable = "avx2")]
    fn attempt_avx2<S: LaneSystem<N, K>>(&mut self, sys: &S, active: &[bool; K]) -> [Attempt; K] {
        self.attempt_body(sys, active)
    }

    /// Step the lanes in `active` until `t[l] >= t_target[l]`, each as
    /// [`Dopri5::advance_to`] would, and return each one's state at its target from
    /// the dense output (`None` for the lanes not asked).
    pub fn advance_lanes_to<S: LaneSystem<N, K>>(
        &mut self,
        sys: &S,
        active: &[bool; K],
        t_target: &Lanes<K>,
    ) -> [Option<Result<[f64; N], SolverError>>; K] {
        let mut out: [Option<Result<[f64; N], SolverError>>; K] = std::array::from_fn(|_| None);
        let mut steps = [0u64; K];
        // The time of the call is shared out by the lanes' attempts (one reading of
        // the clock per call).
        let mut attempts = [0u32; K];
        let start = Instant::now();
        loop {
            let go: [bool; K] =
                std::array::from_fn(|l| active[l] && out[l].is_none() && self.t[l] < t_target[l]);
            if !go.contains(&true) {
                break;
            }
            let done = self.attempt(sys, &go);
            for l in (0..K).filter(|&l| go[l]) {
                attempts[l] += 1;
                match &done[l] {
                    Attempt::Accepted => {
                        steps[l] += 1;
                        if steps[l] > self.params[l].max_steps {
                            out[l] = Some(Err(SolverError::TooManySteps(self.params[l].max_steps)));
                        }
                    }
                    Attempt::Failed(e) => out[l] = Some(Err(e.clone())),
                    Attempt::Rejected | Attempt::Idle => {}
                }
            }
        }
        let total: u32 = attempts.iter().sum();
        if total > 0 {
            let wall = start.elapsed();
            for (s, a) in self.stats.iter_mut().zip(attempts) {
                s.wall += wall * a / total;
            }
        }
        for l in 0..K {
            if active[l] && out[l].is_none() {
                out[l] = Some(self.dense_at(l, t_target[l]));
            }
        }
        out
    }

    /// Lane `l`'s state at `t_target` once it stands at or beyond it.
    ///
    /// # Errors
    ///
    /// A `t_target` before the lane's last step ([`SolverError::BeforeLastStep`]).
    #[inline]
    pub fn dense_at(&self, l: usize, t_target: f64) -> Result<[f64; N], SolverError> {
        if t_target >= self.t_old[l] {
            Ok(self.dense_lane(l, t_target))
        } else {
            // The dense output covers the last step only; earlier states are gone.
            Err(SolverError::BeforeLastStep {
                t: t_target,
                t_old: self.t_old[l],
            })
        }
    }

    #[inline(always)]
    fn attempt_body<S: LaneSystem<N, K>>(&mut self, sys: &S, active: &[bool; K]) -> [Attempt; K] {
        let mut out: [Attempt; K] = std::array::from_fn(|_| Attempt::Idle);
        let (t, y, k1, h) = (self.t, self.y, self.f, self.h);
        let mut run = *active;
        for l in (0..K).filter(|&l| active[l]) {
            if h[l].abs() <= 16.0 * f64::EPSILON * t[l].abs().max(1e-300) {
                out[l] = Attempt::Failed(SolverError::StepTooSmall { t: t[l], h: h[l] });
                run[l] = false;
            }
        }
        if !run.contains(&true) {
            return out;
        }
        let z = [[0.0; K]; N];
        let (mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) = (z, z, z, z, z, z);
        let mut yt = z;
        let mut y_new = z;
        let mut ts = [0.0; K];
        for l in 0..K {
            ts[l] = t[l] + C2 * h[l];
        }
        for i in 0..N {
            for l in 0..K {
                yt[i][l] = y[i][l] + h[l] * A21 * k1[i][l];
            }
        }
        sys.rhs_lanes(&run, &ts, &yt, &mut k2);
        for l in 0..K {
            ts[l] = t[l] + C3 * h[l];
        }
        for i in 0..N {
            for l in 0..K {
                yt[i][l] = y[i][l] + h[l] * (A31 * k1[i][l] + A32 * k2[i][l]);
            }
        }
        sys.rhs_lanes(&run, &ts, &yt, &mut k3);
        for l in 0..K {
            ts[l] = t[l] + C4 * h[l];
        }
        for i in 0..N {
            for l in 0..K {
                yt[i][l] = y[i][l] + h[l] * (A41 * k1[i][l] + A42 * k2[i][l] + A43 * k3[i][l]);
            }
        }
        sys.rhs_lanes(&run, &ts, &yt, &mut k4);
        for l in 0..K {
            ts[l] = t[l] + C5 * h[l];
        }
        for i in 0..N {
            for l in 0..K {
                yt[i][l] = y[i][l]
                    + h[l] * (A51 * k1[i][l] + A52 * k2[i][l] + A53 * k3[i][l] + A54 * k4[i][l]);
            }
        }
        sys.rhs_lanes(&run, &ts, &yt, &mut k5);
        for l in 0..K {
            ts[l] = t[l] + h[l];
        }
        for i in 0..N {
            for l in 0..K {
                yt[i][l] = y[i][l]
                    + h[l]
                        * (A61 * k1[i][l]
                            + A62 * k2[i][l]
                            + A63 * k3[i][l]
                            + A64 * k4[i][l]
                            + A65 * k5[i][l]);
            }
        }
        sys.rhs_lanes(&run, &ts, &yt, &mut k6);
        for i in 0..N {
            for l in 0..K {
                y_new[i][l] = y[i][l]
                    + h[l]
                        * (A71 * k1[i][l]
                            + A73 * k3[i][l]
                            + A74 * k4[i][l]
                            + A75 * k5[i][l]
                            + A76 * k6[i][l]);
            }
        }
        sys.rhs_lanes(&run, &ts, &y_new, &mut k7);

        let mut sum = [0.0; K];
        for i in 0..N {
            for l in 0..K {
                let sk =
                    self.abs_tol[i][l] + self.rel_tol[l] * y[i][l].abs().max(y_new[i][l].abs());
                let e = h[l]
                    * (E1 * k1[i][l]
                        + E3 * k3[i][l]
                        + E4 * k4[i][l]
                        + E5 * k5[i][l]
                        + E6 * k6[i][l]
                        + E7 * k7[i][l]);
                sum[l] += (e / sk) * (e / sk);
            }
        }
        let mut err = [0.0; K];
        for l in 0..K {
            err[l] = (sum[l] / N as f64).sqrt();
        }
        let mut accepted = [false; K];
        for l in (0..K).filter(|&l| run[l]) {
            self.stats[l].rhs_evals += 6;
            let (h, err) = (h[l], err[l]);
            if !err.is_finite() {
                if (0..N).all(|i| y_new[i][l].is_finite()) && h > 0.0 {
                    self.h[l] = h * FAC_MIN;
                    self.stats[l].rejected_steps += 1;
                    self.last_rejected[l] = true;
                    out[l] = Attempt::Rejected;
                } else {
                    out[l] = Attempt::Failed(SolverError::NonFinite(t[l]));
                }
                continue;
            }
            let fac11 = err.powf(0.2 - BETA * 0.75);
            if err <= 1.0 {
                // PI controller (Gustafsson), as in Hairer's DOPRI5.
                let fac = (fac11 / self.err_old[l].powf(BETA) / SAFETY)
                    .clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = (h / fac).min(self.params[l].h_max);
                if self.last_rejected[l] {
                    h_new = h_new.min(h);
                }
                self.err_old[l] = err.max(1e-4);
                accepted[l] = true;
                self.t_old[l] = t[l];
                self.h_old[l] = h;
                self.t[l] = t[l] + h;
                self.h[l] = h_new;
                self.last_rejected[l] = false;
                self.stats[l].accepted_steps += 1;
                out[l] = Attempt::Accepted;
            } else {
                self.h[l] = h / (fac11 / SAFETY).min(1.0 / FAC_MIN);
                self.stats[l].rejected_steps += 1;
                self.last_rejected[l] = true;
                out[l] = Attempt::Rejected;
            }
        }
        // The lanes that accepted stand at the step's end, with the dense output
        // coefficients of the step (Hairer's CONTD5 preparation).
        for i in 0..N {
            for l in 0..K {
                if !accepted[l] {
                    continue;
                }
                let ydiff = y_new[i][l] - y[i][l];
                let bspl = h[l] * k1[i][l] - ydiff;
                self.cont[0][i][l] = y[i][l];
                self.cont[1][i][l] = ydiff;
                self.cont[2][i][l] = bspl;
                self.cont[3][i][l] = ydiff - h[l] * k7[i][l] - bspl;
                self.cont[4][i][l] = h[l]
                    * (D1 * k1[i][l]
                        + D3 * k3[i][l]
                        + D4 * k4[i][l]
                        + D5 * k5[i][l]
                        + D6 * k6[i][l]
                        + D7 * k7[i][l]);
                self.y[i][l] = y_new[i][l];
                self.f[i][l] = k7[i][l];
            }
        }
        out
    }

    /// Hairer's `HINIT` for the lanes in `which`: a first step from the sizes of y,
    /// f and an Euler-step estimate of f'.
    fn initial_step<S: LaneSystem<N, K>>(&mut self, sys: &S, which: &[bool; K]) -> Lanes<K> {
        let mut h = [0.0; K];
        let mut dnf = [0.0; K];
        let mut y1 = self.y;
        let mut t1 = self.t;
        for l in (0..K).filter(|&l| which[l]) {
            let p = &self.params[l];
            let (y, f) = (self.y_lane(l), self.f_lane(l));
            let sk = |i: usize| p.abs_tol[i] + p.rel_tol * y[i].abs();
            let rms = |v: &dyn Fn(usize) -> f64| {
                ((0..N).map(|i| (v(i) / sk(i)).powi(2)).sum::<f64>() / N as f64).sqrt()
            };
            dnf[l] = rms(&|i| f[i]);
            let dny = rms(&|i| y[i]);
            h[l] = if dnf[l] <= 1e-10 || dny <= 1e-10 {
                1e-6
            } else {
                0.01 * dny / dnf[l]
            };
            h[l] = h[l].min(p.h_max);
            for i in 0..N {
                y1[i][l] = y[i] + h[l] * f[i];
            }
            t1[l] = self.t[l] + h[l];
        }
        let mut f1 = [[0.0; K]; N];
        sys.rhs_lanes(which, &t1, &y1, &mut f1);
        for l in (0..K).filter(|&l| which[l]) {
            self.stats[l].rhs_evals += 1;
            let p = &self.params[l];
            let (y, f) = (self.y_lane(l), self.f_lane(l));
            let sk = |i: usize| p.abs_tol[i] + p.rel_tol * y[i].abs();
            let rms = |v: &dyn Fn(usize) -> f64| {
                ((0..N).map(|i| (v(i) / sk(i)).powi(2)).sum::<f64>() / N as f64).sqrt()
            };
            let der2 = rms(&|i| f1[i][l] - f[i]) / h[l];
            let der12 = der2.max(dnf[l]);
            let h1 = if der12 <= 1e-15 {
                (h[l] * 1e-3).max(1e-6)
            } else {
                (0.01 / der12).powf(0.2)
            };
            h[l] = (100.0 * h[l]).min(h1).min(p.h_max);
        }
        h
    }

    fn f_lane(&self, l: usize) -> [f64; N] {
        std::array::from_fn(|i| self.f[i][l])
    }
}

/// A Dormand-Prince integrator positioned at `(t, y)`, with the dense output of its
/// last accepted step `[t_old, t]`: [`LaneDopri5`] with one lane.
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize> {
    lane: LaneDopri5<N, 1>,
}

impl<const N: usize> Dopri5<N> {
    /// Start at `(t0, y0)`.
    pub fn new<S: System<N>>(sys: &S, params: Dopri5Params<N>, t0: f64, y0: [f64; N]) -> Self {
        Dopri5 {
            lane: LaneDopri5::new(&One(sys), [params], [t0], [y0]),
        }
    }

    /// The time, s: the end of the last accepted step.
    pub fn t(&self) -> f64 {
        self.lane.t[0]
    }

    /// The state at [`Self::t`].
    pub fn y(&self) -> &[f64; N] {
        self.lane
            .y
            .as_flattened()
            .try_into()
            .expect("one lane of N components")
    }

    /// `[t_old, t]` of the last accepted step.
    pub fn last_step(&self) -> (f64, f64) {
        self.lane.last_step(0)
    }

    /// Statistics so far; wall time is the time spent stepping (inside
    /// [`Self::step`] and [`Self::advance_to`]).
    pub fn stats(&self) -> Stats {
        self.lane.stats[0]
    }

    /// The tolerances and limits.
    pub fn params(&self) -> &Dopri5Params<N> {
        &self.lane.params[0]
    }

    /// The continuous extension at `t` in `[t_old, t]` (4th order).
    #[inline]
    pub fn dense(&self, t: f64) -> [f64; N] {
        self.lane.dense_lane(0, t)
    }

    /// Step until `t >= t_target` and return the state at `t_target` from the dense
    /// output (the integrator itself may stand a little beyond `t_target`). Times
    /// must not decrease between calls by more than the last step: a `t_target`
    /// before the last step's start is an error, never a silently wrong state.
    ///
    /// # Errors
    ///
    /// [`SolverError::BeforeLastStep`] for such a `t_target`; on the way to it,
    /// [`SolverError::StepTooSmall`] or [`SolverError::NonFinite`] from a step, or
    /// [`SolverError::TooManySteps`] beyond [`Dopri5Params::max_steps`] steps.
    pub fn advance_to<S: System<N>>(
        &mut self,
        sys: &S,
        t_target: f64,
    ) -> Result<[f64; N], SolverError> {
        if self.t() < t_target {
            // One reading of the clock for the steps of the call, not two a step
            // (the clock is not free).
            let start = Instant::now();
            let r = self.steps_to(sys, t_target);
            self.lane.stats[0].wall += start.elapsed();
            r?;
        }
        self.lane.dense_at(0, t_target)
    }

    fn steps_to<S: System<N>>(&mut self, sys: &S, t_target: f64) -> Result<(), SolverError> {
        let mut n = 0u64;
        while self.t() < t_target {
            self.step_untimed(sys)?;
            n += 1;
            if n > self.params().max_steps {
                return Err(SolverError::TooManySteps(self.params().max_steps));
            }
        }
        Ok(())
    }

    /// Take one accepted step (retrying with smaller steps as the control demands).
    ///
    /// # Errors
    ///
    /// [`SolverError::StepTooSmall`] when the retries shrink the step to the float
    /// resolution of `t`, [`SolverError::NonFinite`] when the state blows up.
    pub fn step<S: System<N>>(&mut self, sys: &S) -> Result<(), SolverError> {
        let start = Instant::now();
        let r = self.step_untimed(sys);
        self.lane.stats[0].wall += start.elapsed();
        r
    }

    #[inline]
    fn step_untimed<S: System<N>>(&mut self, sys: &S) -> Result<(), SolverError> {
        loop {
            match self.lane.attempt_body(&One(sys), &[true]) {
                [Attempt::Accepted] => return Ok(()),
                [Attempt::Failed(e)] => return Err(e),
                [Attempt::Rejected | Attempt::Idle] => {}
            }
        }
    }
}
