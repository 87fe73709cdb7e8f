//! Fig. 2: the contact of one ball in the improved model: (a) the whole bearing
//! with that ball's construction (O, I, R_c, R_t; θ_i about I, θ̃_i about O), (b) the
//! contact enlarged, with the key to eqs. 18-23.

use super::{
    contacts_csv, draw_bearing, extent, panel_heading, panel_sheet, scale_note, scene_provenance,
    Scene, SchematicSpec, CONTACTS_HEADER, LOADED_BALL, SIZE,
};
use crate::figures::plot::Area;
use crate::figures::render::{self, palette, plot_err, rich_text, TEXT_SMALL};
use crate::figures::sheet::{construction, signed, Sheet};
use crate::figures::{Ctx, Rendered};
use crate::figures::{FigureError, Result};
use bearing_core::config::ContactModel;
use bearing_core::model::{BallContact, RotorBearing};
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;
use serde_json::json;

/// Width of panel (a), px; band above the drawing kept for the title, px; share of
/// the panel's smaller side the bearing's outer radius spans.
const FIG02_LEFT_PX: u32 = 700;
const FIG02_TITLE_BAND_PX: u32 = 40;
const FIG02_FILL: f64 = 0.45;
/// Fig. 2 (a): (arc, label) radii of the angle marks at I and at O, px.
const FIG02_THETA_AT_I: (f64, f64) = (60.0, 80.0);
const FIG02_THETA_TILDE_AT_O: (f64, f64) = (95.0, 118.0);
/// Fig. 2 (b): the window shown is this many ball radii wide, drawn over half the
/// panel's smaller side; the bottom `FIG02_KEY_BAND_PX` px hold the key.
const FIG02_ZOOM_BALL_RADII: f64 = 2.2;
const FIG02_ZOOM_FILL: f64 = 0.5;
const FIG02_KEY_BAND_PX: u32 = 200;
/// Fig. 2 (b): first key line above the bottom edge, line spacing, left indent, px.
const FIG02_KEY_TOP_FROM_BOTTOM_PX: i32 = 150;
const FIG02_KEY_LINE_PX: i32 = 24;
const FIG02_KEY_INDENT_PX: i32 = 30;

/// The ball Fig. 2 singles out: the spec's, or by default the loaded ball whose θ
/// and θ̃ differ most (where the picture shows the difference).
fn fig02_ball(s: &SchematicSpec, balls: &[BallContact]) -> Result<usize> {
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
    if i >= balls.len() {
        return Err(FigureError::SpecValue {
            field: "ball",
            value: i.to_string(),
            why: format!("the bearing has {} balls", balls.len()),
        });
    }
    Ok(i)
}

/// Fig. 2 (a): the whole bearing, one ball's construction: I -> R_c at θ_i (eqs.
/// 18-19), O -> R_c -> R_t at θ̃_i (eqs. 20-22).
fn fig02_whole(
    root: &Area,
    left: &Area,
    model: &RotorBearing,
    q: [f64; 2],
    balls: &[BallContact],
    ball: &BallContact,
) -> Result<()> {
    let sheet = panel_sheet(root, left, extent(model), FIG02_FILL, FIG02_TITLE_BAND_PX);
    draw_bearing(&sheet, model, q, balls)?;
    let o = [0.0, 0.0];
    let reach = model.bearing.r_inner() * 0.5;
    // reference directions (x axis) through O and I
    sheet.dashed(o, [reach, 0.0], construction())?;
    sheet.dashed(q, [q[0] + reach, q[1]], construction())?;
    sheet.line(q, ball.centre, palette::BLUE.stroke_width(2))?;
    sheet.line(o, ball.outer_point, palette::RED.stroke_width(2))?;
    sheet.angle_mark(q, FIG02_THETA_AT_I, ball.theta, "θ_i", &palette::BLUE)?;
    sheet.angle_mark(
        o,
        FIG02_THETA_TILDE_AT_O,
        ball.theta_tilde,
        "θ\u{303}_i",
        &palette::RED,
    )?;
    sheet.point(o, "O", (-14, -14), &palette::BLACK)?;
    sheet.point(q, "I", (-14, 16), &palette::BLUE)?;
    sheet.point(ball.centre, "R_c", (-26, -4), &palette::BLACK)?;
    sheet.point(ball.outer_point, "R_t", (22, 8), &palette::RED)?;
    panel_heading(left, 'a', "O, I, R_c not collinear")
}

/// Fig. 2 (b): a sheet centred on the ball centre `c`, zoomed to a few ball radii.
fn zoom_sheet<'a, 'b>(root: &'a Area<'b>, right: &Area, r_ball: f64, c: [f64; 2]) -> Sheet<'a, 'b> {
    let (rw, rh) = right.dim_in_pixel();
    let (rx0, _) = right.get_base_pixel();
    let zoom = FIG02_ZOOM_BALL_RADII * r_ball;
    let scale = FIG02_ZOOM_FILL * f64::from(rw.min(rh - FIG02_KEY_BAND_PX)) / (zoom * 1e3);
    Sheet {
        root,
        centre: (
            f64::from(rx0) + f64::from(rw) / 2.0 - scale * c[0] * 1e3,
            f64::from(FIG02_TITLE_BAND_PX)
                + (f64::from(rh) - f64::from(FIG02_KEY_BAND_PX)) / 2.0
                + scale * c[1] * 1e3,
        ),
        scale,
    }
}

/// Fig. 2 (b): the contact enlarged around R_t: the outer raceway's arc, the ball,
/// the ray from O through R_c to R_t, and their labels.
fn fig02_contact(
    root: &Area,
    right: &Area,
    model: &RotorBearing,
    ball: &BallContact,
) -> Result<()> {
    let zsheet = zoom_sheet(root, right, model.bearing.r_ball, ball.centre);
    let tt = signed(ball.theta_tilde);
    // outward unit vector along θ̃ in pixel space (y down)
    let n_px = (tt.cos(), -tt.sin());
    let r_o = model.bearing.r_outer();
    let zoom = FIG02_ZOOM_BALL_RADII * model.bearing.r_ball;
    let span = 1.5 * zoom / r_o;
    let pts: Vec<(i32, i32)> = (0..=120)
        .map(|k| {
            let a = tt - span / 2.0 + span * f64::from(k) / 120.0;
            zsheet.px([r_o * a.cos(), r_o * a.sin()])
        })
        .collect();
    root.draw(&PathElement::new(pts, palette::BLACK.stroke_width(2)))
        .map_err(plot_err)?;
    zsheet.circle(ball.centre, model.bearing.r_ball, LOADED_BALL.filled())?;
    zsheet.circle(
        ball.centre,
        model.bearing.r_ball,
        palette::BLACK.stroke_width(1),
    )?;
    // the ray from O through R_c to R_t, a little beyond
    let along = |k: f64| {
        [
            ball.centre[0] + (ball.outer_point[0] - ball.centre[0]) * k,
            ball.centre[1] + (ball.outer_point[1] - ball.centre[1]) * k,
        ]
    };
    let (back, ext) = (along(-1.2), along(1.5));
    zsheet.line(back, ext, palette::RED.stroke_width(2))?;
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
    zsheet.point(
        [r_o * tt.cos(), r_o * tt.sin()],
        "",
        (0, 0),
        &palette::BLACK,
    )?;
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
    let (pb, off) = (zsheet.px(back), side(0.0, -16.0));
    rich_text(
        root,
        "to O",
        (pb.0 + off.0, pb.1 + off.1),
        TEXT_SMALL,
        &palette::RED,
        HPos::Center,
    )
}

/// Fig. 2 (b)'s key below the drawing: what R_c, θ̃_i, R_t and δ_i are.
fn fig02_key(root: &Area, right: &Area, deformation_true: f64) -> Result<()> {
    let (_, rh) = right.dim_in_pixel();
    let (rx0, _) = right.get_base_pixel();
    let key = [
        "R_c: ball centre, I + r_mean (cos θ_i, sin θ_i)  (eqs. 18–19)".to_string(),
        "θ\u{303}_i: angle of R_c about O  (eq. 20)".to_string(),
        "R_t: R_c + r_bearing (cos θ\u{303}_i, sin θ\u{303}_i)  (eqs. 21–22)".to_string(),
        format!(
            "δ_i = |R_t| − r_outer(c) = {:.3} µm at the true displacement  (eq. 23)",
            deformation_true * 1e6
        ),
    ];
    for (k, line) in key.iter().enumerate() {
        rich_text(
            root,
            line,
            (
                rx0 + FIG02_KEY_INDENT_PX,
                rh as i32 - FIG02_KEY_TOP_FROM_BOTTOM_PX + FIG02_KEY_LINE_PX * k as i32,
            ),
            TEXT_SMALL,
            &palette::BLACK,
            HPos::Left,
        )?;
    }
    Ok(())
}

/// Fig. 2: one ball of the improved model: O, I, R_c, R_t; θ_i about I and θ̃_i about
/// O; (b) the contact enlarged, with the deformation δ_i.
pub fn fig02(ctx: &Ctx) -> Result<Rendered> {
    let s: SchematicSpec = ctx.spec()?;
    let scene = Scene::new(ctx, &s)?;
    let q = scene.q_drawn();
    let model = scene.exaggerated(ContactModel::Improved)?;
    let balls = model.ball_contacts(scene.t, q);
    let i = fig02_ball(&s, &balls)?;
    let ball = balls[i];
    let (deformation_true, difference_true) = truth(&scene, i)?;
    let mut csv = String::from(CONTACTS_HEADER);
    contacts_csv(&mut csv, "a", &model, q, &balls);
    let svg = render::svg(SIZE, |root| {
        let (left, right) = root.split_horizontally(FIG02_LEFT_PX);
        fig02_whole(root, &left, &model, q, &balls, &ball)?;
        fig02_contact(root, &right, &model, &ball)?;
        fig02_key(root, &right, deformation_true)?;
        panel_heading(&right, 'b', "the contact enlarged")?;
        scale_note(
            root,
            &format!(
                "displacement and gap ×{} (radii to scale); θ_i − θ\u{303}_i = {:.1}° as drawn, {:.4}° at the true displacement",
                s.exaggeration,
                (signed(ball.theta) - signed(ball.theta_tilde)).to_degrees(),
                difference_true.to_degrees()
            ),
        )
    })?;
    let mut provenance = scene_provenance(&scene, &s);
    provenance.insert("ball".into(), json!(i));
    provenance.insert(
        "theta_minus_theta_tilde_deg_true".into(),
        json!(difference_true.to_degrees()),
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

/// Ball `i` at the rotor's true displacement and gap: δ_i (m) and θ_i − θ̃_i (rad).
fn truth(scene: &Scene, i: usize) -> Result<(f64, f64)> {
    let model = RotorBearing::from_params(&scene.params.set("model", "improved")?);
    let b = model.ball_contacts(scene.t, scene.q)[i];
    Ok((b.deformation, signed(b.theta - b.theta_tilde)))
}
