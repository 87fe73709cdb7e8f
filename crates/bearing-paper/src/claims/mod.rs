//! The paper's claims as executable checks.
//!
//! `paper/claims.toml` states every claim of the paper as data: which run measures it
//! (a steady point, the two contact models at one speed, or a sweep), which statistic,
//! the target and its tolerance. [`evaluate`] runs each run the selected claims need
//! once (one speed sweep serves every Fig. 4 claim and the jumping phenomenon), judges
//! every claim, and returns for each whether it holds and a continuous *distance*: 0
//! when it holds, about 1 when it misses by its own tolerance, larger the further it
//! misses (capped at [`MAX_DISTANCE`]), so that a search over the unknown parameters
//! ([`crate::calibrate`]) can rank near-misses.
//!
//! Failing claims are a measurement, not an error: [`ClaimsError`] is only bad input
//! (an unknown claim id, a malformed claims file) or a run that could not be made.
//!
//! # Readings
//!
//! Where the paper's words admit two readings that are not model parameters, the
//! evaluation takes them as [`Readings`]. The regime reading says what "periodic",
//! "quasi-periodic" and "chaotic" mean for a value of a sweep: the classifier's strict
//! class ([`RegimeReading::Strict`]), or what the bifurcation diagram shows at that
//! value ([`RegimeReading::Visual`]): periodic when the VC-section points make a few
//! dots (at most [`VISUAL_MAX_DOTS`], each within [`VISUAL_LINE_FRACTION`] of the
//! diagram's Y range), chaotic when the strict class is, quasi-periodic otherwise. Readings of the model itself (the gap
//! convention, the radial load) are parameters of the parameter set.

pub mod check;
pub mod report;
pub mod runs;

use bearing_core::config::{ParamError, Params};
use bearing_core::naming::{Fields, Naming};
use check::{Check, Outcome};
use rayon::prelude::*;
use runs::{RunOutput, RunSpec};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// The claims as committed, compiled in so that the binary runs from any directory.
pub(crate) const CLAIMS_TOML: &str = include_str!("../../../../paper/claims.toml");

/// Largest distance one claim contributes: a claim that cannot be measured at all (no
/// spectral line where one is asked for) counts this much, and no single far miss
/// outweighs ten near misses in a search.
pub const MAX_DISTANCE: f64 = 10.0;

/// Section points closer than this fraction of the bifurcation diagram's Y range make
/// one dot: about a line width plus a marker on a printed figure.
pub const VISUAL_LINE_FRACTION: f64 = 0.02;

/// A column of at most this many dots reads as periodic ("multiple periodic", as the
/// paper says of Fig. 11); more, or a stroke wider than a dot, reads as a band. A
/// period-1 response at the forcing period of Bn = 3.5 shows 7 dots at the VC
/// section, a period-2 one 14.
pub const VISUAL_MAX_DOTS: usize = 16;

pub use crate::Profile;

/// What the paper's regime words mean for a value of a sweep (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RegimeReading {
    /// The classifier's class, as it is.
    #[default]
    Strict,
    /// What the bifurcation diagram shows at the value (see the module docs).
    Visual,
}

bearing_core::named_enum!(RegimeReading, "regime reading", { Strict => "strict", Visual => "visual" });

impl RegimeReading {
    /// Both readings, strict first.
    pub const ALL: [RegimeReading; 2] = [RegimeReading::Strict, RegimeReading::Visual];
}

/// The readings of the paper's words an evaluation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Readings {
    /// What "periodic", "quasi-periodic" and "chaotic" mean for a value of a sweep.
    pub regime: RegimeReading,
}

impl Readings {
    /// Apply `NAME=VALUE` (`regime=visual`), a field `reading`.
    /// # Errors
    ///
    /// Text that is not `NAME=VALUE` ([`ClaimsError::ReadingSyntax`]), or a
    /// reading or value that does not exist ([`ClaimsError::Reading`]).
    ///
    pub fn set(&mut self, assignment: &str) -> Result<(), ClaimsError> {
        let bad = |reason: String| ClaimsError::Reading {
            given: report::shorten(assignment),
            reason,
        };
        let (name, value) =
            assignment
                .split_once('=')
                .ok_or_else(|| ClaimsError::ReadingSyntax {
                    given: report::shorten(assignment),
                })?;
        match name.trim() {
            "regime" => {
                self.regime = value
                    .trim()
                    .parse()
                    .map_err(|e: bearing_core::naming::UnknownName| bad(e.to_string()))?;
            }
            other => {
                return Err(bad(format!(
                    "no reading `{}`; known: regime (strict|visual)",
                    report::shorten(other)
                )))
            }
        }
        Ok(())
    }
}

/// One claim of the paper (one `[[claim]]` of `paper/claims.toml`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// A unique id (`fig03-same-dominant`).
    pub id: String,
    /// The figure or phenomenon the claim belongs to; a group holds when all its
    /// claims hold.
    pub group: String,
    /// Where in the paper the claim is read ("Fig. 3b", "Fig. 3b; abstract").
    pub figure: String,
    /// The claim in a few words of ours.
    pub paper: String,
    /// The paper's words it encodes, exactly as printed (its place is `figure`).
    pub quote: String,
    /// What the claim assumes that the paper does not say, if anything.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assumption: Option<String>,
    /// The run that measures it (a key of `[runs]`).
    pub run: String,
    /// How the claim is measured and judged (`[claim.check]`).
    pub check: Check,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ClaimsFile {
    runs: BTreeMap<String, toml::Table>,
    claim: Vec<Claim>,
}

/// A parsed claims file: the runs (each as its profile-merged table is read on use)
/// and the claims, in file order.
#[derive(Debug, Clone)]
pub struct ClaimSet {
    runs: BTreeMap<String, toml::Table>,
    /// The claims, in file order.
    pub claims: Vec<Claim>,
}

/// Bad input to a claims evaluation, or a run that failed. Its messages name the
/// field `reading`; [`ClaimsError::render`] names it otherwise.
#[derive(Debug)]
pub enum ClaimsError {
    /// A claims file that cannot be read.
    File {
        /// The file.
        origin: String,
        /// Why.
        message: String,
    },
    /// A claim id that does not exist.
    UnknownClaim {
        /// The id given.
        id: String,
        /// The ids that exist.
        known: String,
    },
    /// A reading that is not `NAME=VALUE`.
    ReadingSyntax {
        /// The text given, cut short.
        given: String,
    },
    /// A reading that does not exist, or a value it cannot take.
    Reading {
        /// The text given, cut short.
        given: String,
        /// Why.
        reason: String,
    },
    /// A run's parameter set that is not valid.
    Param {
        /// The run.
        run: String,
        /// Why.
        source: ParamError,
    },
    /// A run that failed.
    Run {
        /// The run.
        run: String,
        /// Why.
        message: String,
    },
}

impl ClaimsError {
    /// The message, naming the field `reading` through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        match self {
            ClaimsError::File { origin, message } => format!("claims file {origin}: {message}"),
            ClaimsError::UnknownClaim { id, known } => {
                format!("claim `{id}` is not known; known ids: {known}")
            }
            ClaimsError::ReadingSyntax { given } => format!(
                "{} `{given}`: expected NAME=VALUE, e.g. {}",
                n.field("reading"),
                n.setting("reading", "regime=visual")
            ),
            ClaimsError::Reading { given, reason } => {
                format!("{} `{given}`: {reason}", n.field("reading"))
            }
            ClaimsError::Param { run, source } => format!("run `{run}`: {}", source.render(n)),
            ClaimsError::Run { run, message } => format!("run `{run}`: {message}"),
        }
    }
}

impl fmt::Display for ClaimsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

impl std::error::Error for ClaimsError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ClaimsError::Param { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl ClaimsError {
    /// Whether the error is the user's input (exit code 2) rather than a failed run.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, ClaimsError::Run { .. })
    }
}

impl ClaimSet {
    /// `paper/claims.toml` as compiled in.
    pub fn embedded() -> ClaimSet {
        ClaimSet::parse(CLAIMS_TOML, "paper/claims.toml")
            .expect("paper/claims.toml is valid (guarded by a test)")
    }

    /// Parse and check a claims file: every claim names a run that exists, every run
    /// reads under both profiles, ids are unique, and every check is well formed.
    /// # Errors
    ///
    /// Text that is not a claims file, or one that breaks a rule above
    /// ([`ClaimsError::File`]; `origin` names it).
    ///
    pub fn parse(text: &str, origin: &str) -> Result<ClaimSet, ClaimsError> {
        let file_err = |message: String| ClaimsError::File {
            origin: origin.to_string(),
            message,
        };
        let file: ClaimsFile = toml::from_str(text).map_err(|e| file_err(e.to_string()))?;
        let set = ClaimSet {
            runs: file.runs,
            claims: file.claim,
        };
        let mut ids = BTreeSet::new();
        for c in &set.claims {
            if !ids.insert(c.id.as_str()) {
                return Err(file_err(format!("claim id `{}` appears twice", c.id)));
            }
            for run in c.check.runs(&c.run) {
                if !set.runs.contains_key(run) {
                    return Err(file_err(format!(
                        "claim `{}` uses run `{run}`, which [runs] does not define",
                        c.id
                    )));
                }
            }
            c.check
                .validate()
                .map_err(|m| file_err(format!("claim `{}`: {m}", c.id)))?;
            if c.quote.trim().is_empty() {
                return Err(file_err(format!(
                    "claim `{}` has no `quote` (the paper's words it encodes)",
                    c.id
                )));
            }
        }
        for profile in [Profile::Quick, Profile::Paper] {
            for name in set.runs.keys() {
                set.run_spec(name, profile)?;
            }
        }
        for c in &set.claims {
            for run in c.check.runs(&c.run) {
                let kind = set.run_spec(run, Profile::Quick)?.kind();
                if kind != c.check.kind() {
                    return Err(file_err(format!(
                        "claim `{}`: {} reads a {:?} run, but run `{run}` is a {kind:?} run",
                        c.id,
                        c.check.name(),
                        c.check.kind()
                    )));
                }
            }
        }
        Ok(set)
    }

    /// Only the claims with these ids (all when `ids` is empty), in file order.
    /// # Errors
    ///
    /// An id that names no claim ([`ClaimsError::UnknownClaim`]).
    ///
    pub fn select(&self, ids: &[String]) -> Result<ClaimSet, ClaimsError> {
        for id in ids {
            if !self.claims.iter().any(|c| &c.id == id) {
                return Err(ClaimsError::UnknownClaim {
                    id: report::shorten(id),
                    known: self
                        .claims
                        .iter()
                        .map(|c| c.id.as_str())
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            }
        }
        let claims = self
            .claims
            .iter()
            .filter(|c| ids.is_empty() || ids.contains(&c.id))
            .cloned()
            .collect();
        Ok(ClaimSet {
            runs: self.runs.clone(),
            claims,
        })
    }

    /// The run `name` under `profile`: the shared keys, then the profile's table.
    /// # Errors
    ///
    /// No run `name` ([`ClaimsError::Run`]), or a run whose table does not read
    /// under `profile` ([`ClaimsError::File`]).
    ///
    pub fn run_spec(&self, name: &str, profile: Profile) -> Result<RunSpec, ClaimsError> {
        let table = self.runs.get(name).ok_or_else(|| ClaimsError::Run {
            run: name.to_string(),
            message: "no such run".into(),
        })?;
        let mut merged = toml::Table::new();
        for (k, v) in table {
            if k != "quick" && k != "paper" {
                merged.insert(k.clone(), v.clone());
            }
        }
        if let Some(over) = table.get(profile.name()).and_then(|v| v.as_table()) {
            for (k, v) in over {
                merged.insert(k.clone(), v.clone());
            }
        }
        RunSpec::from_table(merged).map_err(|message| ClaimsError::File {
            origin: "paper/claims.toml".into(),
            message: format!("[runs.{name}] ({} profile): {message}", profile.name()),
        })
    }

    /// The names of the runs the claims need, sorted.
    pub fn runs_needed(&self) -> Vec<String> {
        let names: BTreeSet<&str> = self
            .claims
            .iter()
            .flat_map(|c| c.check.runs(&c.run))
            .collect();
        names.into_iter().map(str::to_string).collect()
    }
}

/// One claim, judged.
#[derive(Debug, Clone, Serialize)]
pub struct Judged {
    /// The claim's [`Claim::id`].
    pub id: String,
    /// Its [`Claim::group`].
    pub group: String,
    /// Its [`Claim::figure`].
    pub figure: String,
    /// Its [`Claim::paper`].
    pub paper: String,
    /// Its [`Claim::quote`].
    pub quote: String,
    /// Its [`Claim::assumption`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub assumption: Option<String>,
    /// Its [`Claim::run`].
    pub run: String,
    /// The name of its check's statistic (its `measure` in `[claim.check]`).
    pub measure: &'static str,
    /// The regime reading the verdict used: `strict` for a point's class, the
    /// evaluation's for a sweep's classes, none for a spectrum or a response.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regime_reading: Option<RegimeReading>,
    /// What was measured, and the verdict.
    #[serde(flatten)]
    pub outcome: Outcome,
}

/// A whole evaluation: every selected claim judged, with what it was judged under.
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    /// The profile the runs were made under.
    pub profile: Profile,
    /// The readings the claims were judged under.
    pub readings: Readings,
    /// Every claim judged, in the set's order.
    pub claims: Vec<Judged>,
}

impl Evaluation {
    /// How many claims hold.
    pub fn passed(&self) -> usize {
        self.claims.iter().filter(|c| c.outcome.pass).count()
    }

    /// How many claims fail.
    pub fn failed(&self) -> usize {
        self.claims.len() - self.passed()
    }

    /// Summed distance of all claims (0 when all hold).
    pub(crate) fn total_distance(&self) -> f64 {
        self.claims.iter().map(|c| c.outcome.distance).sum()
    }

    /// Groups in order of first appearance, each with whether all its claims hold.
    pub fn groups(&self) -> Vec<(String, bool)> {
        let mut out: Vec<(String, bool)> = vec![];
        for c in &self.claims {
            match out.iter_mut().find(|(g, _)| *g == c.group) {
                Some((_, ok)) => *ok &= c.outcome.pass,
                None => out.push((c.group.clone(), c.outcome.pass)),
            }
        }
        out
    }

    pub(crate) fn groups_passed(&self) -> usize {
        self.groups().iter().filter(|(_, ok)| *ok).count()
    }
}

/// The outputs of a claim set's runs, by run name.
pub type Outputs = BTreeMap<String, RunOutput>;

/// Make every run the claims of `set` need, once each and in parallel, a sweep's
/// chains `lanes` to a thread. The outputs depend only on the inputs, never on the
/// thread or lane count.
/// # Errors
///
/// A run whose table does not read ([`ClaimSet::run_spec`]), whose parameter
/// set is not valid ([`ClaimsError::Param`]), or which fails ([`ClaimsError::Run`]).
///
pub fn run_all(
    set: &ClaimSet,
    params: &Params,
    profile: Profile,
    lanes: usize,
) -> Result<Outputs, ClaimsError> {
    let names = set.runs_needed();
    let outputs: Vec<(String, RunOutput)> = names
        .par_iter()
        .map(|name| {
            let spec = set.run_spec(name, profile)?;
            let out = spec.execute(name, params, lanes)?;
            Ok((name.clone(), out))
        })
        .collect::<Result<_, ClaimsError>>()?;
    Ok(outputs.into_iter().collect())
}

/// Judge one claim on runs already made.
fn judge(c: &Claim, outputs: &Outputs, readings: Readings) -> Judged {
    Judged {
        id: c.id.clone(),
        group: c.group.clone(),
        figure: c.figure.clone(),
        paper: c.paper.clone(),
        quote: c.quote.clone(),
        assumption: c.assumption.clone(),
        run: c.run.clone(),
        measure: c.check.name(),
        regime_reading: c.check.regime_reading(readings),
        outcome: c.check.judge(&c.run, outputs, readings),
    }
}

/// Judge every claim of `set` on runs already made ([`run_all`]) under `readings`.
pub fn judge_all(
    set: &ClaimSet,
    outputs: &Outputs,
    profile: Profile,
    readings: Readings,
) -> Evaluation {
    let claims = set
        .claims
        .iter()
        .map(|c| judge(c, outputs, readings))
        .collect();
    Evaluation {
        profile,
        readings,
        claims,
    }
}

/// The runs the claims of `set` need, in the stages of [`evaluate_until`], cheapest
/// first: each run costs its [`RunSpec::estimated_steps`] with `params` (ties by
/// name). A run that spreads over the threads itself (a sweep) is a stage of its
/// own; the runs that do not (points, comparisons) and come next to each other in
/// that order make one stage, run in parallel.
/// # Errors
///
/// A run the claims need that does not read ([`ClaimSet::run_spec`]).
///
pub fn stages(
    set: &ClaimSet,
    params: &Params,
    profile: Profile,
) -> Result<Vec<Vec<String>>, ClaimsError> {
    let mut runs: Vec<(f64, String, bool)> = set
        .runs_needed()
        .into_iter()
        .map(|name| {
            let spec = set.run_spec(&name, profile)?;
            Ok((
                spec.estimated_steps(&name, params),
                name,
                spec.parallel_within(),
            ))
        })
        .collect::<Result<_, ClaimsError>>()?;
    runs.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
    let mut stages: Vec<(Vec<String>, bool)> = vec![];
    for (_, name, parallel) in runs {
        match stages.last_mut() {
            Some((names, false)) if !parallel => names.push(name),
            _ => stages.push((vec![name], parallel)),
        }
    }
    Ok(stages.into_iter().map(|(names, _)| names).collect())
}

/// What [`evaluate_until`] judged: every claim of the set in its order, `None` where
/// the evaluation stopped before the claim's runs were made.
#[derive(Debug, Clone)]
pub struct Partial {
    /// Every claim of the set in its order; `None` where its runs were not made.
    pub claims: Vec<Option<Judged>>,
    /// Stages made, of how many ([`stages`]).
    pub stages_run: usize,
    /// How many stages there are.
    pub stages: usize,
}

/// Evaluate the claims of `set` stage by stage ([`stages`], cheapest first): each
/// stage's runs in parallel, then every claim whose runs are all made; `stop` (given
/// the claims judged so far, in the set's order) is asked after each stage but the
/// last whether to go on. A claim is judged on the same outputs as by [`evaluate`],
/// so what is judged is judged the same, and what is judged depends only on the
/// inputs and `stop`, never on the thread or lane count.
///
/// # Errors
/// As [`evaluate`]; of two runs that fail, the error of the earlier stage (and of
/// the first run in the stage's order).
pub fn evaluate_until(
    set: &ClaimSet,
    params: &Params,
    profile: Profile,
    readings: Readings,
    lanes: usize,
    stop: &(dyn Fn(&[Option<Judged>]) -> bool + Sync),
) -> Result<Partial, ClaimsError> {
    let stages = stages(set, params, profile)?;
    let mut outputs = Outputs::new();
    let mut claims: Vec<Option<Judged>> = vec![None; set.claims.len()];
    let mut stages_run = 0;
    for stage in &stages {
        let made: Vec<Result<(String, RunOutput), ClaimsError>> = stage
            .par_iter()
            .map(|name| {
                let out = set.run_spec(name, profile)?.execute(name, params, lanes)?;
                Ok((name.clone(), out))
            })
            .collect();
        for m in made {
            let (name, out) = m?;
            outputs.insert(name, out);
        }
        stages_run += 1;
        for (c, slot) in set.claims.iter().zip(claims.iter_mut()) {
            if slot.is_none()
                && c.check
                    .runs(&c.run)
                    .iter()
                    .all(|r| outputs.contains_key(*r))
            {
                *slot = Some(judge(c, &outputs, readings));
            }
        }
        if stages_run < stages.len() && stop(&claims) {
            break;
        }
    }
    Ok(Partial {
        claims,
        stages_run,
        stages: stages.len(),
    })
}

/// Evaluate every claim of `set` with `params`: each needed run once (in parallel,
/// a sweep's chains `lanes` to a thread), then each claim. The result depends only
/// on the inputs, never on the thread or lane count.
/// # Errors
///
/// As [`run_all`].
///
pub fn evaluate(
    set: &ClaimSet,
    params: &Params,
    profile: Profile,
    readings: Readings,
    lanes: usize,
) -> Result<Evaluation, ClaimsError> {
    let outputs = run_all(set, params, profile, lanes)?;
    Ok(judge_all(set, &outputs, profile, readings))
}
