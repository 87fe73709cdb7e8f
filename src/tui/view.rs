//! What the panels show of one run: [`RunView`], the few screen-ready vectors
//! (display units: µm, mm/s, m/s², Hz) made from an analysed run off the UI thread,
//! so that drawing only reads. The physics and the analysis are not here: a run is
//! [`bearing_core::dynamics::steady::analyse`], its accelerations the model's own
//! ([`RotorBearing::acceleration`], the right-hand side of the equations of motion
//! at each sample, as `bearing simulate` computes the v'' it diagnoses), its
//! spectra [`bearing_core::signal::spectrum`], its envelope spectra
//! [`bearing_core::signal::envelope::analyse_with`] in the band asked for, each
//! turned into a view.
//!
//! Every plotted variable (X, Y, their velocities and accelerations) gets its own
//! [`Channel`] so that switching the variable on screen is a redraw, not a rerun.
//! The envelope spectra are made from the kept samples when they are wanted
//! ([`RunView::ensure_envelope`]): the worker makes the one of the variable on
//! screen, a new variable or band choice makes its own (one envelope analysis,
//! not a rerun).

use bearing_core::config::Params;
use bearing_core::dynamics::classify::Regime;
use bearing_core::dynamics::run::TimeSeries;
use bearing_core::dynamics::steady::{self, SteadyRun, SteadySpec, MAX_PEAKS, MIN_RELATIVE_PEAK};
use bearing_core::dynamics::Outcome;
use bearing_core::model::{CharacteristicFrequencies, RotorBearing};
use bearing_core::signal::envelope::{self, BandChoice, EnvelopeLabel, EnvelopeOptions};
use bearing_core::signal::spectrum::{amplitude_spectrum, find_peaks, Peak, Spectrum};
use bearing_core::solver::Stats;
use std::time::{Duration, Instant};

/// A plotted variable: a component of the state `[u, v, u', v']` or of the
/// acceleration `[u'', v'']`.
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
    /// Horizontal acceleration X'' = u''.
    Ax,
    /// Vertical acceleration Y'' = v'', what `bearing simulate` diagnoses (an
    /// accelerometer on the housing, in the direction of the load).
    Ay,
}

impl Variable {
    pub const ALL: [Variable; 6] = [
        Variable::X,
        Variable::Y,
        Variable::Vx,
        Variable::Vy,
        Variable::Ax,
        Variable::Ay,
    ];

    /// Index into `[u, v, u', v', u'', v'']` (and into [`RunView::channels`]).
    pub fn index(self) -> usize {
        match self {
            Variable::X => 0,
            Variable::Y => 1,
            Variable::Vx => 2,
            Variable::Vy => 3,
            Variable::Ax => 4,
            Variable::Ay => 5,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Variable::X => "X",
            Variable::Y => "Y",
            Variable::Vx => "X'",
            Variable::Vy => "Y'",
            Variable::Ax => "X''",
            Variable::Ay => "Y''",
        }
    }

    /// Display unit: µm for displacements, mm/s for velocities, m/s² for
    /// accelerations.
    pub fn unit(self) -> &'static str {
        match self.index() {
            0 | 1 => "µm",
            2 | 3 => "mm/s",
            _ => "m/s²",
        }
    }

    /// SI → display unit (m → µm, m/s → mm/s, m/s² → m/s²).
    pub fn scale(self) -> f64 {
        match self.index() {
            0 | 1 => 1e6,
            2 | 3 => 1e3,
            _ => 1.0,
        }
    }

    /// The CSV column of its SI values, unit in the name (`v_m`, `ddv_m_per_s2`),
    /// as `bearing simulate --out` names them.
    pub fn csv_column(self) -> &'static str {
        match self {
            Variable::X => "u_m",
            Variable::Y => "v_m",
            Variable::Vx => "du_m_per_s",
            Variable::Vy => "dv_m_per_s",
            Variable::Ax => "ddu_m_per_s2",
            Variable::Ay => "ddv_m_per_s2",
        }
    }

    /// The next one, for the key that cycles them.
    pub fn next(self) -> Variable {
        Variable::ALL[(self.index() + 1) % Variable::ALL.len()]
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
    /// The band choice `envelope` was made in; `None`: not made yet.
    pub envelope_band: Option<BandChoice>,
}

impl Default for Channel {
    fn default() -> Self {
        Channel {
            history: vec![],
            spectrum: vec![],
            peaks: vec![],
            envelope: Err("no envelope spectrum".into()),
            envelope_band: None,
        }
    }
}

/// An envelope spectrum (band-pass, Hilbert envelope, its spectrum) for display.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeView {
    /// The pass band, Hz.
    pub band_hz: (f64, f64),
    /// How it was chosen: `kurtogram`, `resonance`, `given`.
    pub band_method: &'static str,
    /// Spectral kurtosis of the band's complex envelope (the kurtogram's value of
    /// the band it chose).
    pub band_kurtosis: f64,
    /// (f in Hz, amplitude in the variable's unit), up to the band's width.
    pub spectrum: Vec<(f64, f64)>,
    /// Lines named as defect-frequency harmonics and sidebands, strongest first;
    /// `label` their primary name, `short` the plot's (`2BPFO`, `BPFI−f_r`).
    pub peaks: Vec<PeakView>,
    /// The verdict: the defect the spectrum points to and its impact rate
    /// (`points to outer 16.3 Hz`), `no defect found` or `undecided (A vs B)`.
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
    pub channels: [Channel; 6],
    /// The accelerations `[u'', v'']` (SI) at the steady-state samples: the model's
    /// right-hand side, for the envelopes recomputed in another band.
    pub accelerations: Vec<[f64; 2]>,
    /// The bearing's defect frequencies (for the envelopes), `None` in a view made
    /// by hand.
    pub freqs: Option<CharacteristicFrequencies>,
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

#[derive(Debug, Clone, PartialEq, Default)]
pub struct PeakView {
    pub freq_hz: f64,
    /// In the variable's display unit (µm for the default Y).
    pub amplitude_um: f64,
    /// The name the peak list shows.
    pub label: Option<String>,
    /// A shorter name for the plot, when there is one (`None`: `label`).
    pub short: Option<String>,
}

impl PeakView {
    fn from_peak(p: &Peak, scale: f64) -> Self {
        PeakView {
            freq_hz: p.freq_hz,
            amplitude_um: p.amplitude * scale,
            label: p.label.map(|l| l.to_string()),
            short: None,
        }
    }

    /// The name drawn on the plot.
    pub fn plot_label(&self) -> Option<&str> {
        self.short.as_deref().or(self.label.as_deref())
    }
}

impl From<&Peak> for PeakView {
    fn from(p: &Peak) -> Self {
        PeakView::from_peak(p, 1e6)
    }
}

/// One run of the model at `params`, analysed by [`steady::analyse`], with the
/// envelope of every variable in the dashboard's default band
/// ([`BandChoice::Auto`]).
pub fn analyse_run(params: &Params, spec: &SteadySpec) -> Result<RunView, String> {
    let started = Instant::now();
    let run = steady::analyse(params, spec).map_err(|e| e.to_string())?;
    let mut view = RunView::from_run(params, run);
    for v in Variable::ALL {
        view.ensure_envelope(v, BandChoice::Auto);
    }
    view.compute = started.elapsed();
    Ok(view)
}

/// [`analyse_run`] with the envelope of `shown` alone, in `band` (the others are
/// made when they are shown), stopped early ([`Outcome::Interrupted`]) as soon as
/// `wanted` says the run is stale: checked every few hundred samples, so a slow run
/// (a very low speed has long section periods) never holds back the run that
/// replaced it.
pub fn analyse_run_until(
    params: &Params,
    spec: &SteadySpec,
    (shown, band): (Variable, BandChoice),
    wanted: &dyn Fn() -> bool,
) -> Result<Outcome<RunView>, String> {
    let started = Instant::now();
    let outcome =
        steady::analyse_with_progress(params, spec, &|_| wanted()).map_err(|e| e.to_string())?;
    Ok(outcome.map(|run| {
        let mut view = RunView::from_run(params, run);
        view.ensure_envelope(shown, band);
        view.compute = started.elapsed();
        view
    }))
}

/// `[u'', v'']` at every sample of `ts`: the model's own right-hand side
/// ([`RotorBearing::acceleration`]), as `bearing simulate` computes the v'' it
/// diagnoses ([`bearing_campaign::defect_report::vertical_acceleration`]).
pub fn accelerations(model: &RotorBearing, ts: &TimeSeries) -> Vec<[f64; 2]> {
    ts.t.iter()
        .zip(&ts.states)
        .map(|(&t, y)| model.acceleration(t, y))
        .collect()
}

impl RunView {
    /// The display vectors of an analysed run, without envelopes yet
    /// ([`RunView::ensure_envelope`] makes them).
    pub fn from_run(params: &Params, run: SteadyRun) -> RunView {
        let model = RotorBearing::from_params(params);
        let orbit_um = run
            .steady
            .states
            .iter()
            .map(|s| (s[0] * 1e6, s[1] * 1e6))
            .collect();
        let acc = accelerations(&model, &run.steady);
        let freqs = model.characteristic_frequencies();
        let channels = Variable::ALL.map(|v| channel(&run, &acc, v));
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
            accelerations: acc,
            freqs: Some(freqs),
        }
    }

    pub fn channel(&self, v: Variable) -> &Channel {
        &self.channels[v.index()]
    }

    /// Make the envelope of `v` in `band` from the kept samples (no rerun), unless
    /// it is made already or the view has no frequencies (made by hand).
    pub fn ensure_envelope(&mut self, v: Variable, band: BandChoice) {
        let Some(freqs) = self.freqs else { return };
        let ch = &self.channels[v.index()];
        if ch.envelope_band == Some(band) {
            return;
        }
        let signal = samples(&self.steady, &self.accelerations, v);
        let fs = self.steady.sample_rate();
        let ch = &mut self.channels[v.index()];
        ch.envelope = envelope_view(&signal, fs, &freqs, band, v.scale());
        ch.envelope_band = Some(band);
    }
}

/// The SI samples of `v`: a state component or an acceleration.
fn samples(ts: &TimeSeries, acc: &[[f64; 2]], v: Variable) -> Vec<f64> {
    match v.index() {
        i @ 0..=3 => ts.states.iter().map(|s| s[i]).collect(),
        i => acc.iter().map(|a| a[i - 4]).collect(),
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

/// The panels' view of variable `v` of `run` (`acc` its accelerations): its recent
/// history and its spectrum with labelled lines (the run's own for Y, the same
/// analysis for the others); its envelope comes later.
fn channel(run: &SteadyRun, acc: &[[f64; 2]], v: Variable) -> Channel {
    let (i, scale) = (v.index(), v.scale());
    // Six shaft periods (at least 50 ms) show the shape of the response; the whole
    // window would be a solid band at high speed.
    let t_end = run.steady.t.last().copied().unwrap_or(0.0);
    let window = if run.f_r > 0.0 {
        (6.0 / run.f_r).max(0.05)
    } else {
        f64::INFINITY
    };
    let signal = samples(&run.steady, acc, v);
    let history = run
        .steady
        .t
        .iter()
        .zip(&signal)
        .filter(|(t, _)| **t >= t_end - window)
        .map(|(t, x)| (*t, x * scale))
        .collect();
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
        ..Channel::default()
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

/// The envelope analysis of `signal` in `band` (without a baseline: the dashboard
/// runs no healthy twin).
fn envelope_view(
    signal: &[f64],
    fs: f64,
    freqs: &CharacteristicFrequencies,
    band: BandChoice,
    scale: f64,
) -> Result<EnvelopeView, String> {
    if !fs.is_finite() || fs <= 0.0 {
        return Err("no samples".into());
    }
    let options = EnvelopeOptions {
        band,
        ..EnvelopeOptions::default()
    };
    let a = envelope::analyse_with(signal, fs, freqs, &options).map_err(|e| e.to_string())?;
    // Lines up to the top harmonic the labeller names: beyond it nothing is named.
    let top = envelope::envelope_top(freqs).min(a.band.width());
    Ok(EnvelopeView {
        band_hz: (a.band.lo_hz, a.band.hi_hz),
        band_method: a.band_method.name(),
        band_kurtosis: a.band_kurtosis,
        spectrum: pairs(&a.spectrum, scale, top),
        peaks: a
            .peaks
            .iter()
            .filter(|p| p.freq_hz <= top)
            .map(|p| PeakView {
                freq_hz: p.freq_hz,
                amplitude_um: p.amplitude * scale,
                label: (!p.labels.is_empty()).then(|| p.primary()),
                short: p.labels.first().map(short_label),
            })
            .collect(),
        diagnosis: a.diagnosis.map(|d| match d.points_to() {
            Some(kind) => format!("points to {kind} {:.1} Hz", d.impact_rate_hz),
            None => d.verdict(),
        }),
    })
}

/// An envelope line's name as short as the plot needs it: `BPFO`, `2BPFI−f_r`,
/// `2BSF+FTF` (the peak list has the full name, `BPFO = f_vc`).
pub fn short_label(l: &EnvelopeLabel) -> String {
    let term = |k: u32, name: &str| match k {
        1 => name.to_string(),
        k => format!("{k}{name}"),
    };
    let mut s = term(l.harmonic, l.family.symbol());
    if let Some((m, order)) = l.sideband {
        let sign = if order < 0 { '\u{2212}' } else { '+' };
        s.push(sign);
        s += &term(order.unsigned_abs(), m.symbol());
    }
    s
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
    fn the_accelerations_are_the_models_and_y2_is_what_simulate_diagnoses() {
        // An outer-race spall at 1800 rpm: Y'' is bearing simulate's v'' sample for
        // sample, and its envelope (band, kurtosis, lines) is the envelope analysis
        // of that v'' (without the healthy twin, which the dashboard does not run).
        let p = Params::paper()
            .with_overrides(&["speed_rpm=1800", "defect_kind=outer", "defect_depth_um=20"])
            .unwrap();
        let spec = dashboard_spec(&p);
        let view = analyse_run(&p, &spec).unwrap();
        let model = RotorBearing::from_params(&p);
        let v2 = bearing_campaign::defect_report::vertical_acceleration(&model, &view.steady);
        let y2: Vec<f64> = view.accelerations.iter().map(|a| a[1]).collect();
        assert_eq!(y2, v2);
        for (k, (t, y)) in view.steady.t.iter().zip(&view.steady.states).enumerate() {
            assert_eq!(view.accelerations[k][0], model.acceleration(*t, y)[0]);
        }
        // Not the velocity's finite difference but close to it (the same motion).
        let fs = view.steady.sample_rate();
        let k = view.steady.t.len() / 2;
        let fd = (view.steady.states[k + 1][3] - view.steady.states[k - 1][3]) * fs / 2.0;
        let scale = v2.iter().map(|a| a.abs()).fold(0.0, f64::max);
        assert!((fd - v2[k]).abs() < 0.2 * scale, "{fd} vs {}", v2[k]);
        // The history is in m/s².
        let ch = view.channel(Variable::Ay);
        assert_eq!(ch.history.last().unwrap().1, *v2.last().unwrap());
        let env = ch.envelope.as_ref().unwrap();
        let a = envelope::analyse_with(
            &v2,
            fs,
            &model.characteristic_frequencies(),
            &EnvelopeOptions {
                band: BandChoice::Auto,
                ..EnvelopeOptions::default()
            },
        )
        .unwrap();
        assert_eq!(env.band_hz, (a.band.lo_hz, a.band.hi_hz));
        assert_eq!(env.band_method, a.band_method.name());
        assert_eq!(env.band_kurtosis, a.band_kurtosis);
        let top = envelope::envelope_top(&model.characteristic_frequencies());
        let lines: Vec<f64> = a
            .peaks
            .iter()
            .map(|p| p.freq_hz)
            .filter(|f| *f <= top)
            .collect();
        assert_eq!(
            env.peaks.iter().map(|p| p.freq_hz).collect::<Vec<_>>(),
            lines
        );
        assert!(!env.peaks.is_empty());
    }

    #[test]
    fn a_new_band_recomputes_the_envelopes_from_the_kept_samples() {
        let p = Params::paper()
            .with_overrides(&["speed_rpm=1800", "defect_kind=outer", "defect_depth_um=20"])
            .unwrap();
        let spec = dashboard_spec(&p);
        let mut view = analyse_run(&p, &spec).unwrap();
        let auto = view.channel(Variable::Ay).envelope.clone().unwrap();
        let given = BandChoice::Given(envelope::Band::new(1000.0, 1500.0).unwrap());
        for v in Variable::ALL {
            view.ensure_envelope(v, given);
            assert_eq!(view.channel(v).envelope_band, Some(given));
            let env = view.channel(v).envelope.as_ref().unwrap();
            assert_eq!(env.band_hz, (1000.0, 1500.0), "{v:?}");
            assert_eq!(env.band_method, "given");
        }
        // The worker's run makes the envelope of the variable shown alone, the same
        // as a band set afterwards.
        let fresh = analyse_run_until(&p, &spec, (Variable::Ay, given), &|| true).unwrap();
        let Outcome::Completed(mut fresh) = fresh else {
            panic!("not interrupted")
        };
        assert_eq!(
            fresh.channel(Variable::Ay).envelope,
            view.channel(Variable::Ay).envelope
        );
        assert_eq!(fresh.channel(Variable::Y).envelope_band, None);
        fresh.ensure_envelope(Variable::Y, given);
        assert_eq!(
            fresh.channel(Variable::Y).envelope,
            view.channel(Variable::Y).envelope
        );
        view.ensure_envelope(Variable::Ay, BandChoice::Auto);
        assert_eq!(view.channel(Variable::Ay).envelope.as_ref().unwrap(), &auto);
    }

    #[test]
    fn short_labels_drop_the_alias_and_the_spaces() {
        use bearing_core::signal::envelope::Family;
        let l = |family, harmonic, sideband| EnvelopeLabel {
            family,
            harmonic,
            sideband,
        };
        assert_eq!(short_label(&l(Family::Bpfo, 1, None)), "BPFO");
        assert_eq!(short_label(&l(Family::Bpfo, 2, None)), "2BPFO");
        assert_eq!(
            short_label(&l(Family::Bpfi, 1, Some((Family::Shaft, -1)))),
            "BPFI\u{2212}f_r"
        );
        assert_eq!(
            short_label(&l(Family::Bsf, 2, Some((Family::Ftf, 2)))),
            "2BSF+2FTF"
        );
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
