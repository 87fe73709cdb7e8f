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
use bearing_core::config::table::echo;
use bearing_core::dynamics::steady::SteadyRun;
use bearing_core::model::{CharacteristicFrequencies, RotorBearing};
use bearing_core::signal::envelope::{analyse, Band, EnvelopeAnalysis, EnvelopeError};
use clap::Args;
use std::path::PathBuf;

/// Lines of the envelope spectrum printed on the terminal.
const PRINTED_LINES: usize = 8;

/// Largest step deviation from the mean step accepted as uniform sampling.
const UNIFORM_TOL: f64 = 0.01;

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
}

/// What `bearing simulate` adds about defects: the characteristic frequencies
/// and the envelope analysis of the vertical acceleration over the steady window.
pub struct SimulateReport {
    freqs: CharacteristicFrequencies,
    envelope: Result<EnvelopeAnalysis, EnvelopeError>,
}

impl SimulateReport {
    pub fn of(model: &RotorBearing, run: &SteadyRun) -> SimulateReport {
        let freqs = model.characteristic_frequencies();
        let acc = dr::vertical_acceleration(model, &run.steady);
        let envelope = analyse(&acc, run.steady.sample_rate(), &freqs, None);
        SimulateReport { freqs, envelope }
    }

    /// Into the JSON summary: `characteristic_frequencies`, `envelope_ddv`.
    pub fn add_to(&self, summary: &mut serde_json::Value) {
        summary["characteristic_frequencies"] = dr::frequencies_json(&self.freqs);
        summary["envelope_ddv"] = dr::envelope_json(&self.envelope, "m_per_s2");
    }

    pub fn text(&self) -> String {
        format!(
            "{}\nvertical acceleration v'': {}",
            dr::frequencies_text(&self.freqs),
            dr::envelope_text(&self.envelope, "m/s^2", PRINTED_LINES)
        )
    }
}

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
    let text = std::fs::read_to_string(&a.input)
        .map_err(|e| BadInput(format!("--in {shown}: cannot be read: {e}")))?;
    let table = CsvTable::parse(&text).map_err(|e| BadInput(format!("--in {shown}: {e}")))?;
    let it = table.time_index(a.time_column.as_deref())?;
    let ix = table.signal_index(a.column.as_deref(), it)?;
    let (time_name, name) = (&table.names[it], &table.names[ix]);
    let x = &table.columns[ix];
    let fs = uniform_rate(&table.columns[it])
        .map_err(|e| BadInput(format!("--in {shown}: time column `{time_name}`: {e}")))?;
    let freqs = RotorBearing::from_params(&params).characteristic_frequencies();
    let env = analyse(x, fs, &freqs, band)
        .map_err(|e| BadInput(format!("--in {shown}, column `{name}`: {e}")));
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

/// The sample rate of uniformly spaced times, 1 / mean step, Hz.
fn uniform_rate(t: &[f64]) -> Result<f64, String> {
    if t.len() < 2 {
        return Err(format!("{} sample(s); at least 2 needed", t.len()));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if !(dt.is_finite() && dt > 0.0) {
        return Err("the times do not increase".into());
    }
    for (k, w) in t.windows(2).enumerate() {
        let step = w[1] - w[0];
        // NaN steps fail too: `<=` is false for them.
        let uniform = (step - dt).abs() <= UNIFORM_TOL * dt;
        if !uniform {
            return Err(format!(
                "step {} (row {}, t = {} s) is {step:e} s against the mean {dt:e} s: not \
                 uniformly sampled (allowed: within {} % of the mean)",
                k + 1,
                k + 2,
                w[1],
                UNIFORM_TOL * 100.0
            ));
        }
    }
    Ok(1.0 / dt)
}

/// A CSV of numbers with a header row.
#[derive(Debug, PartialEq)]
struct CsvTable {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl CsvTable {
    fn parse(text: &str) -> Result<CsvTable, String> {
        let mut rows = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = rows.next().ok_or("no header row (the file is empty)")?;
        let names: Vec<String> = header
            .split(',')
            .map(|n| n.trim().trim_matches('"').to_string())
            .collect();
        let mut columns = vec![Vec::new(); names.len()];
        for (i, line) in rows {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != names.len() {
                return Err(format!(
                    "line {}: {} fields, the header has {}",
                    i + 1,
                    cells.len(),
                    names.len()
                ));
            }
            for (c, (cell, col)) in cells.iter().zip(&mut columns).enumerate() {
                let x: f64 = cell.trim().parse().map_err(|_| {
                    format!(
                        "line {}, column `{}`: `{}` is not a number",
                        i + 1,
                        names[c],
                        echo(cell)
                    )
                })?;
                col.push(x);
            }
        }
        Ok(CsvTable { names, columns })
    }

    fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    fn missing(&self, flag: &str, name: &str) -> BadInput {
        BadInput(format!(
            "{flag} = {}: no such column; the columns are {}",
            echo(name),
            self.names.join(", ")
        ))
    }

    fn time_index(&self, given: Option<&str>) -> Result<usize, BadInput> {
        if let Some(name) = given {
            return self
                .find(name)
                .ok_or_else(|| self.missing("--time-column", name));
        }
        let known = ["t_s", "time_s", "t", "time"];
        Ok(known
            .iter()
            .find_map(|k| self.names.iter().position(|n| n.eq_ignore_ascii_case(k)))
            .unwrap_or(0))
    }

    fn signal_index(&self, given: Option<&str>, time: usize) -> Result<usize, BadInput> {
        let i = match given {
            Some(name) => self
                .find(name)
                .ok_or_else(|| self.missing("--column", name))?,
            None => match self.find("ddv_m_per_s2") {
                Some(i) => i,
                None => (0..self.names.len()).find(|&i| i != time).ok_or_else(|| {
                    BadInput("--in: one column only; a time and a signal column are needed".into())
                })?,
            },
        };
        if i == time {
            return Err(BadInput(format!(
                "--column = {}: that is the time column",
                self.names[i]
            )));
        }
        Ok(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_csv_parses_by_its_header_and_refuses_what_is_not_numbers() {
        let t = CsvTable::parse("# logger v1\ntime, \"acc_g\"\n0,1.5\n\n0.5,-2\n").unwrap();
        assert_eq!(t.names, ["time", "acc_g"]);
        assert_eq!(t.columns, [vec![0.0, 0.5], vec![1.5, -2.0]]);
        assert_eq!(t.time_index(None).unwrap(), 0);
        assert_eq!(t.signal_index(None, 0).unwrap(), 1);
        assert!(t.signal_index(Some("time"), 0).is_err());
        let e = t.signal_index(Some("acc"), 0).unwrap_err().0;
        assert!(e.contains("acc") && e.contains("time, acc_g"), "{e}");
        let e = CsvTable::parse("t,x\n0,1\n1,oops\n").unwrap_err();
        assert!(
            e.contains("line 3") && e.contains("`x`") && e.contains("oops"),
            "{e}"
        );
        assert!(CsvTable::parse("t,x\n0\n")
            .unwrap_err()
            .contains("1 fields"));
        assert!(CsvTable::parse("").is_err());
        // simulate's own columns: the time is t_s, the signal v''.
        let s = CsvTable::parse("u_m,t_s,ddv_m_per_s2\n1,0,2\n").unwrap();
        assert_eq!(
            (
                s.time_index(None).unwrap(),
                s.signal_index(None, 1).unwrap()
            ),
            (1, 2)
        );
    }

    #[test]
    fn sampling_must_be_uniform_to_a_percent() {
        let t: Vec<f64> = (0..100).map(|k| f64::from(k) * 1e-3).collect();
        assert!((uniform_rate(&t).unwrap() - 1000.0).abs() < 1e-9);
        let mut gap = t.clone();
        gap[50] += 2e-5; // 2 % of a step
        assert!(uniform_rate(&gap).unwrap_err().contains("row 51"));
        let mut jitter = t;
        jitter[50] += 5e-6; // 0.5 %: accepted
        assert!(uniform_rate(&jitter).is_ok());
        assert!(uniform_rate(&[0.0]).is_err());
        assert!(uniform_rate(&[1.0, 0.0]).is_err());
    }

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
