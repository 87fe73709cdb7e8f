//! The diagnosis figures (beyond the paper): the kurtogram of a record (fig26) and
//! the confusion matrix of the diagnosis benchmark (fig27). Both draw what the
//! analysis measured: [`bearing_core::signal::kurtogram`] and the committed output
//! of the diagnosis benchmark (`crates/bearing-bench/examples/diagnosis_bench.rs`).

use super::render::{self, palette, plot_err};
use super::{Ctx, Rendered};
use crate::figures::{DataError, FigureError, Result};
use bearing_core::dynamics::defect_scan::{self, RecordSpec};
use bearing_core::signal::kurtogram::Kurtogram;
use plotters::prelude::*;
use serde::Deserialize;
use serde_json::json;

/// The committed per-run results of the diagnosis benchmark
/// (`examples/diagnosis_bench.rs`), compiled in like the specs.
pub(crate) const BENCH_CSV: &str = include_str!("../../../../figures/data/fig27-bench.csv");

/// The spec of fig26.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct KurtogramSpec {
    /// The bearing and its spall, over the paper's set.
    set: Vec<String>,
    record: RecordSpec,
}

/// The spec of fig27.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BenchSpec {
    /// The command that made the committed CSV, for the caption.
    command: String,
}

/// fig26: the kurtogram of a spalled bearing's acceleration, as `bearing envelope
/// --kurtogram` draws it, with the band the diagnosis uses.
/// # Errors
///
/// Its spec or parameter set does not read, the run fails, or the drawing
/// fails ([`FigureError`]).
///
pub fn fig26(ctx: &Ctx) -> Result<Rendered> {
    let spec: KurtogramSpec = ctx.spec()?;
    let params = ctx.params_with(&spec.set)?;
    let rec = defect_scan::record(&params, &spec.record)?;
    let env = rec.envelope.as_ref().map_err(|e| FigureError::Envelope {
        id: ctx.id,
        source: e.clone(),
    })?;
    let k = env
        .kurtogram
        .as_ref()
        .ok_or(FigureError::NoKurtogramBand { id: ctx.id })?;
    let verdict = env.diagnosis.as_ref().map_or(
        "none".to_string(),
        bearing_core::signal::envelope::Diagnosis::verdict,
    );
    let title = format!(
        "Kurtogram of v'' ({} samples at {} Hz; the bearing and spall in the caption)",
        rec.acc.len(),
        rec.sample_rate_hz
    );
    Ok(Rendered {
        svg: kurtogram_svg_result(k, &title)?,
        csv: kurtogram_csv(k),
        caption: format!(
            "The fast kurtogram (Antoni 2007: spectral kurtosis of each band of the 1/3-binary tree) of the vertical acceleration with {}: the chosen band {:.0}-{:.0} Hz (level {:.1}, kurtosis {:.1}) is the envelope's default; without a baseline the envelope there reads {verdict}.",
            spec.set.join(", "),
            k.best.band.lo_hz,
            k.best.band.hi_hz,
            k.best.level,
            k.best.kurtosis
        ),
        provenance: json!({
            "set": spec.set,
            "record": spec.record,
            "band_lo_hz": k.best.band.lo_hz,
            "band_hi_hz": k.best.band.hi_hz,
            "level": k.best.level,
            "kurtosis": k.best.kurtosis,
            "verdict_without_baseline": verdict,
            "rhs_evals": rec.stats.rhs_evals,
        })
        .as_object()
        .cloned()
        .unwrap_or_default(),
    })
}

/// The kinds of the confusion matrix, rows (true) and columns (called, with
/// undecided last).
const KINDS: [&str; 5] = ["none", "outer", "inner", "ball", "undecided"];

/// The confusion matrix of the benchmark's CSV: `m[true][called]`.
/// # Errors
///
/// An empty CSV, one without the `kind` and `called` columns, or a row whose
/// kinds are not ones of the matrix ([`DataError`]).
///
pub fn confusion(csv: &str) -> Result<[[usize; 5]; 4]> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or(DataError::BenchEmpty)?
        .split(',')
        .collect();
    let col = |name: &'static str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(DataError::BenchColumn { column: name })
    };
    let (kind, called) = (col("kind")?, col("called")?);
    let mut m = [[0usize; 5]; 4];
    for (i, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let idx = |c: usize| f.get(c).and_then(|v| KINDS.iter().position(|k| k == v));
        let (t, c) = (idx(kind), idx(called));
        match (t, c) {
            (Some(t), Some(c)) if t < 4 => m[t][c] += 1,
            _ => {
                return Err(DataError::BenchRow {
                    row: i + 2,
                    line: line.to_string(),
                }
                .into())
            }
        }
    }
    Ok(m)
}

/// fig27: the confusion matrix of the diagnosis benchmark.
/// # Errors
///
/// Its spec does not read, the committed benchmark CSV is not one
/// ([`confusion`]), or the drawing fails ([`FigureError`]).
///
pub fn fig27(ctx: &Ctx) -> Result<Rendered> {
    let spec: BenchSpec = ctx.spec()?;
    let m = confusion(BENCH_CSV)?;
    let total: usize = m.iter().flatten().sum();
    let correct: usize = (0..4).map(|k| m[k][k]).sum();
    let accuracy = 100.0 * correct as f64 / total.max(1) as f64;
    let (left, top, cell) = (150i32, 110i32, 90i32);
    let svg = render::svg((700, 560), |root| {
        let small = render::tick_font();
        let label = render::label_font();
        root.draw_text(
            &format!("diagnosis benchmark: {correct} of {total} runs correct ({accuracy:.1} %)"),
            &label,
            (20, 16),
        )
        .map_err(plot_err)?;
        root.draw_text("called", &small, (left + 2 * cell, 50))
            .map_err(plot_err)?;
        root.draw_text("true", &small, (20, top - 20))
            .map_err(plot_err)?;
        for (j, k) in KINDS.iter().enumerate() {
            root.draw_text(k, &small, (left + cell * j as i32 + 8, top - 24))
                .map_err(plot_err)?;
        }
        for (i, row) in m.iter().enumerate() {
            let y = top + cell * i as i32;
            let n: usize = row.iter().sum();
            root.draw_text(
                &format!("{} ({n})", KINDS[i]),
                &small,
                (20, y + cell / 2 - 8),
            )
            .map_err(plot_err)?;
            for (j, &count) in row.iter().enumerate() {
                let x = left + cell * j as i32;
                let share = count as f64 / n.max(1) as f64;
                let base = if i == j {
                    (0u8, 120u8, 60u8)
                } else {
                    (200u8, 60u8, 0u8)
                };
                let mix = |a: u8| (255.0 + share * (f64::from(a) - 255.0)).round() as u8;
                root.draw(&Rectangle::new(
                    [(x, y), (x + cell - 2, y + cell - 2)],
                    RGBColor(mix(base.0), mix(base.1), mix(base.2)).filled(),
                ))
                .map_err(plot_err)?;
                let color = if share > 0.55 { WHITE } else { palette::BLACK };
                root.draw_text(
                    &count.to_string(),
                    &render::font(render::TEXT).color(&color),
                    (x + cell / 2 - 12, y + cell / 2 - 10),
                )
                .map_err(plot_err)?;
            }
        }
        root.draw_text(
            "green: correct (no defect only on healthy runs), red: wrong; shade: share of the row",
            &small,
            (20, top + 4 * cell + 14),
        )
        .map_err(plot_err)
    })?;
    let mut csv = String::from("true,none,outer,inner,ball,undecided\n");
    for (i, row) in m.iter().enumerate() {
        csv += &format!(
            "{},{}\n",
            KINDS[i],
            row.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(",")
        );
    }
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "Confusion matrix of the diagnosis benchmark ({total} runs: kinds none, outer, inner, ball; depths 1, 5, 20 µm; the paper's bearing at 600, 1200, 1800 rpm and a 6205 at 900, 1797, 2700 rpm; slip 0 and 1.5 %; SNR inf, 20, 10 dB; each against its healthy twin): {accuracy:.1} % correct. Made by `{}`.",
            spec.command
        ),
        provenance: json!({
            "command": spec.command,
            "runs": total,
            "correct": correct,
            "accuracy_percent": accuracy,
            "matrix_true_by_called": m,
        })
        .as_object()
        .cloned()
        .unwrap_or_default(),
    })
}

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
                    [
                        (x_of(c.band.lo_hz), y),
                        (x_of(c.band.hi_hz) - 1, y + row - 2),
                    ],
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
            [
                (x_of(b.band.lo_hz), y),
                (x_of(b.band.hi_hz) - 1, y + row - 2),
            ],
            ShapeStyle::from(&palette::BLUE).stroke_width(3),
        ))
        .map_err(plot_err)?;
        let y_axis = top + rows * row + 6;
        for j in 0..=4 {
            let f = nyq * f64::from(j) / 4.0;
            root.draw_text(&format!("{f:.0}"), &small, (x_of(f) - 14, y_axis))
                .map_err(plot_err)?;
        }
        root.draw_text(
            "frequency, Hz",
            &small,
            (left + width / 2 - 40, y_axis + 20),
        )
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
pub(crate) fn kurtogram_csv(k: &Kurtogram) -> String {
    let mut s = String::from("level,band_lo_hz,band_hi_hz,kurtosis\n");
    for c in k.levels.iter().flatten() {
        s += &format!(
            "{:.3},{:.3},{:.3},{:.6}\n",
            c.level, c.band.lo_hz, c.band.hi_hz, c.kurtosis
        );
    }
    s
}
