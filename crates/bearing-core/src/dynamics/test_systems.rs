//! Systems with known answers shared by the analysis tests, and the reference
//! drivers they are measured with.

use crate::dynamics::exponents::{ExponentTracker, Exponents, Linearised};
use crate::dynamics::lyapunov::{rotor_scale, LyapunovTracker};
use crate::dynamics::poincare::SectionPeriod;
use crate::model::{RotorBearing, State};
use crate::solver::{Dopri5, Dopri5Params, Stats, System};

/// `n` iterates of the logistic map x -> r x (1 - x) from `x0`, after `skip`
/// iterates dropped: period-doubling for r in (3, 3.57), chaos with exponent ln 2
/// at r = 4.
pub fn logistic(r: f64, x0: f64, n: usize, skip: usize) -> Vec<f64> {
    let mut x = x0;
    for _ in 0..skip {
        x = r * x * (1.0 - x);
    }
    (0..n)
        .map(|_| {
            x = r * x * (1.0 - x);
            x
        })
        .collect()
}

/// The result of [`largest_lyapunov`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LyapunovEstimate {
    /// The largest exponent, 1/s.
    pub exponent: f64,
    /// Time averaged over, s.
    pub duration: f64,
    pub intervals: usize,
    /// Both trajectories' solver costs together.
    pub stats: Stats,
}

/// A system by reference, so that [`largest_lyapunov`] can lend its caller's system
/// to a tracker.
struct ByRef<'a, S>(&'a S);

impl<const N: usize, S: System<N>> System<N> for ByRef<'_, S> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        self.0.rhs(t, y, dy);
    }
}

/// The largest Lyapunov exponent of a system with a known answer, through the
/// production [`LyapunovTracker`]: a main trajectory of `sys` from `(t0, y0)`
/// integrated here, renormalised `n_intervals` times `interval` apart, separation
/// `d0` in the norm scaled by `scale`, every interval averaged (no warm-up: the
/// references are long enough for the `O(1 / (n_intervals interval))` bias of the
/// first intervals to stay inside their tolerances).
pub fn largest_lyapunov<const N: usize, S: System<N>>(
    sys: &S,
    params: Dopri5Params<N>,
    (t0, y0): (f64, [f64; N]),
    scale: [f64; N],
    d0: f64,
    interval: f64,
    n_intervals: usize,
) -> LyapunovEstimate {
    assert!(interval > 0.0 && n_intervals > 0);
    let mut main = Dopri5::new(sys, params, t0, y0);
    let mut tracker = LyapunovTracker::new(ByRef(sys), params, t0, &y0, scale, d0).unwrap();
    for k in 1..=n_intervals {
        // t_k from k, so long runs do not drift.
        let t = t0 + k as f64 * interval;
        let y = main.advance_to(sys, t).unwrap();
        tracker.renormalise_at(&y, t).unwrap();
    }
    LyapunovEstimate {
        exponent: tracker.exponent(),
        duration: tracker.duration(),
        intervals: tracker.intervals(),
        stats: main.stats().merged(tracker.stats()),
    }
}

/// The rotor's variational equations, `y` and `Psi = e^{c (t - t_s) / 2m} Phi`
/// (row-major): `Psi' = (A(t) + c/2m I) Psi`, which stays O(1) where `Phi`
/// decays by e^{-21} over a forcing period. The contact stiffness is analytic
/// (the model's own [`RotorBearing::jacobian`]).
struct Variational<'a>(&'a RotorBearing);

impl System<20> for Variational<'_> {
    fn rhs(&self, t: f64, y: &[f64; 20], dy: &mut [f64; 20]) {
        let m = self.0;
        let s = [y[0], y[1], y[2], y[3]];
        let mut ds = [0.0; 4];
        m.rhs(t, &s, &mut ds);
        dy[..4].copy_from_slice(&ds);
        let mut a = m.jacobian(t, &s);
        let shift = m.damping / (2.0 * m.mass);
        for (r, row) in a.iter_mut().enumerate() {
            row[r] += shift;
        }
        for r in 0..4 {
            for col in 0..4 {
                dy[4 + 4 * r + col] = (0..4).map(|l| a[r][l] * y[4 + 4 * l + col]).sum();
            }
        }
    }
}

/// The largest Floquet exponent of a rotor response that is periodic with the
/// forcing period `T_F`, with the checks that make it trustworthy.
#[derive(Clone, Copy, Debug)]
pub struct Floquet {
    /// `-c/2m + ln rho(Psi(T_F)) / T_F`, 1/s.
    pub exponent: f64,
    /// `det Psi(T_F)`: 1 for the Hamiltonian substitution, up to integration error.
    pub det: f64,
    /// How far the orbit is from closing after `T_F`, m (largest of u and v).
    pub closure_m: f64,
    /// The damping bound `c / 2m`, 1/s: no exponent of the rotor lies below `-c/2m`.
    pub damping_rate: f64,
}

/// The Floquet reference for the orbit through `y0` at `t0` (a state of a settled
/// response at an aligned instant): the variational equations above over one
/// forcing period at tight tolerances (rel 1e-11), independent of any tracker: no
/// second trajectory, no renormalisation.
pub(crate) fn rotor_floquet(m: &RotorBearing, t0: f64, y0: State) -> Floquet {
    let t_f = SectionPeriod::Forcing.seconds(m);
    let sc = rotor_scale(m);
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
    let var = Variational(m);
    let mut s = Dopri5::new(&var, p, t0, y);
    let y_end = s.advance_to(&var, t0 + t_f).unwrap();
    let closure_m = (0..2).map(|i| (y_end[i] - y0[i]).abs()).fold(0.0, f64::max);
    let psi = nalgebra::Matrix4::from_fn(|r, c| y_end[4 + 4 * r + c]);
    let rho = psi
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    let damping_rate = m.damping / (2.0 * m.mass);
    Floquet {
        exponent: -damping_rate + rho.ln() / t_f,
        det: psi.determinant(),
        closure_m,
        damping_rate,
    }
}

/// A forced oscillator of one degree of freedom, `x'' = g(x, x') + sum_i A_i cos(W_i
/// t)`, with its Jacobian: the test systems of issue 18.
#[derive(Clone, Debug)]
pub struct Forced2 {
    pub kind: Oscillator,
    /// `(A_i, W_i)`, W in rad/s.
    pub forcing: Vec<(f64, f64)>,
}

/// The unforced part `g(x, x')` of a [`Forced2`].
#[derive(Clone, Copy, Debug)]
pub(crate) enum Oscillator {
    /// `x'' + 2 zeta w x' + w^2 x`: exponents `-zeta w` twice (zeta < 1).
    Linear { zeta: f64, w: f64 },
    /// `x'' - mu (1 - x^2) x' + x` (van der Pol).
    VanDerPol { mu: f64 },
    /// `x'' + k x' + x^3` (Ueda's Duffing oscillator).
    Duffing { k: f64 },
}

impl Forced2 {
    /// The linear oscillator with `zeta`, `w` and no forcing yet.
    pub fn linear(zeta: f64, w: f64) -> Forced2 {
        Forced2 {
            kind: Oscillator::Linear { zeta, w },
            forcing: vec![],
        }
    }
}

impl System<2> for Forced2 {
    fn rhs(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        let f: f64 = self.forcing.iter().map(|(a, w)| a * (w * t).cos()).sum();
        let (x, v) = (y[0], y[1]);
        let g = match self.kind {
            Oscillator::Linear { zeta, w } => -2.0 * zeta * w * v - w * w * x,
            Oscillator::VanDerPol { mu } => mu * (1.0 - x * x) * v - x,
            Oscillator::Duffing { k } => -k * v - x * x * x,
        };
        dy[0] = v;
        dy[1] = g + f;
    }
}

impl Linearised<2> for Forced2 {
    fn jacobian(&self, _t: f64, y: &[f64; 2]) -> [[f64; 2]; 2] {
        let (x, v) = (y[0], y[1]);
        let (dx, dv) = match self.kind {
            Oscillator::Linear { zeta, w } => (-w * w, -2.0 * zeta * w),
            Oscillator::VanDerPol { mu } => (-2.0 * mu * x * v - 1.0, mu * (1.0 - x * x)),
            Oscillator::Duffing { k } => (-3.0 * x * x, -k),
        };
        [[0.0, 1.0], [dx, dv]]
    }
}

/// The exponents of a system with a known answer through the production
/// [`ExponentTracker`]: a main trajectory of `sys` from `(t0, y0)` integrated here,
/// renormalised `n_intervals` times `interval` apart, a tenth of them (at most ten)
/// as warm-up.
pub(crate) fn lyapunov_exponents<S: Linearised<N> + Clone, const N: usize, const M: usize>(
    sys: &S,
    params: Dopri5Params<N>,
    (t0, y0): (f64, [f64; N]),
    scale: [f64; N],
    interval: f64,
    n_intervals: usize,
) -> Exponents {
    let mut main = Dopri5::new(sys, params, t0, y0);
    let mut tracker = ExponentTracker::<S, N, M>::new(sys.clone(), params, t0, &y0, scale)
        .unwrap()
        .with_warmup(crate::dynamics::lyapunov::warmup_for(n_intervals));
    for k in 1..=n_intervals {
        let t = t0 + k as f64 * interval;
        let y = main.advance_to(sys, t).unwrap();
        tracker.renormalise_at(&y, t).unwrap();
    }
    tracker.exponents()
}

/// Samples per forcing period of [`forced_evidence`]'s record, as the observation's
/// [`crate::dynamics::observe::SUBSAMPLES`].
const FORCED_SUBSAMPLES: usize = crate::dynamics::observe::SUBSAMPLES;

/// The classifier's evidence for a [`Forced2`] run, gathered as the rotor's
/// observation gathers it: from rest (`y0` at t = 0), the transient to `t_ss` (a
/// whole number of forcing periods), then `n` forcing periods `period` s long, each
/// the section instant and [`FORCED_SUBSAMPLES`] samples of x (the range and the
/// spectrum), the exponents renormalised at the section instants, the lattice test
/// for the two frequencies `(f_vc, f_r)`, Hz. Tolerances rel 1e-10.
pub fn forced_evidence(
    sys: &Forced2,
    y0: [f64; 2],
    t_ss: f64,
    period: f64,
    n: usize,
    (f_vc, f_r): (f64, f64),
) -> (crate::dynamics::classify::Evidence, Exponents) {
    use crate::dynamics::classify::{peak_to_peak, Evidence, Whereabouts};
    let p = Dopri5Params::new(1e-10, [1e-12; 2]).unwrap();
    let mut s = Dopri5::new(sys, p, 0.0, y0);
    let y_ss = s.advance_to(sys, t_ss).unwrap();
    let mut tracker = ExponentTracker::<Forced2, 2, 6>::new(sys.clone(), p, t_ss, &y_ss, [1.0; 2])
        .unwrap()
        .with_warmup(crate::dynamics::lyapunov::warmup_for(n));
    let (mut section, mut x) = (vec![], vec![]);
    for k in 0..n {
        for j in 0..FORCED_SUBSAMPLES {
            let t = t_ss + (k as f64 + j as f64 / FORCED_SUBSAMPLES as f64) * period;
            let y = s.advance_to(sys, t).unwrap();
            if j == 0 {
                if k > 0 {
                    tracker.renormalise_at(&y, t).unwrap();
                }
                section.push(y[0]);
            }
            x.push(y[0]);
        }
    }
    let spec = crate::signal::spectrum::amplitude_spectrum(&x, FORCED_SUBSAMPLES as f64 / period);
    let ex = tracker.exponents();
    let e = Evidence {
        k01: crate::signal::zero_one::zero_one_test(&section),
        signal_range: peak_to_peak(&x),
        section,
        lyapunov: ex.values[0],
        lyapunov_2: ex.values[1],
        lyapunov_error: ex.error,
        lattice: Some(crate::dynamics::lattice::lattice_test(&spec, f_vc, f_r)),
        forcing_frequency_hz: 1.0 / period,
        forced: !sys.forcing.is_empty(),
        whereabouts: Whereabouts::HELD,
    };
    (e, ex)
}
