//! Stroboscopic Poincaré sections: the state at exactly `t_k = t_0 + k T`, read from
//! the integrator's dense output, so the section costs no extra steps and no step
//! lands on `t_k` by force. Every section of the crate is read on one clock, a
//! [`Strobe`]; [`section`] samples one on its own, and the observation of a steady
//! state ([`super::observe`]) reads the same instants while it samples more.
//!
//! The forcing has two periods: the shaft's, `T_r = 1 / f_r = 60 / n` (unbalance,
//! eq. 6), and the varying compliance's, `T_vc = 1 / f_vc = 1 / (Bn f_r)` (the balls
//! passing, eq. 14-15). When `Bn = p / q` in lowest terms, the whole forcing repeats
//! after `T_F = q T_r = p T_vc`; the paper's `Bn = 7/2` gives `T_F = 2 T_r = 7 T_vc`,
//! so a periodic response shows 1 point per `T_F`, 2 per `T_r` and 7 per `T_vc`
//! section. For irrational `Bn` (no `q <= 64` within `1e-9`) there is no common
//! period and the "forcing" section falls back to the shaft period.
//!
//! At speed 0 (`f_r = 0`) nothing turns and there is no section:
//! [`SectionPeriod::seconds`] returns `f64::INFINITY`, and
//! [`SectionPeriod::sampling_period`] falls back to [`STATIC_SECTION_S`] so that a
//! standstill can still be observed settling.
//!
//! A section at the VC period shows a period-k response as `7 k` points; the
//! classifier wants it at the forcing period, every 7th point
//! ([`forcing_subsection`]).

use crate::dynamics::run::Simulation;
use crate::dynamics::AnalysisError;
use crate::model::{RotorBearing, State};

/// Largest denominator tried by [`rational_bn`].
pub(crate) const MAX_BN_DENOMINATOR: u32 = 64;
/// How close `p / q` must be to `Bn` to count as equal.
pub(crate) const BN_RATIONAL_TOL: f64 = 1e-9;

/// Which period the section is taken at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SectionPeriod {
    /// `T_r = 60 / n = 1 / f_r`.
    Shaft,
    /// `T_vc = 1 / f_vc`: the section of the paper's bifurcation diagrams, the one
    /// with which their descriptions (a period-1 response as 7 points) hold.
    Vc,
    /// The common period `q / f_r = p / f_vc` of both forcings, or `T_r` when `Bn`
    /// is not rational.
    Forcing,
}

crate::named_enum!(SectionPeriod, "section period", { Shaft => "shaft", Vc => "vc", Forcing => "forcing" });

impl SectionPeriod {
    /// Every section period, in the order of the variants.
    pub const ALL: [SectionPeriod; 3] = [
        SectionPeriod::Shaft,
        SectionPeriod::Vc,
        SectionPeriod::Forcing,
    ];

    /// The period in s; `f64::INFINITY` when the shaft stands still.
    pub fn seconds(&self, model: &RotorBearing) -> f64 {
        let f_r = model.f_r();
        if f_r.is_nan() || f_r <= 0.0 {
            return f64::INFINITY;
        }
        match self {
            SectionPeriod::Shaft => 1.0 / f_r,
            SectionPeriod::Vc => 1.0 / model.f_vc(),
            SectionPeriod::Forcing => match rational_bn(model.bearing.bn()) {
                Some((_, q)) => f64::from(q) / f_r,
                None => 1.0 / f_r,
            },
        }
    }
}

/// `Bn = p / q` in lowest terms with `q <= 64`, to within `1e-9`; `None` for a `Bn`
/// that is not a positive finite number or has no such fraction.
pub fn rational_bn(bn: f64) -> Option<(u32, u32)> {
    if !(bn.is_finite() && bn > 0.0) {
        return None;
    }
    // The smallest q that works gives the fraction in lowest terms.
    (1..=MAX_BN_DENOMINATOR).find_map(|q| {
        let p = (bn * f64::from(q)).round();
        let ok = p >= 1.0
            && p <= f64::from(u32::MAX)
            && (bn - p / f64::from(q)).abs() <= BN_RATIONAL_TOL;
        ok.then_some((p as u32, q))
    })
}

/// Section period used when nothing rotates (n = 0), where no period exists: 10 ms,
/// long against the contact mode (~1 ms), so the section still shows a settled state.
pub const STATIC_SECTION_S: f64 = 0.01;

impl SectionPeriod {
    /// The period to sample at, s: [`SectionPeriod::seconds`], or
    /// [`STATIC_SECTION_S`] where there is none (n = 0).
    pub fn sampling_period(&self, model: &RotorBearing) -> f64 {
        let t = self.seconds(model);
        if t.is_finite() && t > 0.0 {
            t
        } else {
            STATIC_SECTION_S
        }
    }
}

/// The instants of a stroboscopic section, `t_k = t_0 + k T` for `k = 0 .. n`:
/// the one clock every section of the crate is read at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strobe {
    t0: f64,
    period: f64,
    n: usize,
}

impl Strobe {
    /// `n` instants `period` apart from `t0`; `period` must be a finite number > 0
    /// and `t0` finite.
    /// # Errors
    ///
    /// `period` not finite and positive, or `t0` not finite
    /// ([`AnalysisError::BadArgument`]).
    ///
    pub fn new(t0: f64, period: f64, n: usize) -> Result<Strobe, AnalysisError> {
        let bad = |name, value, allowed| AnalysisError::BadArgument {
            what: "Poincaré section",
            name,
            value,
            allowed,
        };
        if !(period.is_finite() && period > 0.0) {
            return Err(bad(
                "period",
                period,
                "a finite number of seconds > 0 (speed 0 has no section)",
            ));
        }
        if !t0.is_finite() {
            return Err(bad("t0", t0, "a finite time in s"));
        }
        Ok(Strobe { t0, period, n })
    }

    /// `t_0 + phase T`: the section instant `t_k` at `phase = k`, and points between
    /// them at fractional phases. From the phase, never by accumulating `T`, so that
    /// long sections do not drift.
    pub fn at(&self, phase: f64) -> f64 {
        self.t0 + phase * self.period
    }

    /// `t_0, t_1, ..., t_{n-1}`.
    pub fn instants(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.n).map(|k| self.at(k as f64))
    }

    /// The first instant `t_0`, s.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// The period `T`, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// How many instants, `n`.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there is no instant.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
}

/// The states at `t0 + k period`, `k = 0 .. n`, from dense output.
///
/// `t0` must not lie before the integrator's last step (any `t0 >= sim.t()` is
/// safe, and so is the time just returned by [`Simulation::advance_to`]): the
/// integrator cannot go back. `period` must be a finite number > 0.
/// # Errors
///
/// `period` not finite and positive ([`Strobe::new`]), or an integration that
/// fails on the way ([`AnalysisError::Solver`]).
///
pub fn section(
    sim: &mut Simulation,
    t0: f64,
    period: f64,
    n: usize,
) -> Result<Vec<State>, AnalysisError> {
    let strobe = Strobe::new(t0, period, n)?;
    let mut out = Vec::with_capacity(n);
    sim.sample_at(strobe.instants(), |_, y| out.push(*y))?;
    Ok(out)
}

/// The section at the forcing period `forcing_period` from one taken every
/// `period`: every m-th point when the forcing period is m section periods (7 VC
/// periods for Bn = 3.5, to 1e-6), else the section itself (a section at the
/// forcing period already, or one with no whole ratio to it).
pub fn forcing_subsection(section: &[f64], period: f64, forcing_period: f64) -> Vec<f64> {
    let ratio = forcing_period / period;
    let m = ratio.round();
    if m >= 1.0 && (ratio - m).abs() < 1e-6 {
        section.iter().step_by(m as usize).copied().collect()
    } else {
        section.to_vec()
    }
}

#[cfg(test)]
mod tests {
    //! References: the analytic steady state of the rotor without contact (a forced
    //! linear oscillator), and fine fixed-step RK4 whose steps land on every t_k.
    use super::*;
    use crate::config::Params;
    use crate::solver::rk4;
    use std::f64::consts::PI;

    /// The paper's rotor with a gap so wide that the balls never touch, a support
    /// spring, and no load: `m q'' + c q' + k q = m e w^2 (cos w t, sin w t)`.
    fn free_rotor() -> Params {
        let mut p = Params::paper();
        p.bearing.gap_um = 1000.0;
        p.rotor.stiffness_n_per_m = 1.0e5;
        p.operating.radial_load_n = 0.0;
        p.operating.speed_rpm = 3000.0;
        p.solver.rel_tol = 1e-10;
        p.solver.abs_tol_nm = 1e-6;
        p
    }

    #[test]
    fn section_of_a_forced_linear_oscillator_is_its_steady_state() {
        let params = free_rotor();
        let mut sim = Simulation::new(&params);
        let m = sim.model.clone();
        let (w, k, c, mass) = (m.omega, m.stiffness, m.damping, m.mass);
        let force = mass * m.eccentricity * w * w;
        // Steady state u = X cos(w t - phi), v = X sin(w t - phi).
        let x_amp = force / ((k - mass * w * w).powi(2) + (c * w).powi(2)).sqrt();
        let phi = (c * w).atan2(k - mass * w * w);
        assert!(x_amp < 0.5 * m.bearing.gap, "the balls must stay clear");

        // The transient decays as exp(-c t / 2m) = exp(-208 t): by 0.25 s it is
        // e^-52 ~ 3e-23 of the start (a few µm), far below the check below.
        let t0 = 0.25;
        let period = SectionPeriod::Shaft.seconds(&m);
        assert!((period - 0.02).abs() < 1e-15);
        sim.advance_to(t0).unwrap();
        let pts = section(&mut sim, t0, period, 20).unwrap();
        assert_eq!(pts.len(), 20);
        for (i, y) in pts.iter().enumerate() {
            let t = t0 + i as f64 * period;
            let (s, co) = (w * t - phi).sin_cos();
            let want = [x_amp * co, x_amp * s, -x_amp * w * s, x_amp * w * co];
            // The run's tolerances (rel 1e-10, abs 1e-15 m) keep the global error
            // near 1e-9 of X (6.7 µm) after ~12 periods; allow 1e-8 X and the
            // corresponding 1e-8 X w on the velocities.
            for j in 0..4 {
                let scale = if j < 2 { x_amp } else { x_amp * w };
                assert!(
                    (y[j] - want[j]).abs() < 1e-8 * scale,
                    "k {i} component {j}: {} vs {}",
                    y[j],
                    want[j]
                );
            }
        }
    }

    #[test]
    fn dense_output_equals_integrating_to_each_instant() {
        // Against RK4 whose fixed steps land on every t_k. The rotor with contact,
        // where the section is not a closed-form curve: the paper's set at 3000
        // rpm, started from rest (an impact-like transient). The Hertz force is
        // only C^1 in time where a ball enters contact, so RK4 converges slowly:
        // with h = T_vc / 16000 it agrees with h = T_vc / 64000 to 2e-17 m. The
        // dense output of a run at rel_tol 1e-13 (abs 1e-18 m) then agrees with it
        // to ~5e-16 m over three VC periods (measured); allow 2e-15 m, 2e-10 of the
        // gap. A sample taken at the end of the step instead of at t_k would be off
        // by |v'| times up to a step, ~1e-8 m.
        let mut params = Params::paper();
        params.operating.speed_rpm = 3000.0;
        params.solver.rel_tol = 1e-13;
        params.solver.abs_tol_nm = 1e-9;
        let mut sim = Simulation::new(&params);
        let y0 = sim.state();
        let period = SectionPeriod::Vc.seconds(&sim.model);
        let pts = section(&mut sim, 0.0, period, 4).unwrap();
        let steps = 16000u64;
        let h = period / steps as f64;
        let mut y = y0;
        for (k, p) in pts.iter().enumerate() {
            if k > 0 {
                y = rk4(&sim.model, (k - 1) as f64 * period, y, h, steps);
            }
            for j in 0..2 {
                assert!(
                    (p[j] - y[j]).abs() < 2e-15,
                    "k {k} component {j}: dense {} rk4 {}",
                    p[j],
                    y[j]
                );
            }
        }
    }

    #[test]
    fn section_periods_follow_bn() {
        let params = Params::paper();
        let mut m = RotorBearing::from_params(&params);
        m.omega = 2.0 * PI * 1200.0 / 60.0; // f_r = 20 Hz, f_vc = 70 Hz
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12 * b;
        assert!(close(SectionPeriod::Shaft.seconds(&m), 0.05));
        assert!(close(SectionPeriod::Vc.seconds(&m), 1.0 / 70.0));
        // Bn = 7/2: T_F = 2 T_r = 7 T_vc.
        assert!(close(SectionPeriod::Forcing.seconds(&m), 0.1));
        m.omega = 0.0;
        assert_eq!(SectionPeriod::Vc.seconds(&m), f64::INFINITY);
        assert_eq!(SectionPeriod::Forcing.seconds(&m), f64::INFINITY);
    }

    #[test]
    fn rational_bn_finds_lowest_terms() {
        assert_eq!(rational_bn(3.5), Some((7, 2)));
        assert_eq!(rational_bn(3.0), Some((3, 1)));
        assert_eq!(rational_bn(10.0 / 3.0), Some((10, 3)));
        assert_eq!(rational_bn(355.0 / 64.0), Some((355, 64)));
        assert_eq!(rational_bn(2f64.sqrt()), None);
        assert_eq!(rational_bn(3.5 + 1e-7), None);
        assert_eq!(rational_bn(0.0), None);
        assert_eq!(rational_bn(f64::NAN), None);
    }

    #[test]
    fn section_period_parses_and_prints() {
        for p in SectionPeriod::ALL {
            assert_eq!(p.to_string().parse::<SectionPeriod>(), Ok(p));
        }
        let err = "daily".parse::<SectionPeriod>().unwrap_err().to_string();
        assert!(err.contains("daily") && err.contains("forcing"), "{err}");
        // serde uses the same names.
        let toml: SectionPeriod = serde_json::from_str("\"vc\"").unwrap();
        assert_eq!(toml, SectionPeriod::Vc);
    }

    #[test]
    fn strobe_instants_are_counted_from_k() {
        // t_k = t_0 + k T exactly as written, never accumulated (which rounds at
        // every addition: the accumulated t_k differs, checked so that this test
        // can fail), and fractional phases fall between.
        let s = Strobe::new(0.5, 1.0 / 70.0, 1_000_001).unwrap();
        let last = s.instants().last().unwrap();
        assert_eq!(last, 0.5 + 1e6 * (1.0 / 70.0));
        let accumulated = (0..1_000_000).fold(0.5, |t, _| t + 1.0 / 70.0);
        assert_ne!(accumulated, last);
        assert_eq!(s.at(3.0), s.instants().nth(3).unwrap());
        assert!(s.at(2.0) < s.at(2.5) && s.at(2.5) < s.at(3.0));
        assert_eq!((s.len(), s.t0(), s.period()), (1_000_001, 0.5, 1.0 / 70.0));
        for (t0, period) in [
            (0.0, 0.0),
            (0.0, -1.0),
            (0.0, f64::NAN),
            (f64::INFINITY, 1.0),
        ] {
            assert!(
                matches!(
                    Strobe::new(t0, period, 3),
                    Err(AnalysisError::BadArgument { .. })
                ),
                "t0 {t0} period {period}"
            );
        }
    }

    #[test]
    fn the_static_period_stands_in_at_standstill() {
        let mut m = RotorBearing::from_params(&Params::paper());
        m.omega = 0.0;
        for p in SectionPeriod::ALL {
            assert_eq!(p.sampling_period(&m), STATIC_SECTION_S);
        }
        m.omega = 2.0 * PI * 1200.0 / 60.0;
        assert_eq!(
            SectionPeriod::Vc.sampling_period(&m),
            SectionPeriod::Vc.seconds(&m)
        );
    }

    #[test]
    fn forcing_subsection_keeps_one_point_per_forcing_period() {
        // A VC section of Bn = 7/2 has 7 points per forcing period: keep 0, 7, 14.
        let vc: Vec<f64> = (0..20).map(f64::from).collect();
        let t_vc = 1.0 / 70.0;
        assert_eq!(
            forcing_subsection(&vc, t_vc, 7.0 * t_vc),
            vec![0.0, 7.0, 14.0]
        );
        // Already at the forcing period, or no whole ratio: unchanged.
        assert_eq!(forcing_subsection(&vc, 0.1, 0.1), vc);
        assert_eq!(forcing_subsection(&vc, 1.0, 2f64.sqrt()), vc);
        assert_eq!(forcing_subsection(&vc, 1.0, 0.3), vc);
        // A ratio within 1e-6 of a whole number counts (rounding of 1/f periods).
        assert_eq!(forcing_subsection(&vc, 1.0, 2.0 + 1e-9).len(), 10);
    }

    #[test]
    fn a_zero_period_is_refused() {
        let mut sim = Simulation::new(&Params::paper());
        let err = section(&mut sim, 0.0, f64::INFINITY, 3)
            .unwrap_err()
            .to_string();
        assert!(err.contains("period"), "{err}");
    }
}
