//! fig25 (beyond the paper): the Campbell diagram. The natural frequencies of the
//! rotor linearised about its static equilibrium ([`bearing_core::dynamics::modes`],
//! stiffness averaged over a VC period) against speed, with the excitation lines
//! f_r, f_vc, 2 f_vc and |f_vc - 3 f_r|; where a line crosses a mode, a resonance is
//! expected, and the crossings are marked. The shaded band of each mode is the range
//! of its instantaneous frequency over one VC period (the parametric modulation the
//! averaging hides).

use super::plot::{self, Axes, Line, LEGEND_ROW};
use super::render::{self, palette, plot_err, rich_text, TEXT_SMALL};
use super::{csv_line, Ctx, Rendered};
use crate::figures::{FigureError, Result};
use bearing_core::dynamics::modes::{self, Modes};
use bearing_core::model::RotorBearing;
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;
use serde::Deserialize;
use serde_json::{json, Map, Value};

/// Canvas, px.
const SIZE: (u32, u32) = (1200, 760);

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Spec {
    #[serde(default)]
    set: Vec<String>,
    from: f64,
    to: f64,
    step: f64,
}

/// The excitation lines: name (markup), multiple of f_r (from Bn), colour.
fn lines(bn: f64) -> [(&'static str, f64, RGBColor); 4] {
    [
        ("f_r", 1.0, palette::BLACK),
        ("f_vc", bn, palette::BLUE),
        ("2 f_vc", 2.0 * bn, palette::GREEN),
        ("|f_vc − 3 f_r|", (bn - 3.0).abs(), palette::PURPLE),
    ]
}

/// Where a line `mult * n / 60` crosses a mode of frequency `f` inside the range.
fn crossing(f: f64, mult: f64, range: (f64, f64)) -> Option<f64> {
    (mult > 0.0)
        .then(|| 60.0 * f / mult)
        .filter(|n| *n >= range.0 && *n <= range.1)
}

pub fn fig25(ctx: &Ctx) -> Result<Rendered> {
    let s: Spec = ctx.spec()?;
    let base = ctx.params_with(&s.set)?;
    let count = ((s.to - s.from) / s.step).round() as usize + 1;
    let speeds: Vec<f64> = (0..count).map(|i| s.from + i as f64 * s.step).collect();
    let mut rows: Vec<(f64, Modes)> = vec![];
    for (i, &n) in speeds.iter().enumerate() {
        let p = base.set("speed_rpm", &format!("{n}"))?;
        let m = RotorBearing::from_params(&p);
        let r = modes::modes(&m).map_err(|source| FigureError::Modes {
            speed_rpm: n,
            source,
        })?;
        rows.push((n, r));
        ctx.progress(i + 1, count);
    }
    let bn = RotorBearing::from_params(&base).bearing.bn();
    let exc = lines(bn);
    let mut csv = String::from(
        "speed_rpm,mode1_hz,mode1_min_hz,mode1_max_hz,mode1_damping_ratio,mode2_hz,mode2_min_hz,mode2_max_hz,mode2_damping_ratio,f_r_hz,f_vc_hz,two_f_vc_hz,f_vc_minus_3f_r_hz\n",
    );
    for (n, r) in &rows {
        let fr = n / 60.0;
        let mut f = vec![format!("{n}")];
        for md in r.modes {
            f.push(format!("{:.6}", md.natural_hz));
            f.push(format!("{:.6}", md.instantaneous_hz.0));
            f.push(format!("{:.6}", md.instantaneous_hz.1));
            f.push(format!("{:.6}", md.damping_ratio));
        }
        for (_, mult, _) in exc {
            f.push(format!("{:.6}", mult * fr));
        }
        csv_line(&mut csv, &f);
    }
    // Crossings of each line with each mode's mean frequency (the modes do not
    // depend on the speed in this model; the first speed's are used).
    let first = &rows[0].1;
    let mut crossings = vec![];
    for (name, mult, _) in exc {
        for (k, md) in first.modes.iter().enumerate() {
            if let Some(n) = crossing(md.natural_hz, mult, (s.from, s.to)) {
                crossings.push(json!({
                    "line": name, "mode": k + 1, "speed_rpm": n, "freq_hz": md.natural_hz,
                    "damping_ratio": md.damping_ratio,
                }));
            }
        }
    }
    let f_top = first.modes[1].natural_hz.max(2.0 * bn * s.to / 60.0);
    let axes = Axes {
        x: (s.from, s.to),
        y: (0.0, 1.12 * f_top),
        x_desc: "speed n (rpm)".into(),
        y_desc: "frequency (Hz)".into(),
    };
    let svg = render::svg(SIZE, |root| {
        let mut chart = plot::chart_with(root, &axes, None, LEGEND_ROW)?;
        let band_colors = [RGBColor(250, 224, 196), RGBColor(214, 232, 246)];
        let mode_colors = [palette::RED, palette::SKY];
        for (k, band) in band_colors.iter().enumerate() {
            let lo: Vec<(f64, f64)> = rows
                .iter()
                .map(|(n, r)| (*n, r.modes[k].instantaneous_hz.0))
                .collect();
            let hi: Vec<(f64, f64)> = rows
                .iter()
                .map(|(n, r)| (*n, r.modes[k].instantaneous_hz.1.min(axes.y.1)))
                .collect();
            let poly: Vec<(f64, f64)> =
                lo.iter().copied().chain(hi.iter().rev().copied()).collect();
            chart
                .draw_series(std::iter::once(Polygon::new(poly, band.mix(0.6).filled())))
                .map_err(plot_err)?;
        }
        let mode_pts: Vec<Vec<(f64, f64)>> = (0..2)
            .map(|k| {
                rows.iter()
                    .map(|(n, r)| (*n, r.modes[k].natural_hz))
                    .collect()
            })
            .collect();
        let exc_pts: Vec<Vec<(f64, f64)>> = exc
            .iter()
            .map(|(_, mult, _)| vec![(s.from, mult * s.from / 60.0), (s.to, mult * s.to / 60.0)])
            .collect();
        let mut all: Vec<Line> = (0..2)
            .map(|k| Line {
                points: &mode_pts[k],
                color: mode_colors[k],
                dashed: false,
                width: 3,
                label: None,
            })
            .collect();
        for (i, (_, _, c)) in exc.iter().enumerate() {
            all.push(Line {
                points: &exc_pts[i],
                color: *c,
                dashed: true,
                width: 2,
                label: None,
            });
        }
        plot::draw_lines(&mut chart, &all)?;
        // Crossings: a ring and the speed.
        for c in &crossings {
            let (n, f) = (
                c["speed_rpm"].as_f64().unwrap(),
                c["freq_hz"].as_f64().unwrap(),
            );
            chart
                .draw_series(std::iter::once(Circle::new(
                    (n, f),
                    7,
                    palette::BLACK.stroke_width(2),
                )))
                .map_err(plot_err)?;
            let (x, y) = chart.backend_coord(&(n, f));
            rich_text(
                root,
                &format!("{n:.0} rpm"),
                (x + 10, y - 14),
                TEXT_SMALL,
                &palette::BLACK,
                HPos::Left,
            )?;
        }
        // Each excitation line named at its right end (or where it leaves the plot).
        for (name, mult, c) in exc.iter() {
            let end_f = mult * s.to / 60.0;
            let (n, f) = if end_f > axes.y.1 {
                (60.0 * axes.y.1 / mult, axes.y.1)
            } else {
                (s.to, end_f)
            };
            let (x, y) = chart.backend_coord(&(n, f));
            rich_text(root, name, (x - 8, y - 12), TEXT_SMALL, c, HPos::Right)?;
        }
        let labels: Vec<String> = first
            .modes
            .iter()
            .enumerate()
            .map(|(k, md)| {
                format!(
                    "mode {} ({:.0}°): {:.1} Hz, ζ = {:.3}",
                    k + 1,
                    md.direction_deg,
                    md.natural_hz,
                    md.damping_ratio
                )
            })
            .collect();
        plot::legend_row(
            root,
            &chart,
            &[
                (mode_colors[0], labels[0].as_str()),
                (mode_colors[1], labels[1].as_str()),
                (band_colors[0], "band: instantaneous range over a VC period"),
            ],
        )?;
        Ok(())
    })?;
    let mut prov = Map::new();
    prov.insert("params".into(), json!(base));
    prov.insert(
        "speeds_rpm".into(),
        json!({"from": s.from, "to": s.to, "step": s.step}),
    );
    prov.insert("bn".into(), json!(bn));
    prov.insert("modes".into(), json!(first));
    prov.insert("crossings".into(), Value::Array(crossings.clone()));
    let said: Vec<String> = crossings
        .iter()
        .map(|c| {
            format!(
                "{} crosses mode {} at {:.0} rpm",
                c["line"].as_str().unwrap_or(""),
                c["mode"],
                c["speed_rpm"].as_f64().unwrap_or(f64::NAN)
            )
        })
        .collect();
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "Campbell diagram: the natural frequencies of the rotor linearised about its static \
             equilibrium (stiffness averaged over a VC period; bands: the instantaneous range \
             over the period) against speed, with the excitation lines f_r, f_vc, 2 f_vc and \
             |f_vc − 3 f_r| (dashed). The model has no speed-dependent stiffness, so the modes \
             are flat: {:.1} Hz (ζ = {:.3}) and {:.1} Hz (ζ = {:.3}). Crossings: {}.",
            first.modes[0].natural_hz,
            first.modes[0].damping_ratio,
            first.modes[1].natural_hz,
            first.modes[1].damping_ratio,
            if said.is_empty() {
                "none".to_string()
            } else {
                said.join("; ")
            }
        ),
        provenance: prov,
    })
}
