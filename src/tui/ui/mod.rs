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
//! [`MIN_WIDTH`]×[`MIN_HEIGHT`] only a note asking for a bigger terminal. Text is
//! fitted, never cut ([`fit`]); the plots are in [`plots`].

mod fit;
mod plots;

use super::app::{App, InputPurpose, Mode, KEYS};
use super::fields::{fields, shown_value, trim_number, value_of};
use bearing_core::config::ranges;
use bearing_core::dynamics::classify::Regime;
use ratatui::buffer::Buffer;
use ratatui::layout::{Alignment, Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

pub const MIN_WIDTH: u16 = 60;
pub const MIN_HEIGHT: u16 = 16;
/// Below this many rows the bifurcation strip is hidden.
const STRIP_MIN_HEIGHT: u16 = 22;
/// From this many columns the parameter panel shows every range.
const WIDE: u16 = 120;
/// Rows a long message may take at the bottom (a save names an absolute path).
const MAX_MESSAGE_ROWS: u16 = 3;

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        draw(buf, self, area);
    }
}

fn draw(buf: &mut Buffer, app: &App, area: Rect) {
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        return draw_too_small(buf, area);
    }
    let strip_h: u16 = match area.height {
        h if h >= 36 => 10,
        h if h >= STRIP_MIN_HEIGHT => 6,
        _ => 0,
    };
    let hint_text = hint_text(app);
    let hint_h = (fit::width(&hint_text.0) as u16)
        .div_ceil(area.width.max(1))
        .clamp(1, MAX_MESSAGE_ROWS);
    let [title, body, strip, status, hint] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(6),
        Constraint::Length(strip_h.saturating_sub(hint_h - 1)),
        Constraint::Length(1),
        Constraint::Length(hint_h),
    ])
    .areas(area);
    let wide = area.width >= WIDE;
    let left_w = if wide { 50 } else { 26 };
    let [left, right] =
        Layout::horizontal([Constraint::Length(left_w), Constraint::Min(20)]).areas(body);
    // Every parameter row when there is room; otherwise as many as leave the peak
    // list PEAKS_MIN_H rows, the panel scrolling with the selection.
    let extra = 2 + u16::from(!wide);
    let rows = (fields().len() as u16).min(left.height.saturating_sub(PEAKS_MIN_H + extra).max(1));
    let params_h = rows + extra;
    let [params_area, peaks_area] =
        Layout::vertical([Constraint::Length(params_h), Constraint::Min(0)]).areas(left);
    let [top, bottom] =
        Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(right);
    let [orbit, history] =
        Layout::horizontal([Constraint::Percentage(45), Constraint::Percentage(55)]).areas(top);
    let [spectrum, section] =
        Layout::horizontal([Constraint::Percentage(60), Constraint::Percentage(40)]).areas(bottom);

    draw_title(buf, app, title);
    draw_params(buf, app, params_area, wide);
    if peaks_area.height >= 3 {
        draw_peaks(buf, app, peaks_area);
    }
    plots::draw_orbit(buf, app, orbit);
    plots::draw_history(buf, app, history);
    plots::draw_spectrum(buf, app, spectrum);
    plots::draw_section(buf, app, section);
    if strip.height > 2 {
        plots::draw_strip(buf, app, strip);
    }
    draw_status(buf, app, status);
    let (text, style) = hint_text;
    Paragraph::new(Line::from(text).style(style))
        .wrap(Wrap { trim: true })
        .render(hint, buf);

    match &app.mode {
        Mode::Help => draw_help(buf, area),
        Mode::Input(_) => draw_input(buf, app, area),
        Mode::Confirm(_) => draw_confirm(buf, app, area),
        Mode::Normal => {}
    }
}

fn draw_too_small(buf: &mut Buffer, area: Rect) {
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
    Paragraph::new(text)
        .alignment(Alignment::Center)
        .wrap(Wrap { trim: true })
        .render(inner, buf);
}

/// The title line: f_r and f_vc are those of the parameters on screen (fresh while
/// paused or computing); the `--params` file, elided from the left to fit.
fn draw_title(buf: &mut Buffer, app: &App, area: Rect) {
    let p = &app.params;
    let state = if app.paused {
        Span::styled(" ‖ paused ", Style::new().black().on_yellow())
    } else if app.running() {
        Span::styled(" ● computing ", Style::new().black().on_cyan())
    } else {
        Span::styled(" ● live ", Style::new().black().on_green())
    };
    let (f_r, f_vc) = app.frequencies();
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
        let used: usize = spans.iter().map(Span::width).sum();
        let room = usize::from(area.width).saturating_sub(used + 1);
        let shown = fit::elide_left(&path.display().to_string(), room);
        spans.push(Span::raw(format!(" {shown}")).dark_gray());
    }
    Line::from(spans).render(area, buf);
}

/// `0–1e5 rpm` for the panel; a choice's options, every one of them.
fn range_text(key: &str) -> String {
    range_text_in(key, usize::MAX)
}

/// [`range_text`] in `room` columns where it can be: a choice's options are
/// spaced (`none | outer | inner | ball`) where that fits, else packed
/// (`none|outer|inner|ball`), never cut, so that every option stays visible.
fn range_text_in(key: &str, room: usize) -> String {
    if let Some(f) = fields().iter().find(|f| f.key == key) {
        if let Some(options) = f.options {
            let spaced = options.join(" | ");
            return if fit::width(&spaced) <= room {
                spaced
            } else {
                options.join("|")
            };
        }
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

/// An amplitude with three significant digits of the largest it is shown with
/// (`0.114`, `12.3`, `2.1e-4`): an exponent below 0.01 and from 1e5, so that a
/// small one is never `0`.
pub(crate) fn fmt_amplitude(x: f64) -> String {
    fmt_amplitude_like(x, x)
}

/// `x` with the decimals [`fmt_amplitude`] gives `largest` (a column of a list).
pub(crate) fn fmt_amplitude_like(x: f64, largest: f64) -> String {
    let m = largest.abs();
    if !x.is_finite() {
        "–".into()
    } else if x == 0.0 && m == 0.0 {
        "0".into()
    } else if !(1e-2..1e5).contains(&m) {
        format!("{x:.1e}")
    } else {
        let decimals = (2.0 - m.log10().floor()).max(0.0) as usize;
        format!("{x:.decimals$}")
    }
}

/// A value for a panel: three decimals, an exponent from 1e5.
pub(crate) fn fmt_value(x: f64) -> String {
    if !x.is_finite() {
        "–".into()
    } else if x.abs() >= 1e5 {
        format!("{x:.3e}")
    } else {
        trim_number(&format!("{x:.3}"))
    }
}

fn unit_of(key: &str) -> &'static str {
    ranges::of(key).map(|(_, _, u)| u).unwrap_or("")
}

fn draw_params(buf: &mut Buffer, app: &App, area: Rect, wide: bool) {
    let visible = (area.height.saturating_sub(2 + u16::from(!wide)) as usize).max(1);
    let start = (app.selected + 1).saturating_sub(visible);
    let scrolled = visible < fields().len();
    let mut lines: Vec<Line> = fields()
        .iter()
        .enumerate()
        .skip(start)
        .take(visible)
        .map(|(i, f)| {
            let selected = i == app.selected;
            let mark = if selected { "▸" } else { " " };
            let text = if f.is_choice() {
                format!("{mark}{:<8}{:>15}", f.label, shown_value(&app.params, f))
            } else {
                let value = fmt_value(value_of(&app.params, f.key));
                format!("{mark}{:<8}{value:>9} {:<5}", f.label, unit_of(f.key))
            };
            let room =
                usize::from(area.width.saturating_sub(2)).saturating_sub(fit::width(&text) + 1);
            let mut spans = vec![Span::raw(text)];
            if wide {
                spans.push(Span::raw(format!(" {}", range_text_in(f.key, room))).dark_gray());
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
        let room = usize::from(area.width.saturating_sub(3));
        lines.push(Line::from(format!(" {}", range_text_in(app.field().key, room))).dark_gray());
    }
    let title = if scrolled {
        format!(" Parameters {}/{} ↕ ", app.selected + 1, fields().len())
    } else {
        " Parameters ".to_string()
    };
    let block = Block::bordered().title(title);
    Paragraph::new(lines).block(block).render(area, buf);
}

/// The lines of the spectrum on screen (those inside its frequency range), or of
/// the envelope spectrum, with what the envelope spectrum points to on the bottom
/// border (or, where it does not fit there, on the list's first row).
fn draw_peaks(buf: &mut Buffer, app: &App, area: Rect) {
    let unit = app.variable().unit();
    let what = if app.plot.envelope {
        "Envelope peaks"
    } else {
        "Peaks"
    };
    let titles = [
        format!(" {what} Hz · {unit} "),
        format!(" Peaks Hz · {unit} "),
        format!(" {unit} "),
    ];
    let mut block = Block::bordered().title(fit::title(&titles, area.width));
    let mut lines: Vec<Line> = vec![];
    if let Some(Ok(data)) = app.run.as_ref().map(|r| plots::spectrum_data(app, r)) {
        if let Some(d) = &data.verdict {
            let (bottom, rest) = fit::border(vec![Span::raw(d.clone()).bold()], area.width);
            block = block.title_bottom(bottom);
            lines.extend(rest.into_iter().map(|p| Line::from(p).bold()));
        }
        let largest = data
            .peaks
            .iter()
            .map(|p| p.amplitude_um.abs())
            .fold(0.0, f64::max);
        // Frequency and amplitude are never cut; a label longer than the room
        // between them is given short (`2BPFO` for `2 BPFO = 2 f_vc`), else cut
        // with an ellipsis.
        let room = (area.width as usize).saturating_sub(2 + 7 + 7).max(1);
        lines.extend(data.peaks.iter().map(|p| {
            let full = p.label.as_deref().unwrap_or("·");
            let label = match p.short.as_deref() {
                Some(short) if fit::width(full) > room => fit_label(short, room),
                _ => fit_label(full, room),
            };
            Line::from(vec![
                Span::raw(format!("{:>6.1} ", p.freq_hz)),
                Span::styled(format!("{label:<room$}"), Style::new().yellow()),
                Span::raw(format!(
                    " {:>6}",
                    fmt_amplitude_like(p.amplitude_um, largest)
                )),
            ])
        }));
    }
    Paragraph::new(lines).block(block).render(area, buf);
}

/// Rows the peak list keeps when the parameter panel must scroll (border and three
/// lines).
const PEAKS_MIN_H: u16 = 5;

/// `label` in at most `room` characters: whole, or cut with a trailing ellipsis.
fn fit_label(label: &str, room: usize) -> String {
    if label.chars().count() <= room {
        return label.to_string();
    }
    let kept: String = label.chars().take(room.saturating_sub(1)).collect();
    format!("{kept}…")
}

/// Regime, λ, dominant line, timings and solver statistics; the least important
/// go first when the line is too short.
fn draw_status(buf: &mut Buffer, app: &App, area: Rect) {
    let sep = Span::raw(" │ ").dark_gray();
    let wide = area.width >= WIDE;
    let mut pieces: Vec<(u8, Span<'static>)> = vec![];
    match &app.run {
        Some(run) => {
            let (text, color) = match run.regime {
                Some(r) => (r.to_string(), regime_color(r)),
                None => ("…".into(), Color::DarkGray),
            };
            pieces.push((0, Span::styled(text, Style::new().fg(color).bold())));
            // A period-1 response shows as m points of the VC section: say so.
            if let (Some(m), "vc") = (run.forcing_every, run.section_name) {
                pieces.push((1, Span::raw(format!("VC: {m} pts/forcing period"))));
            }
            pieces.push((
                1,
                Span::raw(
                    match (run.lyapunov.is_finite(), run.lyapunov_2.is_finite()) {
                        (true, true) if wide => {
                            format!("λ1 {:+.1}/s λ2 {:+.1}/s", run.lyapunov, run.lyapunov_2)
                        }
                        (true, _) => format!("λ1 {:+.1}/s", run.lyapunov),
                        _ => "λ –".into(),
                    },
                ),
            ));
            let what = if wide { "dominant" } else { "peak" };
            pieces.push((
                1,
                Span::raw(match run.dominant_hz {
                    Some(f) => format!("{what} {f:.1} Hz"),
                    None => format!("{what} –"),
                }),
            ));
            let stats = if wide {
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
            };
            pieces.push((3, Span::raw(stats)));
        }
        None => pieces.push((0, Span::raw("computing the first run…").dark_gray())),
    }
    if let Some(d) = app.timing.key_to_result {
        pieces.push((
            2,
            Span::raw(format!("key→plot {:.0} ms", d.as_secs_f64() * 1e3)),
        ));
    }
    if let Some(d) = app.timing.key_to_draw {
        pieces.push((
            4,
            Span::raw(format!("key→draw {:.1} ms", d.as_secs_f64() * 1e3)),
        ));
    }
    fit::by_priority(pieces, sep, usize::from(area.width)).render(area, buf);
}

/// Responses that follow the forcing in green (at rest, periodic, forced
/// two-frequency: the figures' S shading), a torus of the rotor's own yellow, chaos
/// red; a rotor that left the bearing magenta.
pub(crate) fn regime_color(r: Regime) -> Color {
    match r {
        Regime::Equilibrium | Regime::Periodic { .. } | Regime::ForcedTwoFrequency => Color::Green,
        Regime::Torus => Color::Yellow,
        Regime::Chaotic => Color::Red,
        Regime::Escape => Color::Magenta,
    }
}

/// The bottom line: the last message (whole, on up to [`MAX_MESSAGE_ROWS`] rows),
/// a failed run, or the keys.
fn hint_text(app: &App) -> (String, Style) {
    match (&app.message, &app.run_error) {
        (Some(m), _) if m.is_error => (m.text.clone(), Style::new().red()),
        (Some(m), _) => (m.text.clone(), Style::new().green()),
        (None, Some(e)) => (format!("run failed: {e}"), Style::new().red()),
        (None, None) => (
            "↑↓ row ←→ set ⏎ type m model v var d dB n env b band []g strip ␣ pause s x ? q".into(),
            Style::new().dark_gray(),
        ),
    }
}

fn popup(area: Rect, width: u16, height: u16) -> Rect {
    area.centered(
        Constraint::Length(width.min(area.width)),
        Constraint::Length(height.min(area.height)),
    )
}

fn draw_help(buf: &mut Buffer, area: Rect) {
    let lines: Vec<Line> = KEYS
        .iter()
        .map(|(k, what)| {
            Line::from(vec![
                Span::styled(format!(" {k:<14}"), Style::new().bold().yellow()),
                Span::raw(*what),
            ])
        })
        .collect();
    let rect = popup(area, 62, lines.len() as u16 + 2);
    Clear.render(rect, buf);
    Paragraph::new(lines)
        .block(Block::bordered().title(" Keys (any key closes) "))
        .render(rect, buf);
}

fn draw_input(buf: &mut Buffer, app: &App, area: Rect) {
    let Mode::Input(input) = &app.mode else {
        return;
    };
    let title = match input.purpose {
        InputPurpose::Value(i) => {
            let f = fields()[i];
            format!(" {} ({}) ", f.key, range_text(f.key))
        }
        InputPurpose::SavePath => " Save parameters (TOML) to ".into(),
        InputPurpose::ExportPath => " Export run, spectrum, Poincaré, strip (CSV) to ".into(),
        InputPurpose::Band => " Envelope band: auto, kurtogram, resonance or LO:HI Hz ".into(),
    };
    // The pre-filled value is shown selected: typing replaces it.
    let text_style = if input.selected {
        Style::new().reversed()
    } else {
        Style::new()
    };
    let mut lines = vec![Line::from(vec![
        Span::raw("> "),
        Span::styled(input.text.clone(), text_style),
        Span::raw("█").slow_blink(),
    ])];
    match &input.error {
        Some(e) => lines.push(Line::from(e.clone()).red()),
        None if input.selected => {
            lines.push(Line::from("type to replace · ← → to edit · Enter · Esc").dark_gray());
        }
        None => lines.push(Line::from("Enter applies · Esc cancels").dark_gray()),
    }
    let rect = popup(area, 70, 6);
    Clear.render(rect, buf);
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(Block::bordered().title(title))
        .render(rect, buf);
}

fn draw_confirm(buf: &mut Buffer, app: &App, area: Rect) {
    let Mode::Confirm(c) = &app.mode else {
        return;
    };
    let mut lines: Vec<Line> = vec![Line::from(if c.existing.len() == 1 {
        "This file exists:".to_string()
    } else {
        format!("These {} files exist:", c.existing.len())
    })];
    lines.extend(
        c.existing
            .iter()
            .map(|p| Line::from(format!("  {}", p.display())).yellow()),
    );
    lines.push(Line::from("y overwrites · any other key goes back").bold());
    let rect = popup(area, 74, lines.len() as u16 + 2);
    Clear.render(rect, buf);
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(Block::bordered().title(" Overwrite? "))
        .render(rect, buf);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_peak_label_is_shortened_never_the_numbers() {
        assert_eq!(fit_label("f_vc", 10), "f_vc");
        assert_eq!(fit_label("2 BPFO = 2 f_vc", 8), "2 BPFO …");
        assert_eq!(fit_label("2 BPFO = 2 f_vc", 8).chars().count(), 8);
    }

    #[test]
    fn ranges_are_short() {
        assert_eq!(range_text("speed_rpm"), "0–1e5 rpm");
        assert_eq!(range_text("mass_kg"), "0.001–1e4 kg");
        assert_eq!(range_text("model"), "traditional | improved");
    }
}
