//! Regime maps, drawn from [`bearing_campaign::map`] (`bearing map`): fig14 (speed ×
//! gap) and fig19 (speed × damping) computed here from their specs, and fig24, the
//! paper-profile map (50 rpm × 1 µm over 0-6000 rpm × 0-60 µm, 7381 cells), drawn
//! from the committed map `figures/data/fig24-map.csv`: it takes minutes on two
//! cores, too long for `bearing figures`, so it is made once by the command its
//! spec names (and `tests/it/map.rs` recomputes one of its rows to show it is this
//! code's). Each cell is coloured by the classifier's verdict; the rows of each map
//! are warm-started chains along speed, as `bearing map` runs them.

use crate::figures::classes::{self, CLASSES};
use crate::figures::plot::{self, Chart};
use crate::figures::render;
use crate::figures::{csv_line, Ctx, Rendered};
use crate::figures::{DataError, Result};
use bearing_campaign::map::{self, Axis, MapSpec};
use bearing_core::config::table;
use bearing_core::dynamics::classify::Regime;
use bearing_core::dynamics::lanes::default_lanes;
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{Direction, SweepParameter};
use plotters::prelude::*;
use serde::Deserialize;
use serde_json::{json, Map, Value};

use super::DIAGRAM_SIZE;

/// The committed paper-profile map of fig24 and its provenance record (`bearing
/// map`'s), compiled in like the specs.
pub(crate) const FIG24_MAP_CSV: &str = include_str!("../../../../../figures/data/fig24-map.csv");
pub(crate) const FIG24_MAP_JSON: &str = include_str!("../../../../../figures/data/fig24-map.json");

/// The index of a regime's class in [`classes::CLASSES`].
fn class(r: &Regime) -> usize {
    classes::index(r)
}

/// A map figure's spec in `figures/specs.toml`: `bearing map X Y` with Y's values
/// listed.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapToml {
    x: SweepParameter,
    from: f64,
    to: f64,
    step: f64,
    y: SweepParameter,
    y_values: Vec<f64>,
    #[serde(default)]
    direction: Direction,
    transient_s: f64,
    samples: usize,
    #[serde(default = "vc")]
    section: SectionPeriod,
    /// Overrides of the paper's parameter set, `KEY=VALUE`.
    #[serde(default)]
    set: Vec<String>,
}

fn vc() -> SectionPeriod {
    SectionPeriod::Vc
}

/// A classified grid: X and Y values (increasing) and each cell's class, by row.
struct Grid {
    x_key: String,
    y_key: String,
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// `classes[row][col]`, an index into [`CLASSES`].
    classes: Vec<Vec<usize>>,
}

impl Grid {
    /// Cells per class.
    fn counts(&self) -> [usize; 6] {
        let mut n = [0; 6];
        self.classes.iter().flatten().for_each(|&c| n[c] += 1);
        n
    }
}

/// Fig. 14: the regime map over speed and gap.
pub fn fig14(ctx: &Ctx) -> Result<Rendered> {
    computed_map(ctx)
}

/// Fig. 19: the regime map over speed and damping, the parameter calibrated to the
/// paper's onset of chaos.
pub fn fig19(ctx: &Ctx) -> Result<Rendered> {
    computed_map(ctx)
}

/// A map computed from its spec: the CSV is `bearing map`'s, the provenance its
/// record (parameters, map spec, solver statistics).
fn computed_map(ctx: &Ctx) -> Result<Rendered> {
    let t: MapToml = ctx.spec()?;
    let base = ctx.params_with(&t.set)?;
    let spec = MapSpec {
        x: Axis::grid(t.x, (t.from, t.to, t.step), "x")?,
        y: Axis::list(t.y, t.y_values.clone(), "y")?,
        direction: t.direction,
        transient_s: t.transient_s,
        samples: t.samples,
        section: t.section,
    };
    let result = map::run_map(&base, &spec, default_lanes(), ctx.progress_hook())?;
    let grid = Grid {
        x_key: t.x.key().into(),
        y_key: t.y.key().into(),
        xs: spec.x.values.clone(),
        ys: spec.y.values.clone(),
        classes: result
            .rows
            .iter()
            .map(|r| r.cells.iter().map(|c| class(&c.regime)).collect())
            .collect(),
    };
    let record = result.provenance();
    let mut prov = Map::new();
    for k in ["params", "map", "start", "section_note", "solver", "cells"] {
        prov.insert(k.into(), record[k].clone());
    }
    draw(&grid, result.csv(), prov, "")
}

/// Fig. 24: the committed paper-profile map (see the module docs).
pub fn fig24(ctx: &Ctx) -> Result<Rendered> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Fig24Toml {
        /// The command that made `figures/data/fig24-map.csv`.
        command: String,
    }
    let t: Fig24Toml = ctx.spec()?;
    let grid = grid_from_csv(FIG24_MAP_CSV)?;
    let record: Value = serde_json::from_str(FIG24_MAP_JSON)?;
    let mut csv = format!("{},{},regime\n", grid.x_key, grid.y_key);
    for (y, row) in grid.ys.iter().zip(&grid.classes) {
        for (x, &c) in grid.xs.iter().zip(row) {
            csv_line(
                &mut csv,
                &[format!("{x}"), format!("{y}"), CLASSES[c].name.into()],
            );
        }
    }
    let mut prov = Map::new();
    prov.insert(
        "data".into(),
        json!({
            "file": "figures/data/fig24-map.csv",
            "record": "figures/data/fig24-map.json",
            "command": t.command,
        }),
    );
    for k in ["params", "map", "start", "section_note", "solver", "cells"] {
        prov.insert(k.into(), record[k].clone());
    }
    let note = " Drawn from the committed map figures/data/fig24-map.csv (`bearing map`, \
                minutes on two cores; its command is in this record).";
    draw(&grid, csv, prov, note)
}

/// A map CSV as a full grid (every row has every X, rows by increasing Y, cells by
/// increasing X, as `bearing map` writes them).
fn grid_from_csv(text: &str) -> Result<Grid> {
    let (x_key, y_key, cells) = map::read_csv(text).map_err(DataError::MapCsv)?;
    let mut xs: Vec<f64> = vec![];
    for c in cells.iter().take_while(|c| c.y == cells[0].y) {
        xs.push(c.x);
    }
    if xs.is_empty() {
        return Err(DataError::MapEmpty.into());
    }
    if cells.len() % xs.len() != 0 {
        return Err(DataError::MapRagged {
            cells: cells.len(),
            row: xs.len(),
        }
        .into());
    }
    let mut ys = vec![];
    let mut classes = vec![];
    for row in cells.chunks(xs.len()) {
        if !row
            .iter()
            .zip(&xs)
            .all(|(c, &x)| c.x == x && c.y == row[0].y)
        {
            return Err(DataError::MapRow { y_key, y: row[0].y }.into());
        }
        ys.push(row[0].y);
        classes.push(row.iter().map(|c| class(&c.regime)).collect());
    }
    if !ys.windows(2).all(|w| w[0] < w[1]) {
        return Err(DataError::MapOrder { y_key }.into());
    }
    Ok(Grid {
        x_key,
        y_key,
        xs,
        ys,
        classes,
    })
}

/// Axis label of a map's key, from the table.
fn axis_label(key: &str) -> String {
    table::param(key).map_or_else(|| key.to_string(), bearing_core::config::Param::axis_label)
}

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

/// The picture of a map: cells coloured by class, the classes present in the legend.
fn map_svg(grid: &Grid) -> Result<String> {
    let counts = grid.counts();
    render::svg(DIAGRAM_SIZE, |root| {
        let axes = plot::Axes {
            x: (cell(&grid.xs, 0).0, cell(&grid.xs, grid.xs.len() - 1).1),
            y: (cell(&grid.ys, 0).0, cell(&grid.ys, grid.ys.len() - 1).1),
            x_desc: axis_label(&grid.x_key),
            y_desc: axis_label(&grid.y_key),
        };
        let mut chart = plot::chart_with(root, &axes, None, plot::LEGEND_ROW)?;
        draw_cells(&mut chart, grid)?;
        let labels: Vec<(RGBColor, String)> = (0..CLASSES.len())
            .filter(|&i| counts[i] > 0)
            .map(|i| (CLASSES[i].color, classes::label(i)))
            .collect();
        let shown: Vec<(RGBColor, &str)> = labels.iter().map(|(c, l)| (*c, l.as_str())).collect();
        plot::legend_row(root, &chart, &shown)
    })
}

/// A map table as `bearing map` writes it (`X,Y,class,period,...`), drawn as
/// fig14 is: the picture, and the cells per class in [`classes::CLASSES`] order.
///
/// # Errors
/// Text that is not a map table, or not a full grid.
pub fn map_table_svg(text: &str) -> Result<(String, [usize; 6])> {
    let grid = grid_from_csv(text)?;
    Ok((map_svg(&grid)?, grid.counts()))
}

/// The picture, caption and files of a map; `note` ends the caption.
fn draw(grid: &Grid, csv: String, provenance: Map<String, Value>, note: &str) -> Result<Rendered> {
    let counts = grid.counts();
    let svg = map_svg(grid)?;
    let listed: Vec<String> = (0..CLASSES.len())
        .filter(|&i| counts[i] > 0)
        .map(|i| format!("{} {}", counts[i], CLASSES[i].name))
        .collect();
    Ok(Rendered {
        svg,
        csv,
        caption: format!(
            "Regime map over {} and {}, {} × {} cells, each row one warm-started chain \
             along the horizontal axis from a cold start at its left end; each cell \
             classified from its Poincaré section, the 0-1 test, the Lyapunov exponents \
             and the lattice test of its spectrum ({} cells).{note}",
            axis_label(&grid.x_key),
            axis_label(&grid.y_key),
            grid.xs.len(),
            grid.ys.len(),
            listed.join(", "),
        ),
        provenance,
    })
}

/// Fill the cells with their class colours, a run of equal cells along a row as one
/// rectangle (the same picture, a fraction of the SVG).
fn draw_cells(chart: &mut Chart, grid: &Grid) -> Result<()> {
    for (r, row) in grid.classes.iter().enumerate() {
        let (y0, y1) = cell(&grid.ys, r);
        let mut start = 0;
        for k in 1..=row.len() {
            if k < row.len() && row[k] == row[start] {
                continue;
            }
            let (x0, x1) = (cell(&grid.xs, start).0, cell(&grid.xs, k - 1).1);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    CLASSES[row[start]].color.filled(),
                )))
                .map_err(render::plot_err)?;
            start = k;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_committed_map_is_a_full_grid_of_the_spec_s_size() {
        // 0-6000 rpm by 50, 0-60 µm by 1: 121 × 61.
        let g = grid_from_csv(FIG24_MAP_CSV).unwrap();
        assert_eq!((g.xs.len(), g.ys.len()), (121, 61));
        assert_eq!(
            (g.xs[0], g.xs[120], g.ys[0], g.ys[60]),
            (0.0, 6000.0, 0.0, 60.0)
        );
        assert_eq!(g.counts().iter().sum::<usize>(), 121 * 61);
        let record: Value = serde_json::from_str(FIG24_MAP_JSON).unwrap();
        assert_eq!(record["cells"], 121 * 61);
    }

    #[test]
    fn a_grid_with_a_hole_is_refused() {
        let csv =
            "speed_rpm,gap_um,class,period,k01,lyapunov_per_s,lyapunov_2_per_s,y_min_m,y_max_m\n\
                   0,0,E,,0,0,0,0,0\n50,0,E,,0,0,0,0,0\n0,1,E,,0,0,0,0,0\n";
        let data = |csv: &str| match grid_from_csv(csv) {
            Err(crate::figures::FigureError::Data(e)) => e,
            other => panic!("{csv:?}: {:?}", other.map(|g| g.xs)),
        };
        assert_eq!(data(csv), DataError::MapRagged { cells: 3, row: 2 });
        let full = csv.to_string() + "100,1,E,,0,0,0,0,0\n";
        assert_eq!(
            data(&full).to_string(),
            "the map's row at gap_um = 1 is not a full row of X",
            "a row of other X"
        );
        let header = csv.lines().next().unwrap();
        assert_eq!(data(&format!("{header}\n")), DataError::MapEmpty);
        assert!(matches!(data("x\n"), DataError::MapCsv(_)));
    }
}
