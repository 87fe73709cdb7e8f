//! The plot panels: orbit, time history, spectrum (or envelope spectrum), Poincaré
//! section and the speed-bifurcation strip. Each reads the run and the plot
//! options of an [`App`] and draws into the buffer. Axis ranges are border
//! pieces ([`fit`]): whole or inside the panel, never cut.

use super::fit;
use super::{fmt_value, regime_color};
use crate::app::App;
use crate::view::{PeakView, RunView};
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
    fn finish(self, buf: &mut Buffer) {
        fit::overlay(buf, self.inner, self.overflow);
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
    let v = app.plot.variable;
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
    /// Extra footer pieces (the envelope's band and diagnosis).
    pub notes: Vec<String>,
}

/// The spectrum panel's data for `app` (also the peak list's).
pub fn spectrum_data<'a>(app: &App, run: &'a RunView) -> Result<SpectrumData<'a>, String> {
    let o = app.plot;
    let ch = run.channel(o.variable);
    let name = o.variable.name();
    if o.envelope {
        let env = ch
            .envelope
            .as_ref()
            .map_err(|e| format!("no envelope spectrum: {e}"))?;
        let f_max = env.spectrum.last().map_or(1.0, |p| p.0).max(1e-9);
        return Ok(SpectrumData {
            titles: vec![
                format!(" Envelope spectrum of {name} "),
                format!(" Envelope of {name} "),
            ],
            points: env.spectrum.clone(),
            peaks: env.peaks.iter().collect(),
            f_max,
            notes: vec![
                format!(
                    "band {}–{} Hz",
                    fmt_value(env.band_hz.0),
                    fmt_value(env.band_hz.1)
                ),
                env.diagnosis
                    .as_ref()
                    .map_or(String::new(), |d| format!("points to {d}")),
            ],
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
    })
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
    let unit = app.plot.variable.unit();
    let a_max = data
        .points
        .iter()
        .map(|p| p.1)
        .fold(0.0, f64::max)
        .max(1e-12);
    let db = app.plot.db;
    // dB re 1 unit: 20 log10(a); the floor keeps rounding noise off the plot.
    let scale = move |a: f64| if db { 20.0 * a.max(1e-300).log10() } else { a };
    let (bottom, top) = if db {
        let top_db = scale(a_max);
        (top_db - DB_FLOOR, top_db + 0.25 * DB_FLOOR)
    } else {
        (0.0, a_max * 1.25)
    };
    let mut pieces = vec![
        Span::raw(format!("0…{} Hz", fmt_value(data.f_max))),
        Span::raw(if db {
            format!("peak {:.1} dB re 1 {unit}", scale(a_max))
        } else {
            format!("peak {} {unit}", fmt_value(a_max))
        }),
    ];
    for n in data.notes.iter().filter(|n| !n.is_empty()) {
        pieces.push(Span::raw(n.clone()).dark_gray());
    }
    let f = framed(&data.titles, pieces, area);
    let points: Vec<(f64, f64)> = data.points.iter().map(|&(x, a)| (x, scale(a))).collect();
    Canvas::default()
        .block(f.block.clone())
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
        .render(area, buf);
    let labels: Vec<(f64, f64, String)> = data
        .peaks
        .iter()
        .filter_map(|p| {
            p.label
                .clone()
                .map(|l| (p.freq_hz, scale(p.amplitude_um), l))
        })
        .collect();
    let grid = Grid {
        inner: f.inner,
        x: [0.0, data.f_max],
        y: [bottom, top],
    };
    place_labels(buf, &grid, &labels);
    f.finish(buf);
}

/// The cell grid a canvas maps its bounds onto (Braille: 2 × 4 dots a cell).
struct Grid {
    inner: Rect,
    x: [f64; 2],
    y: [f64; 2],
}

impl Grid {
    fn col(&self, x: f64) -> u16 {
        let dots = f64::from(self.inner.width) * 2.0 - 1.0;
        let d = ((x - self.x[0]) / (self.x[1] - self.x[0]) * dots).clamp(0.0, dots);
        self.inner.x + (d as u16) / 2
    }

    fn row(&self, y: f64) -> u16 {
        let dots = f64::from(self.inner.height) * 4.0 - 1.0;
        let d = ((self.y[1] - y) / (self.y[1] - self.y[0]) * dots).clamp(0.0, dots);
        self.inner.y + (d as u16) / 4
    }
}

/// Name lines on the plot, strongest first: each label centred above its line,
/// moved left or right to stay inside the panel, else one row higher; a label that
/// would touch one already placed is dropped (the peak list has them all).
fn place_labels(buf: &mut Buffer, grid: &Grid, labels: &[(f64, f64, String)]) {
    let inner = grid.inner;
    let mut placed: Vec<(u16, u16, u16)> = vec![]; // row, first column, end column
    for (f, a, text) in labels {
        let w = fit::width(text) as u16;
        if w == 0 || w > inner.width || inner.height < 2 {
            continue;
        }
        let centre = grid.col(*f);
        let x0 = centre
            .saturating_sub(w / 2)
            .clamp(inner.x, inner.right() - w);
        let top_row = grid.row(*a).saturating_sub(1).max(inner.y);
        let free = |row: u16| {
            placed
                .iter()
                .all(|&(r, s, e)| r != row || x0 + w < s || x0 > e)
        };
        if let Some(row) = (inner.y..=top_row).rev().find(|&r| free(r)) {
            buf.set_string(x0, row, text, Style::new().white().bold());
            placed.push((row, x0, x0 + w));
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
