//! `bearing calibrate`: a derivative-free search over the parameters the paper does not
//! give, for the set that reproduces most of its claims.
//!
//! # The objective
//!
//! Each candidate set is judged by [`crate::claims::evaluate`] (every claim of
//! `paper/claims.toml`, or those selected). Candidates rank by the number of failed
//! claims, then by the summed distance; as one number for the optimisers,
//!
//! ```text
//! score = failed (n MAX_DISTANCE + 1) + sum of distances,
//! ```
//!
//! so one more failed claim outweighs any distance (n claims count at most
//! `n MAX_DISTANCE`).
//!
//! # The search
//!
//! The free parameters (and a searchable reading) map to the unit cube
//! ([`space`]). The search evaluates a space-filling design first (the first points of
//! an Owen-scrambled Sobol sequence, scrambled with the seed), then refines from the
//! best design point with Nelder-Mead (argmin) by default, or CMA-ES (crate `cmaes`),
//! particle swarm (argmin) or the Sobol sequence continued ([`methods`]).
//!
//! The measured comparison (`paper/CALIBRATION.md`; 28 claims, quick profile, three
//! free parameters, a 16-point design then 48 evaluations, best failed / distance):
//!
//! | method | seed 1 | seed 2 |
//! |---|---|---|
//! | design alone (16) | 10 / 27.63 | 13 / 26.55 |
//! | Sobol continued | 10 / 27.63 | 11 / 28.44 |
//! | CMA-ES | 10 / 27.63 | 11 / 29.42 |
//! | particle swarm | 10 / 27.63 | 10 / 31.74 |
//! | Nelder-Mead | **9 / 28.14** | **10 / 26.56** |
//!
//! Nelder-Mead was best on both seeds (and reached its seed-2 result after 12 of the
//! 48 evaluations), so it is the default.
//!
//! # Pruning
//!
//! In the refinement a set is evaluated stage by stage, cheapest runs first
//! ([`crate::claims::evaluate_until`]), and no further once it has failed more claims
//! than the set the method compares it with: it cannot outrank that set. The Sobol
//! sequence continued compares with the incumbent; Nelder-Mead ([`methods`]) with the
//! vertex its step depends on, so that it takes the same steps as with every set
//! evaluated whole. The search therefore visits the same sets and ends at the same
//! best set with pruning as without (`run(.., prune: false, ..)`, `--no-prune`); a
//! pruned set is recorded as such ([`evaluator`], [`outputs`]). The design is never
//! pruned.
//!
//! # Determinism, parallelism, checkpoints
//!
//! Candidates are evaluated in parallel (rayon); the result depends on the seed, never
//! on the thread count: evaluations are indexed by their place in the search's batches,
//! not by the clock. Every evaluation is appended to `checkpoint.log` as soon as it is
//! done; a resume (`resume`) runs the deterministic search again from its start and answers
//! from the log every point it holds, so a resumed search ends exactly where an
//! uninterrupted one would ([`evaluator`]).
//!
//! # Outputs (in DIR)
//!
//! `evaluations.csv`, `best.toml`, `pareto.csv`, `conflicts.csv`, `search.json`
//! ([`outputs`]), and `checkpoint.log`.

pub mod evaluator;
pub mod methods;
pub mod outputs;
pub mod shard;
pub mod space;

use crate::claims::{ClaimSet, Profile};
use bearing_core::config::Params;
use bearing_core::naming::{Fields, Naming};
use evaluator::{Entry, Evaluator};
use methods::Method;
use serde::Serialize;
use space::Space;
use std::path::{Path, PathBuf};

/// Which part of the search an evaluation belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// The space-filling design (scrambled Sobol points).
    Design,
    /// The refinement by the search's [`methods::Method`].
    Refine,
}

impl Phase {
    /// The phase's name in the checkpoint and the outputs.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Design => "design",
            Phase::Refine => "refine",
        }
    }
}

/// What identifies a search: a resumed search must give the same.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Search {
    /// The free dimensions.
    pub space: Space,
    /// The ids of the claims judged, in file order.
    pub claims: Vec<String>,
    /// The seed of the Sobol scrambling and of the refinement.
    pub seed: u32,
    /// How many evaluations the search may make.
    pub budget: usize,
    /// How many of them the design takes.
    pub design: usize,
    /// The refinement method.
    pub method: Method,
    /// The runs' profile.
    pub profile: Profile,
    /// The parameter set the free dimensions are set on.
    pub params: Params,
}

/// The files of a search in DIR.
pub const CHECKPOINT: &str = "checkpoint.log";
/// The file in DIR that identifies the search (a resume must give the same).
pub const SEARCH_JSON: &str = "search.json";

/// Bad input to a search (exit code 2). Its messages name the fields (`budget`,
/// `resume`); [`CalibrateError::render`] names them otherwise.
#[derive(Debug)]
pub enum CalibrateError {
    /// The search space.
    Space(space::SpaceError),
    /// A budget of 0 evaluations.
    Budget,
    /// A design larger than the budget, or empty.
    Design {
        /// The design's points.
        design: usize,
        /// The budget.
        budget: usize,
    },
    /// A new search in a directory that holds one.
    Exists {
        /// The directory.
        dir: String,
        /// The file found there.
        file: String,
    },
    /// A resumed search in a directory that holds none.
    NothingToResume {
        /// The directory.
        dir: String,
        /// The file missing there.
        file: String,
    },
    /// A resumed search that is not the one in its directory.
    Different {
        /// The directory.
        dir: String,
        /// The field of the identity that differs.
        field: String,
        /// Its value there.
        there: String,
        /// Its value given.
        given: String,
    },
    /// A checkpoint that cannot be read.
    Checkpoint(evaluator::BadCheckpoint),
}

impl CalibrateError {
    /// The message, naming the fields through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        match self {
            CalibrateError::Space(e) => e.render(n),
            CalibrateError::Budget => {
                format!("{} = 0: need at least one evaluation", n.field("budget"))
            }
            CalibrateError::Design { design, budget } => format!(
                "{} = {design}: must be between 1 and {} = {budget}",
                n.field("design"),
                n.field("budget")
            ),
            CalibrateError::Exists { dir, file } => format!(
                "{dir} already holds a search ({file}); give {} to continue it, or another {}",
                n.field("resume"),
                n.field("out")
            ),
            CalibrateError::NothingToResume { dir, file } => format!(
                "{}: {dir} holds no search ({file} is missing)",
                n.field("resume")
            ),
            CalibrateError::Different {
                dir,
                field,
                there,
                given,
            } => format!(
                "{}: {dir} holds a different search: its {field} differs (there: {there}; \
                 given: {given})",
                n.field("resume")
            ),
            CalibrateError::Checkpoint(e) => e.to_string(),
        }
    }
}

impl std::fmt::Display for CalibrateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

impl std::error::Error for CalibrateError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CalibrateError::Space(e) => e.source(),
            CalibrateError::Checkpoint(e) => e.source(),
            _ => None,
        }
    }
}

impl From<space::SpaceError> for CalibrateError {
    fn from(e: space::SpaceError) -> Self {
        CalibrateError::Space(e)
    }
}

impl From<evaluator::BadCheckpoint> for CalibrateError {
    fn from(e: evaluator::BadCheckpoint) -> Self {
        CalibrateError::Checkpoint(e)
    }
}

/// The identity of `search` as JSON (what `search.json` holds under "search").
pub(crate) fn identity_json(search: &Search) -> serde_json::Value {
    serde_json::to_value(search).expect("a search serialises")
}

/// Check DIR before any work: a fresh search needs a DIR without a search, a resume
/// one with the same search. Returns the records of the checkpoint to answer from.
/// # Errors
///
/// A fresh search in a DIR that holds one ([`CalibrateError::Exists`]); a resume
/// with no `search.json` in DIR ([`CalibrateError::NothingToResume`]), or with a
/// different search there ([`CalibrateError::Different`]), or with a checkpoint
/// that cannot be read back ([`CalibrateError::Checkpoint`]).
///
pub fn prepare(
    dir: &Path,
    search: &Search,
    resume: bool,
) -> Result<Vec<evaluator::Record>, CalibrateError> {
    let json = dir.join(SEARCH_JSON);
    let log = dir.join(CHECKPOINT);
    if !resume {
        for f in [&json, &log] {
            if f.exists() {
                return Err(CalibrateError::Exists {
                    dir: dir.display().to_string(),
                    file: f.file_name().unwrap().to_string_lossy().into_owned(),
                });
            }
        }
        return Ok(vec![]);
    }
    let text = bearing_core::config::read::read_capped_text(
        &json,
        bearing_core::config::read::TEXT_CAP_BYTES,
    )
    .map_err(|_| CalibrateError::NothingToResume {
        dir: dir.display().to_string(),
        file: SEARCH_JSON.into(),
    })?;
    let there: serde_json::Value = serde_json::from_str(&text).unwrap_or(serde_json::Value::Null);
    let given = identity_json(search);
    for field in given.as_object().expect("an object").keys() {
        let (a, b) = (&there["search"][field], &given[field]);
        if a != b {
            return Err(CalibrateError::Different {
                dir: dir.display().to_string(),
                field: field.clone(),
                there: crate::claims::report::shorten(&a.to_string()),
                given: crate::claims::report::shorten(&b.to_string()),
            });
        }
    }
    Ok(evaluator::read_checkpoint(
        &log,
        search.space.dims.len(),
        search.claims.len(),
    )?)
}

/// The default design size: a quarter of the budget, rounded down to a power of two
/// (Sobol points balance best in powers of two), at least one.
pub fn default_design(budget: usize) -> usize {
    let quarter = (budget / 4).max(1);
    1 << (usize::BITS - 1 - quarter.leading_zeros())
}

/// How a search spends its work. Neither changes what it finds: the same sets are
/// visited, ranked the same, and the same set is best.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Effort {
    /// Whether the refinement may stop evaluating a set that cannot outrank the one
    /// it is compared with ([`evaluator`]; the design is always evaluated whole).
    pub prune: bool,
    /// Chains of a sweep integrated together per thread, in SIMD lanes
    /// ([`bearing_core::dynamics::lanes::LANE_COUNTS`]).
    pub lanes: usize,
}

impl Default for Effort {
    /// Pruning on, this machine's lanes
    /// ([`bearing_core::dynamics::lanes::default_lanes`]).
    fn default() -> Effort {
        Effort {
            prune: true,
            lanes: bearing_core::dynamics::lanes::default_lanes(),
        }
    }
}

/// What a finished (or stopped) search gives.
pub struct Finished {
    /// Every evaluation of the search (those answered from the checkpoint too), in
    /// the order the search made them.
    pub entries: Vec<Entry>,
    /// Whether the search stopped before its budget (a signal, or `stop_after`).
    pub interrupted: bool,
    /// Evaluations made by this process (not answered from the checkpoint).
    pub fresh: usize,
}

/// Run `search` (its runs' claims `set`), appending to DIR's checkpoint. `known`: the
/// checkpoint's records; `effort`: whether the refinement may stop evaluating a set
/// that cannot outrank the one it is compared with, and the lanes ([`Effort`]); `stop_after`:
/// stop after this many new evaluations (tests of a resume); `progress(entry, done)`
/// after each evaluation.
/// # Errors
///
/// DIR or its checkpoint cannot be made, opened or written.
///
pub fn run(
    dir: &Path,
    search: &Search,
    set: &ClaimSet,
    known: Vec<evaluator::Record>,
    effort: Effort,
    stop_after: Option<usize>,
    progress: &(dyn Fn(&Entry, usize) + Sync),
) -> std::io::Result<Finished> {
    std::fs::create_dir_all(dir)?;
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(dir.join(CHECKPOINT))?;
    let n_known = known.len();
    let ev = Evaluator::new(
        &search.space,
        &search.params,
        set,
        search.profile,
        search.budget,
        effort,
        known,
        log,
        stop_after,
        Box::new(progress),
    );
    let dims = search.space.dims.len();
    methods::design(&ev, dims, search.design, search.seed);
    if !ev.interrupted() {
        methods::refine(&ev, search.method, dims, search.design, search.seed);
    }
    let entries = ev.entries();
    let fresh = entries.len().saturating_sub(n_known);
    Ok(Finished {
        interrupted: ev.interrupted(),
        entries,
        fresh,
    })
}

/// The paths of the outputs in DIR.
pub fn output_paths(dir: &Path) -> Vec<PathBuf> {
    outputs::FILES.iter().map(|f| dir.join(f)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_is_a_power_of_two_near_a_quarter() {
        assert_eq!(default_design(1), 1);
        assert_eq!(default_design(60), 8);
        assert_eq!(default_design(200), 32);
        assert_eq!(default_design(1000), 128);
    }
}
