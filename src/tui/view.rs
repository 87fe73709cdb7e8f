//! What the panels show of one run: [`RunView`], the few screen-ready vectors
//! (display units, µm and Hz) made from an analysed run off the UI thread, so that
//! drawing only reads. The physics and the analysis are not here: a run is
//! [`crate::analysis::steady::analyse`], turned into a view.

use crate::analysis::classify::Regime;
use crate::analysis::run::TimeSeries;
use crate::analysis::spectrum::Peak;
use crate::analysis::steady::{self, SteadyRun, SteadySpec};
use crate::analysis::Outcome;
use crate::config::Params;
use crate::solver::Stats;
use std::time::{Duration, Instant};

/// Everything the panels show of one run, in display units (µm, Hz), computed off
/// the UI thread so that drawing only reads.
#[derive(Debug, Clone, Default)]
pub struct RunView {
    /// The speed this run was made at.
    pub speed_rpm: f64,
    /// Steady-state samples (SI), kept for the CSV export.
    pub steady: TimeSeries,
    /// (u, v) in µm.
    pub orbit_um: Vec<(f64, f64)>,
    /// (t in s, Y = v in µm), the last few shaft periods of the steady state.
    pub y_history_um: Vec<(f64, f64)>,
    /// (f in Hz, amplitude of Y in µm), up to a few times f_vc.
    pub spectrum_um: Vec<(f64, f64)>,
    /// The strongest lines, strongest first.
    pub peaks: Vec<PeakView>,
    /// Poincaré section (u, v) in µm.
    pub section_um: Vec<(f64, f64)>,
    pub regime: Option<Regime>,
    /// Largest Lyapunov exponent, 1/s.
    pub lyapunov: f64,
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
    pub amplitude_um: f64,
    pub label: Option<String>,
}

impl From<&Peak> for PeakView {
    fn from(p: &Peak) -> Self {
        PeakView {
            freq_hz: p.freq_hz,
            amplitude_um: p.amplitude * 1e6,
            label: p.label.map(|l| l.to_string()),
        }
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
        let orbit_um = run
            .steady
            .states
            .iter()
            .map(|s| (s[0] * 1e6, s[1] * 1e6))
            .collect();
        // Six shaft periods (at least 50 ms) show the shape of the response; the whole
        // window would be a solid band at high speed.
        let t_end = run.steady.t.last().copied().unwrap_or(0.0);
        let window = if run.f_r > 0.0 {
            (6.0 / run.f_r).max(0.05)
        } else {
            f64::INFINITY
        };
        let y_history_um = run
            .steady
            .t
            .iter()
            .zip(&run.steady.states)
            .filter(|(t, _)| **t >= t_end - window)
            .map(|(t, s)| (*t, s[1] * 1e6))
            .collect();
        // Up to 4.5 f_vc shows f_vc and its first multiples (the paper's spectra).
        let f_max = if run.f_vc > 0.0 {
            4.5 * run.f_vc
        } else {
            f64::INFINITY
        };
        let spectrum_um = run
            .spectrum
            .freq
            .iter()
            .zip(&run.spectrum.amp)
            .filter(|(f, _)| **f <= f_max)
            .map(|(f, a)| (*f, a * 1e6))
            .collect();
        RunView {
            speed_rpm: params.operating.speed_rpm,
            orbit_um,
            y_history_um,
            spectrum_um,
            peaks: run.peaks.iter().map(PeakView::from).collect(),
            section_um: run
                .obs
                .section
                .iter()
                .map(|s| (s[0] * 1e6, s[1] * 1e6))
                .collect(),
            regime: Some(run.obs.regime),
            lyapunov: run.obs.lyapunov,
            dominant_hz: run.dominant().map(|p| p.freq_hz),
            f_r: run.f_r,
            f_vc: run.f_vc,
            stats: run.stats,
            compute: Duration::ZERO,
            steady: run.steady,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::worker::dashboard_spec;

    #[test]
    fn dashboard_run_has_orbit_section_and_spectrum() {
        let spec = dashboard_spec(&Params::paper());
        let view = analyse_run(&Params::paper(), &spec).unwrap();
        // The window is whole forcing periods (2 shaft turns, 0.43 s) within 1 s.
        assert!(view.orbit_um.len() > 4000, "{}", view.orbit_um.len());
        assert_eq!(view.section_um.len(), spec.section_samples);
        assert!(view.regime.is_some() && view.lyapunov.is_finite());
        assert!(!view.spectrum_um.is_empty());
        // 280 rpm: the paper's pure-VC case, the strongest line is f_vc = 16.3 Hz.
        let f = view.dominant_hz.unwrap();
        assert!((f - 16.3).abs() < 1.0, "dominant {f} Hz");
    }

    #[test]
    fn standstill_and_top_speed_runs_are_bounded() {
        for rpm in ["0", "100000"] {
            let p = Params::paper().set("speed_rpm", rpm).unwrap();
            let spec = dashboard_spec(&p);
            let view = analyse_run(&p, &spec).unwrap();
            assert!(
                view.orbit_um.len() <= 5001,
                "{rpm} rpm: {}",
                view.orbit_um.len()
            );
            assert!(
                view.compute < Duration::from_millis(150),
                "{rpm} rpm: {:?}",
                view.compute
            );
        }
    }
}
