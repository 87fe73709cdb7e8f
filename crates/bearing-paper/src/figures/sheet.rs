//! The drawing kit of the schematics (Figs. 1-2): a [`Sheet`] maps model
//! coordinates (metres, y up, the outer-ring centre O at the origin) to the pixels of
//! an SVG area and draws the few shapes a bearing drawing needs: circles, lines,
//! dashed lines, arrows, arcs, labelled points and angle marks. It knows no bearing.

use super::render::{palette, plot_err, rich_text, TEXT};
use crate::figures::Result;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;
use std::f64::consts::PI;

/// Segments of a full circle: smooth at the radii drawn (under 300 px).
const CIRCLE_SEGMENTS: usize = 240;
/// Segments of an angle mark's arc (at most a half circle of under 120 px).
const ARC_SEGMENTS: usize = 48;
/// Dash and gap of a dashed line, px.
const DASH_PX: (u32, u32) = (6, 4);
/// Radius of a labelled point's dot, px.
const POINT_RADIUS_PX: i32 = 4;
/// Arrow head: its half-width as a fraction of its length.
const ARROW_HALF_WIDTH: f64 = 0.45;

/// Model coordinates (m) on a pixel area: y up, origin at pixel `centre`.
pub struct Sheet<'a, 'b> {
    pub root: &'a DrawingArea<SVGBackend<'b>, Shift>,
    /// Pixel of the origin.
    pub centre: (f64, f64),
    /// px per mm.
    pub scale: f64,
}

impl Sheet<'_, '_> {
    /// The pixel of the point `p` (m).
    pub fn px(&self, p: [f64; 2]) -> (i32, i32) {
        (
            (self.centre.0 + self.scale * p[0] * 1e3).round() as i32,
            (self.centre.1 - self.scale * p[1] * 1e3).round() as i32,
        )
    }

    /// A circle of radius `r` (m) about `c`, filled or stroked as `style` says.
    pub fn circle(&self, c: [f64; 2], r: f64, style: ShapeStyle) -> Result<()> {
        let pts: Vec<(i32, i32)> = (0..=CIRCLE_SEGMENTS)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / CIRCLE_SEGMENTS as f64;
                self.px([c[0] + r * a.cos(), c[1] + r * a.sin()])
            })
            .collect();
        if style.filled {
            self.root.draw(&Polygon::new(pts, style)).map_err(plot_err)
        } else {
            self.root
                .draw(&PathElement::new(pts, style))
                .map_err(plot_err)
        }
    }

    pub fn line(&self, a: [f64; 2], b: [f64; 2], style: ShapeStyle) -> Result<()> {
        self.root
            .draw(&PathElement::new(vec![self.px(a), self.px(b)], style))
            .map_err(plot_err)
    }

    pub fn dashed(&self, a: [f64; 2], b: [f64; 2], style: ShapeStyle) -> Result<()> {
        let pts = vec![self.px(a), self.px(b)];
        self.root
            .draw(&DashedPathElement::new(pts, DASH_PX.0, DASH_PX.1, style))
            .map_err(plot_err)
    }

    /// An arrow from `a` to `b` with a head of `head` px.
    pub fn arrow(&self, a: [f64; 2], b: [f64; 2], color: &RGBColor, head: f64) -> Result<()> {
        let (pa, pb) = (self.px(a), self.px(b));
        let (dx, dy) = (f64::from(pb.0 - pa.0), f64::from(pb.1 - pa.1));
        let l = (dx * dx + dy * dy).sqrt();
        if l < 1.0 {
            return Ok(());
        }
        let (ux, uy) = (dx / l, dy / l);
        let base = (f64::from(pb.0) - head * ux, f64::from(pb.1) - head * uy);
        let w = ARROW_HALF_WIDTH * head;
        let tri = vec![
            pb,
            (
                (base.0 - w * uy).round() as i32,
                (base.1 + w * ux).round() as i32,
            ),
            (
                (base.0 + w * uy).round() as i32,
                (base.1 - w * ux).round() as i32,
            ),
        ];
        let stem_end = (base.0.round() as i32, base.1.round() as i32);
        self.root
            .draw(&PathElement::new(vec![pa, stem_end], color.stroke_width(2)))
            .map_err(plot_err)?;
        self.root
            .draw(&Polygon::new(tri, color.filled()))
            .map_err(plot_err)
    }

    /// Arc of radius `r_px` px around `c` from angle `a0` to `a1` (rad).
    pub fn arc(&self, c: [f64; 2], r_px: f64, a0: f64, a1: f64, style: ShapeStyle) -> Result<()> {
        let (cx, cy) = self.px(c);
        let pts: Vec<(i32, i32)> = (0..=ARC_SEGMENTS)
            .map(|k| {
                let a = a0 + (a1 - a0) * k as f64 / ARC_SEGMENTS as f64;
                (
                    (f64::from(cx) + r_px * a.cos()).round() as i32,
                    (f64::from(cy) - r_px * a.sin()).round() as i32,
                )
            })
            .collect();
        self.root
            .draw(&PathElement::new(pts, style))
            .map_err(plot_err)
    }

    /// A point: a filled dot and a label offset by `off` px (x right, y down).
    pub fn point(&self, p: [f64; 2], label: &str, off: (i32, i32), color: &RGBColor) -> Result<()> {
        let c = self.px(p);
        self.root
            .draw(&Circle::new(c, POINT_RADIUS_PX, color.filled()))
            .map_err(plot_err)?;
        rich_text(
            self.root,
            label,
            (c.0 + off.0, c.1 + off.1),
            TEXT,
            color,
            HPos::Center,
        )
    }

    /// An angle from the x axis at `at`: an arc of radius `arc_px` drawn the short
    /// way, and its label at `label_px` on the bisector.
    pub(crate) fn angle_mark(
        &self,
        at: [f64; 2],
        (arc_px, label_px): (f64, f64),
        angle: f64,
        label: &str,
        colour: &RGBColor,
    ) -> Result<()> {
        let a = signed(angle);
        self.arc(at, arc_px, 0.0, a, colour.stroke_width(2))?;
        let p = self.px(at);
        rich_text(
            self.root,
            label,
            (
                p.0 + (label_px * (0.5 * a).cos()) as i32,
                p.1 - (label_px * (0.5 * a).sin()) as i32,
            ),
            TEXT,
            colour,
            HPos::Center,
        )
    }
}

/// An angle in (-π, π], for arcs drawn the short way from the x axis.
pub(crate) fn signed(a: f64) -> f64 {
    let a = a.rem_euclid(2.0 * PI);
    if a > PI {
        a - 2.0 * PI
    } else {
        a
    }
}

/// The grey of the construction lines (reference directions).
pub fn construction() -> ShapeStyle {
    palette::GREY.stroke_width(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_angles_take_the_short_way() {
        assert_eq!(signed(0.5), 0.5);
        assert!((signed(1.5 * PI) + 0.5 * PI).abs() < 1e-15);
        assert!((signed(-0.25) + 0.25).abs() < 1e-15);
        assert!((signed(PI) - PI).abs() < 1e-15);
    }
}
