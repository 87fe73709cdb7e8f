//! Regime maps: the response classified over two parameters at once (speed × gap,
//! speed × damping, ...), the picture of where the rotor is periodic,
//! quasi-periodic or chaotic.
//!
//! A map over X (across) and Y (up) is one warm-started [`Chain`](bearing_core::dynamics::sweep::Chain) per Y row: the
//! row's parameter set holds Y at the row's value, and the chain runs along X in the
//! map's direction (up: low to high X; down: high to low), each cell starting from
//! the previous cell's hand-over state (phase-continuous, as in a sweep: see
//! [`bearing_core::dynamics::sweep`]), the row's first cell from the static rest position (a cold
//! start). So each row is the bifurcation sweep a test rig would run at that Y, and
//! the hysteresis along X (up and down maps differ where several attractors
//! coexist) is kept over the whole row. Each cell reports what a sweep point does
//! ([`bearing_core::dynamics::observe`]): the class, the 0-1 test's K, the two largest Lyapunov
//! exponents and the range of Y over the observed orbit.
//!
//! Rows are independent, so rayon runs them in parallel, and a shard
//! ([`super::shard`]) computes whole rows: the output is the same for any thread
//! count and any shard count. (A sweep instead cuts its one chain into blocks with
//! lead-ins to have parallel work; a map has its rows.)
//!
//! Output: one CSV line per cell, rows by increasing Y, cells by increasing X
//! whatever the direction (`speed_rpm,gap_um,class,period,k01,lyapunov_per_s,
//! lyapunov_2_per_s,y_min_m,y_max_m`, formatted as a sweep's table), and a provenance record (the
//! map's identity and its summed solver statistics, [`MapResult::provenance`]).

use crate::campaign::{counts, with_totals};
use crate::shard::{assemble, Campaign, Piece};
use bearing_core::config::{fmt_num, table, ParamError, Params, Value as ParamValue};
use bearing_core::dynamics::classify::Regime;
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{
    grid_len, run_chains, ChainJob, Direction, PointResult, Start, SweepError, SweepParameter,
    SweepSpec, MAX_VALUES, MIN_SAMPLES,
};
use bearing_core::naming::{Fields, Naming};
use bearing_core::solver::Stats;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Most cells one map may have (a guard against a mistyped step): 1000 × 1000.
pub const MAX_CELLS: usize = 1_000_000;

/// One axis of a map: a sweepable parameter and its values, increasing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The parameter along the axis.
    pub parameter: SweepParameter,
    /// Its values, in its unit, strictly increasing.
    pub values: Vec<f64>,
}

/// Why a map cannot run (bad input) or stopped (a cell failed). It names the
/// spec's fields (`x_from`, `direction`); [`MapError::render`] names them otherwise.
#[derive(Debug)]
pub enum MapError {
    /// Field `name` = `value` is not allowed: `allowed` says what is.
    Bad {
        /// The spec's field (`x_step`, `direction`).
        name: String,
        /// The value given, formatted.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// An axis whose `to` is below its `from`.
    Descending {
        /// `x` or `y`.
        axis: String,
        /// The axis's `from`.
        from: f64,
        /// The axis's `to`.
        to: f64,
    },
    /// More than [`MAX_CELLS`] cells.
    TooManyCells {
        /// Values along X.
        x: usize,
        /// Values along Y.
        y: usize,
    },
    /// A cell's parameter set is not valid (the message names both coordinates).
    Cell {
        /// The X key.
        x_key: &'static str,
        /// The X value.
        x: f64,
        /// The Y key.
        y_key: &'static str,
        /// The Y value.
        y: f64,
        /// What is wrong with the set.
        error: Box<ParamError>,
    },
    /// The run of a cell failed.
    Failed {
        /// The X key.
        x_key: &'static str,
        /// The X value.
        x: f64,
        /// The Y key.
        y_key: &'static str,
        /// The Y value.
        y: f64,
        /// Why.
        error: Box<SweepError>,
    },
}

impl MapError {
    /// The message, naming the spec's fields through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        let cell = |x_key: &str, x: f64, y_key: &str, y: f64| {
            format!(
                "map cell {x_key} = {}, {y_key} = {}",
                fmt_num(x),
                fmt_num(y)
            )
        };
        match self {
            MapError::Bad {
                name,
                value,
                allowed,
            } => format!("map: {} = {value}: {allowed}", n.field(name)),
            MapError::Descending { axis, from, to } => format!(
                "map: {} = {}: must be ≥ {} = {} (values are given low to high; {} \
                 runs each row from high to low)",
                n.field(&format!("{axis}_to")),
                fmt_num(*to),
                n.field(&format!("{axis}_from")),
                fmt_num(*from),
                n.settings(&[("direction", "down")])
            ),
            MapError::TooManyCells { x, y } => format!(
                "map: {}/{} = {x} × {y}: at most {MAX_CELLS} cells",
                n.field("x_step"),
                n.field("y_step")
            ),
            MapError::Cell {
                x_key,
                x,
                y_key,
                y,
                error,
            } => format!("{}: {}", cell(x_key, *x, y_key, *y), error.render(n)),
            MapError::Failed {
                x_key,
                x,
                y_key,
                y,
                error,
            } => format!("{}: {}", cell(x_key, *x, y_key, *y), error.render(n)),
        }
    }
}

impl std::fmt::Display for MapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

impl std::error::Error for MapError {}

fn bad(name: String, value: f64, allowed: impl Into<String>) -> MapError {
    MapError::Bad {
        name,
        value: fmt_num(value),
        allowed: allowed.into(),
    }
}

impl Axis {
    /// The grid `from, from + step, ...` up to `to`, as a sweep has it
    /// ([`SweepSpec::values`]: `to` included within a billionth of a step, values
    /// rounded to 1e-12). `axis` (`x`, `y`) names the flags in messages.
    ///
    /// # Errors
    ///
    /// [`MapError::Bad`] for a `from` or `to` that is not finite, or a `step` that
    /// is not a finite number > 0 or gives more than [`MAX_VALUES`] values;
    /// [`MapError::Descending`] for `to < from`.
    pub fn grid(
        parameter: SweepParameter,
        (from, to, step): (f64, f64, f64),
        axis: &str,
    ) -> Result<Axis, MapError> {
        let flag = |f: &str| format!("{axis}_{f}");
        if !from.is_finite() {
            return Err(bad(flag("from"), from, "must be a finite number"));
        }
        if !to.is_finite() {
            return Err(bad(flag("to"), to, "must be a finite number"));
        }
        if to < from {
            return Err(MapError::Descending {
                axis: axis.to_string(),
                from,
                to,
            });
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(bad(flag("step"), step, "must be a finite number > 0"));
        }
        if grid_len(from, to, step) > MAX_VALUES as f64 {
            return Err(bad(
                flag("step"),
                step,
                format!(
                    "gives more than {MAX_VALUES} values from {} to {}",
                    fmt_num(from),
                    fmt_num(to)
                ),
            ));
        }
        let grid = SweepSpec {
            parameter,
            from,
            to,
            step,
            direction: Direction::Up,
            transient_s: 0.0,
            samples: MIN_SAMPLES,
            section: SectionPeriod::Vc,
            block_size: 1,
            load_follows_weight: false,
        };
        Axis::list(parameter, grid.values(), axis)
    }

    /// Explicit values: at least one, finite, strictly increasing.
    ///
    /// # Errors
    ///
    /// [`MapError::Bad`] naming `{axis}_values`: no values, a value not above the
    /// one before it (a NaN included), or a value that is not finite.
    pub fn list(parameter: SweepParameter, values: Vec<f64>, axis: &str) -> Result<Axis, MapError> {
        if values.is_empty() {
            return Err(MapError::Bad {
                name: format!("{axis}_values"),
                value: "none".into(),
                allowed: "a map axis needs at least one value".into(),
            });
        }
        if let Some(&v) = values.iter().find(|v| !v.is_finite()) {
            return Err(bad(format!("{axis}_values"), v, "must be a finite number"));
        }
        if let Some(w) = values.windows(2).find(|w| w[0] >= w[1]) {
            return Err(bad(
                format!("{axis}_values"),
                w[1],
                format!("must be above the value before it ({})", fmt_num(w[0])),
            ));
        }
        Ok(Axis { parameter, values })
    }
}

/// What to map and how to sample each cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// Across: the warm-started chain of each row runs along it.
    pub x: Axis,
    /// Up: one row per value.
    pub y: Axis,
    /// Up (low to high X) or down; not both (two maps).
    pub direction: Direction,
    /// Time dropped at each cell before sampling, s.
    pub transient_s: f64,
    /// Poincaré samples per cell.
    pub samples: usize,
    /// The period of the Poincaré section.
    pub section: SectionPeriod,
}

impl MapSpec {
    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.x.values.len() * self.y.values.len()
    }

    /// Check the spec and every cell's parameter set, before any work starts (the
    /// axes are as [`Axis::grid`] and [`Axis::list`] made them).
    ///
    /// # Errors
    ///
    /// [`MapError::Bad`] for a Y parameter that is X's, the direction `both`, a
    /// negative or non-finite `transient_s`, or `samples` outside [`MIN_SAMPLES`]
    /// to 1000000; [`MapError::TooManyCells`] beyond [`MAX_CELLS`];
    /// [`MapError::Cell`] for the first cell, row by row, whose parameter set is not
    /// valid.
    pub fn validate(&self, params: &Params) -> Result<(), MapError> {
        let name = |s: &str| s.to_string();
        if self.x.parameter == self.y.parameter {
            return Err(MapError::Bad {
                name: name("y"),
                value: self.y.parameter.name().into(),
                allowed: "must differ from X (a map is over two parameters)".into(),
            });
        }
        if self.direction == Direction::Both {
            return Err(MapError::Bad {
                name: name("direction"),
                value: "both".into(),
                allowed: "a map runs one way along X: up or down (make two maps to compare)".into(),
            });
        }
        if !(self.transient_s.is_finite() && self.transient_s >= 0.0) {
            return Err(bad(
                name("transient_s"),
                self.transient_s,
                "must be a finite number ≥ 0 s",
            ));
        }
        if !(MIN_SAMPLES..=1_000_000).contains(&self.samples) {
            return Err(bad(
                name("samples"),
                self.samples as f64,
                format!("must be between {MIN_SAMPLES} and 1000000"),
            ));
        }
        if self.cells() > MAX_CELLS {
            return Err(MapError::TooManyCells {
                x: self.x.values.len(),
                y: self.y.values.len(),
            });
        }
        // Every cell, not only the corners: a cross-constraint need not be monotonic.
        for (row, &y) in self.y.values.iter().enumerate() {
            let base = self
                .row_params(params, row)
                .map_err(|error| self.cell_error(self.x.values[0], y, error))?;
            for &x in &self.x.values {
                let mut p = base.clone();
                self.x
                    .parameter
                    .param()
                    .set(&mut p, ParamValue::Real(x))
                    .and_then(|()| p.validate())
                    .map_err(|error| self.cell_error(x, y, error))?;
            }
        }
        Ok(())
    }

    fn cell_error(&self, x: f64, y: f64, error: ParamError) -> MapError {
        MapError::Cell {
            x_key: self.x.parameter.key(),
            x,
            y_key: self.y.parameter.key(),
            y,
            error: Box::new(error),
        }
    }

    /// The parameter set of row `row`: `params` with Y at the row's value (X is set
    /// by the chain at each cell, and the whole set validated there).
    fn row_params(&self, params: &Params, row: usize) -> Result<Params, ParamError> {
        let mut p = params.clone();
        self.y
            .parameter
            .param()
            .set(&mut p, ParamValue::Real(self.y.values[row]))?;
        Ok(p)
    }

    /// The sampling of every cell, as the chain of a row takes it (its range is
    /// not used: the chain is given the row's X values).
    fn chain_spec(&self) -> SweepSpec {
        let xs = &self.x.values;
        SweepSpec {
            parameter: self.x.parameter,
            from: xs[0],
            to: xs[xs.len() - 1],
            step: 1.0,
            direction: self.direction,
            transient_s: self.transient_s,
            samples: self.samples,
            section: self.section,
            block_size: xs.len(),
            load_follows_weight: false,
        }
    }

    /// The X values in the chain's order.
    fn chain_values(&self) -> Vec<f64> {
        match self.direction {
            Direction::Down => self.x.values.iter().rev().copied().collect(),
            _ => self.x.values.clone(),
        }
    }
}

/// One cell of a map: what its observation measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The cell's X value, in the X parameter's unit.
    pub x: f64,
    /// The kind of response.
    pub regime: Regime,
    /// The 0-1 test's K of the section's Y (near 0 regular, near 1 chaotic).
    pub k01: f64,
    /// Largest Lyapunov exponent, 1/s.
    pub lyapunov: f64,
    /// Second largest Lyapunov exponent, 1/s.
    pub lyapunov_2: f64,
    /// Lowest Y over the observed orbit (the section instants and their
    /// sub-samples), m.
    pub y_min: f64,
    /// Highest Y over the observed orbit, m.
    pub y_max: f64,
    /// The cell's solver statistics (its observation, the tangent integration
    /// included).
    pub stats: Stats,
}

impl From<&PointResult> for Cell {
    fn from(p: &PointResult) -> Cell {
        Cell {
            x: p.value,
            regime: p.obs.regime,
            k01: p.obs.k01,
            lyapunov: p.obs.lyapunov,
            lyapunov_2: p.obs.lyapunov_2,
            y_min: p.obs.y_min,
            y_max: p.obs.y_max,
            stats: p.obs.stats,
        }
    }
}

/// One row of a map: its Y and its cells by increasing X.
#[derive(Debug, Clone, PartialEq)]
pub struct MapRow {
    /// The row's Y value, in the Y parameter's unit.
    pub y: f64,
    /// Its cells, by increasing X whatever the direction.
    pub cells: Vec<Cell>,
}

/// The CSV header of a map.
pub fn csv_header(spec: &MapSpec) -> String {
    format!(
        "{},{},class,period,k01,lyapunov_per_s,lyapunov_2_per_s,y_min_m,y_max_m\n",
        spec.x.parameter.key(),
        spec.y.parameter.key()
    )
}

impl MapRow {
    /// The row's CSV lines (see the module docs).
    pub fn csv_rows(&self) -> String {
        let mut s = String::new();
        for c in &self.cells {
            let period = match c.regime {
                Regime::Periodic { period } => period.to_string(),
                _ => String::new(),
            };
            let _ = writeln!(
                s,
                "{},{},{},{},{:.4},{:.4e},{:.4e},{:e},{:e}",
                c.x,
                self.y,
                c.regime.short_name(),
                period,
                c.k01,
                c.lyapunov,
                c.lyapunov_2,
                c.y_min,
                c.y_max
            );
        }
        s
    }

    /// The row as the piece of unit `unit` of the map's campaign.
    pub fn piece(&self, unit: usize) -> Piece {
        let stats = self
            .cells
            .iter()
            .fold(Stats::default(), |acc, c| acc.merged(c.stats));
        Piece {
            unit,
            texts: vec![self.csv_rows()],
            counts: counts(stats, "cells", self.cells.len()),
        }
    }
}

/// Run row `row` of the map: one chain along X. `progress()` after each cell.
///
/// # Errors
///
/// As [`run_rows`] for the one row.
pub fn run_row(
    params: &Params,
    spec: &MapSpec,
    row: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<MapRow, MapError> {
    let mut rows = run_rows_until(params, spec, &[row], 1, &|_, _| progress(), &|| false)?
        .expect("a row that is never stopped completes");
    Ok(rows.remove(0))
}

/// Run the rows `rows` (increasing) in parallel on the current rayon pool, `lanes`
/// rows per thread ([`run_chains`]; the same bits for any); `progress(done,
/// total)` as cells finish, `total` the cells of these rows. The spec must have
/// been validated.
///
/// # Errors
///
/// [`MapError::Failed`] for the first cell whose run failed, in the first failed row
/// in the order of `rows`; [`MapError::Cell`] for a row whose parameter set cannot
/// take its Y (which [`MapSpec::validate`] finds before).
pub fn run_rows(
    params: &Params,
    spec: &MapSpec,
    rows: &[usize],
    lanes: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<MapRow>, MapError> {
    Ok(
        run_rows_until(params, spec, rows, lanes, progress, &|| false)?
            .expect("a map that is never stopped completes"),
    )
}

/// [`run_rows`] that its caller can stop: every row asks `stop()` before each
/// cell; `None` when any row stopped (what was computed is dropped).
///
/// # Errors
///
/// As [`run_rows`]: the first failed row in the order of `rows` (a row that stopped
/// before it gives `None`, not the error).
pub fn run_rows_until(
    params: &Params,
    spec: &MapSpec,
    rows: &[usize],
    lanes: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Option<Vec<MapRow>>, MapError> {
    let total = rows.len() * spec.x.values.len();
    let done = AtomicUsize::new(0);
    let tick = || progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
    let xs = spec.chain_values();
    let chain_spec = spec.chain_spec();
    let row_params: Vec<Params> = rows
        .iter()
        .map(|&r| {
            spec.row_params(params, r)
                .map_err(|e| spec.cell_error(xs[0], spec.y.values[r], e))
        })
        .collect::<Result<_, _>>()?;
    let jobs: Vec<ChainJob<'_>> = row_params
        .iter()
        .map(|p| ChainJob {
            params: p,
            spec: &chain_spec,
            direction: spec.direction,
            values: &xs,
            start: Start::Cold,
        })
        .collect();
    let mut out = Vec::with_capacity(rows.len());
    for (&r, outcome) in rows.iter().zip(run_chains(&jobs, lanes, &tick, stop)) {
        let y = spec.y.values[r];
        let points = match outcome {
            None => return Ok(None),
            Some(Ok(points)) => points,
            Some(Err((done, error))) => {
                return Err(MapError::Failed {
                    x_key: spec.x.parameter.key(),
                    x: xs[done.len()],
                    y_key: spec.y.parameter.key(),
                    y,
                    error: Box::new(error),
                })
            }
        };
        let mut cells: Vec<Cell> = points.iter().map(Cell::from).collect();
        if spec.direction == Direction::Down {
            cells.reverse();
        }
        out.push(MapRow { y, cells });
    }
    Ok(Some(out))
}

/// What determines a map's result: program, version, revision, parameters, spec,
/// solver settings.
pub fn identity(params: &Params, spec: &MapSpec) -> Value {
    json!({
        "program": "bearing-dynamics",
        "version": env!("CARGO_PKG_VERSION"),
        "git_revision": crate::provenance::git_revision(),
        "params": params,
        "map": spec,
        "start": "each row: a cold start (the static rest position) at its first X, then each cell warm-started from the one before",
        "section_note": "Y sampled at t_k = t_0 + k T, t_0 a whole number of forcing periods after the transient",
        "solver": {
            "method": "Dormand-Prince 5(4), PI step control, dense output",
            "rel_tol": params.solver.rel_tol,
            "abs_tol_nm": params.solver.abs_tol_nm,
        },
    })
}

/// The units and output headers [`campaign`] plans for the map its `identity`
/// describes (`identity.map`), for `bearing merge` to check a part's campaign
/// against: a part re-checksummed with fewer units or another header than its own
/// map has is refused, not merged into a smaller map.
///
/// # Errors
/// `identity.map` is missing, is not a map spec, or has more than [`MAX_CELLS`]
/// cells.
pub fn planned(identity: &Value) -> Result<(usize, Vec<String>), String> {
    let spec: MapSpec = serde_json::from_value(identity["map"].clone())
        .map_err(|e| format!("identity.map is not a map's spec: {e}"))?;
    if spec.x.values.len().saturating_mul(spec.y.values.len()) > MAX_CELLS {
        return Err(format!("identity.map has more than {MAX_CELLS} cells"));
    }
    Ok((spec.y.values.len(), vec![csv_header(&spec)]))
}

/// The map's campaign: rows as units, the CSV as its one output.
pub fn campaign(params: &Params, spec: &MapSpec) -> Campaign {
    Campaign {
        command: "map".into(),
        unit: "row".into(),
        units: spec.y.values.len(),
        headers: vec![csv_header(spec)],
        identity: identity(params, spec),
    }
}

/// The provenance record of a whole map from its campaign and pieces: the identity
/// with the summed solver statistics and the number of cells.
pub fn provenance(campaign: &Campaign, pieces: &[Piece]) -> Value {
    with_totals(&campaign.identity, &assemble(campaign, pieces).totals)
}

/// A whole map, computed in one process.
#[derive(Debug, Clone)]
pub struct MapResult {
    /// The map as asked.
    pub spec: MapSpec,
    /// Its rows, by increasing Y.
    pub rows: Vec<MapRow>,
    /// The map as a campaign (its rows the units), from which its CSV and
    /// provenance are assembled.
    pub campaign: Campaign,
}

impl MapResult {
    fn pieces(&self) -> Vec<Piece> {
        self.rows
            .iter()
            .enumerate()
            .map(|(k, r)| r.piece(k))
            .collect()
    }

    /// The CSV, byte for byte what `bearing map` (or a merge of its shards) writes.
    pub fn csv(&self) -> String {
        assemble(&self.campaign, &self.pieces()).texts.remove(0)
    }

    /// The provenance record `bearing map` writes.
    pub fn provenance(&self) -> Value {
        provenance(&self.campaign, &self.pieces())
    }
}

/// Validate and run the whole map, `lanes` rows per thread ([`run_rows`]).
///
/// # Errors
///
/// A spec or a cell that cannot run, found before any work ([`MapError::Bad`],
/// [`MapError::Cell`] and the like), or a cell whose run failed
/// ([`MapError::Failed`]).
pub fn run_map(
    params: &Params,
    spec: &MapSpec,
    lanes: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<MapResult, MapError> {
    spec.validate(params)?;
    let all: Vec<usize> = (0..spec.y.values.len()).collect();
    Ok(MapResult {
        spec: spec.clone(),
        rows: run_rows(params, spec, &all, lanes, progress)?,
        campaign: campaign(params, spec),
    })
}

/// One line of a map CSV read back (a figure drawn from a committed map).
#[derive(Debug, Clone, PartialEq)]
pub struct CsvCell {
    /// The X value (first column).
    pub x: f64,
    /// The Y value (second column).
    pub y: f64,
    /// The class (`class` column; the period of `Pk` from its name).
    pub regime: Regime,
    /// The largest Lyapunov exponent, 1/s (`lyapunov_per_s`).
    pub lyapunov: f64,
}

/// A map CSV read back: its X and Y keys and its cells. Messages name the line.
///
/// # Errors
///
/// An empty text, a header that is not a map's (9 columns, the last 7 those of
/// [`csv_header`]), or a line with an unknown class, other than 9 columns, or an
/// X, Y or `lyapunov_per_s` that is not a number.
pub fn read_csv(text: &str) -> Result<(String, String, Vec<CsvCell>), String> {
    let mut lines = text.lines();
    let header = lines.next().ok_or("the map CSV is empty")?;
    let cols: Vec<&str> = header.split(',').collect();
    if cols.len() != 9
        || cols[2..]
            != [
                "class",
                "period",
                "k01",
                "lyapunov_per_s",
                "lyapunov_2_per_s",
                "y_min_m",
                "y_max_m",
            ]
    {
        return Err(format!("not a map CSV header: `{}`", table::clip(header)));
    }
    let mut cells = vec![];
    for (i, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let num = |k: usize| -> Result<f64, String> {
            f.get(k)
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| format!("map CSV line {}: column {} is not a number", i + 2, k + 1))
        };
        let regime = f
            .get(2)
            .and_then(|c| Regime::from_short_name(c))
            .ok_or_else(|| format!("map CSV line {}: class {:?}", i + 2, f.get(2)))?;
        if f.len() != 9 {
            return Err(format!(
                "map CSV line {}: {} columns, not 9",
                i + 2,
                f.len()
            ));
        }
        cells.push(CsvCell {
            x: num(0)?,
            y: num(1)?,
            regime,
            lyapunov: num(5)?,
        });
    }
    Ok((cols[0].to_string(), cols[1].to_string(), cells))
}

#[cfg(test)]
mod tests {
    use super::*;
    use bearing_core::dynamics::sweep::{run_sweep, DEFAULT_TRANSIENT_S};

    fn small(direction: Direction) -> MapSpec {
        MapSpec {
            x: Axis::grid(SweepParameter::SPEED, (2500.0, 3500.0, 250.0), "x").unwrap(),
            y: Axis::list(SweepParameter::GAP, vec![10.0, 40.0], "y").unwrap(),
            direction,
            transient_s: DEFAULT_TRANSIENT_S,
            samples: 100,
            section: SectionPeriod::Vc,
        }
    }

    #[test]
    fn an_axis_list_names_a_value_that_is_not_a_number_before_the_order() {
        // Reference: the two rules, each broken alone and both at once.
        let err = |v: Vec<f64>| {
            Axis::list(SweepParameter::GAP, v, "y")
                .unwrap_err()
                .render(&Fields)
        };
        assert!(err(vec![10.0, 5.0]).contains("must be above the value before it (10)"));
        for v in [
            vec![10.0, f64::NAN],
            vec![f64::NAN, 10.0],
            vec![10.0, f64::INFINITY, 5.0],
        ] {
            let e = err(v.clone());
            assert!(e.contains("must be a finite number"), "{v:?}: {e}");
        }
        assert!(Axis::list(SweepParameter::GAP, vec![5.0, 10.0], "y").is_ok());
    }

    #[test]
    fn a_row_is_the_sweep_at_its_y_in_one_block() {
        // Reference: `bearing sweep` at the row's gap with one block over the whole
        // row (one warm-start chain from a cold start), the naive way to get a row;
        // 2500-3500 rpm includes chaotic cells, where any difference in the starts
        // would show in every digit. Both directions.
        let params = Params::paper();
        for direction in [Direction::Up, Direction::Down] {
            let spec = small(direction);
            let map = run_map(&params, &spec, 4, &|_, _| {}).unwrap();
            for (row, &gap) in map.rows.iter().zip(&spec.y.values) {
                let sweep = SweepSpec {
                    parameter: SweepParameter::SPEED,
                    from: 2500.0,
                    to: 3500.0,
                    step: 250.0,
                    direction,
                    transient_s: DEFAULT_TRANSIENT_S,
                    samples: 100,
                    section: SectionPeriod::Vc,
                    block_size: 100,
                    load_follows_weight: false,
                };
                let p = params.set("gap_um", &gap.to_string()).unwrap();
                let mut want: Vec<Cell> = run_sweep(&p, &sweep, 1, &|_, _| {})
                    .unwrap()
                    .points
                    .iter()
                    .map(Cell::from)
                    .collect();
                want.sort_by(|a, b| a.x.total_cmp(&b.x));
                let strip = |c: &[Cell]| -> Vec<(f64, Regime, u64, u64)> {
                    c.iter()
                        .map(|c| (c.x, c.regime, c.lyapunov.to_bits(), c.y_max.to_bits()))
                        .collect()
                };
                assert_eq!(strip(&row.cells), strip(&want), "{direction:?}, gap {gap}");
            }
        }
    }

    #[test]
    fn the_csv_reads_back_and_neither_threads_nor_lanes_matter() {
        let params = Params::paper();
        let spec = small(Direction::Up);
        let run = |threads, lanes| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| run_map(&params, &spec, lanes, &|_, _| {}).unwrap())
        };
        let one = run(1, 1);
        for (threads, lanes) in [(2, 1), (1, 2), (1, 4), (2, 4), (1, 8), (2, 8)] {
            let other = run(threads, lanes);
            assert_eq!(one.csv(), other.csv(), "{threads} threads, {lanes} lanes");
            assert_eq!(one.provenance(), other.provenance());
        }
        let csv = one.csv();
        assert!(csv.starts_with("speed_rpm,gap_um,class,"), "{csv}");
        let (xk, yk, cells) = read_csv(&csv).unwrap();
        assert_eq!(
            (xk.as_str(), yk.as_str(), cells.len()),
            ("speed_rpm", "gap_um", 10)
        );
        for (c, (row, cell)) in cells.iter().zip(
            one.rows
                .iter()
                .flat_map(|r| r.cells.iter().map(move |c| (r, c))),
        ) {
            assert_eq!((c.x, c.y, c.regime), (cell.x, row.y, cell.regime));
        }
        let prov = one.provenance();
        assert_eq!(prov["cells"], 10);
        assert!(prov["solver"]["statistics"]["rhs_evals"].as_u64().unwrap() > 0);
    }

    #[test]
    fn bad_maps_are_refused_naming_the_field() {
        let params = Params::paper();
        let e = Axis::grid(SweepParameter::SPEED, (100.0, 50.0, 10.0), "x").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("map: x_to = 50: must be ≥ x_from = 100"),
            "{e}"
        );
        let e = Axis::grid(SweepParameter::GAP, (0.0, 10.0, 0.0), "y").unwrap_err();
        assert!(e.to_string().contains("y_step = 0"), "{e}");
        let mut spec = small(Direction::Both);
        assert!(spec
            .validate(&params)
            .unwrap_err()
            .to_string()
            .contains("direction = both"));
        spec.direction = Direction::Up;
        spec.y = Axis::list(SweepParameter::SPEED, vec![1.0], "y").unwrap();
        assert!(spec
            .validate(&params)
            .unwrap_err()
            .to_string()
            .contains("must differ from X"));
        spec.y = Axis::list(SweepParameter::GAP, vec![10.0, 2000.0], "y").unwrap();
        let e = spec.validate(&params).unwrap_err();
        assert!(e.to_string().contains("gap_um = 2000"), "{e}");
    }
}
