//! `bearing campaign slurm`: the scripts that run a sharded command on Slurm, a
//! job array of its shards (one shard per array task, `SLURM_ARRAY_TASK_ID` as the
//! shard's index) and a merge job that Slurm starts once every task has succeeded
//! (`--dependency=afterok:<array job id>`, the id captured by `sbatch --parsable`
//! in a small submit script). No scheduler of our own: Slurm runs the shards, and
//! GNU parallel or a shell loop run the same command lines (README, "Campaigns").
//!
//! The command is parsed and validated here as it would be run (its parameter set,
//! its spec, the shard count against its units), so a mistake shows before any job
//! is queued.

use super::merge::{default_outputs, ShardArgs};
use super::{BadInput, Cli, Command, Result};
use bearing_campaign::io::{self, Contention, OutputId, OutputPlan};
use bearing_campaign::shard::Shard;
use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct CampaignArgs {
    #[command(subcommand)]
    pub scheduler: Scheduler,
}

#[derive(Debug, Subcommand)]
pub enum Scheduler {
    /// Slurm: a job array of the shards and a dependent merge job.
    Slurm(SlurmArgs),
}

#[derive(Debug, Args)]
#[command(after_help = "\
Writes DIR/array.sbatch (#SBATCH --array=0-(N-1): task I runs the command with
--shard I/N --part DIR/parts/part-I-of-N.json), DIR/merge.sbatch (bearing merge of
the N parts into the command's own outputs; for a calibration, then the refinement
with --resume) and DIR/submit.sh, which submits the array and the merge with
--dependency=afterok on the array's job id. Jobs start in the current directory, so
the command's relative paths mean what they mean here.

Examples:
  bearing campaign slurm --shards 61 --time 00:10:00 --out camp -- bearing map speed gap \\
      --x-from 0 --x-to 6000 --x-step 25 --y-from 0 --y-to 60 --y-step 0.5 --out map.csv
  sh camp/submit.sh
  squeue --me")]
pub struct SlurmArgs {
    /// Number of shards N, one array task each (at most the command's units: sweep
    /// blocks, map rows, design points).
    #[arg(long)]
    pub shards: usize,
    /// Slurm partition of both jobs (default: the cluster's).
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit per task and for the merge, HH:MM:SS (or D-HH:MM:SS).
    #[arg(long, value_name = "HH:MM:SS")]
    pub time: Option<String>,
    /// CPUs per task; the command gets as many threads unless it sets --threads.
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Directory for the scripts, the parts (DIR/parts) and Slurm's logs (DIR/logs).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// The bearing executable the jobs run; by default the one given after `--`, or
    /// else this one.
    #[arg(long, value_name = "PATH")]
    pub bearing: Option<PathBuf>,
    /// The command to shard, after `--`: `bearing sweep ...`, `bearing map ...` or
    /// `bearing calibrate ...`, without --shard.
    #[arg(last = true, required = true, value_name = "COMMAND")]
    pub command: Vec<String>,
}

/// The subcommands a campaign can shard.
const SHARDABLE: [&str; 3] = ["sweep", "map", "calibrate"];

/// A word for a shell script, single-quoted (`'` as `'\''`): nothing in it is
/// expanded, whatever it holds. Control characters never reach a script
/// ([`no_control`] refuses them first), so no quoted word spans lines.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// `s` (what `what` names) with no control character: a newline or carriage return
/// would end a `#` comment line of a script, and the rest run as a command.
fn no_control(what: &str, s: &str) -> Result<(), BadInput> {
    match s.chars().enumerate().find(|(_, c)| c.is_control()) {
        None => Ok(()),
        Some((i, c)) => Err(BadInput(format!(
            "{what} = \"{}\": holds a control character ({} at character {}); a Slurm \
             script cannot carry it safely",
            bearing_core::config::table::clip(&s.escape_debug().to_string()),
            c.escape_unicode(),
            i + 1
        ))),
    }
}

/// A path for a script, as UTF-8 text (a script is text, and a lossy name would be
/// another file) without control characters.
fn script_path(what: &str, p: &Path) -> Result<String, BadInput> {
    let s = p.to_str().ok_or_else(|| {
        BadInput(format!(
            "{what} = {}: not UTF-8; a Slurm script names its files in UTF-8",
            p.display()
        ))
    })?;
    no_control(what, s)?;
    Ok(s.to_string())
}

/// A path for an `#SBATCH` line, which takes no quoting (and where Slurm expands
/// `%` patterns).
fn sbatch_path(flag: &str, p: &Path) -> Result<String> {
    let s = script_path(flag, p)?;
    if s.chars().any(|c| c.is_whitespace() || "\"'\\%".contains(c)) {
        return Err(BadInput(format!(
            "{flag} {s}: an #SBATCH line cannot hold a path with spaces, quotes, \\ or %"
        ))
        .into());
    }
    Ok(s)
}

/// `HH:MM:SS` or `D-HH:MM:SS`, minutes and seconds below 60.
fn check_time(t: &str) -> Result<(), BadInput> {
    let (days, hms) = t.split_once('-').unwrap_or(("0", t));
    let f: Vec<&str> = hms.split(':').collect();
    let num = |s: &str| {
        (!s.is_empty() && s.len() <= 4 && s.bytes().all(|b| b.is_ascii_digit()))
            .then(|| s.parse::<u32>().unwrap())
    };
    let ok = f.len() == 3
        && num(days).is_some()
        && num(f[0]).is_some()
        && num(f[1]).is_some_and(|m| m < 60)
        && num(f[2]).is_some_and(|s| s < 60);
    if ok {
        Ok(())
    } else {
        Err(BadInput(format!(
            "--time = {}: must be HH:MM:SS or D-HH:MM:SS (minutes and seconds below 60)",
            bearing_core::config::table::clip(t)
        )))
    }
}

/// What the scripts run: the shard command (without --shard), its units, the merge
/// command's arguments after `bearing merge`, and what follows the merge.
struct Plan {
    command: String,
    unit: String,
    units: usize,
    /// Arguments of the command, as given.
    args: Vec<String>,
    /// Whether the command sets --threads itself.
    has_threads: bool,
    /// `bearing merge` arguments after the parts (the outputs' flags, as given).
    merge_flags: Vec<String>,
    /// The command's primary output (the merge's OUT).
    out: PathBuf,
    /// A calibration refines after the merge (its arguments and --resume).
    then_resume: bool,
}

impl Plan {
    /// The plan of a campaign whose merge is its result (a sweep's, a map's).
    fn merged(
        c: bearing_campaign::shard::Campaign,
        args: Vec<String>,
        has_threads: bool,
        merge_flags: Vec<String>,
        out: PathBuf,
    ) -> Plan {
        Plan {
            command: c.command,
            unit: c.unit,
            units: c.units,
            args,
            has_threads,
            merge_flags,
            out,
            then_resume: false,
        }
    }
}

fn refuse_shard(shard: &ShardArgs) -> Result<(), BadInput> {
    if shard.shard.is_some() || shard.part.is_some() {
        return Err(BadInput(
            "the command after -- has --shard or --part: leave them out, each array task \
             gets its own"
                .into(),
        ));
    }
    Ok(())
}

/// Parse and validate the command as it will run, and find its campaign's size.
fn plan(args: Vec<String>) -> Result<Plan> {
    let cli = Cli::try_parse_from(std::iter::once("bearing".to_string()).chain(args.clone()))
        .map_err(|e| {
            BadInput(format!(
                "the command after --: {}",
                e.render().to_string().trim()
            ))
        })?;
    let flag = |f: &str, p: &Option<PathBuf>| {
        p.iter()
            .flat_map(|p| [f.to_string(), p.display().to_string()])
            .collect::<Vec<String>>()
    };
    match cli.command {
        Command::Sweep(a) => {
            refuse_shard(&a.shard)?;
            let (params, spec) = super::sweep_setup(&a)?;
            let c = bearing_campaign::campaign::sweep_campaign(&params, &spec);
            let mut merge_flags = flag("--table", &a.table);
            merge_flags.extend(flag("--provenance", &a.provenance));
            merge_flags.extend(flag("--run-log", &a.run_log));
            Ok(Plan::merged(
                c,
                args,
                a.threads.is_some(),
                merge_flags,
                a.out,
            ))
        }
        Command::Map(a) => {
            refuse_shard(&a.shard)?;
            let (params, spec) = super::map::map_setup(&a)?;
            let c = bearing_campaign::map::campaign(&params, &spec);
            let mut merge_flags = flag("--provenance", &a.provenance);
            merge_flags.extend(flag("--run-log", &a.run_log));
            Ok(Plan::merged(
                c,
                args,
                a.threads.is_some(),
                merge_flags,
                a.out,
            ))
        }
        Command::Calibrate(a) => {
            refuse_shard(&a.shard)?;
            if a.resume || a.stop_after.is_some() {
                return Err(BadInput(
                    "the calibration after --: leave out --resume (the merge job resumes it)"
                        .into(),
                )
                .into());
            }
            let (search, _) = super::paper::calibrate_setup(&a)?;
            Ok(Plan {
                command: "calibrate".into(),
                unit: "design point".into(),
                units: bearing_paper::calibrate::shard::design_points(&search),
                args,
                has_threads: a.threads.is_some(),
                merge_flags: vec![],
                out: a.out,
                then_resume: true,
            })
        }
        _ => Err(BadInput(format!(
            "the command after --: `bearing {}` cannot be sharded; a campaign runs {}",
            args[0],
            SHARDABLE.join(", ")
        ))
        .into()),
    }
}

/// The `#SBATCH` header of a job.
fn header(s: &SlurmArgs, name: &str, cwd: &str, log: &str, extra: &[String]) -> String {
    let mut h = format!("#!/bin/bash\n#SBATCH --job-name={name}\n");
    for e in extra {
        h.push_str(&format!("#SBATCH {e}\n"));
    }
    h.push_str(&format!("#SBATCH --cpus-per-task={}\n", s.cpus_per_task));
    if let Some(p) = &s.partition {
        h.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &s.time {
        h.push_str(&format!("#SBATCH --time={t}\n"));
    }
    h.push_str(&format!("#SBATCH --chdir={cwd}\n#SBATCH --output={log}\n"));
    h
}

/// The three scripts' texts: array.sbatch, merge.sbatch, submit.sh.
fn scripts(s: &SlurmArgs, p: &Plan, program: &str, cwd: &str, dir: &str) -> [String; 3] {
    let n = s.shards;
    let words = |args: &[String]| args.iter().map(|a| quote(a)).collect::<Vec<_>>().join(" ");
    let threads = if p.has_threads {
        String::new()
    } else {
        " --threads \"${SLURM_CPUS_PER_TASK:-1}\"".into()
    };
    let part = |i: &str| format!("{dir}/parts/part-{i}-of-{n}.json");
    // The array task's part: the quoted directory, then the task's index expanded.
    let task_part = format!(
        "{}\"${{SLURM_ARRAY_TASK_ID}}\"{}",
        quote(&format!("{dir}/parts/part-")),
        quote(&format!("-of-{n}.json"))
    );
    let name = format!("bearing-{}", p.command);
    let mut array = header(
        s,
        &name,
        cwd,
        &format!("{dir}/logs/shard-%a.out"),
        &[format!("--array=0-{}", n - 1)],
    );
    array.push_str(&format!(
        "# Written by `bearing campaign slurm`: task I of the array computes shard I/{n}\n\
         # ({} {}s in all) of\n#   {}\nset -euo pipefail\n\
         exec {} {}{threads} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" --part {task_part}\n",
        p.units,
        p.unit,
        words(&p.args),
        quote(program),
        words(&p.args),
    ));
    let parts: Vec<String> = (0..n).map(|i| quote(&part(&i.to_string()))).collect();
    let mut merge = header(
        s,
        &format!("{name}-merge"),
        cwd,
        &format!("{dir}/logs/merge.out"),
        &[],
    );
    merge.push_str(&format!(
        "# Written by `bearing campaign slurm`: runs once every task of the array has \
         succeeded (afterok).\nset -euo pipefail\n{} merge {} {}{}\n",
        quote(program),
        quote(&p.out.display().to_string()),
        parts.join(" "),
        p.merge_flags
            .iter()
            .map(|f| format!(" {}", quote(f)))
            .collect::<String>(),
    ));
    if p.then_resume {
        merge.push_str(&format!(
            "# The design is merged; the refinement runs here, on one machine.\n\
             {} {}{threads} --resume\n",
            quote(program),
            words(&p.args)
        ));
    }
    let submit = format!(
        "#!/bin/sh\n\
         # Written by `bearing campaign slurm`: submits the job array of {n} shards, then the\n\
         # merge job, which Slurm starts once every shard has succeeded.\n\
         set -eu\ncd {}\n\
         array=$(sbatch --parsable {})\narray=${{array%%;*}}\n\
         merge=$(sbatch --parsable --dependency=afterok:\"$array\" {})\nmerge=${{merge%%;*}}\n\
         echo \"submitted job array $array ({n} shards) and merge job $merge (afterok:$array)\"\n",
        quote(cwd),
        quote(&format!("{dir}/array.sbatch")),
        quote(&format!("{dir}/merge.sbatch")),
    );
    [array, merge, submit]
}

pub fn campaign_cmd(a: CampaignArgs) -> Result<()> {
    let Scheduler::Slurm(s) = a.scheduler;
    if s.shards == 0 {
        return Err(BadInput("--shards = 0: a campaign needs at least 1 shard".into()).into());
    }
    if s.cpus_per_task == 0 {
        return Err(BadInput("--cpus-per-task = 0: need at least 1 CPU".into()).into());
    }
    if let Some(t) = &s.time {
        check_time(t)?;
    }
    if let Some(p) = &s.partition {
        if p.is_empty()
            || !p
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_.,-".contains(c))
        {
            return Err(BadInput(format!(
                "--partition = {}: a Slurm partition name (letters, digits, _ . , -)",
                bearing_core::config::table::clip(p)
            ))
            .into());
        }
    }
    for (k, w) in s.command.iter().enumerate() {
        no_control(&format!("the command after --, word {}", k + 1), w)?;
    }
    let mut args = s.command.clone();
    // The first word is the program unless it is one of bearing's subcommands.
    let is_subcommand = |w: &str| {
        <Cli as clap::CommandFactory>::command()
            .get_subcommands()
            .any(|c| c.get_name() == w)
    };
    let given_program = (!is_subcommand(&args[0])).then(|| args.remove(0));
    if args.is_empty() {
        return Err(BadInput(
            "the command after --: no subcommand (sweep, map or calibrate)".into(),
        )
        .into());
    }
    let program = match (&s.bearing, given_program) {
        (Some(b), _) => script_path("--bearing", b)?,
        (None, Some(p)) => p,
        (None, None) => script_path(
            "this program's path (give --bearing)",
            &std::env::current_exe().map_err(|e| {
                BadInput(format!(
                    "cannot find this program's path ({e}): give --bearing"
                ))
            })?,
        )?,
    };
    let plan = plan(args)?;
    Shard {
        index: 0,
        count: s.shards,
    }
    .units(plan.units, &plan.unit)?;
    let cwd =
        std::env::current_dir().map_err(|e| BadInput(format!("no current directory: {e}")))?;
    let cwd = sbatch_path("the current directory", &cwd)?;
    let dir = sbatch_path("--out", &s.out)?;
    let texts = scripts(&s, &plan, &program, &cwd, &dir);
    for sub in ["parts", "logs"] {
        io::create_output_dir(&s.out.join(sub))?;
    }
    let names = ["array.sbatch", "merge.sbatch", "submit.sh"];
    let mut out_plan = OutputPlan::new();
    let ids: Vec<OutputId> = names
        .iter()
        .map(|n| out_plan.output("--out", &s.out.join(n)))
        .collect();
    let set = out_plan.prepare(Contention::Wait(io::tell_on_stderr))?;
    let contents: Vec<(OutputId, &[u8])> = ids
        .into_iter()
        .zip(texts.iter().map(String::as_bytes))
        .collect();
    set.commit(&contents)?;
    let merged = default_outputs(&plan.command, &plan.out, None, None, None);
    // The commands to copy, quoted as the scripts are.
    let q = |f: &str| quote(&format!("{dir}/{f}"));
    eprintln!(
        "wrote {dir}/array.sbatch (a job array of {} shards of {} {}s), {dir}/merge.sbatch, {dir}/submit.sh\n\
         On the cluster:\n  \
         cd {}\n  \
         sh {}     # sbatch --parsable {}, then sbatch --dependency=afterok:<its id> {}\n  \
         squeue --me            # the shards, then the merge\n  \
         cat {}   # when the merge has run: {} written",
        s.shards,
        plan.units,
        plan.unit,
        quote(&cwd),
        q("submit.sh"),
        q("array.sbatch"),
        q("merge.sbatch"),
        q("logs/merge.out"),
        if plan.command == "calibrate" {
            format!("{} (the search, refined)", plan.out.display())
        } else {
            merged.iter().map(|(_, p)| p.display().to_string()).collect::<Vec<_>>().join(", ")
        }
    );
    Ok(())
}
