//! What the panels show of one run: [`RunView`], the few screen-ready vectors
//! (display units: µm, mm/s, Hz) made from an analysed run off the UI thread, so
//! that drawing only reads. The physics and the analysis are not here: a run is
//! [`bearing_core::dynamics::steady::analyse`], its spectra
//! [`bearing_core::signal::spectrum`], its envelope spectra
//! [`bearing_core::signal::envelope::analyse`], each turned into a view.
//!
//! Every plotted variable (X, Y, their velocities) gets its own [`Channel`] so that
//! switching the variable on screen is a redraw, not a rerun.

use bearing_core::config::Params;
use bearing_core::dynamics::classify::Regime;
use bearing_core::dynamics::run::TimeSeries;
use bearing_core::dynamics::steady::{self, SteadyRun, SteadySpec, MAX_PEAKS, MIN_RELATIVE_PEAK};
use bearing_core::dynamics::Outcome;
use bearing_core::model::RotorBearing;
use bearing_core::signal::envelope;
use bearing_core::signal::spectrum::{amplitude_spectrum, find_peaks, Peak, Spectrum};
use bearing_core::solver::Stats;
use std::time::{Duration, Instant};

/// A plotted variable: a component of the state `[u, v, u', v']`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Variable {
    /// Horizontal displacement X = u.
    X,
    /// Vertical displacement Y = v, the one the paper plots.
    #[default]
    Y,
    /// Horizontal velocity X' = u'.
    Vx,
    /// Vertical velocity Y' = v'.
    Vy,
}

impl Variable {
    pub const ALL: [Variable; 4] = [Variable::X, Variable::Y, Variable::Vx, Variable::Vy];

    /// Index into the state vector (and into [`RunView::channels`]).
    pub fn index(self) -> usize {
        match self {
            Variable::X => 0,
            Variable::Y => 1,
            Variable::Vx => 2,
            Variable::Vy => 3,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Variable::X => "X",
            Variable::Y => "Y",
            Variable::Vx => "X'",
            Variable::Vy => "Y'",
        }
    }

    /// Display unit: µm for displacements, mm/s for velocities.
    pub fn unit(self) -> &'static str {
        if self.index() < 2 {
            "µm"
        } else {
            "mm/s"
        }
    }

    /// SI → display unit (m → µm, m/s → mm/s).
    pub fn scale(self) -> f64 {
        if self.index() < 2 {
            1e6
        } else {
            1e3
        }
    }

    /// The next one, for the key that cycles them.
    pub fn next(self) -> Variable {
        Variable::ALL[(self.index() + 1) % 4]
    }
}

/// What the panels show of one variable, in its display unit.
#[derive(Debug, Clone)]
pub struct Channel {
    /// (t in s, value), the last few shaft periods of the steady state.
    pub history: Vec<(f64, f64)>,
    /// (f in Hz, amplitude) up to the Nyquist frequency; the panel shows a part.
    pub spectrum: Vec<(f64, f64)>,
    /// The spectrum's strongest lines, strongest first.
    pub peaks: Vec<PeakView>,
    /// The envelope analysis, or why there is none.
    pub envelope: Result<EnvelopeView, String>,
}

impl Default for Channel {
    fn default() -> Self {
        Channel {
            history: vec![],
            spectrum: vec![],
            peaks: vec![],
            envelope: Err("no envelope spectrum".into()),
        }
    }
}

/// An envelope spectrum (band-pass, Hilbert envelope, its spectrum) for display.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeView {
    /// The pass band, Hz.
    pub band_hz: (f64, f64),
    /// (f in Hz, amplitude in the variable's unit), up to the band's width.
    pub spectrum: Vec<(f64, f64)>,
    /// Lines named as defect-frequency harmonics and sidebands, strongest first.
    pub peaks: Vec<PeakView>,
    /// The defect the spectrum points to and its impact rate (`outer race 16.3 Hz`).
    pub diagnosis: Option<String>,
}

/// Everything the panels show of one run, in display units, computed off the UI
/// thread so that drawing only reads.
#[derive(Debug, Clone, Default)]
pub struct RunView {
    /// The speed this run was made at.
    pub speed_rpm: f64,
    /// Steady-state samples (SI), kept for the CSV export.
    pub steady: TimeSeries,
    /// (u, v) in µm.
    pub orbit_um: Vec<(f64, f64)>,
    /// Radius at which a centred rotor first touches a ball, µm (half the
    /// model's diametral gap).
    pub clearance_um: f64,
    /// One per [`Variable`], in [`Variable::ALL`] order.
    pub channels: [Channel; 4],
    /// Poincaré section (u, v) in µm.
    pub section_um: Vec<(f64, f64)>,
    /// Which period the section is taken at (`vc`, `shaft`, `forcing`).
    pub section_name: &'static str,
    /// The section's points that fall once per forcing period: every m-th,
    /// `Some(m)` when the forcing period is m section periods.
    pub forcing_every: Option<usize>,
    /// Bn = f_vc / f_r.
    pub bn: f64,
    pub regime: Option<Regime>,
    /// Largest Lyapunov exponent, 1/s.
    pub lyapunov: f64,
    /// Second largest Lyapunov exponent, 1/s.
    pub lyapunov_2: f64,
    pub dominant_hz: Option<f64>,
    pub f_r: f64,
    pub f_vc: f64,
    pub stats: Stats,
    /// Wall time of the analysis on the worker.
    pub compute: Duration,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PeakView {
    pub freq_hz: f64,
    /// In the variable's display unit (µm for the default Y).
    pub amplitude_um: f64,
    pub label: Option<String>,
}

impl PeakView {
    fn from_peak(p: &Peak, scale: f64) -> Self {
        PeakView {
            freq_hz: p.freq_hz,
            amplitude_um: p.amplitude * scale,
            label: p.label.map(|l| l.to_string()),
        }
    }
}

impl From<&Peak> for PeakView {
    fn from(p: &Peak) -> Self {
        PeakView::from_peak(p, 1e6)
    }
}

/// One run of the model at `params`, analysed by [`steady::analyse`].
pub fn analyse_run(params: &Params, spec: &SteadySpec) -> Result<RunView, String> {
    let started = Instant::now();
    let run = steady::analyse(params, spec).map_err(|e| e.to_string())?;
    let mut view = RunView::from_run(params, run);
    view.compute = started.elapsed();
    Ok(view)
}

/// [`analyse_run`], stopped early ([`Outcome::Interrupted`]) as soon as `wanted`
/// says the run is stale: checked every few hundred samples, so a slow run (a very
/// low speed has long section periods) never holds back the run that replaced it.
pub fn analyse_run_until(
    params: &Params,
    spec: &SteadySpec,
    wanted: &dyn Fn() -> bool,
) -> Result<Outcome<RunView>, String> {
    let started = Instant::now();
    let outcome =
        steady::analyse_with_progress(params, spec, &|_| wanted()).map_err(|e| e.to_string())?;
    Ok(outcome.map(|run| {
        let mut view = RunView::from_run(params, run);
        view.compute = started.elapsed();
        view
    }))
}

impl RunView {
    /// The display vectors of an analysed run.
    pub fn from_run(params: &Params, run: SteadyRun) -> RunView {
        let model = RotorBearing::from_params(params);
        let orbit_um = run
            .steady
            .states
            .iter()
            .map(|s| (s[0] * 1e6, s[1] * 1e6))
            .collect();
        let channels = Variable::ALL.map(|v| channel(&run, &model, v));
        let period = run.obs.section_period_s;
        let forcing = bearing_core::dynamics::observe::forcing_period(&model);
        let ratio = forcing / period;
        let forcing_every =
            (ratio.is_finite() && ratio >= 1.5 && (ratio - ratio.round()).abs() < 1e-6)
                .then(|| ratio.round() as usize);
        RunView {
            speed_rpm: params.operating.speed_rpm,
            orbit_um,
            clearance_um: model.bearing.gap / 2.0 * 1e6,
            channels,
            section_um: run
                .obs
                .section
                .iter()
                .map(|s| (s[0] * 1e6, s[1] * 1e6))
                .collect(),
            section_name: section_name(period, &model),
            forcing_every,
            bn: model.bearing.bn(),
            regime: Some(run.obs.regime),
            lyapunov: run.obs.lyapunov,
            lyapunov_2: run.obs.lyapunov_2,
            dominant_hz: run.dominant().map(|p| p.freq_hz),
            f_r: run.f_r,
            f_vc: run.f_vc,
            stats: run.stats,
            compute: Duration::ZERO,
            steady: run.steady,
        }
    }

    pub fn channel(&self, v: Variable) -> &Channel {
        &self.channels[v.index()]
    }
}

/// The name of the section whose period is `period`.
fn section_name(period: f64, model: &RotorBearing) -> &'static str {
    use bearing_core::dynamics::poincare::SectionPeriod;
    SectionPeriod::ALL
        .into_iter()
        .find(|s| (s.seconds(model) - period).abs() <= 1e-9 * period.abs())
        .map_or("", SectionPeriod::name)
}

/// The panels' view of variable `v` of `run`: its recent history, its spectrum with
/// labelled lines (the run's own for Y, the same analysis for the others), and its
/// envelope spectrum.
fn channel(run: &SteadyRun, model: &RotorBearing, v: Variable) -> Channel {
    let (i, scale) = (v.index(), v.scale());
    // Six shaft periods (at least 50 ms) show the shape of the response; the whole
    // window would be a solid band at high speed.
    let t_end = run.steady.t.last().copied().unwrap_or(0.0);
    let window = if run.f_r > 0.0 {
        (6.0 / run.f_r).max(0.05)
    } else {
        f64::INFINITY
    };
    let history = run
        .steady
        .t
        .iter()
        .zip(&run.steady.states)
        .filter(|(t, _)| **t >= t_end - window)
        .map(|(t, s)| (*t, s[i] * scale))
        .collect();
    let signal: Vec<f64> = run.steady.states.iter().map(|s| s[i]).collect();
    let fs = run.steady.sample_rate();
    let own;
    let spectrum: &Spectrum = if i == 1 {
        &run.spectrum
    } else {
        own = amplitude_spectrum(&signal, fs);
        &own
    };
    let peaks: Vec<PeakView> = if i == 1 {
        run.peaks
            .iter()
            .map(|p| PeakView::from_peak(p, scale))
            .collect()
    } else if run.obs.regime == Regime::Equilibrium {
        vec![] // rounding noise, as in the run's own list
    } else {
        find_peaks(spectrum, run.f_vc, run.f_r, MAX_PEAKS, MIN_RELATIVE_PEAK)
            .iter()
            .map(|p| PeakView::from_peak(p, scale))
            .collect()
    };
    Channel {
        history,
        spectrum: pairs(spectrum, scale, f64::INFINITY),
        peaks,
        envelope: envelope_view(&signal, fs, model, scale),
    }
}

fn pairs(s: &Spectrum, scale: f64, f_max: f64) -> Vec<(f64, f64)> {
    s.freq
        .iter()
        .zip(&s.amp)
        .filter(|(f, _)| **f <= f_max)
        .map(|(f, a)| (*f, a * scale))
        .collect()
}

/// The envelope analysis of `signal` in the automatic band.
fn envelope_view(
    signal: &[f64],
    fs: f64,
    model: &RotorBearing,
    scale: f64,
) -> Result<EnvelopeView, String> {
    if !fs.is_finite() || fs <= 0.0 {
        return Err("no samples".into());
    }
    let freqs = model.characteristic_frequencies();
    let a = envelope::analyse(signal, fs, &freqs, None).map_err(|e| e.to_string())?;
    // Lines up to the top harmonic the labeller names: beyond it nothing is named.
    let top = envelope::envelope_top(&freqs).min(a.band.width());
    Ok(EnvelopeView {
        band_hz: (a.band.lo_hz, a.band.hi_hz),
        spectrum: pairs(&a.spectrum, scale, top),
        peaks: a
            .peaks
            .iter()
            .filter(|p| p.freq_hz <= top)
            .map(|p| PeakView {
                freq_hz: p.freq_hz,
                amplitude_um: p.amplitude * scale,
                label: (!p.labels.is_empty()).then(|| p.labels[0].to_string()),
            })
            .collect(),
        diagnosis: a.diagnosis.map(|d| match d.points_to() {
            Some(kind) => format!("{kind} {:.1} Hz", d.impact_rate_hz),
            None => d.verdict(),
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::worker::dashboard_spec;

    #[test]
    fn dashboard_run_has_orbit_section_and_spectrum() {
        let spec = dashboard_spec(&Params::paper());
        let view = analyse_run(&Params::paper(), &spec).unwrap();
        // The window is whole forcing periods (2 shaft turns, 0.43 s) within 1 s.
        assert!(view.orbit_um.len() > 4000, "{}", view.orbit_um.len());
        assert_eq!(view.section_um.len(), spec.section_samples);
        assert!(view.regime.is_some() && view.lyapunov.is_finite());
        let y = view.channel(Variable::Y);
        assert!(!y.spectrum.is_empty());
        assert_eq!(y.peaks.len(), view.channels[1].peaks.len());
        // Every variable has its own spectrum and history.
        for v in Variable::ALL {
            assert!(!view.channel(v).history.is_empty(), "{v:?}");
            assert_eq!(view.channel(v).spectrum.len(), y.spectrum.len(), "{v:?}");
        }
        // The paper's Bn = 3.5: the forcing period is 7 VC periods.
        assert_eq!(view.section_name, "vc");
        assert_eq!(view.forcing_every, Some(7));
        // Half the paper's 10 µm gap.
        assert_eq!(view.clearance_um, 5.0);
        // 280 rpm: the paper's pure-VC case, the strongest line is f_vc = 16.3 Hz.
        let f = view.dominant_hz.unwrap();
        assert!((f - 16.3).abs() < 1.0, "dominant {f} Hz");
    }

    #[test]
    fn standstill_and_top_speed_runs_are_bounded() {
        // 131 839 evaluations at 100 000 rpm, 37 315 at rest, when this was written.
        const MAX_RHS_EVALS: u64 = 200_000;
        for rpm in ["0", "100000"] {
            let p = Params::paper().set("speed_rpm", rpm).unwrap();
            let spec = dashboard_spec(&p);
            let view = analyse_run(&p, &spec).unwrap();
            assert!(
                view.orbit_um.len() <= 5001,
                "{rpm} rpm: {}",
                view.orbit_um.len()
            );
            // The work is bounded in solver steps (what the 150 ms budget of the
            // dashboard buys on one core; the time itself is measured by
            // `cargo bench -p bearing-bench --bench tui_latency`, not asserted by a test that a
            // loaded machine could fail).
            let evals = view.stats.rhs_evals;
            assert!(evals < MAX_RHS_EVALS, "{rpm} rpm: {evals} evaluations");
        }
    }
}
