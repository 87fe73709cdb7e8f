//! Regime maps (fig14: speed × gap, fig19: speed × damping): one warm-started speed
//! sweep per value of a second parameter, each (speed, value) cell coloured by the
//! classifier's verdict.

use super::{SweepToml, DIAGRAM_SIZE};
use crate::analysis::classify::Regime;
use crate::analysis::sweep::{run_sweep, PointResult, SweepParameter, SweepResult};
use crate::config::table;
use crate::config::Params;
use crate::figures::plot::{self, Chart};
use crate::figures::render::{self, palette};
use crate::figures::{csv_line, Ctx, Rendered};
use anyhow::{ensure, Result};
use plotters::prelude::*;
use serde_json::{json, Map, Value};

/// The classes of the map, their colours and legend labels, in count order; the
/// last, an escape from the bearing, is in the legend only when a cell has it.
const CLASSES: [(RGBColor, &str); 5] = [
    (palette::LIGHT_GREY, "equilibrium"),
    (palette::SKY, "periodic"),
    (palette::ORANGE, "quasi-periodic"),
    (palette::RED, "chaotic"),
    (palette::BLACK, "escape"),
];

/// The index of a regime's class in [`CLASSES`].
fn class(r: &Regime) -> usize {
    match r {
        Regime::Equilibrium => 0,
        Regime::Periodic { .. } => 1,
        Regime::QuasiPeriodic => 2,
        Regime::Chaotic => 3,
        Regime::Escape => 4,
    }
}

/// Axis label of a regime map's second parameter.
fn map_axis_label(key: &str) -> String {
    table::param(key).map_or_else(|| key.to_string(), |p| p.axis_label())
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

/// One row of the map: the second parameter's value and the speed sweep at it.
type Row = (f64, SweepResult);

/// The cell of value `v[i]` in a sorted list: from midway to the previous value to
/// midway to the next; the end cells as wide as their neighbours (1 for a single
/// value).
fn cell(v: &[f64], i: usize) -> (f64, f64) {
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
}

/// A regime map: one speed sweep per value of the spec's `map_key`, each point
/// coloured by its class.
fn regime_map(ctx: &Ctx) -> Result<Rendered> {
    let t = SweepToml::read(ctx)?;
    ensure!(
        t.sweep.parameter == SweepParameter::SPEED,
        "a regime map sweeps speed (one sweep per entry of map_values)"
    );
    ensure!(!t.map_values.is_empty(), "a regime map needs map_values");
    let base = ctx.params_with(&t.set)?;
    let rows = sweep_rows(ctx, &t, &base)?;
    let mut counts = [0usize; CLASSES.len()];
    let svg = render::svg(DIAGRAM_SIZE, |root| {
        let axes = map_axes(&t);
        let mut chart = plot::chart_with(root, &axes, None, plot::LEGEND_ROW)?;
        counts = draw_cells(&mut chart, &rows, &t.map_values)?;
        let shown = if counts[4] > 0 { 5 } else { 4 };
        plot::legend_row(root, &chart, &CLASSES[..shown])
    })?;
    let key = t.map_key.as_str();
    Ok(Rendered {
        svg,
        csv: map_csv(key, &rows),
        caption: format!(
            "Regime map over speed and {}, each cell classified from its Poincaré section, \
             the 0-1 test and the largest Lyapunov exponent ({} equilibrium, {} periodic, {} \
             quasi-periodic, {} chaotic cells{}).",
            map_axis_label(key),
            counts[0],
            counts[1],
            counts[2],
            counts[3],
            if counts[4] > 0 {
                format!(", {} escaped from the bearing", counts[4])
            } else {
                String::new()
            }
        ),
        provenance: map_provenance(key, &base, &rows),
    })
}

/// One speed sweep per entry of `map_values`, in order.
fn sweep_rows(ctx: &Ctx, t: &SweepToml, base: &Params) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    for (k, &v) in t.map_values.iter().enumerate() {
        let p = base.set(&t.map_key, &format!("{v:?}"))?;
        let r = run_sweep(&p, &t.sweep, &|_, _| {})?;
        ctx.progress(k + 1, t.map_values.len());
        rows.push((v, r));
    }
    Ok(rows)
}

/// Speed across (half a step beyond the ends), the second parameter up (the cells'
/// outer edges).
fn map_axes(t: &SweepToml) -> plot::Axes {
    let (values, s) = (&t.map_values, &t.sweep);
    plot::Axes {
        x: (
            s.from.min(s.to) - 0.5 * s.step,
            s.from.max(s.to) + 0.5 * s.step,
        ),
        y: (cell(values, 0).0, cell(values, values.len() - 1).1),
        x_desc: SweepParameter::SPEED.param().axis_label(),
        y_desc: map_axis_label(&t.map_key),
    }
}

/// Fill each (speed, value) cell with its class colour; returns the class counts.
fn draw_cells(chart: &mut Chart, rows: &[Row], values: &[f64]) -> Result<[usize; 5]> {
    let mut counts = [0usize; CLASSES.len()];
    for (gi, (_, r)) in rows.iter().enumerate() {
        let (g0, g1) = cell(values, gi);
        let mut pts: Vec<&PointResult> = r.points.iter().collect();
        pts.sort_by(|a, b| a.value.total_cmp(&b.value));
        let speeds: Vec<f64> = pts.iter().map(|p| p.value).collect();
        for (k, p) in pts.iter().enumerate() {
            let (s0, s1) = cell(&speeds, k);
            let c = class(&p.obs.regime);
            counts[c] += 1;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(s0, g0), (s1, g1)],
                    CLASSES[c].0.filled(),
                )))
                .map_err(render::plot_err)?;
        }
    }
    Ok(counts)
}

/// Every cell: the second parameter's value, the speed, the class and its evidence.
fn map_csv(key: &str, rows: &[Row]) -> String {
    let mut csv = format!("{key},speed_rpm,regime,k01,lyapunov_per_s\n");
    for (v, r) in rows {
        for p in &r.points {
            csv_line(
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
    csv
}

fn map_provenance(key: &str, base: &Params, rows: &[Row]) -> Map<String, Value> {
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
    prov
}
