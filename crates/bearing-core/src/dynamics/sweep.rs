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
//! The warm-start chain is a [`Chain`], an iterator of points that can be stopped
//! after any point and resumed from its hand-over state; the sweep runs one per
//! block, the dashboard's speed strip one over the whole strip.
//!
//! Parallelism without changing the answer: the values of one direction are cut into
//! blocks of `block_size` consecutive values ([`SweepSpec::blocks`]), and rayon runs
//! the blocks in parallel. A block's first value is warm-started from a state that
//! depends only on the block ([`Start::LeadIn`]): a cold start (the static rest
//! position) run for one transient at the value just before the block. Inside a
//! block the warm start is exact. Since nothing depends on which thread runs which
//! block, the output is byte-identical for any thread count (and a sweep sharded by
//! whole blocks is the same sweep).

use crate::config::{fmt_num, table, ParamError, Params, Value};
use crate::dynamics::lanes::{now, run_in_lanes, Seat};
use crate::dynamics::observe::{aligned_start, observe_seated, Observation};
use crate::dynamics::poincare::SectionPeriod;
use crate::dynamics::run::{static_equilibrium, Simulation};
use crate::dynamics::AnalysisError;
use crate::model::{RotorBearing, State};
use crate::naming::{Fields, Naming};
use crate::solver::{SolverError, Stats};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The parameter a sweep varies: a handle on a sweepable entry of the parameter
/// table ([`table::sweepable`]), which gives its key, unit and short name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepParameter {
    /// Index into [`table::PARAMS`].
    index: usize,
}

impl SweepParameter {
    /// The shaft speed (the dashboard's strip, most of the figures).
    pub const SPEED: SweepParameter = SweepParameter::of_key("speed_rpm");
    /// The diametral gap (the paper's Fig. 11).
    pub const GAP: SweepParameter = SweepParameter::of_key("gap_um");
    /// The rotor mass (`load_follows_weight` applies to it).
    pub const MASS: SweepParameter = SweepParameter::of_key("mass_kg");

    /// The handle of a sweepable key; a key that is not in the table or not
    /// sweepable does not build (const evaluation panics).
    const fn of_key(key: &str) -> SweepParameter {
        let index = table::index_of(key);
        assert!(table::PARAMS[index].sweep.is_some(), "key is not sweepable");
        SweepParameter { index }
    }

    /// Every sweepable parameter, in file order.
    pub fn all() -> impl Iterator<Item = SweepParameter> {
        table::PARAMS
            .iter()
            .enumerate()
            .filter(|(_, p)| p.sweep.is_some())
            .map(|(index, _)| SweepParameter { index })
    }

    /// Its entry in the parameter table.
    pub fn param(self) -> &'static table::Param {
        &table::PARAMS[self.index]
    }

    /// The flat parameter key it sets (`speed_rpm`).
    pub fn key(self) -> &'static str {
        self.param().key
    }

    /// The unit of its values (`rpm`, `µm`), as the parameter table gives it.
    pub fn unit(self) -> &'static str {
        self.param().unit
    }

    /// The short name of `bearing sweep NAME` (`speed`).
    pub fn name(self) -> &'static str {
        self.param().sweep.expect("a SweepParameter is sweepable")
    }
}

impl Serialize for SweepParameter {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for SweepParameter {
    /// From its short name (`"speed"`), as written in spec files.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}

impl std::str::FromStr for SweepParameter {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        SweepParameter::all()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                let allowed: Vec<String> = SweepParameter::all()
                    .map(|p| format!("{} ({})", p.name(), p.param().unit))
                    .collect();
                format!(
                    "`{}` cannot be swept: allowed are {}",
                    table::clip(s),
                    allowed.join(", ")
                )
            })
    }
}

/// Which way a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// From the lowest value to the highest (the default).
    #[default]
    Up,
    /// From the highest value to the lowest.
    Down,
    /// Up, then down: two chains over the same values, to compare.
    Both,
}

crate::named_enum!(Direction, "direction", { Up => "up", Down => "down", Both => "both" });

/// What to sweep and how to sample each value. Deserialised from the figure specs
/// (`figures/specs.toml`), with the CLI's defaults: up, the VC section, a fixed load.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepSpec {
    /// The parameter swept.
    pub parameter: SweepParameter,
    /// The lowest value, in the parameter's unit.
    pub from: f64,
    /// The highest value, at least `from` ([`SweepSpec::values`] says when it is
    /// included).
    pub to: f64,
    /// The spacing of the values, > 0.
    pub step: f64,
    /// Which way the warm-started chain runs (up by default).
    #[serde(default)]
    pub direction: Direction,
    /// Time dropped at each value before sampling, s.
    pub transient_s: f64,
    /// Poincaré samples per value.
    pub samples: usize,
    /// The period of the Poincaré section (the VC period by default).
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

/// A sweep specification that cannot run; bad input. It names the spec's fields
/// (`from`, `transient_s`); [`SpecError::render`] names them otherwise.
#[derive(Debug)]
pub enum SpecError {
    /// Field `name` = `value` is not allowed: `allowed` says what is.
    Bad {
        /// The spec's field (`step`, `transient_s`).
        name: &'static str,
        /// The value given, formatted.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// `to` is below `from`: values are given low to high.
    Descending {
        /// The field `from`.
        from: f64,
        /// The field `to`.
        to: f64,
    },
    /// The parameter error is part of the message, not a `source`: printed once.
    Value {
        /// The swept value.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// What is wrong with the parameter set at that value.
        error: Box<ParamError>,
    },
}

impl SpecError {
    /// The message, naming the spec's fields through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        match self {
            SpecError::Bad {
                name,
                value,
                allowed,
            } => format!("sweep: {} = {value}: {allowed}", n.field(name)),
            SpecError::Descending { from, to } => {
                let (from, to) = (fmt_num(*from), fmt_num(*to));
                format!(
                    "sweep: {} = {to}: must be ≥ {} = {from} (values are given low to high); \
                     to sweep from {from} down to {to}, give {}",
                    n.field("to"),
                    n.field("from"),
                    n.settings(&[("from", &to), ("to", &from), ("direction", "down")])
                )
            }
            SpecError::Value { value, unit, error } => {
                format!(
                    "sweep value {} {unit}: {}",
                    fmt_num(*value),
                    error.render(n)
                )
            }
        }
    }
}

impl std::fmt::Display for SpecError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

impl std::error::Error for SpecError {}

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

/// How many values `from + i step` lie in `from..=to` (`to` counted within a
/// billionth of a step, as [`SweepSpec::values`] counts it), as a float so that a
/// mistyped step cannot overflow it.
pub fn grid_len(from: f64, to: f64, step: f64) -> f64 {
    ((to - from) / step + 1e-9).floor() + 1.0
}

impl SweepSpec {
    /// The values of the sweep, in increasing order: `from + i step` up to `to`,
    /// never past it. `to` itself is included when it lies within a billionth of a
    /// step of the grid (0..0.3 step 0.1 ends at 0.3 although 0.3 / 0.1 is
    /// 2.9999999999999996 in floating point). Each value is rounded to 1e-12 so that
    /// 0.1-steps print as 0.3, not 0.30000000000000004, in the output and in the
    /// parameter set, and clamped to `to` against that rounding.
    pub fn values(&self) -> Vec<f64> {
        let n = grid_len(self.from, self.to, self.step) as usize;
        (0..n)
            .map(|i| (((self.from + i as f64 * self.step) * 1e12).round() / 1e12).min(self.to))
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
    ///
    /// # Errors
    ///
    /// The first thing refused: the grid ([`SpecError::Bad`] for a `from` or `to`
    /// that is not finite, or a `step` that is not a finite number > 0 or gives more
    /// than [`MAX_VALUES`] values; [`SpecError::Descending`] for `to < from`); then
    /// [`SpecError::Bad`] for a negative or non-finite `transient_s`, `samples`
    /// outside [`MIN_SAMPLES`] to 1000000, a `block_size` of 0, or
    /// `load_follows_weight` on a sweep that is not of the mass; then
    /// [`SpecError::Value`] for the first value at which the parameter set is not
    /// valid.
    pub fn validate(&self, params: &Params) -> Result<(), SpecError> {
        self.check_grid()?;
        let bad = |name, value: f64, allowed: &str| SpecError::Bad {
            name,
            value: fmt_num(value),
            allowed: allowed.to_string(),
        };
        if !(self.transient_s.is_finite() && self.transient_s >= 0.0) {
            return Err(bad(
                "transient_s",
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
            return Err(bad("block_size", 0.0, "must be at least 1"));
        }
        if self.load_follows_weight && self.parameter != SweepParameter::MASS {
            return Err(SpecError::Bad {
                name: "load_follows_weight",
                value: self.parameter.name().to_string(),
                allowed: "only with a mass sweep".to_string(),
            });
        }
        // Every value, not only the ends: a cross-constraint need not be monotonic
        // in the swept key, and a set is validated in microseconds.
        for v in self.values() {
            self.params_at(params, v)?;
        }
        Ok(())
    }

    /// What the plan of the work needs, without a parameter set: the grid
    /// ([`SweepSpec::values`] finite, in order, at most [`MAX_VALUES`]) and a block
    /// size, so that [`SweepSpec::blocks`] is small. [`SweepSpec::validate`] checks
    /// this and more.
    ///
    /// # Errors
    /// The first field that is not allowed.
    pub fn check_plan(&self) -> Result<(), SpecError> {
        self.check_grid()?;
        if self.block_size == 0 {
            return Err(SpecError::Bad {
                name: "block_size",
                value: "0".into(),
                allowed: "must be at least 1".into(),
            });
        }
        Ok(())
    }

    /// `from`, `to`, `step`: finite, in order, not too many values.
    fn check_grid(&self) -> Result<(), SpecError> {
        let bad = |name, value: f64, allowed: String| SpecError::Bad {
            name,
            value: fmt_num(value),
            allowed,
        };
        let (from, to) = (fmt_num(self.from), fmt_num(self.to));
        if !self.from.is_finite() {
            return Err(bad("from", self.from, "must be a finite number".into()));
        }
        if !self.to.is_finite() {
            return Err(bad("to", self.to, "must be a finite number".into()));
        }
        if self.to < self.from {
            return Err(SpecError::Descending {
                from: self.from,
                to: self.to,
            });
        }
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(bad("step", self.step, "must be a finite number > 0".into()));
        }
        if grid_len(self.from, self.to, self.step) > MAX_VALUES as f64 {
            return Err(bad(
                "step",
                self.step,
                format!("gives more than {MAX_VALUES} values from {from} to {to}"),
            ));
        }
        Ok(())
    }

    /// The parameter set at one value of the sweep: the swept field written through
    /// its table entry (typed, no text round trip), validated.
    ///
    /// # Errors
    ///
    /// [`SpecError::Value`]: the parameter cannot take `value`, or the set with it
    /// is not valid ([`Params::validate`]).
    pub fn params_at(&self, params: &Params, value: f64) -> Result<Params, SpecError> {
        let err = |error| SpecError::Value {
            value,
            unit: self.parameter.unit(),
            error: Box::new(error),
        };
        let mut p = params.clone();
        self.parameter
            .param()
            .set(&mut p, Value::Real(value))
            .map_err(err)?;
        if self.load_follows_weight {
            p.operating.radial_load_n = value * crate::model::STANDARD_GRAVITY;
        }
        p.validate().map_err(err)?;
        Ok(p)
    }
}

/// The result at one value in one direction.
#[derive(Debug, Clone, Serialize)]
pub struct PointResult {
    /// The swept parameter's value, in its unit.
    pub value: f64,
    /// The direction of the chain it was reached in ([`Direction::Up`] or
    /// [`Direction::Down`]).
    pub direction: Direction,
    /// The section and what was measured on it.
    pub obs: Observation,
    /// The state the next value starts from: this value's at the first whole
    /// forcing period after the observation (t = 0 of the next value). A chain
    /// resumed from here ([`Start::Warm`]) goes on as if it had never stopped.
    #[serde(skip)]
    pub handover: State,
}

/// A finished sweep: the points in output order (up then down, each in its own
/// sweep order), the parameters and spec, and what it cost. Its reports (CSV,
/// provenance JSON) are in `bearing_campaign::report`.
#[derive(Debug, Clone)]
pub struct SweepResult {
    /// The parameter set the sweep was given (each point sets the swept parameter
    /// to its own value in it).
    pub params: Params,
    /// The sweep as asked.
    pub spec: SweepSpec,
    /// One per value and direction, in output order.
    pub points: Vec<PointResult>,
    /// Solver statistics of the observations summed over all values (wall =
    /// summed solver time).
    pub stats: Stats,
    /// Wall time of the whole sweep.
    pub wall: Duration,
    /// Threads of the rayon pool it ran on.
    pub threads: usize,
}

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// Bad input: a value the parameter set cannot take, or a spec that cannot run.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// A run that failed: its integration, or what was measured on it.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

impl SweepError {
    /// The message, naming the spec's fields through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        match self {
            SweepError::Spec(e) => e.render(n),
            SweepError::Analysis(e) => e.to_string(),
        }
    }
}

impl From<SolverError> for SweepError {
    fn from(e: SolverError) -> Self {
        SweepError::Analysis(e.into())
    }
}

/// Evaluate one value: warm-start from state `start` at t = 0, drop the transient,
/// observe the section ([`crate::dynamics::observe::observe`]), and run on to the hand-over state for the
/// next value.
///
/// # Errors
///
/// A value the spec refuses, or a run that failed.
pub fn sweep_point(
    params: &Params,
    spec: &SweepSpec,
    value: f64,
    direction: Direction,
    start: State,
) -> Result<PointResult, SweepError> {
    now(point_seated(params, spec, value, direction, start, None))
}

/// [`sweep_point`] in the lane `seat` if there is one.
async fn point_seated(
    params: &Params,
    spec: &SweepSpec,
    value: f64,
    direction: Direction,
    start: State,
    seat: Option<&Seat>,
) -> Result<PointResult, SweepError> {
    let p = spec.params_at(params, value)?;
    let mut sim = Simulation::seated(&p, 0.0, start, seat);
    let obs = observe_seated(&mut sim, &p, spec.transient_s, spec.section, spec.samples).await?;
    let handover = hand_over(&mut sim).await?;
    Ok(PointResult {
        value,
        direction,
        obs,
        handover,
    })
}

/// Run on to the next whole forcing period and return the state there.
async fn hand_over(sim: &mut Simulation) -> Result<State, SolverError> {
    let t = aligned_start(&sim.model, sim.t());
    sim.advance(t).await
}

/// A cold start at `value`: the static rest position, at rest (at t = 0).
///
/// # Errors
///
/// A value the spec refuses.
pub fn cold_start(params: &Params, spec: &SweepSpec, value: f64) -> Result<State, SweepError> {
    let p = spec.params_at(params, value)?;
    let q = static_equilibrium(&RotorBearing::from_params(&p), 0.0);
    Ok([q[0], q[1], 0.0, 0.0])
}

/// Where a chain's next value starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// A cold start at the value itself ([`cold_start`]).
    Cold,
    /// The lead-in of a block: a cold start at `before`, the value just before the
    /// block, settled for one transient and handed over. It depends only on the
    /// block, so blocks can run in any order, on any thread.
    LeadIn {
        /// The value just before the block.
        before: f64,
    },
    /// A hand-over state ([`PointResult::handover`]): the chain goes on from an
    /// earlier point.
    Warm(State),
}

impl Start {
    /// The state at t = 0 of `value`, the lead-in run in the lane `seat` if any.
    async fn state(
        self,
        params: &Params,
        spec: &SweepSpec,
        value: f64,
        seat: Option<&Seat>,
    ) -> Result<State, SweepError> {
        match self {
            Start::Cold => cold_start(params, spec, value),
            Start::LeadIn { before } => {
                let mut sim = Simulation::seated(
                    &spec.params_at(params, before)?,
                    0.0,
                    cold_start(params, spec, before)?,
                    seat,
                );
                sim.advance(spec.transient_s).await?;
                Ok(hand_over(&mut sim).await?)
            }
            Start::Warm(state) => Ok(state),
        }
    }
}

/// The warm-start chain: values evaluated one at a time ([`sweep_point`]), each
/// from the previous value's hand-over state, the first from a [`Start`]. An
/// iterator, so that its caller decides when to go on: a sweep block collects it, the
/// dashboard's strip checks between points whether it is still wanted, and a chain
/// stopped at any point resumes bit for bit from the last point's
/// [`PointResult::handover`] ([`Start::Warm`]).
///
/// After a failed point the chain goes on with a cold start at the next value (a
/// diverged state is no start), which is what the dashboard wants; a sweep stops at
/// the first error instead.
#[derive(Debug, Clone)]
pub struct Chain<'a> {
    params: &'a Params,
    spec: &'a SweepSpec,
    direction: Direction,
    values: std::vec::IntoIter<f64>,
    start: Start,
    seat: Option<Seat>,
}

impl<'a> Chain<'a> {
    /// The chain through `values` in the given order (the sweep order of
    /// `direction`), all of `params` but the swept parameter held, sampled as `spec`
    /// says (its range and direction are not used). A two-parameter map is a chain
    /// per row: `params` at the row's value of the other parameter.
    pub fn new(
        params: &'a Params,
        spec: &'a SweepSpec,
        direction: Direction,
        values: impl IntoIterator<Item = f64>,
        start: Start,
    ) -> Chain<'a> {
        let values: Vec<f64> = values.into_iter().collect();
        Chain {
            params,
            spec,
            direction,
            values: values.into_iter(),
            start,
            seat: None,
        }
    }

    /// The chain with its runs in the lane `seat` (none: their own integrators).
    pub(crate) fn seated(mut self, seat: Option<Seat>) -> Chain<'a> {
        self.seat = seat;
        self
    }

    /// Where the next value will start from.
    pub fn next_start(&self) -> Start {
        self.start
    }

    /// Values not yet evaluated.
    pub fn remaining(&self) -> &[f64] {
        self.values.as_slice()
    }

    /// The next point, waiting for the lane's steps if the chain sits in one: the
    /// one body of [`Iterator::next`] and of the chains in lanes.
    pub(crate) async fn next_point(&mut self) -> Option<Result<PointResult, SweepError>> {
        let value = self.values.next()?;
        // Cold unless this point succeeds (also when it panics, for a caller that
        // catches panics and goes on).
        let start = std::mem::replace(&mut self.start, Start::Cold);
        let seat = self.seat.as_ref();
        let point = match start.state(self.params, self.spec, value, seat).await {
            Ok(s) => point_seated(self.params, self.spec, value, self.direction, s, seat).await,
            Err(e) => Err(e),
        };
        if let Ok(p) = &point {
            self.start = Start::Warm(p.handover);
        }
        Some(point)
    }
}

impl Iterator for Chain<'_> {
    type Item = Result<PointResult, SweepError>;

    fn next(&mut self) -> Option<Self::Item> {
        now(self.next_point())
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        self.values.size_hint()
    }
}

/// A block of a sweep: consecutive values of one direction, in sweep order, with
/// where the first starts ([`Start::Cold`] for the first block of a direction, else
/// [`Start::LeadIn`]). Blocks are independent, so any subset (a shard) can run
/// anywhere; the sweep's points are the blocks' points in [`SweepSpec::blocks`]
/// order.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// The direction of the chain the block is part of ([`Direction::Up`] or
    /// [`Direction::Down`]).
    pub direction: Direction,
    /// The values, in the order they run.
    pub values: Vec<f64>,
    /// Where the first value starts from.
    pub start: Start,
}

impl Block {
    /// The block's warm-start chain.
    pub fn chain<'a>(&self, params: &'a Params, spec: &'a SweepSpec) -> Chain<'a> {
        Chain::new(
            params,
            spec,
            self.direction,
            self.values.iter().copied(),
            self.start,
        )
    }
}

impl SweepSpec {
    /// The sweep cut into blocks of `block_size` values, up before down (see the
    /// module docs).
    pub fn blocks(&self) -> Vec<Block> {
        let values = self.values();
        let mut blocks = vec![];
        for direction in self.directions() {
            let ordered: Vec<f64> = match direction {
                Direction::Down => values.iter().rev().copied().collect(),
                _ => values.clone(),
            };
            for (b, chunk) in ordered.chunks(self.block_size).enumerate() {
                let start = match b {
                    0 => Start::Cold,
                    _ => Start::LeadIn {
                        before: ordered[b * self.block_size - 1],
                    },
                };
                blocks.push(Block {
                    direction,
                    values: chunk.to_vec(),
                    start,
                });
            }
        }
        blocks
    }
}

/// One warm-started chain to run: a sweep's block or a map's row.
#[derive(Debug, Clone)]
pub struct ChainJob<'a> {
    /// Everything but the swept parameter.
    pub params: &'a Params,
    /// How the values are sampled (its range and direction are not used).
    pub spec: &'a SweepSpec,
    /// The sweep order the values are in.
    pub direction: Direction,
    /// The values, in the order they run.
    pub values: &'a [f64],
    /// Where the first starts.
    pub start: Start,
}

/// What a chain gave: its points, up to the first that failed (with its error),
/// or `None` if `stop()` stopped it.
pub type ChainOutcome = Option<Result<Vec<PointResult>, (Vec<PointResult>, SweepError)>>;

/// Run `jobs` on the current rayon pool, `lanes` chains per thread (one of
/// [`crate::dynamics::lanes::LANE_COUNTS`]; 1 is the one-trajectory path, a chain
/// per rayon task), and give each chain's outcome in the order of `jobs`. `progress()` after each point that
/// succeeded; `stop()` is asked before each point, and a chain it stops ends there.
/// The outcomes are the same bits for any `lanes` and any thread count
/// (with fewer chains per thread than `lanes`, at the largest lane count of
/// [`crate::dynamics::lanes::LANE_COUNTS`] they fill).
///
/// # Panics
///
/// If `lanes` is not one of [`crate::dynamics::lanes::LANE_COUNTS`] (the callers
/// validate it).
pub fn run_chains(
    jobs: &[ChainJob<'_>],
    lanes: usize,
    progress: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Vec<ChainOutcome> {
    run_in_lanes(jobs.len(), lanes, &|j, seat| {
        Box::pin(chain_points(&jobs[j], seat, progress, stop))
    })
}

/// A chain's points, one after the other; the one body of every chain, in a lane
/// or not.
async fn chain_points(
    job: &ChainJob<'_>,
    seat: Option<Seat>,
    progress: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> ChainOutcome {
    let mut chain = Chain::new(
        job.params,
        job.spec,
        job.direction,
        job.values.iter().copied(),
        job.start,
    )
    .seated(seat);
    let mut points = Vec::with_capacity(job.values.len());
    while !chain.remaining().is_empty() {
        if stop() {
            return None;
        }
        match chain.next_point().await? {
            Ok(p) => {
                points.push(p);
                progress();
            }
            Err(e) => return Some(Err((points, e))),
        }
    }
    Some(Ok(points))
}

/// Run the sweep; `progress(done, total)` is called as values finish (from any
/// thread). Uses the current rayon pool, one block per task, `lanes` blocks per
/// thread ([`run_chains`]; the same bits for any).
///
/// # Errors
///
/// A spec or a value that cannot run, found before any work
/// ([`SweepError::Spec`]), or a run that failed ([`SweepError::Analysis`]).
pub fn run_sweep(
    params: &Params,
    spec: &SweepSpec,
    lanes: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SweepResult, SweepError> {
    spec.validate(params)?;
    let started = Instant::now();
    let all: Vec<usize> = (0..spec.blocks().len()).collect();
    let points: Vec<PointResult> = run_blocks(params, spec, &all, lanes, progress)?
        .into_iter()
        .flatten()
        .collect();
    let stats = points
        .iter()
        .fold(Stats::default(), |acc, p| acc.merged(p.obs.stats));
    Ok(SweepResult {
        params: params.clone(),
        spec: spec.clone(),
        points,
        stats,
        wall: started.elapsed(),
        threads: rayon::current_num_threads(),
    })
}

/// The blocks `units` (indices into [`SweepSpec::blocks`], increasing), each a
/// warm-started [`Chain`], computed in parallel ([`run_chains`], `lanes` per
/// thread), their points returned per block in the order of `units`;
/// `progress(done, total)` as points finish, `total` the points of these blocks.
/// [`run_sweep`] runs every block; a shard of a campaign runs its own. The spec
/// must have been validated.
///
/// # Errors
/// The first point of a block that fails ([`SweepError::Analysis`]).
pub fn run_blocks(
    params: &Params,
    spec: &SweepSpec,
    units: &[usize],
    lanes: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Vec<PointResult>>, SweepError> {
    Ok(
        run_blocks_until(params, spec, units, lanes, progress, &|| false)?
            .expect("a run that is never stopped completes"),
    )
}

/// [`run_blocks`] that its caller can stop: each chain asks `stop()` before each
/// point and ends there when it says so; `None` when any chain stopped (a caller
/// that was interrupted, a Python caller's Ctrl-C). What was computed is dropped:
/// the blocks of a stopped run are incomplete.
///
/// # Errors
/// As [`run_blocks`]: the first failed block in the order of `units`.
pub fn run_blocks_until(
    params: &Params,
    spec: &SweepSpec,
    units: &[usize],
    lanes: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Option<Vec<Vec<PointResult>>>, SweepError> {
    let blocks = spec.blocks();
    let total: usize = units.iter().map(|&u| blocks[u].values.len()).sum();
    let done = AtomicUsize::new(0);
    let jobs: Vec<ChainJob<'_>> = units
        .iter()
        .map(|&u| ChainJob {
            params,
            spec,
            direction: blocks[u].direction,
            values: &blocks[u].values,
            start: blocks[u].start,
        })
        .collect();
    let tick = || progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
    let mut points = Vec::with_capacity(jobs.len());
    for outcome in run_chains(&jobs, lanes, &tick, stop) {
        match outcome {
            None => return Ok(None),
            Some(Ok(p)) => points.push(p),
            Some(Err((_, e))) => return Err(e),
        }
    }
    Ok(Some(points))
}

#[cfg(test)]
mod tests {
    //! References: the Floquet exponent for what a sweep point reports, the chain
    //! run without a break for a resumed one, and a fresh cold chain for what
    //! follows a failure.
    use super::*;
    use crate::dynamics::classify::Regime;
    use crate::dynamics::lyapunov::rotor_scale;
    use crate::dynamics::test_systems::rotor_floquet;

    fn speeds(from: f64, to: f64, block_size: usize, direction: Direction) -> SweepSpec {
        SweepSpec {
            parameter: SweepParameter::SPEED,
            from,
            to,
            step: 50.0,
            direction,
            transient_s: DEFAULT_TRANSIENT_S,
            samples: 100,
            section: SectionPeriod::Vc,
            block_size,
            load_follows_weight: false,
        }
    }

    #[test]
    fn a_sweep_of_max_values_values_is_allowed_and_one_more_is_refused() {
        // Reference: the values themselves. 0..=99 999 rpm by 1 is MAX_VALUES values;
        // 0..=100 000 is one more. And 0..=0.3 by 0.1 counts its end (4 values).
        let params = Params::paper().set("speed_rpm", "1000").unwrap();
        let at = |to: f64, step: f64| SweepSpec {
            step,
            ..speeds(0.0, to, 8, Direction::Up)
        };
        let most = at((MAX_VALUES - 1) as f64, 1.0);
        assert_eq!(most.values().len(), MAX_VALUES);
        assert!(most.validate(&params).is_ok());
        let over = at(MAX_VALUES as f64, 1.0);
        assert_eq!(over.values().len(), MAX_VALUES + 1);
        let err = over.validate(&params).unwrap_err().to_string();
        assert!(err.contains("more than 100000 values"), "{err}");
        assert_eq!(grid_len(0.0, 0.3, 0.1), 4.0);
    }

    #[test]
    fn a_stopped_run_of_blocks_says_so_and_an_unstopped_one_is_run_blocks() {
        // Reference: run_blocks itself. A stop asked after the first point ends
        // every chain before its next value: fewer points computed, and None.
        let params = Params::paper();
        let spec = SweepSpec {
            transient_s: 0.05,
            samples: 20,
            ..speeds(1000.0, 1300.0, 2, Direction::Up)
        };
        let units: Vec<usize> = (0..spec.blocks().len()).collect();
        let whole = run_blocks(&params, &spec, &units, 1, &|_, _| {}).unwrap();
        let never = run_blocks_until(&params, &spec, &units, 1, &|_, _| {}, &|| false).unwrap();
        let points = |blocks: &[Vec<PointResult>]| -> Vec<(f64, f64)> {
            blocks
                .iter()
                .flatten()
                .map(|p| (p.value, p.obs.y_max))
                .collect()
        };
        assert_eq!(points(&never.unwrap()), points(&whole));
        let done = AtomicUsize::new(0);
        let stopped = run_blocks_until(
            &params,
            &spec,
            &units,
            1,
            &|d, _| done.store(d, Ordering::Relaxed),
            &|| done.load(Ordering::Relaxed) >= 1,
        )
        .unwrap();
        assert!(stopped.is_none());
        assert!(done.load(Ordering::Relaxed) < spec.total_points());
    }

    #[test]
    fn blocks_cut_each_direction_in_sweep_order() {
        let spec = speeds(0.0, 300.0, 3, Direction::Both);
        let blocks = spec.blocks();
        let got: Vec<(Direction, Vec<f64>, Start)> = blocks
            .into_iter()
            .map(|b| (b.direction, b.values, b.start))
            .collect();
        use Direction::{Down, Up};
        let lead = |before| Start::LeadIn { before };
        assert_eq!(
            got,
            vec![
                (Up, vec![0.0, 50.0, 100.0], Start::Cold),
                (Up, vec![150.0, 200.0, 250.0], lead(100.0)),
                (Up, vec![300.0], lead(250.0)),
                (Down, vec![300.0, 250.0, 200.0], Start::Cold),
                (Down, vec![150.0, 100.0, 50.0], lead(200.0)),
                (Down, vec![0.0], lead(50.0)),
            ]
        );
        assert_eq!(spec.total_points(), 14);
    }

    #[test]
    fn a_sweep_point_reports_the_floquet_exponent_at_1200_rpm() {
        // What a sweep point reports (the default transient, 100 VC samples, warm
        // started at 1200 rpm from 1150 rpm) against the largest Floquet exponent of
        // the orbit through its own t_0 state. Same budget as the single run's test
        // in `steady` (measured there +0.44 %); measured here +0.25 % (-173.32 vs
        // -172.89 1/s). 1.5 % fails a time base off by the warm-up (10 %).
        let params = Params::paper();
        let r = run_sweep(
            &params,
            &speeds(1150.0, 1200.0, 8, Direction::Up),
            1,
            &|_, _| {},
        )
        .unwrap();
        let p = &r.points[1];
        assert_eq!(
            (p.value, p.obs.regime),
            (1200.0, Regime::Periodic { period: 1 })
        );
        let m = RotorBearing::from_params(&params.set("speed_rpm", "1200").unwrap());
        let f = rotor_floquet(&m, p.obs.t0, p.obs.section[0]);
        assert!(f.closure_m < 1e-6 * rotor_scale(&m)[0], "not T_F-periodic");
        let (lambda, reference) = (p.obs.lyapunov, f.exponent);
        eprintln!("1200 rpm: sweep point {lambda} 1/s, Floquet {reference} 1/s");
        assert!(
            (lambda - reference).abs() < 0.015 * reference.abs(),
            "{lambda} vs {reference}"
        );
    }

    #[test]
    fn a_chain_resumed_from_a_hand_over_is_the_chain_unbroken() {
        // 2800-2950 rpm is chaotic at places: a resumed chain that did not start
        // from the hand-over state exactly would differ in every digit.
        let params = Params::paper();
        let spec = SweepSpec {
            samples: 32,
            transient_s: 0.05,
            ..speeds(2800.0, 2950.0, 8, Direction::Up)
        };
        let values = spec.values();
        let whole: Vec<PointResult> =
            Chain::new(&params, &spec, Direction::Up, values.clone(), Start::Cold)
                .collect::<Result<_, _>>()
                .unwrap();
        let mut first = Chain::new(&params, &spec, Direction::Up, values.clone(), Start::Cold);
        let a = first.next().unwrap().unwrap();
        let b = first.next().unwrap().unwrap();
        assert_eq!(first.remaining(), &values[2..]);
        assert_eq!(first.next_start(), Start::Warm(b.handover));
        let rest: Vec<PointResult> = Chain::new(
            &params,
            &spec,
            Direction::Up,
            values[2..].iter().copied(),
            Start::Warm(b.handover),
        )
        .collect::<Result<_, _>>()
        .unwrap();
        let resumed: Vec<&PointResult> = [&a, &b].into_iter().chain(&rest).collect();
        for (x, y) in whole.iter().zip(resumed) {
            assert_eq!(x.value, y.value);
            assert_eq!(x.obs.section, y.obs.section, "{} rpm", x.value);
            assert_eq!(x.handover, y.handover);
        }
        // And a cold restart at the third value is not the same (the start matters).
        let cold = Chain::new(&params, &spec, Direction::Up, [values[2]], Start::Cold)
            .next()
            .unwrap()
            .unwrap();
        assert_ne!(cold.obs.section, whole[2].obs.section);
    }

    #[test]
    fn after_a_failed_point_the_chain_starts_cold() {
        // A gap of -5 µm is refused (bad input); the value after it starts cold,
        // as a fresh chain at that value does.
        let params = Params::paper();
        let spec = SweepSpec {
            parameter: SweepParameter::GAP,
            step: 5.0,
            samples: 32,
            ..speeds(5.0, 15.0, 8, Direction::Up)
        };
        let mut chain = Chain::new(
            &params,
            &spec,
            Direction::Up,
            [10.0, -5.0, 15.0],
            Start::Cold,
        );
        assert!(chain.next().unwrap().is_ok());
        let err = chain.next().unwrap().unwrap_err();
        assert!(matches!(err, SweepError::Spec(_)), "{err}");
        assert_eq!(chain.next_start(), Start::Cold);
        let after = chain.next().unwrap().unwrap();
        let fresh = Chain::new(&params, &spec, Direction::Up, [15.0], Start::Cold)
            .next()
            .unwrap()
            .unwrap();
        assert_eq!(after.obs.section, fresh.obs.section);
        assert!(chain.next().is_none());
    }

    #[test]
    fn a_lead_in_is_a_cold_start_settled_at_the_value_before() {
        // The lead-in's state is the hand-over of a cold start at `before` run for
        // one transient: a block's first point equals a point started from it.
        let params = Params::paper();
        let spec = speeds(1000.0, 1100.0, 2, Direction::Up);
        let block = &spec.blocks()[1];
        assert_eq!(block.start, Start::LeadIn { before: 1050.0 });
        let from_block = block.chain(&params, &spec).next().unwrap().unwrap();
        let p = spec.params_at(&params, 1050.0).unwrap();
        let mut sim = Simulation::from_state(&p, 0.0, cold_start(&params, &spec, 1050.0).unwrap());
        sim.advance_to(spec.transient_s).unwrap();
        let state = now(hand_over(&mut sim)).unwrap();
        let by_hand = sweep_point(&params, &spec, 1100.0, Direction::Up, state).unwrap();
        assert_eq!(from_block.obs.section, by_hand.obs.section);
        assert_eq!(from_block.handover, by_hand.handover);
    }
}
