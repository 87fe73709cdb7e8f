//! What `bearing figures` writes for each figure, and what it keeps out of it.
//!
//! Beside `<id>.svg` and `<id>.csv` goes `<id>.json`, the figure's provenance
//! record: what determines the figure (the parameter set, the spec, the program's
//! name and version, the solver settings and its step counts, the measured values).
//! The three are committed, and regenerating them from the same source changes no
//! byte (`tests/it/figures_committed.rs` checks all three).
//!
//! What depends on the machine, the moment or the state of the working tree
//! ([`VOLATILE_KEYS`]: wall times, thread counts, the host, the git revision) is
//! taken out of the record, at whatever depth the analysis put it, and written to
//! the run log [`RUN_LOG`] in the same folder instead, under the figure's id and the
//! JSON pointer it came from. The log is git-ignored (`figures/.gitignore`).
//!
//! Why the git revision is not in the committed record: a file cannot name the
//! commit that contains it. Written at generation time it names the parent (and
//! `+dirty`, since the change being committed is in the working tree), so every
//! commit would rewrite all records; the revision of the last change to the inputs
//! would do the same on every source commit. For a committed figure the commit
//! that holds it is its revision, and the test makes "this commit's code draws
//! these bytes" true at every commit. For a figure written elsewhere the run log
//! records the revision (with `+dirty`) it was made from.

use super::{spec, Figure, FigureError, Profile, Rendered, Result};
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// The run log's file name, in the output folder.
pub const RUN_LOG: &str = ".run-log.json";

/// Keys of facts that differ between two runs of the same source on the same inputs
/// (or between machines): removed from the committed record, kept in the run log.
pub const VOLATILE_KEYS: [&str; 5] = ["wall", "wall_s", "threads", "git_revision", "host"];

/// Remove every [`VOLATILE_KEYS`] entry from `v`, at any depth, and return them
/// keyed by their JSON pointer (RFC 6901) in `v`.
pub fn split_volatile(v: &mut Value) -> Map<String, Value> {
    let mut out = Map::new();
    split_at(v, String::new(), &mut out);
    out
}

fn split_at(v: &mut Value, at: String, out: &mut Map<String, Value>) {
    let escape = |k: &str| k.replace('~', "~0").replace('/', "~1");
    match v {
        Value::Object(m) => {
            for key in VOLATILE_KEYS {
                if let Some(x) = m.remove(key) {
                    out.insert(format!("{at}/{}", escape(key)), x);
                }
            }
            for (k, x) in m.iter_mut() {
                split_at(x, format!("{at}/{}", escape(k)), out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter_mut().enumerate() {
                split_at(x, format!("{at}/{i}"), out);
            }
        }
        _ => {}
    }
}

/// The committed record of `fig`, and what was split off it for the run log.
pub fn record(
    fig: &Figure,
    profile: Profile,
    r: &Rendered,
    specs: &spec::Specs,
) -> Result<(Value, Map<String, Value>)> {
    let mut prov = Map::new();
    prov.insert("id".into(), json!(fig.id));
    prov.insert("paper".into(), json!(fig.paper));
    prov.insert("title".into(), json!(fig.title));
    prov.insert("caption".into(), json!(r.caption));
    prov.insert("profile".into(), json!(profile.name()));
    prov.insert(
        "spec".into(),
        serde_json::to_value(specs.merged(fig.id, profile)?)?,
    );
    prov.insert(
        "program".into(),
        json!({
            "name": bearing_campaign::provenance::PROGRAM,
            "version": env!("CARGO_PKG_VERSION"),
        }),
    );
    prov.insert(
        "files".into(),
        json!([
            format!("{}.svg", fig.id),
            format!("{}.csv", fig.id),
            format!("{}.json", fig.id)
        ]),
    );
    for (k, v) in &r.provenance {
        prov.insert(k.clone(), v.clone());
    }
    let mut record = Value::Object(prov);
    let volatile = split_volatile(&mut record);
    Ok((record, volatile))
}

/// One figure's `<id>.svg`, `<id>.csv`, `<id>.json`, checked and locked.
pub struct FigureFiles {
    set: bearing_campaign::io::OutputSet,
    ids: [bearing_campaign::io::OutputId; 3],
    paths: [PathBuf; 3],
}

/// The preflight of every figure's files (see [`bearing_campaign::io`]), before any figure is
/// computed; the output directory is made if missing.
pub fn prepare_outputs(out: &Path, figs: &[Figure]) -> Result<Vec<FigureFiles>> {
    bearing_campaign::io::create_output_dir(out)?;
    let mut plans = Vec::with_capacity(figs.len());
    let mut declared = Vec::with_capacity(figs.len());
    for fig in figs {
        let mut plan = bearing_campaign::io::OutputPlan::new();
        let paths = ["svg", "csv", "json"].map(|ext| out.join(format!("{}.{ext}", fig.id)));
        declared.push((paths.each_ref().map(|p| plan.output("", p)), paths));
        plans.push(plan);
    }
    let wait = bearing_campaign::io::Contention::Wait(bearing_campaign::io::tell_on_stderr);
    let sets = bearing_campaign::io::prepare_all(plans, wait)?;
    Ok(sets
        .into_iter()
        .zip(declared)
        .map(|(set, (ids, paths))| FigureFiles { set, ids, paths })
        .collect())
}

/// Write `<id>.svg`, `<id>.csv`, `<id>.json` as one set; returns their paths and
/// what goes to the run log instead.
pub(crate) fn write_figure(
    files: FigureFiles,
    fig: &Figure,
    profile: Profile,
    r: &Rendered,
    specs: &spec::Specs,
) -> Result<(Vec<PathBuf>, Map<String, Value>)> {
    let (record, volatile) = record(fig, profile, r, specs)?;
    let mut json_text = serde_json::to_string_pretty(&record)?;
    json_text.push('\n');
    // The figure, its data and its provenance land together or not at all.
    let [svg, csv, json] = files.ids;
    files.set.commit(&[
        (svg, r.svg.as_bytes()),
        (csv, r.csv.as_bytes()),
        (json, json_text.as_bytes()),
    ])?;
    Ok((files.paths.into(), volatile))
}

/// One figure's entry in the run log.
pub(crate) struct LogEntry {
    pub id: &'static str,
    pub wall: Duration,
    /// What [`split_volatile`] took out of its record.
    pub volatile: Map<String, Value>,
}

/// The host's name, for the run log ("unknown" where it cannot be read).
fn host() -> String {
    ["/proc/sys/kernel/hostname", "/etc/hostname"]
        .iter()
        .find_map(|p| std::fs::read_to_string(p).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

/// Add this run's figures to the run log in `out` (entries of figures not run this
/// time stay), written atomically. An unreadable earlier log is replaced.
pub(crate) fn update_run_log(
    out: &Path,
    profile: Profile,
    entries: &[LogEntry],
) -> Result<PathBuf> {
    let path = out.join(RUN_LOG);
    let mut figures =
        bearing_core::config::read::read_capped(&path, bearing_core::config::read::TEXT_CAP_BYTES)
            .ok()
            .and_then(|b| serde_json::from_slice::<Value>(&b).ok())
            .and_then(|v| v.get("figures").and_then(Value::as_object).cloned())
            .unwrap_or_default();
    let finished = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let (git, host, threads) = (
        bearing_campaign::provenance::git_revision(),
        host(),
        rayon::current_num_threads(),
    );
    for e in entries {
        figures.insert(
            e.id.into(),
            json!({
                "profile": profile.name(),
                "git_revision": git,
                "host": host,
                "threads": threads,
                "finished_unix_s": finished,
                "wall_s": e.wall.as_secs_f64(),
                "from_the_record": e.volatile,
            }),
        );
    }
    let log = json!({
        "about": "Not committed (see figures/.gitignore): what each figure's last run depended on \
                  besides its inputs. `from_the_record` holds the values taken out of <id>.json, \
                  keyed by their JSON pointer there.",
        "figures": figures,
    });
    let mut text = serde_json::to_string_pretty(&log)?;
    text.push('\n');
    bearing_campaign::io::write_atomic(&path, text.as_bytes()).map_err(|source| {
        FigureError::Write {
            path: path.clone(),
            source,
        }
    })?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn volatile_facts_leave_the_record_at_any_depth_with_their_pointers() {
        let mut v = json!({
            "wall_s": 1.5,
            "params": {"gap_um": 10.0},
            "sweep": {"threads": 2, "git_revision": "abc+dirty",
                      "solver": {"statistics": {"accepted_steps": 7, "wall": 0.25}}},
            "runs": [{"solver": {"wall": 0.5, "rhs_evals": 9}}, {"x/y": {"host": "h"}}],
        });
        let original = v.clone();
        let taken = split_volatile(&mut v);
        for (pointer, value) in &taken {
            assert_eq!(original.pointer(pointer), Some(value), "{pointer}");
        }
        assert_eq!(
            v,
            json!({
                "params": {"gap_um": 10.0},
                "sweep": {"solver": {"statistics": {"accepted_steps": 7}}},
                "runs": [{"solver": {"rhs_evals": 9}}, {"x/y": {}}],
            })
        );
        let want = json!({
            "/wall_s": 1.5,
            "/sweep/threads": 2,
            "/sweep/git_revision": "abc+dirty",
            "/sweep/solver/statistics/wall": 0.25,
            "/runs/0/solver/wall": 0.5,
            "/runs/1/x~1y/host": "h",
        });
        assert_eq!(Value::Object(taken), want);
    }
}
