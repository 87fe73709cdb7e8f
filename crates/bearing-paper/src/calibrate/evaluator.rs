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
//! Order without a clock: the search asks in batches (the design, then one per
//! generation or iteration). Within a batch the evaluations may finish in any order on
//! any thread; their index is their place in (batch, order within the batch, point),
//! assigned when the search ends, so every output is the same for any thread count.

use super::space::Space;
use super::Phase;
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
    pub pass: bool,
    pub distance: f64,
    pub value: f64,
}

/// What one evaluation gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The unit-cube point.
    pub u: Vec<f64>,
    /// One per claim, in the claims' order.
    pub claims: Vec<ClaimResult>,
    /// Why the set could not be evaluated (then every claim fails at MAX_DISTANCE).
    pub error: Option<String>,
}

impl Record {
    pub fn failed(&self) -> usize {
        self.claims.iter().filter(|c| !c.pass).count()
    }

    /// Summed distance, in the claims' order (so a record read back sums the same).
    pub fn distance(&self) -> f64 {
        self.claims.iter().map(|c| c.distance).sum()
    }

    /// The objective: fewest failed claims first, then the smallest summed distance.
    /// One more failed claim outweighs any distance (n claims count at most n
    /// MAX_DISTANCE).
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
            .map(|c| format!("{}:{:?}:{:?}", u8::from(c.pass), c.distance, c.value))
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
        let c: Vec<ClaimResult> = parts
            .next()?
            .split(' ')
            .map(|c| {
                let mut f = c.split(':');
                let pass = match f.next()? {
                    "1" => true,
                    "0" => false,
                    _ => return None,
                };
                Some(ClaimResult {
                    pass,
                    distance: f.next()?.parse().ok()?,
                    value: f.next()?.parse().ok()?,
                })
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
    pub batch: usize,
    pub order: usize,
    pub phase: Phase,
    pub record: Record,
}

/// The key of a point: its coordinates' bits.
fn key(u: &[f64]) -> Vec<u64> {
    u.iter().map(|x| x.to_bits()).collect()
}

/// Called after each evaluation with it and the number done so far (a progress bar).
pub type OnDone<'a> = Box<dyn Fn(&Entry, usize) + Sync + 'a>;

/// Everything an evaluation needs, and the log.
pub struct Evaluator<'a> {
    pub space: &'a Space,
    pub base: &'a Params,
    pub set: &'a ClaimSet,
    pub profile: Profile,
    pub budget: usize,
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
    pub path: String,
    pub line: usize,
}

/// The size cap of a checkpoint read back: 1 GiB.
pub const CHECKPOINT_CAP_BYTES: u64 = 1 << 30;

/// The records of a checkpoint; a last line cut short (the search was killed while
/// writing it) is dropped.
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
    /// An evaluator appending to `log`, answering from `known` what it holds.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        space: &'a Space,
        base: &'a Params,
        set: &'a ClaimSet,
        profile: Profile,
        budget: usize,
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
    pub fn next_batch(&self, phase: Phase) {
        self.batch.fetch_add(1, Ordering::SeqCst);
        *self.phase.lock().unwrap() = phase;
    }

    /// Evaluations left in the budget.
    pub fn remaining(&self) -> usize {
        self.budget.saturating_sub(self.done.lock().unwrap().len())
    }

    /// Whether the search was stopped (`stop_after`) before its end.
    pub fn interrupted(&self) -> bool {
        self.interrupted.load(Ordering::SeqCst)
    }

    /// The score at `u` (a point of the unit cube), `order` its place in the batch
    /// (0 when the optimiser does not say). NaN once the search is interrupted.
    pub fn score(&self, u: &[f64], order: usize) -> f64 {
        let k = key(u);
        if let Some(e) = self.done.lock().unwrap().get(&k) {
            return e.record.score();
        }
        let record = match self.known.get(&k) {
            Some(r) => r.clone(),
            None => {
                let n = self.fresh.fetch_add(1, Ordering::SeqCst);
                if self.interrupted() || self.stop_after.is_some_and(|s| n >= s) {
                    self.interrupted.store(true, Ordering::SeqCst);
                    return f64::NAN;
                }
                let r = self.evaluate(u);
                let mut log = self.log.lock().unwrap();
                // A checkpoint line that cannot be written is a lost evaluation, not
                // a wrong one: the search goes on and a resume evaluates it again.
                let _ = log
                    .write_all(r.to_line().as_bytes())
                    .and_then(|()| log.sync_data());
                r
            }
        };
        let score = record.score();
        let entry = Entry {
            batch: self.batch.load(Ordering::SeqCst),
            order,
            phase: *self.phase.lock().unwrap(),
            record,
        };
        let mut done = self.done.lock().unwrap();
        done.insert(k, entry.clone());
        (self.on_done)(&entry, done.len());
        score
    }

    fn evaluate(&self, u: &[f64]) -> Record {
        evaluate_point(self.space, self.base, self.set, self.profile, u)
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
/// `base`; a set that cannot be evaluated fails every claim at [`MAX_DISTANCE`].
pub fn evaluate_point(
    space: &Space,
    base: &Params,
    set: &ClaimSet,
    profile: Profile,
    u: &[f64],
) -> Record {
    let failed = |why: String| Record {
        u: u.to_vec(),
        claims: vec![
            ClaimResult {
                pass: false,
                distance: MAX_DISTANCE,
                value: f64::NAN,
            };
            set.claims.len()
        ],
        error: Some(why),
    };
    let (params, readings) = match space.at(base, u) {
        Ok(x) => x,
        Err(e) => return failed(e.to_string()),
    };
    match claims::evaluate(set, &params, profile, readings) {
        Ok(e) => Record {
            u: u.to_vec(),
            claims: e
                .claims
                .iter()
                .map(|c| ClaimResult {
                    pass: c.outcome.pass,
                    distance: c.outcome.distance,
                    value: c.outcome.value,
                })
                .collect(),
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
                ClaimResult {
                    pass: true,
                    distance: 0.0,
                    value: f64::NAN,
                },
                ClaimResult {
                    pass: false,
                    distance: std::f64::consts::PI,
                    value: -1e-300,
                },
            ],
            error: Some("run `x`: failed | badly".into()),
        };
        let line = r.to_line();
        let back = Record::from_line(line.trim_end(), 3, 2).unwrap();
        assert_eq!(back.u, r.u);
        assert_eq!(back.claims[1], r.claims[1]);
        assert!(back.claims[0].value.is_nan());
        assert_eq!(back.error, r.error);
        assert_eq!(back.score().to_bits(), r.score().to_bits());
        assert!(
            Record::from_line(line.trim_end(), 2, 2).is_none(),
            "wrong dims"
        );
    }

    #[test]
    fn the_score_puts_failed_claims_first() {
        let rec = |passes: &[bool], d: f64| Record {
            u: vec![],
            claims: passes
                .iter()
                .map(|&pass| ClaimResult {
                    pass,
                    distance: if pass { 0.0 } else { d },
                    value: 0.0,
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
