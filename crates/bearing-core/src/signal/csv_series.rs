//! The CSV time series `bearing envelope --in` reads: a header row of column names,
//! then one row of numbers per sample, comma-separated (blank lines and lines
//! starting with `#` skipped); the time column in seconds, uniformly sampled.
//! [`read_series`] is the whole parser, from text to samples and rate (the fuzz
//! target `fuzz/fuzz_targets/envelope_csv.rs` runs it on any bytes).

use crate::config::table::echo;
use crate::signal::envelope::{sample_ok, MAX_ABS_SAMPLE};

/// Largest step deviation from the mean step accepted as uniform sampling.
pub const UNIFORM_TOL: f64 = 0.01;

/// A signal column with its time column, checked: finite samples within
/// ±[`MAX_ABS_SAMPLE`], uniformly sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub time_name: String,
    pub name: String,
    pub samples: Vec<f64>,
    /// 1 / the mean step, Hz.
    pub sample_rate_hz: f64,
}

/// Parse `text` (at most `max_rows` data rows) and take the signal `column` against
/// the time `time_column` (module docs; `None`: the defaults of `bearing envelope`).
pub fn read_series(
    text: &str,
    max_rows: u64,
    time_column: Option<&str>,
    column: Option<&str>,
) -> Result<Series, String> {
    let table = CsvTable::parse(text, max_rows)?;
    let it = table.time_index(time_column)?;
    let ix = table.signal_index(column, it)?;
    for c in [it, ix] {
        table.finite(c)?;
    }
    let time_name = table.names[it].clone();
    let sample_rate_hz =
        uniform_rate(&table.columns[it]).map_err(|e| format!("time column `{time_name}`: {e}"))?;
    let mut columns = table.columns;
    Ok(Series {
        time_name,
        name: table.names[ix].clone(),
        samples: std::mem::take(&mut columns[ix]),
        sample_rate_hz,
    })
}

/// The sample rate of uniformly spaced times, 1 / mean step, Hz.
pub fn uniform_rate(t: &[f64]) -> Result<f64, String> {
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
pub struct CsvTable {
    pub names: Vec<String>,
    pub columns: Vec<Vec<f64>>,
    /// The line (from 1) of each data row.
    pub lines: Vec<usize>,
}

impl CsvTable {
    /// Column `c`'s samples are finite and within ±[`MAX_ABS_SAMPLE`]; else the
    /// first that is not, by its line.
    pub fn finite(&self, c: usize) -> Result<(), String> {
        match self.columns[c].iter().position(|x| !sample_ok(*x)) {
            None => Ok(()),
            Some(k) => Err(format!(
                "line {}, column `{}`: {}: every sample must be a finite number within \
                 ±{MAX_ABS_SAMPLE:e}",
                self.lines[k], self.names[c], self.columns[c][k]
            )),
        }
    }

    /// Parse `text`, at most `max_rows` data rows.
    pub fn parse(text: &str, max_rows: u64) -> Result<CsvTable, String> {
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
        let mut lines = vec![];
        for (i, line) in rows {
            if lines.len() as u64 == max_rows {
                return Err(format!(
                    "line {}: more than --max-samples = {max_rows} rows of samples",
                    i + 1
                ));
            }
            lines.push(i + 1);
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
        Ok(CsvTable {
            names,
            columns,
            lines,
        })
    }

    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    fn missing(&self, flag: &str, name: &str) -> String {
        format!(
            "{flag} = {}: no such column; the columns are {}",
            echo(name),
            self.names.join(", ")
        )
    }

    pub fn time_index(&self, given: Option<&str>) -> Result<usize, String> {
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

    pub fn signal_index(&self, given: Option<&str>, time: usize) -> Result<usize, String> {
        let i = match given {
            Some(name) => self
                .find(name)
                .ok_or_else(|| self.missing("--column", name))?,
            None => match self.find("ddv_m_per_s2") {
                Some(i) => i,
                None => (0..self.names.len()).find(|&i| i != time).ok_or_else(|| {
                    "one column only; a time and a signal column are needed".to_string()
                })?,
            },
        };
        if i == time {
            return Err(format!(
                "--column = {}: that is the time column",
                self.names[i]
            ));
        }
        Ok(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_csv_parses_by_its_header_and_refuses_what_is_not_numbers() {
        let t = CsvTable::parse("# logger v1\ntime, \"acc_g\"\n0,1.5\n\n0.5,-2\n", 10).unwrap();
        assert_eq!(t.names, ["time", "acc_g"]);
        assert_eq!(t.columns, [vec![0.0, 0.5], vec![1.5, -2.0]]);
        assert_eq!(t.time_index(None).unwrap(), 0);
        assert_eq!(t.signal_index(None, 0).unwrap(), 1);
        assert!(t.signal_index(Some("time"), 0).is_err());
        let e = t.signal_index(Some("acc"), 0).unwrap_err();
        assert!(e.contains("acc") && e.contains("time, acc_g"), "{e}");
        let e = CsvTable::parse("t,x\n0,1\n1,oops\n", 10).unwrap_err();
        assert!(
            e.contains("line 3") && e.contains("`x`") && e.contains("oops"),
            "{e}"
        );
        assert!(CsvTable::parse("t,x\n0\n", 10)
            .unwrap_err()
            .contains("1 fields"));
        assert!(CsvTable::parse("", 10).is_err());
        // simulate's own columns: the time is t_s, the signal v''.
        let s = CsvTable::parse("u_m,t_s,ddv_m_per_s2\n1,0,2\n", 10).unwrap();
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

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig {
            cases: 2000, ..proptest::prelude::ProptestConfig::default()
        })]

        /// Any bytes (as text; the fuzz target `envelope_csv` runs the same longer):
        /// no panic, and an accepted series holds at most the cap of finite samples
        /// within ±MAX_ABS_SAMPLE at a finite, positive rate.
        #[test]
        fn any_text_is_read_or_refused(
            bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..400),
            rows in "([0-9e.+-]{1,6},[0-9eNaninf.+-]{1,6}\n){0,40}",
        ) {
            for text in [String::from_utf8_lossy(&bytes).into_owned(), format!("t,x\n{rows}")] {
                if let Ok(s) = read_series(&text, 32, None, None) {
                    proptest::prop_assert!(s.samples.len() <= 32);
                    proptest::prop_assert!(s.samples.iter().all(|x| sample_ok(*x)));
                    proptest::prop_assert!(s.sample_rate_hz.is_finite() && s.sample_rate_hz > 0.0);
                }
            }
        }
    }
}
