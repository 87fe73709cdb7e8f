//! `bearing map X Y`: a regime map over two sweepable parameters
//! ([`bearing_campaign::map`]), whole or one shard of it.

use super::merge::{checked_outputs, run_job, Job, ShardArgs};
use super::{sweep_parameter_parser, ParamArgs, Result};
use bearing_campaign::map::{self, Axis, MapSpec};
use bearing_core::config::{Origin, ParamError, Params};
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{self, Direction, SweepParameter};
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
#[command(after_help = "\
Each row (one value of Y) is a warm-started chain along X: every cell starts from the
previous cell's end state, the row's first from the static rest position. Rows run in
parallel; the output does not depend on --threads or on --shard. Per cell: class
(ESC, E, P1, P2, ..., F2, T, C: see `bearing sweep --help`), period, 0-1 test K, the two
largest Lyapunov exponents, min/max Y.

Examples:
  bearing map speed gap --x-from 0 --x-to 6000 --x-step 50 --y-from 0 --y-to 60 --y-step 1 --out map.csv
  bearing map speed damping --x-from 500 --x-to 6000 --x-step 100 --y-from 50 --y-to 500 --y-step 25 --direction down --out damping.csv
  bearing map speed gap ... --shard 2/8 --out map.csv     (one part of eight; see `bearing merge`)")]
pub struct MapArgs {
    /// X, the parameter across: each row's warm-started chain runs along it.
    #[arg(value_parser = sweep_parameter_parser())]
    pub x: SweepParameter,
    /// Y, the parameter up: one row per value.
    #[arg(value_parser = sweep_parameter_parser())]
    pub y: SweepParameter,
    /// First X, in X's unit.
    #[arg(long, allow_negative_numbers = true)]
    pub x_from: f64,
    /// Last X.
    #[arg(long, allow_negative_numbers = true)]
    pub x_to: f64,
    /// X step (> 0).
    #[arg(long, allow_negative_numbers = true)]
    pub x_step: f64,
    /// First Y, in Y's unit.
    #[arg(long, allow_negative_numbers = true)]
    pub y_from: f64,
    /// Last Y.
    #[arg(long, allow_negative_numbers = true)]
    pub y_to: f64,
    /// Y step (> 0).
    #[arg(long, allow_negative_numbers = true)]
    pub y_step: f64,
    /// up (each row from low to high X) or down; warm starts make them differ where
    /// the response has several attractors.
    #[arg(long, default_value = "up")]
    pub direction: Direction,
    /// Time dropped at each cell before sampling, s.
    #[arg(long, default_value_t = sweep::DEFAULT_TRANSIENT_S, value_name = "S")]
    pub transient_s: f64,
    /// Poincaré samples per cell (the 0-1 test needs at least 100).
    #[arg(long, default_value_t = 100)]
    pub samples: usize,
    /// Section period: vc (1/f_vc), shaft (60/n) or forcing.
    #[arg(long, default_value = "vc")]
    pub section: SectionPeriod,
    /// Worker threads (default: all cores). The output does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub lanes: super::merge::LanesArgs,
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub shard: ShardArgs,
    /// CSV, one line per cell.
    #[arg(long, value_name = "FILE", default_value = "map.csv")]
    pub out: PathBuf,
    /// Provenance JSON (deterministic: parameters, spec, revision, solver
    /// statistics); defaults to OUT with `.json` as extension.
    #[arg(long, value_name = "FILE")]
    pub provenance: Option<PathBuf>,
    /// Run log JSON (wall time, threads, host); defaults to OUT with `.run.json`.
    #[arg(long, value_name = "FILE")]
    pub run_log: Option<PathBuf>,
}

/// The map's parameter set and spec, validated (every cell) before any work: X and
/// Y are written at every cell, so a `--set` of either is refused.
pub fn map_setup(a: &MapArgs) -> Result<(Params, MapSpec)> {
    let overrides = a.params.overrides()?;
    for (axis, p) in [("X", a.x), ("Y", a.y)] {
        if let Some(o) = overrides.get(p.key()) {
            return Err(ParamError::Contradiction {
                first: Box::new(o.origin.clone()),
                second: Box::new(Origin::Caller(format!(
                    "`bearing map` ({axis} = {})",
                    p.name()
                ))),
                why: format!(
                    "the map sets `{}` at every cell; leave it out of --set",
                    p.key()
                ),
            }
            .into());
        }
    }
    let params = overrides.apply(&Params::load_or_paper(a.params.params.as_deref())?)?;
    let spec = MapSpec {
        x: Axis::grid(a.x, (a.x_from, a.x_to, a.x_step), "x")?,
        y: Axis::grid(a.y, (a.y_from, a.y_to, a.y_step), "y")?,
        direction: a.direction,
        transient_s: a.transient_s,
        samples: a.samples,
        section: a.section,
    };
    spec.validate(&params)?;
    Ok((params, spec))
}

pub fn map_cmd(a: MapArgs) -> Result<()> {
    let (params, spec) = map_setup(&a)?;
    let outputs = checked_outputs(
        a.shard.shard,
        "map",
        &a.out,
        None,
        a.provenance.as_deref(),
        a.run_log.as_deref(),
    )?;
    let width = spec.x.values.len();
    let job = Job {
        campaign: map::campaign(&params, &spec),
        shard: &a.shard,
        params: &a.params,
        out: &a.out,
        outputs,
        threads: a.threads,
        counting: "cells",
    };
    run_job(job, &|rows| rows.len() * width, &|units, progress| {
        let rows = map::run_rows(&params, &spec, units, a.lanes.lanes(), progress)
            .map_err(|e| super::Failure::context(e, "map failed"))?;
        // Rows come back in the order they were asked for.
        Ok(units.iter().zip(&rows).map(|(&u, r)| r.piece(u)).collect())
    })
}
