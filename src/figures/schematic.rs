//! Figs. 1 and 2: the bearing drawn from the model's own geometry.
//!
//! The radii are the model's (`r_mean`, `r_ball`, `r_inner`, `r_outer`, eqs. 16-17)
//! at true scale. The displacement of the inner ring and the gap are micrometres on a
//! radius of 25 mm, so both are multiplied by the same factor K (the spec's
//! `exaggeration`, stated in the caption): the figure is the model's geometry for a
//! gap of K c at the displacement K q, where q is the rotor's real position at time
//! `t_s` of a run at `speed_rpm`. Every ball centre R_c, angle θ, θ̃, contact point
//! R_t, deformation and force comes from [`RotorBearing::ball_contacts`]; nothing
//! here re-derives the contact.

use super::render::{self, palette, plot_err, rich_text, TEXT, TEXT_SMALL};
use super::{csv_line, Ctx, Rendered};
use crate::analysis::run::Simulation;
use crate::config::{ContactModel, Params};
use crate::model::{BallContact, RotorBearing};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;
use serde::Deserialize;
use serde_json::json;
use std::f64::consts::PI;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SchematicSpec {
    /// The run the displacement is taken from.
    speed_rpm: f64,
    /// Time of that run at which the rotor position is read, s.
    t_s: f64,
    /// Factor K on the displacement and the gap.
    exaggeration: f64,
    /// Which ball Fig. 2 singles out (index 0..N-1).
    #[serde(default)]
    ball: Option<usize>,
    #[serde(default)]
    set: Vec<String>,
}

/// The real rotor position at `t_s`, and the model re-built at K times the gap.
struct Scene {
    params: Params,
    /// True position (u, v), m.
    q: [f64; 2],
    t: f64,
    k: f64,
}

impl Scene {
    fn new(ctx: &Ctx, s: &SchematicSpec) -> Result<Scene> {
        let params = ctx
            .params_with(&s.set)?
            .set("speed_rpm", &format!("{}", s.speed_rpm))?;
        let mut sim = Simulation::new(&params);
        let y = sim.advance_to(s.t_s)?;
        Ok(Scene {
            params,
            q: [y[0], y[1]],
            t: s.t_s,
            k: s.exaggeration,
        })
    }

    /// The model at gap K c, for `model`. A drawing construct, not a bearing: K c
    /// may be millimetres, beyond any real clearance, so it is not validated.
    fn exaggerated(&self, model: ContactModel) -> Result<RotorBearing> {
        let mut p = self.params.clone();
        p.bearing.gap_um *= self.k;
        p.operating.model = model;
        Ok(RotorBearing::from_params(&p))
    }

    /// The exaggerated displacement K q, m.
    fn q_drawn(&self) -> [f64; 2] {
        [self.k * self.q[0], self.k * self.q[1]]
    }
}

/// Millimetre coordinates on a square pixel area: y up, origin at `centre`.
struct Sheet<'a, 'b> {
    root: &'a DrawingArea<SVGBackend<'b>, Shift>,
    centre: (f64, f64),
    /// px per mm.
    scale: f64,
}

impl Sheet<'_, '_> {
    fn px(&self, p: [f64; 2]) -> (i32, i32) {
        (
            (self.centre.0 + self.scale * p[0] * 1e3).round() as i32,
            (self.centre.1 - self.scale * p[1] * 1e3).round() as i32,
        )
    }

    fn circle(&self, c: [f64; 2], r: f64, style: ShapeStyle) -> Result<()> {
        let pts: Vec<(i32, i32)> = (0..=240)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / 240.0;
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

    fn line(&self, a: [f64; 2], b: [f64; 2], style: ShapeStyle) -> Result<()> {
        self.root
            .draw(&PathElement::new(vec![self.px(a), self.px(b)], style))
            .map_err(plot_err)
    }

    fn dashed(&self, a: [f64; 2], b: [f64; 2], style: ShapeStyle) -> Result<()> {
        let pts = vec![self.px(a), self.px(b)];
        self.root
            .draw(&DashedPathElement::new(pts, 6, 4, style))
            .map_err(plot_err)
    }

    /// An arrow from `a` to `b` with a head of `head` px.
    fn arrow(&self, a: [f64; 2], b: [f64; 2], color: &RGBColor, head: f64) -> Result<()> {
        let (pa, pb) = (self.px(a), self.px(b));
        let (dx, dy) = ((pb.0 - pa.0) as f64, (pb.1 - pa.1) as f64);
        let l = (dx * dx + dy * dy).sqrt();
        if l < 1.0 {
            return Ok(());
        }
        let (ux, uy) = (dx / l, dy / l);
        let base = (pb.0 as f64 - head * ux, pb.1 as f64 - head * uy);
        let w = 0.45 * head;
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
    fn arc(&self, c: [f64; 2], r_px: f64, a0: f64, a1: f64, style: ShapeStyle) -> Result<()> {
        let (cx, cy) = self.px(c);
        let n = 48;
        let pts: Vec<(i32, i32)> = (0..=n)
            .map(|k| {
                let a = a0 + (a1 - a0) * k as f64 / n as f64;
                (
                    (cx as f64 + r_px * a.cos()).round() as i32,
                    (cy as f64 - r_px * a.sin()).round() as i32,
                )
            })
            .collect();
        self.root
            .draw(&PathElement::new(pts, style))
            .map_err(plot_err)
    }

    /// A point: a filled dot and a label offset by `off` px (x right, y down).
    fn point(&self, p: [f64; 2], label: &str, off: (i32, i32), color: &RGBColor) -> Result<()> {
        let c = self.px(p);
        self.root
            .draw(&Circle::new(c, 4, color.filled()))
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
}

/// Draw the rings and balls of `model` at displacement `q` (drawn coordinates).
fn draw_bearing(
    sheet: &Sheet,
    model: &RotorBearing,
    q: [f64; 2],
    balls: &[BallContact],
) -> Result<()> {
    let b = &model.bearing;
    let ring = b.r_ball * 0.9;
    let steel = RGBColor(215, 215, 215);
    // Outer ring: the annulus from the raceway r_outer(c) outwards (eq. 17).
    sheet.circle([0.0, 0.0], b.r_outer() + ring, steel.filled())?;
    sheet.circle([0.0, 0.0], b.r_outer(), WHITE.filled())?;
    sheet.circle(
        [0.0, 0.0],
        b.r_outer() + ring,
        palette::BLACK.stroke_width(1),
    )?;
    sheet.circle([0.0, 0.0], b.r_outer(), palette::BLACK.stroke_width(1))?;
    // Balls at R_c (eqs. 18-19).
    for ball in balls {
        let fill = if ball.deformation > 0.0 {
            RGBColor(190, 205, 230)
        } else {
            RGBColor(235, 235, 235)
        };
        sheet.circle(ball.centre, b.r_ball, fill.filled())?;
        sheet.circle(ball.centre, b.r_ball, palette::BLACK.stroke_width(1))?;
    }
    // Inner ring about I: the raceway r_inner (eq. 16) and a bore.
    sheet.circle(q, b.r_inner(), steel.filled())?;
    sheet.circle(q, b.r_inner() - ring, WHITE.filled())?;
    sheet.circle(q, b.r_inner(), palette::BLACK.stroke_width(1))?;
    sheet.circle(q, b.r_inner() - ring, palette::BLACK.stroke_width(1))?;
    Ok(())
}

/// The ball forces as arrows on the inner ring at its raceway, scaled so the largest
/// is `max_px` long.
fn draw_forces(
    sheet: &Sheet,
    model: &RotorBearing,
    q: [f64; 2],
    balls: &[BallContact],
    max_px: f64,
) -> Result<()> {
    let fmax = balls
        .iter()
        .map(|b| b.force[0].hypot(b.force[1]))
        .fold(0.0, f64::max);
    if fmax <= 0.0 {
        return Ok(());
    }
    for ball in balls.iter().filter(|b| b.deformation > 0.0) {
        let f = ball.force[0].hypot(ball.force[1]);
        let dir = [ball.force[0] / f, ball.force[1] / f];
        // from the inner raceway point under the ball, along the force
        let e = [ball.centre[0] - q[0], ball.centre[1] - q[1]];
        let el = e[0].hypot(e[1]);
        let start = [
            q[0] + e[0] / el * model.bearing.r_inner(),
            q[1] + e[1] / el * model.bearing.r_inner(),
        ];
        let l = max_px * (f / fmax).max(0.25) / sheet.scale * 1e-3;
        let end = [start[0] + dir[0] * l, start[1] + dir[1] * l];
        sheet.arrow(start, end, &palette::RED, 10.0)?;
    }
    Ok(())
}

fn contacts_csv(
    out: &mut String,
    panel: &str,
    model: &RotorBearing,
    q: [f64; 2],
    balls: &[BallContact],
) {
    for (i, b) in balls.iter().enumerate() {
        csv_line(
            out,
            &[
                panel.to_string(),
                model.model.name().to_string(),
                i.to_string(),
                format!("{:.6}", q[0] * 1e3),
                format!("{:.6}", q[1] * 1e3),
                format!("{:.6}", b.theta.to_degrees()),
                format!("{:.6}", b.theta_tilde.to_degrees()),
                format!("{:.6}", b.centre[0] * 1e3),
                format!("{:.6}", b.centre[1] * 1e3),
                format!("{:.6}", b.outer_point[0] * 1e3),
                format!("{:.6}", b.outer_point[1] * 1e3),
                format!("{:.6}", b.deformation * 1e3),
                format!("{:.6e}", b.force[0]),
                format!("{:.6e}", b.force[1]),
            ],
        );
    }
}

const CONTACTS_HEADER: &str = "panel,model,ball,I_x_mm,I_y_mm,theta_deg,theta_tilde_deg,Rc_x_mm,Rc_y_mm,Rt_x_mm,Rt_y_mm,deformation_mm,force_x_n,force_y_n\n";

fn scene_provenance(
    scene: &Scene,
    s: &SchematicSpec,
) -> serde_json::Map<String, serde_json::Value> {
    let mut m = serde_json::Map::new();
    m.insert(
        "params".into(),
        serde_json::to_value(&scene.params).unwrap_or_default(),
    );
    m.insert(
        "measured".into(),
        json!({
            "true_displacement_um": [scene.q[0] * 1e6, scene.q[1] * 1e6],
            "exaggeration": s.exaggeration,
            "t_s": scene.t,
        }),
    );
    m
}

/// Fig. 1: (a) the traditional model, O, I and the contact collinear along θ_i from
/// I; (b) the improved model, each ball's force along θ̃_i from O.
pub fn fig01(ctx: &Ctx) -> Result<Rendered> {
    let s: SchematicSpec = ctx.spec()?;
    let scene = Scene::new(ctx, &s)?;
    let q = scene.q_drawn();
    let mut csv = String::from(CONTACTS_HEADER);
    let (w, h) = (1300u32, 700u32);
    let svg = render::svg((w, h), |root| {
        let panels = root.split_evenly((1, 2));
        for (k, (panel, model_kind)) in panels
            .iter()
            .zip([ContactModel::Traditional, ContactModel::Improved])
            .enumerate()
        {
            let model = scene.exaggerated(model_kind)?;
            let balls = model.ball_contacts(scene.t, q);
            contacts_csv(&mut csv, ["a", "b"][k], &model, q, &balls);
            let (pw, ph) = panel.dim_in_pixel();
            let extent = model.bearing.r_outer() + model.bearing.r_ball;
            let scale = 0.44 * (pw.min(ph - 60) as f64) / (extent * 1e3);
            let (x0, _) = panel.get_base_pixel();
            let sheet = Sheet {
                root,
                centre: (x0 as f64 + pw as f64 / 2.0, 60.0 + (ph as f64 - 60.0) / 2.0),
                scale,
            };
            draw_bearing(&sheet, &model, q, &balls)?;
            draw_forces(&sheet, &model, q, &balls, 60.0)?;
            // The most loaded ball carries the construction lines and angles.
            let (imax, ball) = balls
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.deformation.total_cmp(&b.1.deformation))
                .expect("a bearing has balls");
            let o = [0.0, 0.0];
            let grey = palette::GREY.stroke_width(1);
            match model_kind {
                ContactModel::Traditional => {
                    // The contact acts along θ_i, the direction I -> R_c, as if that line
                    // passed through O: dashed, the same direction drawn from O.
                    sheet.line(q, ball.centre, palette::BLUE.stroke_width(2))?;
                    let l = model.bearing.r_mean;
                    sheet.dashed(
                        o,
                        [l * ball.theta.cos(), l * ball.theta.sin()],
                        palette::BLUE.stroke_width(1),
                    )?;
                    sheet.dashed(q, [q[0] + model.bearing.r_inner() * 0.45, q[1]], grey)?;
                    angle_mark(&sheet, q, 55.0, 75.0, ball.theta, "θ_i", &palette::BLUE)?;
                }
                ContactModel::Improved => {
                    sheet.line(o, ball.outer_point, palette::RED.stroke_width(2))?;
                    sheet.dashed(q, ball.centre, palette::BLUE.stroke_width(1))?;
                    sheet.dashed(o, [model.bearing.r_inner() * 0.45, 0.0], grey)?;
                    angle_mark(
                        &sheet,
                        o,
                        70.0,
                        92.0,
                        ball.theta_tilde,
                        "θ\u{303}_i",
                        &palette::RED,
                    )?;
                    sheet.point(ball.outer_point, "R_t", (16, 12), &palette::RED)?;
                }
            }
            sheet.point(o, "O", (-12, -14), &palette::BLACK)?;
            sheet.point(q, "I", (12, 16), &palette::BLUE)?;
            sheet.point(ball.centre, "R_c", (-6, -18), &palette::BLACK)?;
            let _ = imax;
            let title = match model_kind {
                ContactModel::Traditional => {
                    "traditional: force along θ_i (O, I, R_c taken collinear)"
                }
                ContactModel::Improved => "improved: force along θ\u{303}_i, the direction O → R_c",
            };
            render::panel_letter(panel, ['a', 'b'][k])?;
            rich_text(
                panel,
                title,
                (pw as i32 / 2, 22),
                TEXT,
                &palette::BLACK,
                HPos::Center,
            )?;
        }
        // A shared note on the scale.
        rich_text(
            root,
            &format!(
                "displacement and gap ×{} (radii to scale); arrows: ball forces on the inner ring",
                s.exaggeration
            ),
            (w as i32 / 2, h as i32 - 16),
            TEXT_SMALL,
            &palette::GREY,
            HPos::Center,
        )
    })?;
    let mut provenance = scene_provenance(&scene, &s);
    provenance.insert("exaggeration".into(), json!(s.exaggeration));
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "Traditional (a) vs improved (b) contact geometry, drawn from the model's radii \
             at the rotor's real position at t = {} s of a run at {} rpm, with the displacement \
             and the gap exaggerated {}×. Red arrows: the ball forces on the inner ring.",
            s.t_s, s.speed_rpm, s.exaggeration
        ),
        provenance,
    })
}

/// An angle in (-π, π], for arcs drawn the short way from the x axis.
/// An angle from the x axis at `at`: an arc of radius `arc_px` and its label at
/// `label_px` on the bisector.
fn angle_mark(
    sheet: &Sheet,
    at: [f64; 2],
    arc_px: f64,
    label_px: f64,
    angle: f64,
    label: &str,
    colour: &RGBColor,
) -> Result<()> {
    let a = signed(angle);
    sheet.arc(at, arc_px, 0.0, a, colour.stroke_width(2))?;
    let p = sheet.px(at);
    rich_text(
        sheet.root,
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

fn signed(a: f64) -> f64 {
    let a = a.rem_euclid(2.0 * PI);
    if a > PI {
        a - 2.0 * PI
    } else {
        a
    }
}

/// Fig. 2: one ball of the improved model: O, I, R_c, R_t; θ_i about I and θ̃_i about
/// O; (b) the contact enlarged, with the deformation δ_i.
pub fn fig02(ctx: &Ctx) -> Result<Rendered> {
    let s: SchematicSpec = ctx.spec()?;
    let scene = Scene::new(ctx, &s)?;
    let q = scene.q_drawn();
    let model = scene.exaggerated(ContactModel::Improved)?;
    let balls = model.ball_contacts(scene.t, q);
    // By default the loaded ball whose θ and θ̃ differ most: where the picture shows it.
    let i = s.ball.unwrap_or_else(|| {
        balls
            .iter()
            .enumerate()
            .filter(|(_, b)| b.deformation > 0.0)
            .max_by(|a, b| {
                let d = |c: &BallContact| signed(c.theta - c.theta_tilde).abs();
                d(a.1).total_cmp(&d(b.1))
            })
            .map(|(i, _)| i)
            .unwrap_or(0)
    });
    let ball = *balls.get(i).ok_or_else(|| {
        anyhow::anyhow!("spec `ball` = {i}: the bearing has {} balls", balls.len())
    })?;
    let mut csv = String::from(CONTACTS_HEADER);
    contacts_csv(&mut csv, "a", &model, q, &balls);
    let (w, h) = (1300u32, 700u32);
    let svg = render::svg((w, h), |root| {
        let (left, right) = root.split_horizontally(700);
        // (a) the whole bearing, one ball highlighted
        let (pw, ph) = left.dim_in_pixel();
        let extent = model.bearing.r_outer() + model.bearing.r_ball;
        let sheet = Sheet {
            root,
            centre: (pw as f64 / 2.0, 40.0 + (ph as f64 - 40.0) / 2.0),
            scale: 0.45 * (pw.min(ph - 40) as f64) / (extent * 1e3),
        };
        draw_bearing(&sheet, &model, q, &balls)?;
        let o = [0.0, 0.0];
        let grey = palette::GREY.stroke_width(1);
        let reach = model.bearing.r_inner() * 0.5;
        // reference directions (x axis) through O and I
        sheet.dashed(o, [reach, 0.0], grey)?;
        sheet.dashed(q, [q[0] + reach, q[1]], grey)?;
        // I -> R_c at θ_i (eqs. 18-19), O -> R_c -> R_t at θ̃_i (eqs. 20-22)
        sheet.line(q, ball.centre, palette::BLUE.stroke_width(2))?;
        sheet.line(o, ball.outer_point, palette::RED.stroke_width(2))?;
        let (th, tt) = (signed(ball.theta), signed(ball.theta_tilde));
        angle_mark(&sheet, q, 60.0, 80.0, ball.theta, "θ_i", &palette::BLUE)?;
        angle_mark(
            &sheet,
            o,
            95.0,
            118.0,
            ball.theta_tilde,
            "θ\u{303}_i",
            &palette::RED,
        )?;
        sheet.point(o, "O", (-14, -14), &palette::BLACK)?;
        sheet.point(q, "I", (-14, 16), &palette::BLUE)?;
        sheet.point(ball.centre, "R_c", (-26, -4), &palette::BLACK)?;
        sheet.point(ball.outer_point, "R_t", (22, 8), &palette::RED)?;
        render::panel_letter(&left, 'a')?;
        rich_text(
            &left,
            "O, I, R_c not collinear",
            (pw as i32 / 2, 22),
            TEXT,
            &palette::BLACK,
            HPos::Center,
        )?;

        // (b) the contact enlarged around R_t
        let (rw, rh) = right.dim_in_pixel();
        let (rx0, _) = right.get_base_pixel();
        let zoom = 2.2 * model.bearing.r_ball;
        let scale = 0.5 * (rw.min(rh - 200) as f64) / (zoom * 1e3);
        let c = ball.centre;
        let zsheet = Sheet {
            root,
            centre: (
                rx0 as f64 + rw as f64 / 2.0 - scale * c[0] * 1e3,
                40.0 + (rh as f64 - 200.0) / 2.0 + scale * c[1] * 1e3,
            ),
            scale,
        };
        // outward unit vector along θ̃ in pixel space (y down)
        let n_px = (tt.cos(), -tt.sin());
        let r_o = model.bearing.r_outer();
        let span = 1.5 * zoom / r_o;
        let pts: Vec<(i32, i32)> = (0..=120)
            .map(|k| {
                let a = tt - span / 2.0 + span * k as f64 / 120.0;
                zsheet.px([r_o * a.cos(), r_o * a.sin()])
            })
            .collect();
        root.draw(&PathElement::new(pts, palette::BLACK.stroke_width(2)))
            .map_err(plot_err)?;
        zsheet.circle(
            ball.centre,
            model.bearing.r_ball,
            RGBColor(190, 205, 230).filled(),
        )?;
        zsheet.circle(
            ball.centre,
            model.bearing.r_ball,
            palette::BLACK.stroke_width(1),
        )?;
        // the ray from O through R_c to R_t, a little beyond
        let ext = [
            ball.centre[0] + (ball.outer_point[0] - ball.centre[0]) * 1.5,
            ball.centre[1] + (ball.outer_point[1] - ball.centre[1]) * 1.5,
        ];
        let back = [
            ball.centre[0] - (ball.outer_point[0] - ball.centre[0]) * 1.2,
            ball.centre[1] - (ball.outer_point[1] - ball.centre[1]) * 1.2,
        ];
        zsheet.line(back, ext, palette::RED.stroke_width(2))?;
        let on_race = [r_o * tt.cos(), r_o * tt.sin()];
        // tangent in pixel space, for placing labels beside the ray
        let t_px = (-n_px.1, n_px.0);
        let side = |d: f64, o: f64| {
            (
                (d * t_px.0 + o * n_px.0) as i32,
                (d * t_px.1 + o * n_px.1) as i32,
            )
        };
        zsheet.point(ball.centre, "R_c", side(-30.0, 0.0), &palette::BLACK)?;
        zsheet.point(ball.outer_point, "R_t", side(30.0, 14.0), &palette::RED)?;
        zsheet.point(on_race, "", (0, 0), &palette::BLACK)?;
        // the raceway's name at the left end of its arc
        let a_lab = tt - 0.45 * span;
        let pl = zsheet.px([r_o * a_lab.cos(), r_o * a_lab.sin()]);
        rich_text(
            root,
            "outer raceway",
            (pl.0 + (26.0 * n_px.0) as i32, pl.1 + (26.0 * n_px.1) as i32),
            TEXT_SMALL,
            &palette::GREY,
            HPos::Center,
        )?;
        rich_text(
            root,
            "to O",
            (
                zsheet.px(back).0 + side(0.0, -16.0).0,
                zsheet.px(back).1 + side(0.0, -16.0).1,
            ),
            TEXT_SMALL,
            &palette::RED,
            HPos::Center,
        )?;
        // the key, below the drawing
        let key = [
            "R_c: ball centre, I + r_mean (cos θ_i, sin θ_i)  (eqs. 18–19)".to_string(),
            "θ\u{303}_i: angle of R_c about O  (eq. 20)".to_string(),
            "R_t: R_c + r_bearing (cos θ\u{303}_i, sin θ\u{303}_i)  (eqs. 21–22)".to_string(),
            format!(
                "δ_i = |R_t| − r_outer(c) = {:.3} µm at the true displacement  (eq. 23)",
                true_deformation(&scene, i)? * 1e6
            ),
        ];
        for (k, line) in key.iter().enumerate() {
            rich_text(
                root,
                line,
                (rx0 + 30, rh as i32 - 150 + 24 * k as i32),
                TEXT_SMALL,
                &palette::BLACK,
                HPos::Left,
            )?;
        }
        render::panel_letter(&right, 'b')?;
        rich_text(
            &right,
            "the contact enlarged",
            (rw as i32 / 2, 22),
            TEXT,
            &palette::BLACK,
            HPos::Center,
        )?;
        rich_text(
            root,
            &format!(
                "displacement and gap ×{} (radii to scale); θ_i − θ\u{303}_i = {:.1}° as drawn, {:.4}° at the true displacement",
                s.exaggeration,
                (th - tt).to_degrees(),
                true_angle_difference(&scene, i)?.to_degrees()
            ),
            (w as i32 / 2, h as i32 - 16),
            TEXT_SMALL,
            &palette::GREY,
            HPos::Center,
        )
    })?;
    let mut provenance = scene_provenance(&scene, &s);
    provenance.insert("ball".into(), json!(i));
    provenance.insert(
        "theta_minus_theta_tilde_deg_true".into(),
        json!(true_angle_difference(&scene, i)?.to_degrees()),
    );
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "One ball of the improved model (ball {i}): the inner-ring centre I, the ball \
             centre R_c and the outer-ring centre O are not collinear, so θ̃_i (about O) differs \
             from θ_i (about I); (b) the contact point R_t and the deformation δ_i. Displacement and \
             gap exaggerated {}×.",
            s.exaggeration
        ),
        provenance,
    })
}

/// δ_i of ball `i` at the rotor's true displacement and gap, m.
fn true_deformation(scene: &Scene, i: usize) -> Result<f64> {
    let model = RotorBearing::from_params(&scene.params.set("model", "improved")?);
    Ok(model.ball_contacts(scene.t, scene.q)[i].deformation)
}

/// θ_i − θ̃_i of ball `i` at the rotor's true displacement and gap, rad.
fn true_angle_difference(scene: &Scene, i: usize) -> Result<f64> {
    let model = RotorBearing::from_params(&scene.params.set("model", "improved")?);
    let b = model.ball_contacts(scene.t, scene.q)[i];
    Ok(signed(b.theta - b.theta_tilde))
}
