//! Drawing: reads an [`App`], writes a frame, changes nothing.
//!
//! ```text
//! ┌ title: model · speed · f_r · f_vc · state ───────────────────────────────┐
//! │ parameters │ orbit v(u)            │ time history Y(t)                    │
//! │            ├───────────────────────┼──────────────────────────────────────│
//! │ peaks      │ spectrum of Y          │ Poincaré section                    │
//! │ speed-bifurcation strip (Y at the VC section vs speed, cursor, speed)     │
//! │ status: regime · Lyapunov exponent · dominant frequency · solver stats    │
//! │ keys, or the last message                                                 │
//! ```
//!
//! At 80×24 every panel is there, the parameter ranges shown for the selected row;
//! from 120 columns every row shows its range; below 22 rows the strip goes; below
//! [`MIN_WIDTH`]×[`MIN_HEIGHT`] only a note asking for a bigger terminal.

use super::app::{fields, App, InputPurpose, Mode, KEYS, MODEL_KEY};
use super::app::{trim_number, value_of};
use crate::analysis::classify::Regime;
use crate::config::ranges;
use ratatui::layout::{Alignment, Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style, Stylize};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Context, Line as CanvasLine, Points};
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};
use ratatui::Frame;

pub const MIN_WIDTH: u16 = 60;
pub const MIN_HEIGHT: u16 = 16;
/// Below this many rows the bifurcation strip is hidden.
const STRIP_MIN_HEIGHT: u16 = 22;
/// From this many columns the parameter panel shows every range.
const WIDE: u16 = 120;

pub fn draw(frame: &mut Frame, app: &App) {
    let area = frame.area();
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        return draw_too_small(frame, area);
    }
    let strip_h = match area.height {
        h if h >= 36 => 10,
        h if h >= STRIP_MIN_HEIGHT => 6,
        _ => 0,
    };
    let [title, body, strip, status, hint] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(6),
        Constraint::Length(strip_h),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let wide = area.width >= WIDE;
    let left_w = if wide { 50 } else { 26 };
    let [left, right] =
        Layout::horizontal([Constraint::Length(left_w), Constraint::Min(20)]).areas(body);
    let params_h = fields().len() as u16 + 2 + u16::from(!wide);
    let [params_area, peaks_area] =
        Layout::vertical([Constraint::Length(params_h), Constraint::Min(0)]).areas(left);
    let [top, bottom] =
        Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(right);
    let [orbit, history] =
        Layout::horizontal([Constraint::Percentage(45), Constraint::Percentage(55)]).areas(top);
    let [spectrum, section] =
        Layout::horizontal([Constraint::Percentage(60), Constraint::Percentage(40)]).areas(bottom);

    draw_title(frame, app, title);
    draw_params(frame, app, params_area, wide);
    if peaks_area.height >= 3 {
        draw_peaks(frame, app, peaks_area);
    }
    draw_orbit(frame, app, orbit);
    draw_history(frame, app, history);
    draw_spectrum(frame, app, spectrum);
    draw_section(frame, app, section);
    if strip.height > 0 {
        draw_strip(frame, app, strip);
    }
    draw_status(frame, app, status);
    draw_hint(frame, app, hint);

    match &app.mode {
        Mode::Help => draw_help(frame, area),
        Mode::Input(_) => draw_input(frame, app, area),
        Mode::Normal => {}
    }
}

fn draw_too_small(frame: &mut Frame, area: Rect) {
    let text = vec![
        Line::from("terminal too small"),
        Line::from(format!(
            "{}×{}: need at least {MIN_WIDTH}×{MIN_HEIGHT}",
            area.width, area.height
        )),
        Line::from("q quits"),
    ];
    let y = area.height.saturating_sub(3) / 2;
    let inner = Rect::new(area.x, area.y + y, area.width, area.height.min(3));
    frame.render_widget(
        Paragraph::new(text)
            .alignment(Alignment::Center)
            .wrap(Wrap { trim: true }),
        inner,
    );
}

fn draw_title(frame: &mut Frame, app: &App, area: Rect) {
    let p = &app.params;
    let state = if app.paused {
        Span::styled(" ‖ paused ", Style::new().black().on_yellow())
    } else if app.running() {
        Span::styled(" ● computing ", Style::new().black().on_cyan())
    } else {
        Span::styled(" ● live ", Style::new().black().on_green())
    };
    let (f_r, f_vc) = app
        .run
        .as_ref()
        .map(|r| (r.f_r, r.f_vc))
        .unwrap_or((f64::NAN, f64::NAN));
    let mut spans = vec![
        Span::styled(" bearing tui ", Style::new().bold().reversed()),
        Span::raw(format!(
            " {} · {} rpm · f_r {:.2} Hz · f_vc {:.2} Hz ",
            p.operating.model,
            trim_number(&format!("{:.1}", p.operating.speed_rpm)),
            f_r,
            f_vc
        )),
        state,
    ];
    if let Some(path) = &app.params_path {
        spans.push(Span::raw(format!(" {}", path.display())).dark_gray());
    }
    frame.render_widget(Line::from(spans), area);
}

/// `0–1e5 rpm` for the panel.
fn range_text(key: &str) -> String {
    if key == MODEL_KEY {
        return "traditional | improved".into();
    }
    match ranges::of(key) {
        Some((lo, hi, unit)) => format!("{}–{} {unit}", fmt_bound(lo), fmt_bound(hi)),
        None => String::new(),
    }
}

fn fmt_bound(x: f64) -> String {
    if x.abs() >= 1e4 {
        format!("{x:e}")
    } else {
        trim_number(&format!("{x:.3}"))
    }
}

fn fmt_value(x: f64) -> String {
    if x.abs() >= 1e5 {
        format!("{x:.3e}")
    } else {
        trim_number(&format!("{x:.3}"))
    }
}

fn unit_of(key: &str) -> &'static str {
    ranges::of(key).map(|(_, _, u)| u).unwrap_or("")
}

fn draw_params(frame: &mut Frame, app: &App, area: Rect, wide: bool) {
    let mut lines: Vec<Line> = fields()
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let selected = i == app.selected;
            let value = if f.key == MODEL_KEY {
                app.params.operating.model.name().to_string()
            } else {
                fmt_value(value_of(&app.params, f.key))
            };
            let mut text = format!(
                "{}{:<8}{:>9} {:<5}",
                if selected { "▸" } else { " " },
                f.label,
                value,
                unit_of(f.key)
            );
            if f.key == MODEL_KEY {
                text = format!(
                    "{}{:<8}{:>15}",
                    if selected { "▸" } else { " " },
                    f.label,
                    value
                );
            }
            let mut spans = vec![Span::raw(text)];
            if wide {
                spans.push(Span::raw(format!(" {}", range_text(f.key))).dark_gray());
            }
            let style = if selected {
                Style::new().add_modifier(Modifier::REVERSED)
            } else {
                Style::new()
            };
            Line::from(spans).style(style)
        })
        .collect();
    if !wide {
        lines.push(Line::from(format!(" {}", range_text(app.field().key))).dark_gray());
    }
    let block = Block::bordered().title(" Parameters ");
    frame.render_widget(Paragraph::new(lines).block(block), area);
}

fn draw_peaks(frame: &mut Frame, app: &App, area: Rect) {
    let block = Block::bordered().title(" Peaks Hz · µm ");
    let lines: Vec<Line> = match &app.run {
        Some(run) => run
            .peaks
            .iter()
            .map(|p| {
                // A long label (`4f_vc+5f_r`) pushes the amplitude right rather
                // than being cut: the name is the point of the list.
                let label = p.label.as_deref().unwrap_or("·");
                Line::from(vec![
                    Span::raw(format!("{:>6.1} ", p.freq_hz)),
                    Span::styled(format!("{label:<10}"), Style::new().yellow()),
                    Span::raw(format!("{:>6.3}", p.amplitude_um)),
                ])
            })
            .collect(),
        None => vec![],
    };
    frame.render_widget(Paragraph::new(lines).block(block), area);
}

/// x and y bounds around `pts`, padded by 5 %, never empty.
fn bounds(pts: &[(f64, f64)]) -> ([f64; 2], [f64; 2]) {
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

fn range_label(name: &str, b: [f64; 2]) -> String {
    format!("{name} {:.2}…{:.2}", b[0], b[1])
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

fn empty_panel(frame: &mut Frame, app: &App, title: &str, area: Rect) {
    let note = match &app.run_error {
        Some(e) => Line::from(e.clone()).red(),
        None => Line::from("computing…").dark_gray(),
    };
    frame.render_widget(
        Paragraph::new(note)
            .wrap(Wrap { trim: true })
            .block(Block::bordered().title(title.to_string())),
        area,
    );
}

fn draw_orbit(frame: &mut Frame, app: &App, area: Rect) {
    let title = " Orbit v(u) µm ";
    let Some(run) = app.run.as_ref().filter(|r| !r.orbit_um.is_empty()) else {
        return empty_panel(frame, app, title, area);
    };
    let (xb, yb) = bounds(&run.orbit_um);
    let block = Block::bordered().title(title).title_bottom(format!(
        " {} {} ",
        range_label("u", xb),
        range_label("v", yb)
    ));
    frame.render_widget(plot(block, &run.orbit_um, xb, yb, Color::Cyan, true), area);
}

fn draw_history(frame: &mut Frame, app: &App, area: Rect) {
    let title = " Time history Y(t) µm ";
    let Some(run) = app.run.as_ref().filter(|r| !r.y_history_um.is_empty()) else {
        return empty_panel(frame, app, title, area);
    };
    let (xb, yb) = bounds(&run.y_history_um);
    let block = Block::bordered().title(title).title_bottom(format!(
        " t {:.3}…{:.3} s  {} ",
        xb[0],
        xb[1],
        range_label("Y", yb)
    ));
    frame.render_widget(
        plot(block, &run.y_history_um, xb, yb, Color::Green, true),
        area,
    );
}

fn draw_spectrum(frame: &mut Frame, app: &App, area: Rect) {
    let title = " Spectrum of Y ";
    let Some(run) = app.run.as_ref().filter(|r| !r.spectrum_um.is_empty()) else {
        return empty_panel(frame, app, title, area);
    };
    let f_max = run.spectrum_um.last().map(|p| p.0).unwrap_or(1.0).max(1e-9);
    let a_max = run
        .spectrum_um
        .iter()
        .map(|p| p.1)
        .fold(0.0, f64::max)
        .max(1e-9);
    let block = Block::bordered()
        .title(title)
        .title_bottom(format!(" 0…{f_max:.0} Hz  peak {a_max:.3} µm "));
    // The strongest labelled lines are named on the plot; the rest are in the list.
    let labels: Vec<(f64, f64, String)> = run
        .peaks
        .iter()
        .filter(|p| p.freq_hz <= f_max)
        .filter_map(|p| p.label.clone().map(|l| (p.freq_hz, p.amplitude_um, l)))
        .take(3)
        .collect();
    let spectrum = &run.spectrum_um;
    let canvas = Canvas::default()
        .block(block)
        .marker(Marker::Braille)
        .x_bounds([0.0, f_max])
        .y_bounds([0.0, a_max * 1.25])
        .paint(move |ctx| {
            for &(f, a) in spectrum {
                ctx.draw(&CanvasLine::new(f, 0.0, f, a, Color::Yellow));
            }
            ctx.layer();
            for (f, a, l) in &labels {
                ctx.print(*f, *a * 1.2, Line::from(l.clone()).white().bold());
            }
        });
    frame.render_widget(canvas, area);
}

fn draw_section(frame: &mut Frame, app: &App, area: Rect) {
    let title = " Poincaré (VC) v(u) µm ";
    let Some(run) = app.run.as_ref().filter(|r| !r.section_um.is_empty()) else {
        return empty_panel(frame, app, title, area);
    };
    let (xb, yb) = bounds(&run.section_um);
    let block = Block::bordered()
        .title(title)
        .title_bottom(format!(" {} pts ", run.section_um.len()));
    frame.render_widget(
        plot(block, &run.section_um, xb, yb, Color::Magenta, false),
        area,
    );
}

fn draw_strip(frame: &mut Frame, app: &App, area: Rect) {
    let s = &app.strip;
    let p = &app.params;
    let title = format!(
        " Speed bifurcation {}/{} · Y at VC section, µm · gap {} µm, e {} µm, m {} kg ",
        s.done(),
        s.points.len(),
        fmt_value(p.bearing.gap_um),
        fmt_value(p.rotor.eccentricity_um),
        fmt_value(p.rotor.mass_kg),
    );
    // One layer of points per regime class, coloured as in the status line.
    let mut layers: Vec<(Color, Vec<(f64, f64)>)> = vec![];
    for (rpm, cell) in s.speeds_rpm.iter().zip(&s.points) {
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
    let bottom = Line::from(vec![
        Span::raw(format!(" 0…{} rpm · ", fmt_value(xb[1]))),
        Span::styled(
            format!("cursor {} rpm", fmt_value(cursor)),
            Style::new().yellow(),
        ),
        Span::raw(" ([ ] move, g go) · "),
        Span::styled(
            format!("speed {} rpm ", fmt_value(speed)),
            Style::new().red(),
        ),
    ]);
    let block = Block::bordered().title(title).title_bottom(bottom);
    let canvas = Canvas::default()
        .block(block)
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
        });
    frame.render_widget(canvas, area);
}

fn draw_status(frame: &mut Frame, app: &App, area: Rect) {
    let sep = || Span::raw(" │ ").dark_gray();
    let wide = area.width >= WIDE;
    let mut spans = vec![];
    match &app.run {
        Some(run) => {
            let (text, color) = match run.regime {
                Some(r) => (r.to_string(), regime_color(r)),
                None => ("…".into(), Color::DarkGray),
            };
            spans.push(Span::styled(text, Style::new().fg(color).bold()));
            spans.push(sep());
            spans.push(Span::raw(if run.lyapunov.is_finite() {
                format!("λ {:+.1}/s", run.lyapunov)
            } else {
                "λ –".into()
            }));
            spans.push(sep());
            // "peak" below WIDE so that the key→plot time still fits in 80 columns
            let what = if wide { "dominant" } else { "peak" };
            spans.push(Span::raw(match run.dominant_hz {
                Some(f) => format!("{what} {f:.1} Hz"),
                None => format!("{what} –"),
            }));
        }
        None => spans.push(Span::raw("computing the first run…").dark_gray()),
    }
    if let Some(run) = &app.run {
        spans.push(sep());
        spans.push(Span::raw(if wide {
            format!(
                "{} ({:.0} ms run)",
                run.stats,
                run.compute.as_secs_f64() * 1e3
            )
        } else {
            format!(
                "{} steps {:.0} ms",
                run.stats.accepted_steps,
                run.compute.as_secs_f64() * 1e3
            )
        }));
    }
    if let Some(d) = app.timing.key_to_result {
        spans.push(sep());
        spans.push(Span::raw(format!(
            "key→plot {:.0} ms",
            d.as_secs_f64() * 1e3
        )));
    }
    if let (true, Some(d)) = (wide, app.timing.key_to_draw) {
        spans.push(sep());
        spans.push(Span::raw(format!(
            "key→draw {:.1} ms",
            d.as_secs_f64() * 1e3
        )));
    }
    frame.render_widget(Line::from(spans), area);
}

/// Regular responses in green, quasi-periodic yellow, chaos red (as in the figures'
/// S/U shading); a rotor that left the bearing magenta.
fn regime_color(r: Regime) -> Color {
    match r {
        Regime::Equilibrium | Regime::Periodic { .. } => Color::Green,
        Regime::QuasiPeriodic => Color::Yellow,
        Regime::Chaotic => Color::Red,
        Regime::Escape => Color::Magenta,
    }
}

fn draw_hint(frame: &mut Frame, app: &App, area: Rect) {
    let line = match (&app.message, &app.run_error) {
        (Some(m), _) if m.is_error => Line::from(m.text.clone()).red(),
        (Some(m), _) => Line::from(m.text.clone()).green(),
        (None, Some(e)) => Line::from(format!("run failed: {e}")).red(),
        (None, None) => Line::from(
            "↑↓ select ←→ change ⏎ type m model []g strip ␣ pause s save x csv ? help q quit",
        )
        .dark_gray(),
    };
    frame.render_widget(line, area);
}

fn popup(area: Rect, width: u16, height: u16) -> Rect {
    area.centered(
        Constraint::Length(width.min(area.width)),
        Constraint::Length(height.min(area.height)),
    )
}

fn draw_help(frame: &mut Frame, area: Rect) {
    let lines: Vec<Line> = KEYS
        .iter()
        .map(|(k, what)| {
            Line::from(vec![
                Span::styled(format!(" {k:<11}"), Style::new().bold().yellow()),
                Span::raw(*what),
            ])
        })
        .collect();
    let rect = popup(area, 58, lines.len() as u16 + 2);
    frame.render_widget(Clear, rect);
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(" Keys (any key closes) ")),
        rect,
    );
}

fn draw_input(frame: &mut Frame, app: &App, area: Rect) {
    let Mode::Input(input) = &app.mode else {
        return;
    };
    let title = match input.purpose {
        InputPurpose::Value(i) => {
            let f = fields()[i];
            format!(" {} ({}) ", f.key, range_text(f.key))
        }
        InputPurpose::SavePath => " Save parameters (TOML) to ".into(),
        InputPurpose::ExportPath => " Export the run (CSV, SI) to ".into(),
    };
    let mut lines = vec![Line::from(vec![
        Span::raw("> "),
        Span::raw(input.text.clone()),
        Span::raw("█").slow_blink(),
    ])];
    match &input.error {
        Some(e) => lines.push(Line::from(e.clone()).red()),
        None => lines.push(Line::from("Enter applies · Esc cancels").dark_gray()),
    }
    let rect = popup(area, 70, 6);
    frame.render_widget(Clear, rect);
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(Block::bordered().title(title)),
        rect,
    );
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
    fn ranges_are_short() {
        assert_eq!(range_text("speed_rpm"), "0–1e5 rpm");
        assert_eq!(range_text("mass_kg"), "0.001–1e4 kg");
    }
}
