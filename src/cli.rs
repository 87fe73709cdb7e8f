//! The command line: arguments parsed by clap, validated into trusted types
//! ([`Params`], [`SweepSpec`], ...) before anything runs or any file is written,
//! then handed to the library.

use anyhow::{Context, Result};
use bearing_dynamics::analysis::poincare::SectionPeriod;
use bearing_dynamics::analysis::steady::{self, SteadySpec};
use bearing_dynamics::analysis::sweep::{self, Direction, SweepParameter, SweepSpec};
use bearing_dynamics::config::{ContactModel, ParamError, Params};
use clap::{Args, Parser, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

const AFTER_HELP: &str = "\
Examples:
  bearing simulate --set speed_rpm=280 --out run.csv --summary run.json
  bearing sweep speed --from 0 --to 6000 --step 50 --direction both --out sweep.csv
  bearing figures --profile paper
  bearing tui

Parameters come from a TOML file (--params; the paper's set, paper/params.toml, by
default). Any of them can be overridden with --set KEY=VALUE using the flat key
names: speed_rpm, radial_load_n, model, mass_kg, damping_ns_per_m,
stiffness_n_per_m, eccentricity_um, balls, pitch_diameter_mm, ball_diameter_mm,
gap_um, hertz_constant, rel_tol, abs_tol_nm. `bearing params` prints a full file.

Exit codes: 0 success, 1 failure, 2 bad input (the message names the parameter,
its value and the allowed range).";

/// Rotor on a ball bearing with clearance: simulate, sweep, reproduce the paper's
/// figures, explore in a terminal dashboard.
#[derive(Debug, Parser)]
#[command(name = "bearing", version, about, after_help = AFTER_HELP)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate one operating point: a CSV time series and a JSON summary.
    Simulate(SimulateArgs),
    /// Bifurcation sweep of one parameter: Poincaré values of Y per value, classified.
    Sweep(SweepArgs),
    /// Regenerate the paper's figures as SVG (with CSV and provenance beside each).
    Figures(FiguresArgs),
    /// Terminal dashboard: scrub parameters, watch orbit, spectrum and Poincaré section.
    Tui(TuiArgs),
    /// Print a parameter file (the paper's set with any --set applied).
    Params(ParamsArgs),
    /// Check the paper's claims (paper/claims.toml): measure each, say whether it holds.
    Claims(ClaimsArgs),
    /// Search free parameters for the set that reproduces most of the paper's claims.
    Calibrate(CalibrateArgs),
}

/// Where the parameters come from; shared by every subcommand that simulates.
#[derive(Debug, Args)]
pub struct ParamArgs {
    /// Parameter file (TOML); the paper's set (paper/params.toml) when omitted.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Override one parameter, e.g. --set gap_um=20 (repeatable; flat key names).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Contact model: improved (the paper's, eqs. 18-23) or traditional (collinear).
    #[arg(long, value_name = "MODEL")]
    pub model: Option<ContactModel>,
}

impl ParamArgs {
    pub fn resolve(&self) -> Result<Params, ParamError> {
        let mut p = Params::load_or_paper(self.params.as_deref())?.with_overrides(&self.sets)?;
        if let Some(m) = self.model {
            p = p.set("model", m.name())?;
        }
        Ok(p)
    }
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Time dropped before recording, s (starts at the static rest position).
    #[arg(long, default_value_t = 0.5, value_name = "S")]
    pub transient_s: f64,
    /// Length of the recorded steady state, s: rounded down to whole forcing periods
    /// (at least one). The run also covers 100 VC periods for the Poincaré section.
    #[arg(long, default_value_t = 1.0, value_name = "S")]
    pub duration_s: f64,
    /// Sampling rate of the CSV and the spectrum, Hz.
    #[arg(long, default_value_t = 5000.0, value_name = "HZ")]
    pub sample_rate_hz: f64,
    /// CSV time series: t, u, v, u', v' in SI units.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// JSON summary: f_r, f_vc, spectral peaks, min/max Y, regime, solver statistics.
    #[arg(long, value_name = "FILE")]
    pub summary: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The swept parameter: speed (rpm), gap (µm, diametral), eccentricity (µm), mass (kg).
    pub parameter: SweepParameter,
    /// First value, in the parameter's unit (rpm, µm, µm, kg).
    #[arg(long, allow_negative_numbers = true)]
    pub from: f64,
    /// Last value, in the parameter's unit.
    #[arg(long, allow_negative_numbers = true)]
    pub to: f64,
    /// Step, in the parameter's unit (> 0).
    #[arg(long, allow_negative_numbers = true)]
    pub step: f64,
    /// up (from -> to), down (to -> from) or both; warm starts make the two differ
    /// where the response has several attractors (the paper's "jumping phenomenon").
    #[arg(long, default_value = "up")]
    pub direction: Direction,
    /// Time dropped at each value before sampling, s.
    #[arg(long, default_value_t = sweep::DEFAULT_TRANSIENT_S, value_name = "S")]
    pub transient_s: f64,
    /// Poincaré samples per value (the 0-1 test for chaos needs at least 100; with
    /// fewer its K is reported as NaN and the class rests on the section and the
    /// Lyapunov exponent).
    #[arg(long, default_value_t = 100)]
    pub samples: usize,
    /// Section period: vc (1/f_vc, the paper's figures), shaft (60/n), or forcing
    /// (the common period of shaft and VC forcing).
    #[arg(long, default_value = "vc")]
    pub section: SectionPeriod,
    /// Values per parallel block. Inside a block each value starts from the previous
    /// value's end state; a block's first value starts from the rest position settled
    /// for one transient at the value before it. The output depends on this, never on
    /// --threads.
    #[arg(long, default_value_t = sweep::DEFAULT_BLOCK_SIZE)]
    pub block_size: usize,
    /// Mass sweeps: the radial load follows the rotor's weight, W = m g (by default
    /// it stays at the parameter set's radial_load_n for every mass).
    #[arg(long)]
    pub load_follows_weight: bool,
    /// Worker threads (default: all cores). The output does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub params: ParamArgs,
    /// CSV of the Poincaré samples: parameter, direction, sample, Y.
    #[arg(long, value_name = "FILE", default_value = "sweep.csv")]
    pub out: PathBuf,
    /// CSV table per value: class, period, 0-1 test K, Lyapunov exponent, min/max Y.
    /// Defaults to OUT with `-table` before the extension.
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
    /// Provenance JSON; defaults to OUT with `.json` as extension.
    #[arg(long, value_name = "FILE")]
    pub provenance: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// quick (small, for tests) or paper (full fidelity, the committed figures).
    #[arg(long, default_value = "paper")]
    pub profile: String,
    /// Only these figure ids, comma-separated (e.g. fig04,fig11).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "figures")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct TuiArgs {
    /// Parameter file to start from (the paper's set when omitted).
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
}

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
Nelder-Mead refines (--method). The result depends on --seed, never on --threads.

Keys the claims runs set themselves: speed_rpm (every run: it cannot be free); model
(the compare run of Fig. 3 runs both models); gap_um (the gap sweep of Fig. 11),
eccentricity_um (the eccentricity sweep of Fig. 12), mass_kg (the mass sweep of Fig.
13): free values of these hold for every other run.

Every evaluation is appended to DIR/checkpoint.log as it finishes; after an interruption
the same command with --resume ends exactly where an uninterrupted search would.
Outputs in DIR: evaluations.csv, best.toml, pareto.csv, conflicts.csv, search.json.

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
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Continue the search in DIR (same free keys, ranges, seed, budget, profile).
    #[arg(long)]
    pub resume: bool,
    /// Stop after this many new evaluations, as if killed (tests of --resume).
    #[arg(long, hide = true)]
    pub stop_after: Option<usize>,
}

#[derive(Debug, Args)]
pub struct ParamsArgs {
    #[command(flatten)]
    pub params: ParamArgs,
}

/// Bad input that is not a parameter: arguments that contradict each other.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// Whether an error is the user's input (exit code 2) rather than a failure (1).
pub fn is_bad_input(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.is::<ParamError>()
            || e.is::<BadInput>()
            || e.is::<bearing_dynamics::analysis::sweep::SpecError>()
            || e.is::<bearing_dynamics::figures::UnknownFigure>()
            || e.is::<bearing_dynamics::calibrate::CalibrateError>()
            || e.is::<bearing_dynamics::calibrate::space::SpaceError>()
            || e.downcast_ref::<bearing_dynamics::claims::ClaimsError>()
                .is_some_and(|c| c.is_bad_input())
    })
}

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Simulate(a) => simulate(a),
        Command::Sweep(a) => sweep_cmd(a),
        Command::Figures(a) => {
            let profile = a.profile.parse().map_err(BadInput)?;
            let report = bearing_dynamics::figures::run(&bearing_dynamics::figures::Options {
                profile,
                only: a.only,
                out: a.out,
            })?;
            eprintln!("{report}");
            Ok(())
        }
        Command::Tui(a) => {
            let params = Params::load_or_paper(a.params.as_deref())?;
            bearing_dynamics::tui::run(params, a.params)
        }
        Command::Params(a) => {
            print!("{}", a.params.resolve()?.to_toml_string());
            Ok(())
        }
        Command::Claims(a) => claims_cmd(a),
        Command::Calibrate(a) => calibrate_cmd(a),
    }
}

fn calibrate_cmd(a: CalibrateArgs) -> Result<()> {
    use bearing_dynamics::calibrate::{self, methods::Method, outputs, space::Space, Search};
    use bearing_dynamics::claims::ClaimSet;
    let params = a.params.resolve()?;
    let profile: bearing_dynamics::claims::Profile = a.profile.parse().map_err(BadInput)?;
    let method: Method = a.method.parse().map_err(BadInput)?;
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
    let known = calibrate::prepare(&a.out, &search, a.resume)?;
    let mut paths = calibrate::output_paths(&a.out);
    paths.push(a.out.join(calibrate::CHECKPOINT));
    check_outputs(paths.iter().map(PathBuf::as_path))?;
    if !a.resume {
        let start = outputs::search_json(&search, &set, &[], false);
        write_outputs(&[(
            a.out.join(calibrate::SEARCH_JSON).as_path(),
            (serde_json::to_string_pretty(&start)? + "\n").as_bytes(),
        )])?;
    }
    let bar = calibrate_bar(a.budget);
    let best = std::sync::Mutex::new(None::<(usize, f64)>);
    let progress = |e: &calibrate::evaluator::Entry, done: usize| {
        let r = e.record.rank();
        let mut b = best.lock().unwrap();
        if b.is_none_or(|(f, d)| r.0 < f || (r.0 == f && r.1 < d)) {
            *b = Some(r);
        }
        if let (Some(bar), Some((f, d))) = (&bar, *b) {
            bar.set_message(format!("best: {f} failed, distance {d:.2}"));
            bar.set_position(done as u64);
        }
    };
    let started = std::time::Instant::now();
    let job = || calibrate::run(&a.out, &search, &set, known, a.stop_after, &progress);
    let finished = match a.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("building the thread pool")?
            .install(job),
        None => job(),
    }
    .with_context(|| format!("writing {}", a.out.join(calibrate::CHECKPOINT).display()))?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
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
    let mut files: Vec<(PathBuf, &[u8])> = paths
        .iter()
        .zip(
            texts
                .iter()
                .map(|t| t.as_bytes())
                .chain([checkpoint.as_bytes()]),
        )
        .map(|(p, t)| (p.clone(), t))
        .collect();
    files.sort_by(|x, y| x.0.cmp(&y.0));
    let refs: Vec<(&Path, &[u8])> = files.iter().map(|(p, t)| (p.as_path(), *t)).collect();
    write_outputs(&refs)?;
    let entries = &finished.entries;
    if let Some(b) = outputs::best(entries) {
        let r = &entries[b].record;
        println!(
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
    Ok(())
}

/// The calibration's progress bar with the best score so far; none off a terminal.
fn calibrate_bar(budget: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(budget as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "calibrating [{bar:30}] {pos}/{len} evaluations, {msg}, {elapsed} elapsed, eta {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    Some(bar)
}

fn claims_cmd(a: ClaimsArgs) -> Result<()> {
    use bearing_dynamics::claims::{self, report, ClaimSet, Readings};
    let params = a.params.resolve()?;
    let profile: claims::Profile = a.profile.parse().map_err(BadInput)?;
    let mut readings = Readings::default();
    for r in &a.readings {
        readings.set(r)?;
    }
    let set = ClaimSet::embedded().select(&a.only)?;
    let report_text = match &a.update_report {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| BadInput(format!("cannot read {}: {e}", path.display())))?;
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
    check_outputs(
        a.out
            .iter()
            .chain(report_text.iter().map(|(p, _)| p))
            .map(PathBuf::as_path),
    )?;
    let progress = Progress::spinner(&format!(
        "evaluating {} claims ({} runs, {} profile)",
        set.claims.len(),
        set.runs_needed().len(),
        profile
    ));
    let started = std::time::Instant::now();
    let evaluation = claims::evaluate(&set, &params, profile, readings)?;
    progress.finish();
    let json = report::json(&evaluation, &params);
    let json_text = serde_json::to_string_pretty(&json)? + "\n";
    let table = report::markdown_table(&json);
    let updated = report_text.map(|(path, text)| {
        let new = report::replace_table(&text, &table).expect("markers checked above");
        (path, new)
    });
    let mut files: Vec<(&Path, &[u8])> = vec![];
    if let Some(p) = &a.out {
        files.push((p.as_path(), json_text.as_bytes()));
    }
    if let Some((p, text)) = &updated {
        files.push((p.as_path(), text.as_bytes()));
    }
    write_outputs(&files)?;
    println!("{}", report::text_table(&evaluation));
    eprintln!(
        "evaluated in {:.2} s wall{}",
        started.elapsed().as_secs_f64(),
        files
            .iter()
            .map(|(p, _)| format!("; wrote {}", p.display()))
            .collect::<String>()
    );
    Ok(())
}

fn positive(name: &str, value: f64, unit: &str) -> Result<(), BadInput> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(BadInput(format!(
            "--{name} = {value}: must be a finite number > 0 {unit}"
        )))
    }
}

fn simulate(a: SimulateArgs) -> Result<()> {
    let params = a.params.resolve()?;
    if !(a.transient_s.is_finite() && a.transient_s >= 0.0) {
        return Err(BadInput(format!(
            "--transient-s = {}: must be a finite number ≥ 0 s",
            a.transient_s
        ))
        .into());
    }
    positive("duration-s", a.duration_s, "s")?;
    positive("sample-rate-hz", a.sample_rate_hz, "Hz")?;
    let spec = SteadySpec {
        transient_s: a.transient_s,
        duration_s: a.duration_s,
        sample_rate_hz: a.sample_rate_hz,
        ..SteadySpec::default()
    };
    check_run_size(&params, &spec)?;
    check_outputs(
        [a.out.as_deref(), a.summary.as_deref()]
            .into_iter()
            .flatten(),
    )?;
    let progress = Progress::bar(1000, "simulating", "‰ of the rotor time");
    let run = steady::analyse_with_progress(&params, &spec, &|f| {
        progress.set((f * 1000.0) as u64);
        true
    })
    .context("simulation failed")?;
    progress.finish();
    let csv = a.out.as_ref().map(|_| steady::time_series_csv(&run.steady));
    let summary = a
        .summary
        .as_ref()
        .map(|_| serde_json::to_string_pretty(&steady::summary_json(&params, &spec, &run)))
        .transpose()?
        .map(|t| t + "\n");
    let files: Vec<(&Path, &[u8])> = [(&a.out, &csv), (&a.summary, &summary)]
        .into_iter()
        .filter_map(|(p, t)| Some((p.as_deref()?, t.as_deref()?.as_bytes())))
        .collect();
    write_outputs(&files)?;
    eprintln!("{}", steady::summary_text(&run));
    Ok(())
}

/// Most uniform samples one `simulate` keeps (40 bytes each in memory, ~80 in CSV).
const MAX_SAMPLES: usize = 5_000_000;
/// Most solver steps one `simulate` may need: about a minute (a step is 6 RHS
/// evaluations of ~70 ns, plus the Lyapunov shadow's).
const MAX_STEPS: f64 = 1.0e8;

/// Refuse, before any work, a run that would not fit in memory or time.
fn check_run_size(params: &Params, spec: &SteadySpec) -> Result<(), BadInput> {
    let model = bearing_dynamics::model::RotorBearing::from_params(params);
    let plan = steady::RunPlan::new(&model, spec);
    if plan.samples > MAX_SAMPLES {
        return Err(BadInput(format!(
            "the steady window is {:.6} s (--duration-s {} rounded to whole forcing periods, \
             at least one) and at --sample-rate-hz {} that is {} samples; at most \
             {MAX_SAMPLES}: shorten the window, lower the rate, or raise the speed",
            plan.window, spec.duration_s, spec.sample_rate_hz, plan.samples
        )));
    }
    let steps = plan.min_steps(&model);
    if steps > MAX_STEPS {
        return Err(BadInput(format!(
            "this run covers {:.4} s of rotor time (transient, window and {} section periods) \
             and needs at least {steps:.1e} solver steps; at most {MAX_STEPS:e}: \
             shorten --transient-s or --duration-s, or raise the speed",
            plan.t_end, spec.section_samples
        )));
    }
    Ok(())
}

/// Every output path must be writable before the work starts (a typo in a directory
/// must not cost a long run).
fn check_outputs<'a>(paths: impl IntoIterator<Item = &'a Path>) -> Result<()> {
    for p in paths {
        bearing_dynamics::io::check_writable(p)
            .map_err(|e| BadInput(format!("cannot write {}: {e}", p.display())))?;
    }
    Ok(())
}

/// Write a command's outputs together: all or none.
fn write_outputs(files: &[(&Path, &[u8])]) -> Result<()> {
    let names: Vec<String> = files.iter().map(|(p, _)| p.display().to_string()).collect();
    bearing_dynamics::io::write_all_atomic(files)
        .with_context(|| format!("writing {}", names.join(", ")))
}

fn sibling(path: &Path, suffix: &str, ext: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!("{stem}{suffix}.{ext}"))
}

fn sweep_cmd(a: SweepArgs) -> Result<()> {
    let params = a.params.resolve()?;
    let spec = SweepSpec {
        parameter: a.parameter,
        from: a.from,
        to: a.to,
        step: a.step,
        direction: a.direction,
        transient_s: a.transient_s,
        samples: a.samples,
        section: a.section,
        block_size: a.block_size,
        load_follows_weight: a.load_follows_weight,
    };
    // Every value is validated (as a parameter set) before any work starts.
    spec.validate(&params)?;
    if let Some(0) = a.threads {
        return Err(BadInput("--threads = 0: need at least 1 thread".into()).into());
    }
    let table = a
        .table
        .clone()
        .unwrap_or_else(|| sibling(&a.out, "-table", "csv"));
    let provenance = a
        .provenance
        .clone()
        .unwrap_or_else(|| a.out.with_extension("json"));
    check_outputs([a.out.as_path(), table.as_path(), provenance.as_path()])?;
    let total = spec.total_points();
    let progress = Progress::bar(total as u64, "sweeping", "values");
    let job = || sweep::run_sweep(&params, &spec, &|done, _| progress.set(done as u64));
    let result = match a.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("building the thread pool")?
            .install(job),
        None => job(),
    }
    .context("sweep failed")?;
    progress.finish();
    let prov = serde_json::to_string_pretty(&result.provenance_json())? + "\n";
    let (samples, rows) = (result.samples_csv(), result.table_csv());
    write_outputs(&[
        (a.out.as_path(), samples.as_bytes()),
        (table.as_path(), rows.as_bytes()),
        (provenance.as_path(), prov.as_bytes()),
    ])?;
    eprintln!(
        "{} values in {:.2} s ({}); wrote {}, {}, {}",
        result.points.len(),
        result.wall.as_secs_f64(),
        result.stats,
        a.out.display(),
        table.display(),
        provenance.display()
    );
    Ok(())
}

/// A progress indicator on a terminal; nothing when stderr is not one.
pub struct Progress(Option<indicatif::ProgressBar>);

impl Progress {
    pub fn bar(total: u64, what: &str, unit: &str) -> Progress {
        if !std::io::stderr().is_terminal() {
            return Progress(None);
        }
        let bar = indicatif::ProgressBar::new(total);
        bar.set_style(
            indicatif::ProgressStyle::with_template(&format!(
                "{{msg}} [{{bar:40}}] {{pos}}/{{len}} {unit}, {{elapsed}} elapsed, eta {{eta}}"
            ))
            .expect("valid template")
            .progress_chars("=> "),
        );
        bar.set_message(what.to_string());
        Progress(Some(bar))
    }

    /// An indeterminate spinner with a message, for work without a count.
    pub fn spinner(what: &str) -> Progress {
        if !std::io::stderr().is_terminal() {
            return Progress(None);
        }
        let bar = indicatif::ProgressBar::new_spinner();
        bar.set_message(what.to_string());
        bar.enable_steady_tick(std::time::Duration::from_millis(120));
        Progress(Some(bar))
    }

    pub fn set(&self, pos: u64) {
        if let Some(b) = &self.0 {
            b.set_position(pos);
        }
    }

    pub fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}
