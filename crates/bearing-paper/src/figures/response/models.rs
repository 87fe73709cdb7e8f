//! Fig. 3: the improved and the traditional contact model at one speed: (a) the
//! steady-state Y(t) of both, (b) their spectra, (c) their difference. The
//! comparison the paper makes by eye (phase, amplitude, dominant frequency) is
//! measured by [`bearing_core::dynamics::compare`].

use super::panels::{self, dashed, solid};
use super::{
    decimated, marks, push_series, run_json, spectrum_points, tail, y_um, ResponseSpec, COLUMNS,
    LONG_HEADER,
};
use crate::figures::plot::{self, PeakMark};
use crate::figures::render::{self, palette};
use crate::figures::{Ctx, Rendered};
use crate::figures::{FigureError, Result};
use bearing_core::config::Params;
use bearing_core::dynamics::compare::{best_lag, rms_difference};
use bearing_core::dynamics::steady::SteadyRun;
use serde_json::{json, Map, Value};

/// Canvas, px, and the height of its top row (time history and spectra).
const SIZE: (u32, u32) = (1300, 940);
const TOP_ROW_PX: u32 = 520;

/// What Fig. 3 plots of the two runs (µm, Hz; the difference in nm).
struct Plotted {
    /// Decimated steady-state windows.
    history_imp: Vec<(f64, f64)>,
    history_trad: Vec<(f64, f64)>,
    /// Spectra up to the spec's `f_max_hz`.
    spectrum_imp: Vec<(f64, f64)>,
    spectrum_trad: Vec<(f64, f64)>,
    /// Improved − traditional, sample by sample (the same instants in both runs).
    difference_nm: Vec<(f64, f64)>,
    /// The improved model's labelled lines.
    peaks: Vec<PeakMark>,
}

impl Plotted {
    fn new(imp: &SteadyRun, trad: &SteadyRun, s: &ResponseSpec) -> Plotted {
        let (wi, wt) = (
            tail(&imp.steady, s.window_s),
            tail(&trad.steady, s.window_s),
        );
        let (t, a) = y_um(&wi);
        let (_, b) = y_um(&wt);
        let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| (x - y) * 1e3).collect();
        Plotted {
            history_imp: decimated(&wi),
            history_trad: decimated(&wt),
            spectrum_imp: spectrum_points(imp, s.f_max_hz),
            spectrum_trad: spectrum_points(trad, s.f_max_hz),
            difference_nm: plot::minmax_decimate(&t, &d, COLUMNS),
            peaks: marks(imp, s),
        }
    }
}

/// The comparison the paper makes by eye: dominant lines, lag and RMS difference.
struct Measured {
    /// Frequency (Hz) and amplitude (µm) of each model's strongest line.
    dominant_imp: Option<(f64, f64)>,
    dominant_trad: Option<(f64, f64)>,
    /// How much the improved model's Y lags the traditional one's, s, searched
    /// within half a VC period; the same as a phase at the dominant line, degrees.
    lag_s: f64,
    phase_deg: f64,
    rms_um: f64,
}

impl Measured {
    fn new(imp: &SteadyRun, trad: &SteadyRun) -> Measured {
        let (yi, yt) = (imp.steady.y(), trad.steady.y());
        let rate = imp.steady.sample_rate();
        let max_lag = (rate / imp.f_vc.max(1e-9) / 2.0).ceil() as usize;
        let lag_s = best_lag(&yt, &yi, max_lag) as f64 / rate;
        let dominant = |r: &SteadyRun| r.peaks.first().map(|p| (p.freq_hz, p.amplitude * 1e6));
        let dominant_imp = dominant(imp);
        Measured {
            dominant_imp,
            dominant_trad: dominant(trad),
            lag_s,
            phase_deg: dominant_imp
                .map(|(f, _)| 360.0 * f * lag_s)
                .unwrap_or(f64::NAN),
            rms_um: rms_difference(&yi, &yt) * 1e6,
        }
    }

    fn json(&self) -> Value {
        json!({
            "dominant_improved_hz": self.dominant_imp.map(|d| d.0),
            "dominant_traditional_hz": self.dominant_trad.map(|d| d.0),
            "dominant_amplitude_improved_um": self.dominant_imp.map(|d| d.1),
            "dominant_amplitude_traditional_um": self.dominant_trad.map(|d| d.1),
            "lag_of_improved_s": self.lag_s,
            "phase_of_improved_at_dominant_deg": self.phase_deg,
            "rms_difference_um": self.rms_um,
        })
    }
}

fn svg(p: &Plotted, speed: f64, f_max: f64) -> Result<String> {
    render::svg(SIZE, |root| {
        let (top, bottom) = root.split_vertically(TOP_ROW_PX);
        let row = top.split_evenly((1, 2));
        let histories = [
            solid(&p.history_trad, palette::BLUE, Some("traditional")),
            dashed(&p.history_imp, palette::RED, Some("improved")),
        ];
        panels::history(root, &row[0], &histories, 'a', &format!("{speed} rpm"))?;
        // The same style for a model in both panels: traditional solid blue under
        // improved dashed orange (the two nearly coincide).
        let spectra = [
            solid(&p.spectrum_trad, palette::BLUE, Some("traditional")),
            dashed(&p.spectrum_imp, palette::RED, Some("improved")),
        ];
        panels::spectrum(root, &row[1], &spectra, &p.peaks, f_max, 'b', "")?;
        let difference = [solid(&p.difference_nm, palette::BLACK, None)];
        let y_desc = "ΔY, improved − traditional (nm)";
        panels::time_panel(root, &bottom, &difference, y_desc, 'c', "")
    })
}

fn csv(p: &Plotted, speed: f64) -> String {
    let mut csv = String::from(LONG_HEADER);
    let (t, y, f, amp) = ("t_s", "Y_um", "f_hz", "amplitude_um");
    push_series(&mut csv, "a_traditional", speed, t, y, &p.history_trad);
    push_series(&mut csv, "a_improved", speed, t, y, &p.history_imp);
    push_series(&mut csv, "b_traditional", speed, f, amp, &p.spectrum_trad);
    push_series(&mut csv, "b_improved", speed, f, amp, &p.spectrum_imp);
    csv
}

fn caption(speed: f64, imp: &SteadyRun, m: &Measured) -> String {
    format!(
        "Improved vs traditional model at {speed} rpm, the speed at which f_vc = {:.1} Hz, \
         the paper's dominant 49 Hz. (a) steady-state Y(t) and (b) spectra, in both: traditional \
         solid blue, improved dashed orange; (c) their difference in nm. Measured: dominant \
         {:.2} Hz vs {:.2} Hz, improved lags by {:.3} ms ({:.2}° at the dominant line), RMS \
         difference {:.4} µm.",
        imp.f_vc,
        m.dominant_imp.map(|d| d.0).unwrap_or(f64::NAN),
        m.dominant_trad.map(|d| d.0).unwrap_or(f64::NAN),
        m.lag_s * 1e3,
        m.phase_deg,
        m.rms_um
    )
}

/// Fig. 3: the two contact models at one speed, (a) Y(t), (b) spectra, (c) their
/// difference.
pub fn fig03(ctx: &Ctx) -> Result<Rendered> {
    let s: ResponseSpec = ctx.spec()?;
    if s.speeds_rpm.len() != 1 {
        return Err(FigureError::SpecNeeds {
            id: ctx.id,
            field: "speeds_rpm",
            needs: "takes one speed",
        });
    }
    let speed = s.speeds_rpm[0];
    let (p_imp, imp) = s.run(ctx, speed, Some("improved"))?;
    let (p_trad, trad) = s.run(ctx, speed, Some("traditional"))?;
    ctx.progress(1, 1);
    let plotted = Plotted::new(&imp, &trad, &s);
    let measured = Measured::new(&imp, &trad);
    Ok(Rendered {
        svg: svg(&plotted, speed, s.f_max_hz)?,
        csv: csv(&plotted, speed),
        caption: caption(speed, &imp, &measured),
        provenance: provenance(&[(&p_imp, &imp), (&p_trad, &trad)], speed, &s, &measured),
    })
}

/// Parameters and runs of both models (improved first), and what was measured.
fn provenance(
    [(p_imp, imp), (p_trad, trad)]: &[(&Params, &SteadyRun); 2],
    speed: f64,
    s: &ResponseSpec,
    m: &Measured,
) -> Map<String, Value> {
    let mut prov = Map::new();
    prov.insert(
        "params".into(),
        json!({"improved": p_imp, "traditional": p_trad}),
    );
    prov.insert(
        "runs".into(),
        json!({"improved": run_json(speed, imp, s), "traditional": run_json(speed, trad, s)}),
    );
    prov.insert("measured".into(), m.json());
    prov
}
