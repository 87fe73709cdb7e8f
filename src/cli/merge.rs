//! Shards at the command line: `--shard I/N` of `sweep`, `map` and `calibrate`
//! ([`ShardArgs`], [`run_job`]), and `bearing merge OUT PARTS...` ([`merge_cmd`]).
//!
//! A command without `--shard` computes every unit of its campaign and assembles
//! the pieces exactly as the merge does ([`whole_outputs`]), so a merge of any shard
//! count writes the same bytes. What a run depended on besides its inputs (wall
//! time, threads, host, git revision) goes to a run log beside the outputs, never
//! into them.

use super::{sibling, BadInput, ParamArgs, Progress, Result};
use anyhow::Context;
use bearing_campaign::campaign::with_totals;
use bearing_campaign::io::{self, Contention, OutputId, OutputPlan};
use bearing_campaign::shard::{self, assemble, Campaign, MergeError, Part, Piece, Shard, FORMAT};
use bearing_core::config::read::{read_capped, TEXT_CAP_BYTES};
use clap::Args;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `--shard` and `--part`, shared by the commands that can be sharded.
#[derive(Debug, Clone, Default, Args)]
pub struct ShardArgs {
    /// Compute only shard I of N (0 ≤ I < N; whole warm-start blocks, map rows or
    /// design points, the units u with u mod N = I) and write them as a part file
    /// for `bearing merge`. The merge of all N parts is byte for byte the run
    /// without --shard.
    #[arg(long, value_name = "I/N", value_parser = crate::flags::parse_shard)]
    pub shard: Option<Shard>,
    /// The part file of --shard; by default beside OUT: <OUT stem>.part-I-of-N.json
    /// (to be named when OUT is a device or FIFO, like /dev/null).
    #[arg(long, value_name = "FILE", requires = "shard")]
    pub part: Option<PathBuf>,
}

impl ShardArgs {
    /// The part file of shard `s` of a command writing `out`.
    fn part_path(&self, s: Shard, out: &Path) -> PathBuf {
        self.part
            .clone()
            .unwrap_or_else(|| sibling(out, &format!(".part-{}-of-{}", s.index, s.count), "json"))
    }
}

/// A campaign command ready to run: what it computes and where a whole run writes.
pub struct Job<'a> {
    pub campaign: Campaign,
    pub shard: &'a ShardArgs,
    pub params: &'a ParamArgs,
    /// The primary output (the default part file goes beside it).
    pub out: &'a Path,
    /// A whole run's outputs (flag, path): the assembled texts, then the provenance
    /// record and the run log. (A calibration runs whole through its own command,
    /// and here only with `--shard`.)
    pub outputs: Vec<(&'static str, PathBuf)>,
    pub threads: Option<usize>,
    /// What the progress bar counts (`values`, `cells`, `evaluations`).
    pub counting: &'static str,
}

/// The pieces of `units`, computed; `progress(done, total)` as work finishes.
pub type Compute<'a> =
    dyn Fn(&[usize], &(dyn Fn(usize, usize) + Sync)) -> Result<Vec<Piece>> + Sync + 'a;

/// `--lanes`, shared by the commands that run warm-started chains.
#[derive(Debug, Clone, Default, Args)]
pub struct LanesArgs {
    /// Trajectories integrated together per thread, in SIMD lanes: 1, 2, 4 or 8
    /// (default: this machine's f64 vector width, 4 with AVX2, else 2). 1 runs each
    /// trajectory on its own. The output does not depend on it, bit for bit.
    #[arg(long, value_parser = parse_lanes, value_name = "N")]
    lanes: Option<usize>,
}

impl LanesArgs {
    /// The lanes asked for, or the machine's default.
    pub fn lanes(&self) -> usize {
        self.lanes
            .unwrap_or_else(bearing_core::dynamics::lanes::default_lanes)
    }
}

/// `--lanes`: one of the lane counts the executor runs
/// ([`bearing_core::dynamics::lanes::LANE_COUNTS`]).
fn parse_lanes(s: &str) -> std::result::Result<usize, String> {
    use bearing_core::dynamics::lanes::LANE_COUNTS;
    let allowed = || {
        LANE_COUNTS
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    };
    match s.parse::<usize>() {
        Ok(n) if LANE_COUNTS.contains(&n) => Ok(n),
        _ => Err(format!("`{s}` lanes: allowed are {}", allowed())),
    }
}

/// Run `f` on `threads` worker threads (all cores by default).
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T> {
    match threads {
        Some(0) => Err(BadInput("--threads = 0: need at least 1 thread".into()).into()),
        Some(n) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("building the thread pool")?
            .install(f)),
        None => Ok(f()),
    }
}

/// The run log of a run: what it depended on besides its inputs.
fn run_log_text(command: &str, facts: Value) -> Result<String> {
    let log = json!({
        "about": "Not part of the result: the volatile facts of the run that wrote the \
                  files beside this one (the provenance record says what determines them).",
        "command": command,
        "git_revision": bearing_campaign::provenance::git_revision(),
        "run": facts,
    });
    Ok(serde_json::to_string_pretty(&log)? + "\n")
}

/// The files of a whole sweep or map from all its pieces: the assembled texts, the
/// provenance record (identity and summed statistics), and the run log.
fn whole_outputs(campaign: &Campaign, pieces: &[Piece], run_log: Value) -> Result<Vec<String>> {
    let a = assemble(campaign, pieces);
    let prov = serde_json::to_string_pretty(&with_totals(&campaign.identity, &a.totals))? + "\n";
    let mut texts = a.texts;
    texts.push(prov);
    texts.push(run_log_text(&campaign.command, run_log)?);
    Ok(texts)
}

/// Run a campaign command: every unit and its outputs, or with `--shard` the
/// shard's units and its part file. Outputs are checked before any work.
pub fn run_job(job: Job, units_work: &dyn Fn(&[usize]) -> usize, compute: &Compute) -> Result<()> {
    if job.threads == Some(0) {
        return Err(BadInput("--threads = 0: need at least 1 thread".into()).into());
    }
    let c = &job.campaign;
    let shard = job.shard.shard.unwrap_or(Shard::WHOLE);
    let units = shard.units(c.units, &c.unit)?;
    let part_path = job.shard.shard.map(|s| job.shard.part_path(s, job.out));
    if job.shard.part.is_none() {
        if let Some(p) = &part_path {
            refuse_beside_stream(job.out, [("--part", p.clone())].iter())?;
        }
    }
    let outputs: Vec<(&str, PathBuf)> = match &part_path {
        Some(p) => vec![("--part", p.clone())],
        None => job.outputs.clone(),
    };
    let mut plan = OutputPlan::new();
    if let Some(p) = &job.params.params {
        plan.input("--params", p);
    }
    let ids: Vec<OutputId> = outputs.iter().map(|(f, p)| plan.output(f, p)).collect();
    let set = plan.prepare(Contention::Wait(io::tell_on_stderr))?;
    let total = units_work(&units);
    let bar = Progress::bar(total as u64, &c.command, job.counting);
    let started = Instant::now();
    let (pieces, threads) = with_threads(job.threads, || {
        let pieces = compute(&units, &|d, _| bar.set(d as u64));
        (pieces, rayon::current_num_threads())
    })?;
    let pieces = pieces?;
    bar.finish();
    let wall = started.elapsed();
    let texts = match job.shard.shard {
        Some(s) => vec![Part {
            format: FORMAT.into(),
            campaign: c.clone(),
            shard: s,
            pieces,
            run: shard::run_facts(wall, threads),
        }
        .to_text()],
        None => whole_outputs(c, &pieces, shard::run_facts(wall, threads))?,
    };
    let contents: Vec<(OutputId, &[u8])> = ids
        .iter()
        .copied()
        .zip(texts.iter().map(String::as_bytes))
        .collect();
    set.commit(&contents)?;
    let what = match job.shard.shard {
        Some(s) => format!("shard {s}: {} of {} {}s", units.len(), c.units, c.unit),
        None => format!("{} {}s", c.units, c.unit),
    };
    let written: Vec<String> = outputs
        .iter()
        .map(|(_, p)| p.display().to_string())
        .collect();
    eprintln!(
        "{what}, {total} {} in {:.2} s of wall-clock time; wrote {}",
        job.counting,
        wall.as_secs_f64(),
        written.join(", ")
    );
    Ok(())
}

#[derive(Debug, Args)]
#[command(after_help = "\
Checks that the parts are every shard of one campaign exactly once (same command,
parameters, spec, program version and git revision; each part's checksum matching
its content) and writes what the command without --shard writes, byte for byte.
Nothing is written when a part is missing, duplicated, foreign, truncated or edited
(exit code 2, naming it). A part file is read only if it is a regular file or a pipe
of at most 64 MiB; its shard, units, texts (whole lines) and counts (sums within
u64) are checked before anything is allocated from them.

Outputs: a sweep's OUT (samples CSV), its table and provenance record and a run log;
a map's OUT (CSV), its provenance record and a run log; a calibration's design into
the search directory OUT (search.json, checkpoint.log), which `bearing calibrate ...
--out OUT --resume` then refines.

Examples:
  bearing map speed gap --x-from 0 --x-to 6000 --x-step 50 --y-from 0 --y-to 60 --y-step 1 --shard 0/4 --out map.csv
  (... shards 1/4, 2/4, 3/4 ...)
  bearing merge map.csv map.part-*-of-4.json")]
pub struct MergeArgs {
    /// The merged output: the CSV of a sweep or map (its other files beside it, named
    /// as the command names them), or the search directory of a calibration.
    pub out: PathBuf,
    /// The part files, one per shard, in any order.
    #[arg(required = true, value_name = "PARTS")]
    pub parts: Vec<PathBuf>,
    /// A sweep's per-value table; defaults to OUT with `-table` before the extension.
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
    /// The provenance record; defaults to OUT with `.json` as extension.
    #[arg(long, value_name = "FILE")]
    pub provenance: Option<PathBuf>,
    /// The run log; defaults to OUT with `.run.json` as extension.
    #[arg(long, value_name = "FILE")]
    pub run_log: Option<PathBuf>,
}

/// The outputs of a whole sweep or map, named as the commands name them by default.
pub fn default_outputs(
    command: &str,
    out: &Path,
    table: Option<&Path>,
    provenance: Option<&Path>,
    run_log: Option<&Path>,
) -> Vec<(&'static str, PathBuf)> {
    let or = |p: Option<&Path>, d: PathBuf| p.map(Path::to_path_buf).unwrap_or(d);
    let mut v = vec![("--out", out.to_path_buf())];
    if command == "sweep" {
        v.push(("--table", or(table, sibling(out, "-table", "csv"))));
    }
    v.push(("--provenance", or(provenance, out.with_extension("json"))));
    v.push(("--run-log", or(run_log, sibling(out, ".run", "json"))));
    v
}

/// [`default_outputs`], refusing a file derived from OUT's name when OUT is a
/// device, FIFO or descriptor (`--out /dev/null`): nothing is put beside it, so
/// such a file must be named (`--table`, `--provenance`, `--run-log`). `shard`: the
/// run writes a part file instead (checked by [`run_job`]), so nothing here.
pub fn checked_outputs(
    shard: Option<Shard>,
    command: &str,
    out: &Path,
    table: Option<&Path>,
    provenance: Option<&Path>,
    run_log: Option<&Path>,
) -> Result<Vec<(&'static str, PathBuf)>> {
    let outputs = default_outputs(command, out, table, provenance, run_log);
    let named = |flag: &str| match flag {
        "--table" => table.is_some(),
        "--provenance" => provenance.is_some(),
        "--run-log" => run_log.is_some(),
        _ => true,
    };
    if shard.is_none() {
        refuse_beside_stream(out, outputs.iter().filter(|(f, _)| !named(f)))?;
    }
    Ok(outputs)
}

/// Refuse `derived` (flag, default path) files when `out` is written through.
fn refuse_beside_stream<'a>(
    out: &Path,
    mut derived: impl Iterator<Item = &'a (&'static str, PathBuf)>,
) -> Result<()> {
    if !io::written_through(out) {
        return Ok(());
    }
    let Some((flag, default)) = derived.next() else {
        return Ok(());
    };
    let mut flags = vec![*flag];
    flags.extend(derived.map(|(f, _)| *f));
    Err(BadInput(format!(
        "{flag}: OUT {} is a device, FIFO or descriptor, so no file is made beside it \
         (it would be {}): name {} (FILE, or /dev/null to discard)",
        out.display(),
        default.display(),
        flags
            .iter()
            .map(|f| format!("{f} FILE"))
            .collect::<Vec<_>>()
            .join(", ")
    ))
    .into())
}

/// A calibration design's units as its identity plans them: `min(design, budget)`
/// design points of `identity.search`. Its headers are the search's start record,
/// which the search directory's own check (`calibrate --resume`) compares, so they
/// are taken as they are.
fn calibration_planned(c: &Campaign) -> std::result::Result<(usize, Vec<String>), String> {
    let search = &c.identity["search"];
    let field = |k: &str| {
        search[k]
            .as_u64()
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(|| format!("identity.search.{k} is not a count"))
    };
    Ok((field("design")?.min(field("budget")?), c.headers.clone()))
}

/// Read and check every part; nothing is written before all of them pass.
fn read_parts(paths: &[PathBuf]) -> Result<Vec<(String, Part)>> {
    paths
        .iter()
        .map(|p| {
            let name = p.display().to_string();
            let bytes = read_capped(p, TEXT_CAP_BYTES).map_err(|e| MergeError::Unreadable {
                part: name.clone(),
                why: e.reason(),
            })?;
            Ok((name.clone(), Part::from_text(&name, &bytes)?))
        })
        .collect()
}

pub fn merge_cmd(a: MergeArgs) -> Result<()> {
    let started = Instant::now();
    let parts = read_parts(&a.parts)?;
    let first = parts[0].0.clone();
    let merged = shard::merge(parts)?;
    let c = &merged.campaign;
    // The campaign must be the one its identity plans: a consistently crafted set
    // of parts (re-checksummed) cannot merge a smaller map or sweep.
    let planned = match c.command.as_str() {
        "map" => Some(bearing_campaign::map::planned(&c.identity)),
        "sweep" => Some(bearing_campaign::campaign::sweep_planned(&c.identity)),
        "calibrate" => Some(calibration_planned(c)),
        _ => None,
    };
    if let Some(planned) = planned {
        shard::check_plan(&first, c, planned)?;
    }
    let outputs = match c.command.as_str() {
        "sweep" | "map" => {
            if c.command == "map" && a.table.is_some() {
                return Err(
                    BadInput("--table: a map has no table (only a sweep has)".into()).into(),
                );
            }
            checked_outputs(
                None,
                &c.command,
                &a.out,
                a.table.as_deref(),
                a.provenance.as_deref(),
                a.run_log.as_deref(),
            )?
        }
        "calibrate" => {
            if a.table.is_some() || a.provenance.is_some() || a.run_log.is_some() {
                return Err(BadInput(
                    "--table, --provenance, --run-log: a calibration's design is merged into \
                     its search directory OUT (search.json, checkpoint.log), nothing else"
                        .into(),
                )
                .into());
            }
            design_outputs(&a.out)?
        }
        other => {
            return Err(MergeError::NotAPart {
                part: first,
                why: format!("its command `{other}` is not one this program shards"),
            }
            .into())
        }
    };
    // One header per file assembled from the pieces: a sweep's or map's files but
    // the provenance record and the run log; a calibration's every file.
    let assembled = match c.command.as_str() {
        "calibrate" => outputs.len(),
        _ => outputs.len() - 2,
    };
    if c.headers.len() != assembled {
        return Err(MergeError::Inconsistent {
            part: first,
            why: format!(
                "campaign.headers: {} header(s), but a {} assembles {assembled} file(s)",
                c.headers.len(),
                c.command
            ),
        }
        .into());
    }
    let mut plan = OutputPlan::new();
    for p in &a.parts {
        plan.input("part", p);
    }
    let ids: Vec<OutputId> = outputs.iter().map(|(f, p)| plan.output(f, p)).collect();
    let set = plan.prepare(Contention::Wait(io::tell_on_stderr))?;
    let shards: Vec<Value> = merged.runs.clone();
    let log = json!({
        "merge": {"wall_s": started.elapsed().as_secs_f64(), "host": shard::host()},
        "shards": shards,
    });
    let texts = if c.command == "calibrate" {
        assemble(c, &merged.pieces).texts
    } else {
        whole_outputs(c, &merged.pieces, log)?
    };
    let contents: Vec<(OutputId, &[u8])> = ids
        .iter()
        .copied()
        .zip(texts.iter().map(String::as_bytes))
        .collect();
    set.commit(&contents)?;
    let written: Vec<String> = outputs
        .iter()
        .map(|(_, p)| p.display().to_string())
        .collect();
    eprintln!(
        "merged {} shards ({} {}s of a {}) in {:.3} s; wrote {}",
        merged.runs.len(),
        c.units,
        c.unit,
        c.command,
        started.elapsed().as_secs_f64(),
        written.join(", ")
    );
    Ok(())
}

/// Where `bearing merge` writes a calibration's design: DIR's search.json and
/// checkpoint.log, in a DIR that holds no search yet (made when missing).
pub fn design_outputs(dir: &Path) -> Result<Vec<(&'static str, PathBuf)>> {
    use bearing_paper::calibrate::{CalibrateError, CHECKPOINT, SEARCH_JSON};
    for f in [SEARCH_JSON, CHECKPOINT] {
        if dir.join(f).exists() {
            return Err(CalibrateError::Exists {
                dir: dir.display().to_string(),
                file: f.to_string(),
            }
            .into());
        }
    }
    io::create_output_dir(dir)?;
    Ok(vec![
        ("OUT", dir.join(SEARCH_JSON)),
        ("OUT", dir.join(CHECKPOINT)),
    ])
}
