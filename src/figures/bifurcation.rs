//! Figs. 4 and 11-13, the paper's bifurcation diagrams, and three beyond the paper:
//! a speed × gap regime map (fig14), up- and down-sweeps overlaid (fig15), and the
//! traditional vs the improved model (fig16), and fig11 and fig04 with the
//! alternative parameter set of support stiffness 1e5 N/m (fig17, fig18).
//!
//! Every diagram is one [`run_sweep`] (warm-started, parallel over blocks, identical
//! whatever the thread count): for each parameter value the Poincaré values of Y
//! after the transient, once per VC period unless the spec says otherwise, drawn as
//! small dots in µm. The S/U shading comes from the classifier of each point: S
//! (relatively stable) where it is an equilibrium or period-k, U where it is
//! quasi-periodic or chaotic.

use super::plot::{self, Area, Axes};
use super::render::{self, bands, padded_range, palette, rich_text, TEXT_SMALL};
use super::{Ctx, Rendered};
use crate::analysis::classify::Regime;
use crate::analysis::poincare::SectionPeriod;
use crate::analysis::sweep::{
    run_sweep, Direction, PointResult, SweepParameter, SweepResult, SweepSpec,
};
use crate::config::{table, Params};
use anyhow::{ensure, Result};
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;
use serde::Deserialize;
use serde_json::{json, Map, Value};

/// A sweep as `figures/specs.toml` gives it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepToml {
    /// `speed`, `gap`, `eccentricity` or `mass`.
    parameter: String,
    /// In the parameter's unit (rpm, µm, µm, kg).
    from: f64,
    to: f64,
    step: f64,
    /// `up`, `down` or `both`.
    #[serde(default = "up")]
    direction: String,
    /// Transient dropped at each value (after the warm start), s.
    transient_s: f64,
    /// Poincaré samples kept at each value.
    samples: usize,
    #[serde(default = "vc")]
    section: SectionPeriod,
    /// Values per warm-started block (the unit of parallel work).
    block_size: usize,
    #[serde(default)]
    set: Vec<String>,
    /// Mass sweeps: the radial load follows the weight m g.
    #[serde(default)]
    load_follows_weight: bool,
    /// Regime maps (fig14, fig19): the parameter of the second axis (a flat key,
    /// `gap_um` by default) and its values, one speed sweep each.
    #[serde(default = "gap_key")]
    map_key: String,
    #[serde(default)]
    map_values: Vec<f64>,
    /// Reference lines (parameter values) marked on the diagram, e.g. the paper's
    /// regime boundaries.
    #[serde(default)]
    marks: Vec<f64>,
    #[serde(default)]
    marks_label: String,
}

fn up() -> String {
    "up".into()
}
fn gap_key() -> String {
    "gap_um".into()
}

/// Axis label of a regime map's second parameter (a flat key), from the table.
fn map_axis_label(key: &str) -> String {
    table::param(key).map_or_else(|| key.to_string(), |p| p.axis_label())
}
fn vc() -> SectionPeriod {
    SectionPeriod::Vc
}

impl SweepToml {
    fn parameter(&self) -> Result<SweepParameter> {
        self.parameter.parse().map_err(anyhow::Error::msg)
    }

    fn spec(&self) -> Result<SweepSpec> {
        Ok(SweepSpec {
            parameter: self.parameter()?,
            from: self.from,
            to: self.to,
            step: self.step,
            direction: self.direction.parse().map_err(anyhow::Error::msg)?,
            transient_s: self.transient_s,
            samples: self.samples,
            section: self.section,
            block_size: self.block_size,
            load_follows_weight: self.load_follows_weight,
        })
    }
}

/// Axis description of a swept parameter, with its unit, from the table.
fn x_desc(p: SweepParameter) -> String {
    p.param().axis_label()
}

/// (value, Y in µm) for every section sample of the points in `dir` (any if None).
fn scatter(points: &[PointResult], dir: Option<Direction>) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter(|p| dir.is_none_or(|d| p.direction == d))
        .flat_map(|p| p.obs.section_y().map(move |y| (p.value, y * 1e6)))
        .collect()
}

/// Dots of one colour with their legend label (empty: none).
type Layer<'a> = (Vec<(f64, f64)>, RGBColor, &'a str);

/// Bifurcation panel: shading from the classifier (of `shade_from`), dots on top.
#[allow(clippy::too_many_arguments)]
fn diagram(
    root: &Area,
    area: &Area,
    x: (f64, f64),
    xd: &str,
    layers: &[Layer],
    shade_from: Option<&[PointResult]>,
    marks: &[f64],
    marks_label: &str,
    letter: Option<char>,
    y: Option<(f64, f64)>,
) -> Result<usize> {
    let y = y.unwrap_or_else(|| y_range(layers.iter().flat_map(|l| l.0.iter().map(|p| p.1))));
    let axes = Axes {
        x,
        y,
        x_desc: xd.into(),
        y_desc: "Y (µm)".into(),
    };
    let mut chart = plot::chart_with(area, &axes, letter, plot::LEGEND_ROW)?;
    if let Some(points) = shade_from {
        let mut vs: Vec<(f64, bool)> = points
            .iter()
            .map(|p| (p.value, p.obs.regime.is_stable()))
            .collect();
        vs.sort_by(|a, b| a.0.total_cmp(&b.0));
        vs.dedup_by(|a, b| a.0 == b.0);
        plot::shade_bands(root, &mut chart, &bands(&vs, x), y)?;
    }
    for &m in marks {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(m, y.0), (m, y.1)],
                palette::GREY.stroke_width(1),
            )))
            .map_err(render::plot_err)?;
        let (px, py) = chart.backend_coord(&(m, y.0));
        rich_text(
            root,
            &format!("{m}"),
            (px, py - 12),
            TEXT_SMALL,
            &palette::GREY,
            HPos::Center,
        )?;
    }
    // Earlier layers are drawn larger, so a later layer's dots on top of them leave
    // a visible ring where both coincide (up and down sweeps, say).
    let mut n = 0;
    let top = layers.len() as u32;
    for (k, (pts, c, _)) in layers.iter().enumerate() {
        n += plot::dots(&mut chart, pts, &axes, c, top - k as u32)?;
    }
    let mut entries: Vec<(RGBColor, &str)> = layers
        .iter()
        .filter(|l| !l.2.is_empty())
        .map(|l| (l.1, l.2))
        .collect();
    if !marks.is_empty() && !marks_label.is_empty() {
        entries.push((palette::GREY, marks_label));
    }
    if shade_from.is_some() {
        entries.push((palette::STABLE_BG, "S: equilibrium or period-k"));
        entries.push((palette::UNSTABLE_BG, "U: quasi-periodic or chaotic"));
    }
    if !entries.is_empty() {
        plot::legend_row(root, &chart, &entries)?;
    }
    Ok(n)
}

/// The Y axis of a diagram: the data with a small margin.
fn y_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    padded_range(values, 0.04)
}

fn section_name(s: SectionPeriod) -> &'static str {
    match s {
        SectionPeriod::Vc => "VC",
        SectionPeriod::Shaft => "shaft",
        SectionPeriod::Forcing => "forcing",
    }
}

/// A parameter value for text: no more digits than it has.
fn fmt_value(v: f64) -> String {
    format!("{}", (v * 1e6).round() / 1e6)
}

fn sweep(ctx: &Ctx, t: &SweepToml, params: &Params) -> Result<SweepResult> {
    Ok(run_sweep(params, &t.spec()?, ctx.progress_hook())?)
}

fn point_json(points: &[PointResult]) -> Value {
    Value::Array(
        points
            .iter()
            .map(|p| {
                json!({
                    "value": p.value,
                    "direction": p.direction.name(),
                    "regime": p.obs.regime.to_string(),
                    "k01": p.obs.k01,
                    "lyapunov_per_s": p.obs.lyapunov,
                })
            })
            .collect(),
    )
}

/// The values where the classification changes between S and U, for the caption.
fn transitions(points: &[PointResult]) -> Vec<(f64, bool)> {
    let mut v: Vec<&PointResult> = points.iter().collect();
    v.sort_by(|a, b| a.value.total_cmp(&b.value));
    v.windows(2)
        .filter(|w| w[0].obs.regime.is_stable() != w[1].obs.regime.is_stable())
        .map(|w| (0.5 * (w[0].value + w[1].value), w[1].obs.regime.is_stable()))
        .collect()
}

fn describe_transitions(points: &[PointResult], unit: &str) -> String {
    let t = transitions(points);
    if t.is_empty() {
        return "no S/U transition".into();
    }
    t.iter()
        .map(|(v, s)| {
            format!(
                "{} from {} {unit}",
                if *s { "S" } else { "U" },
                fmt_value(*v)
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn base_provenance(params: &Params, result: &SweepResult) -> Map<String, Value> {
    let mut m = Map::new();
    m.insert("params".into(), json!(params));
    m.insert("sweep".into(), result.provenance_json());
    m.insert("points".into(), point_json(&result.points));
    m
}

/// One of the paper's bifurcation diagrams (Figs. 4, 11-13).
fn paper_diagram(ctx: &Ctx, what: &str) -> Result<Rendered> {
    let t: SweepToml = ctx.spec()?;
    let params = ctx.params_with(&t.set)?;
    let result = sweep(ctx, &t, &params)?;
    let p = t.parameter()?;
    let pts = scatter(&result.points, None);
    let x = (t.from.min(t.to), t.from.max(t.to));
    let mut n = 0;
    let svg = render::svg((1100, 620), |root| {
        n = diagram(
            root,
            root,
            x,
            &x_desc(p),
            &[(pts.clone(), palette::BLACK, "")],
            Some(&result.points),
            &t.marks,
            &t.marks_label,
            None,
            None,
        )?;
        Ok(())
    })?;
    let mut prov = base_provenance(&params, &result);
    prov.insert("dots_drawn".into(), json!(n));
    Ok(Rendered {
        svg,
        csv: result.samples_csv(),
        caption: format!(
            "Bifurcation diagram of Y vs {what}: Poincaré values once per {} period after a \
             {} s transient, {} per value, warm-started {}-sweep. Shading from the classifier: {}.",
            section_name(t.section),
            t.transient_s,
            t.samples,
            t.direction,
            describe_transitions(&result.points, p.unit())
        ),
        provenance: prov,
    })
}

pub fn fig04(ctx: &Ctx) -> Result<Rendered> {
    paper_diagram(ctx, "speed")
}
pub fn fig11(ctx: &Ctx) -> Result<Rendered> {
    paper_diagram(ctx, "gap")
}
pub fn fig12(ctx: &Ctx) -> Result<Rendered> {
    paper_diagram(ctx, "eccentricity")
}
pub fn fig13(ctx: &Ctx) -> Result<Rendered> {
    paper_diagram(ctx, "rotor mass")
}
/// fig11 with the alternative parameter set (support stiffness, from the spec's `set`).
pub fn fig17(ctx: &Ctx) -> Result<Rendered> {
    paper_diagram(ctx, "gap, support stiffness 1e5 N/m")
}
/// fig04 with the alternative parameter set.
pub fn fig18(ctx: &Ctx) -> Result<Rendered> {
    paper_diagram(ctx, "speed, support stiffness 1e5 N/m")
}

/// Regime classes and their colours on the map.
fn class_colour(r: &Regime) -> (RGBColor, usize) {
    match r {
        Regime::Equilibrium => (palette::LIGHT_GREY, 0),
        Regime::Periodic { .. } => (palette::SKY, 1),
        Regime::QuasiPeriodic => (palette::ORANGE, 2),
        Regime::Chaotic => (palette::RED, 3),
    }
}

/// Fig. 14: one speed sweep per gap, each point coloured by its class.
pub fn fig14(ctx: &Ctx) -> Result<Rendered> {
    regime_map(ctx)
}

/// Fig. 19: the regime map over speed and damping, the parameter calibrated to the
/// paper's onset of chaos.
pub fn fig19(ctx: &Ctx) -> Result<Rendered> {
    regime_map(ctx)
}

/// A regime map: one speed sweep per value of the spec's `map_key`, each point
/// coloured by its class.
fn regime_map(ctx: &Ctx) -> Result<Rendered> {
    let t: SweepToml = ctx.spec()?;
    ensure!(
        t.parameter == "speed",
        "a regime map sweeps speed (one sweep per entry of map_values)"
    );
    ensure!(!t.map_values.is_empty(), "a regime map needs map_values");
    let key = t.map_key.as_str();
    let base = ctx.params_with(&t.set)?;
    let mut rows = Vec::new();
    for (k, &v) in t.map_values.iter().enumerate() {
        let p = base.set(key, &format!("{v:?}"))?;
        let r = run_sweep(&p, &t.spec()?, &|_, _| {})?;
        ctx.progress(k + 1, t.map_values.len());
        rows.push((v, r));
    }
    let mut csv = format!("{key},speed_rpm,regime,k01,lyapunov_per_s\n");
    for (v, r) in &rows {
        for p in &r.points {
            super::csv_line(
                &mut csv,
                &[
                    format!("{v}"),
                    format!("{}", p.value),
                    p.obs.regime.to_string(),
                    format!("{}", p.obs.k01),
                    format!("{}", p.obs.lyapunov),
                ],
            );
        }
    }
    let values = &t.map_values;
    let half = |v: &[f64], i: usize| -> (f64, f64) {
        let lo = if i == 0 {
            v[0] - 0.5 * (v.get(1).unwrap_or(&(v[0] + 1.0)) - v[0])
        } else {
            0.5 * (v[i - 1] + v[i])
        };
        let hi = if i + 1 == v.len() {
            v[i] + 0.5 * (v[i] - if i > 0 { v[i - 1] } else { v[i] - 1.0 })
        } else {
            0.5 * (v[i] + v[i + 1])
        };
        (lo, hi)
    };
    let y = (half(values, 0).0, half(values, values.len() - 1).1);
    let x = (
        t.from.min(t.to) - 0.5 * t.step,
        t.from.max(t.to) + 0.5 * t.step,
    );
    let mut counts = [0usize; 4];
    let svg = render::svg((1100, 620), |root| {
        let axes = Axes {
            x,
            y,
            x_desc: x_desc(SweepParameter::SPEED),
            y_desc: map_axis_label(key),
        };
        let mut chart = plot::chart_with(root, &axes, None, plot::LEGEND_ROW)?;
        for (gi, (_, r)) in rows.iter().enumerate() {
            let (g0, g1) = half(values, gi);
            let mut pts: Vec<&PointResult> = r.points.iter().collect();
            pts.sort_by(|a, b| a.value.total_cmp(&b.value));
            let vals: Vec<f64> = pts.iter().map(|p| p.value).collect();
            for (k, p) in pts.iter().enumerate() {
                let (s0, s1) = half(&vals, k);
                let (c, class) = class_colour(&p.obs.regime);
                counts[class] += 1;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(s0, g0), (s1, g1)],
                        c.filled(),
                    )))
                    .map_err(render::plot_err)?;
            }
        }
        plot::legend_row(
            root,
            &chart,
            &[
                (palette::LIGHT_GREY, "equilibrium"),
                (palette::SKY, "periodic"),
                (palette::ORANGE, "quasi-periodic"),
                (palette::RED, "chaotic"),
            ],
        )?;
        Ok(())
    })?;
    let mut prov = Map::new();
    prov.insert("params".into(), json!(base));
    prov.insert(
        "sweeps".into(),
        Value::Array(
            rows.iter()
                .map(|(g, r)| json!({ key: g, "sweep": r.provenance_json() }))
                .collect(),
        ),
    );
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "Regime map over speed and {}, each cell classified from its Poincaré section, \
             the 0-1 test and the largest Lyapunov exponent ({} equilibrium, {} periodic, {} \
             quasi-periodic, {} chaotic cells).",
            map_axis_label(key),
            counts[0],
            counts[1],
            counts[2],
            counts[3]
        ),
        provenance: prov,
    })
}

/// Fig. 15: the same speed range swept up and down, warm-started each way.
pub fn fig15(ctx: &Ctx) -> Result<Rendered> {
    let t: SweepToml = ctx.spec()?;
    ensure!(t.direction == "both", "fig15 needs direction = \"both\"");
    let params = ctx.params_with(&t.set)?;
    let result = sweep(ctx, &t, &params)?;
    let p = t.parameter()?;
    let up = scatter(&result.points, Some(Direction::Up));
    let down = scatter(&result.points, Some(Direction::Down));
    let x = (t.from.min(t.to), t.from.max(t.to));
    let svg = render::svg((1100, 620), |root| {
        diagram(
            root,
            root,
            x,
            &x_desc(p),
            &[
                (down.clone(), palette::RED, "sweep down"),
                (up.clone(), palette::BLACK, "sweep up"),
            ],
            None,
            &t.marks,
            &t.marks_label,
            None,
            None,
        )?;
        Ok(())
    })?;
    let differ = {
        let mut by: std::collections::BTreeMap<i64, [Option<bool>; 2]> = Default::default();
        for q in &result.points {
            let k = (q.value * 1e6).round() as i64;
            let slot = if q.direction == Direction::Up { 0 } else { 1 };
            by.entry(k).or_default()[slot] = Some(q.obs.regime.is_stable());
        }
        by.iter()
            .filter(|(_, v)| matches!(v, [Some(a), Some(b)] if a != b))
            .map(|(k, _)| *k as f64 * 1e-6)
            .collect::<Vec<f64>>()
    };
    let mut prov = base_provenance(&params, &result);
    prov.insert(
        "values_where_up_and_down_differ_in_stability".into(),
        json!(differ),
    );
    Ok(Rendered {
        svg,
        csv: result.samples_csv(),
        caption: format!(
            "Hysteresis: Y vs {} swept up (black) and down (orange), each value warm-started from its \
             neighbour. Up and down differ in stability at {} of {} values.",
            p.name(),
            differ.len(),
            result.points.len() / 2
        ),
        provenance: prov,
    })
}

/// Fig. 16: the speed sweep of Fig. 4 with both contact models.
pub fn fig16(ctx: &Ctx) -> Result<Rendered> {
    let t: SweepToml = ctx.spec()?;
    let base = ctx.params_with(&t.set)?;
    let imp_p = base.set("model", "improved")?;
    let trad_p = base.set("model", "traditional")?;
    let imp = sweep(ctx, &t, &imp_p)?;
    let trad = sweep(ctx, &t, &trad_p)?;
    let p = t.parameter()?;
    let x = (t.from.min(t.to), t.from.max(t.to));
    let (pi, pt) = (scatter(&imp.points, None), scatter(&trad.points, None));
    let y = y_range(pi.iter().chain(&pt).map(|p| p.1));
    let svg = render::svg((1100, 1100), |root| {
        let panels = root.split_evenly((2, 1));
        diagram(
            root,
            &panels[0],
            x,
            &x_desc(p),
            &[(pi.clone(), palette::BLACK, "improved")],
            Some(&imp.points),
            &t.marks,
            &t.marks_label,
            Some('a'),
            Some(y),
        )?;
        diagram(
            root,
            &panels[1],
            x,
            &x_desc(p),
            &[(pt.clone(), palette::BLUE, "traditional")],
            Some(&trad.points),
            &t.marks,
            &t.marks_label,
            Some('b'),
            Some(y),
        )?;
        Ok(())
    })?;
    let mut csv = String::from("model,");
    let ic = imp.samples_csv();
    let tc = trad.samples_csv();
    let mut lines_i = ic.lines();
    csv.push_str(lines_i.next().unwrap_or(""));
    csv.push('\n');
    for l in lines_i {
        csv.push_str("improved,");
        csv.push_str(l);
        csv.push('\n');
    }
    for l in tc.lines().skip(1) {
        csv.push_str("traditional,");
        csv.push_str(l);
        csv.push('\n');
    }
    let mut prov = Map::new();
    prov.insert(
        "params".into(),
        json!({"improved": imp_p, "traditional": trad_p}),
    );
    prov.insert(
        "sweeps".into(),
        json!({"improved": imp.provenance_json(), "traditional": trad.provenance_json()}),
    );
    let agree = imp
        .points
        .iter()
        .zip(&trad.points)
        .filter(|(a, b)| a.obs.regime.is_stable() == b.obs.regime.is_stable())
        .count();
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "Y vs speed for (a) the improved and (b) the traditional contact model, same spec as \
             Fig. 4. The S/U verdicts agree at {agree} of {} speeds. Improved: {}. Traditional: {}.",
            imp.points.len(),
            describe_transitions(&imp.points, "rpm"),
            describe_transitions(&trad.points, "rpm")
        ),
        provenance: prov,
    })
}
