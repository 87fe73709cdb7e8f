//! The reproduction's commands: `bearing claims` (the paper's claims, measured) and
//! `bearing calibrate` (a search of the unknown parameters against them).

use super::{BadInput, ParamArgs, Progress, Result};
use anyhow::Context;
use bearing_campaign::io::{self, Contention, OutputId, OutputPlan};
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
#[command(after_help = "\
Every claim of the paper is an entry of paper/claims.toml: the run that measures it, the
statistic, the target and its tolerance. Each run is made once and shared by the claims
that need it. A failing claim is a measurement, not an error: the exit code is 0 unless
the input is bad (2) or a run fails (1).

The distance column is 0 for a claim that holds and grows with the miss, in units of
the claim's own tolerance (about 1 = missed by its tolerance), so near-misses rank.

Examples:
  bearing claims --profile quick
  bearing claims --only fig06-vc-strongest,fig04-chaos-onset --set damping_ns_per_m=200
  bearing claims --reading regime=visual --out claims.json
  bearing claims --profile paper --out paper/claims.json --update-report paper/REPRODUCTION.md")]
pub struct ClaimsArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// quick (seconds; tests and calibration) or paper (the committed report).
    #[arg(long, default_value = "paper")]
    pub profile: String,
    /// Only these claim ids, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    #[command(flatten)]
    pub lanes: super::merge::LanesArgs,
    /// A reading of the paper's words, NAME=VALUE (repeatable): regime=strict (the
    /// classifier's classes) or regime=visual (what the bifurcation diagram shows).
    #[arg(long = "reading", value_name = "NAME=VALUE")]
    pub readings: Vec<String>,
    /// JSON of the evaluation: every claim with its measurement, verdict and distance,
    /// the parameters and the readings.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Rewrite the generated claims table of this Markdown report (between its
    /// markers) from this evaluation.
    #[arg(long, value_name = "FILE")]
    pub update_report: Option<PathBuf>,
}

#[derive(Debug, Args)]
#[command(after_help = "\
The search minimises the number of failed claims, then their summed distance (as for
`bearing claims`). Every free dimension maps to the unit interval: KEY=LO..HI
(linear), KEY=log:LO..HI (logarithmic, LO > 0), KEY=a|b (a choice, e.g.
model=improved|traditional). A Sobol design comes first (--design points), then
Nelder-Mead refines (--method). The result depends on --seed, never on --threads or
--lanes.

Keys the claims runs set themselves: speed_rpm (every run: it cannot be free); model
(the compare run of Fig. 3 runs both models); gap_um (the gap sweep of Fig. 11),
eccentricity_um (the eccentricity sweep of Fig. 12), mass_kg (the mass sweep of Fig.
13): free values of these hold for every other run.

The refinement stops evaluating a set, cheapest runs first, once it has failed more
claims than the set it is compared with (the best so far, or the Nelder-Mead vertex it
competes with): it cannot outrank it. Such a set is pruned (evaluations.csv says so);
the search visits the same sets and ends at the same best set as with --no-prune. The
design evaluates every claim of every set.

Every evaluation is appended to DIR/checkpoint.log as it finishes; after an interruption
the same command with --resume ends exactly where an uninterrupted search would.
Outputs in DIR: evaluations.csv, best.toml, pareto.csv, conflicts.csv, groups.csv (which
sets pass which figure groups, and the fewest sets that pass them all), search.json.

Examples:
  bearing calibrate --free damping_ns_per_m=log:50..800,eccentricity_um=2..30 --budget 200 --seed 1 --out cal
  bearing calibrate --free gap_um=5..25,model=improved|traditional --reading regime=strict|visual --budget 400 --seed 2 --out cal2
  bearing calibrate --free damping_ns_per_m=log:50..800 --budget 200 --seed 1 --out cal --resume")]
pub struct CalibrateArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Free parameters, comma-separated or repeated: KEY=LO..HI, KEY=log:LO..HI, KEY=a|b.
    #[arg(long, value_delimiter = ',', value_name = "KEY=RANGE")]
    pub free: Vec<String>,
    /// A reading of the paper's words: fixed (regime=visual) or searched (regime=strict|visual).
    #[arg(long = "reading", value_name = "NAME=VALUES")]
    pub readings: Vec<String>,
    /// Evaluations in all (the design included).
    #[arg(long)]
    pub budget: usize,
    /// Seed of the Sobol scramble and of CMA-ES.
    #[arg(long)]
    pub seed: u32,
    /// Points of the Sobol design; a quarter of the budget, rounded down to a power of
    /// two, by default.
    #[arg(long)]
    pub design: Option<usize>,
    /// Refinement method: nelder-mead (the default: best in the measured comparison,
    /// paper/CALIBRATION.md), cmaes, pso, or sobol (the design continued).
    #[arg(long, default_value = "nelder-mead")]
    pub method: String,
    /// quick (the default: ~1-2 s of CPU per evaluation) or paper.
    #[arg(long, default_value = "quick")]
    pub profile: String,
    /// Only these claim ids, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub lanes: super::merge::LanesArgs,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Continue the search in DIR (same free keys, ranges, seed, budget, profile).
    #[arg(long)]
    pub resume: bool,
    /// Evaluate every claim of every set, also in the refinement (no pruning).
    #[arg(long)]
    pub no_prune: bool,
    /// Stop after this many new evaluations, as if killed (tests of --resume).
    #[arg(long, hide = true)]
    pub stop_after: Option<usize>,
    /// With --shard: evaluate only these design points, into a part file (the
    /// refinement, which needs every design point, runs on one machine after
    /// `bearing merge DIR PARTS...`, with --resume).
    #[command(flatten)]
    pub shard: super::merge::ShardArgs,
}

/// The search the arguments describe, and its claims, checked before any work.
pub fn calibrate_setup(
    a: &CalibrateArgs,
) -> Result<(
    bearing_paper::calibrate::Search,
    bearing_paper::claims::ClaimSet,
)> {
    use bearing_paper::calibrate::{self, methods::Method, space::Space, Search};
    use bearing_paper::claims::ClaimSet;
    let params = a.params.resolve()?;
    let profile: bearing_paper::claims::Profile = super::parse_named(&a.profile)?;
    let method: Method = super::parse_named(&a.method)?;
    let set = ClaimSet::embedded().select(&a.only)?;
    let space = Space::parse(&a.free, &a.readings, &params, &set)?;
    if a.budget == 0 {
        return Err(calibrate::CalibrateError::Budget.into());
    }
    let design = a.design.unwrap_or(calibrate::default_design(a.budget));
    if design == 0 || design > a.budget {
        return Err(calibrate::CalibrateError::Design {
            design,
            budget: a.budget,
        }
        .into());
    }
    if let Some(0) = a.threads {
        return Err(BadInput("--threads = 0: need at least 1 thread".into()).into());
    }
    let search = Search {
        space,
        claims: set.claims.iter().map(|c| c.id.clone()).collect(),
        seed: a.seed,
        budget: a.budget,
        design,
        method,
        profile,
        params,
    };
    Ok((search, set))
}

/// `calibrate --shard I/N`: evaluate the shard's design points into a part file.
fn calibrate_shard(
    a: &CalibrateArgs,
    search: &bearing_paper::calibrate::Search,
    set: &bearing_paper::claims::ClaimSet,
) -> Result<()> {
    use bearing_paper::calibrate::shard;
    if a.resume || a.stop_after.is_some() {
        return Err(BadInput(
            "--shard evaluates design points into a part file: --resume and --stop-after \
             belong to the search run on one machine"
                .into(),
        )
        .into());
    }
    let job = super::merge::Job {
        campaign: shard::campaign(search, set),
        shard: &a.shard,
        params: &a.params,
        out: &a.out,
        outputs: vec![],
        threads: a.threads,
        counting: "evaluations",
    };
    super::merge::run_job(job, &|units| units.len(), &|units, progress| {
        Ok(shard::design_pieces(
            search,
            set,
            a.lanes.lanes(),
            units,
            progress,
        ))
    })
}

pub fn calibrate_cmd(a: CalibrateArgs) -> Result<()> {
    use bearing_paper::calibrate::{self, outputs};
    let (search, set) = calibrate_setup(&a)?;
    if a.shard.shard.is_some() {
        return calibrate_shard(&a, &search, &set);
    }
    let known = calibrate::prepare(&a.out, &search, a.resume)?;
    // DIR is an output directory: made when missing (its files are checked below).
    io::create_output_dir(&a.out)?;
    if !a.resume {
        // The search's identity first, so that an interrupted search can be resumed.
        let start = outputs::search_json(&search, &set, &[], false);
        let text = serde_json::to_string_pretty(&start)? + "\n";
        io::write_atomic(&a.out.join(calibrate::SEARCH_JSON), text.as_bytes())?;
    }
    // Every output of the search, checked and locked for the whole run (the
    // checkpoint is appended to directly as evaluations finish, a journal; at the
    // end it is replaced by its canonical form with the other files).
    let mut paths = calibrate::output_paths(&a.out);
    paths.push(a.out.join(calibrate::CHECKPOINT));
    let mut plan = OutputPlan::new();
    if let Some(p) = &a.params.params {
        plan.input("--params", p);
    }
    let ids: Vec<OutputId> = paths.iter().map(|p| plan.output("--out", p)).collect();
    let set_out = plan.prepare(Contention::Wait(io::tell_on_stderr))?;
    let bar = super::Progress::bar(a.budget as u64, "calibrating", "evaluations");
    let best = std::sync::Mutex::new(None::<(usize, f64)>);
    let progress = |e: &calibrate::evaluator::Entry, done: usize| {
        let r = e.record.rank();
        let mut b = best.lock().unwrap();
        if b.is_none_or(|(f, d)| r.0 < f || (r.0 == f && r.1 < d)) {
            *b = Some(r);
        }
        if let Some((f, d)) = *b {
            bar.say(format!("calibrating, best: {f} failed, distance {d:.2}"));
        }
        bar.set(done as u64);
    };
    let started = std::time::Instant::now();
    let job = || {
        calibrate::run(
            &a.out,
            &search,
            &set,
            known,
            calibrate::Effort {
                prune: !a.no_prune,
                lanes: a.lanes.lanes(),
            },
            a.stop_after,
            &progress,
        )
    };
    let finished = match a.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("building the thread pool")?
            .install(job),
        None => job(),
    }
    .with_context(|| format!("writing {}", a.out.join(calibrate::CHECKPOINT).display()))?;
    bar.finish();
    let wall = started.elapsed().as_secs_f64();
    let rate = |n: usize| 3600.0 * n as f64 / wall.max(1e-9);
    if finished.interrupted {
        eprintln!(
            "stopped after {} new evaluations ({:.0} per hour); continue with --resume",
            finished.fresh,
            rate(finished.fresh)
        );
        return Ok(());
    }
    let texts = outputs::render(&search, &set, &finished.entries);
    let checkpoint = calibrate::evaluator::canonical_checkpoint(&finished.entries);
    let contents: Vec<(OutputId, &[u8])> = ids
        .iter()
        .copied()
        .zip(
            texts
                .iter()
                .map(String::as_bytes)
                .chain([checkpoint.as_bytes()]),
        )
        .collect();
    set_out.commit(&contents)?;
    let entries = &finished.entries;
    if a.resume && finished.fresh == 0 {
        eprintln!(
            "the search in {} was already finished: its checkpoint holds all {} evaluations, \
             none was made again (its outputs are written from them)",
            a.out.display(),
            entries.len()
        );
    }
    if let Some(b) = outputs::best(entries) {
        let r = &entries[b].record;
        eprintln!(
            "best: evaluation {b} of {}: {} of {} claims fail, summed distance {:.3}; wrote {}",
            entries.len(),
            r.failed(),
            r.claims.len(),
            r.distance(),
            a.out.display()
        );
    }
    eprintln!(
        "{} evaluations ({} new) in {wall:.1} s wall: {:.0} new evaluations per hour",
        entries.len(),
        finished.fresh,
        rate(finished.fresh)
    );
    let pruned = outputs::pruned_count(entries);
    eprintln!(
        "{pruned} of {} evaluations pruned (stopped once they could not outrank the set they \
         were compared with){}",
        entries.len(),
        if a.no_prune { "; --no-prune" } else { "" }
    );
    Ok(())
}

pub fn claims_cmd(a: ClaimsArgs) -> Result<()> {
    use bearing_paper::claims::{self, report, ClaimSet, Readings};
    let params = a.params.resolve()?;
    let profile: claims::Profile = super::parse_named(&a.profile)?;
    let mut readings = Readings::default();
    for r in &a.readings {
        readings.set(r)?;
    }
    let set = ClaimSet::embedded().select(&a.only)?;
    let report_text = match &a.update_report {
        Some(path) => {
            let text = bearing_core::config::read::read_capped_text(
                path,
                bearing_core::config::read::TEXT_CAP_BYTES,
            )
            .map_err(|e| BadInput(format!("cannot read {e}")))?;
            if report::replace_table(&text, "").is_none() {
                return Err(BadInput(format!(
                    "{} has no generated claims table (the markers `{}` and `{}`)",
                    path.display(),
                    report::TABLE_BEGIN,
                    report::TABLE_END
                ))
                .into());
            }
            Some((path.clone(), text))
        }
        None => None,
    };
    let mut plan = OutputPlan::new();
    if let Some(p) = &a.params.params {
        plan.input("--params", p);
    }
    let out_id = a.out.as_deref().map(|p| plan.output("--out", p));
    let report_id = report_text
        .as_ref()
        .map(|(p, _)| plan.output("--update-report", p));
    let outputs = plan.prepare(Contention::Wait(io::tell_on_stderr))?;
    let progress = Progress::spinner(&format!(
        "evaluating {} claims ({} runs, {} profile)",
        set.claims.len(),
        set.runs_needed().len(),
        profile
    ));
    let started = std::time::Instant::now();
    let evaluation = claims::evaluate(&set, &params, profile, readings, a.lanes.lanes())?;
    progress.finish();
    let json = report::json(&evaluation, &params);
    let json_text = serde_json::to_string_pretty(&json)? + "\n";
    let table = report::markdown_table(&json);
    let updated = report_text.map(|(path, text)| {
        let new = report::replace_table(&text, &table).expect("markers checked above");
        (path, new)
    });
    let mut contents: Vec<(OutputId, &[u8])> = vec![];
    if let Some(id) = out_id {
        contents.push((id, json_text.as_bytes()));
    }
    if let (Some(id), Some((_, text))) = (report_id, &updated) {
        contents.push((id, text.as_bytes()));
    }
    outputs.commit(&contents)?;
    let written: Vec<&Path> = a
        .out
        .iter()
        .chain(updated.iter().map(|(p, _)| p))
        .map(PathBuf::as_path)
        .collect();
    eprintln!("{}", report::text_table(&evaluation));
    eprintln!(
        "evaluated in {:.2} s wall{}",
        started.elapsed().as_secs_f64(),
        written
            .iter()
            .map(|p| format!("; wrote {}", p.display()))
            .collect::<String>()
    );
    Ok(())
}
