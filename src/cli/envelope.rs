//! `bearing envelope`: the envelope analysis of any CSV time series, simulated or
//! measured, and the defect report `bearing simulate` adds to its output.
//!
//! The CSV: a header row of column names, then one row of numbers per sample,
//! comma-separated (blank lines and lines starting with `#` are skipped). The time
//! column, in seconds, is `--time-column`, or else the first column named `t_s`,
//! `time_s`, `t` or `time` (any case), or else the first column; the samples must
//! be uniformly spaced (each step within 1 % of the mean: a logger's jitter or the
//! rounding of printed times, not gaps). The signal is `--column`, or else
//! `ddv_m_per_s2` (the vertical acceleration `bearing simulate --out` writes), or
//! else the first column after the time. The bearing's geometry and speed, which
//! set FTF, BPFO, BPFI and BSF, come from the parameters (`--params`, `--set
//! speed_rpm=...`), as for every command.

use super::{BadInput, ParamArgs, Result};
use bearing_campaign::defect_report::{self as dr, envelope_spectrum_csv};
use bearing_campaign::io::{self, Contention, OutputId, OutputPlan};
use bearing_core::config::read::{read_capped_text, Why};
use bearing_core::config::table::echo;
use bearing_core::model::RotorBearing;
use bearing_core::signal::csv_series::read_series;
use bearing_core::signal::envelope::{analyse, Band, EnvelopeError};
use clap::Args;
use std::path::PathBuf;

/// Lines of the envelope spectrum printed on the terminal.
const PRINTED_LINES: usize = 8;

/// The most samples (data rows) of `--in` by default (`--max-samples`): 40 s at
/// 50 kHz, 400 s of `bearing simulate`'s default 5 kHz.
pub const DEFAULT_MAX_SAMPLES: u64 = 2_000_000;

/// Bytes allowed per data row in the size cap of `--in` (a row of simulate's seven
/// columns is about 160 bytes), and for the header and comment lines.
const ROW_BYTES: u64 = 256;
const HEADER_BYTES: u64 = 1 << 20;

/// The size cap of `--in` for at most `max_samples` rows.
fn input_cap(max_samples: u64) -> u64 {
    max_samples
        .saturating_mul(ROW_BYTES)
        .saturating_add(HEADER_BYTES)
}

#[derive(Debug, Args)]
#[command(after_help = "\
The CSV: a header row of column names, then one row of numbers per sample, \
comma-separated; blank lines and lines starting with # are skipped.
Time: --time-column, else the first column named t_s, time_s, t or time (any case), \
else the first column; in seconds, uniformly spaced (each step within 1 % of the mean).
Signal: --column, else ddv_m_per_s2 (the vertical acceleration of `bearing simulate \
--out`), else the first column after the time. Amplitudes are in the column's unit.
FTF, BPFO, BPFI and BSF come from the parameters: give the bearing (balls, \
ball_diameter_mm, pitch_diameter_mm) and the shaft speed (speed_rpm) with --params \
or --set.
Limits: --in is a regular file or a pipe of at most --max-samples rows (default \
2000000) and 256 bytes a row plus 1 MiB (512 MiB by default); the samples of both \
columns finite, within ±1e100; a sample rate of 1 Hz to 1 GHz; a turning shaft; a \
record long enough to put 3 frequency bins between the closest impact rates (BPFO, \
BPFI, 2 BSF; and between the lowest and 0 Hz); a band at least 4 bins wide. A \
verdict needs the winning score 1.05x the runner-up's: closer is reported as \
undecided (A vs B).

Example:
  bearing simulate --set defect_kind=inner --set defect_depth_um=20 --out run.csv
  bearing envelope --in run.csv --band 2000:4000 --summary env.json")]
pub struct EnvelopeArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// CSV time series to analyse (see below for the columns).
    #[arg(long = "in", value_name = "FILE")]
    pub input: PathBuf,
    /// Column to analyse (default: ddv_m_per_s2 if present, else the first after the time).
    #[arg(long, value_name = "NAME")]
    pub column: Option<String>,
    /// Time column, in seconds (default: t_s, time_s, t or time, else the first).
    #[arg(long, value_name = "NAME")]
    pub time_column: Option<String>,
    /// Band-pass before the envelope, Hz, as LO:HI (default: automatic, around the
    /// strongest resonance above the forcing lines).
    #[arg(long, value_name = "LO:HI")]
    pub band: Option<String>,
    /// CSV of the envelope spectrum: freq_hz, envelope amplitude.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// JSON summary: the defect frequencies, the band, the labelled lines, the diagnosis.
    #[arg(long, value_name = "FILE")]
    pub summary: Option<PathBuf>,
    /// The most data rows (samples) --in may hold; it also caps the file's size at
    /// 256 bytes a row plus 1 MiB.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_SAMPLES)]
    pub max_samples: u64,
}

/// Lines of the envelope spectrum `bearing simulate` prints with its defect report.
pub const SIMULATE_PRINTED_LINES: usize = PRINTED_LINES;

pub fn envelope_cmd(a: EnvelopeArgs) -> Result<()> {
    let params = a.params.resolve()?;
    let band = a.band.as_deref().map(parse_band).transpose()?;
    let mut plan = OutputPlan::new();
    if let Some(p) = &a.params.params {
        plan.input("--params", p);
    }
    plan.input("--in", &a.input);
    let ids = [("--out", &a.out), ("--summary", &a.summary)]
        .map(|(flag, path)| path.as_deref().map(|p| plan.output(flag, p)));
    let outputs = plan.prepare(Contention::Wait(io::tell_on_stderr))?;
    let shown = a.input.display().to_string();
    if a.max_samples == 0 {
        return Err(BadInput("--max-samples = 0: must be at least 1".into()).into());
    }
    let cap = input_cap(a.max_samples);
    let text = read_capped_text(&a.input, cap).map_err(|e| {
        let hint = match e.why {
            Why::TooLarge { .. } => format!(
                " ({ROW_BYTES} bytes a row for --max-samples = {}, plus 1 MiB; allow more \
                 rows with --max-samples)",
                a.max_samples
            ),
            _ => String::new(),
        };
        BadInput(format!("--in {shown}: {}{hint}", e.reason()))
    })?;
    let series = read_series(
        &text,
        a.max_samples,
        a.time_column.as_deref(),
        a.column.as_deref(),
    )
    .map_err(|e| BadInput(format!("--in {shown}: {e}")))?;
    let (time_name, name) = (&series.time_name, &series.name);
    let (x, fs) = (&series.samples, series.sample_rate_hz);
    let freqs = RotorBearing::from_params(&params).characteristic_frequencies();
    let env = analyse(x, fs, &freqs, band).map_err(|e| match e {
        EnvelopeError::RateOutOfRange { .. } => {
            BadInput(format!("--in {shown}: time column `{time_name}`: {e}"))
        }
        _ => BadInput(format!("--in {shown}, column `{name}`: {e}")),
    });
    let env = Ok(env?);
    let mut summary = serde_json::json!({
        "input": shown,
        "time_column": time_name,
        "column": name,
        "samples": x.len(),
        "sample_rate_hz": fs,
        "characteristic_frequencies": dr::frequencies_json(&freqs),
    });
    summary["envelope"] = dr::envelope_json(&env, name);
    let analysis = env.as_ref().expect("checked above");
    let csv = ids[0].map(|_| envelope_spectrum_csv(analysis, name));
    let json = ids[1]
        .map(|_| serde_json::to_string_pretty(&summary).map(|s| s + "\n"))
        .transpose()?;
    let contents: Vec<(OutputId, &[u8])> = [(ids[0], &csv), (ids[1], &json)]
        .into_iter()
        .filter_map(|(id, t)| Some((id?, t.as_deref()?.as_bytes())))
        .collect();
    outputs.commit(&contents)?;
    eprintln!(
        "{shown}: column `{name}` against `{time_name}`, {} samples at {fs:.6} Hz\n{}\n{}",
        x.len(),
        dr::frequencies_text(&freqs),
        dr::envelope_text(&env, name, PRINTED_LINES)
    );
    Ok(())
}

/// `LO:HI` in Hz.
fn parse_band(text: &str) -> Result<Band, BadInput> {
    let bad = |why: &str| {
        BadInput(format!(
            "--band = {}: {why}; allowed: LO:HI in Hz with 0 ≤ LO < HI",
            echo(text)
        ))
    };
    let (lo, hi) = text
        .split_once(':')
        .ok_or_else(|| bad("not of the form LO:HI"))?;
    let num = |s: &str| s.trim().parse::<f64>().map_err(|_| bad("not two numbers"));
    Band::new(num(lo)?, num(hi)?).map_err(|_| bad("not a band"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_are_lo_colon_hi() {
        assert_eq!(
            parse_band("2000:4000").unwrap(),
            Band::new(2000.0, 4000.0).unwrap()
        );
        for bad in ["2000", "4000:2000", "a:b", "-1:5"] {
            let e = parse_band(bad).unwrap_err().0;
            assert!(e.contains("--band") && e.contains(bad), "{e}");
        }
    }
}
