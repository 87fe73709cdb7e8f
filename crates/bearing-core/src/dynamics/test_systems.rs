//! Systems with known answers shared by the analysis tests, and the reference
//! drivers they are measured with.

use crate::dynamics::lyapunov::{rotor_scale, LyapunovTracker};
use crate::dynamics::poincare::SectionPeriod;
use crate::model::RotorBearing;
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
pub struct LyapunovEstimate {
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
pub fn rotor_floquet(m: &RotorBearing, t0: f64, y0: [f64; 4]) -> Floquet {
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
