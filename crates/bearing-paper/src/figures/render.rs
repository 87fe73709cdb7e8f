//! Drawing and rasterising: the one embedded font, the SVG canvas, rasterisation with
//! resvg, and the small pieces every figure shares (panel letters, text with
//! subscripts, de-duplicated scatter dots, S/U shading, the palette).
//!
//! One font, DejaVu Sans, is compiled in. plotters measures text with it (ab_glyph,
//! registered as `sans-serif`), and resvg renders the SVG's `<text>` with a font
//! database that holds only it, so a figure looks the same on every machine and the
//! golden images do not depend on the fonts installed.

pub(crate) use super::error::plot_err;
use super::{FigureError, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::sync::{Arc, Once, OnceLock};

/// DejaVu Sans (license in `assets/DejaVuSans-LICENSE.txt`).
pub static DEJAVU_SANS: &[u8] = include_bytes!("../../../../assets/DejaVuSans.ttf");

/// The family name every figure asks for; mapped to [`DEJAVU_SANS`] on both sides.
pub(crate) const FONT: &str = "sans-serif";

/// Text sizes in px (plotters sizes; the SVG gets them divided by 1.24).
pub(crate) const TEXT: f64 = 17.0;
pub(crate) const TEXT_SMALL: f64 = 14.0;
pub(crate) const TEXT_PANEL: f64 = 19.0;

/// Register the embedded font with plotters for every style we use. Idempotent.
pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        for style in [FontStyle::Normal, FontStyle::Bold, FontStyle::Italic] {
            if plotters::style::register_font(FONT, style, DEJAVU_SANS).is_err() {
                panic!("the embedded DejaVu Sans is a valid font");
            }
        }
    });
}

/// Colours: Okabe-Ito, distinguishable in colour-blind vision and in greyscale order.
pub mod palette {
    use plotters::style::RGBColor;
    pub(crate) const BLACK: RGBColor = RGBColor(0, 0, 0);
    pub(crate) const BLUE: RGBColor = RGBColor(0, 114, 178);
    pub(crate) const RED: RGBColor = RGBColor(213, 94, 0);
    pub(crate) const GREEN: RGBColor = RGBColor(0, 158, 115);
    pub(crate) const ORANGE: RGBColor = RGBColor(230, 159, 0);
    pub(crate) const SKY: RGBColor = RGBColor(86, 180, 233);
    pub(crate) const PURPLE: RGBColor = RGBColor(204, 121, 167);
    pub(crate) const GREY: RGBColor = RGBColor(120, 120, 120);
    pub(crate) const LIGHT_GREY: RGBColor = RGBColor(200, 200, 200);
    /// Background of stable (S) regions.
    pub(crate) const STABLE_BG: RGBColor = RGBColor(222, 238, 250);
    /// Background of unstable (U) regions.
    pub(crate) const UNSTABLE_BG: RGBColor = RGBColor(252, 226, 214);
}

/// Draw into an SVG of `size` px and return its text. The canvas is filled white
/// first; nothing time- or machine-dependent goes in.
pub fn svg<F>(size: (u32, u32), draw: F) -> Result<String>
where
    F: FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<()>,
{
    register_font();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        draw(&root)?;
        root.present().map_err(plot_err)?;
    }
    Ok(out)
}

pub fn font(size: f64) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

fn font_desc(size: f64, style: FontStyle) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT), size, style)
}

/// The axis-label style all charts use.
pub(crate) fn label_font() -> TextStyle<'static> {
    font(TEXT)
}

pub(crate) fn tick_font() -> TextStyle<'static> {
    font(TEXT_SMALL)
}

/// A panel letter "(a)" in the top-left corner of `area`.
pub(crate) fn panel_letter<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    letter: char,
) -> Result<()> {
    area.draw_text(&format!("({letter})"), &font(TEXT_PANEL), (6, 4))
        .map_err(plot_err)
}

/// One run of text, normal or lowered and smaller.
#[derive(Debug, Clone, PartialEq)]
enum Run {
    Normal(String),
    Sub(String),
    Sup(String),
}

/// Split a label with a tiny markup into runs: `_x` or `_{xy}` is a subscript, `^x` or
/// `^{xy}` a superscript; a bare `_`/`^` takes the following letters and digits.
fn runs(text: &str) -> Vec<Run> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '_' || c == '^' {
            if !cur.is_empty() {
                out.push(Run::Normal(std::mem::take(&mut cur)));
            }
            let mut s = String::new();
            if chars.peek() == Some(&'{') {
                chars.next();
                for d in chars.by_ref() {
                    if d == '}' {
                        break;
                    }
                    s.push(d);
                }
            } else {
                while let Some(&d) = chars.peek() {
                    if d.is_alphanumeric() {
                        s.push(d);
                        chars.next();
                    } else {
                        break;
                    }
                }
            }
            out.push(if c == '_' { Run::Sub(s) } else { Run::Sup(s) });
        } else {
            cur.push(c);
        }
    }
    if !cur.is_empty() {
        out.push(Run::Normal(cur));
    }
    out
}

/// plotters measures text with ab_glyph at a scale where `size` px is the font's
/// ascent minus descent (DejaVu Sans: 1901 + 483 = 2384 units), but writes the SVG
/// with `font-size = size / 1.24` (one em = 2048 units). Widths as rendered are
/// therefore the measured ones times 2384 / (1.24 · 2048).
const SVG_WIDTH_OVER_MEASURED: f64 = 2384.0 / (1.24 * 2048.0);

fn text_width(text: &str, size: f64) -> i32 {
    font_desc(size, FontStyle::Normal)
        .box_size(text)
        .map(|(w, _)| (f64::from(w) * SVG_WIDTH_OVER_MEASURED).round() as i32)
        .unwrap_or(0)
}

/// SVG collapses runs of spaces inside a `<text>`: spaces inside a run are written
/// as no-break spaces, so that two stay two.
fn keep_spaces(s: &str) -> String {
    s.replace(' ', "\u{a0}")
}

/// Draw one run at `x`: its text without leading or trailing spaces, shifted right by
/// the width of the leading ones. Renderers strip a `<text>`'s leading and trailing
/// white space, and librsvg counts the no-break space as white space, so a space
/// next to a subscript ("R_c taken") must be a position, never a character.
fn draw_run<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    run: &str,
    style: &TextStyle,
    size: f64,
    (x, y): (i32, i32),
) -> Result<()> {
    let body = run.trim_matches(' ');
    if body.is_empty() {
        return Ok(());
    }
    let lead = run.len() - run.trim_start_matches(' ').len();
    let dx = if lead > 0 {
        text_width(&run[..lead], size)
    } else {
        0
    };
    area.draw_text(&keep_spaces(body), style, (x + dx, y))
        .map_err(plot_err)
}

/// Width in px of a label with sub/superscripts at `size`.
pub(crate) fn rich_width(text: &str, size: f64) -> i32 {
    runs(text)
        .iter()
        .map(|r| match r {
            Run::Normal(s) => text_width(s, size),
            Run::Sub(s) | Run::Sup(s) => text_width(s, size * 0.72),
        })
        .sum()
}

/// Draw a label with sub/superscripts (see [`runs`]) at pixel `pos` of `area`,
/// anchored horizontally by `h` and vertically centred.
pub(crate) fn rich_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    pos: (i32, i32),
    size: f64,
    color: &RGBColor,
    h: HPos,
) -> Result<()> {
    let total = rich_width(text, size);
    let mut x = match h {
        HPos::Left => pos.0,
        HPos::Center => pos.0 - total / 2,
        HPos::Right => pos.0 - total,
    };
    let base = font(size)
        .color(color)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let small = font(size * 0.72)
        .color(color)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let lower = (size * 0.28) as i32;
    let upper = (size * 0.34) as i32;
    for r in runs(text) {
        match r {
            Run::Normal(s) => {
                draw_run(area, &s, &base, size, (x, pos.1))?;
                x += text_width(&s, size);
            }
            Run::Sub(s) => {
                draw_run(area, &s, &small, size * 0.72, (x, pos.1 + lower))?;
                x += text_width(&s, size * 0.72);
            }
            Run::Sup(s) => {
                draw_run(area, &s, &small, size * 0.72, (x, pos.1 - upper))?;
                x += text_width(&s, size * 0.72);
            }
        }
    }
    Ok(())
}

/// Points in data space whose pixels coincide add nothing to a scatter plot but size;
/// keep the first of each half-pixel cell, in input order (deterministic).
pub(crate) fn dedupe_pixels(
    points: impl IntoIterator<Item = (f64, f64)>,
    x_range: (f64, f64),
    y_range: (f64, f64),
    plot_px: (u32, u32),
) -> Vec<(f64, f64)> {
    let sx = 2.0 * f64::from(plot_px.0) / (x_range.1 - x_range.0).abs().max(f64::MIN_POSITIVE);
    let sy = 2.0 * f64::from(plot_px.1) / (y_range.1 - y_range.0).abs().max(f64::MIN_POSITIVE);
    let mut seen = std::collections::HashSet::new();
    points
        .into_iter()
        .filter(|&(x, y)| x.is_finite() && y.is_finite())
        .filter(|&(x, y)| {
            let key = (
                ((x - x_range.0) * sx).round() as i64,
                ((y - y_range.0) * sy).round() as i64,
            );
            seen.insert(key)
        })
        .collect()
}

/// Axis range covering `values` with a margin of `pad` of the span on each side; a
/// degenerate range is widened to ±1 around its value.
pub(crate) fn padded_range(values: impl IntoIterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1e-300) {
        let w = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        return (lo - w, hi + w);
    }
    (lo - pad * span, hi + pad * span)
}

/// A contiguous run of parameter values with one stability verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub from: f64,
    pub to: f64,
    pub stable: bool,
}

/// Group the sweep values (sorted increasing) into S/U bands; each band extends half
/// a step beyond its outer points, so neighbouring bands meet midway.
pub fn bands(values_stable: &[(f64, bool)], clamp: (f64, f64)) -> Vec<Band> {
    value_runs(values_stable, clamp)
        .into_iter()
        .map(|(from, to, stable)| Band { from, to, stable })
        .collect()
}

/// Group the sweep values (sorted increasing) into runs of equal keys `(from, to,
/// key)`; each run extends half a step beyond its outer points, so neighbouring runs
/// meet midway, and the outer runs reach `clamp`.
pub(crate) fn value_runs<K: PartialEq + Copy>(
    values: &[(f64, K)],
    clamp: (f64, f64),
) -> Vec<(f64, f64, K)> {
    let mut out: Vec<(f64, f64, K)> = Vec::new();
    let n = values.len();
    for (i, &(v, k)) in values.iter().enumerate() {
        let left = if i == 0 {
            clamp.0
        } else {
            0.5 * (values[i - 1].0 + v)
        };
        let right = if i + 1 == n {
            clamp.1
        } else {
            0.5 * (v + values[i + 1].0)
        };
        match out.last_mut() {
            Some(b) if b.2 == k => b.1 = right,
            _ => out.push((left, right, k)),
        }
    }
    out
}

/// The resvg options: only the embedded font, `sans-serif` mapped to it.
fn usvg_options() -> &'static resvg::usvg::Options<'static> {
    static OPT: OnceLock<resvg::usvg::Options<'static>> = OnceLock::new();
    OPT.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(DEJAVU_SANS.to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        db.set_serif_family("DejaVu Sans");
        db.set_monospace_family("DejaVu Sans");
        resvg::usvg::Options {
            font_family: "DejaVu Sans".to_string(),
            fontdb: Arc::new(db),
            ..Default::default()
        }
    })
}

/// Rasterise an SVG at `scale` (1.0 = one pixel per SVG px) with the embedded font.
/// # Errors
///
/// Text that is not SVG, an SVG of no size at `scale`, or a canvas that cannot
/// be allocated ([`FigureError`]).
///
pub fn rasterize(svg: &str, scale: f32) -> Result<resvg::tiny_skia::Pixmap> {
    let tree = resvg::usvg::Tree::from_str(svg, usvg_options()).map_err(FigureError::ParseSvg)?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or(FigureError::EmptySvg)?;
    let mut pixmap =
        resvg::tiny_skia::Pixmap::new(size.width(), size.height()).ok_or(FigureError::Pixmap)?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}

/// [`rasterize`], encoded as PNG.
/// # Errors
///
/// As [`rasterize`], or a PNG that cannot be encoded.
///
pub fn rasterize_png(svg: &str, scale: f32) -> Result<Vec<u8>> {
    rasterize(svg, scale)?
        .encode_png()
        .map_err(|e| FigureError::EncodePng(Box::new(e)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_splits_subscripts_and_superscripts() {
        assert_eq!(
            runs("f_vc−3f_r"),
            vec![
                Run::Normal("f".into()),
                Run::Sub("vc".into()),
                Run::Normal("−3f".into()),
                Run::Sub("r".into())
            ]
        );
        assert_eq!(
            runs("R_{c} (m^2)"),
            vec![
                Run::Normal("R".into()),
                Run::Sub("c".into()),
                Run::Normal(" (m".into()),
                Run::Sup("2".into()),
                Run::Normal(")".into())
            ]
        );
    }

    /// The `(x, text)` of every `<text>` element of an SVG, in order.
    fn texts(svg: &str) -> Vec<(i32, String)> {
        svg.split("<text ")
            .skip(1)
            .map(|t| {
                let x = t["x=\"".len()..]
                    .split('"')
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap();
                let body = t.split('>').nth(1).unwrap().split('<').next().unwrap();
                (x, body.trim_matches('\n').to_string())
            })
            .collect()
    }

    #[test]
    fn a_space_after_a_subscript_is_a_position_not_a_stripped_character() {
        // "R_c taken": runs "R", sub "c", " taken". Renderers strip white space
        // (librsvg: the no-break space too) at a <text>'s ends, which ate the space;
        // the run must start after it instead, one space's width after the "c".
        let svg = svg((300, 40), |root| {
            rich_text(
                root,
                "R_c taken (O, I)",
                (5, 20),
                TEXT,
                &palette::BLACK,
                HPos::Left,
            )
        })
        .unwrap();
        let t = texts(&svg);
        assert_eq!(t.len(), 3, "{t:?}");
        for (_, body) in &t {
            let ends = [body.chars().next(), body.chars().last()];
            assert!(
                ends.iter().all(|c| !c.is_some_and(char::is_whitespace)),
                "{body:?} starts or ends with white space"
            );
        }
        assert_eq!(t[2].1, "taken\u{a0}(O,\u{a0}I)");
        let after_c = t[1].0 + text_width("c", TEXT * 0.72);
        assert_eq!(t[2].0, after_c + text_width(" ", TEXT));
        assert!(text_width(" ", TEXT) >= 4, "a space is visible");
    }

    #[test]
    fn bands_meet_midway_and_merge_runs() {
        let b = bands(
            &[(0.0, true), (10.0, true), (20.0, false), (30.0, true)],
            (0.0, 30.0),
        );
        assert_eq!(
            b,
            vec![
                Band {
                    from: 0.0,
                    to: 15.0,
                    stable: true
                },
                Band {
                    from: 15.0,
                    to: 25.0,
                    stable: false
                },
                Band {
                    from: 25.0,
                    to: 30.0,
                    stable: true
                },
            ]
        );
    }

    #[test]
    fn coincident_pixels_are_dropped_in_order() {
        let pts = dedupe_pixels(
            [(0.0, 0.0), (0.0001, 0.0), (5.0, 5.0), (f64::NAN, 1.0)],
            (0.0, 10.0),
            (0.0, 10.0),
            (100, 100),
        );
        assert_eq!(pts, vec![(0.0, 0.0), (5.0, 5.0)]);
    }

    #[test]
    fn rasterising_uses_the_embedded_font() {
        // Text renders (some dark pixels) although no system font is loaded.
        let svg = svg((120, 40), |root| {
            root.draw_text("Y (µm) θ", &font(20.0), (5, 5))
                .map_err(plot_err)
        })
        .unwrap();
        let px = rasterize(&svg, 1.0).unwrap();
        let dark = px.pixels().iter().filter(|p| p.red() < 128).count();
        assert!(dark > 50, "{dark} dark pixels");
    }
}
