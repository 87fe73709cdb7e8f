//! Figs. 4 and 11-13, the paper's bifurcation diagrams, and four beyond the paper:
//! up- and down-sweeps overlaid (fig15), the traditional vs the improved model
//! (fig16), and fig11 and fig04 with the alternative parameter set of support
//! stiffness 1e5 N/m (fig17, fig18). The regime maps (fig14, fig19, fig24) are in
//! [`regime_map`].
//!
//! Every diagram is one [`run_sweep`] (warm-started, parallel over blocks, identical
//! whatever the thread count): for each parameter value the Poincaré values of Y
//! after the transient, once per VC period unless the spec says otherwise, drawn as
//! small dots in µm. The S/U shading comes from the classifier of each point: S
//! (relatively stable) where it is an equilibrium, period-k or the forced
//! two-frequency response (the rotor following its two forcings), U where it is a
//! torus of its own or chaotic ([`bearing_core::dynamics::classify::Regime::is_stable`]).

mod regime_map;

pub use regime_map::{fig14, fig19, fig24, map_table_svg};

use super::classes::{self, CLASSES};
use super::plot::{self, Area, Axes, Chart};
use super::render::{self, bands, padded_range, palette, rich_text, TEXT_SMALL};
use super::{sections, Ctx, Rendered};
use crate::figures::{FigureError, Result};
use bearing_campaign::report::SweepReport;
use bearing_core::config::Params;
use bearing_core::dynamics::classify::Regime;
use bearing_core::dynamics::lanes::default_lanes;
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{
    run_sweep, Direction, PointResult, SweepParameter, SweepResult, SweepSpec,
};
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;
use serde::Deserialize;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;

/// Canvas of a one-panel diagram, px; Fig. 16 stacks two panels on a square one.
const DIAGRAM_SIZE: (u32, u32) = (1100, 620);
const TWO_PANEL_SIZE: (u32, u32) = (1100, 1100);
/// Margin of a diagram's Y axis, as a share of the data's span.
const Y_PAD: f64 = 0.04;
/// A reference line's value is written this far above the X axis, px.
const MARK_LABEL_RISE_PX: i32 = 12;

/// A sweep figure's spec as `figures/specs.toml` gives it: the sweep itself (the
/// analysis's [`SweepSpec`], its keys at the table's top level) and what the figure
/// adds.
#[derive(Debug, Clone, Deserialize)]
struct SweepToml {
    #[serde(flatten)]
    sweep: SweepSpec,
    /// Overrides of the paper's parameter set, `KEY=VALUE`.
    #[serde(default)]
    set: Vec<String>,
    /// Reference lines (parameter values) marked on the diagram, e.g. the paper's
    /// regime boundaries.
    #[serde(default)]
    marks: Vec<f64>,
    #[serde(default)]
    marks_label: String,
    /// Whatever no field above claimed. `deny_unknown_fields` does not work with
    /// `flatten`, so [`SweepToml::read`] refuses a non-empty one: a misspelt key
    /// is an error, as in every other spec.
    #[serde(flatten)]
    unknown: BTreeMap<String, toml::Value>,
}

impl SweepToml {
    /// The figure's spec, refusing keys that neither the sweep nor the figure knows.
    fn read(ctx: &Ctx) -> Result<SweepToml> {
        let t: SweepToml = ctx.spec()?;
        if !t.unknown.is_empty() {
            return Err(FigureError::UnknownSpecKeys {
                id: ctx.id,
                profile: ctx.profile.name(),
                keys: t.unknown.keys().cloned().collect(),
            });
        }
        Ok(t)
    }

    /// The swept range, low to high, whatever the direction.
    fn x_range(&self) -> (f64, f64) {
        let s = &self.sweep;
        (s.from.min(s.to), s.from.max(s.to))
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

/// What shades a diagram's background, from the class of each value.
#[derive(Debug, Clone, Copy)]
enum Shading<'a> {
    None,
    /// The paper's S and U ([`Regime::is_stable`]).
    Stability(&'a [(f64, Regime)]),
    /// One tint per class ([`classes::CLASSES`]), its code written on top.
    Class(&'a [(f64, Regime)]),
}

/// One bifurcation panel: dot layers over the classifier's shading, with reference
/// lines. The paper's diagrams and `bearing plot` of a user's sweep both draw one.
struct Diagram<'a> {
    x: (f64, f64),
    parameter: SweepParameter,
    layers: &'a [Layer<'a>],
    shading: Shading<'a>,
    /// Reference lines and their legend label.
    marks: &'a [f64],
    marks_label: &'a str,
    letter: Option<char>,
    /// The Y range; by default the dots' with a margin.
    y: Option<(f64, f64)>,
    /// What period-k looks like in this section ("7k dots per value, ..."), when
    /// the section divides the forcing period.
    period_k: Option<String>,
}

impl<'a> Diagram<'a> {
    /// A single-panel diagram of `layers` over the range and marks of `t`.
    fn of(t: &'a SweepToml, params: &Params, layers: &'a [Layer<'a>]) -> Diagram<'a> {
        Diagram {
            period_k: sections::dots_per_period_k(params, t.sweep.section),
            x: t.x_range(),
            parameter: t.sweep.parameter,
            layers,
            shading: Shading::None,
            marks: &t.marks,
            marks_label: &t.marks_label,
            letter: None,
            y: None,
        }
    }

    /// Draw on `area`; returns the number of dots drawn (after de-duplication).
    fn draw(&self, root: &Area, area: &Area) -> Result<usize> {
        let y = self
            .y
            .unwrap_or_else(|| y_range(self.layers.iter().flat_map(|l| l.0.iter().map(|p| p.1))));
        let axes = Axes {
            x: self.x,
            y,
            x_desc: x_desc(self.parameter),
            y_desc: "Y (µm)".into(),
        };
        let legend = self.legend();
        let entries: Vec<(RGBColor, &str)> = legend.iter().map(|(c, l)| (*c, l.as_str())).collect();
        // A legend of classes may need more than one row: the width the chart's
        // plot will have (the area less the Y labels and margins of plot::chart).
        let wrapped = matches!(self.shading, Shading::Class(_));
        let rows = if wrapped {
            plot::legend_rows_needed(&entries, area.dim_in_pixel().0 as i32 - PLOT_INSET_PX)
        } else {
            1
        };
        let mut chart = plot::chart_with(area, &axes, self.letter, rows * plot::LEGEND_ROW)?;
        match self.shading {
            Shading::None => {}
            Shading::Stability(v) => shade(root, &mut chart, v, self.x, y)?,
            Shading::Class(v) => shade_classes(root, &mut chart, v, self.x, y)?,
        }
        for &m in self.marks {
            reference_line(root, &mut chart, m, y)?;
        }
        // Earlier layers are drawn larger, so a later layer's dots on top of them leave
        // a visible ring where both coincide (up and down sweeps, say).
        let mut n = 0;
        let top = self.layers.len() as u32;
        for (k, (pts, c, _)) in self.layers.iter().enumerate() {
            n += plot::dots(&mut chart, pts, &axes, c, top - k as u32)?;
        }
        if wrapped {
            plot::legend_rows(root, &chart, &entries)?;
        } else if !entries.is_empty() {
            plot::legend_row(root, &chart, &entries)?;
        }
        Ok(n)
    }

    /// The legend: labelled layers, the reference lines, the shading.
    fn legend(&self) -> Vec<(RGBColor, String)> {
        let mut entries: Vec<(RGBColor, String)> = self
            .layers
            .iter()
            .filter(|l| !l.2.is_empty())
            .map(|l| (l.1, l.2.to_string()))
            .collect();
        if !self.marks.is_empty() && !self.marks_label.is_empty() {
            entries.push((palette::GREY, self.marks_label.to_string()));
        }
        match self.shading {
            Shading::None => {}
            Shading::Stability(_) => {
                let stable = match &self.period_k {
                    Some(d) => format!("S: equilibrium, period-k ({d}) or forced 2-freq."),
                    None => "S: equilibrium, period-k or forced two-frequency".into(),
                };
                entries.push((palette::STABLE_BG, stable));
                entries.push((palette::UNSTABLE_BG, "U: torus or chaotic".into()));
            }
            Shading::Class(v) => {
                let mut present = [false; CLASSES.len()];
                v.iter()
                    .for_each(|(_, r)| present[classes::index(r)] = true);
                for (i, _) in present.iter().enumerate().filter(|p| *p.1) {
                    let mut label = classes::label(i);
                    if let (Some(d), true) = (&self.period_k, CLASSES[i].code == "Pk") {
                        label = format!("{label} ({d})");
                    }
                    entries.push((classes::tint(i), label));
                }
            }
        }
        entries
    }
}

/// What [`plot::chart`] takes from an area's width for the Y labels and margins, px.
const PLOT_INSET_PX: i32 = 76 + 8 + 22;

/// Each value's class, for the shading.
fn verdicts(points: &[PointResult]) -> Vec<(f64, Regime)> {
    points.iter().map(|p| (p.value, p.obs.regime)).collect()
}

/// S/U bands behind the dots, from each value's verdict.
fn shade(
    root: &Area,
    chart: &mut Chart,
    verdicts: &[(f64, Regime)],
    x: (f64, f64),
    y: (f64, f64),
) -> Result<()> {
    let mut vs: Vec<(f64, bool)> = verdicts.iter().map(|(v, r)| (*v, r.is_stable())).collect();
    vs.sort_by(|a, b| a.0.total_cmp(&b.0));
    vs.dedup_by(|a, b| a.0 == b.0);
    plot::shade_bands(root, chart, &bands(&vs, x), y)
}

/// Class bands behind the dots, each wide enough marked with its code at the top
/// (`P2` where every value of a periodic band has period 2, else `Pk`).
fn shade_classes(
    root: &Area,
    chart: &mut Chart,
    verdicts: &[(f64, Regime)],
    x: (f64, f64),
    y: (f64, f64),
) -> Result<()> {
    let mut vs: Vec<(f64, Regime)> = verdicts.to_vec();
    vs.sort_by(|a, b| a.0.total_cmp(&b.0));
    vs.dedup_by(|a, b| a.0 == b.0);
    let keyed: Vec<(f64, usize)> = vs.iter().map(|(v, r)| (*v, classes::index(r))).collect();
    let runs = render::value_runs(&keyed, x);
    for &(from, to, k) in &runs {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(from, y.0), (to, y.1)],
                classes::tint(k).filled(),
            )))
            .map_err(render::plot_err)?;
    }
    for &(from, to, k) in &runs {
        let inside: Vec<String> = vs
            .iter()
            .filter(|(v, _)| *v >= from && *v <= to)
            .map(|(_, r)| r.short_name())
            .collect();
        let code = match inside.first() {
            Some(c) if inside.iter().all(|d| d == c) => c.clone(),
            _ => CLASSES[k].code.to_string(),
        };
        let (l, top) = chart.backend_coord(&(from, y.1));
        let (r, _) = chart.backend_coord(&(to, y.1));
        if r - l >= render::rich_width(&code, TEXT_SMALL) + 4 {
            rich_text(
                root,
                &code,
                ((l + r) / 2, top + 12),
                TEXT_SMALL,
                &palette::BLACK,
                HPos::Center,
            )?;
        }
    }
    Ok(())
}

/// A grey vertical line at `m` with its value above the X axis.
fn reference_line(root: &Area, chart: &mut Chart, m: f64, y: (f64, f64)) -> Result<()> {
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
        (px, py - MARK_LABEL_RISE_PX),
        TEXT_SMALL,
        &palette::GREY,
        HPos::Center,
    )
}

/// The Y axis of a diagram: the data with a small margin.
fn y_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    padded_range(values, Y_PAD)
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
    Ok(run_sweep(
        params,
        &t.sweep,
        default_lanes(),
        ctx.progress_hook(),
    )?)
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
                    "lyapunov_2_per_s": p.obs.lyapunov_2,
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
    let t = SweepToml::read(ctx)?;
    let params = ctx.params_with(&t.set)?;
    let result = sweep(ctx, &t, &params)?;
    let layers = [(scatter(&result.points, None), palette::BLACK, "")];
    let v = verdicts(&result.points);
    let diagram = Diagram {
        shading: Shading::Stability(&v),
        ..Diagram::of(&t, &params, &layers)
    };
    let mut n = 0;
    let svg = render::svg(DIAGRAM_SIZE, |root| {
        n = diagram.draw(root, root)?;
        Ok(())
    })?;
    let mut prov = base_provenance(&params, &result);
    prov.insert("dots_drawn".into(), json!(n));
    let s = &t.sweep;
    Ok(Rendered {
        svg,
        csv: result.samples_csv(),
        caption: format!(
            "Bifurcation diagram of Y vs {what}: Poincaré values once per {} period after a \
             {} s transient, {} per value, warm-started {}-sweep. Shading from the classifier: {}.",
            section_name(s.section),
            s.transient_s,
            s.samples,
            s.direction.name(),
            describe_transitions(&result.points, s.parameter.unit())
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

/// The values (to 1e-6) where the up- and the down-sweep differ in stability.
fn up_down_differ(points: &[PointResult]) -> Vec<f64> {
    let mut by: BTreeMap<i64, [Option<bool>; 2]> = Default::default();
    for q in points {
        let k = (q.value * 1e6).round() as i64;
        let slot = if q.direction == Direction::Up { 0 } else { 1 };
        by.entry(k).or_default()[slot] = Some(q.obs.regime.is_stable());
    }
    by.iter()
        .filter(|(_, v)| matches!(v, [Some(a), Some(b)] if a != b))
        .map(|(k, _)| *k as f64 * 1e-6)
        .collect()
}

/// Fig. 15: the same speed range swept up and down, warm-started each way.
pub fn fig15(ctx: &Ctx) -> Result<Rendered> {
    let t = SweepToml::read(ctx)?;
    if t.sweep.direction != Direction::Both {
        return Err(FigureError::SpecNeeds {
            id: ctx.id,
            field: "direction",
            needs: "needs direction = \"both\"",
        });
    }
    let params = ctx.params_with(&t.set)?;
    let result = sweep(ctx, &t, &params)?;
    let layers = [
        (
            scatter(&result.points, Some(Direction::Down)),
            palette::RED,
            "sweep down",
        ),
        (
            scatter(&result.points, Some(Direction::Up)),
            palette::BLACK,
            "sweep up",
        ),
    ];
    let svg = render::svg(DIAGRAM_SIZE, |root| {
        Diagram::of(&t, &params, &layers).draw(root, root)?;
        Ok(())
    })?;
    let differ = up_down_differ(&result.points);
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
            t.sweep.parameter.name(),
            differ.len(),
            result.points.len() / 2
        ),
        provenance: prov,
    })
}

/// Both models' samples in one CSV: a `model` column before the sweep's own.
fn two_model_csv(imp: &SweepResult, trad: &SweepResult) -> String {
    let mut csv = String::from("model,");
    let ic = imp.samples_csv();
    let mut lines_i = ic.lines();
    csv.push_str(lines_i.next().unwrap_or(""));
    csv.push('\n');
    for l in lines_i {
        csv.push_str("improved,");
        csv.push_str(l);
        csv.push('\n');
    }
    for l in trad.samples_csv().lines().skip(1) {
        csv.push_str("traditional,");
        csv.push_str(l);
        csv.push('\n');
    }
    csv
}

/// Fig. 16: the speed sweep of Fig. 4 with both contact models.
pub fn fig16(ctx: &Ctx) -> Result<Rendered> {
    let t = SweepToml::read(ctx)?;
    let base = ctx.params_with(&t.set)?;
    let imp_p = base.set("model", "improved")?;
    let trad_p = base.set("model", "traditional")?;
    let imp = sweep(ctx, &t, &imp_p)?;
    let trad = sweep(ctx, &t, &trad_p)?;
    let (pi, pt) = (scatter(&imp.points, None), scatter(&trad.points, None));
    let y = Some(y_range(pi.iter().chain(&pt).map(|p| p.1)));
    let (layers_i, layers_t) = (
        [(pi, palette::BLACK, "improved")],
        [(pt, palette::BLUE, "traditional")],
    );
    let svg = render::svg(TWO_PANEL_SIZE, |root| {
        let panels = root.split_evenly((2, 1));
        let (a, b) = (&verdicts(&imp.points), &verdicts(&trad.points));
        for (panel, (layers, points, letter)) in panels
            .iter()
            .zip([(&layers_i, a, 'a'), (&layers_t, b, 'b')])
        {
            let diagram = Diagram {
                shading: Shading::Stability(points),
                letter: Some(letter),
                y,
                ..Diagram::of(&t, &base, layers)
            };
            diagram.draw(root, panel)?;
        }
        Ok(())
    })?;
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
        csv: two_model_csv(&imp, &trad),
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

/// A sweep read back from the files `bearing sweep` writes, for [`sweep_svg`].
#[derive(Debug, Clone)]
pub struct SweepPicture {
    pub parameter: SweepParameter,
    /// `(value, direction, Y in m)` of every section sample (`--out`).
    pub samples: Vec<(f64, Direction, f64)>,
    /// `(value, direction, class)` of every value (`--table`); empty: no shading.
    pub verdicts: Vec<(f64, Direction, Regime)>,
    /// What period-k looks like in the sweep's section ([`sections::dots_per_period_k`]).
    pub period_k: Option<String>,
}

/// A user's sweep drawn by the code that draws the paper's diagrams ([`Diagram`]):
/// the section samples as dots (up black, down orange when both were swept, as in
/// fig15), the background shaded by class (the up-sweep's when both), the classes
/// present in the legend.
///
/// # Errors
/// A drawing error.
pub fn sweep_svg(p: &SweepPicture) -> Result<String> {
    let dots = |dir: Option<Direction>| -> Vec<(f64, f64)> {
        p.samples
            .iter()
            .filter(|s| dir.is_none_or(|d| s.1 == d))
            .map(|s| (s.0, s.2 * 1e6))
            .collect()
    };
    let has = |d: Direction| p.samples.iter().any(|s| s.1 == d);
    let layers: Vec<Layer> = if has(Direction::Up) && has(Direction::Down) {
        vec![
            (dots(Some(Direction::Down)), palette::RED, "sweep down"),
            (dots(Some(Direction::Up)), palette::BLACK, "sweep up"),
        ]
    } else {
        vec![(dots(None), palette::BLACK, "")]
    };
    let shade_dir = if p.verdicts.iter().any(|v| v.1 == Direction::Up) {
        Direction::Up
    } else {
        Direction::Down
    };
    let verdicts: Vec<(f64, Regime)> = p
        .verdicts
        .iter()
        .filter(|v| v.1 == shade_dir)
        .map(|v| (v.0, v.2))
        .collect();
    let values = p
        .samples
        .iter()
        .map(|s| s.0)
        .chain(verdicts.iter().map(|v| v.0));
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let x = if lo < hi {
        (lo, hi)
    } else {
        render::padded_range([lo], 0.0)
    };
    let diagram = Diagram {
        x,
        parameter: p.parameter,
        layers: &layers,
        shading: if verdicts.is_empty() {
            Shading::None
        } else {
            Shading::Class(&verdicts)
        },
        marks: &[],
        marks_label: "",
        letter: None,
        y: None,
        period_k: p.period_k.clone(),
    };
    render::svg(DIAGRAM_SIZE, |root| {
        diagram.draw(root, root)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::spec::Specs;
    use crate::figures::{chain, Profile};

    const GAP_SWEEP: &str = "[figX]\nparameter = \"gap\"\nfrom = 0.0\nto = 60.0\n\
        step = 0.5\ntransient_s = 0.3\nsamples = 100\nblock_size = 8\n";

    fn read(toml: &str) -> Result<SweepToml> {
        let specs = Specs::parse(toml)?;
        let ctx = Ctx {
            id: "figX",
            profile: Profile::Quick,
            table: specs.merged("figX", Profile::Quick)?,
            params: Params::paper(),
            progress: &|_, _| {},
        };
        SweepToml::read(&ctx)
    }

    #[test]
    fn a_sweep_spec_is_the_analysis_spec_with_its_defaults() {
        let t = read(&format!("{GAP_SWEEP}marks = [40.0]\n")).unwrap();
        assert_eq!(t.sweep.parameter, SweepParameter::GAP);
        assert_eq!((t.sweep.from, t.sweep.to, t.sweep.step), (0.0, 60.0, 0.5));
        assert_eq!(t.sweep.direction, Direction::Up);
        assert_eq!(t.sweep.section, SectionPeriod::Vc);
        assert!(!t.sweep.load_follows_weight);
        assert_eq!(t.marks, vec![40.0]);
    }

    #[test]
    fn a_misspelt_key_or_unknown_value_is_an_error() {
        let e = read(&format!("{GAP_SWEEP}marks_lable = \"x\"\n")).unwrap_err();
        assert!(chain(&e).contains("marks_lable"), "{}", chain(&e));
        let e = read(&GAP_SWEEP.replace("\"gap\"", "\"gapp\"")).unwrap_err();
        assert!(chain(&e).contains("gapp"), "{}", chain(&e));
        let e = read(&format!("{GAP_SWEEP}direction = \"sideways\"\n")).unwrap_err();
        assert!(chain(&e).contains("sideways"), "{}", chain(&e));
        let e = read(&GAP_SWEEP.replace("samples = 100\n", "")).unwrap_err();
        assert!(chain(&e).contains("samples"), "{}", chain(&e));
    }
}
