//! The plot panels: orbit, time history, spectrum (or envelope spectrum), Poincaré
//! section and the speed-bifurcation strip. Each reads the run and the plot
//! options of an [`App`] and draws into the buffer. Axis ranges are border
//! pieces ([`fit`]): whole or inside the panel, never cut.

use super::fit;
use super::{fmt_amplitude, fmt_value, regime_color};
use crate::app::App;
use crate::view::{EnvelopeView, PeakView, RunView};
use bearing_core::signal::envelope::BandChoice;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style, Stylize};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Circle, Context, Line as CanvasLine, Points};
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

/// x and y bounds around `pts`, padded by 5 %, never empty.
pub fn bounds(pts: &[(f64, f64)]) -> ([f64; 2], [f64; 2]) {
    fn span(it: impl Iterator<Item = f64>) -> [f64; 2] {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in it.filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            return [0.0, 1.0];
        }
        let pad = ((hi - lo) * 0.05)
            .max(1e-3 * lo.abs().max(hi.abs()))
            .max(1e-6);
        [lo - pad, hi + pad]
    }
    (span(pts.iter().map(|p| p.0)), span(pts.iter().map(|p| p.1)))
}

/// Widen the smaller of `xb`, `yb` about its centre so that one unit is as long on
/// screen in x as in y, for a canvas of `cols` × `rows` cells: a terminal cell is
/// about twice as high as wide, so x spans `cols` units of width where y spans
/// `2 rows`.
pub fn equal_aspect(xb: [f64; 2], yb: [f64; 2], cols: u16, rows: u16) -> ([f64; 2], [f64; 2]) {
    let (w, h) = (f64::from(cols.max(1)), 2.0 * f64::from(rows.max(1)));
    let (sx, sy) = (xb[1] - xb[0], yb[1] - yb[0]);
    let widen = |b: [f64; 2], to: f64| {
        let c = 0.5 * (b[0] + b[1]);
        [c - 0.5 * to, c + 0.5 * to]
    };
    if sx / w < sy / h {
        (widen(xb, sy * w / h), yb)
    } else {
        (xb, widen(yb, sx * h / w))
    }
}

fn piece(name: &str, b: [f64; 2], unit: &str) -> Span<'static> {
    Span::raw(
        format!("{name} {} {unit}", fit::range(b[0], b[1]))
            .trim_end()
            .to_string(),
    )
}

/// A Braille canvas of `pts` joined by lines (`joined`) or as dots.
fn plot<'a>(
    block: Block<'a>,
    pts: &'a [(f64, f64)],
    xb: [f64; 2],
    yb: [f64; 2],
    color: Color,
    joined: bool,
) -> Canvas<'a, impl Fn(&mut Context) + 'a> {
    Canvas::default()
        .block(block)
        .marker(Marker::Braille)
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(move |ctx| {
            if joined {
                for w in pts.windows(2) {
                    ctx.draw(&CanvasLine::new(w[0].0, w[0].1, w[1].0, w[1].1, color));
                }
            } else {
                ctx.draw(&Points::new(pts, color));
            }
        })
}

/// A panel with a titled border whose bottom holds `pieces`; those that do not
/// fit are drawn inside, over the plot, after it.
struct Framed {
    block: Block<'static>,
    inner: Rect,
    overflow: Vec<Span<'static>>,
}

fn framed(titles: &[String], pieces: Vec<Span<'static>>, area: Rect) -> Framed {
    let (bottom, overflow) = fit::border(pieces, area.width);
    let block = Block::bordered()
        .title(fit::title(titles, area.width))
        .title_bottom(bottom);
    let inner = block.inner(area);
    Framed {
        block,
        inner,
        overflow,
    }
}

impl Framed {
    /// Draw the pieces that did not fit on the border inside; returns the rows they
    /// took at the bottom of the panel.
    fn finish(self, buf: &mut Buffer) -> u16 {
        fit::overlay(buf, self.inner, self.overflow)
    }
}

pub fn empty_panel(buf: &mut Buffer, app: &App, title: &str, area: Rect) {
    let note = match &app.run_error {
        Some(e) => Line::from(e.clone()).red(),
        None => Line::from("computing…").dark_gray(),
    };
    Paragraph::new(note)
        .wrap(Wrap { trim: true })
        .block(Block::bordered().title(title.to_string()))
        .render(area, buf);
}

/// The orbit at equal aspect, with the clearance circle (where a centred rotor
/// first touches a ball) for scale.
pub fn draw_orbit(buf: &mut Buffer, app: &App, area: Rect) {
    let title = " Orbit v(u) µm ";
    let Some(run) = app.run.as_ref().filter(|r| !r.orbit_um.is_empty()) else {
        return empty_panel(buf, app, title, area);
    };
    let c = run.clearance_um;
    let mut pts = run.orbit_um.clone();
    if c > 0.0 {
        pts.extend([(-c, -c), (c, c)]);
    }
    let (xb, yb) = bounds(&pts);
    let inner = Block::bordered().inner(area);
    let (xb, yb) = equal_aspect(xb, yb, inner.width, inner.height);
    let mut pieces = vec![piece("u", xb, ""), piece("v", yb, "µm")];
    if c > 0.0 {
        pieces.push(Span::raw(format!("○ clearance {} µm", fmt_value(c))).dark_gray());
    }
    let f = framed(&[title.into(), " Orbit ".into()], pieces, area);
    let orbit = &run.orbit_um;
    Canvas::default()
        .block(f.block.clone())
        .marker(Marker::Braille)
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(move |ctx| {
            if c > 0.0 {
                ctx.draw(&Circle {
                    x: 0.0,
                    y: 0.0,
                    radius: c,
                    color: Color::DarkGray,
                });
            }
            ctx.layer();
            for w in orbit.windows(2) {
                ctx.draw(&CanvasLine::new(
                    w[0].0,
                    w[0].1,
                    w[1].0,
                    w[1].1,
                    Color::Cyan,
                ));
            }
        })
        .render(area, buf);
    f.finish(buf);
}

pub fn draw_history(buf: &mut Buffer, app: &App, area: Rect) {
    let v = app.variable();
    let title = format!(" Time history {}(t) {} ", v.name(), v.unit());
    let short = format!(" {}(t) {} ", v.name(), v.unit());
    let Some(ch) = app
        .run
        .as_ref()
        .map(|r| r.channel(v))
        .filter(|c| !c.history.is_empty())
    else {
        return empty_panel(buf, app, &title, area);
    };
    let (xb, yb) = bounds(&ch.history);
    let pieces = vec![piece("t", xb, "s"), piece(v.name(), yb, v.unit())];
    let f = framed(&[title, short], pieces, area);
    plot(f.block.clone(), &ch.history, xb, yb, Color::Green, true).render(area, buf);
    f.finish(buf);
}

/// What the spectrum panel plots: the spectrum of the plotted variable up to the
/// chosen range, or its envelope spectrum; with the lines to name.
pub struct SpectrumData<'a> {
    /// Longest first (see [`fit::title`]).
    pub titles: Vec<String>,
    pub points: Vec<(f64, f64)>,
    pub peaks: Vec<&'a PeakView>,
    pub f_max: f64,
    /// Extra footer pieces (the envelope's band and its kurtosis).
    pub notes: Vec<String>,
    /// What the envelope spectrum points to (`points to outer 105.0 Hz`).
    pub verdict: Option<String>,
}

/// The spectrum panel's data for `app` (also the peak list's).
pub fn spectrum_data<'a>(app: &App, run: &'a RunView) -> Result<SpectrumData<'a>, String> {
    let o = app.plot;
    let variable = app.variable();
    let ch = run.channel(variable);
    let name = variable.name();
    if o.envelope {
        let env = ch
            .envelope
            .as_ref()
            .map_err(|e| format!("no envelope spectrum of {name}: {e}"))?;
        let f_max = env.spectrum.last().map_or(1.0, |p| p.0).max(1e-9);
        // How the band was chosen; `auto` says which rule it fell to.
        let method = env.band_method;
        let how = if o.band == BandChoice::Auto {
            format!("auto: {method}")
        } else {
            method.to_string()
        };
        return Ok(SpectrumData {
            titles: vec![
                format!(" Envelope spectrum of {name} · {how} band "),
                format!(" Envelope spectrum of {name} · {how} "),
                format!(" Envelope of {name} · {how} "),
                format!(" Envelope of {name} · {method} "),
                format!(" Envelope of {name} "),
            ],
            points: env.spectrum.clone(),
            peaks: env.peaks.iter().collect(),
            f_max,
            notes: envelope_notes(env),
            verdict: env.diagnosis.clone(),
        });
    }
    let nyquist = ch.spectrum.last().map_or(1.0, |p| p.0);
    let f_max = if run.f_vc > 0.0 {
        (o.f_max_vc * run.f_vc).min(nyquist)
    } else {
        nyquist
    }
    .max(1e-9);
    Ok(SpectrumData {
        titles: vec![
            format!(" Spectrum of {name} "),
            format!(" Spectrum {name} "),
        ],
        points: ch
            .spectrum
            .iter()
            .copied()
            .filter(|p| p.0 <= f_max)
            .collect(),
        peaks: ch.peaks.iter().filter(|p| p.freq_hz <= f_max).collect(),
        f_max,
        notes: vec![],
        verdict: None,
    })
}

/// The envelope panel's note: the band, with the spectral kurtosis of its complex
/// envelope (the kurtogram's value where the kurtogram chose it; how it was
/// chosen is in the title). What the spectrum points to is under the peak list.
pub fn envelope_notes(env: &EnvelopeView) -> Vec<String> {
    let (lo, hi) = env.band_hz;
    let hz = |x: f64| {
        if hi - lo >= 10.0 {
            format!("{x:.0}")
        } else {
            fmt_value(x)
        }
    };
    vec![format!(
        "band {}–{} Hz SK {:.2}",
        hz(lo),
        hz(hi),
        env.band_kurtosis
    )]
}

/// Amplitudes shown 80 dB below the strongest line at most.
const DB_FLOOR: f64 = 80.0;

pub fn draw_spectrum(buf: &mut Buffer, app: &App, area: Rect) {
    let title = if app.plot.envelope {
        " Envelope spectrum "
    } else {
        " Spectrum "
    };
    let Some(run) = app.run.as_ref() else {
        return empty_panel(buf, app, title, area);
    };
    let data = match spectrum_data(app, run) {
        Ok(d) if !d.points.is_empty() => d,
        Ok(_) => return empty_panel(buf, app, title, area),
        Err(e) => {
            return Paragraph::new(Line::from(e).dark_gray())
                .wrap(Wrap { trim: true })
                .block(Block::bordered().title(title))
                .render(area, buf)
        }
    };
    let unit = app.variable().unit();
    let a_max = data
        .points
        .iter()
        .map(|p| p.1)
        .fold(0.0, f64::max)
        .max(1e-12);
    let db = app.plot.db;
    // dB re 1 unit: 20 log10(a); the floor keeps rounding noise off the plot.
    let scale = move |a: f64| if db { 20.0 * a.max(1e-300).log10() } else { a };
    let bottom = if db { scale(a_max) - DB_FLOOR } else { 0.0 };
    // The envelope's band and its kurtosis first: they say what the plot is of.
    let mut pieces: Vec<Span<'static>> = data
        .notes
        .iter()
        .filter(|n| !n.is_empty())
        .map(|n| Span::raw(n.clone()).dark_gray())
        .collect();
    pieces.push(Span::raw(format!("0…{} Hz", fmt_value(data.f_max))));
    pieces.push(Span::raw(if db {
        format!("peak {:.1} dB re 1 {unit}", scale(a_max))
    } else {
        format!("peak {} {unit}", fmt_amplitude(a_max))
    }));
    let f = framed(&data.titles, pieces, area);
    f.block.clone().render(area, buf);
    // The pieces that did not fit on the border go on the bottom rows, the plot
    // above them (not under them).
    let inner = f.inner;
    let taken = f.finish(buf);
    let plot_area = Rect {
        height: inner.height.saturating_sub(taken),
        ..inner
    };
    if plot_area.height == 0 {
        return;
    }
    let top = headroom_top(bottom, scale(a_max), plot_area.height);
    let points: Vec<(f64, f64)> = data.points.iter().map(|&(x, a)| (x, scale(a))).collect();
    Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([0.0, data.f_max])
        .y_bounds([bottom, top])
        .paint(|ctx| {
            for &(x, a) in &points {
                if a > bottom {
                    ctx.draw(&CanvasLine::new(x, bottom, x, a, Color::Yellow));
                }
            }
        })
        .render(plot_area, buf);
    let labels: Vec<(f64, f64, String)> = data
        .peaks
        .iter()
        .filter_map(|p| {
            p.plot_label()
                .map(|l| (p.freq_hz, scale(p.amplitude_um), l.to_string()))
        })
        .collect();
    let grid = Grid {
        inner: plot_area,
        x: [0.0, data.f_max],
        y: [bottom, top],
    };
    place_labels(buf, &grid, plot_area, &labels);
}

/// The top of the amplitude axis for a plot `rows` high whose strongest line
/// reaches `peak` from `bottom`: a fifth of the height above it, and at least a
/// row of cells, so that the strongest line's label has a row of its own.
fn headroom_top(bottom: f64, peak: f64, rows: u16) -> f64 {
    let dots = 4.0 * f64::from(rows) - 1.0;
    let free = (4.5 / dots).clamp(0.2, 0.5);
    bottom + (peak - bottom) / (1.0 - free)
}

/// The cell grid a canvas maps its bounds onto (Braille: 2 × 4 dots a cell), as
/// ratatui's canvas maps a point: to the nearest dot.
struct Grid {
    inner: Rect,
    x: [f64; 2],
    y: [f64; 2],
}

impl Grid {
    fn col(&self, x: f64) -> u16 {
        let dots = f64::from(self.inner.width) * 2.0 - 1.0;
        let d = ((x - self.x[0]) / (self.x[1] - self.x[0]) * dots).clamp(0.0, dots);
        self.inner.x + (d.round() as u16) / 2
    }

    fn row(&self, y: f64) -> u16 {
        let dots = f64::from(self.inner.height) * 4.0 - 1.0;
        let d = ((self.y[1] - y) / (self.y[1] - self.y[0]) * dots).clamp(0.0, dots);
        self.inner.y + (d.round() as u16) / 4
    }
}

/// Name lines on the plot, strongest first (`(frequency, plotted amplitude,
/// label)`), within `area` (the plot less the rows the axis pieces took). A label
/// goes above its line and over it: on a row above the line's top, spanning the
/// line's column, as near centred and as low as it can; only on empty cells, with
/// an empty cell (or the panel's edge) either side, so that it never covers the
/// plot, another label or a note, and never touches one. A label with no such
/// place is dropped, not drawn over anything (the peak list has them all).
fn place_labels(buf: &mut Buffer, grid: &Grid, area: Rect, labels: &[(f64, f64, String)]) {
    let blank = |buf: &Buffer, x: u16, y: u16| matches!(buf[(x, y)].symbol(), " " | "\u{2800}");
    for (f, a, text) in labels {
        let w = fit::width(text) as u16;
        if w == 0 || w > area.width || area.height == 0 {
            continue;
        }
        let line = grid.col(*f);
        let top = grid.row(*a);
        if !(area.x..area.right()).contains(&line) {
            continue;
        }
        // Starts that keep the line's column under the label and the label inside,
        // nearest the centred one first.
        let lo = (line + 1).saturating_sub(w).max(area.x);
        let hi = line.min(area.right() - w);
        let centred = line.saturating_sub(w / 2);
        let mut starts: Vec<u16> = (lo..=hi).collect();
        starts.sort_by_key(|&x| (x.abs_diff(centred), x));
        let fits = |buf: &Buffer, x0: u16, row: u16| {
            let from = x0.saturating_sub(1).max(area.x);
            let to = (x0 + w + 1).min(area.right());
            (from..to).all(|x| blank(buf, x, row))
        };
        let spot = (area.y..top.min(area.bottom())).rev().find_map(|row| {
            starts
                .iter()
                .find(|&&x0| fits(buf, x0, row))
                .map(|&x0| (x0, row))
        });
        if let Some((x0, row)) = spot {
            buf.set_string(x0, row, text, Style::new().white().bold());
        }
    }
}

/// The Poincaré section: its ranges, which section it is, and the points one
/// forcing period apart drawn as ● (for Bn = 3.5 every 7th VC point: a period-1
/// response is 7 braille dots and one ●).
pub fn draw_section(buf: &mut Buffer, app: &App, area: Rect) {
    let Some(run) = app.run.as_ref().filter(|r| !r.section_um.is_empty()) else {
        return empty_panel(buf, app, " Poincaré v(u) µm ", area);
    };
    let name = section_title(run.section_name);
    let titles = [
        format!(" Poincaré {name} section v(u) µm "),
        format!(" Poincaré {name} section "),
        format!(" Poincaré ({name}) "),
    ];
    let (xb, yb) = bounds(&run.section_um);
    let forcing: Vec<(f64, f64)> = match run.forcing_every {
        Some(m) => run.section_um.iter().step_by(m).copied().collect(),
        None => vec![],
    };
    let mut pieces = vec![piece("u", xb, ""), piece("v", yb, "µm")];
    pieces.push(Span::raw(format!("{} pts", run.section_um.len())));
    if run.forcing_every.is_some() {
        pieces.push(Span::raw("● forcing period").yellow());
    }
    let f = framed(&titles, pieces, area);
    let pts = &run.section_um;
    Canvas::default()
        .block(f.block.clone())
        .marker(Marker::Braille)
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(move |ctx| {
            ctx.draw(&Points::new(pts, Color::Magenta));
            ctx.layer();
            for &(x, y) in &forcing {
                ctx.print(x, y, Line::from("●").yellow().bold());
            }
        })
        .render(area, buf);
    f.finish(buf);
}

fn section_title(name: &str) -> &'static str {
    match name {
        "vc" => "VC",
        "shaft" => "shaft",
        "forcing" => "forcing",
        _ => "",
    }
}

pub fn draw_strip(buf: &mut Buffer, app: &App, area: Rect) {
    let s = &app.strip;
    let p = &app.params;
    let titles = [
        format!(
            " Speed bifurcation {}/{} · Y at VC section µm ",
            s.done(),
            s.len()
        ),
        format!(" Speed bifurcation {}/{} ", s.done(), s.len()),
    ];
    // One layer of points per regime class, coloured as in the status line.
    let mut layers: Vec<(Color, Vec<(f64, f64)>)> = vec![];
    for (rpm, cell) in s.speeds_rpm().iter().zip(s.points()) {
        let Some(Ok(v)) = cell else { continue };
        let color = regime_color(v.regime);
        let layer = match layers.iter_mut().find(|(c, _)| *c == color) {
            Some(l) => l,
            None => {
                layers.push((color, vec![]));
                layers.last_mut().expect("just pushed")
            }
        };
        layer.1.extend(v.y_um.iter().map(|y| (*rpm, *y)));
    }
    let pts: Vec<(f64, f64)> = layers.iter().flat_map(|l| l.1.iter().copied()).collect();
    let (_, yb) = bounds(&pts);
    let xb = [0.0, s.max_rpm()];
    let cursor = s.cursor_rpm();
    let speed = p.operating.speed_rpm;
    let pieces = vec![
        Span::raw(format!("0…{} rpm", fmt_value(xb[1]))),
        Span::styled(
            format!("cursor {} rpm", fmt_value(cursor)),
            Style::new().yellow(),
        ),
        Span::styled(
            format!("speed {} rpm", fmt_value(speed)),
            Style::new().red(),
        ),
        Span::styled("■ periodic", Style::new().green()),
        Span::styled("■ quasi-periodic", Style::new().yellow()),
        Span::styled("■ chaotic", Style::new().red()),
        Span::raw(format!("Y {} µm", fit::range(yb[0], yb[1]))),
        Span::raw("[ ] move, g go").dark_gray(),
    ];
    let f = framed(&titles, pieces, area);
    Canvas::default()
        .block(f.block.clone())
        .marker(Marker::Braille)
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(move |ctx| {
            for (color, layer) in &layers {
                ctx.draw(&Points::new(layer, *color));
            }
            ctx.layer();
            ctx.draw(&CanvasLine::new(
                cursor,
                yb[0],
                cursor,
                yb[1],
                Color::Yellow,
            ));
            ctx.draw(&CanvasLine::new(speed, yb[0], speed, yb[1], Color::Red));
        })
        .render(area, buf);
    f.finish(buf);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_pad_and_survive_degenerate_input() {
        let (x, y) = bounds(&[(0.0, 5.0), (10.0, 5.0)]);
        assert!(x[0] < 0.0 && x[1] > 10.0);
        assert!(y[0] < 5.0 && y[1] > 5.0, "a flat line still gets a height");
        assert_eq!(bounds(&[]), ([0.0, 1.0], [0.0, 1.0]));
    }

    /// A 20×6 plot with bars at the given (x, height) on a 0..20 × 0..headroom
    /// axis, and its labels placed.
    fn labelled(bars: &[(f64, f64, &str)]) -> (Buffer, Buffer) {
        let area = Rect::new(0, 0, 20, 6);
        let top = headroom_top(0.0, 1.0, area.height);
        let draw = |buf: &mut Buffer| {
            Canvas::default()
                .marker(Marker::Braille)
                .x_bounds([0.0, 20.0])
                .y_bounds([0.0, top])
                .paint(|ctx| {
                    for &(x, a, _) in bars {
                        ctx.draw(&CanvasLine::new(x, 0.0, x, a, Color::Yellow));
                    }
                })
                .render(area, buf);
        };
        let mut bare = Buffer::empty(area);
        draw(&mut bare);
        let mut buf = bare.clone();
        let grid = Grid {
            inner: area,
            x: [0.0, 20.0],
            y: [0.0, top],
        };
        let labels: Vec<(f64, f64, String)> = bars
            .iter()
            .map(|&(x, a, l)| (x, a, l.to_string()))
            .collect();
        place_labels(&mut buf, &grid, area, &labels);
        (bare, buf)
    }

    fn rows(buf: &Buffer) -> Vec<String> {
        (0..buf.area.height)
            .map(|y| (0..buf.area.width).map(|x| buf[(x, y)].symbol()).collect())
            .collect()
    }

    #[test]
    fn a_label_sits_right_above_its_line_and_never_on_the_plot() {
        let (bare, buf) = labelled(&[(10.0, 1.0, "BPFO"), (2.0, 0.5, "f_r")]);
        let got = rows(&buf);
        // The strongest line reaches row 1: its label is on row 0, over its column
        // (x = 10 of 20 is column 9 or 10).
        let col = |row: &str, what: &str| row.find(what).map(|b| row[..b].chars().count());
        let x0 = col(&got[0], "BPFO").unwrap_or_else(|| panic!("{got:#?}"));
        assert!((7..=10).contains(&x0), "{got:#?}");
        let x1 = col(got.iter().find(|r| r.contains("f_r")).unwrap(), "f_r").unwrap();
        assert!((0..=2).contains(&x1), "{got:#?}");
        // Nothing drawn is covered.
        for (y, (b, l)) in rows(&bare).iter().zip(&got).enumerate() {
            for (x, (cb, cl)) in b.chars().zip(l.chars()).enumerate() {
                if cb != ' ' {
                    assert_eq!(cb, cl, "({x}, {y}) covered:\n{got:#?}");
                }
            }
        }
    }

    #[test]
    fn a_label_without_room_is_dropped_not_overdrawn() {
        // Two lines two columns apart with long labels: the second strongest cannot
        // sit over its column without touching the first's label or bar.
        let (bare, buf) = labelled(&[
            (10.0, 1.0, "LONGLABEL"),
            (11.0, 0.95, "OTHERLABEL"),
            (19.5, 0.9, "far"),
        ]);
        let got = rows(&buf);
        let all = got.join("\n");
        assert!(all.contains("LONGLABEL"), "{all}");
        assert!(!all.contains("OTHER"), "dropped:\n{all}");
        assert!(all.contains("far"), "{all}");
        // Every drawn cell of the plot is still there.
        for (b, l) in rows(&bare).iter().zip(&got) {
            for (cb, cl) in b.chars().zip(l.chars()) {
                if cb != ' ' {
                    assert_eq!(cb, cl, "\n{all}");
                }
            }
        }
    }

    #[test]
    fn the_grid_maps_points_to_the_cells_the_canvas_draws() {
        // A dot at every tenth of the axes lands in the cell the grid names.
        let area = Rect::new(3, 2, 17, 7);
        let grid = Grid {
            inner: area,
            x: [0.0, 1.0],
            y: [0.0, 1.0],
        };
        for i in 0..=10 {
            for j in 0..=10 {
                let (x, y) = (f64::from(i) / 10.0, f64::from(j) / 10.0);
                let mut buf = Buffer::empty(Rect::new(0, 0, 25, 12));
                Canvas::default()
                    .marker(Marker::Braille)
                    .x_bounds([0.0, 1.0])
                    .y_bounds([0.0, 1.0])
                    .paint(|ctx| ctx.draw(&Points::new(&[(x, y)], Color::White)))
                    .render(area, &mut buf);
                let (c, r) = (grid.col(x), grid.row(y));
                assert_ne!(buf[(c, r)].symbol(), " ", "({x}, {y}) → ({c}, {r})");
            }
        }
    }

    #[test]
    fn equal_aspect_gives_both_axes_one_scale() {
        // 40 × 10 cells: x spans 40 widths, y 20 (cells are twice as high).
        let (x, y) = equal_aspect([-1.0, 1.0], [-1.0, 1.0], 40, 10);
        assert_eq!(y, [-1.0, 1.0]);
        assert_eq!(x, [-2.0, 2.0]);
        let (x, y) = equal_aspect([-10.0, 10.0], [0.0, 1.0], 40, 10);
        assert_eq!(x, [-10.0, 10.0]);
        assert_eq!(y, [-4.5, 5.5]);
    }
}
