//! Figs. 3 and 5-10: the response at one speed. Each figure runs
//! [`steady::analyse`] (transient dropped, steady state sampled, its spectrum, peaks,
//! Poincaré section and regime), and draws time histories, spectra with labelled
//! peaks (`f_vc`, `2f_vc`, `f_vc−3f_r`, ... from the analysis, not read by eye) and
//! sections. Y is the vertical displacement of the inner-ring centre, in µm.

use super::plot::{self, Area, Axes, Line, PeakMark};
use super::render::{self, padded_range, palette};
use super::{csv_line, Ctx, Rendered};
use crate::analysis::compare::{amplitude_at, best_lag, rms_difference};
use crate::analysis::poincare::SectionPeriod;
use crate::analysis::run::TimeSeries;
use crate::analysis::spectrum::{find_peaks, Peak, Spectrum};
use crate::analysis::steady::{self, SteadyRun, SteadySpec};
use crate::config::Params;
use anyhow::{ensure, Result};
use plotters::style::RGBColor;
use serde::Deserialize;
use serde_json::{json, Map, Value};

/// The spec of every single-speed figure (Figs. 3, 5-10).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ResponseSpec {
    /// One speed, or three for Fig. 5.
    speeds_rpm: Vec<f64>,
    /// Transient dropped before the steady state, s.
    transient_s: f64,
    /// Steady-state record, s (the analysis makes it a whole number of periods).
    duration_s: f64,
    sample_rate_hz: f64,
    #[serde(default = "vc")]
    section: SectionPeriod,
    section_samples: usize,
    /// Upper end of the frequency axis, Hz.
    f_max_hz: f64,
    /// At most this many peaks labelled, each at least `min_relative` of the
    /// strongest.
    #[serde(default = "six")]
    max_peaks: usize,
    #[serde(default = "two_percent")]
    min_relative: f64,
    /// Length of the steady-state window shown in a time history, s.
    window_s: f64,
    /// Points kept of the history from rest (Fig. 5 a-c).
    #[serde(default = "two_thousand")]
    full_points: usize,
    #[serde(default)]
    set: Vec<String>,
}

fn vc() -> SectionPeriod {
    SectionPeriod::Vc
}
fn six() -> usize {
    6
}
fn two_percent() -> f64 {
    0.02
}
fn two_thousand() -> usize {
    2000
}

impl ResponseSpec {
    fn steady(&self) -> SteadySpec {
        SteadySpec {
            transient_s: self.transient_s,
            duration_s: self.duration_s,
            sample_rate_hz: self.sample_rate_hz,
            section: self.section,
            section_samples: self.section_samples,
            full_points: self.full_points,
        }
    }

    fn run(&self, ctx: &Ctx, speed_rpm: f64, model: Option<&str>) -> Result<(Params, SteadyRun)> {
        let mut p = ctx
            .params_with(&self.set)?
            .set("speed_rpm", &format!("{speed_rpm}"))?;
        if let Some(m) = model {
            p = p.set("model", m)?;
        }
        let run = steady::analyse(&p, &self.steady())?;
        Ok((p, run))
    }
}

/// Y in µm against t in s.
fn y_um(ts: &TimeSeries) -> (Vec<f64>, Vec<f64>) {
    (ts.t.clone(), ts.states.iter().map(|s| s[1] * 1e6).collect())
}

/// The last `window_s` of a series (all of it if shorter).
fn tail(ts: &TimeSeries, window_s: f64) -> TimeSeries {
    let Some(&t_end) = ts.t.last() else {
        return ts.clone();
    };
    let start = ts.t.partition_point(|&t| t < t_end - window_s);
    TimeSeries {
        t: ts.t[start..].to_vec(),
        states: ts.states[start..].to_vec(),
    }
}

/// The peaks worth labelling in the plotted band: [`find_peaks`] on the spectrum up
/// to `f_max` (the run's own list holds the strongest over the whole band, many of
/// them above the plot). The provenance records these beside the full list.
fn labelled_peaks(run: &SteadyRun, s: &ResponseSpec) -> Vec<Peak> {
    let k = run.spectrum.freq.partition_point(|&f| f <= s.f_max_hz);
    let band = Spectrum {
        freq: run.spectrum.freq[..k].to_vec(),
        amp: run.spectrum.amp[..k].to_vec(),
        df: run.spectrum.df,
    };
    find_peaks(&band, run.f_vc, run.f_r, s.max_peaks, s.min_relative)
}

/// [`labelled_peaks`] as plot marks in µm.
fn marks(run: &SteadyRun, s: &ResponseSpec) -> Vec<PeakMark> {
    labelled_peaks(run, s)
        .iter()
        .map(|p| PeakMark {
            freq: p.freq_hz,
            amp: p.amplitude * 1e6,
            label: peak_label(p),
        })
        .collect()
}

fn peak_label(p: &Peak) -> String {
    match &p.label {
        Some(l) => l.to_string(),
        None => format!("{:.1} Hz", p.freq_hz),
    }
}

/// A run's provenance: `peaks` is the run's full-band list, `labelled_peaks` the
/// ones the figure draws (in its band, with its thresholds).
fn run_json(speed_rpm: f64, run: &SteadyRun, s: &ResponseSpec) -> Value {
    json!({
        "speed_rpm": speed_rpm,
        "f_r_hz": run.f_r,
        "f_vc_hz": run.f_vc,
        "regime": run.regime.to_string(),
        "k01": run.k01,
        "lyapunov_per_s": run.lyapunov,
        "peaks": steady::peaks_json(&run.peaks),
        "labelled_peaks": steady::peaks_json(&labelled_peaks(run, s)),
        "solver": run.stats,
    })
}

/// Points, colour, dashed, legend label.
type Series<'a> = (Vec<(f64, f64)>, RGBColor, bool, Option<&'a str>);

/// A time-history panel: one or more series of Y(t).
fn history_panel(
    root: &Area,
    area: &Area,
    series: &[Series],
    letter: char,
    note: &str,
) -> Result<()> {
    let x = padded_range(series.iter().flat_map(|s| s.0.iter().map(|p| p.0)), 0.0);
    let y = padded_range(series.iter().flat_map(|s| s.0.iter().map(|p| p.1)), 0.08);
    let axes = Axes {
        x,
        y,
        x_desc: "t (s)".into(),
        y_desc: "Y (µm)".into(),
    };
    let mut chart = plot::chart(area, &axes, Some(letter))?;
    plot::draw_lines(&mut chart, &lines_of(series))?;
    if !note.is_empty() {
        plot::corner_note(root, &chart, note)?;
    }
    Ok(())
}

/// The drawable lines of `series`: dashed lines drawn 2 px wide so that a dashed
/// curve over a solid one stays visible.
fn lines_of<'s>(series: &'s [Series<'s>]) -> Vec<Line<'s>> {
    series
        .iter()
        .map(|(pts, c, dashed, label)| Line {
            points: pts,
            color: *c,
            dashed: *dashed,
            width: if *dashed { 2 } else { 1 },
            label: *label,
        })
        .collect()
}

/// A spectrum panel: amplitude (µm) against frequency (Hz), peaks labelled.
fn spectrum_panel(
    root: &Area,
    area: &Area,
    series: &[Series],
    peaks: &[PeakMark],
    f_max: f64,
    letter: char,
    note: &str,
) -> Result<()> {
    let top = series
        .iter()
        .flat_map(|s| s.0.iter().map(|p| p.1))
        .fold(0.0, f64::max)
        .max(1e-9);
    // head room for two rows of labels
    let axes = Axes {
        x: (0.0, f_max),
        y: (0.0, top * 1.32),
        x_desc: "f (Hz)".into(),
        y_desc: "amplitude of Y (µm)".into(),
    };
    let mut chart = plot::chart(area, &axes, Some(letter))?;
    plot::draw_lines(&mut chart, &lines_of(series))?;
    plot::label_peaks(root, &chart, peaks, &palette::RED)?;
    if !note.is_empty() {
        plot::corner_note(root, &chart, note)?;
    }
    Ok(())
}

/// The spectrum of a run up to `f_max`, in µm.
fn spectrum_points(run: &SteadyRun, f_max: f64) -> Vec<(f64, f64)> {
    run.spectrum
        .freq
        .iter()
        .zip(&run.spectrum.amp)
        .take_while(|(f, _)| **f <= f_max)
        .map(|(f, a)| (*f, a * 1e6))
        .collect()
}

/// A Poincaré panel: the section points (Y, dY/dt).
fn section_panel(
    root: &Area,
    area: &Area,
    run: &SteadyRun,
    letter: char,
    note: &str,
) -> Result<()> {
    let pts: Vec<(f64, f64)> = run
        .section
        .iter()
        .map(|s| (s[1] * 1e6, s[3] * 1e3))
        .collect();
    let axes = Axes {
        x: padded_range(pts.iter().map(|p| p.0), 0.1),
        y: padded_range(pts.iter().map(|p| p.1), 0.1),
        x_desc: "Y (µm)".into(),
        y_desc: "dY/dt (mm/s)".into(),
    };
    let mut chart = plot::chart(area, &axes, Some(letter))?;
    plot::dots(&mut chart, &pts, &axes, &palette::BLACK, 2)?;
    if !note.is_empty() {
        plot::corner_note(root, &chart, note)?;
    }
    Ok(())
}

const COLUMNS: usize = 700;

fn decimated(ts: &TimeSeries) -> Vec<(f64, f64)> {
    let (t, y) = y_um(ts);
    plot::minmax_decimate(&t, &y, COLUMNS)
}

fn push_series(
    csv: &mut String,
    panel: &str,
    speed: f64,
    x_name: &str,
    y_name: &str,
    pts: &[(f64, f64)],
) {
    for (x, y) in pts {
        csv_line(
            csv,
            &[
                panel.into(),
                format!("{speed}"),
                x_name.into(),
                format!("{x:.9}"),
                y_name.into(),
                format!("{y:.6e}"),
            ],
        );
    }
}

const LONG_HEADER: &str = "panel,speed_rpm,x_name,x,y_name,y\n";

/// Fig. 3: the two contact models at one speed, (a) Y(t), (b) spectra.
pub fn fig03(ctx: &Ctx) -> Result<Rendered> {
    let s: ResponseSpec = ctx.spec()?;
    ensure!(s.speeds_rpm.len() == 1, "fig03 takes one speed");
    let speed = s.speeds_rpm[0];
    let (p_imp, imp) = s.run(ctx, speed, Some("improved"))?;
    let (p_trad, trad) = s.run(ctx, speed, Some("traditional"))?;
    ctx.progress(1, 1);
    let (wi, wt) = (
        tail(&imp.steady, s.window_s),
        tail(&trad.steady, s.window_s),
    );
    let (hi, ht) = (decimated(&wi), decimated(&wt));
    let (si, st) = (
        spectrum_points(&imp, s.f_max_hz),
        spectrum_points(&trad, s.f_max_hz),
    );
    let peaks = marks(&imp, &s);

    // The comparison the paper makes by eye: phase, amplitude, dominant frequency.
    let (yi, yt) = (imp.steady.y(), trad.steady.y());
    let rate = imp.steady.sample_rate();
    let max_lag = (rate / imp.f_vc.max(1e-9) / 2.0).ceil() as usize;
    let lag = best_lag(&yt, &yi, max_lag);
    let dom_i = imp.peaks.first().map(|p| (p.freq_hz, p.amplitude * 1e6));
    let dom_t = trad.peaks.first().map(|p| (p.freq_hz, p.amplitude * 1e6));
    let lag_s = lag as f64 / rate;
    let phase_deg = dom_i.map(|(f, _)| 360.0 * f * lag_s).unwrap_or(f64::NAN);
    let rms_um = rms_difference(&yi, &yt) * 1e6;

    // (c) the difference of the two, sample by sample (same instants in both runs).
    let diff_nm: Vec<(f64, f64)> = {
        let (t, a) = y_um(&wi);
        let (_, b) = y_um(&wt);
        let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| (x - y) * 1e3).collect();
        plot::minmax_decimate(&t, &d, COLUMNS)
    };
    let svg = render::svg((1300, 940), |root| {
        let (top, bottom) = root.split_vertically(520);
        let panels = top.split_evenly((1, 2));
        history_panel(
            root,
            &panels[0],
            &[
                (ht.clone(), palette::BLUE, false, Some("traditional")),
                (hi.clone(), palette::RED, true, Some("improved")),
            ],
            'a',
            &format!("{speed} rpm"),
        )?;
        spectrum_panel(
            root,
            &panels[1],
            &[
                (si.clone(), palette::BLACK, false, Some("improved")),
                (st.clone(), palette::RED, true, Some("traditional")),
            ],
            &peaks,
            s.f_max_hz,
            'b',
            "",
        )?;
        let axes = Axes {
            x: padded_range(diff_nm.iter().map(|p| p.0), 0.0),
            y: padded_range(diff_nm.iter().map(|p| p.1), 0.08),
            x_desc: "t (s)".into(),
            y_desc: "ΔY, improved − traditional (nm)".into(),
        };
        let mut chart = plot::chart(&bottom, &axes, Some('c'))?;
        plot::draw_lines(
            &mut chart,
            &[Line {
                points: &diff_nm,
                color: palette::BLACK,
                dashed: false,
                width: 1,
                label: None,
            }],
        )
    })?;
    let mut csv = String::from(LONG_HEADER);
    push_series(&mut csv, "a_traditional", speed, "t_s", "Y_um", &ht);
    push_series(&mut csv, "a_improved", speed, "t_s", "Y_um", &hi);
    push_series(&mut csv, "b_improved", speed, "f_hz", "amplitude_um", &si);
    push_series(
        &mut csv,
        "b_traditional",
        speed,
        "f_hz",
        "amplitude_um",
        &st,
    );
    let mut prov = Map::new();
    prov.insert(
        "params".into(),
        json!({"improved": p_imp, "traditional": p_trad}),
    );
    prov.insert(
        "runs".into(),
        json!({"improved": run_json(speed, &imp, &s), "traditional": run_json(speed, &trad, &s)}),
    );
    prov.insert(
        "measured".into(),
        json!({
            "dominant_improved_hz": dom_i.map(|d| d.0),
            "dominant_traditional_hz": dom_t.map(|d| d.0),
            "dominant_amplitude_improved_um": dom_i.map(|d| d.1),
            "dominant_amplitude_traditional_um": dom_t.map(|d| d.1),
            "lag_of_improved_s": lag_s,
            "phase_of_improved_at_dominant_deg": phase_deg,
            "rms_difference_um": rms_um,
        }),
    );
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "Improved vs traditional model at {speed} rpm, the speed at which f_vc = {:.1} Hz, \
             the paper's dominant 49 Hz. (a) steady-state Y(t): traditional solid blue, improved \
             dashed red; (b) spectra: improved black, traditional dashed red; (c) their difference in nm. Measured: dominant \
             {:.2} Hz vs {:.2} Hz, improved lags by {:.3} ms ({:.2}° at the dominant line), RMS \
             difference {:.4} µm.",
            imp.f_vc,
            dom_i.map(|d| d.0).unwrap_or(f64::NAN),
            dom_t.map(|d| d.0).unwrap_or(f64::NAN),
            lag_s * 1e3,
            phase_deg,
            rms_um
        ),
        provenance: prov,
    })
}

/// Fig. 5: at three speeds, (a-c) the full history from rest, (d-f) the steady state,
/// (g-i) its spectrum, (j-l) the Poincaré section (VC period).
pub fn fig05(ctx: &Ctx) -> Result<Rendered> {
    let s: ResponseSpec = ctx.spec()?;
    ensure!(s.speeds_rpm.len() == 3, "fig05 takes three speeds");
    let mut runs = Vec::new();
    for (k, &speed) in s.speeds_rpm.iter().enumerate() {
        runs.push((speed, s.run(ctx, speed, None)?));
        ctx.progress(k + 1, 3);
    }
    let letters = ['a', 'b', 'c', 'd', 'e', 'f', 'g', 'h', 'i', 'j', 'k', 'l'];
    let mut csv = String::from(LONG_HEADER);
    let mut data = Vec::new();
    for (col, (speed, (_, run))) in runs.iter().enumerate() {
        let full = decimated(&run.full);
        let steady = decimated(&tail(&run.steady, s.window_s));
        let spec = spectrum_points(run, s.f_max_hz);
        let section: Vec<(f64, f64)> = run
            .section
            .iter()
            .map(|x| (x[1] * 1e6, x[3] * 1e3))
            .collect();
        push_series(
            &mut csv,
            &letters[col].to_string(),
            *speed,
            "t_s",
            "Y_um",
            &full,
        );
        push_series(
            &mut csv,
            &letters[3 + col].to_string(),
            *speed,
            "t_s",
            "Y_um",
            &steady,
        );
        push_series(
            &mut csv,
            &letters[6 + col].to_string(),
            *speed,
            "f_hz",
            "amplitude_um",
            &spec,
        );
        push_series(
            &mut csv,
            &letters[9 + col].to_string(),
            *speed,
            "Y_um",
            "dYdt_mm_per_s",
            &section,
        );
        data.push((full, steady, spec));
    }
    let svg = render::svg((1500, 1560), |root| {
        let panels = root.split_evenly((4, 3));
        for (col, ((speed, (_, run)), (full, steady, spec))) in runs.iter().zip(&data).enumerate() {
            let note = format!("{speed} rpm");
            history_panel(
                root,
                &panels[col],
                &[(full.clone(), palette::BLACK, false, None)],
                letters[col],
                &note,
            )?;
            history_panel(
                root,
                &panels[3 + col],
                &[(steady.clone(), palette::BLACK, false, None)],
                letters[3 + col],
                &note,
            )?;
            spectrum_panel(
                root,
                &panels[6 + col],
                &[(spec.clone(), palette::BLACK, false, None)],
                &marks(run, &s),
                s.f_max_hz,
                letters[6 + col],
                "",
            )?;
            section_panel(
                root,
                &panels[9 + col],
                run,
                letters[9 + col],
                &format!("{note}, {}", run.regime),
            )?;
        }
        Ok(())
    })?;
    let mut prov = Map::new();
    prov.insert("params".into(), json!(runs.first().map(|r| &r.1 .0)));
    prov.insert(
        "runs".into(),
        Value::Array(runs.iter().map(|(v, (_, r))| run_json(*v, r, &s)).collect()),
    );
    let regimes: Vec<String> = runs
        .iter()
        .map(|(v, (_, r))| format!("{v} rpm {}", r.regime))
        .collect();
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "Responses at {} rpm: (a-c) Y from rest, (d-f) the steady state, (g-i) its spectrum, \
             (j-l) the Poincaré section once per VC period. Classified: {}.",
            s.speeds_rpm
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            regimes.join("; ")
        ),
        provenance: prov,
    })
}

/// Fig. 6: 280 rpm, (a) Y(t), (b) the spectrum: f_vc and its multiples only.
pub fn fig06(ctx: &Ctx) -> Result<Rendered> {
    let s: ResponseSpec = ctx.spec()?;
    ensure!(s.speeds_rpm.len() == 1, "fig06 takes one speed");
    let speed = s.speeds_rpm[0];
    let (p, run) = s.run(ctx, speed, None)?;
    ctx.progress(1, 1);
    let hist = decimated(&tail(&run.steady, s.window_s));
    let spec = spectrum_points(&run, s.f_max_hz);
    let peaks = marks(&run, &s);
    let svg = render::svg((1300, 520), |root| {
        let panels = root.split_evenly((1, 2));
        history_panel(
            root,
            &panels[0],
            &[(hist.clone(), palette::BLACK, false, None)],
            'a',
            &format!("{speed} rpm"),
        )?;
        spectrum_panel(
            root,
            &panels[1],
            &[(spec.clone(), palette::BLACK, false, None)],
            &peaks,
            s.f_max_hz,
            'b',
            "",
        )
    })?;
    let mut csv = String::from(LONG_HEADER);
    push_series(&mut csv, "a", speed, "t_s", "Y_um", &hist);
    push_series(&mut csv, "b", speed, "f_hz", "amplitude_um", &spec);
    let mut prov = Map::new();
    prov.insert("params".into(), json!(p));
    prov.insert("runs".into(), json!([run_json(speed, &run, &s)]));
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "{speed} rpm: (a) steady-state Y(t); (b) its spectrum, peaks labelled by the analysis: {}. \
             f_vc = {:.2} Hz (paper: 16.3 Hz).",
            peaks.iter().map(|m| format!("{} {:.1} Hz", plain(&m.label), m.freq)).collect::<Vec<_>>().join(", "),
            run.f_vc
        ),
        provenance: prov,
    })
}

/// A label's markup as plain text for captions (`f_vc−3f_r`).
fn plain(label: &str) -> String {
    label.to_string()
}

/// Figs. 7-10: the spectrum at one speed, peaks labelled.
fn spectrum_figure(ctx: &Ctx) -> Result<Rendered> {
    let s: ResponseSpec = ctx.spec()?;
    ensure!(s.speeds_rpm.len() == 1, "{} takes one speed", ctx.id);
    let speed = s.speeds_rpm[0];
    let (p, run) = s.run(ctx, speed, None)?;
    ctx.progress(1, 1);
    let spec = spectrum_points(&run, s.f_max_hz);
    let peaks = marks(&run, &s);
    let svg = render::svg((900, 520), |root| {
        spectrum_panel(
            root,
            root,
            &[(spec.clone(), palette::BLACK, false, None)],
            &peaks,
            s.f_max_hz,
            'a',
            &format!("{speed} rpm"),
        )
    })?;
    let mut csv = String::from(LONG_HEADER);
    push_series(&mut csv, "a", speed, "f_hz", "amplitude_um", &spec);
    let mut prov = Map::new();
    prov.insert("params".into(), json!(p));
    prov.insert("runs".into(), json!([run_json(speed, &run, &s)]));
    let dom = run.peaks.first();
    // The paper's "f_vc − 3f_r strongest at 1600-1800 rpm": read that line's bin.
    let combo = run.f_vc - 3.0 * run.f_r;
    let combo_um = amplitude_at(&run.spectrum, combo) * 1e6;
    let strongest_um = dom.map(|p| p.amplitude * 1e6).unwrap_or(f64::NAN);
    prov.insert(
        "measured".into(),
        json!({
            "f_vc_minus_3f_r_hz": combo,
            "f_vc_minus_3f_r_amplitude_um": combo_um,
            "strongest_amplitude_um": strongest_um,
        }),
    );
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "Spectrum of Y at {speed} rpm (f_r = {:.2} Hz, f_vc = {:.2} Hz), peaks labelled by the \
             analysis. Strongest: {} at {:.1} Hz ({:.4} µm); f_vc−3f_r = {:.2} Hz has {:.4} µm \
             ({:.0}% of the strongest); regime {}.",
            run.f_r,
            run.f_vc,
            dom.map(peak_label).unwrap_or_default(),
            dom.map(|p| p.freq_hz).unwrap_or(f64::NAN),
            strongest_um,
            combo,
            combo_um,
            100.0 * combo_um / strongest_um,
            run.regime
        ),
        provenance: prov,
    })
}

pub fn fig07(ctx: &Ctx) -> Result<Rendered> {
    spectrum_figure(ctx)
}
pub fn fig08(ctx: &Ctx) -> Result<Rendered> {
    spectrum_figure(ctx)
}
pub fn fig09(ctx: &Ctx) -> Result<Rendered> {
    spectrum_figure(ctx)
}
pub fn fig10(ctx: &Ctx) -> Result<Rendered> {
    spectrum_figure(ctx)
}
