//! Bifurcation sweeps: for each value of one parameter, the Poincaré values of Y
//! after a transient, and the regime they show.
//!
//! Warm start: each value starts from the previous value's final state, as a sweep
//! on a test rig would, so that sweeping up and down can land on different
//! attractors (the paper's "jumping phenomenon" is this hysteresis). The hand-over
//! is phase-continuous: the previous value runs on to its next whole forcing period,
//! where the unbalance points along +x and the balls stand as at t = 0, and the next
//! value starts from that state at t = 0. (Handing over at the end time itself would
//! turn the unbalance and the cage by (w' - w) t at once, a kick of tens of radians
//! after a few seconds of sweep.) Where Bn is irrational the forcing period is the
//! shaft period and only the unbalance is continuous.
//!
//! Parallelism without changing the answer: the values of one direction are cut into
//! blocks of `block_size` consecutive values, and rayon runs the blocks in parallel.
//! A block's first value is warm-started from a state that depends only on the block:
//! a cold start (the static rest position) run for one transient at the value just
//! before the block. Inside a block the warm start is exact. Since nothing depends on
//! which thread runs which block, the output is byte-identical for any thread count.

use super::classify::Regime;
use super::poincare::SectionPeriod;
use super::run::{static_equilibrium, Simulation};
use super::steady::{aligned_start, observe, Observation};
use crate::config::{ParamError, Params};
use crate::model::RotorBearing;
use crate::solver::{SolverError, Stats};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The parameter a sweep varies, with the unit its values are given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepParameter {
    Speed,
    Gap,
    Eccentricity,
    Mass,
}

impl SweepParameter {
    /// The flat parameter key it sets.
    pub fn key(self) -> &'static str {
        match self {
            SweepParameter::Speed => "speed_rpm",
            SweepParameter::Gap => "gap_um",
            SweepParameter::Eccentricity => "eccentricity_um",
            SweepParameter::Mass => "mass_kg",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            SweepParameter::Speed => "rpm",
            SweepParameter::Gap => "µm",
            SweepParameter::Eccentricity => "µm",
            SweepParameter::Mass => "kg",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            SweepParameter::Speed => "speed",
            SweepParameter::Gap => "gap",
            SweepParameter::Eccentricity => "eccentricity",
            SweepParameter::Mass => "mass",
        }
    }
}

impl std::str::FromStr for SweepParameter {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "speed" => Ok(SweepParameter::Speed),
            "gap" => Ok(SweepParameter::Gap),
            "eccentricity" => Ok(SweepParameter::Eccentricity),
            "mass" => Ok(SweepParameter::Mass),
            _ => Err(format!(
                "`{s}` cannot be swept: allowed are speed (rpm), gap (µm), eccentricity (µm), mass (kg)"
            )),
        }
    }
}

/// Which way a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    #[default]
    Up,
    Down,
    Both,
}

impl Direction {
    pub fn name(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
            Direction::Both => "both",
        }
    }
}

impl std::str::FromStr for Direction {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "up" => Ok(Direction::Up),
            "down" => Ok(Direction::Down),
            "both" => Ok(Direction::Both),
            _ => Err(format!("direction `{s}`: allowed are up, down, both")),
        }
    }
}

/// What to sweep and how to sample each value. Deserialised from the figure specs
/// (`figures/specs.toml`), with the CLI's defaults: up, the VC section, a fixed load.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepSpec {
    pub parameter: SweepParameter,
    /// First and last value and step, in the parameter's unit.
    pub from: f64,
    pub to: f64,
    pub step: f64,
    #[serde(default)]
    pub direction: Direction,
    /// Time dropped at each value before sampling, s.
    pub transient_s: f64,
    /// Poincaré samples per value.
    pub samples: usize,
    #[serde(default = "vc_section")]
    pub section: SectionPeriod,
    /// Values per parallel block.
    pub block_size: usize,
    /// Mass sweeps only: the radial load follows the rotor's weight, W = m g, at
    /// every mass (otherwise it stays at the parameter set's value).
    #[serde(default)]
    pub load_follows_weight: bool,
}

fn vc_section() -> SectionPeriod {
    SectionPeriod::Vc
}

/// A sweep specification that cannot run; bad input.
#[derive(Debug, thiserror::Error)]
pub enum SpecError {
    #[error("sweep: --{name} = {value}: {allowed}")]
    Bad {
        name: &'static str,
        value: String,
        allowed: String,
    },
    #[error("sweep value {value} {unit}: {source}")]
    Value {
        value: f64,
        unit: &'static str,
        source: ParamError,
    },
}

/// Default transient per value, s. The free motion decays as exp(-c t / 2m), 208/s
/// for the paper's 250 N s/m on 0.6 kg, so 0.2 s leaves exp(-42) of a start error;
/// with warm starts the error is a step's change of the attractor, smaller still.
/// Long-lived transients near bifurcations are what the up/down comparison shows.
pub const DEFAULT_TRANSIENT_S: f64 = 0.2;

/// Default values per parallel block: 121 speeds of Fig. 4 make 16 blocks per
/// direction, enough to keep 2 cores busy, while keeping 7 of 8 warm starts exact.
pub const DEFAULT_BLOCK_SIZE: usize = 8;

/// Fewest Poincaré samples per value that can be classified.
pub const MIN_SAMPLES: usize = 16;

/// Most values one sweep may have (a guard against a mistyped step).
pub const MAX_VALUES: usize = 100_000;

impl SweepSpec {
    /// The values of the sweep, in increasing order: `from + i step` up to `to`
    /// (within a millionth of a step, so that 0..6000 step 50 ends at 6000).
    /// Each value is rounded to 1e-12 so that 0.1-steps print as 0.3, not
    /// 0.30000000000000004, in the output and in the parameter set.
    pub fn values(&self) -> Vec<f64> {
        let n = ((self.to - self.from) / self.step + 1e-6).floor() as usize + 1;
        (0..n)
            .map(|i| ((self.from + i as f64 * self.step) * 1e12).round() / 1e12)
            .collect()
    }

    fn directions(&self) -> Vec<Direction> {
        match self.direction {
            Direction::Both => vec![Direction::Up, Direction::Down],
            d => vec![d],
        }
    }

    /// Number of (value, direction) points the sweep evaluates.
    pub fn total_points(&self) -> usize {
        self.values().len() * self.directions().len()
    }

    /// Check the spec and every value as a parameter set, before any work starts.
    pub fn validate(&self, params: &Params) -> Result<(), SpecError> {
        let bad = |name, value: f64, allowed: &str| SpecError::Bad {
            name,
            value: value.to_string(),
            allowed: allowed.to_string(),
        };
        if !self.from.is_finite() {
            return Err(bad("from", self.from, "must be a finite number"));
        }
        if !(self.to.is_finite() && self.to >= self.from) {
            return Err(bad(
                "to",
                self.to,
                &format!("must be finite and ≥ --from = {}", self.from),
            ));
        }
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(bad("step", self.step, "must be a finite number > 0"));
        }
        if (self.to - self.from) / self.step > MAX_VALUES as f64 {
            return Err(bad(
                "step",
                self.step,
                &format!(
                    "gives more than {MAX_VALUES} values from {} to {}",
                    self.from, self.to
                ),
            ));
        }
        if !(self.transient_s.is_finite() && self.transient_s >= 0.0) {
            return Err(bad(
                "transient-s",
                self.transient_s,
                "must be a finite number ≥ 0 s",
            ));
        }
        if !(MIN_SAMPLES..=1_000_000).contains(&self.samples) {
            return Err(bad(
                "samples",
                self.samples as f64,
                &format!(
                    "must be between {MIN_SAMPLES} and 1000000 (a VC section needs two forcing \
                     periods of 7 points to show a period, and the Lyapunov estimate a few \
                     intervals; the 0-1 test needs 100)"
                ),
            ));
        }
        if self.block_size == 0 {
            return Err(bad("block-size", 0.0, "must be at least 1"));
        }
        if self.load_follows_weight && self.parameter != SweepParameter::Mass {
            return Err(SpecError::Bad {
                name: "load-follows-weight",
                value: self.parameter.name().to_string(),
                allowed: "only with a mass sweep".to_string(),
            });
        }
        for v in [
            self.from,
            *self.values().last().expect("at least one value"),
        ] {
            self.params_at(params, v)?;
        }
        Ok(())
    }

    /// The parameter set at one value of the sweep.
    pub fn params_at(&self, params: &Params, value: f64) -> Result<Params, SpecError> {
        let err = |source| SpecError::Value {
            value,
            unit: self.parameter.unit(),
            source,
        };
        let p = params
            .set(self.parameter.key(), &format!("{value:?}"))
            .map_err(err)?;
        if self.load_follows_weight {
            let weight = value * crate::model::STANDARD_GRAVITY;
            return p.set("radial_load_n", &format!("{weight:?}")).map_err(err);
        }
        Ok(p)
    }
}

/// The result at one value in one direction.
#[derive(Debug, Clone, Serialize)]
pub struct PointResult {
    pub value: f64,
    pub direction: Direction,
    /// Y at the section instants, m.
    pub section_y: Vec<f64>,
    pub regime: Regime,
    /// 0-1 test K of the section series.
    pub k01: f64,
    /// Largest Lyapunov exponent, 1/s.
    pub lyapunov: f64,
    /// Range of Y over the sampled steady state, m.
    pub y_min: f64,
    pub y_max: f64,
    #[serde(skip)]
    pub stats: Stats,
}

impl PointResult {
    fn from_observation(value: f64, direction: Direction, o: Observation) -> PointResult {
        PointResult {
            value,
            direction,
            section_y: o.section.iter().map(|s| s[1]).collect(),
            regime: o.regime,
            k01: o.k01,
            lyapunov: o.lyapunov,
            y_min: o.y_min,
            y_max: o.y_max,
            stats: o.stats,
        }
    }
}

/// A finished sweep: the points in output order (up then down, each in its own
/// sweep order), the parameters and spec, and what it cost.
#[derive(Debug, Clone)]
pub struct SweepResult {
    pub params: Params,
    pub spec: SweepSpec,
    pub points: Vec<PointResult>,
    /// Solver statistics summed over all values (wall = summed solver time).
    pub stats: Stats,
    /// Wall time of the whole sweep.
    pub wall: Duration,
    pub threads: usize,
}

/// Evaluate one value: warm-start from state `start` at t = 0, drop the transient,
/// observe the section. Returns the result and the hand-over state for the next
/// value: the state at the first whole forcing period after the observation.
pub fn sweep_point(
    params: &Params,
    spec: &SweepSpec,
    value: f64,
    direction: Direction,
    start: [f64; 4],
) -> Result<(PointResult, [f64; 4]), SweepError> {
    let p = spec.params_at(params, value)?;
    let mut sim = Simulation::from_state(&p, 0.0, start);
    let obs = observe(&mut sim, &p, spec.transient_s, spec.section, spec.samples)?;
    let handover = hand_over(&mut sim)?;
    Ok((
        PointResult::from_observation(value, direction, obs),
        handover,
    ))
}

/// Run on to the next whole forcing period and return the state there.
fn hand_over(sim: &mut Simulation) -> Result<[f64; 4], SolverError> {
    let t = aligned_start(&sim.model, sim.t());
    sim.advance_to(t)
}

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error(transparent)]
    Spec(#[from] SpecError),
    #[error(transparent)]
    Solver(#[from] SolverError),
}

/// A cold start at `value`: the static rest position, at rest (at t = 0).
pub fn cold_start(params: &Params, spec: &SweepSpec, value: f64) -> Result<[f64; 4], SweepError> {
    let p = spec.params_at(params, value)?;
    let q = static_equilibrium(&RotorBearing::from_params(&p), 0.0);
    Ok([q[0], q[1], 0.0, 0.0])
}

/// Run the sweep; `progress(done, total)` is called as values finish (from any
/// thread). Uses the current rayon pool.
pub fn run_sweep(
    params: &Params,
    spec: &SweepSpec,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SweepResult, SweepError> {
    spec.validate(params)?;
    let started = Instant::now();
    let values = spec.values();
    // Work items: (direction, block of values in sweep order, value before the block).
    let mut blocks: Vec<(Direction, Vec<f64>, Option<f64>)> = vec![];
    for dir in spec.directions() {
        let ordered: Vec<f64> = match dir {
            Direction::Down => values.iter().rev().copied().collect(),
            _ => values.clone(),
        };
        for (b, chunk) in ordered.chunks(spec.block_size).enumerate() {
            let before = (b > 0).then(|| ordered[b * spec.block_size - 1]);
            blocks.push((dir, chunk.to_vec(), before));
        }
    }
    let total = spec.total_points();
    let done = AtomicUsize::new(0);
    let results: Result<Vec<Vec<PointResult>>, SweepError> = blocks
        .par_iter()
        .map(|(dir, chunk, before)| {
            let mut state = match before {
                None => cold_start(params, spec, chunk[0])?,
                Some(prev) => {
                    // Lead-in: settle at the previous value from a cold start.
                    let mut sim = Simulation::from_state(
                        &spec.params_at(params, *prev)?,
                        0.0,
                        cold_start(params, spec, *prev)?,
                    );
                    sim.advance_to(spec.transient_s)?;
                    hand_over(&mut sim)?
                }
            };
            let mut out = Vec::with_capacity(chunk.len());
            for &v in chunk {
                let (point, end) = sweep_point(params, spec, v, *dir, state)?;
                state = end;
                out.push(point);
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            }
            Ok(out)
        })
        .collect();
    let points: Vec<PointResult> = results?.into_iter().flatten().collect();
    let stats = points
        .iter()
        .fold(Stats::default(), |acc, p| acc.merged(p.stats));
    Ok(SweepResult {
        params: params.clone(),
        spec: spec.clone(),
        points,
        stats,
        wall: started.elapsed(),
        threads: rayon::current_num_threads(),
    })
}

impl SweepResult {
    fn param_header(&self) -> String {
        format!(
            "{}_{}",
            self.spec.parameter.name(),
            unit_ascii(self.spec.parameter)
        )
    }

    /// Poincaré samples: parameter (its unit), direction, sample index, Y (m).
    pub fn samples_csv(&self) -> String {
        let mut s = format!("{},direction,sample,y_m\n", self.param_header());
        for p in &self.points {
            for (k, y) in p.section_y.iter().enumerate() {
                let _ = writeln!(s, "{},{},{},{:e}", p.value, p.direction.name(), k, y);
            }
        }
        s
    }

    /// One row per value and direction.
    pub fn table_csv(&self) -> String {
        let mut s = format!(
            "{},direction,class,period,k01,lyapunov_per_s,y_min_m,y_max_m\n",
            self.param_header()
        );
        for p in &self.points {
            let period = match p.regime {
                Regime::Periodic { period } => period.to_string(),
                _ => String::new(),
            };
            let _ = writeln!(
                s,
                "{},{},{},{},{:.4},{:.4e},{:e},{:e}",
                p.value,
                p.direction.name(),
                p.regime.short_name(),
                period,
                p.k01,
                p.lyapunov,
                p.y_min,
                p.y_max
            );
        }
        s
    }

    /// Parameters, spec, solver settings and statistics, version, revision, timing.
    /// Everything but `wall_s` and `threads` is deterministic.
    pub fn provenance_json(&self) -> serde_json::Value {
        serde_json::json!({
            "program": "bearing-dynamics",
            "version": env!("CARGO_PKG_VERSION"),
            "git_revision": crate::provenance::git_revision(),
            "params": self.params,
            "sweep": self.spec,
            "section_note": "Y sampled at t_k = t_0 + k T, t_0 a whole number of forcing periods after the transient",
            "solver": {
                "method": "Dormand-Prince 5(4), PI step control, dense output",
                "rel_tol": self.params.solver.rel_tol,
                "abs_tol_nm": self.params.solver.abs_tol_nm,
                "statistics": self.stats,
            },
            "points": self.points.len(),
            "threads": self.threads,
            "wall_s": self.wall.as_secs_f64(),
        })
    }
}

fn unit_ascii(p: SweepParameter) -> &'static str {
    match p {
        SweepParameter::Speed => "rpm",
        SweepParameter::Gap | SweepParameter::Eccentricity => "um",
        SweepParameter::Mass => "kg",
    }
}
