//! Chart building blocks shared by the figures: axes with units, time histories,
//! spectra with labelled peaks, Poincaré sections, bifurcation scatter with S/U
//! shading. Everything in data units the paper uses (µm, Hz, rpm, s).

use super::labels::{self, Rect};
use super::render::{self, palette, plot_err, rich_text, rich_width, Band, TEXT, TEXT_SMALL};
use crate::figures::Result;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::{DashedPathElement, IntoDynElement};
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;

pub(crate) type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;
pub type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Axis ranges and descriptions (with units).
#[derive(Debug, Clone)]
pub struct Axes {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub x_desc: String,
    pub y_desc: String,
}

/// Tick label with as many decimals as the axis span needs (about 5 ticks).
pub(crate) fn tick_label(v: f64, span: f64) -> String {
    let step = (span / 5.0).abs().max(1e-300);
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    let s = format!("{:.*}", decimals, v);
    // "-0" and "-0.0" read badly on an axis
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s.replace('-', "−")
    }
}

/// A chart on `area` with a light mesh, labelled axes and a panel letter.
pub fn chart<'a, 'b>(
    area: &'a Area<'b>,
    axes: &Axes,
    letter: Option<char>,
) -> Result<Chart<'a, 'b>> {
    chart_with(area, axes, letter, 0)
}

/// [`chart`] with `extra_top` px more above the plot (for a [`legend_row`]).
pub(crate) fn chart_with<'a, 'b>(
    area: &'a Area<'b>,
    axes: &Axes,
    letter: Option<char>,
    extra_top: u32,
) -> Result<Chart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(if letter.is_some() { 30 } else { 14 } + extra_top)
        .margin_right(22)
        .margin_left(8)
        .margin_bottom(6)
        .x_label_area_size(52)
        .y_label_area_size(76)
        .build_cartesian_2d(axes.x.0..axes.x.1, axes.y.0..axes.y.1)
        .map_err(plot_err)?;
    let (xs, ys) = (axes.x.1 - axes.x.0, axes.y.1 - axes.y.0);
    let xf = move |v: &f64| tick_label(*v, xs);
    let yf = move |v: &f64| tick_label(*v, ys);
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(236, 236, 236))
        .axis_style(palette::BLACK.stroke_width(1))
        .x_labels(7)
        .y_labels(6)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style(render::tick_font())
        .axis_desc_style(render::label_font())
        .x_desc(axes.x_desc.as_str())
        .y_desc(axes.y_desc.as_str())
        .draw()
        .map_err(plot_err)?;
    if let Some(l) = letter {
        render::panel_letter(area, l)?;
    }
    Ok(chart)
}

/// Reduce a dense series to at most two points (min and max) per pixel column, in
/// time order, so an oscillation of thousands of cycles draws as its envelope at a
/// fraction of the size. Deterministic; exact for series shorter than `4 columns`.
pub fn minmax_decimate(x: &[f64], y: &[f64], columns: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n <= 4 * columns || columns == 0 {
        return x.iter().copied().zip(y.iter().copied()).take(n).collect();
    }
    let (x0, x1) = (x[0], x[n - 1]);
    let width = (x1 - x0) / columns as f64;
    let mut out = Vec::with_capacity(2 * columns + 2);
    let mut i = 0;
    for c in 0..columns {
        let end = if c + 1 == columns {
            x1 + width
        } else {
            x0 + (c + 1) as f64 * width
        };
        let start = i;
        let (mut lo, mut hi) = (i, i);
        while i < n && x[i] < end {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
            i += 1;
        }
        if i == start {
            continue;
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((x[a], y[a]));
        if b != a {
            out.push((x[b], y[b]));
        }
    }
    out
}

/// A line of a time history or spectrum.
pub struct Line<'s> {
    pub points: &'s [(f64, f64)],
    pub color: RGBColor,
    pub dashed: bool,
    pub width: u32,
    pub label: Option<&'s str>,
}

pub(crate) fn draw_lines<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, lines: &[Line]) -> Result<()> {
    let mut labelled = false;
    for l in lines {
        let style = l.color.stroke_width(l.width);
        let anno = if l.dashed {
            chart
                .draw_series(DashedLineSeries::new(l.points.iter().copied(), 7, 5, style))
                .map_err(plot_err)?
        } else {
            chart
                .draw_series(LineSeries::new(l.points.iter().copied(), style))
                .map_err(plot_err)?
        };
        if let Some(name) = l.label {
            labelled = true;
            let (c, dashed) = (l.color, l.dashed);
            anno.label(name).legend(move |(x, y)| {
                let style = c.stroke_width(2);
                if dashed {
                    DashedPathElement::new(vec![(x, y), (x + 22, y)], 7, 4, style).into_dyn()
                } else {
                    PathElement::new(vec![(x, y), (x + 22, y)], style).into_dyn()
                }
            });
        }
    }
    if labelled {
        legend(chart)?;
    }
    Ok(())
}

pub fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>) -> Result<()> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(palette::LIGHT_GREY)
        .label_font(render::font(TEXT_SMALL))
        .margin(8)
        .legend_area_size(30)
        .draw()
        .map_err(plot_err)
}

/// A spectral line to annotate: frequency, amplitude (plot units), label markup.
pub(crate) struct PeakMark {
    pub freq: f64,
    pub amp: f64,
    pub label: String,
}

/// Label peaks by their markers without collisions ([`labels::place`]): in peak
/// order (strongest first), so the strongest lines keep the spots straight above
/// them; a label lifted or moved away gets a grey leader line to its marker. Labels
/// stay inside the plot and out of `avoid` (a corner note, say); a label that finds
/// no free spot is left out, its marker stays. Returns how many labels were drawn.
pub(crate) fn label_peaks(
    root: &Area,
    chart: &Chart,
    peaks: &[PeakMark],
    color: &RGBColor,
    avoid: &[Rect],
) -> Result<usize> {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let bounds = Rect {
        left: xr.start,
        top: yr.start,
        right: xr.end,
        bottom: yr.end,
    };
    let markers: Vec<(i32, i32)> = peaks
        .iter()
        .map(|p| chart.backend_coord(&(p.freq, p.amp)))
        .collect();
    let widths: Vec<i32> = peaks
        .iter()
        .map(|p| rich_width(&p.label, TEXT_SMALL) + 6)
        .collect();
    let spots = labels::place(&markers, &widths, bounds, avoid);
    for s in spots.iter().flatten() {
        if let Some((a, b)) = s.leader {
            root.draw(&PathElement::new(vec![a, b], palette::GREY.stroke_width(1)))
                .map_err(plot_err)?;
        }
    }
    for &m in &markers {
        root.draw(&Circle::new(m, labels::MARKER_PX as u32, color.filled()))
            .map_err(plot_err)?;
    }
    for (p, s) in peaks.iter().zip(&spots) {
        if let Some(s) = s {
            rich_text(
                root,
                &p.label,
                s.centre,
                TEXT_SMALL,
                &palette::BLACK,
                HPos::Center,
            )?;
        }
    }
    Ok(spots.iter().flatten().count())
}

/// Shade S/U bands behind a bifurcation diagram (call before drawing the points)
/// and mark each band wide enough with its letter at the top.
pub(crate) fn shade_bands(
    root: &Area,
    chart: &mut Chart,
    bands: &[Band],
    y: (f64, f64),
) -> Result<()> {
    for b in bands {
        let color = if b.stable {
            palette::STABLE_BG
        } else {
            palette::UNSTABLE_BG
        };
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(b.from, y.0), (b.to, y.1)],
                color.filled(),
            )))
            .map_err(plot_err)?;
    }
    for b in bands {
        let (l, top) = chart.backend_coord(&(b.from, y.1));
        let (r, _) = chart.backend_coord(&(b.to, y.1));
        if r - l >= 16 {
            let c = if b.stable {
                palette::BLUE
            } else {
                palette::RED
            };
            rich_text(
                root,
                if b.stable { "S" } else { "U" },
                ((l + r) / 2, top + 12),
                TEXT,
                &c,
                HPos::Center,
            )?;
        }
    }
    Ok(())
}

/// Small dots, de-duplicated to the pixel grid of the plot.
pub fn dots(
    chart: &mut Chart,
    points: &[(f64, f64)],
    axes: &Axes,
    color: &RGBColor,
    radius: u32,
) -> Result<usize> {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let px = (
        (xr.end - xr.start).max(1) as u32,
        (yr.end - yr.start).max(1) as u32,
    );
    let kept = render::dedupe_pixels(points.iter().copied(), axes.x, axes.y, px);
    let n = kept.len();
    chart
        .draw_series(
            kept.into_iter()
                .map(|p| Circle::new(p, radius, color.filled())),
        )
        .map_err(plot_err)?;
    Ok(n)
}

/// Height [`legend_row`] needs above the plot.
pub const LEGEND_ROW: u32 = 28;

/// A legend in one row above the plot, left-aligned with it: swatches (filled
/// squares) and rich-text labels. Keeps the data area free.
pub fn legend_row(root: &Area, chart: &Chart, entries: &[(RGBColor, &str)]) -> Result<()> {
    let all = std::iter::once(0..entries.len()).collect::<Vec<_>>();
    draw_legend_rows(root, chart, entries, &all, 1)
}

/// Width of one legend entry, px: swatch, gap, label, gap to the next.
fn entry_width(label: &str) -> i32 {
    18 + rich_width(label, TEXT_SMALL) + 26
}

/// The entries of each row when a legend wraps at `width` px (at least one entry a
/// row); one row holds them all when they fit.
fn legend_layout(entries: &[(RGBColor, &str)], width: i32) -> Vec<std::ops::Range<usize>> {
    let mut rows = vec![];
    let (mut start, mut x) = (0, 0);
    for (i, (_, l)) in entries.iter().enumerate() {
        let w = entry_width(l);
        if i > start && x + w - 26 > width {
            rows.push(start..i);
            start = i;
            x = 0;
        }
        x += w;
    }
    if start < entries.len() || rows.is_empty() {
        rows.push(start..entries.len());
    }
    rows
}

/// Rows [`legend_rows`] needs for `entries` over a plot of `plot_width` px.
pub fn legend_rows_needed(entries: &[(RGBColor, &str)], plot_width: i32) -> u32 {
    legend_layout(entries, plot_width).len() as u32
}

/// A legend above the plot that wraps into rows (the chart must reserve
/// [`LEGEND_ROW`] px for each: [`legend_rows_needed`]).
pub fn legend_rows(root: &Area, chart: &Chart, entries: &[(RGBColor, &str)]) -> Result<()> {
    let (xr, _) = chart.plotting_area().get_pixel_range();
    let rows = legend_layout(entries, xr.end - xr.start);
    draw_legend_rows(root, chart, entries, &rows, rows.len())
}

fn draw_legend_rows(
    root: &Area,
    chart: &Chart,
    entries: &[(RGBColor, &str)],
    rows: &[std::ops::Range<usize>],
    reserved: usize,
) -> Result<()> {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    for (r, range) in rows.iter().enumerate() {
        let y = yr.start - 16 - LEGEND_ROW as i32 * (reserved - 1 - r) as i32;
        let mut x = xr.start;
        for (c, l) in &entries[range.clone()] {
            root.draw(&Rectangle::new([(x, y - 6), (x + 12, y + 6)], c.filled()))
                .map_err(plot_err)?;
            root.draw(&Rectangle::new(
                [(x, y - 6), (x + 12, y + 6)],
                palette::GREY.stroke_width(1),
            ))
            .map_err(plot_err)?;
            rich_text(
                root,
                l,
                (x + 18, y),
                TEXT_SMALL,
                &palette::BLACK,
                HPos::Left,
            )?;
            x += entry_width(l);
        }
    }
    Ok(())
}

/// Left edge and first baseline of a corner note inside the plot, and its line
/// spacing, px.
const NOTE_INSET_PX: (i32, i32) = (10, 14);
const NOTE_LINE_PX: i32 = 20;

/// Text in the plot's top-left corner (below the panel letter), e.g. "900 rpm";
/// each further line in small type below it.
pub fn corner_note(root: &Area, chart: &Chart, text: &str) -> Result<()> {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let (x, y) = (xr.start + NOTE_INSET_PX.0, yr.start + NOTE_INSET_PX.1);
    for (k, line) in text.lines().enumerate() {
        let size = if k == 0 { TEXT } else { TEXT_SMALL };
        let y = y + NOTE_LINE_PX * k as i32;
        rich_text(root, line, (x, y), size, &palette::BLACK, HPos::Left)?;
    }
    Ok(())
}

/// The box [`corner_note`] covers, to keep labels out of it.
pub(crate) fn corner_note_rect(chart: &Chart, text: &str) -> Rect {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let (x, y) = (xr.start + NOTE_INSET_PX.0, yr.start + NOTE_INSET_PX.1);
    let lines: Vec<&str> = text.lines().collect();
    let width = lines
        .iter()
        .enumerate()
        .map(|(k, l)| rich_width(l, if k == 0 { TEXT } else { TEXT_SMALL }))
        .max()
        .unwrap_or(0);
    Rect {
        left: x,
        top: y - NOTE_LINE_PX / 2,
        right: x + width,
        bottom: y + NOTE_LINE_PX * (lines.len().max(1) as i32 - 1) + NOTE_LINE_PX / 2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_envelope_in_time_order() {
        let x: Vec<f64> = (0..10_000).map(|i| f64::from(i) * 1e-3).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * 50.0 * t).sin())
            .collect();
        let d = minmax_decimate(&x, &y, 100);
        assert!(d.len() <= 200);
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0));
        let max = d.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = d.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        // every 0.1 s column holds whole cycles: the extremes survive exactly
        assert!((max - 1.0).abs() < 1e-3 && (min + 1.0).abs() < 1e-3);
    }

    #[test]
    fn tick_labels_use_the_decimals_the_span_needs() {
        assert_eq!(tick_label(2.0, 10.0), "2");
        assert_eq!(tick_label(0.4, 1.0), "0.4");
        assert_eq!(tick_label(1500.0, 6000.0), "1500");
        assert_eq!(tick_label(-0.0001, 1.0), "0.0");
        assert_eq!(tick_label(-3.0, 10.0), "−3");
    }
}
