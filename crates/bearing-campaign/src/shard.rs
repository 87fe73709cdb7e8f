//! Campaigns cut into shards: heavy work (a sweep, a regime map, the design of a
//! calibration) split into parts that run anywhere (a Slurm job array, GNU
//! parallel, a shell loop), and a merge that writes the bytes one process would.
//!
//! # Units, shards, pieces
//!
//! A campaign's work is a list of `units` that depend on nothing but themselves:
//! the warm-start blocks of a sweep ([`bearing_core::dynamics::sweep::SweepSpec::blocks`]), the rows
//! of a map ([`super::map`]), the design points of a calibration. Shard `I/N` takes
//! the units `u` with `u mod N = I` ([`Shard::units`]; interleaved, so that every
//! shard gets cheap and dear units alike). A unit's output is a [`Piece`]: one text
//! fragment per output file (its rows, formatted as the one-process run formats
//! them) and counts to be summed (solver steps, points). Since a unit's piece is the
//! same whichever shard computes it, the result does not depend on `N`.
//!
//! An output file is its header followed by the fragments of every piece in unit
//! order ([`assemble`]). The one-process run assembles its own pieces through the
//! same function, so a merge of any `N` shards is byte-identical to it by
//! construction; `tests/it/shards.rs` checks it for N = 1 to 4.
//!
//! # The part file
//!
//! Shard `I/N` writes one JSON file:
//!
//! ```text
//! {
//!   "format": "bearing-part/1",
//!   "checksum": "sha256:<64 hex digits>",
//!   "campaign": { "command": "map", "unit": "row", "units": 61,
//!                 "headers": ["speed_rpm,gap_um,class,...\n"],
//!                 "identity": { program, version, git_revision, params, spec, ... } },
//!   "shard": { "index": 0, "count": 4 },
//!   "pieces": [ { "unit": 0, "texts": ["0,0,P1,...\n..."],
//!                 "counts": { "accepted_steps": 123, ... } }, ... ],
//!   "run": { "wall_s": 12.5, "threads": 2, "host": "node7" }
//! }
//! ```
//!
//! `campaign` is what the parts of one campaign share: the merge refuses a part
//! whose campaign differs from the first part's (another command, parameter set,
//! spec, program version or git revision), names the field, and writes nothing.
//! `run` holds the volatile facts of the shard's run (not part of any output but
//! the merge's run log).
//!
//! The checksum is SHA-256 of the part's canonical text: the JSON of every field
//! but `checksum`, compact, keys in sorted order (serde_json's map). Numbers are
//! written shortest-round-trip and read back exactly (serde_json's
//! `float_roundtrip`), so a part read back has the canonical text it was written
//! with, whatever its layout; an edited value, a cut-off file or a damaged byte
//! does not. A file that ends inside its JSON is reported as truncated.

use bearing_core::naming::{Fields, Naming};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fmt;

/// The part file format this program writes and reads.
pub const FORMAT: &str = "bearing-part/1";

/// Shard `index` of `count` (`I/N` on the command line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// Which shard, from 0; below `count` in a valid shard.
    pub index: usize,
    /// How many shards the campaign is split into; at least 1 in a valid shard.
    pub count: usize,
}

impl Shard {
    /// The whole campaign as one shard: what a run that is not sharded computes.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// How many units of `total` this shard holds (`index, index + count, ...`),
    /// without listing them; `None` for a shard that is not one (`count` 0, or
    /// `index` not below it).
    pub(crate) fn unit_count(self, total: usize) -> Option<usize> {
        if self.count == 0 || self.index >= self.count {
            return None;
        }
        Some(if self.index < total {
            (total - self.index - 1) / self.count + 1
        } else {
            0
        })
    }

    /// The units of this shard among `total`, increasing: `index, index + count, ...`.
    /// More shards than units is refused (a shard would be empty, which is always a
    /// mistake in a campaign's size); `unit` names them (`block`, `row`).
    ///
    /// # Errors
    ///
    /// More shards than units ([`ShardError::TooMany`]).
    pub fn units(self, total: usize, unit: &str) -> Result<Vec<usize>, ShardError> {
        if self.count > total {
            return Err(ShardError::TooMany {
                shard: self,
                units: total,
                unit: unit.to_string(),
            });
        }
        Ok((self.index..total).step_by(self.count).collect())
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = ShardError;
    /// `I/N`: two whole numbers, `N ≥ 1`, `0 ≤ I < N`.
    fn from_str(s: &str) -> Result<Shard, ShardError> {
        let given = bearing_core::config::table::clip(s);
        let (i, n) = s
            .split_once('/')
            .and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)))
            .ok_or_else(|| ShardError::Syntax {
                given: given.clone(),
            })?;
        let shard = Shard { index: i, count: n };
        if n == 0 {
            return Err(ShardError::NoShards { given });
        }
        if i >= n {
            return Err(ShardError::IndexTooLarge { shard });
        }
        Ok(shard)
    }
}

/// A `shard` (the field `I/N`) that cannot be run; bad input. Its message names
/// the field; [`ShardError::render`] names it otherwise.
#[derive(Debug, Clone, PartialEq)]
pub enum ShardError {
    /// Not `I/N`.
    Syntax {
        /// The text given.
        given: String,
    },
    /// N = 0.
    NoShards {
        /// The text given.
        given: String,
    },
    /// I ≥ N.
    IndexTooLarge {
        /// The shard.
        shard: Shard,
    },
    /// More shards than the campaign has units.
    TooMany {
        /// The shard.
        shard: Shard,
        /// The campaign's units.
        units: usize,
        /// What a unit is (`block`, `row`).
        unit: String,
    },
}

impl ShardError {
    /// The message, naming the field through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        let field = n.field("shard");
        match self {
            ShardError::Syntax { given } => {
                format!("{field} = {given}: must be I/N, shard I of N shards (e.g. 0/4)")
            }
            ShardError::NoShards { given } => {
                format!("{field} = {given}: N = 0; a campaign needs at least 1 shard")
            }
            ShardError::IndexTooLarge { shard } => format!(
                "{field} = {shard}: I = {} must be below N = {} (shards are numbered 0 to N-1)",
                shard.index, shard.count
            ),
            ShardError::TooMany { shard, units, unit } => format!(
                "{field} = {shard}: {} shards, but this campaign has only {units} {unit}(s), \
                 and a shard computes whole {unit}s: use at most {units} shards",
                shard.count
            ),
        }
    }
}

impl std::fmt::Display for ShardError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

impl std::error::Error for ShardError {}

/// What every part of one campaign shares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Campaign {
    /// The command (`sweep`, `map`, `calibrate`).
    pub command: String,
    /// What a unit is (`block`, `row`, `design point`), for messages.
    pub unit: String,
    /// Number of units of the whole campaign.
    pub units: usize,
    /// One header per output file, written before the pieces' fragments.
    pub headers: Vec<String>,
    /// Everything that determines the result: program, version, git revision,
    /// parameters, spec. Deterministic (no time, no machine).
    pub identity: Value,
}

/// The output of one unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Piece {
    /// The unit's index in the campaign, from 0.
    pub unit: usize,
    /// One fragment per output file (whole lines).
    pub texts: Vec<String>,
    /// Summed over the pieces by [`assemble`] (solver steps, points).
    pub counts: BTreeMap<String, u64>,
}

/// One shard's result, as written to its part file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Part {
    /// The part file format ([`FORMAT`]).
    pub format: String,
    /// The campaign the shard belongs to.
    pub campaign: Campaign,
    /// Which shard this is.
    pub shard: Shard,
    /// The shard's units' pieces, in unit order.
    pub pieces: Vec<Piece>,
    /// Volatile facts of the shard's run (wall time, threads, host).
    pub run: Value,
}

/// `v`, a part's JSON, with the checksum of its content in place of any it had (for
/// tests and fuzzing: a crafted part passes the checksum).
pub fn resealed(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("checksum");
    }
    let sum = checksum(&v);
    if let Some(o) = v.as_object_mut() {
        o.insert("checksum".into(), Value::String(sum));
    }
    v
}

/// The canonical text of a part's JSON (see the module docs) and its checksum.
fn checksum(v: &Value) -> String {
    let text = serde_json::to_string(v).expect("a JSON value serialises");
    let digest = Sha256::digest(text.as_bytes());
    let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
    format!("sha256:{hex}")
}

impl Part {
    /// The part file's text: pretty JSON with its checksum, ending in a newline.
    pub fn to_text(&self) -> String {
        let mut v = serde_json::to_value(self).expect("a part serialises");
        let sum = checksum(&v);
        v.as_object_mut()
            .expect("a part is an object")
            .insert("checksum".into(), Value::String(sum));
        serde_json::to_string_pretty(&v).expect("a JSON value serialises") + "\n"
    }

    /// A part file's content, checked: complete JSON, this format, the checksum of
    /// its content. `name` is how messages call it (its path).
    ///
    /// # Errors
    ///
    /// Bytes that are not a whole JSON object ([`MergeError::Truncated`],
    /// [`MergeError::NotAPart`]), of another format or without its checksum
    /// ([`MergeError::NotAPart`]), whose checksum does not match
    /// ([`MergeError::Checksum`]), or whose shard, identity or texts are malformed
    /// ([`MergeError::Inconsistent`]).
    pub fn from_text(name: &str, bytes: &[u8]) -> Result<Part, MergeError> {
        let bad = |why: String| MergeError::NotAPart {
            part: name.to_string(),
            why,
        };
        let mut v: Value = serde_json::from_slice(bytes).map_err(|e| {
            if e.is_eof() {
                MergeError::Truncated {
                    part: name.to_string(),
                }
            } else {
                bad(format!("not JSON ({e})"))
            }
        })?;
        let obj = v
            .as_object_mut()
            .ok_or_else(|| bad("not a JSON object".into()))?;
        match obj.get("format").and_then(Value::as_str) {
            Some(FORMAT) => {}
            Some(other) => {
                return Err(bad(format!(
                    "format `{other}`, this program reads {FORMAT}"
                )))
            }
            None => return Err(bad(format!("no \"format\": \"{FORMAT}\""))),
        }
        let given = match obj.remove("checksum") {
            Some(Value::String(s)) => s,
            _ => return Err(bad("no \"checksum\"".into())),
        };
        if checksum(&v) != given {
            return Err(MergeError::Checksum {
                part: name.to_string(),
            });
        }
        let part: Part = serde_json::from_value(v).map_err(|e| bad(e.to_string()))?;
        part.check(name)?;
        Ok(part)
    }

    /// What a checksum cannot vouch for (a part may be re-checksummed after an
    /// edit): a shard that is one, an identity that is a JSON object, texts of whole
    /// lines. Sizes and sums are checked against the campaign by [`merge`].
    fn check(&self, name: &str) -> Result<(), MergeError> {
        let bad = |field: &str, why: String| MergeError::Inconsistent {
            part: name.to_string(),
            why: format!("{field}: {why}"),
        };
        let s = self.shard;
        if s.count == 0 || s.index >= s.count {
            return Err(bad(
                "shard",
                format!("{s} is not a shard (0 ≤ index < count, count ≥ 1)"),
            ));
        }
        let c = &self.campaign;
        if !c.identity.is_object() || c.identity.get("solver").is_some_and(|v| !v.is_object()) {
            return Err(bad(
                "campaign.identity",
                "not a JSON object (with `solver` an object)".into(),
            ));
        }
        // A fragment that does not end its last row would join it to the next
        // piece's first row in the merged file.
        let whole = |t: &str| t.is_empty() || t.ends_with('\n');
        if let Some(k) = c.headers.iter().position(|h| !whole(h)) {
            return Err(bad(
                &format!("campaign.headers[{k}]"),
                "does not end its line (a newline)".into(),
            ));
        }
        for p in &self.pieces {
            if let Some(k) = p.texts.iter().position(|t| !whole(t)) {
                return Err(bad(
                    &format!("{} {}, texts[{k}]", c.unit, p.unit),
                    "does not end its last row (a newline)".into(),
                ));
            }
        }
        Ok(())
    }
}

/// Why parts cannot be merged; bad input (the parts are what the command line
/// named), and no output is written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// A part file could not be read.
    #[error("part {part}: cannot be read: {why}")]
    Unreadable {
        /// The part, as named.
        part: String,
        /// The reading error.
        why: String,
    },
    /// A part file's JSON ends early.
    #[error("part {part} is truncated (its JSON ends early): run its shard again")]
    Truncated {
        /// The part, as named.
        part: String,
    },
    /// A file is no part file of this program (other JSON, another format).
    #[error("part {part} is not a part file of this program: {why}")]
    NotAPart {
        /// The part, as named.
        part: String,
        /// What is wrong with it.
        why: String,
    },
    /// A part's checksum does not match its content.
    #[error(
        "part {part}: its checksum does not match its content (edited or damaged): \
         run its shard again"
    )]
    Checksum {
        /// The part, as named.
        part: String,
    },
    /// A part belongs to another campaign than the first part given.
    #[error(
        "part {part} belongs to another campaign than {first}: its {field} differs \
         (there: {here}; in {first}: {there})"
    )]
    Foreign {
        /// The part, as named.
        part: String,
        /// The first part given, as named.
        first: String,
        /// The campaign's field that differs.
        field: String,
        /// That field in `part`, shortened for the message.
        here: String,
        /// That field in `first`, shortened for the message.
        there: String,
    },
    /// Two parts are the same shard.
    #[error("part {part} is shard {shard}, and so is {other}: give every shard once")]
    Duplicate {
        /// The later part, as named.
        part: String,
        /// The earlier part of the same shard, as named.
        other: String,
        /// The shard both are.
        shard: Shard,
    },
    /// Shards of the campaign are not among the parts.
    #[error("shard(s) {missing} of {count} missing: every shard 0 to {} must be given", count - 1)]
    Missing {
        /// The missing shards' indices listed for the message, or "all".
        missing: String,
        /// How many shards the campaign has.
        count: usize,
    },
    /// A part's content does not fit its campaign or the other parts (see `why`).
    #[error("part {part}: {why}")]
    Inconsistent {
        /// The part, as named.
        part: String,
        /// What does not fit.
        why: String,
    },
}

/// Parts checked to be one whole campaign: its pieces in unit order.
#[derive(Debug, Clone)]
pub struct Merged {
    /// The campaign the parts share.
    pub campaign: Campaign,
    /// Every unit's piece, in unit order.
    pub pieces: Vec<Piece>,
    /// Each part's `run`, in shard order.
    pub runs: Vec<Value>,
}

/// A short rendering of a JSON value for a message.
fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 80 {
        format!("{}...", s.chars().take(77).collect::<String>())
    } else {
        s
    }
}

/// The first field in which campaign `b` differs from `a`, with both values: the
/// identity's keys by name (`identity.params`, `identity.git_revision`), so the
/// message says what differs.
fn first_difference(a: &Campaign, b: &Campaign) -> Option<(String, String, String)> {
    let plain = |f: &str, x: &dyn fmt::Debug, y: &dyn fmt::Debug| {
        Some((f.to_string(), format!("{x:?}"), format!("{y:?}")))
    };
    if a.command != b.command {
        return plain("command", &a.command, &b.command);
    }
    if a.identity != b.identity {
        let empty = Map::new();
        let (ma, mb) = (
            a.identity.as_object().unwrap_or(&empty),
            b.identity.as_object().unwrap_or(&empty),
        );
        let keys: std::collections::BTreeSet<&String> = ma.keys().chain(mb.keys()).collect();
        for k in keys {
            let (x, y) = (
                ma.get(k).unwrap_or(&Value::Null),
                mb.get(k).unwrap_or(&Value::Null),
            );
            if x != y {
                return Some((format!("identity.{k}"), short(x), short(y)));
            }
        }
        return Some(("identity".into(), short(&a.identity), short(&b.identity)));
    }
    if a.units != b.units {
        return plain("number of units", &a.units, &b.units);
    }
    if a.unit != b.unit {
        return plain("unit", &a.unit, &b.unit);
    }
    if a.headers != b.headers {
        return plain("headers", &a.headers, &b.headers);
    }
    None
}

/// Check that `parts` (each with the name messages call it by) are every shard of
/// one campaign exactly once, each holding exactly its units, and return the
/// pieces in unit order.
///
/// # Errors
///
/// Parts of different campaigns, a shard given twice or missing, or a part
/// that does not hold its shard's units ([`MergeError`]).
pub fn merge(parts: Vec<(String, Part)>) -> Result<Merged, MergeError> {
    let Some((first_name, first)) = parts.first() else {
        return Err(MergeError::Missing {
            missing: "all".into(),
            count: 1,
        });
    };
    let count = first.shard.count;
    let mut by_index: BTreeMap<usize, usize> = BTreeMap::new();
    for (k, (name, part)) in parts.iter().enumerate() {
        if let Some((field, there, here)) = first_difference(&first.campaign, &part.campaign) {
            return Err(MergeError::Foreign {
                part: name.clone(),
                first: first_name.clone(),
                field,
                here,
                there,
            });
        }
        if part.shard.count != count {
            return Err(MergeError::Foreign {
                part: name.clone(),
                first: first_name.clone(),
                field: "shard count".into(),
                here: part.shard.count.to_string(),
                there: count.to_string(),
            });
        }
        if let Some(&j) = by_index.get(&part.shard.index) {
            return Err(MergeError::Duplicate {
                part: name.clone(),
                other: parts[j].0.clone(),
                shard: part.shard,
            });
        }
        check_units(name, part)?;
        by_index.insert(part.shard.index, k);
    }
    // At most parts.len() shards are given: the first missing ones are among the
    // first parts.len() + 1 indices, and no list longer than that is made.
    let n_missing = count - by_index.len();
    if n_missing > 0 {
        const LISTED: usize = 10;
        let mut missing: Vec<String> = (0..count)
            .filter(|i| !by_index.contains_key(i))
            .take(LISTED)
            .map(|i| format!("{i}/{count}"))
            .collect();
        if n_missing > LISTED {
            missing.push(format!("... ({n_missing} in all)"));
        }
        return Err(MergeError::Missing {
            missing: missing.join(", "),
            count,
        });
    }
    // The sums of the counts, checked: they must not wrap.
    let mut totals: BTreeMap<&str, u64> = BTreeMap::new();
    for &k in by_index.values() {
        let (name, part) = &parts[k];
        for p in &part.pieces {
            for (key, v) in &p.counts {
                let t = totals.entry(key).or_insert(0);
                *t = t.checked_add(*v).ok_or_else(|| MergeError::Inconsistent {
                    part: name.clone(),
                    why: format!(
                        "{} {}, counts.{key} = {v}: the sum over the parts exceeds {}",
                        part.campaign.unit,
                        p.unit,
                        u64::MAX
                    ),
                })?;
            }
        }
    }
    let mut pieces: Vec<Piece> = parts.iter().flat_map(|(_, p)| p.pieces.clone()).collect();
    pieces.sort_by_key(|p| p.unit);
    let runs = by_index.values().map(|&k| parts[k].1.run.clone()).collect();
    Ok(Merged {
        campaign: first.campaign.clone(),
        pieces,
        runs,
    })
}

/// A campaign is the one its identity plans: `planned` is what the command's own
/// planner makes of `c.identity` (its units and output headers, as
/// [`crate::map::planned`] and [`crate::campaign::sweep_planned`] give them). A part
/// re-checksummed with a consistent but smaller campaign (fewer units, every shard
/// to match) is refused here, naming `part` and the field.
///
/// # Errors
/// [`MergeError::Inconsistent`] when the planner refuses the identity or the units
/// or headers differ from its plan.
pub fn check_plan(
    part: &str,
    c: &Campaign,
    planned: Result<(usize, Vec<String>), String>,
) -> Result<(), MergeError> {
    let bad = |why: String| MergeError::Inconsistent {
        part: part.to_string(),
        why,
    };
    let (units, headers) = planned.map_err(bad)?;
    if c.units != units {
        return Err(bad(format!(
            "campaign.units = {}, but the {} its identity describes has {units} {}(s)",
            c.units, c.command, c.unit
        )));
    }
    if c.headers.len() != headers.len() {
        return Err(bad(format!(
            "campaign.headers: {} header(s), but a {} assembles {} file(s)",
            c.headers.len(),
            c.command,
            headers.len()
        )));
    }
    match c.headers.iter().zip(&headers).position(|(a, b)| a != b) {
        Some(i) => Err(bad(format!(
            "campaign.headers[{i}] = {}, but the {} its identity describes writes {}",
            short(&Value::String(c.headers[i].clone())),
            c.command,
            short(&Value::String(headers[i].clone()))
        ))),
        None => Ok(()),
    }
}

/// A part holds exactly the units of its shard, each with one fragment per output.
/// Checked from the counts, never by listing the units (a crafted part may claim
/// any number of them).
fn check_units(name: &str, part: &Part) -> Result<(), MergeError> {
    let bad = |why: String| MergeError::Inconsistent {
        part: name.to_string(),
        why,
    };
    let c = &part.campaign;
    let s = part.shard;
    if s.count > c.units {
        let e = ShardError::TooMany {
            shard: s,
            units: c.units,
            unit: c.unit.clone(),
        };
        return Err(bad(format!("campaign.units = {}: {e}", c.units)));
    }
    let want = s
        .unit_count(c.units)
        .ok_or_else(|| bad(format!("shard {s}: not a shard")))?;
    if part.pieces.len() != want {
        return Err(bad(format!(
            "campaign.units = {}: shard {s} must hold {want} {}(s) of them ({}, {}, ...), \
             its pieces hold {}",
            c.units,
            c.unit,
            s.index,
            s.index.saturating_add(s.count),
            part.pieces.len()
        )));
    }
    // want pieces: unit k is index + k count < units, no overflow.
    if let Some((k, p)) =
        (part.pieces.iter().enumerate()).find(|(k, p)| p.unit != s.index + k * s.count)
    {
        return Err(bad(format!(
            "pieces[{k}]: shard {s} of {} {}s must hold {} {} there, it holds {} {}",
            c.units,
            c.unit,
            c.unit,
            s.index + k * s.count,
            c.unit,
            p.unit
        )));
    }
    if let Some(p) = part
        .pieces
        .iter()
        .find(|p| p.texts.len() != c.headers.len())
    {
        return Err(bad(format!(
            "{} {} has {} text(s) for {} output(s)",
            c.unit,
            p.unit,
            p.texts.len(),
            c.headers.len()
        )));
    }
    Ok(())
}

/// The outputs of a campaign from all its pieces in unit order: each file its
/// header and then every piece's fragment, and the counts summed.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembled {
    /// Each output file's whole text, in the order of the campaign's headers.
    pub texts: Vec<String>,
    /// Each count of the pieces, summed.
    pub totals: BTreeMap<String, u64>,
}

/// Assemble the outputs (see the module docs). `pieces` must be the campaign's
/// every unit in order, as [`merge`] and a one-process run give them.
pub fn assemble(campaign: &Campaign, pieces: &[Piece]) -> Assembled {
    debug_assert!(pieces.iter().enumerate().all(|(i, p)| p.unit == i));
    let mut texts = campaign.headers.clone();
    let mut totals = BTreeMap::new();
    for p in pieces {
        for (t, fragment) in texts.iter_mut().zip(&p.texts) {
            t.push_str(fragment);
        }
        for (k, v) in &p.counts {
            // merge() refused parts whose sums wrap; a run's own never come near.
            let t = totals.entry(k.clone()).or_insert(0u64);
            *t = t.saturating_add(*v);
        }
    }
    Assembled { texts, totals }
}

/// The volatile facts of a run for a part's `run` or a run log: wall time, worker
/// threads and host.
pub fn run_facts(wall: std::time::Duration, threads: usize) -> Value {
    serde_json::json!({
        "wall_s": wall.as_secs_f64(),
        "threads": threads,
        "host": host(),
    })
}

/// The host's name ("unknown" where it cannot be read).
pub fn host() -> String {
    ["/proc/sys/kernel/hostname", "/etc/hostname"]
        .iter()
        .find_map(|p| std::fs::read_to_string(p).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn campaign(units: usize) -> Campaign {
        Campaign {
            command: "test".into(),
            unit: "row".into(),
            units,
            headers: vec!["a,b\n".into()],
            identity: json!({"params": {"gap_um": 10.0, "c_b": 13.34e9, "tol": 1e-6},
                             "git_revision": "abc"}),
        }
    }

    fn piece(unit: usize) -> Piece {
        Piece {
            unit,
            texts: vec![format!("{unit},{}\n", unit as f64 / 3.0)],
            counts: BTreeMap::from([("steps".to_string(), 10 + unit as u64)]),
        }
    }

    fn part(shard: Shard, units: usize) -> Part {
        Part {
            format: FORMAT.into(),
            campaign: campaign(units),
            shard,
            pieces: shard
                .units(units, "row")
                .unwrap()
                .into_iter()
                .map(piece)
                .collect(),
            run: json!({"wall_s": 0.1}),
        }
    }

    #[test]
    fn shards_parse_and_take_interleaved_units() {
        let s: Shard = "1/3".parse().unwrap();
        assert_eq!(s, Shard { index: 1, count: 3 });
        assert_eq!(s.units(8, "row").unwrap(), vec![1, 4, 7]);
        // Every unit in exactly one shard, for every N up to the unit count.
        for n in 1..=8 {
            let mut all: Vec<usize> = (0..n)
                .flat_map(|i| Shard { index: i, count: n }.units(8, "row").unwrap())
                .collect();
            all.sort();
            assert_eq!(all, (0..8).collect::<Vec<_>>(), "N = {n}");
        }
        assert!(matches!(
            "0/0".parse::<Shard>(),
            Err(ShardError::NoShards { .. })
        ));
        assert!(matches!(
            "4/4".parse::<Shard>(),
            Err(ShardError::IndexTooLarge { .. })
        ));
        for bad in ["", "1", "a/2", "-1/2", "1/2/3", "1.5/2"] {
            assert!(
                matches!(bad.parse::<Shard>(), Err(ShardError::Syntax { .. })),
                "{bad}"
            );
        }
        let e = Shard { index: 0, count: 9 }.units(8, "row").unwrap_err();
        assert!(e.to_string().contains("only 8 row"), "{e}");
    }

    #[test]
    fn a_part_reads_back_equal_and_any_edit_is_caught() {
        let p = part(Shard { index: 1, count: 2 }, 5);
        let text = p.to_text();
        assert_eq!(Part::from_text("p", text.as_bytes()).unwrap(), p);
        // Layout does not matter: the compact form of the same content passes.
        let compact: Value = serde_json::from_str(&text).unwrap();
        let compact = serde_json::to_string(&compact).unwrap();
        assert_eq!(Part::from_text("p", compact.as_bytes()).unwrap(), p);
        // A changed digit of a fragment, of a count, of the identity: refused.
        for (from, to) in [
            ("0.3333333333333333", "0.3333333333333334"),
            ("\"steps\": 11", "\"steps\": 12"),
            ("13340000000.0", "13340000001.0"),
        ] {
            assert!(text.contains(from), "{from} not in {text}");
            let edited = text.replacen(from, to, 1);
            let e = Part::from_text("p", edited.as_bytes()).unwrap_err();
            assert_eq!(e, MergeError::Checksum { part: "p".into() }, "{from}");
        }
        // Cut anywhere inside: truncated.
        for cut in [1, text.len() / 2, text.len() - 3] {
            let e = Part::from_text("p", &text.as_bytes()[..cut]).unwrap_err();
            assert_eq!(
                e,
                MergeError::Truncated { part: "p".into() },
                "cut at {cut}"
            );
        }
        assert!(matches!(
            Part::from_text("p", b"[1]"),
            Err(MergeError::NotAPart { .. })
        ));
    }

    #[test]
    fn merge_orders_pieces_and_refuses_bad_sets() {
        let n = 3;
        let parts: Vec<(String, Part)> = [2, 0, 1]
            .into_iter()
            .map(|i| (format!("p{i}"), part(Shard { index: i, count: n }, 7)))
            .collect();
        let m = merge(parts.clone()).unwrap();
        let whole: Vec<Piece> = (0..7).map(piece).collect();
        assert_eq!(m.pieces, whole);
        let a = assemble(&m.campaign, &m.pieces);
        assert_eq!(a, assemble(&campaign(7), &whole));
        assert_eq!(a.totals["steps"], (0..7).map(|u| 10 + u).sum::<u64>());
        assert!(a.texts[0].starts_with("a,b\n0,0\n1,0.3333333333333333\n"));

        let e = merge(parts[..2].to_vec()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "shard(s) 1/3 of 3 missing: every shard 0 to 2 must be given"
        );
        let mut dup = parts.clone();
        dup.push(("again".into(), parts[0].1.clone()));
        assert!(matches!(merge(dup), Err(MergeError::Duplicate { .. })));
        let mut foreign = parts.clone();
        foreign[1].1.campaign.identity["git_revision"] = json!("def");
        let e = merge(foreign).unwrap_err().to_string();
        assert!(
            e.contains("identity.git_revision") && e.contains("def"),
            "{e}"
        );
        let mut other_n = parts.clone();
        other_n[1].1 = part(Shard { index: 0, count: 2 }, 7);
        assert!(merge(other_n)
            .unwrap_err()
            .to_string()
            .contains("shard count"));
        let mut holey = parts.clone();
        holey[0].1.pieces.pop();
        assert!(matches!(merge(holey), Err(MergeError::Inconsistent { .. })));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig {
            cases: 2000, ..proptest::prelude::ProptestConfig::default()
        })]

        /// A valid part with one value replaced by a number, a string or a list,
        /// resealed (the fuzz target `part` runs any bytes longer): reading, merging
        /// and assembling never panic, and what merges is whole rows with sums that
        /// do not wrap.
        #[test]
        fn any_resealed_part_is_merged_or_refused(
            pick in proptest::prelude::any::<proptest::sample::Index>(),
            n in proptest::prelude::any::<u64>(),
            text in "[a-z0-9,\n]{0,8}",
            kind in 0..4u8,
        ) {
            let mut v = serde_json::to_value(part(Shard { index: 0, count: 1 }, 3)).unwrap();
            let mut leaves = vec![];
            collect(&v, &mut String::new(), &mut leaves);
            let p = pick.get(&leaves).clone();
            let x = match kind {
                0 => json!(n),
                1 => json!(u64::MAX),
                2 => json!(text),
                _ => json!([n]),
            };
            if let Some(slot) = v.pointer_mut(&p) {
                *slot = x;
            }
            let bytes = serde_json::to_vec(&resealed(v)).unwrap();
            if let Ok(part) = Part::from_text("p", &bytes) {
                if let Ok(m) = merge(vec![("p".into(), part)]) {
                    let a = assemble(&m.campaign, &m.pieces);
                    for t in &a.texts {
                        proptest::prop_assert!(t.is_empty() || t.ends_with('\n'));
                    }
                }
            }
        }
    }

    /// JSON pointers of every value in `v`.
    fn collect(v: &Value, at: &mut String, out: &mut Vec<String>) {
        out.push(at.clone());
        let n = at.len();
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    at.push('/');
                    at.push_str(k);
                    collect(x, at, out);
                    at.truncate(n);
                }
            }
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    at.push_str(&format!("/{i}"));
                    collect(x, at, out);
                    at.truncate(n);
                }
            }
            _ => {}
        }
    }
}
