//! The steady state of one operating point, measured: the one way the command
//! line, the figures and the dashboard analyse a run.
//!
//! A run starts at the static rest position at t = 0, drops a transient, and then,
//! from `t_0`, the first whole forcing period after the transient (so that sections of
//! different runs share the phase of the forcing):
//! - samples `[u, v, u', v']` uniformly over a window of whole forcing periods (so the
//!   shaft and VC lines fall on FFT bins), for the time series and its spectrum;
//! - samples the Poincaré section at `t_0 + k T` from dense output, while a shadow
//!   trajectory renormalised at each section instant measures the largest Lyapunov
//!   exponent;
//! - classifies the response from the section at the forcing period, the 0-1 test
//!   and the Lyapunov exponent ([`super::classify`]).

use super::classify::{classify, Evidence, Regime};
use super::lyapunov::{LyapunovTracker, ROTOR_D0};
use super::poincare::SectionPeriod;
use super::run::{Simulation, TimeSeries};
use super::spectrum::{amplitude_spectrum, find_peaks, whole_periods_duration, Peak, Spectrum};
use super::zero_one::zero_one_test;
use crate::config::Params;
use crate::model::RotorBearing;
use crate::solver::{SolverError, Stats};
use std::fmt::Write as _;

/// Section period used when nothing rotates (n = 0), where no period exists: 10 ms,
/// long against the contact mode (~1 ms), so the section still shows a settled state.
pub const STATIC_SECTION_S: f64 = 0.01;

/// Uniform sub-samples per section period used for the min/max of Y (dense output
/// evaluations only; no extra integration).
const SUBSAMPLES: usize = 8;

/// Section intervals at the start of an observation left out of the Lyapunov
/// average: the shadow starts displaced equally in every scaled component and needs
/// a few intervals to turn into the most expanding direction; that turning can show
/// as growth (measured ln(d/d0) = +1.9 in the first interval at n = 0, where the true
/// exponent is -0.9/s) and would bias a short average. The first tenth of the
/// intervals, at most this many, are skipped.
pub const LYAPUNOV_WARMUP_INTERVALS: usize = 10;

/// What one steady-state observation found.
#[derive(Debug, Clone)]
pub struct Observation {
    /// States at the section instants `t_0 + k T`.
    pub section: Vec<[f64; 4]>,
    pub section_period_s: f64,
    pub t0: f64,
    pub regime: Regime,
    pub k01: f64,
    /// Largest Lyapunov exponent, 1/s.
    pub lyapunov: f64,
    pub y_min: f64,
    pub y_max: f64,
    /// Cost of the observation: the main trajectory's steps since `t0` plus the
    /// Lyapunov shadow's.
    pub stats: Stats,
    /// The shadow trajectory's share of `stats`.
    pub shadow_stats: Stats,
}

/// The forcing period of a model: the common period of the shaft and VC forcing
/// (2 shaft revolutions for Bn = 3.5), or the static section period at n = 0.
pub fn forcing_period(model: &RotorBearing) -> f64 {
    section_period(model, SectionPeriod::Forcing)
}

/// The period of `section`, or the static section period where it has none (n = 0).
fn section_period(model: &RotorBearing, section: SectionPeriod) -> f64 {
    let t = section.seconds(model);
    if t.is_finite() && t > 0.0 {
        t
    } else {
        STATIC_SECTION_S
    }
}

/// The first whole forcing period at or after `t`: where the unbalance points along
/// +x and the balls stand where they stood at t = 0, whatever the speed.
pub fn aligned_start(model: &RotorBearing, t: f64) -> f64 {
    let tf = forcing_period(model);
    (t / tf - 1e-9).ceil() * tf
}

/// Drop `transient_s`, then sample `samples` section points with period `section`,
/// with the Lyapunov exponent and the range of Y, and classify. The simulation is
/// left at the last section instant (or a little beyond).
pub fn observe(
    sim: &mut Simulation,
    params: &Params,
    transient_s: f64,
    section: SectionPeriod,
    samples: usize,
) -> Result<Observation, SolverError> {
    let t0 = aligned_start(&sim.model, sim.t() + transient_s);
    let y0 = sim.advance_to(t0)?;
    observe_from(sim, params, (t0, y0), section, samples, None, &|_| true).map(|(o, _)| o)
}

/// [`observe`] from an aligned `t0` already reached (state `y0` there), optionally also recording a
/// uniform time series `(dt, n)` starting at `t0` in the same pass. `progress` gets
/// the rotor time reached, s, at every sample and at least every
/// [`PROGRESS_INTERVAL_S`] of rotor time, and stops the run
/// ([`SolverError::Interrupted`]) by returning false.
fn observe_from(
    sim: &mut Simulation,
    params: &Params,
    (t0, y0): (f64, [f64; 4]),
    section: SectionPeriod,
    samples: usize,
    uniform: Option<(f64, usize)>,
    progress: &dyn Fn(f64) -> bool,
) -> Result<(Observation, TimeSeries), SolverError> {
    let stats_before = sim.stats();
    let period = section_period(&sim.model, section);
    let mut tracker = LyapunovTracker::for_rotor(sim, params, t0, &y0, ROTOR_D0)?;
    let warmup = LYAPUNOV_WARMUP_INTERVALS.min(samples / 10);
    let mut intervals = 0usize;
    let (mut log_growth, mut t_growth_start, mut t_last) = (0.0, t0, t0);
    let mut section_states = Vec::with_capacity(samples);
    let (mut y_min, mut y_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut series = TimeSeries::default();

    // Merge three grids in time order: section instants (kind 0), sub-samples for the
    // range of Y (kind 1) and the uniform series (kind 2).
    let mut times: Vec<(f64, u8)> = Vec::with_capacity(samples * SUBSAMPLES);
    for k in 0..samples {
        for j in 0..SUBSAMPLES {
            let t = t0 + (k as f64 + j as f64 / SUBSAMPLES as f64) * period;
            times.push((t, if j == 0 { 0 } else { 1 }));
        }
    }
    if let Some((dt, n)) = uniform {
        series.t.reserve(n);
        series.states.reserve(n);
        times.extend((0..n).map(|k| (t0 + k as f64 * dt, 2)));
    }
    times.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));

    for (t, kind) in times {
        let y = advance_checked(sim, t, progress)?;
        if !progress(t) {
            return Err(SolverError::Interrupted { t });
        }
        match kind {
            0 => {
                if t > t0 {
                    let g = tracker.renormalise_at(&y, t)?;
                    intervals += 1;
                    t_last = t;
                    if intervals <= warmup {
                        t_growth_start = t;
                    } else {
                        log_growth += g;
                    }
                }
                section_states.push(y);
                y_min = y_min.min(y[1]);
                y_max = y_max.max(y[1]);
            }
            1 => {
                y_min = y_min.min(y[1]);
                y_max = y_max.max(y[1]);
            }
            _ => {
                series.t.push(t);
                series.states.push(y);
            }
        }
    }

    let section_y: Vec<f64> = section_states.iter().map(|s| s[1]).collect();
    let k01 = zero_one_test(&section_y);
    let lyapunov = if intervals > warmup {
        log_growth / (t_last - t_growth_start)
    } else {
        f64::NAN
    };
    // The section at the forcing period: every m-th point when the forcing period
    // is m section periods (7 VC periods for Bn = 3.5), else the section itself.
    let tf = forcing_period(&sim.model);
    let ratio = tf / period;
    let m = ratio.round();
    let forcing_section: Vec<f64> = if m >= 1.0 && (ratio - m).abs() < 1e-6 {
        section_y.iter().step_by(m as usize).copied().collect()
    } else {
        section_y.clone()
    };
    let regime = classify(&Evidence {
        section: forcing_section,
        signal_range: y_max - y_min,
        k01,
        lyapunov,
        forcing_frequency_hz: 1.0 / tf,
        forced: sim.model.omega != 0.0,
    });
    let after = sim.stats();
    let stats = Stats {
        accepted_steps: after.accepted_steps - stats_before.accepted_steps,
        rejected_steps: after.rejected_steps - stats_before.rejected_steps,
        rhs_evals: after.rhs_evals - stats_before.rhs_evals,
        wall: after.wall - stats_before.wall,
    }
    .merged(tracker.stats());
    let shadow_stats = tracker.stats();
    Ok((
        Observation {
            section: section_states,
            section_period_s: period,
            t0,
            regime,
            k01,
            lyapunov,
            y_min,
            y_max,
            stats,
            shadow_stats,
        },
        series,
    ))
}

/// How to run and sample one operating point.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SteadySpec {
    /// Time dropped from the static rest position, s.
    pub transient_s: f64,
    /// Steady-state window, s (rounded down to whole forcing periods).
    pub duration_s: f64,
    pub sample_rate_hz: f64,
    pub section: SectionPeriod,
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
    pub spectrum: Spectrum,
    pub peaks: Vec<Peak>,
    /// Section states and what was measured on them.
    pub section: Vec<[f64; 4]>,
    pub section_period_s: f64,
    pub regime: Regime,
    pub k01: f64,
    pub lyapunov: f64,
    pub f_r: f64,
    pub f_vc: f64,
    pub y_min: f64,
    pub y_max: f64,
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
    pub fn new(model: &RotorBearing, spec: &SteadySpec) -> RunPlan {
        let t0 = aligned_start(model, spec.transient_s);
        let window = whole_periods_duration(spec.duration_s, forcing_period(model));
        let samples = (window * spec.sample_rate_hz).round().max(2.0) as usize;
        let period = section_period(model, spec.section);
        let t_end = t0 + window.max(spec.section_samples as f64 * period);
        RunPlan {
            t0,
            window,
            samples,
            t_end,
        }
    }

    /// Solver steps the run needs at least: the step is bounded by the contact
    /// mode's stability limit ([`crate::analysis::run::MAX_STEP_CONTACT_RADIANS`]).
    pub fn min_steps(&self, model: &RotorBearing) -> f64 {
        self.t_end * model.contact_mode_omega() / crate::analysis::run::MAX_STEP_CONTACT_RADIANS
    }
}

/// Longest stretch of rotor time between two progress reports, s: about 1700
/// solver steps (1 ms) at the paper's contact mode, so a stale dashboard run stops
/// within a millisecond or two even where samples are far apart (low speeds).
pub const PROGRESS_INTERVAL_S: f64 = 0.5;

/// `sim.advance_to(t)` in slices of at most [`PROGRESS_INTERVAL_S`], asking
/// `progress` after each whether to go on.
fn advance_checked(
    sim: &mut Simulation,
    t: f64,
    progress: &dyn Fn(f64) -> bool,
) -> Result<[f64; 4], SolverError> {
    while sim.t() + PROGRESS_INTERVAL_S < t {
        let next = sim.t() + PROGRESS_INTERVAL_S;
        sim.advance_to(next)?;
        if !progress(next) {
            return Err(SolverError::Interrupted { t: next });
        }
    }
    sim.advance_to(t)
}

/// Run and measure one operating point.
pub fn analyse(params: &Params, spec: &SteadySpec) -> Result<SteadyRun, SolverError> {
    analyse_with_progress(params, spec, &|_| true)
}

/// [`analyse`], reporting the fraction of the run's rotor time done (0 to 1) as it
/// goes, for a progress bar; the callback returning false stops the run with
/// [`SolverError::Interrupted`] (a dashboard whose parameters changed meanwhile).
pub fn analyse_with_progress(
    params: &Params,
    spec: &SteadySpec,
    progress: &dyn Fn(f64) -> bool,
) -> Result<SteadyRun, SolverError> {
    let mut sim = Simulation::new(params);
    let model = sim.model.clone();
    let RunPlan {
        t0,
        window,
        samples: n,
        t_end,
    } = RunPlan::new(&model, spec);
    let full_n = spec.full_points.max(2);
    let dt = window / n as f64;
    let fraction = |t: f64| progress((t / t_end).clamp(0.0, 1.0));
    // The history up to t0, sample by sample so that a stale run stops here too (at
    // low speed t0 is a whole forcing period: 120 s of rotor time at 1 rpm).
    let mut full = TimeSeries::default();
    let dt_full = t0 / (full_n - 1) as f64;
    for k in 0..full_n {
        let t = k as f64 * dt_full;
        full.t.push(t);
        full.states.push(advance_checked(&mut sim, t, &fraction)?);
        if !fraction(t) {
            return Err(SolverError::Interrupted { t });
        }
    }
    let y0 = sim.advance_to(t0)?;
    let (obs, steady) = observe_from(
        &mut sim,
        params,
        (t0, y0),
        spec.section,
        spec.section_samples,
        Some((dt, n)),
        &fraction,
    )?;
    progress(1.0);
    let spectrum = amplitude_spectrum(&steady.y(), 1.0 / dt);
    let peaks = if obs.regime == Regime::Equilibrium {
        // at rest the spectrum is rounding noise (~1e-21 m): no lines to list
        vec![]
    } else {
        find_peaks(
            &spectrum,
            model.f_vc(),
            model.f_r(),
            MAX_PEAKS,
            MIN_RELATIVE_PEAK,
        )
    };
    let (y_min, y_max) = steady
        .y()
        .iter()
        .fold((obs.y_min, obs.y_max), |(lo, hi), &y| {
            (lo.min(y), hi.max(y))
        });
    Ok(SteadyRun {
        full,
        steady,
        spectrum,
        peaks,
        section: obs.section,
        section_period_s: obs.section_period_s,
        regime: obs.regime,
        k01: obs.k01,
        lyapunov: obs.lyapunov,
        f_r: model.f_r(),
        f_vc: model.f_vc(),
        y_min,
        y_max,
        stats: sim.stats().merged(obs.shadow_stats),
    })
}

/// CSV of a time series: `t_s,u_m,v_m,du_m_per_s,dv_m_per_s`.
pub fn time_series_csv(ts: &TimeSeries) -> String {
    let mut s = String::with_capacity(ts.t.len() * 80);
    s.push_str("t_s,u_m,v_m,du_m_per_s,dv_m_per_s\n");
    for (t, y) in ts.t.iter().zip(&ts.states) {
        let _ = writeln!(s, "{t:.9},{:e},{:e},{:e},{:e}", y[0], y[1], y[2], y[3]);
    }
    s
}

/// Spectral lines as JSON, SI: `[{"freq_hz", "amplitude_m", "label"}, ...]`.
pub fn peaks_json(peaks: &[Peak]) -> serde_json::Value {
    peaks
        .iter()
        .map(|p| {
            serde_json::json!({
                "freq_hz": p.freq_hz,
                "amplitude_m": p.amplitude,
                "label": p.label.map(|l| l.ascii()),
            })
        })
        .collect()
}

/// The JSON summary of `bearing simulate`.
pub fn summary_json(params: &Params, spec: &SteadySpec, run: &SteadyRun) -> serde_json::Value {
    serde_json::json!({
        // C_b as used: given, or computed from [bearing.material] (eqs. 10-12)
        "hertz_constant_n_per_m1_5": RotorBearing::from_params(params).bearing.c_b,
        "f_r_hz": run.f_r,
        "f_vc_hz": run.f_vc,
        "bn": if run.f_r > 0.0 { run.f_vc / run.f_r } else { f64::NAN },
        "peaks": peaks_json(&run.peaks),
        "spectrum_resolution_hz": run.spectrum.df,
        "y_min_m": run.y_min,
        "y_max_m": run.y_max,
        "regime": run.regime.to_string(),
        "k01": run.k01,
        "lyapunov_per_s": run.lyapunov,
        "section_period_s": run.section_period_s,
        "solver": run.stats,
        "run": spec,
        "params": params,
    })
}

/// Two lines for a terminal.
pub fn summary_text(run: &SteadyRun) -> String {
    let dom = run
        .dominant()
        .map(|p| {
            format!(
                "{:.2} Hz{}",
                p.freq_hz,
                p.label.map(|l| format!(" ({l})")).unwrap_or_default()
            )
        })
        .unwrap_or_else(|| "none".into());
    format!(
        "f_r = {:.3} Hz, f_vc = {:.3} Hz, dominant {dom}, Y in [{:.4}, {:.4}] µm, {} (K = {:.2}, λ = {:.3} 1/s)\nsolver: {}",
        run.f_r,
        run.f_vc,
        run.y_min * 1e6,
        run.y_max * 1e6,
        run.regime,
        run.k01,
        run.lyapunov,
        run.stats
    )
}
