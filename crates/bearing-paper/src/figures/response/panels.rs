//! The panels of the single-speed figures: time histories, spectra with labelled
//! peaks, and Poincaré sections, each on one area of the canvas.

use crate::figures::plot::{self, Area, Axes, Line, PeakMark};
use crate::figures::render::{padded_range, palette};
use crate::figures::Result;
use plotters::style::RGBColor;

/// Margin of a time history's Y axis, as a share of the data's span.
const HISTORY_Y_PAD: f64 = 0.08;
/// Head room of a spectrum above its strongest line, for two rows of labels.
const SPECTRUM_HEAD_ROOM: f64 = 1.32;
/// Margin of a section's axes, as a share of the points' span.
const SECTION_PAD: f64 = 0.1;
/// Radius of a section point, px.
const SECTION_DOT_PX: u32 = 2;
/// Room added above the data for each line of a corner note, as a share of the
/// axis span: the note (and a legend beside it) sits above the data, not on it.
const NOTE_ROOM_PER_LINE: f64 = 0.12;

/// The range `y` raised at the top by the room `note` needs.
fn with_note_room(y: (f64, f64), note: &str) -> (f64, f64) {
    let lines = note.lines().count() as f64;
    (y.0, y.1 + lines * NOTE_ROOM_PER_LINE * (y.1 - y.0))
}

/// A solid line, 1 px.
pub fn solid<'s>(points: &'s [(f64, f64)], color: RGBColor, label: Option<&'s str>) -> Line<'s> {
    Line {
        points,
        color,
        dashed: false,
        width: 1,
        label,
    }
}

/// A dashed line, drawn 2 px wide so that a dashed curve over a solid one stays
/// visible.
pub fn dashed<'s>(points: &'s [(f64, f64)], color: RGBColor, label: Option<&'s str>) -> Line<'s> {
    Line {
        points,
        color,
        dashed: true,
        width: 2,
        label,
    }
}

/// A time-history panel: one or more series of Y(t) in µm.
pub fn history(root: &Area, area: &Area, lines: &[Line], letter: char, note: &str) -> Result<()> {
    time_panel(root, area, lines, "Y (µm)", letter, note)
}

/// Lines against t (s), labelled `y_desc`, with an optional note in the corner.
pub(crate) fn time_panel(
    root: &Area,
    area: &Area,
    lines: &[Line],
    y_desc: &str,
    letter: char,
    note: &str,
) -> Result<()> {
    let x = padded_range(lines.iter().flat_map(|l| l.points.iter().map(|p| p.0)), 0.0);
    let y = padded_range(
        lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)),
        HISTORY_Y_PAD,
    );
    let y = with_note_room(y, note);
    let axes = Axes {
        x,
        y,
        x_desc: "t (s)".into(),
        y_desc: y_desc.into(),
    };
    let mut chart = plot::chart(area, &axes, Some(letter))?;
    plot::draw_lines(&mut chart, lines)?;
    if !note.is_empty() {
        plot::corner_note(root, &chart, note)?;
    }
    Ok(())
}

/// A spectrum panel: amplitude (µm) against frequency (Hz) up to `f_max`, peaks
/// labelled.
pub fn spectrum(
    root: &Area,
    area: &Area,
    lines: &[Line],
    peaks: &[PeakMark],
    f_max: f64,
    letter: char,
    note: &str,
) -> Result<()> {
    let top = lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.1))
        .fold(0.0, f64::max)
        .max(1e-9);
    let axes = Axes {
        x: (0.0, f_max),
        y: (0.0, top * SPECTRUM_HEAD_ROOM),
        x_desc: "f (Hz)".into(),
        y_desc: "amplitude of Y (µm)".into(),
    };
    let mut chart = plot::chart(area, &axes, Some(letter))?;
    plot::draw_lines(&mut chart, lines)?;
    let mut avoid = Vec::new();
    if !note.is_empty() {
        avoid.push(plot::corner_note_rect(&chart, note));
    }
    plot::label_peaks(root, &chart, peaks, &palette::RED, &avoid)?;
    if !note.is_empty() {
        plot::corner_note(root, &chart, note)?;
    }
    Ok(())
}

/// A Poincaré panel: the section points (Y in µm, dY/dt in mm/s).
pub fn section(
    root: &Area,
    area: &Area,
    points: &[(f64, f64)],
    letter: char,
    note: &str,
) -> Result<()> {
    let axes = Axes {
        x: padded_range(points.iter().map(|p| p.0), SECTION_PAD),
        y: with_note_room(padded_range(points.iter().map(|p| p.1), SECTION_PAD), note),
        x_desc: "Y (µm)".into(),
        y_desc: "dY/dt (mm/s)".into(),
    };
    let mut chart = plot::chart(area, &axes, Some(letter))?;
    plot::dots(&mut chart, points, &axes, &palette::BLACK, SECTION_DOT_PX)?;
    if !note.is_empty() {
        plot::corner_note(root, &chart, note)?;
    }
    Ok(())
}

/// What [`plot::chart`] takes from an area for labels and margins, px: left and
/// right, top (with a panel letter) and bottom. The orbit needs the plot's own size
/// to give its axes one scale.
const INSET_X_PX: f64 = 76.0 + 8.0 + 22.0;
const INSET_Y_PX: f64 = 30.0 + 6.0 + 52.0;

/// An orbit panel: v against u (µm) at one scale on both axes, with the clearance
/// circle |q| = c/2 (dashed) when given.
pub fn orbit(
    root: &Area,
    area: &Area,
    points: &[(f64, f64)],
    clearance_um: Option<f64>,
    letter: char,
    note: &str,
) -> Result<()> {
    let circle: Vec<(f64, f64)> = clearance_um
        .map(|r| {
            (0..=180)
                .map(|k| {
                    let a = f64::from(k) * std::f64::consts::TAU / 180.0;
                    (r * a.cos(), r * a.sin())
                })
                .collect()
        })
        .unwrap_or_default();
    let all = || points.iter().chain(&circle);
    let x = padded_range(all().map(|p| p.0), SECTION_PAD);
    let y = with_note_room(padded_range(all().map(|p| p.1), SECTION_PAD), note);
    // One µm is as long across as up: widen the axis whose µm per pixel is smaller.
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (
        (f64::from(w) - INSET_X_PX).max(1.0),
        (f64::from(h) - INSET_Y_PX).max(1.0),
    );
    let scale = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let centre = |r: (f64, f64), px: f64| {
        let m = 0.5 * (r.0 + r.1);
        (m - 0.5 * scale * px, m + 0.5 * scale * px)
    };
    let axes = Axes {
        x: centre(x, w),
        y: centre(y, h),
        x_desc: "X (µm)".into(),
        y_desc: "Y (µm)".into(),
    };
    let mut chart = plot::chart(area, &axes, Some(letter))?;
    let label = clearance_um.map(|r| format!("clearance c/2 = {r} µm"));
    let mut lines = vec![solid(points, palette::BLACK, None)];
    if !circle.is_empty() {
        lines.push(dashed(&circle, palette::GREY, label.as_deref()));
    }
    plot::draw_lines(&mut chart, &lines)?;
    if !note.is_empty() {
        plot::corner_note(root, &chart, note)?;
    }
    Ok(())
}
