//! Evaluations of the claims at points of the unit cube, with a checkpoint.
//!
//! Every evaluation is appended to `checkpoint.log` in DIR as soon as it is done (one
//! line: the point, then each claim's pass, distance and value, then an error if the
//! set could not be evaluated). Numbers are written as Rust prints them shortest and
//! read back exactly, so an answer from the log is bit for bit the answer the
//! evaluation gave. On a resume (`resume`) the search runs again from its start; every point it
//! asks for that the log holds is answered from the log, so the search retraces its
//! steps exactly and goes on where it stopped.
//!
//! # Pruning
//!
//! In the refinement the search often needs less than a whole evaluation: only
//! whether a set outranks another one (the incumbent, for the Sobol sequence
//! continued; the simplex vertex it competes with, for Nelder-Mead). It says so with
//! [`Need::Outrank`], and the set is then evaluated stage by stage, cheapest runs
//! first ([`claims::evaluate_until`]), and stopped once it has failed more claims
//! than that set: since sets rank by failed claims first ([`Record::rank`]), it cannot
//! outrank it, whatever the claims not judged would give. Such a record is *pruned*:
//! its unjudged claims are `None` (written `-` in the log), its failed count and
//! distance are those of the claims judged. A set that fails as many claims as the
//! other one is not pruned: its distance decides. The design phase, and every
//! search with pruning off, evaluate every claim ([`Need::All`]). A pruned record
//! answers a later question only when it suffices ([`Record::suffices`]); otherwise
//! the set is evaluated again, and the log's later line wins on a resume.
//!
//! Order without a clock: the search asks in batches (the design, then one per
//! generation or iteration). Within a batch the evaluations may finish in any order on
//! any thread; their index is their place in (batch, order within the batch, point),
//! assigned when the search ends, so every output is the same for any thread count.

use super::space::Space;
use super::{Effort, Phase};
use crate::claims::{self, ClaimSet, Profile, MAX_DISTANCE};
use bearing_core::config::Params;
use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// One claim's result at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClaimResult {
    /// Whether the claim holds at the point.
    pub pass: bool,
    /// How far it is from holding (0 when it holds; see [`crate::claims::check`]).
    pub distance: f64,
    /// The statistic the claim tests (NaN when it could not be measured).
    pub value: f64,
}

/// What the search needs to know of a set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Need {
    /// Every claim.
    All,
    /// Only whether it outranks a set that failed `failed` claims (fully
    /// evaluated): the evaluation may stop once it has failed more.
    Outrank {
        /// The claims the other set failed.
        failed: usize,
    },
}

impl Need {
    /// Whether an evaluation that has failed `failed` claims so far may stop: it
    /// cannot outrank the other set, having failed more claims (sets rank by failed
    /// claims first, [`Record::rank`]). Failing as many is not enough: the distance
    /// decides between the two.
    pub fn stops(self, failed: usize) -> bool {
        match self {
            Need::All => false,
            Need::Outrank { failed: other } => failed > other,
        }
    }
}

/// What one evaluation gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The unit-cube point.
    pub u: Vec<f64>,
    /// One per claim, in the claims' order; `None` for a claim a pruned evaluation
    /// did not judge.
    pub claims: Vec<Option<ClaimResult>>,
    /// Why the set could not be evaluated (then every claim fails at MAX_DISTANCE).
    pub error: Option<String>,
}

impl Record {
    /// Failed claims (of those judged).
    pub fn failed(&self) -> usize {
        self.judged().filter(|c| !c.pass).count()
    }

    /// Summed distance, in the claims' order (so a record read back sums the same),
    /// of the claims judged.
    pub fn distance(&self) -> f64 {
        self.judged().map(|c| c.distance).sum()
    }

    /// The claims judged.
    pub fn judged(&self) -> impl Iterator<Item = &ClaimResult> {
        self.claims.iter().flatten()
    }

    /// Whether the evaluation stopped before judging every claim.
    pub fn pruned(&self) -> bool {
        self.claims.iter().any(Option::is_none)
    }

    /// Whether the record answers `need`: a whole one always; a pruned one when it
    /// has failed more claims than the set `need` compares with.
    pub fn suffices(&self, need: Need) -> bool {
        !self.pruned() || need.stops(self.failed())
    }

    /// The objective: fewest failed claims first, then the smallest summed distance.
    /// One more failed claim outweighs any distance (n claims count at most n
    /// MAX_DISTANCE). Of a pruned record, a lower bound of the whole evaluation's.
    pub fn score(&self) -> f64 {
        let n = self.claims.len() as f64;
        self.failed() as f64 * (n * MAX_DISTANCE + 1.0) + self.distance()
    }

    /// `(failed, distance)`, for comparisons that must not round.
    pub fn rank(&self) -> (usize, f64) {
        (self.failed(), self.distance())
    }

    /// The record as a checkpoint line (ending in a newline).
    pub fn to_line(&self) -> String {
        let u: Vec<String> = self.u.iter().map(|x| format!("{x:?}")).collect();
        let c: Vec<String> = self
            .claims
            .iter()
            .map(|c| match c {
                Some(c) => format!("{}:{:?}:{:?}", u8::from(c.pass), c.distance, c.value),
                None => "-".to_string(),
            })
            .collect();
        let err = self
            .error
            .as_deref()
            .unwrap_or("")
            .replace(['\n', '\r'], " ");
        format!("{}|{}|{}\n", u.join(" "), c.join(" "), err)
    }

    fn from_line(line: &str, dims: usize, claims: usize) -> Option<Record> {
        let mut parts = line.splitn(3, '|');
        let u: Vec<f64> = parts
            .next()?
            .split(' ')
            .map(|x| x.parse().ok())
            .collect::<Option<_>>()?;
        let c: Vec<Option<ClaimResult>> = parts
            .next()?
            .split(' ')
            .map(|c| {
                if c == "-" {
                    return Some(None);
                }
                let mut f = c.split(':');
                let pass = match f.next()? {
                    "1" => true,
                    "0" => false,
                    _ => return None,
                };
                Some(Some(ClaimResult {
                    pass,
                    distance: f.next()?.parse().ok()?,
                    value: f.next()?.parse().ok()?,
                }))
            })
            .collect::<Option<_>>()?;
        let err = parts.next()?;
        (u.len() == dims && c.len() == claims).then(|| Record {
            u,
            claims: c,
            error: (!err.is_empty()).then(|| err.to_string()),
        })
    }
}

/// An evaluation as the search made it: its batch, its place in the batch, its phase.
#[derive(Debug, Clone)]
pub struct Entry {
    /// The batch the evaluation was made in, from 0.
    pub batch: usize,
    /// Its place in that batch, from 0.
    pub order: usize,
    /// The part of the search it belongs to.
    pub phase: Phase,
    /// What it gave.
    pub record: Record,
}

/// The key of a point: its coordinates' bits.
fn key(u: &[f64]) -> Vec<u64> {
    u.iter().map(|x| x.to_bits()).collect()
}

/// Called after each evaluation with it and the number done so far (a progress bar).
pub(crate) type OnDone<'a> = Box<dyn Fn(&Entry, usize) + Sync + 'a>;

/// A set's score as the search sees it, with what ranks it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scored {
    /// [`Record::score`]; NaN once the search is interrupted.
    pub score: f64,
    /// [`Record::failed`].
    pub failed: usize,
    /// [`Record::pruned`]: the score is a lower bound, and the set cannot outrank the
    /// one the question compared it with.
    pub pruned: bool,
}

impl Scored {
    fn of(r: &Record) -> Scored {
        Scored {
            score: r.score(),
            failed: r.failed(),
            pruned: r.pruned(),
        }
    }
}

/// Everything an evaluation needs, and the log.
pub struct Evaluator<'a> {
    /// The free dimensions, which map unit-cube points to parameter sets.
    pub space: &'a Space,
    /// The parameter set the free dimensions are set on.
    pub base: &'a Params,
    /// The claims judged at every point.
    pub set: &'a ClaimSet,
    /// The runs' profile.
    pub profile: Profile,
    /// How many evaluations the search may make.
    pub budget: usize,
    /// Whether a question that needs less than every claim may stop an evaluation
    /// early (off: every evaluation is whole), and the lanes of its sweeps.
    pub effort: Effort,
    known: HashMap<Vec<u64>, Record>,
    done: Mutex<BTreeMap<Vec<u64>, Entry>>,
    log: Mutex<std::fs::File>,
    batch: AtomicUsize,
    phase: Mutex<Phase>,
    fresh: AtomicUsize,
    stop_after: Option<usize>,
    interrupted: AtomicBool,
    on_done: OnDone<'a>,
}

/// A checkpoint that cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("{path}: line {line} is not an evaluation of this search")]
pub struct BadCheckpoint {
    /// The checkpoint file, as named.
    pub path: String,
    /// The first line that is not an evaluation, from 1.
    pub line: usize,
}

/// The size cap of a checkpoint read back: 1 GiB.
pub(crate) const CHECKPOINT_CAP_BYTES: u64 = 1 << 30;

/// The records of a checkpoint; a last line cut short (the search was killed while
/// writing it) is dropped.
/// # Errors
///
/// A line other than the last that is not an evaluation of a search of `dims`
/// dimensions and `claims` claims. A checkpoint that cannot be read at all is
/// taken as empty.
///
pub fn read_checkpoint(
    path: &Path,
    dims: usize,
    claims: usize,
) -> Result<Vec<Record>, BadCheckpoint> {
    // Capped like every input (a line is a few hundred bytes: millions of
    // evaluations); a checkpoint that cannot be read is none, as before.
    let text = bearing_core::config::read::read_capped_text(path, CHECKPOINT_CAP_BYTES)
        .unwrap_or_default();
    let complete = text.ends_with('\n');
    let lines: Vec<&str> = text.lines().collect();
    let mut out = vec![];
    for (i, l) in lines.iter().enumerate() {
        match Record::from_line(l, dims, claims) {
            Some(r) => out.push(r),
            None if i + 1 == lines.len() && !complete => {}
            None => {
                return Err(BadCheckpoint {
                    path: path.display().to_string(),
                    line: i + 1,
                })
            }
        }
    }
    Ok(out)
}

impl<'a> Evaluator<'a> {
    /// An evaluator appending to `log`, answering from `known` what it holds (of
    /// two records of one point, the later).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        space: &'a Space,
        base: &'a Params,
        set: &'a ClaimSet,
        profile: Profile,
        budget: usize,
        effort: Effort,
        known: Vec<Record>,
        log: std::fs::File,
        stop_after: Option<usize>,
        on_done: OnDone<'a>,
    ) -> Evaluator<'a> {
        Evaluator {
            space,
            base,
            set,
            profile,
            budget,
            effort,
            known: known.into_iter().map(|r| (key(&r.u), r)).collect(),
            done: Mutex::new(BTreeMap::new()),
            log: Mutex::new(log),
            batch: AtomicUsize::new(0),
            phase: Mutex::new(Phase::Design),
            fresh: AtomicUsize::new(0),
            stop_after,
            interrupted: AtomicBool::new(false),
            on_done,
        }
    }

    /// Start the next batch, in `phase`.
    pub(crate) fn next_batch(&self, phase: Phase) {
        self.batch.fetch_add(1, Ordering::SeqCst);
        *self.phase.lock().unwrap() = phase;
    }

    /// Evaluations left in the budget (a pruned one counts as one).
    pub fn remaining(&self) -> usize {
        self.budget.saturating_sub(self.done.lock().unwrap().len())
    }

    /// Whether the search was stopped (`stop_after`) before its end.
    pub fn interrupted(&self) -> bool {
        self.interrupted.load(Ordering::SeqCst)
    }

    /// The failed claims of the best set so far (of the whole evaluations; a pruned
    /// one never ranks first), if any.
    pub fn incumbent(&self) -> Option<usize> {
        self.done
            .lock()
            .unwrap()
            .values()
            .filter(|e| !e.record.pruned())
            .map(|e| e.record.failed())
            .min()
    }

    /// The score at `u` (a point of the unit cube), every claim evaluated; `order` its
    /// place in the batch (0 when the optimiser does not say). NaN once the search is
    /// interrupted.
    pub fn score(&self, u: &[f64], order: usize) -> f64 {
        self.score_for(u, order, Need::All).score
    }

    /// The score at `u` as far as `need` asks (every claim when pruning is off).
    pub(crate) fn score_for(&self, u: &[f64], order: usize, need: Need) -> Scored {
        let need = if self.effort.prune { need } else { Need::All };
        let k = key(u);
        let seen = {
            let done = self.done.lock().unwrap();
            match done.get(&k) {
                Some(e) if e.record.suffices(need) => return Scored::of(&e.record),
                Some(_) => true,
                None => false,
            }
        };
        let record = match self.known.get(&k).filter(|r| r.suffices(need)) {
            Some(r) => r.clone(),
            None => {
                let n = self.fresh.fetch_add(1, Ordering::SeqCst);
                if self.interrupted() || self.stop_after.is_some_and(|s| n >= s) {
                    self.interrupted.store(true, Ordering::SeqCst);
                    return Scored {
                        score: f64::NAN,
                        failed: 0,
                        pruned: false,
                    };
                }
                let r = evaluate_point(
                    self.space,
                    self.base,
                    self.set,
                    self.profile,
                    self.effort.lanes,
                    u,
                    need,
                );
                let mut log = self.log.lock().unwrap();
                // A checkpoint line that cannot be written is a lost evaluation, not
                // a wrong one: the search goes on and a resume evaluates it again.
                let _ = log
                    .write_all(r.to_line().as_bytes())
                    .and_then(|()| log.sync_data());
                r
            }
        };
        let scored = Scored::of(&record);
        let mut done = self.done.lock().unwrap();
        // A point seen before keeps its place in the search (its first question);
        // only its record grows.
        let entry = match done.get_mut(&k) {
            Some(e) if seen => {
                e.record = record;
                e.clone()
            }
            _ => {
                let entry = Entry {
                    batch: self.batch.load(Ordering::SeqCst),
                    order,
                    phase: *self.phase.lock().unwrap(),
                    record,
                };
                done.insert(k, entry.clone());
                entry
            }
        };
        (self.on_done)(&entry, done.len());
        scored
    }

    /// Every evaluation of this search in index order.
    pub fn entries(&self) -> Vec<Entry> {
        let mut v: Vec<Entry> = self.done.lock().unwrap().values().cloned().collect();
        v.sort_by(|a, b| {
            (a.batch, a.order)
                .cmp(&(b.batch, b.order))
                .then_with(|| key(&a.record.u).cmp(&key(&b.record.u)))
        });
        v
    }
}

/// Evaluate the claims `set` at `u`, a point of the unit cube of `space` over
/// `base`, as far as `need` asks: every claim ([`claims::evaluate`], every run at
/// once), or stage by stage until the set has failed more claims than `need` allows
/// ([`claims::evaluate_until`]). A set that cannot be evaluated fails every claim at
/// [`MAX_DISTANCE`]. What is judged is judged the same either way, and at any
/// `lanes`.
pub(crate) fn evaluate_point(
    space: &Space,
    base: &Params,
    set: &ClaimSet,
    profile: Profile,
    lanes: usize,
    u: &[f64],
    need: Need,
) -> Record {
    let failed = |why: String| Record {
        u: u.to_vec(),
        claims: vec![
            Some(ClaimResult {
                pass: false,
                distance: MAX_DISTANCE,
                value: f64::NAN,
            });
            set.claims.len()
        ],
        error: Some(why),
    };
    let (params, readings) = match space.at(base, u) {
        Ok(x) => x,
        Err(e) => return failed(e.to_string()),
    };
    let result = |o: &claims::check::Outcome| ClaimResult {
        pass: o.pass,
        distance: o.distance,
        value: o.value,
    };
    let claims: Result<Vec<Option<ClaimResult>>, claims::ClaimsError> = match need {
        Need::All => claims::evaluate(set, &params, profile, readings, lanes)
            .map(|e| e.claims.iter().map(|c| Some(result(&c.outcome))).collect()),
        Need::Outrank { .. } => {
            let stop = |judged: &[Option<claims::Judged>]| {
                let failed = judged.iter().flatten().filter(|c| !c.outcome.pass).count();
                need.stops(failed)
            };
            claims::evaluate_until(set, &params, profile, readings, lanes, &stop).map(|p| {
                p.claims
                    .iter()
                    .map(|c| c.as_ref().map(|c| result(&c.outcome)))
                    .collect()
            })
        }
    };
    match claims {
        Ok(claims) => Record {
            u: u.to_vec(),
            claims,
            error: None,
        },
        Err(e) => failed(e.to_string()),
    }
}

/// The checkpoint rewritten in index order (so that it too is the same for any
/// thread count and after a resume).
pub fn canonical_checkpoint(entries: &[Entry]) -> String {
    entries.iter().map(|e| e.record.to_line()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_reads_back_bit_for_bit() {
        let r = Record {
            u: vec![0.1, 1.0 / 3.0, 0.0],
            claims: vec![
                Some(ClaimResult {
                    pass: true,
                    distance: 0.0,
                    value: f64::NAN,
                }),
                Some(ClaimResult {
                    pass: false,
                    distance: std::f64::consts::PI,
                    value: -1e-300,
                }),
                None,
            ],
            error: Some("run `x`: failed | badly".into()),
        };
        let line = r.to_line();
        let back = Record::from_line(line.trim_end(), 3, 3).unwrap();
        assert_eq!(back.u, r.u);
        assert_eq!(back.claims[1], r.claims[1]);
        assert!(back.claims[0].unwrap().value.is_nan());
        assert_eq!(
            back.claims[2], None,
            "a claim a pruned evaluation did not judge"
        );
        assert!(back.pruned());
        assert_eq!(back.error, r.error);
        assert_eq!(back.score().to_bits(), r.score().to_bits());
        assert!(
            Record::from_line(line.trim_end(), 2, 3).is_none(),
            "wrong dims"
        );
    }

    #[test]
    fn the_score_puts_failed_claims_first() {
        let rec = |passes: &[bool], d: f64| Record {
            u: vec![],
            claims: passes
                .iter()
                .map(|&pass| {
                    Some(ClaimResult {
                        pass,
                        distance: if pass { 0.0 } else { d },
                        value: 0.0,
                    })
                })
                .collect(),
            error: None,
        };
        // One failed claim at the largest distance beats two at the smallest.
        let one = rec(&[true, false, true], MAX_DISTANCE);
        let two = rec(&[false, false, true], 1e-9);
        assert!(one.score() < two.score());
        assert_eq!(one.rank(), (1, MAX_DISTANCE));
    }

    #[test]
    fn a_cut_last_line_is_dropped_and_a_bad_one_refused() {
        let dir = std::env::temp_dir().join(format!("bd-ckpt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("checkpoint.log");
        std::fs::write(&p, "0.5|1:0.0:1.0|\n0.25|0:1.0").unwrap();
        let r = read_checkpoint(&p, 1, 1).unwrap();
        assert_eq!(r.len(), 1);
        std::fs::write(&p, "0.5|1:0.0:1.0|\nnonsense\n").unwrap();
        assert_eq!(read_checkpoint(&p, 1, 1).unwrap_err().line, 2);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
