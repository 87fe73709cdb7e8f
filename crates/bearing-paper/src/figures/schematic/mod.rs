//! Figs. 1 and 2: the bearing drawn from the model's own geometry.
//!
//! The radii are the model's (`r_mean`, `r_ball`, `r_inner`, `r_outer`, eqs. 16-17)
//! at true scale. The displacement of the inner ring and the gap are micrometres on a
//! radius of 25 mm, so both are multiplied by the same factor K (the spec's
//! `exaggeration`, stated in the caption): the figure is the model's geometry for a
//! gap of K c at the displacement K q, where q is the rotor's real position at time
//! `t_s` of a run at `speed_rpm`. Every ball centre R_c, angle θ, θ̃, contact point
//! R_t, deformation and force comes from [`RotorBearing::ball_contacts`]; nothing
//! here re-derives the contact. The drawing kit is [`super::sheet`]; Fig. 2 is in
//! [`contact`].

use super::plot::Area;
use super::render::{self, palette, rich_text, TEXT, TEXT_SMALL};
use super::sheet::{construction, Sheet};
use super::{csv_line, Ctx, Rendered};
use crate::figures::Result;
use bearing_core::config::{ContactModel, Params};
use bearing_core::dynamics::run::Simulation;
use bearing_core::model::{BallContact, RotorBearing};
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;
use serde::Deserialize;
use serde_json::json;

mod contact;
pub use contact::fig02;

/// Canvas of both figures, px.
const SIZE: (u32, u32) = (1300, 700);
/// Baseline of a panel's title below the panel's top edge, px.
const TITLE_Y_PX: i32 = 22;
/// Baseline of the shared note on the scale above the canvas's bottom edge, px.
const NOTE_FROM_BOTTOM_PX: i32 = 16;
/// Fig. 1: band above each bearing kept for the title, px; share of the panel's
/// smaller side the bearing's outer radius spans.
const FIG01_TITLE_BAND_PX: u32 = 60;
const FIG01_FILL: f64 = 0.44;
/// Fig. 1: length of the largest force arrow, px.
const FIG01_FORCE_PX: f64 = 60.0;
/// Fig. 1: (arc, label) radii of the angle marks at I and at O, px.
const FIG01_THETA_AT_I: (f64, f64) = (55.0, 75.0);
const FIG01_THETA_TILDE_AT_O: (f64, f64) = (70.0, 92.0);
/// Arrow heads of the force arrows, px.
const ARROW_HEAD_PX: f64 = 10.0;
/// Fill of a loaded ball, and of the rings' steel.
const LOADED_BALL: RGBColor = RGBColor(190, 205, 230);
const FREE_BALL: RGBColor = RGBColor(235, 235, 235);
const STEEL: RGBColor = RGBColor(215, 215, 215);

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

/// Draw the rings and balls of `model` at displacement `q` (drawn coordinates).
fn draw_bearing(
    sheet: &Sheet,
    model: &RotorBearing,
    q: [f64; 2],
    balls: &[BallContact],
) -> Result<()> {
    let b = &model.bearing;
    let ring = b.r_ball * 0.9;
    let steel = STEEL;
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
            LOADED_BALL
        } else {
            FREE_BALL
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
        sheet.arrow(start, end, &palette::RED, ARROW_HEAD_PX)?;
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

/// A sheet centred in `panel` below a title band of `band_px`, scaled so that a
/// radius `extent` (m) spans `fill` of the panel's smaller side.
fn panel_sheet<'a, 'b>(
    root: &'a Area<'b>,
    panel: &Area,
    extent: f64,
    fill: f64,
    band_px: u32,
) -> Sheet<'a, 'b> {
    let (pw, ph) = panel.dim_in_pixel();
    let (x0, _) = panel.get_base_pixel();
    Sheet {
        root,
        centre: (
            f64::from(x0) + f64::from(pw) / 2.0,
            f64::from(band_px) + (f64::from(ph) - f64::from(band_px)) / 2.0,
        ),
        scale: fill * f64::from(pw.min(ph - band_px)) / (extent * 1e3),
    }
}

/// The radius a bearing drawing must hold: the outer raceway plus a ball.
fn extent(model: &RotorBearing) -> f64 {
    model.bearing.r_outer() + model.bearing.r_ball
}

/// A panel's letter and its title, centred at the top.
fn panel_heading(panel: &Area, letter: char, title: &str) -> Result<()> {
    render::panel_letter(panel, letter)?;
    let (pw, _) = panel.dim_in_pixel();
    rich_text(
        panel,
        title,
        (pw as i32 / 2, TITLE_Y_PX),
        TEXT,
        &palette::BLACK,
        HPos::Center,
    )
}

/// The grey note centred at the bottom of the canvas.
fn scale_note(root: &Area, text: &str) -> Result<()> {
    rich_text(
        root,
        text,
        (SIZE.0 as i32 / 2, SIZE.1 as i32 - NOTE_FROM_BOTTOM_PX),
        TEXT_SMALL,
        &palette::GREY,
        HPos::Center,
    )
}

/// The most loaded ball: it carries Fig. 1's construction lines and angles.
fn most_loaded(balls: &[BallContact]) -> &BallContact {
    balls
        .iter()
        .max_by(|a, b| a.deformation.total_cmp(&b.deformation))
        .expect("a bearing has balls")
}

/// Fig. 1 (a): the contact acts along θ_i, the direction I -> R_c, as if that line
/// passed through O: dashed, the same direction drawn from O.
fn traditional_construction(
    sheet: &Sheet,
    model: &RotorBearing,
    q: [f64; 2],
    ball: &BallContact,
) -> Result<()> {
    sheet.line(q, ball.centre, palette::BLUE.stroke_width(2))?;
    let l = model.bearing.r_mean;
    sheet.dashed(
        [0.0, 0.0],
        [l * ball.theta.cos(), l * ball.theta.sin()],
        palette::BLUE.stroke_width(1),
    )?;
    sheet.dashed(
        q,
        [q[0] + model.bearing.r_inner() * 0.45, q[1]],
        construction(),
    )?;
    sheet.angle_mark(q, FIG01_THETA_AT_I, ball.theta, "θ_i", &palette::BLUE)
}

/// Fig. 1 (b): the contact acts along θ̃_i, from O through R_c to R_t.
fn improved_construction(
    sheet: &Sheet,
    model: &RotorBearing,
    q: [f64; 2],
    ball: &BallContact,
) -> Result<()> {
    let o = [0.0, 0.0];
    sheet.line(o, ball.outer_point, palette::RED.stroke_width(2))?;
    sheet.dashed(q, ball.centre, palette::BLUE.stroke_width(1))?;
    sheet.dashed(o, [model.bearing.r_inner() * 0.45, 0.0], construction())?;
    sheet.angle_mark(
        o,
        FIG01_THETA_TILDE_AT_O,
        ball.theta_tilde,
        "θ\u{303}_i",
        &palette::RED,
    )?;
    sheet.point(ball.outer_point, "R_t", (16, 12), &palette::RED)
}

fn fig01_title(kind: ContactModel) -> &'static str {
    match kind {
        ContactModel::Traditional => "traditional: force along θ_i (O, I, R_c taken collinear)",
        ContactModel::Improved => "improved: force along θ\u{303}_i, the direction O → R_c",
    }
}

/// One panel of Fig. 1: the bearing of `model` at the drawn displacement `q`, its
/// ball forces, and the construction of its contact direction.
fn fig01_panel(
    root: &Area,
    panel: &Area,
    model: &RotorBearing,
    q: [f64; 2],
    balls: &[BallContact],
    letter: char,
) -> Result<()> {
    let sheet = panel_sheet(root, panel, extent(model), FIG01_FILL, FIG01_TITLE_BAND_PX);
    draw_bearing(&sheet, model, q, balls)?;
    draw_forces(&sheet, model, q, balls, FIG01_FORCE_PX)?;
    let ball = most_loaded(balls);
    match model.model {
        ContactModel::Traditional => traditional_construction(&sheet, model, q, ball)?,
        ContactModel::Improved => improved_construction(&sheet, model, q, ball)?,
    }
    sheet.point([0.0, 0.0], "O", (-12, -14), &palette::BLACK)?;
    sheet.point(q, "I", (12, 16), &palette::BLUE)?;
    sheet.point(ball.centre, "R_c", (-6, -18), &palette::BLACK)?;
    panel_heading(panel, letter, fig01_title(model.model))
}

/// Fig. 1: (a) the traditional model, O, I and the contact collinear along θ_i from
/// I; (b) the improved model, each ball's force along θ̃_i from O.
pub fn fig01(ctx: &Ctx) -> Result<Rendered> {
    let s: SchematicSpec = ctx.spec()?;
    let scene = Scene::new(ctx, &s)?;
    let q = scene.q_drawn();
    let mut csv = String::from(CONTACTS_HEADER);
    let svg = render::svg(SIZE, |root| {
        let panels = root.split_evenly((1, 2));
        let kinds = [ContactModel::Traditional, ContactModel::Improved];
        for ((panel, kind), letter) in panels.iter().zip(kinds).zip(['a', 'b']) {
            let model = scene.exaggerated(kind)?;
            let balls = model.ball_contacts(scene.t, q);
            contacts_csv(&mut csv, &letter.to_string(), &model, q, &balls);
            fig01_panel(root, panel, &model, q, &balls, letter)?;
        }
        scale_note(
            root,
            &format!(
                "displacement and gap ×{} (radii to scale); arrows: ball forces on the inner ring",
                s.exaggeration
            ),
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
