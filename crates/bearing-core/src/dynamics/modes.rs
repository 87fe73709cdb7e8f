//! The rotor's linear modes about its static equilibrium (`bearing modes`, the
//! Campbell diagram; docs/DESIGN.md, "Modes and the Campbell diagram").
//!
//! The bearing force depends on time only through the cage angle `phi = w_c t`
//! and is periodic in it with the ball spacing `2 pi / N` (one VC period). The
//! linearisation is that of the **cage-averaged** system:
//!
//! - the static equilibrium `q0` solves `<F_b(q0)> - k q0 + (0, -W) = 0`, where
//!   `<.>` is the mean over one VC period, taken at [`PHASES`] evenly spaced cage
//!   angles (midpoint rule; the integrand is periodic, so the rule converges fast
//!   wherever no ball enters or leaves contact);
//! - the stiffness is `K = k I + <K_b(q0)>`, `K_b = -dF_b/dq` at each of those
//!   cage angles, by central differences of the model's own force
//!   ([`RotorBearing::bearing_force`]: both contact models and every reading key
//!   come from [`crate::model`], nothing is re-derived here). `<K_b>` is exactly the
//!   derivative of `<F_b>`, so `K` is the stiffness of the averaged system at its
//!   equilibrium; averaging the force first and the stiffness at its equilibrium
//!   is one linearisation, not two. `K_b` is symmetric (the ball forces are the
//!   gradient of the Hertz potential, [`RotorBearing::potential_energy`]), and so
//!   is `K`;
//! - `M = m I`, `C = c I`; the eigenvalues of `[[0, I], [-K/m, -C/m]]` (nalgebra)
//!   give the natural frequencies `|lambda| / 2 pi` and the damping ratios
//!   `-Re lambda / |lambda|`. With `C = c I` the two eigenvalues of a mode add up
//!   to `-c/m`, which pairs the real eigenvalues of an overdamped mode.
//!
//! The unbalance is forcing, not stiffness, and is left out; so is a localized
//! defect (the modes are the healthy bearing's). The model has no centrifugal or
//! gyroscopic terms, so the averaged stiffness, and with it every natural
//! frequency, does not depend on the speed: the Campbell diagram's mode lines are
//! flat, and the speed only moves the excitation lines across them. How much the
//! stiffness varies within a VC period (the parametric excitation the averaging
//! hides) is reported as each mode's range of instantaneous frequencies.
//!
//! Where Bn is rational, [`floquet`] gives the multipliers of the settled response
//! over the forcing period `T_F`: the monodromy matrix by central differences of
//! the production solver's flow (8 runs of one `T_F` each), checked by how well the
//! orbit closes.

use crate::config::Params;
use crate::dynamics::poincare::{rational_bn, SectionPeriod};
use crate::dynamics::run::{solver_params, Simulation};
use crate::model::RotorBearing;
use crate::solver::{Dopri5, Dopri5Params};
use nalgebra::{Complex, Matrix2, Matrix4, SymmetricEigen, Vector2};
use serde::Serialize;
use std::f64::consts::PI;

/// Cage angles per VC period the averages are taken at.
pub const PHASES: usize = 64;

/// Why there are no modes.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModesError {
    /// The cage-averaged system has no static equilibrium: Newton's method does not
    /// balance the load.
    #[error(
        "no static equilibrium: the cage-averaged bearing force and the support stiffness \
         {k} N/m do not balance the load {w} N (residual {residual:.3e} N after Newton); \
         a support stiffness (stiffness_n_per_m) or a contact in every direction is needed"
    )]
    NoEquilibrium {
        /// The support stiffness, N/m.
        k: f64,
        /// The radial load, N.
        w: f64,
        /// The force left after Newton, N.
        residual: f64,
    },
}

/// One mode of the averaged system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    /// Modal stiffness, an eigenvalue of K, N/m.
    pub stiffness_n_per_m: f64,
    /// Direction of the mode shape, degrees from +x in [0, 180).
    pub direction_deg: f64,
    /// Undamped natural frequency `sqrt(stiffness / m) / 2 pi`, from the eigenvalues
    /// of the state matrix (`|lambda| / 2 pi`), Hz.
    pub natural_hz: f64,
    /// Damping ratio `zeta`, from the eigenvalues (> 1: overdamped).
    pub damping_ratio: f64,
    /// Damped frequency `Im lambda / 2 pi` (0 when overdamped), Hz.
    pub damped_hz: f64,
    /// Lowest and highest instantaneous natural frequency of this mode over one VC
    /// period (eigenvalues of `k I + K_b(q0, phi)`, sorted like the modes), Hz.
    pub instantaneous_hz: (f64, f64),
}

/// The linearisation about the static equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Modes {
    /// Static equilibrium q0 of the cage-averaged system, m.
    pub equilibrium_m: [f64; 2],
    /// K = k I + <K_b>, N/m (row-major).
    pub stiffness_n_per_m: [[f64; 2]; 2],
    /// Eigenvalues of `[[0, I], [-K/m, -C/m]]`, 1/s, as (re, im), sorted by |lambda|.
    pub eigenvalues: Vec<(f64, f64)>,
    /// The two modes, softer first.
    pub modes: [Mode; 2],
    /// Balls in contact at q0, least and most over the VC period.
    pub balls_in_contact: (usize, usize),
}

/// The model with no defect and a nonzero cage speed (the force then depends on t
/// only through the cage angle), and the cage angles' times.
fn averaging_model(model: &RotorBearing) -> (RotorBearing, Vec<f64>) {
    let mut m = model.clone();
    m.defect = None;
    if m.omega.is_nan() || m.omega <= 0.0 {
        m.omega = 1.0;
    }
    let vc = 2.0 * PI / m.bearing.n_balls as f64 / m.cage_speed();
    let times = (0..PHASES)
        .map(|j| (j as f64 + 0.5) / PHASES as f64 * vc)
        .collect();
    (m, times)
}

fn mean_force(m: &RotorBearing, times: &[f64], q: Vector2<f64>) -> Vector2<f64> {
    let s = times.iter().fold(Vector2::zeros(), |s, &t| {
        let f = m.bearing_force(t, [q.x, q.y]);
        s + Vector2::new(f[0], f[1])
    });
    s / times.len() as f64
}

/// Finite-difference step for the contact stiffness, m: a thousandth of the
/// single-ball Hertz deflection under the load (at least 1e-12 m).
fn fd_step(m: &RotorBearing) -> f64 {
    let w = m.load.max(m.mass * crate::model::STANDARD_GRAVITY);
    (1e-3 * (w / m.bearing.c_b).powf(2.0 / 3.0)).max(1e-12)
}

/// `K_b = -dF_b/dq` at time `t`, by central differences of the model's force.
fn contact_stiffness(m: &RotorBearing, t: f64, q: Vector2<f64>, h: f64) -> Matrix2<f64> {
    let mut k = Matrix2::zeros();
    for j in 0..2 {
        let (mut qp, mut qm) = (q, q);
        qp[j] += h;
        qm[j] -= h;
        let (fp, fm) = (
            m.bearing_force(t, [qp.x, qp.y]),
            m.bearing_force(t, [qm.x, qm.y]),
        );
        for i in 0..2 {
            k[(i, j)] = -(fp[i] - fm[i]) / (2.0 * h);
        }
    }
    // Symmetric in exact arithmetic (a Hessian); remove the rounding.
    0.5 * (k + k.transpose())
}

/// The static equilibrium of the cage-averaged system: Newton with the averaged
/// stiffness, steps limited to one Hertz deflection, from the support spring's
/// own equilibrium when that has no contact, else from the rest position of
/// [`crate::dynamics::run::static_equilibrium`]'s start.
pub(crate) fn averaged_equilibrium(model: &RotorBearing) -> Result<[f64; 2], ModesError> {
    let (m, times) = averaging_model(model);
    let (k, w) = (m.stiffness, m.load);
    let residual = |q: Vector2<f64>| mean_force(&m, &times, q) - k * q + Vector2::new(0.0, -w);
    let tol = 1e-9 * w.max(k * m.bearing.gap).max(1e-6);
    if k > 0.0 {
        let free = Vector2::new(0.0, -w / k);
        if residual(free).norm() <= tol {
            return Ok([free.x, free.y]);
        }
    }
    let hertz = (w.max(1e-9) / m.bearing.c_b).powf(2.0 / 3.0);
    let h = fd_step(&m);
    let mut q = Vector2::new(0.0, -(0.5 * m.bearing.gap + hertz));
    let mut r = residual(q);
    for _ in 0..200 {
        if r.norm() <= tol {
            return Ok([q.x, q.y]);
        }
        let stiff = times
            .iter()
            .fold(Matrix2::zeros(), |s, &t| s + contact_stiffness(&m, t, q, h))
            / times.len() as f64
            + Matrix2::identity() * k;
        // residual' = -stiff
        let Some(inv) = stiff.try_inverse() else {
            break;
        };
        let step = inv * r;
        let scale = (hertz / step.norm().max(1e-300)).min(1.0);
        // Backtrack until the residual falls.
        let mut a = scale;
        let mut accepted = false;
        for _ in 0..30 {
            let trial = q + step * a;
            let rt = residual(trial);
            if rt.norm() < r.norm() {
                q = trial;
                r = rt;
                accepted = true;
                break;
            }
            a *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    if r.norm() <= tol {
        return Ok([q.x, q.y]);
    }
    Err(ModesError::NoEquilibrium {
        k,
        w,
        residual: r.norm(),
    })
}

/// Natural frequency (Hz), damping ratio and damped frequency (Hz) of a mode.
type ModeFreq = (f64, f64, f64);

/// Natural frequency (Hz), damping ratio and damped frequency (Hz) of each mode
/// from the eigenvalues of `[[0, I], [-K/m, -C/m]]`, and those eigenvalues.
fn state_matrix_modes(
    stiffness: Matrix2<f64>,
    mass: f64,
    damping: f64,
) -> (Vec<ModeFreq>, Vec<Complex<f64>>) {
    let mut a = Matrix4::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for i in 0..2 {
        for j in 0..2 {
            a[(2 + i, j)] = -stiffness[(i, j)] / mass;
        }
        a[(2 + i, 2 + i)] = -damping / mass;
    }
    let mut ev: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
    ev.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
    let mut modes = vec![];
    // Complex pairs: one mode each (the one with Im > 0).
    for z in ev.iter().filter(|z| z.im > 0.0) {
        let wn = z.norm();
        modes.push((wn / (2.0 * PI), -z.re / wn, z.im / (2.0 * PI)));
    }
    // Real eigenvalues: the two of a mode add up to -c/m; take the slower one
    // (>= -c/2m) and its partner.
    let half = -0.5 * damping / mass;
    for z in ev.iter().filter(|z| z.im == 0.0 && z.re >= half) {
        let partner = -damping / mass - z.re;
        let wn = (z.re * partner).max(0.0).sqrt();
        let zeta = if wn > 0.0 {
            damping / mass / (2.0 * wn)
        } else {
            f64::INFINITY
        };
        modes.push((wn / (2.0 * PI), zeta, 0.0));
    }
    modes.sort_by(|x, y| x.0.total_cmp(&y.0));
    (modes, ev)
}

/// The linearisation of the model about the static equilibrium of its
/// cage-averaged system (see the module docs).
/// # Errors
///
/// No static equilibrium of the cage-averaged system ([`ModesError`]).
///
pub fn modes(model: &RotorBearing) -> Result<Modes, ModesError> {
    let q0 = averaged_equilibrium(model)?;
    let (m, times) = averaging_model(model);
    let q = Vector2::new(q0[0], q0[1]);
    let h = fd_step(&m);
    let k_i = Matrix2::identity() * m.stiffness;
    let per_phase: Vec<Matrix2<f64>> = times
        .iter()
        .map(|&t| contact_stiffness(&m, t, q, h) + k_i)
        .collect();
    let stiffness = per_phase.iter().fold(Matrix2::zeros(), |s, k| s + k) / PHASES as f64;
    let sym = SymmetricEigen::new(stiffness);
    let mut order = [0usize, 1];
    order.sort_by(|&a, &b| sym.eigenvalues[a].total_cmp(&sym.eigenvalues[b]));
    let (freqs, ev) = state_matrix_modes(stiffness, m.mass, m.damping);
    let inst: Vec<[f64; 2]> = per_phase
        .iter()
        .map(|k| {
            let mut e = SymmetricEigen::new(*k).eigenvalues;
            if e[0] > e[1] {
                e.swap_rows(0, 1);
            }
            [
                (e[0].max(0.0) / m.mass).sqrt() / (2.0 * PI),
                (e[1].max(0.0) / m.mass).sqrt() / (2.0 * PI),
            ]
        })
        .collect();
    let mode = |slot: usize| {
        let i = order[slot];
        let v = sym.eigenvectors.column(i);
        let (nat, zeta, damped) = freqs
            .get(slot)
            .copied()
            .unwrap_or((0.0, f64::INFINITY, 0.0));
        let lo = inst.iter().map(|f| f[slot]).fold(f64::INFINITY, f64::min);
        let hi = inst.iter().map(|f| f[slot]).fold(0.0, f64::max);
        Mode {
            stiffness_n_per_m: sym.eigenvalues[i],
            direction_deg: v[1].atan2(v[0]).to_degrees().rem_euclid(180.0),
            natural_hz: nat,
            damping_ratio: zeta,
            damped_hz: damped,
            instantaneous_hz: (lo, hi),
        }
    };
    let contacts: Vec<usize> = times.iter().map(|&t| m.balls_in_contact(t, q0)).collect();
    Ok(Modes {
        equilibrium_m: q0,
        stiffness_n_per_m: [
            [stiffness[(0, 0)], stiffness[(0, 1)]],
            [stiffness[(1, 0)], stiffness[(1, 1)]],
        ],
        eigenvalues: ev.iter().map(|z| (z.re, z.im)).collect(),
        modes: [mode(0), mode(1)],
        balls_in_contact: (
            contacts.iter().copied().min().unwrap_or(0),
            contacts.iter().copied().max().unwrap_or(0),
        ),
    })
}

/// Floquet multipliers of the settled response over the forcing period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Floquet {
    /// The forcing period T_F, s.
    pub period_s: f64,
    /// Time the response settled for before the orbit was taken, s.
    pub transient_s: f64,
    /// The multipliers (eigenvalues of the monodromy matrix) as (re, im), largest
    /// modulus first.
    pub multipliers: Vec<(f64, f64)>,
    /// Largest |multiplier|: < 1 a stable T_F-periodic orbit.
    pub largest_modulus: f64,
    /// How far the orbit is from closing after T_F, relative to its peak-to-peak
    /// size in u and v: the multipliers describe a periodic orbit only when small.
    pub closure_relative: f64,
}

/// The rotor's variational equations in the scaled form of the Floquet test
/// reference: `Psi = e^{c (t - t0) / 2m} Phi`, `Psi' = (A(t) + c/2m I) Psi`, which
/// stays O(1) where `Phi` decays by e^{-c T_F / 2m}. `A(t)` holds the contact
/// stiffness by central differences of the model's force ([`contact_stiffness`]).
struct Variational<'a> {
    m: &'a RotorBearing,
    h: f64,
}

impl crate::solver::System<20> for Variational<'_> {
    fn rhs(&self, t: f64, y: &[f64; 20], dy: &mut [f64; 20]) {
        let m = self.m;
        let s = [y[0], y[1], y[2], y[3]];
        let mut ds = [0.0; 4];
        m.rhs(t, &s, &mut ds);
        dy[..4].copy_from_slice(&ds);
        let kb = contact_stiffness(m, t, Vector2::new(s[0], s[1]), self.h);
        let (c, mass) = (m.damping, m.mass);
        let mut a = [[0.0; 4]; 4];
        a[0][2] = 1.0;
        a[1][3] = 1.0;
        for r in 0..2 {
            for col in 0..2 {
                let eye = if r == col { 1.0 } else { 0.0 };
                a[2 + r][col] = -(kb[(r, col)] + m.stiffness * eye) / mass;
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

/// The Floquet multipliers of the response settled for `transient_s` (rounded up
/// to whole forcing periods), when Bn is rational (None otherwise, or at speed 0):
/// the monodromy matrix over T_F from the variational equations, integrated with
/// the orbit at the set's relative tolerance (at most 1e-9).
/// # Errors
///
/// The integration of the orbit or of its variational equations fails
/// ([`crate::solver::SolverError`]).
///
pub fn floquet(
    params: &Params,
    transient_s: f64,
) -> Result<Option<Floquet>, crate::solver::SolverError> {
    let mut model = RotorBearing::from_params(params);
    model.defect = None;
    if model.omega.is_nan() || model.omega <= 0.0 || rational_bn(model.bearing.bn()).is_none() {
        return Ok(None);
    }
    let t_f = SectionPeriod::Forcing.seconds(&model);
    let mut sim = Simulation::new(params);
    let t0 = (transient_s / t_f).ceil().max(1.0) * t_f;
    let y0 = sim.advance_to(t0)?;
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut y1 = y0;
    for k in 1..=200 {
        y1 = sim.advance_to(t0 + t_f * f64::from(k) / 200.0)?;
        for i in 0..2 {
            lo[i] = lo[i].min(y1[i]);
            hi[i] = hi[i].max(y1[i]);
        }
    }
    let size = (0..2).map(|i| hi[i] - lo[i]).fold(0.0, f64::max).max(1e-12);
    let closure = (0..2).map(|i| (y1[i] - y0[i]).abs()).fold(0.0, f64::max) / size;
    let sp = solver_params(&model, params);
    let mut abs = [1.0e-9; 20];
    abs[..4].copy_from_slice(&sp.abs_tol);
    let rel = sp.rel_tol.min(1e-9);
    let tight = Dopri5Params::new(rel, abs)
        .expect("positive tolerances")
        .with_h_max(sp.h_max);
    let mut y = [0.0; 20];
    y[..4].copy_from_slice(&y0);
    for d in 0..4 {
        y[4 + 5 * d] = 1.0;
    }
    let var = Variational {
        m: &model,
        h: fd_step(&model),
    };
    let mut s = Dopri5::new(&var, tight, t0, y);
    let end = s.advance_to(&var, t0 + t_f)?;
    let psi = Matrix4::from_fn(|r, c| end[4 + 4 * r + c]);
    let decay = (-model.damping / (2.0 * model.mass) * t_f).exp();
    let mut mu: Vec<Complex<f64>> = psi
        .complex_eigenvalues()
        .iter()
        .map(|z| z * decay)
        .collect();
    mu.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    Ok(Some(Floquet {
        period_s: t_f,
        transient_s: t0,
        largest_modulus: mu.first().map_or(0.0, |z| z.norm()),
        multipliers: mu.iter().map(|z| (z.re, z.im)).collect(),
        closure_relative: closure,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ContactModel;

    #[test]
    fn without_contact_the_modes_are_the_support_springs() {
        // A gap far larger than the static deflection W/k: no ball touches, and
        // both modes are sqrt(k/m) / 2 pi with zeta = c / (2 sqrt(k m)).
        let p = Params::paper()
            .with_overrides(&["gap_um=1000", "stiffness_n_per_m=1e6"])
            .unwrap();
        let m = RotorBearing::from_params(&p);
        let r = modes(&m).unwrap();
        let want = (1e6f64 / 0.6).sqrt() / (2.0 * PI);
        let zeta = 250.0 / (2.0 * (1e6f64 * 0.6).sqrt());
        assert_eq!(r.balls_in_contact, (0, 0));
        assert!((r.equilibrium_m[1] + 5.886 / 1e6).abs() < 1e-15, "{r:?}");
        for mode in r.modes {
            assert!(
                (mode.natural_hz - want).abs() < 1e-9 * want,
                "{mode:?} vs {want}"
            );
            assert!((mode.damping_ratio - zeta).abs() < 1e-9, "{mode:?}");
        }
    }

    #[test]
    fn in_contact_the_averaged_stiffness_balances_the_load_and_is_the_models() {
        for kind in [ContactModel::Improved, ContactModel::Traditional] {
            let mut m = RotorBearing::from_params(&Params::paper());
            m.model = kind;
            let r = modes(&m).unwrap();
            // The equilibrium carries the load: the averaged force equals W.
            let (am, times) = averaging_model(&m);
            let q = Vector2::new(r.equilibrium_m[0], r.equilibrium_m[1]);
            let f = mean_force(&am, &times, q);
            assert!((f.y - m.load).abs() < 1e-6 * m.load, "{kind}: {f:?}");
            // The vertical mode is the stiffer one, near the single-ball estimate of
            // the contact mode (1.5 C_b delta^0.5 for the load on one ball): within
            // a factor of two, as two balls share the load part of the period.
            let f_contact = m.contact_mode_omega() / (2.0 * PI);
            let stiff = r.modes[1];
            assert!(
                stiff.natural_hz > 0.5 * f_contact && stiff.natural_hz < 2.0 * f_contact,
                "{kind}: {stiff:?}, contact {f_contact}"
            );
            assert!(stiff.direction_deg > 80.0 && stiff.direction_deg < 100.0);
            // The 4x4 eigenvalues give what the symmetric modal problem gives.
            for mode in r.modes {
                let want = (mode.stiffness_n_per_m / m.mass).sqrt() / (2.0 * PI);
                assert!((mode.natural_hz - want).abs() < 1e-6 * want, "{mode:?}");
                let lo = mode.instantaneous_hz.0;
                let hi = mode.instantaneous_hz.1;
                assert!(lo <= mode.natural_hz * 1.0001 && hi >= mode.natural_hz * 0.9999);
            }
        }
    }

    #[test]
    fn the_atan_reading_needs_the_support_stiffness_for_equilibrium() {
        let p = Params::paper().set("angle_reading", "atan").unwrap();
        let r = modes(&RotorBearing::from_params(&p));
        // With k = 0 the right-hand balls push the rotor to -x and nothing pushes
        // back, or the Newton iteration finds a balance; either way the answer
        // differs from the atan2 reading's.
        let base = modes(&RotorBearing::from_params(&Params::paper())).unwrap();
        match r {
            Err(ModesError::NoEquilibrium { .. }) => {}
            Ok(r) => assert!(r != base),
        }
    }

    #[test]
    fn floquet_multipliers_of_a_stable_period_one_response_lie_inside_the_circle() {
        // 1200 rpm, the paper's set: a settled T_F-periodic response (Fig. 7).
        let p = Params::paper().set("speed_rpm", "1200").unwrap();
        let f = floquet(&p, 0.5).unwrap().unwrap();
        assert!(f.closure_relative < 1e-3, "{f:?}");
        // det of the monodromy matrix is exp(-2 c T_F / m) (Liouville, trace -2c/m).
        let det = f
            .multipliers
            .iter()
            .fold(Complex::new(1.0, 0.0), |s, &(re, im)| {
                s * Complex::new(re, im)
            });
        let want = (-2.0 * 250.0 / 0.6 * f.period_s).exp();
        assert!((det.re - want).abs() < 1e-3 * want, "{det} vs {want}");
        assert!(f.largest_modulus < 1.0, "{f:?}");
        // No Floquet multipliers when Bn is irrational.
        let q = p.set("ball_diameter_mm", "6.3").unwrap();
        assert!(floquet(&q, 0.1).unwrap().is_none());
    }
}
