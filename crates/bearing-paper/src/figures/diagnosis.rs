//! The diagnosis figures (beyond the paper): the kurtogram of a record (fig26) and
//! the confusion matrix of the diagnosis benchmark (fig27). Both draw what the
//! analysis measured: [`bearing_core::signal::kurtogram`] and the committed output
//! of `bearing bench-diagnosis`.

use super::render::{self, palette, plot_err};
use super::{Ctx, Rendered};
use anyhow::{anyhow, Result};
use bearing_core::signal::kurtogram::Kurtogram;
use plotters::prelude::*;
use serde_json::json;

/// A kurtosis' colour: white at 0 (Gaussian) or below, dark red at `max`.
fn heat(k: f64, max: f64) -> RGBColor {
    let t = if k.is_finite() && max > 0.0 {
        (k / max).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mix = |a: u8, b: u8| (f64::from(a) + t * (f64::from(b) - f64::from(a))).round() as u8;
    RGBColor(mix(255, 150), mix(255, 20), mix(255, 20))
}

/// The kurtogram as an SVG: one row per level (0 at the top), each band a cell from
/// its lower to its upper frequency, coloured by its kurtosis; the chosen band
/// outlined and stated.
pub fn kurtogram_svg(k: &Kurtogram, title: &str) -> String {
    kurtogram_svg_result(k, title).unwrap_or_else(|e| format!("<!-- {e} -->"))
}

fn kurtogram_svg_result(k: &Kurtogram, title: &str) -> Result<String> {
    let (left, top, width, row) = (110i32, 60i32, 760i32, 26i32);
    let rows = k.levels.len() as i32;
    let nyq = k
        .levels
        .first()
        .and_then(|l| l.last())
        .map_or(1.0, |c| c.band.hi_hz);
    let max = k.best.kurtosis.max(1e-12);
    let x_of = |f: f64| left + (f / nyq * f64::from(width)).round() as i32;
    render::svg((900, (top + rows * row + 90) as u32), |root| {
        let small = render::tick_font();
        root.draw_text(title, &render::label_font(), (left, 14))
            .map_err(plot_err)?;
        for (i, level) in k.levels.iter().enumerate() {
            let y = top + row * i as i32;
            let name = level.first().map_or(0.0, |c| c.level);
            root.draw_text(&format!("level {name:.1}"), &small, (10, y + 5))
                .map_err(plot_err)?;
            for c in level {
                root.draw(&Rectangle::new(
                    [(x_of(c.band.lo_hz), y), (x_of(c.band.hi_hz) - 1, y + row - 2)],
                    heat(c.kurtosis, max).filled(),
                ))
                .map_err(plot_err)?;
            }
        }
        let b = k.best;
        let li = k
            .levels
            .iter()
            .position(|l| l.first().is_some_and(|c| c.level == b.level))
            .unwrap_or(0) as i32;
        let y = top + row * li;
        root.draw(&Rectangle::new(
            [(x_of(b.band.lo_hz), y), (x_of(b.band.hi_hz) - 1, y + row - 2)],
            ShapeStyle::from(&palette::BLUE).stroke_width(3),
        ))
        .map_err(plot_err)?;
        let y_axis = top + rows * row + 6;
        for j in 0..=4 {
            let f = nyq * f64::from(j) / 4.0;
            root.draw_text(&format!("{f:.0}"), &small, (x_of(f) - 14, y_axis))
                .map_err(plot_err)?;
        }
        root.draw_text("frequency, Hz", &small, (left + width / 2 - 40, y_axis + 20))
            .map_err(plot_err)?;
        root.draw_text(
            &format!(
                "chosen (blue): {:.0}-{:.0} Hz, level {:.1}, kurtosis {:.2}; white: 0 or less, dark red: {:.2}",
                b.band.lo_hz, b.band.hi_hz, b.level, b.kurtosis, max
            ),
            &small,
            (left, y_axis + 42),
        )
        .map_err(plot_err)
    })
}

/// The kurtogram as CSV: level, band, kurtosis.
pub fn kurtogram_csv(k: &Kurtogram) -> String {
    let mut s = String::from("level,band_lo_hz,band_hi_hz,kurtosis\n");
    for c in k.levels.iter().flatten() {
        s += &format!("{:.3},{:.3},{:.3},{:.6}\n", c.level, c.band.lo_hz, c.band.hi_hz, c.kurtosis);
    }
    s
}
