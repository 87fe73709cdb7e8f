//! One operating point, measured: the one way the command line, the figures and
//! the dashboard analyse a run.
//!
//! A run starts at the static rest position at t = 0, keeps a decimated history of
//! the transient, and from `t_0`, the first whole forcing period after it, observes
//! the steady state ([`super::observe`]) while it samples `[u, v, u', v']`
//! uniformly over a window of whole forcing periods (so that the shaft and VC lines
//! fall on FFT bins, [`whole_periods_duration`]); the spectrum of Y and its labelled
//! lines ([`crate::signal::spectrum`]) complete the [`SteadyRun`].

use super::{AnalysisError, Outcome};
use crate::config::Params;
use crate::dynamics::classify::Regime;
use crate::dynamics::lanes::now;
use crate::dynamics::observe::{advance_checked, aligned_start, forcing_period, never_stopped};
use crate::dynamics::observe::{observe_from, Observation, Window};
use crate::dynamics::poincare::SectionPeriod;
use crate::dynamics::run::{Simulation, TimeSeries};
use crate::model::RotorBearing;
use crate::signal::spectrum::{
    amplitude_spectrum, find_peaks, whole_periods_duration, Peak, Spectrum,
};
use crate::solver::Stats;

/// How to run and sample one operating point.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SteadySpec {
    /// Time dropped from the static rest position, s.
    pub transient_s: f64,
    /// Steady-state window, s (rounded down to whole forcing periods).
    pub duration_s: f64,
    /// The uniform sampling rate of the steady window, Hz.
    pub sample_rate_hz: f64,
    /// Which period the Poincaré section samples at.
    pub section: SectionPeriod,
    /// Poincaré section points.
    pub section_samples: usize,
    /// Points kept of the full history from t = 0 (decimated evenly).
    pub full_points: usize,
}

impl Default for SteadySpec {
    fn default() -> Self {
        SteadySpec {
            transient_s: 0.5,
            duration_s: 1.0,
            sample_rate_hz: 5000.0,
            section: SectionPeriod::Vc,
            section_samples: 100,
            full_points: 2000,
        }
    }
}

/// One operating point, measured.
#[derive(Debug, Clone)]
pub struct SteadyRun {
    /// From t = 0 to the start of the steady window, decimated.
    pub full: TimeSeries,
    /// The steady window, uniformly sampled.
    pub steady: TimeSeries,
    /// The amplitude spectrum of Y over the steady window.
    pub spectrum: Spectrum,
    /// The spectrum's lines, strongest first (none at rest).
    pub peaks: Vec<Peak>,
    /// The rotation frequency f_r, Hz.
    pub f_r: f64,
    /// The varying-compliance frequency f_vc, Hz.
    pub f_vc: f64,
    /// The section and what was measured on it; its range of Y covers the uniform
    /// samples too.
    pub obs: Observation,
    /// The whole run's cost, from t = 0, the Lyapunov shadow included.
    pub stats: Stats,
}

impl SteadyRun {
    /// The strongest spectral line, if any.
    pub fn dominant(&self) -> Option<&Peak> {
        self.peaks.first()
    }
}

/// Peaks kept in a run's list, and the smallest kept relative to the largest.
pub const MAX_PEAKS: usize = 12;
/// See [`MAX_PEAKS`].
pub const MIN_RELATIVE_PEAK: f64 = 0.01;

/// What a run of [`analyse`] will do, known before it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunPlan {
    /// Start of the steady window: the first whole forcing period after the
    /// transient, s.
    pub t0: f64,
    /// Steady window: whole forcing periods, at least one, s.
    pub window: f64,
    /// Uniform samples in the window.
    pub samples: usize,
    /// Rotor time at the end of the run (window or section, whichever is longer), s.
    pub t_end: f64,
}

impl RunPlan {
    /// The plan of `spec` on `model`.
    pub fn new(model: &RotorBearing, spec: &SteadySpec) -> RunPlan {
        let t0 = aligned_start(model, spec.transient_s);
        let window = whole_periods_duration(spec.duration_s, forcing_period(model));
        let samples = (window * spec.sample_rate_hz).round().max(2.0) as usize;
        let period = spec.section.sampling_period(model);
        let t_end = t0 + window.max(spec.section_samples as f64 * period);
        RunPlan {
            t0,
            window,
            samples,
            t_end,
        }
    }

    /// Solver steps the run needs at least: the step is bounded by the contact
    /// mode's stability limit ([`crate::dynamics::run::MAX_STEP_CONTACT_RADIANS`]).
    pub fn min_steps(&self, model: &RotorBearing) -> f64 {
        self.t_end * model.contact_mode_omega() / crate::dynamics::run::MAX_STEP_CONTACT_RADIANS
    }
}

/// Run and measure one operating point.
///
/// # Errors
///
/// The solver gave up, or a measured quantity stopped being finite
/// ([`AnalysisError`]); the parameter set was validated when it was made.
pub fn analyse(params: &Params, spec: &SteadySpec) -> Result<SteadyRun, AnalysisError> {
    analyse_with_progress(params, spec, &|_| true).map(never_stopped)
}

/// [`analyse`], reporting the fraction of the run's rotor time done (0 to 1) as it
/// goes, for a progress bar; the callback returning false stops the run
/// ([`Outcome::Interrupted`]: a dashboard whose parameters changed meanwhile).
///
/// # Errors
///
/// As [`analyse`].
pub fn analyse_with_progress(
    params: &Params,
    spec: &SteadySpec,
    progress: &dyn Fn(f64) -> bool,
) -> Result<Outcome<SteadyRun>, AnalysisError> {
    let mut sim = Simulation::new(params);
    let model = sim.model.clone();
    let plan = RunPlan::new(&model, spec);
    let fraction = |t: f64| progress((t / plan.t_end).clamp(0.0, 1.0));
    let full = try_completed!(history(&mut sim, plan.t0, spec.full_points, &fraction)?);
    let y0 = sim.advance_to(plan.t0)?;
    let before_t0 = sim.stats();
    let dt = plan.window / plan.samples as f64;
    let window = Window {
        section: spec.section,
        samples: spec.section_samples,
        uniform: Some((dt, plan.samples)),
    };
    let (mut obs, steady) = try_completed!(observe_from(
        &mut sim,
        params,
        (plan.t0, y0),
        &window,
        &fraction
    )?);
    progress(1.0);
    let spectrum = amplitude_spectrum(&steady.y(), 1.0 / dt);
    let peaks = lines(&spectrum, &model, obs.regime);
    for y in steady.y() {
        obs.y_min = obs.y_min.min(y);
        obs.y_max = obs.y_max.max(y);
    }
    // The whole run: the history and the observation (which holds the shadow's).
    let stats = before_t0.merged(obs.stats);
    Ok(Outcome::Completed(SteadyRun {
        full,
        steady,
        spectrum,
        peaks,
        f_r: model.f_r(),
        f_vc: model.f_vc(),
        obs,
        stats,
    }))
}

/// The history up to `t0`, `points` samples (at least 2) from t = 0, sample by
/// sample so that a stale run stops here too (at low speed t0 is a whole forcing
/// period: 120 s of rotor time at 1 rpm).
fn history(
    sim: &mut Simulation,
    t0: f64,
    points: usize,
    progress: &dyn Fn(f64) -> bool,
) -> Result<Outcome<TimeSeries>, AnalysisError> {
    let n = points.max(2);
    let dt = t0 / (n - 1) as f64;
    let mut full = TimeSeries::default();
    for k in 0..n {
        let t = k as f64 * dt;
        full.t.push(t);
        full.states
            .push(try_completed!(now(advance_checked(sim, t, progress))?));
        if !progress(t) {
            return Ok(Outcome::Interrupted { t_s: t });
        }
    }
    Ok(Outcome::Completed(full))
}

/// The labelled lines of a run's spectrum; none at rest, where the spectrum is
/// rounding noise (~1e-21 m).
fn lines(spectrum: &Spectrum, model: &RotorBearing, regime: Regime) -> Vec<Peak> {
    if regime == Regime::Equilibrium {
        return vec![];
    }
    find_peaks(
        spectrum,
        model.f_vc(),
        model.f_r(),
        MAX_PEAKS,
        MIN_RELATIVE_PEAK,
    )
}

#[cfg(test)]
mod tests {
    //! References: the Floquet exponent of the variational equations for the
    //! production exponent, the run plan worked out by hand, and the observation
    //! itself for what the run adds to it.
    use super::*;
    use crate::dynamics::lyapunov::rotor_scale;
    use crate::dynamics::test_systems::rotor_floquet;

    fn at(rpm: &str) -> Params {
        Params::paper().set("speed_rpm", rpm).unwrap()
    }

    #[test]
    fn production_exponent_matches_the_floquet_exponent_at_1200_rpm() {
        // What `bearing simulate` reports (the default spec: 100 VC periods, the
        // first 10 intervals as warm-up) against the largest Floquet exponent of the
        // orbit through the run's own t_0 state (variational equations, tight
        // tolerances). Error budget, measured: at tight tolerances (rel 1e-10) the
        // estimate is 0.02 % off over 100 periods and 0.7 % above over 300 (the
        // finite separation d0 = 1e-3 gap, see ROTOR_D0, and what is left of the
        // start direction); the default tolerances' noise at d0 adds 0.4 %.
        // Measured total +0.44 %
        // (-173.65 vs -172.89 1/s; without the warm-up it would be -171.18). 1.5 %
        // allows them all at once and still fails a time base off by the warm-up
        // (10 %); the damping bound -c/2m = -208 1/s is 20 % away. (That the warm-up
        // is the tracker's is checked bit for bit in `observe`.)
        let params = at("1200");
        let run = analyse(&params, &SteadySpec::default()).unwrap();
        assert_eq!(run.obs.regime, Regime::Periodic { period: 1 });
        let m = RotorBearing::from_params(&params);
        let f = rotor_floquet(&m, run.obs.t0, run.obs.section[0]);
        assert!(f.closure_m < 1e-6 * rotor_scale(&m)[0], "not T_F-periodic");
        let (lambda, reference) = (run.obs.lyapunov, f.exponent);
        eprintln!("1200 rpm: analyse {lambda} 1/s, Floquet {reference} 1/s");
        assert!(
            (lambda - reference).abs() < 0.015 * reference.abs(),
            "{lambda} vs {reference}"
        );
    }

    #[test]
    fn the_plan_is_whole_forcing_periods() {
        // 1200 rpm: T_F = 0.1 s, T_vc = 1/70 s. Transient 0.25 s -> t_0 = 0.3 s;
        // 0.45 s -> a window of 4 periods, 0.4 s, 2000 samples at 5 kHz; the 100
        // section periods (1.43 s) outlast the window: t_end = 1.7286 s.
        let m = RotorBearing::from_params(&at("1200"));
        let spec = SteadySpec {
            transient_s: 0.25,
            duration_s: 0.45,
            ..SteadySpec::default()
        };
        let plan = RunPlan::new(&m, &spec);
        assert!((plan.t0 - 0.3).abs() < 1e-12, "{plan:?}");
        assert!((plan.window - 0.4).abs() < 1e-12, "{plan:?}");
        assert_eq!(plan.samples, 2000);
        assert!(
            (plan.t_end - (0.3 + 100.0 / 70.0)).abs() < 1e-12,
            "{plan:?}"
        );
        // At rest the static section period (10 ms) and no forcing period: the
        // window stays as asked, from t_0 = the transient rounded to 10 ms.
        let m0 = RotorBearing::from_params(&at("0"));
        let p0 = RunPlan::new(&m0, &spec);
        assert!((p0.t0 - 0.25).abs() < 1e-12 && (p0.window - 0.45).abs() < 1e-12);
    }

    #[test]
    fn a_run_is_its_history_window_and_observation() {
        let params = at("1200");
        let spec = SteadySpec {
            transient_s: 0.25,
            duration_s: 0.45,
            full_points: 50,
            ..SteadySpec::default()
        };
        let plan = RunPlan::new(&RotorBearing::from_params(&params), &spec);
        let run = analyse(&params, &spec).unwrap();
        // The history: from t = 0 to t_0, evenly.
        assert_eq!(run.full.t.len(), 50);
        assert_eq!(run.full.t[0], 0.0);
        assert!((run.full.t[49] - plan.t0).abs() < 1e-12);
        // The window from t_0, the section's first instant, in the same pass.
        assert_eq!(run.steady.t.len(), plan.samples);
        assert_eq!(run.steady.t[0], run.obs.t0);
        assert_eq!(run.steady.states[0], run.obs.section[0]);
        assert_eq!(run.obs.section.len(), spec.section_samples);
        // The range is the observation's widened by the window's samples.
        let y = run.steady.y();
        assert!(y
            .iter()
            .all(|v| (run.obs.y_min..=run.obs.y_max).contains(v)));
        assert!(run
            .obs
            .section_y()
            .all(|v| (run.obs.y_min..=run.obs.y_max).contains(&v)));
        // The spectrum of the window: 2000 samples at 5 kHz, 2.5 Hz bins; f_vc on a
        // bin and the strongest line. On a bin the refined frequency moves only by
        // the other lines' leakage into the neighbouring bins (measured 1e-6 bin);
        // allow 0.01 bin.
        assert!((run.spectrum.df - 2.5).abs() < 1e-9);
        let line = run.dominant().unwrap();
        assert!(
            (line.freq_hz - 70.0).abs() < 0.01 * run.spectrum.df,
            "{line:?}"
        );
        assert_eq!((run.f_r, run.f_vc), (20.0, 70.0));
        // The whole run's cost contains the observation's.
        assert!(run.stats.accepted_steps > run.obs.stats.accepted_steps);
        assert!(run.stats.rhs_evals > run.obs.stats.rhs_evals);
    }

    #[test]
    fn at_rest_there_are_no_lines() {
        let run = analyse(
            &at("0"),
            &SteadySpec {
                duration_s: 0.2,
                ..SteadySpec::default()
            },
        )
        .unwrap();
        assert_eq!(run.obs.regime, Regime::Equilibrium);
        assert!(run.peaks.is_empty() && run.dominant().is_none());
        assert!(!run.spectrum.amp.is_empty());
    }
}
