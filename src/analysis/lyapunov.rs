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
//! [`LyapunovTracker`] is the shadow on its own: it follows a main trajectory that
//! someone else integrates (the sweep's [`Simulation`], sampled at Poincaré instants),
//! and is told the main state at each renormalisation. [`largest_lyapunov`] drives a
//! main trajectory and a tracker for a given system. The shadow is restarted at each
//! renormalisation as a fresh Dormand-Prince integrator at `(t_k, y)`, with the last
//! step size as its first: no allocation, no re-derivation of the model, and the
//! result depends on nothing but the inputs.

use super::run::{solver_params, Simulation};
use crate::config::Params;
use crate::model::RotorBearing;
use crate::solver::{Dopri5, Dopri5Params, SolverError, Stats, System};

/// Separation at each renormalisation for the rotor, in units of [`rotor_scale`]
/// (the gap): 1e-3 of a 10 µm gap is 1e-8 m, 1e4 times the default absolute
/// tolerance (1e-3 nm), so that even a separation that shrinks 20-fold over a VC
/// period stays far above the solver noise, and two orders below the contact
/// deflection (~1 µm), where the Hertz force is still linear in the perturbation.
/// Measured at 1200 rpm with the paper's set: 1e-4 and 1e-3 agree within 0.5 % at
/// tight tolerances; at the default ones 1e-4 is already pulled 8 % towards zero by
/// noise, and 1e-2 is 12 % off from nonlinearity.
pub const ROTOR_D0: f64 = 1e-3;

/// The result of [`largest_lyapunov`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LyapunovEstimate {
    /// The largest exponent, 1/s.
    pub exponent: f64,
    /// Time averaged over, s.
    pub duration: f64,
    pub intervals: usize,
    /// Both trajectories' solver costs together.
    pub stats: Stats,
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
/// accumulates the log growth of their separation (see the module docs).
#[derive(Debug, Clone)]
pub struct LyapunovTracker<S = RotorBearing, const N: usize = 4> {
    sys: S,
    params: Dopri5Params<N>,
    shadow: Dopri5<N>,
    scale: [f64; N],
    d0: f64,
    log_sum: f64,
    t_start: f64,
    t_last: f64,
    intervals: usize,
    /// Costs of the shadow integrators already replaced.
    retired: Stats,
}

impl<S: System<N>, const N: usize> LyapunovTracker<S, N> {
    /// Start a shadow at `d0` from `main_state` at time `t`, displaced equally in
    /// every scaled component.
    pub fn new(
        sys: S,
        params: Dopri5Params<N>,
        t: f64,
        main_state: &[f64; N],
        scale: [f64; N],
        d0: f64,
    ) -> Result<Self, SolverError> {
        if let Some(s) = scale.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
            return Err(SolverError::BadParameter {
                name: "scale",
                value: *s,
                allowed: "finite numbers > 0 for every component",
            });
        }
        if !(d0.is_finite() && d0 > 0.0) {
            return Err(SolverError::BadParameter {
                name: "d0",
                value: d0,
                allowed: "a finite number > 0",
            });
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
            retired: Stats::default(),
        })
    }

    /// Advance the shadow to `t`, where the main trajectory is at `main_state`;
    /// add `ln(d / d0)` and restart the shadow at `d0` along the separation. Returns
    /// `ln(d / d0)` of this interval.
    pub fn renormalise_at(&mut self, main_state: &[f64; N], t: f64) -> Result<f64, SolverError> {
        if t.is_nan() || t <= self.t_last {
            return Err(SolverError::BadParameter {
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
            return Err(SolverError::NonFinite(t));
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
        self.log_sum += growth;
        self.t_last = t;
        self.intervals += 1;
        Ok(growth)
    }

    /// The estimate so far, 1/s; `NaN` before the first renormalisation.
    pub fn exponent(&self) -> f64 {
        if self.intervals == 0 {
            return f64::NAN;
        }
        self.log_sum / (self.t_last - self.t_start)
    }

    pub fn intervals(&self) -> usize {
        self.intervals
    }

    /// Time averaged over so far, s.
    pub fn duration(&self) -> f64 {
        self.t_last - self.t_start
    }

    /// The shadow's solver costs (all its restarts).
    pub fn stats(&self) -> Stats {
        self.retired.merged(self.shadow.stats())
    }
}

impl LyapunovTracker<RotorBearing, 4> {
    /// A tracker for a running rotor simulation, whose main trajectory is at
    /// `main_state` at time `t` (e.g. the first instant of a Poincaré section):
    /// the same model and tolerances, the [`rotor_scale`], separation `d0` in those
    /// units ([`ROTOR_D0`] is a good choice).
    pub fn for_rotor(
        sim: &Simulation,
        params: &Params,
        t: f64,
        main_state: &[f64; 4],
        d0: f64,
    ) -> Result<Self, SolverError> {
        let model = sim.model.clone();
        let sp = solver_params(&model, params);
        let scale = rotor_scale(&model);
        LyapunovTracker::new(model, sp, t, main_state, scale, d0)
    }
}

fn displaced<const N: usize>(y: &[f64; N], dir: &[f64; N], scale: &[f64; N], d0: f64) -> [f64; N] {
    let mut out = *y;
    for i in 0..N {
        out[i] += d0 * dir[i] * scale[i];
    }
    out
}

/// A system by reference, so that [`largest_lyapunov`] can lend its caller's system
/// to a tracker.
struct ByRef<'a, S>(&'a S);

impl<const N: usize, S: System<N>> System<N> for ByRef<'_, S> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        self.0.rhs(t, y, dy)
    }
}

/// The largest Lyapunov exponent of `sys` along the trajectory from `(t0, y0)`:
/// `n_intervals` renormalisations `interval` apart, separation `d0` in the norm
/// scaled by `scale` (see the module docs). The estimate includes the first
/// intervals, in which the separation turns from its start direction (equal in every
/// scaled component) to the most expanding one; that biases it by
/// `O(1 / (n_intervals interval))`.
#[allow(clippy::too_many_arguments)] // the signature the sweep and the tests share
pub fn largest_lyapunov<const N: usize, S: System<N>>(
    sys: &S,
    params: Dopri5Params<N>,
    t0: f64,
    y0: [f64; N],
    scale: [f64; N],
    d0: f64,
    interval: f64,
    n_intervals: usize,
) -> Result<LyapunovEstimate, SolverError> {
    if !(interval.is_finite() && interval > 0.0) {
        return Err(SolverError::BadParameter {
            name: "interval",
            value: interval,
            allowed: "a finite number > 0",
        });
    }
    if n_intervals == 0 {
        return Err(SolverError::BadParameter {
            name: "n_intervals",
            value: 0.0,
            allowed: "at least 1",
        });
    }
    let mut main = Dopri5::new(sys, params, t0, y0);
    let mut tracker = LyapunovTracker::new(ByRef(sys), params, t0, &y0, scale, d0)?;
    for k in 1..=n_intervals {
        // t_k from k, so long runs do not drift.
        let t = t0 + k as f64 * interval;
        let y = main.advance_to(sys, t)?;
        tracker.renormalise_at(&y, t)?;
    }
    Ok(LyapunovEstimate {
        exponent: tracker.exponent(),
        duration: tracker.duration(),
        intervals: tracker.intervals(),
        stats: main.stats().merged(tracker.stats()),
    })
}

#[cfg(test)]
mod tests {
    //! References: the Lorenz system's known exponent, and damped linear
    //! oscillators whose exponent is the real part of their eigenvalues.
    use super::*;
    use crate::analysis::poincare::{section, SectionPeriod};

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
        let est = largest_lyapunov(&Lorenz, p, 50.0, y0, [1.0; 3], 1e-6, 0.2, 2000).unwrap();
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
        let est = largest_lyapunov(&osc, p, 0.0, [1.0, 0.0], [1.0, osc.w], 1e-6, 0.5, 200).unwrap();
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
        let est = largest_lyapunov(&osc, p, 0.0, [0.3, 0.0], [1.0, osc.w], 1e-6, 0.5, 200).unwrap();
        let want = -osc.zeta * osc.w;
        eprintln!("forced: lambda = {} (analytic {want})", est.exponent);
        // As above; the forced response (amplitude ~1) adds rounding of 1e-12 of
        // itself per step against d0 = 1e-6: still ~1e-6 per interval.
        assert!(
            (est.exponent - want).abs() < eigen_bound(osc.zeta, t) + 1e-5,
            "{est:?}"
        );
    }

    /// The rotor's variational equations, `y` and `Psi = e^{c (t - t_s) / 2m} Phi`
    /// (row-major): `Psi' = (A(t) + c/2m I) Psi`, which stays O(1) where `Phi`
    /// decays by e^{-21} over a forcing period. The contact stiffness is analytic
    /// (improved model): with `n = R_c / |R_c|`, `delta = |R_c| - r - c/2`,
    /// `dF/dq = -sum C_b [1.5 delta^0.5 n n^T + delta^1.5 (I - n n^T) / |R_c|]`.
    struct Variational<'a>(&'a RotorBearing);

    fn contact_jacobian(m: &RotorBearing, t: f64, q: [f64; 2]) -> [[f64; 2]; 2] {
        let mut j = [[0.0; 2]; 2];
        for b in m.ball_contacts(t, q) {
            let d = b.deformation;
            if d <= 0.0 {
                continue;
            }
            let r = (b.centre[0].powi(2) + b.centre[1].powi(2)).sqrt();
            let n = [b.centre[0] / r, b.centre[1] / r];
            for (a, row) in j.iter_mut().enumerate() {
                for (c, v) in row.iter_mut().enumerate() {
                    let eye = if a == c { 1.0 } else { 0.0 };
                    *v -= m.bearing.c_b
                        * (1.5 * d.sqrt() * n[a] * n[c] + d * d.sqrt() * (eye - n[a] * n[c]) / r);
                }
            }
        }
        j
    }

    impl System<20> for Variational<'_> {
        fn rhs(&self, t: f64, y: &[f64; 20], dy: &mut [f64; 20]) {
            let m = self.0;
            let s = [y[0], y[1], y[2], y[3]];
            let mut ds = [0.0; 4];
            m.rhs(t, &s, &mut ds);
            dy[..4].copy_from_slice(&ds);
            let j = contact_jacobian(m, t, [s[0], s[1]]);
            let (k, c, mass) = (m.stiffness, m.damping, m.mass);
            let mut a = [[0.0; 4]; 4];
            a[0][2] = 1.0;
            a[1][3] = 1.0;
            for r in 0..2 {
                for col in 0..2 {
                    let eye = if r == col { 1.0 } else { 0.0 };
                    a[2 + r][col] = (j[r][col] - k * eye) / mass;
                    a[2 + r][2 + col] = -c / mass * eye;
                }
            }
            for (r, row) in a.iter_mut().enumerate() {
                row[r] += c / (2.0 * mass);
            }
            for r in 0..4 {
                for col in 0..4 {
                    dy[4 + 4 * r + col] = (0..4).map(|l| a[r][l] * y[4 + 4 * l + col]).sum();
                }
            }
        }
    }

    #[test]
    fn tracker_on_a_periodic_rotor_response_matches_its_floquet_exponent() {
        // The paper's set at 1200 rpm responds periodically with the forcing period
        // T_F = 2 T_r = 7 T_vc (checked below). The reference is the largest Floquet
        // exponent of that orbit, -c/2m + ln rho(Psi(T_F)) / T_F, from the
        // variational equations above (independent of the tracker: no second
        // trajectory, no renormalisation). Structure check: the substitution makes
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

        // Floquet reference, tight tolerances.
        let sc = rotor_scale(&m);
        let mut abs = [0.0; 20];
        abs[..4].copy_from_slice(&[1e-16, 1e-16, 1e-16 * sc[2] / sc[0], 1e-16 * sc[2] / sc[0]]);
        for r in 0..4 {
            for c in 0..4 {
                abs[4 + 4 * r + c] = 1e-11 * sc[r] / sc[c];
            }
        }
        let p = Dopri5Params::new(1e-11, abs).unwrap();
        let mut y = [0.0; 20];
        y[..4].copy_from_slice(&y0);
        for d in 0..4 {
            y[4 + 5 * d] = 1.0;
        }
        let var = Variational(&m);
        let mut s = Dopri5::new(&var, p, t0, y);
        let y_end = s.advance_to(&var, t0 + t_f).unwrap();
        // The orbit closes after T_F (to 1e-6 of the gap: what is left of the
        // transient and the solver error), so its Floquet exponents are the
        // exponents of the response.
        for i in 0..2 {
            assert!((y_end[i] - y0[i]).abs() < 1e-6 * sc[0], "not T_F-periodic");
        }
        let psi = nalgebra::Matrix4::from_fn(|r, c| y_end[4 + 4 * r + c]);
        let det = psi.determinant();
        let rho = psi
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let rate = m.damping / (2.0 * m.mass);
        let reference = -rate + rho.ln() / t_f;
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
