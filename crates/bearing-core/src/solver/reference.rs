//! Today's one-trajectory Dormand-Prince as it was before the lanes (commit
//! 1f4554e), kept for the tests only: the kernel's one-lane and many-lane runs must
//! give its bits.

use super::{Dopri5Params, SolverError, Stats, System};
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

/// A Dormand-Prince integrator positioned at `(t, y)`, with the dense output of its
/// last accepted step `[t_old, t]`.
#[derive(Debug, Clone)]
pub struct Reference<const N: usize> {
    params: Dopri5Params<N>,
    t: f64,
    y: [f64; N],
    /// f(t, y): the first stage of the next step (FSAL).
    f: [f64; N],
    h: f64,
    t_old: f64,
    h_old: f64,
    /// Coefficients of the continuous extension on `[t_old, t]`.
    cont: [[f64; N]; 5],
    err_old: f64,
    last_rejected: bool,
    stats: Stats,
}

impl<const N: usize> Reference<N> {
    /// Start at `(t0, y0)`.
    pub fn new<S: System<N>>(sys: &S, params: Dopri5Params<N>, t0: f64, y0: [f64; N]) -> Self {
        let mut f = [0.0; N];
        sys.rhs(t0, &y0, &mut f);
        let mut s = Reference {
            params,
            t: t0,
            y: y0,
            f,
            h: 0.0,
            t_old: t0,
            h_old: 0.0,
            cont: [y0, [0.0; N], [0.0; N], [0.0; N], [0.0; N]],
            err_old: 1e-4,
            last_rejected: false,
            stats: Stats {
                rhs_evals: 1,
                ..Stats::default()
            },
        };
        s.h = match params.h_init {
            Some(h) => h,
            None => s.initial_step(sys),
        }
        .min(params.h_max);
        s
    }

    pub fn t(&self) -> f64 {
        self.t
    }

    pub fn y(&self) -> &[f64; N] {
        &self.y
    }

    /// `[t_old, t]` of the last accepted step.
    pub fn last_step(&self) -> (f64, f64) {
        (self.t_old, self.t)
    }

    /// Statistics so far; wall time is the time spent inside [`Self::step`].
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// The continuous extension at `t` in `[t_old, t]` (4th order).
    #[inline]
    pub fn dense(&self, t: f64) -> [f64; N] {
        if self.h_old == 0.0 {
            return self.y;
        }
        let theta = (t - self.t_old) / self.h_old;
        let theta1 = 1.0 - theta;
        let c = &self.cont;
        let mut out = [0.0; N];
        for i in 0..N {
            out[i] = c[0][i]
                + theta * (c[1][i] + theta1 * (c[2][i] + theta * (c[3][i] + theta1 * c[4][i])));
        }
        out
    }

    /// Step until `t >= t_target` and return the state at `t_target` from the dense
    /// output (the integrator itself may stand a little beyond `t_target`). Times
    /// must not decrease between calls by more than the last step: a `t_target`
    /// before the last step's start is an error, never a silently wrong state.
    pub fn advance_to<S: System<N>>(
        &mut self,
        sys: &S,
        t_target: f64,
    ) -> Result<[f64; N], SolverError> {
        let mut n = 0u64;
        while self.t < t_target {
            self.step(sys)?;
            n += 1;
            if n > self.params.max_steps {
                return Err(SolverError::TooManySteps(self.params.max_steps));
            }
        }
        if t_target >= self.t_old {
            Ok(self.dense(t_target))
        } else {
            // The dense output covers the last step only; earlier states are gone.
            Err(SolverError::BeforeLastStep {
                t: t_target,
                t_old: self.t_old,
            })
        }
    }

    /// Take one accepted step (retrying with smaller steps as the control demands).
    pub fn step<S: System<N>>(&mut self, sys: &S) -> Result<(), SolverError> {
        let start = Instant::now();
        let r = self.step_inner(sys);
        self.stats.wall += start.elapsed();
        r
    }

    fn step_inner<S: System<N>>(&mut self, sys: &S) -> Result<(), SolverError> {
        let (t, y, k1) = (self.t, self.y, self.f);
        let (mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) =
            ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        let mut yt = [0.0; N];
        let mut y_new = [0.0; N];
        loop {
            let h = self.h;
            if h.abs() <= 16.0 * f64::EPSILON * t.abs().max(1e-300) {
                return Err(SolverError::StepTooSmall { t, h });
            }
            for i in 0..N {
                yt[i] = y[i] + h * A21 * k1[i];
            }
            sys.rhs(t + C2 * h, &yt, &mut k2);
            for i in 0..N {
                yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
            }
            sys.rhs(t + C3 * h, &yt, &mut k3);
            for i in 0..N {
                yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
            }
            sys.rhs(t + C4 * h, &yt, &mut k4);
            for i in 0..N {
                yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
            }
            sys.rhs(t + C5 * h, &yt, &mut k5);
            for i in 0..N {
                yt[i] = y[i]
                    + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
            }
            sys.rhs(t + h, &yt, &mut k6);
            for i in 0..N {
                y_new[i] = y[i]
                    + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
            }
            sys.rhs(t + h, &y_new, &mut k7);
            self.stats.rhs_evals += 6;

            let mut sum = 0.0;
            for i in 0..N {
                let sk =
                    self.params.abs_tol[i] + self.params.rel_tol * y[i].abs().max(y_new[i].abs());
                let e = h
                    * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                sum += (e / sk) * (e / sk);
            }
            let err = (sum / N as f64).sqrt();
            if !err.is_finite() {
                if y_new.iter().all(|v| v.is_finite()) && self.h > 0.0 {
                    self.h *= FAC_MIN;
                    self.stats.rejected_steps += 1;
                    self.last_rejected = true;
                    continue;
                }
                return Err(SolverError::NonFinite(t));
            }

            let fac11 = err.powf(0.2 - BETA * 0.75);
            if err <= 1.0 {
                // PI controller (Gustafsson), as in Hairer's DOPRI5.
                let fac =
                    (fac11 / self.err_old.powf(BETA) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = (h / fac).min(self.params.h_max);
                if self.last_rejected {
                    h_new = h_new.min(h);
                }
                self.err_old = err.max(1e-4);
                // Dense output coefficients (Hairer's CONTD5 preparation).
                for i in 0..N {
                    let ydiff = y_new[i] - y[i];
                    let bspl = h * k1[i] - ydiff;
                    self.cont[0][i] = y[i];
                    self.cont[1][i] = ydiff;
                    self.cont[2][i] = bspl;
                    self.cont[3][i] = ydiff - h * k7[i] - bspl;
                    self.cont[4][i] = h
                        * (D1 * k1[i]
                            + D3 * k3[i]
                            + D4 * k4[i]
                            + D5 * k5[i]
                            + D6 * k6[i]
                            + D7 * k7[i]);
                }
                self.t_old = t;
                self.h_old = h;
                self.t = t + h;
                self.y = y_new;
                self.f = k7;
                self.h = h_new;
                self.last_rejected = false;
                self.stats.accepted_steps += 1;
                return Ok(());
            }
            self.h = h / (fac11 / SAFETY).min(1.0 / FAC_MIN);
            self.stats.rejected_steps += 1;
            self.last_rejected = true;
        }
    }

    /// Hairer's `HINIT`: a first step from the sizes of y, f and an Euler-step estimate
    /// of f'.
    fn initial_step<S: System<N>>(&mut self, sys: &S) -> f64 {
        let p = &self.params;
        let sk = |i: usize| p.abs_tol[i] + p.rel_tol * self.y[i].abs();
        let rms = |v: &dyn Fn(usize) -> f64| {
            ((0..N).map(|i| (v(i) / sk(i)).powi(2)).sum::<f64>() / N as f64).sqrt()
        };
        let dnf = rms(&|i| self.f[i]);
        let dny = rms(&|i| self.y[i]);
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            0.01 * dny / dnf
        };
        h = h.min(p.h_max);
        let y1: [f64; N] = std::array::from_fn(|i| self.y[i] + h * self.f[i]);
        let mut f1 = [0.0; N];
        sys.rhs(self.t + h, &y1, &mut f1);
        self.stats.rhs_evals += 1;
        let der2 = rms(&|i| f1[i] - self.f[i]) / h;
        let der12 = der2.max(dnf);
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h).min(h1).min(p.h_max)
    }
}
