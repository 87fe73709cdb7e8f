//! The command line: arguments parsed by clap, validated into trusted types
//! ([`Params`], [`SweepSpec`], ...) before anything runs or any file is written,
//! then handed to the library.

mod campaign;
mod envelope;
mod help;
mod map;
mod merge;
mod modes;
mod paper;
mod plot;
mod progress;
mod simulate;

pub use progress::Progress;

use crate::exit::{ExitKind, HasExitKind};
use anyhow::Context;
use bearing_campaign::io::{self, Contention, OutputId, OutputPlan, OutputSet};
use bearing_campaign::limits;
use bearing_core::config::{table, ContactModel, Origin, Overrides, ParamError, Params};
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{
    self, Direction, SpecError, SweepError, SweepParameter, SweepSpec,
};
use bearing_core::dynamics::AnalysisError;
use bearing_paper::figures::FigureError;
use clap::{Args, Parser, Subcommand};
use std::fmt;
use std::path::{Path, PathBuf};

/// The text after `bearing --help`'s options; the key list comes from the
/// parameter table, so a new key appears here by itself.
fn after_help() -> String {
    format!(
        "\
Examples:
  bearing simulate --set speed_rpm=280 --out run.csv --summary run.json
  bearing sweep speed --from 0 --to 6000 --step 50 --direction both --out sweep.csv
  bearing plot sweep.csv --out sweep.svg
  bearing figures --profile paper
  bearing tui

Parameters come from a TOML file (--params; the paper's set, paper/params.toml, by
default). Any of them can be overridden with --set KEY=VALUE (each key at most once)
using the flat key names, here with their allowed ranges:
{}
`bearing params` prints a full file.

Terms: f_r is the shaft's rotation frequency (speed_rpm / 60). VC is varying
compliance: the bearing's stiffness changes as the balls roll past the load
direction, at f_vc = balls x cage frequency, the ball-passing frequency of the outer
race (Bn = f_vc / f_r = 3.5 for the paper's bearing). The forcing period T_F is the
common period of the shaft and VC forcing (2 shaft turns when Bn = 3.5).

Outputs are checked before the run and written whole or not at all (exit code 2,
nothing written, when one cannot be): an existing output that is read-only for you
(mode 0444, also for root) is refused, not replaced; beside OUT, the lock file
.OUT.lock and the temporary .OUT.tmp-HOST-PID-N are bearing's names, and a file
there that is not bearing's (a symbolic link, someone's file) is refused and left
alone; a name too long for the file system is refused at once. When OUT is a device
or FIFO (/dev/null), the files named after it (--table, --provenance, --run-log,
--part) must be named.

Exit codes: 0 success, 1 failure, 2 bad input (the message names the parameter,
its value and the allowed range).",
        table::key_list_text()
    )
}

/// `bearing sweep NAME`: the sweepable parameters of the table, each with its key,
/// unit and doc as clap's help for the possible values.
pub(crate) fn sweep_parameter_parser(
) -> impl clap::builder::TypedValueParser<Value = SweepParameter> {
    use clap::builder::TypedValueParser as _;
    let names: Vec<clap::builder::PossibleValue> = SweepParameter::all()
        .map(|s| {
            let p = s.param();
            clap::builder::PossibleValue::new(s.name()).help(format!("{}; {}", p.doc, p.allowed()))
        })
        .collect();
    clap::builder::PossibleValuesParser::new(names).map(|name| {
        name.parse::<SweepParameter>()
            .expect("the possible values are the sweepable names")
    })
}

/// Rotor on a ball bearing with clearance: simulate, sweep, reproduce the paper's
/// figures, explore in a terminal dashboard.
#[derive(Debug, Parser)]
#[command(name = "bearing", version, about, after_help = after_help())]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate one operating point: a CSV time series and a JSON summary.
    Simulate(simulate::SimulateArgs),
    /// Bifurcation sweep of one parameter: Poincaré values of Y per value, classified.
    Sweep(SweepArgs),
    /// Regenerate the paper's figures as SVG (with CSV and provenance beside each).
    Figures(FiguresArgs),
    /// Terminal dashboard: scrub parameters, watch orbit, spectrum and Poincaré section.
    Tui(TuiArgs),
    /// Envelope analysis of a CSV time series (simulated or measured): band-pass,
    /// Hilbert envelope, its spectrum with lines named after the defect frequencies.
    Envelope(envelope::EnvelopeArgs),
    /// Print a parameter file (the paper's set with any --set applied).
    Params(ParamsArgs),
    /// Check the paper's claims (paper/claims.toml): measure each, say whether it holds.
    Claims(paper::ClaimsArgs),
    /// Search free parameters for the set that reproduces most of the paper's claims.
    Calibrate(paper::CalibrateArgs),
    /// Regime map over two parameters: every cell classified, rows warm-started along X.
    Map(map::MapArgs),
    /// Merge the part files of a sharded sweep, map or calibration design (--shard).
    Merge(merge::MergeArgs),
    /// Write the scripts that run a sharded command on a batch scheduler (Slurm).
    Campaign(campaign::CampaignArgs),
    /// Natural frequencies and damping ratios about the static equilibrium (VC-period
    /// averaged stiffness), and Floquet multipliers where Bn is rational.
    Modes(modes::ModesArgs),
    /// Draw a file our commands wrote (a sweep, a map, a simulate run, an envelope
    /// spectrum) as SVG or PNG, in the style of the paper's figures.
    Plot(plot::PlotArgs),
}

/// Where the parameters come from; shared by every subcommand that simulates.
#[derive(Debug, Args)]
pub struct ParamArgs {
    /// Parameter file (TOML); the paper's set (paper/params.toml) when omitted. A
    /// regular file or a pipe of at most 64 MiB.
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
    /// The `--set`s and `--model` as one set of overrides: a key given twice (also
    /// `--model` beside `--set model=...`) is refused, whatever the values.
    pub fn overrides(&self) -> Result<Overrides, ParamError> {
        let mut o = Overrides::parse(&self.sets)?;
        if let Some(m) = self.model {
            o.push(
                "model",
                m.name(),
                Origin::Field {
                    field: "model",
                    value: m.to_string(),
                },
            )?;
        }
        Ok(o)
    }

    /// The parameter file with every override applied, validated once.
    pub fn resolve(&self) -> Result<Params, ParamError> {
        self.overrides()?
            .apply(&Params::load_or_paper(self.params.as_deref())?)
    }
}

#[derive(Debug, Args)]
#[command(after_help = help::sweep_after_help())]
pub struct SweepArgs {
    /// The swept parameter (its values in the unit of its key).
    #[arg(value_parser = sweep_parameter_parser())]
    pub parameter: SweepParameter,
    /// First value, in the parameter's unit.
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
    /// Worker threads (default: all cores; at most 4 per core). The output does not
    /// depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub lanes: merge::LanesArgs,
    /// Most solver steps the sweep may need, estimated before it starts from the
    /// values, transient and samples (default 1e8, about ten minutes of one core).
    #[arg(long, value_name = "N")]
    pub max_steps: Option<f64>,
    #[command(flatten)]
    pub params: ParamArgs,
    /// CSV of the Poincaré samples: parameter, direction, sample, Y.
    #[arg(long, value_name = "FILE", default_value = "sweep.csv")]
    pub out: PathBuf,
    /// CSV table per value: class (codes below), period, 0-1 test K, Lyapunov
    /// exponent, min/max Y, largest |q|, flag. Defaults to OUT with `-table` before
    /// the extension (to be named when OUT is a device or FIFO, like /dev/null).
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
    /// Provenance JSON (deterministic: parameters, spec, revision, solver
    /// statistics); defaults to OUT with `.json` as extension (to be named when OUT
    /// is a device or FIFO).
    #[arg(long, value_name = "FILE")]
    pub provenance: Option<PathBuf>,
    /// Run log JSON (wall time, threads, host); defaults to OUT with `.run.json` (to
    /// be named when OUT is a device or FIFO).
    #[arg(long, value_name = "FILE")]
    pub run_log: Option<PathBuf>,
    #[command(flatten)]
    pub shard: merge::ShardArgs,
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
pub struct ParamsArgs {
    #[command(flatten)]
    pub params: ParamArgs,
}

/// Bad input that is not a parameter: arguments that contradict each other.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// A name of a `named_enum!` type (a profile, a refinement method) as given on the
/// command line; an unknown one is bad input, its message listing the names.
pub(crate) fn parse_named<T>(given: &str) -> std::result::Result<T, BadInput>
where
    T: std::str::FromStr<Err = bearing_core::naming::UnknownName>,
{
    given.parse().map_err(|e: T::Err| BadInput(e.to_string()))
}

impl HasExitKind for BadInput {
    fn exit_kind(&self) -> ExitKind {
        ExitKind::BadInput
    }
}

/// Why a command failed: the error with its context, and the exit code its type
/// gave it ([`HasExitKind`]). A typed error of the library becomes one through
/// `?` (or [`Failure::context`], to say what was being done); anything else
/// (`anyhow`) is a failure.
#[derive(Debug)]
pub struct Failure {
    kind: ExitKind,
    error: anyhow::Error,
}

impl Failure {
    fn new<E>(e: E) -> Failure
    where
        E: HasExitKind + std::error::Error + Send + Sync + 'static,
    {
        Failure {
            kind: e.exit_kind(),
            error: anyhow::Error::msg(crate::flags::chain(&e)),
        }
    }

    /// `e`, after what was being done.
    fn context<E>(e: E, doing: &'static str) -> Failure
    where
        E: HasExitKind + std::error::Error + Send + Sync + 'static,
    {
        let kind = e.exit_kind();
        Failure {
            kind,
            error: anyhow::Error::msg(crate::flags::chain(&e)).context(doing),
        }
    }

    /// This failure, after what was being done.
    fn doing(self, doing: &'static str) -> Failure {
        Failure {
            kind: self.kind,
            error: self.error.context(doing),
        }
    }

    pub fn exit_code(&self) -> u8 {
        self.kind.code()
    }
}

impl fmt::Display for Failure {
    /// The error and its causes on one line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:#}", self.error)
    }
}

impl From<anyhow::Error> for Failure {
    fn from(error: anyhow::Error) -> Self {
        Failure {
            kind: ExitKind::Failure,
            error,
        }
    }
}

impl From<FigureError> for Failure {
    /// A figure's messages stay the library's own words: its specs come from
    /// `figures/specs.toml` and its errors name their fields, not flags.
    fn from(e: FigureError) -> Self {
        Failure {
            kind: e.exit_kind(),
            error: anyhow::Error::msg(bearing_paper::figures::chain(&e)),
        }
    }
}

impl From<serde_json::Error> for Failure {
    fn from(e: serde_json::Error) -> Self {
        anyhow::Error::new(e).into()
    }
}

/// The library's typed errors and the binary's own, by their kind.
macro_rules! typed_failures {
    ($($t:ty),*) => {
        $(impl From<$t> for Failure {
            fn from(e: $t) -> Self {
                Failure::new(e)
            }
        })*
    };
}
typed_failures!(
    BadInput,
    ParamError,
    SpecError,
    SweepError,
    AnalysisError,
    limits::LimitError,
    io::PreflightError,
    io::WriteError,
    io::OutputError,
    bearing_paper::claims::ClaimsError,
    bearing_paper::calibrate::CalibrateError,
    bearing_paper::calibrate::space::SpaceError,
    bearing_campaign::map::MapError,
    bearing_campaign::shard::ShardError,
    bearing_campaign::shard::MergeError
);

pub type Result<T, E = Failure> = std::result::Result<T, E>;

pub fn run(cli: Cli) -> Result<()> {
    // From here on SIGINT, SIGTERM and SIGHUP remove this run's temporaries first.
    bearing_campaign::interrupt::install(crate::exit::on_signal)
        .context("installing the signal handlers")?;
    match cli.command {
        Command::Simulate(a) => simulate::simulate(a),
        Command::Sweep(a) => sweep_cmd(a),
        Command::Figures(a) => figures_cmd(a),
        Command::Tui(a) => {
            bearing_tui::check_terminal().map_err(|e| BadInput(e.to_string()))?;
            let params = Params::load_or_paper(a.params.as_deref())?;
            Ok(bearing_tui::run(params, a.params)?)
        }
        Command::Params(a) => {
            print!("{}", a.params.resolve()?.to_toml_string());
            Ok(())
        }
        Command::Envelope(a) => envelope::envelope_cmd(a),
        Command::Claims(a) => paper::claims_cmd(a),
        Command::Calibrate(a) => paper::calibrate_cmd(a),
        Command::Map(a) => map::map_cmd(a),
        Command::Merge(a) => merge::merge_cmd(a),
        Command::Campaign(a) => campaign::campaign_cmd(a),
        Command::Modes(a) => modes::modes_cmd(a),
        Command::Plot(a) => plot::plot_cmd(a),
    }
}

fn figures_cmd(a: FiguresArgs) -> Result<()> {
    let profile = parse_named(&a.profile)?;
    let options = bearing_paper::figures::Options {
        profile,
        only: a.only,
        out: a.out,
    };
    let bars = progress::FigureBars::new(&options);
    // An unknown id is the one bad input among the figures' errors (`FigureError`'s
    // exit kind).
    let report = bearing_paper::figures::run_observed(&options, &bars)?;
    eprintln!("{report}");
    Ok(())
}

/// `--NAME` = `value` must be a finite number > 0 (`unit` for the message).
fn positive(name: &str, value: f64, unit: &str) -> Result<(), BadInput> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(BadInput(format!(
            "--{name} = {value}: must be a finite number > 0 {unit}"
        )))
    }
}

/// Declare a command's outputs (flag, path when given) and the parameter file it
/// reads, and check them all before any work: a typo in a directory must not cost a
/// long run, and no output may overwrite the input or another output (see
/// [`bearing_campaign::io`]). The ids follow `outputs`.
fn prepare_outputs(
    params: &ParamArgs,
    outputs: &[(&str, Option<&Path>)],
) -> Result<(OutputSet, Vec<Option<OutputId>>)> {
    let mut plan = OutputPlan::new();
    if let Some(p) = &params.params {
        plan.input("--params", p);
    }
    let ids = outputs
        .iter()
        .map(|(flag, path)| path.map(|p| plan.output(flag, p)))
        .collect();
    Ok((plan.prepare(Contention::Wait(io::tell_on_stderr))?, ids))
}

/// A file named after `path`: its stem, then `suffix` and `.ext` (the stem's raw
/// bytes, so a name that is not UTF-8 keeps them).
fn sibling(path: &Path, suffix: &str, ext: &str) -> PathBuf {
    let mut name = path.file_stem().unwrap_or_default().to_os_string();
    name.push(format!("{suffix}.{ext}"));
    path.with_file_name(name)
}

/// A sweep writes its key at every value (and the load too when it follows the
/// weight): a `--set` of the same key would be silently overwritten, so it is refused.
fn refuse_swept_overrides(a: &SweepArgs, overrides: &Overrides) -> Result<(), ParamError> {
    let mut written = vec![a.parameter.key()];
    if a.load_follows_weight {
        written.push("radial_load_n");
    }
    for key in written {
        if let Some(o) = overrides.get(key) {
            let by = if key == a.parameter.key() {
                Origin::Caller(format!("`bearing sweep {}`", a.parameter.name()))
            } else {
                Origin::Caller("--load-follows-weight".to_string())
            };
            return Err(ParamError::Contradiction {
                first: Box::new(o.origin.clone()),
                second: Box::new(by),
                why: format!("the sweep sets `{key}` at every value; leave it out of --set"),
            });
        }
    }
    Ok(())
}

/// The sweep's parameter set and spec, validated (every value) before any work.
pub(crate) fn sweep_setup(a: &SweepArgs) -> Result<(Params, SweepSpec)> {
    let overrides = a.params.overrides()?;
    refuse_swept_overrides(a, &overrides)?;
    let params = overrides.apply(&Params::load_or_paper(a.params.params.as_deref())?)?;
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
    spec.validate(&params)?;
    if let Some(n) = a.threads {
        limits::check_threads(n)?;
    }
    let work = limits::sweep_min_steps(&params, &spec)?;
    let what = format!(
        "this sweep covers {:.4e} s of rotor time ({} values) and",
        work.rotor_time_s,
        spec.total_points()
    );
    limits::check_budget(
        work.steps,
        a.max_steps.unwrap_or(limits::SWEEP_MAX_STEPS),
        &what,
    )?;
    Ok((params, spec))
}

/// A sweep is a campaign of its warm-start blocks ([`sweep::SweepSpec::blocks`]):
/// run whole, it assembles them as `bearing merge` would.
fn sweep_cmd(a: SweepArgs) -> Result<()> {
    use bearing_campaign::campaign::{sweep_campaign, sweep_pieces};
    let (params, spec) = sweep_setup(&a)?;
    let outputs = merge::checked_outputs(
        a.shard.shard,
        "sweep",
        &a.out,
        a.table.as_deref(),
        a.provenance.as_deref(),
        a.run_log.as_deref(),
    )?;
    let blocks = spec.blocks();
    let job = merge::Job {
        campaign: sweep_campaign(&params, &spec),
        shard: &a.shard,
        params: &a.params,
        out: &a.out,
        outputs,
        threads: a.threads,
        counting: "values",
    };
    merge::run_job(
        job,
        &|units| units.iter().map(|&u| blocks[u].values.len()).sum(),
        &|units, progress| {
            sweep_pieces(&params, &spec, units, a.lanes.lanes(), progress)
                .map_err(|e| Failure::context(e, "sweep failed"))
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failure_keeps_the_kind_of_its_error_through_context() {
        let bad: Failure = Params::paper().set("gap_um", "-1").unwrap_err().into();
        assert_eq!(bad.exit_code(), 2);
        assert!(bad.to_string().contains("gap_um"), "{bad}");
        let spec = SpecError::Bad {
            name: "step",
            value: "0".into(),
            allowed: "must be a finite number > 0".into(),
        };
        let wrapped = Failure::context(SweepError::from(spec), "sweep failed");
        assert_eq!(wrapped.exit_code(), 2);
        let text = wrapped.to_string();
        assert!(
            text.starts_with("sweep failed: ") && text.contains("--step"),
            "{text}"
        );
        let solver = bearing_core::solver::SolverError::NonFinite(0.5);
        assert_eq!(
            Failure::context(SweepError::from(solver), "sweep failed").exit_code(),
            1
        );
        assert_eq!(Failure::from(anyhow::anyhow!("disk full")).exit_code(), 1);
        assert_eq!(
            Failure::from(BadInput("--threads = 0".into())).exit_code(),
            2
        );
    }
}
