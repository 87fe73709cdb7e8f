//! The largest Lyapunov exponent by two nearby trajectories with renormalisation
//! (Benettin, Galgani, Giorgilli & Strelcyn, Meccanica 15 (1980) 9-20).
//!
//! A shadow trajectory starts at distance `d0` from the main one. After each
//! interval, at `t_k`, their distance `d_k` is measured in the scaled norm
//!
//! ```text
//! |a - b| = sqrt( sum_i ((a_i - b_i) / scale_i)^2 ),
//! ```
//!
//! and the shadow restarted at `main + d0 (shadow - main) / d_k`, along the current
//! separation, which has turned towards the most expanding direction. Then
//!
//! ```text
//! lambda = (1 / (t_n - t_0)) sum_{k=1}^{n} ln(d_k / d0)     (1/s).
//! ```
//!
//! `d0` must be small enough for the separation to stay in the linear regime over an
//! interval, and large enough that the solver's errors (which differ between the two
//! trajectories, their step sequences differing) are negligible beside it: with
//! absolute tolerance `a` on a component of scale `s`, want `a / s << d0`. Noise
//! comparable to `d0` pulls a negative exponent towards zero (measured on the rotor,
//! see [`ROTOR_D0`]); while `a / s << d0` it cannot make it positive.
//!
//! The observation ([`super::observe`]) measures its exponents from the variational
//! equations ([`super::exponents`]); this module keeps what they share (the scale,
//! `d0`, the warm-up) and, for the tests only, `LyapunovTracker`: the two-trajectory
//! estimate above, the independent reference the variational one is checked
//! against. It is the shadow on its own: it follows a main trajectory that someone
//! else integrates and is told the main state at each renormalisation, where it is
//! restarted as a fresh Dormand-Prince integrator at `(t_k, y)`, with the last step
//! size as its first.
//!
//! # Warm-up
//!
//! The shadow starts displaced equally in every scaled component and needs a few
//! intervals to turn into the most expanding direction; that turning can show as
//! growth (measured ln(d/d0) = +1.9 in the first interval at n = 0, where the true
//! exponent is -0.9/s) and biases a short average by `O(1 / T)`. A tracker built
//! `with_warmup` leaves its first intervals out of the average (so does the
//! variational estimate, [`warmup_for`]):
//! the sum and the time base both start after them.

use crate::model::RotorBearing;
#[cfg(test)]
use crate::{
    config::Params,
    dynamics::run::{solver_params, Simulation},
    dynamics::AnalysisError,
    solver::{Dopri5, Dopri5Params, Stats, System},
};

/// Separation at each renormalisation for the rotor, in units of [`rotor_scale`]
/// (the gap): 1e-3 of a 10 µm gap is 1e-8 m, 1e4 times the default absolute
/// tolerance (1e-3 nm), so that even a separation that shrinks 20-fold over a VC
/// period stays far above the solver noise, and two orders below the contact
/// deflection (~1 µm), where the Hertz force is still linear in the perturbation.
/// Measured at 1200 rpm with the paper's set: 1e-4 and 1e-3 agree within 0.5 % at
/// tight tolerances; at the default ones 1e-4 is already pulled 8 % towards zero by
/// noise, and 1e-2 is 12 % off from nonlinearity.
pub const ROTOR_D0: f64 = 1e-3;

/// Most intervals at the start of an average left out as warm-up (see the module
/// docs); [`warmup_for`] takes a tenth of the intervals up to this.
pub const LYAPUNOV_WARMUP_INTERVALS: usize = 10;

/// The warm-up for an average over `intervals` renormalisations: the first tenth,
/// at most [`LYAPUNOV_WARMUP_INTERVALS`], so that a short average keeps nine
/// tenths of its intervals.
pub fn warmup_for(intervals: usize) -> usize {
    LYAPUNOV_WARMUP_INTERVALS.min(intervals / 10)
}

/// The natural scale of the rotor's state for the separation norm: the gap for
/// displacements (1 µm when there is none), that times the contact-mode angular
/// frequency for velocities.
pub fn rotor_scale(model: &RotorBearing) -> [f64; 4] {
    let x = if model.bearing.gap > 0.0 {
        model.bearing.gap
    } else {
        1e-6
    };
    let v = x * model.contact_mode_omega();
    [x, x, v, v]
}

/// A shadow trajectory that follows a main one at a renormalised distance and
/// accumulates the log growth of their separation (see the module docs); the tests'
/// reference.
#[cfg(test)]
#[derive(Debug, Clone)]
pub struct LyapunovTracker<S = RotorBearing, const N: usize = 4> {
    sys: S,
    params: Dopri5Params<N>,
    shadow: Dopri5<N>,
    scale: [f64; N],
    d0: f64,
    log_sum: f64,
    /// Start of the averaged time: the start, or the end of the warm-up.
    t_start: f64,
    t_last: f64,
    intervals: usize,
    /// Intervals left out of the average at the start.
    warmup: usize,
    /// Costs of the shadow integrators already replaced.
    retired: Stats,
}

#[cfg(test)]
impl<S: System<N>, const N: usize> LyapunovTracker<S, N> {
    /// Start a shadow at `d0` from `main_state` at time `t`, displaced equally in
    /// every scaled component; every interval counts (no warm-up).
    ///
    /// # Errors
    ///
    /// [`AnalysisError::BadArgument`] for a `scale` component or a `d0` that is not
    /// a finite number > 0.
    pub fn new(
        sys: S,
        params: Dopri5Params<N>,
        t: f64,
        main_state: &[f64; N],
        scale: [f64; N],
        d0: f64,
    ) -> Result<Self, AnalysisError> {
        let bad = |name, value, allowed| AnalysisError::BadArgument {
            what: "Lyapunov tracker",
            name,
            value,
            allowed,
        };
        if let Some(s) = scale.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
            return Err(bad("scale", *s, "finite numbers > 0 for every component"));
        }
        if !(d0.is_finite() && d0 > 0.0) {
            return Err(bad("d0", d0, "a finite number > 0"));
        }
        let dir = [1.0 / (N as f64).sqrt(); N];
        let y = displaced(main_state, &dir, &scale, d0);
        let shadow = Dopri5::new(&sys, params, t, y);
        Ok(LyapunovTracker {
            sys,
            params,
            shadow,
            scale,
            d0,
            log_sum: 0.0,
            t_start: t,
            t_last: t,
            intervals: 0,
            warmup: 0,
            retired: Stats::default(),
        })
    }

    /// Leave the first `intervals` renormalisations out of the average (see the
    /// module docs; [`warmup_for`] is the observation's choice).
    pub fn with_warmup(mut self, intervals: usize) -> Self {
        self.warmup = intervals;
        self
    }

    /// Advance the shadow to `t`, where the main trajectory is at `main_state`;
    /// add `ln(d / d0)` (after the warm-up) and restart the shadow at `d0` along the
    /// separation. Returns `ln(d / d0)` of this interval.
    pub(crate) fn renormalise_at(
        &mut self,
        main_state: &[f64; N],
        t: f64,
    ) -> Result<f64, AnalysisError> {
        if t.is_nan() || t <= self.t_last {
            return Err(AnalysisError::BadArgument {
                what: "Lyapunov tracker",
                name: "t",
                value: t,
                allowed: "a time after the previous renormalisation",
            });
        }
        let y = self.shadow.advance_to(&self.sys, t)?;
        let mut sep = [0.0; N];
        let mut d2 = 0.0;
        for i in 0..N {
            sep[i] = (y[i] - main_state[i]) / self.scale[i];
            d2 += sep[i] * sep[i];
        }
        let d = d2.sqrt();
        if !d.is_finite() {
            return Err(AnalysisError::NonFinite {
                what: "the separation of the Lyapunov shadow",
                t,
            });
        }
        let growth = (d / self.d0).ln();
        if d > 0.0 {
            for s in sep.iter_mut() {
                *s /= d;
            }
        } else {
            // The trajectories merged (contraction beyond the float resolution):
            // ln 0 = -inf is the honest growth; go on along the first direction.
            sep = [1.0 / (N as f64).sqrt(); N];
        }
        let restart = displaced(main_state, &sep, &self.scale, self.d0);
        let (a, b) = self.shadow.last_step();
        let mut p = self.params;
        if b > a {
            p = p.with_h_init(b - a);
        }
        self.retired = self.retired.merged(self.shadow.stats());
        self.shadow = Dopri5::new(&self.sys, p, t, restart);
        self.intervals += 1;
        if self.intervals <= self.warmup {
            self.t_start = t;
        } else {
            self.log_sum += growth;
        }
        self.t_last = t;
        Ok(growth)
    }

    /// The estimate so far, 1/s; `NaN` until an interval after the warm-up is done.
    pub fn exponent(&self) -> f64 {
        if self.intervals <= self.warmup {
            return f64::NAN;
        }
        self.log_sum / (self.t_last - self.t_start)
    }

    /// Renormalisations so far, the warm-up included.
    pub fn intervals(&self) -> usize {
        self.intervals
    }

    /// Time averaged over so far (after the warm-up), s.
    pub fn duration(&self) -> f64 {
        self.t_last - self.t_start
    }

    /// The shadow's solver costs (all its restarts).
    pub fn stats(&self) -> Stats {
        self.retired.merged(self.shadow.stats())
    }
}

#[cfg(test)]
impl LyapunovTracker<RotorBearing, 4> {
    /// A tracker for a running rotor simulation, whose main trajectory is at
    /// `main_state` at time `t` (e.g. the first instant of a Poincaré section):
    /// the same model and tolerances, the [`rotor_scale`], separation `d0` in those
    /// units ([`ROTOR_D0`] is a good choice).
    pub(crate) fn for_rotor(
        sim: &Simulation,
        params: &Params,
        t: f64,
        main_state: &crate::model::State,
        d0: f64,
    ) -> Result<Self, AnalysisError> {
        let model = sim.model.clone();
        let sp = solver_params(&model, params);
        let scale = rotor_scale(&model);
        LyapunovTracker::new(model, sp, t, main_state, scale, d0)
    }
}

#[cfg(test)]
fn displaced<const N: usize>(y: &[f64; N], dir: &[f64; N], scale: &[f64; N], d0: f64) -> [f64; N] {
    let mut out = *y;
    for i in 0..N {
        out[i] += d0 * dir[i] * scale[i];
    }
    out
}

#[cfg(test)]
mod tests {
    //! References: the Lorenz system's known exponent, and damped linear
    //! oscillators whose exponent is the real part of their eigenvalues.
    use super::*;
    use crate::dynamics::poincare::{section, SectionPeriod};
    use crate::dynamics::test_systems::{largest_lyapunov, rotor_floquet};

    struct Lorenz;
    impl System<3> for Lorenz {
        fn rhs(&self, _t: f64, y: &[f64; 3], dy: &mut [f64; 3]) {
            let (s, r, b) = (10.0, 28.0, 8.0 / 3.0);
            dy[0] = s * (y[1] - y[0]);
            dy[1] = y[0] * (r - y[2]) - y[1];
            dy[2] = y[0] * y[1] - b * y[2];
        }
    }

    /// x'' + 2 zeta w x' + w^2 x = f cos(W t).
    struct Oscillator {
        zeta: f64,
        w: f64,
        f: f64,
        big_w: f64,
    }
    impl System<2> for Oscillator {
        fn rhs(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
            dy[0] = y[1];
            dy[1] = self.f * (self.big_w * t).cos()
                - 2.0 * self.zeta * self.w * y[1]
                - self.w * self.w * y[0];
        }
    }

    #[test]
    fn lorenz_exponent_is_0_906() {
        // The reference 0.9056 (Sprott, "Chaos and Time-Series Analysis", 2003) is
        // the infinite-time value; a finite average over T = 400 fluctuates with
        // the start: over 16 starts on the attractor this code gave mean 0.9064,
        // standard deviation 0.006. +-0.05 is about 8 of those, and still fails a
        // time base off by 6 %, a separation saturating on the attractor (which
        // pulls the estimate down), or solver error comparable to d0. Solver error
        // (rel 1e-11 on |y| ~ 20, i.e. 2e-10 per step) is 1e-4 of d0 = 1e-6.
        let p = Dopri5Params::new(1e-11, [1e-11; 3]).unwrap();
        // Onto the attractor first.
        let mut s = Dopri5::new(&Lorenz, p, 0.0, [1.0, 1.0, 1.0]);
        let y0 = s.advance_to(&Lorenz, 50.0).unwrap();
        let est = largest_lyapunov(&Lorenz, p, (50.0, y0), [1.0; 3], 1e-6, 0.2, 2000);
        eprintln!(
            "Lorenz: lambda = {} over {} s, {}",
            est.exponent, est.duration, est.stats
        );
        assert!((est.exponent - 0.906).abs() < 0.05, "{est:?}");
        assert_eq!(est.intervals, 2000);
        assert!((est.duration - 400.0).abs() < 1e-9);
    }

    /// For a linear system the renormalisations telescope: lambda_T =
    /// ln(|Phi(T) v| / |v|) / T exactly, and with the eigenvector matrix V in the
    /// scaled norm, e^{-zeta w T} / cond(V) <= |Phi(T) v| / |v| <= e^{-zeta w T}
    /// cond(V). So |lambda_T + zeta w| <= ln cond(V) / T.
    fn eigen_bound(zeta: f64, t: f64) -> f64 {
        // Scaled by (1, w), the eigenvectors are (1, -zeta +- i sqrt(1 - zeta^2)); the
        // 2x2 real matrix of the pair is [[1, 0], [-zeta, sqrt(1 - zeta^2)]].
        let m = nalgebra::Matrix2::new(1.0, 0.0, -zeta, (1.0 - zeta * zeta).sqrt());
        let sv = m.singular_values();
        (sv.max() / sv.min()).ln() / t
    }

    #[test]
    fn damped_oscillator_exponent_is_minus_zeta_omega() {
        let osc = Oscillator {
            zeta: 0.05,
            w: 2.0 * std::f64::consts::PI,
            f: 0.0,
            big_w: 0.0,
        };
        let p = Dopri5Params::new(1e-12, [1e-12; 2]).unwrap();
        let t = 100.0;
        let est = largest_lyapunov(&osc, p, (0.0, [1.0, 0.0]), [1.0, osc.w], 1e-6, 0.5, 200);
        let want = -osc.zeta * osc.w;
        let bound = eigen_bound(osc.zeta, t);
        eprintln!(
            "damped: lambda = {} (analytic {want}, bound {bound})",
            est.exponent
        );
        // The bound is 1e-3 here; the solver (tol 1e-12 beside d0 = 1e-6) adds
        // ~1e-6 per interval to ln d, i.e. 1e-6 * 200 / 100 in lambda.
        assert!((est.exponent - want).abs() < bound + 1e-5, "{est:?}");
        assert!(bound < 0.01 * want.abs());
    }

    #[test]
    fn forced_oscillator_has_the_same_exponent() {
        // The separation of two forced trajectories obeys the unforced equation.
        let osc = Oscillator {
            zeta: 0.05,
            w: 2.0 * std::f64::consts::PI,
            f: 30.0,
            big_w: 3.7,
        };
        let p = Dopri5Params::new(1e-12, [1e-12; 2]).unwrap();
        let t = 100.0;
        let est = largest_lyapunov(&osc, p, (0.0, [0.3, 0.0]), [1.0, osc.w], 1e-6, 0.5, 200);
        let want = -osc.zeta * osc.w;
        eprintln!("forced: lambda = {} (analytic {want})", est.exponent);
        // As above; the forced response (amplitude ~1) adds rounding of 1e-12 of
        // itself per step against d0 = 1e-6: still ~1e-6 per interval.
        assert!(
            (est.exponent - want).abs() < eigen_bound(osc.zeta, t) + 1e-5,
            "{est:?}"
        );
    }

    #[test]
    fn warm_up_intervals_leave_the_average() {
        // Naive reference: the growths renormalise_at returns, summed by hand after
        // the warm-up and divided by the time after it. The warm-up must not change
        // the shadow (the growths of two trackers, with and without, agree bit for
        // bit), only what is averaged, and the estimate is NaN until one interval
        // after the warm-up is done.
        let make = || Oscillator {
            zeta: 0.05,
            w: 2.0 * std::f64::consts::PI,
            f: 30.0,
            big_w: 3.7,
        };
        let osc = make();
        let p = Dopri5Params::new(1e-10, [1e-10; 2]).unwrap();
        let (t0, y0, dt, n, w) = (0.0, [0.3, 0.0], 0.5, 40, 4);
        let scale = [1.0, osc.w];
        let mut plain = LyapunovTracker::new(make(), p, t0, &y0, scale, 1e-6).unwrap();
        let mut warm = LyapunovTracker::new(make(), p, t0, &y0, scale, 1e-6)
            .unwrap()
            .with_warmup(w);
        let mut main = Dopri5::new(&osc, p, t0, y0);
        let mut growths = vec![];
        for k in 1..=n {
            let t = t0 + k as f64 * dt;
            let y = main.advance_to(&osc, t).unwrap();
            let g = plain.renormalise_at(&y, t).unwrap();
            assert_eq!(warm.renormalise_at(&y, t).unwrap(), g);
            growths.push(g);
            assert_eq!(warm.exponent().is_nan(), k <= w, "interval {k}");
        }
        let want = growths[w..].iter().sum::<f64>() / ((n - w) as f64 * dt);
        assert!((warm.exponent() - want).abs() <= 1e-12 * want.abs());
        assert_eq!(warm.intervals(), n);
        assert!((warm.duration() - (n - w) as f64 * dt).abs() < 1e-12);
        let all = growths.iter().sum::<f64>() / (n as f64 * dt);
        assert!((plain.exponent() - all).abs() <= 1e-12 * all.abs());
        // The observation's choice: a tenth, at most ten.
        assert_eq!(
            [
                warmup_for(0),
                warmup_for(99),
                warmup_for(100),
                warmup_for(5000)
            ],
            [0, 9, 10, LYAPUNOV_WARMUP_INTERVALS]
        );
    }

    #[test]
    fn tracker_on_a_periodic_rotor_response_matches_its_floquet_exponent() {
        // The paper's set at 1200 rpm responds periodically with the forcing period
        // T_F = 2 T_r = 7 T_vc (checked below). The reference is the largest Floquet
        // exponent of that orbit, -c/2m + ln rho(Psi(T_F)) / T_F, from the
        // variational equations ([`rotor_floquet`], independent of the tracker: no
        // second trajectory, no renormalisation). Structure check: the substitution makes
        // the linear system Hamiltonian (the contact force is a gradient), so
        // det Psi(T_F) = exp(trace(A + c/2m I) T_F) = 1, and the rotor's exponent can
        // be no lower than -c/2m.
        let mut params = Params::paper();
        params.operating.speed_rpm = 1200.0;
        assert_eq!(
            params.operating.model,
            crate::config::ContactModel::Improved
        );
        let mut sim = Simulation::new(&params);
        let m = sim.model.clone();
        let t_vc = SectionPeriod::Vc.seconds(&m);
        let t_f = SectionPeriod::Forcing.seconds(&m);
        assert!((t_f - 7.0 * t_vc).abs() < 1e-12 * t_f, "T_F = 7 T_vc");
        // Let the transient from rest decay (e^{-208 * 0.5} = 1e-45).
        let t0 = 0.5;
        let y0 = sim.advance_to(t0).unwrap();

        // Tracker at the defaults the sweep uses, renormalised at 300 VC instants.
        let mut tr = LyapunovTracker::for_rotor(&sim, &params, t0, &y0, ROTOR_D0).unwrap();
        let n = 300;
        let pts = section(&mut sim, t0 + t_vc, t_vc, n).unwrap();
        for (k, y) in pts.iter().enumerate() {
            tr.renormalise_at(y, t0 + (k + 1) as f64 * t_vc).unwrap();
        }
        let lambda = tr.exponent();

        let f = rotor_floquet(&m, t0, y0);
        // The orbit closes after T_F (to 1e-6 of the gap: what is left of the
        // transient and the solver error), so its Floquet exponents are the
        // exponents of the response.
        assert!(f.closure_m < 1e-6 * rotor_scale(&m)[0], "not T_F-periodic");
        let (reference, det, rate) = (f.exponent, f.det, f.damping_rate);
        eprintln!(
            "rotor 1200 rpm: tracker {lambda} 1/s, Floquet {reference} 1/s, det {det}, -c/2m {}, {}",
            -rate,
            tr.stats()
        );
        // det = 1 up to the integration error of the 16 Psi entries (tol 1e-11).
        assert!((det - 1.0).abs() < 1e-6, "det Psi(T_F) = {det}");
        assert!(reference >= -rate);
        // The renormalised growth of a linear periodic system over T = 300 T_vc =
        // 43 T_F is ln rho / T_F + ln(|c_1 v_1|) / T, a constant offset from the
        // start vector's expansion in non-orthogonal Floquet vectors, over T.
        // Measured: 1.0 % at T = 4.3 s, 0.5 % at 3 T (the remainder being the
        // default tolerances' noise at ROTOR_D0, 0.4 % against tight ones). 1.5 %
        // keeps the run at 4.3 s; the damping bound -c/2m is 20 % away.
        assert!(
            (lambda - reference).abs() < 0.015 * reference.abs(),
            "{lambda} vs {reference}"
        );
        assert_eq!(tr.intervals(), n);
        // Going back in time is refused.
        assert!(tr.renormalise_at(&y0, t0).is_err());
    }
}
