//! The CSV time series `bearing envelope --in` reads: a header row of column names
//! (or none: a first row of numbers is data, and the columns are named `1`, `2`,
//! ...), then one row of numbers per sample, comma-separated (blank lines and lines
//! starting with `#` skipped). The sample rate is given (`--sample-rate-hz`: no
//! time column is read, and a single column is the signal) or follows from a time
//! column, uniformly sampled, in the unit its name states: `t_s`, `time_s`, `t` or
//! `time` seconds, `t_ms`/`time_ms` milliseconds, `t_us`/`time_us` microseconds,
//! `t_ns`/`time_ns` nanoseconds (any case; `[ms]` or `(ms)` too); any other unit is
//! refused, never guessed. A headerless file's first column is the time in seconds.
//! [`read_series`] is the whole parser, from text to samples and rate (the fuzz
//! target `fuzz/fuzz_targets/envelope_csv.rs` runs it on any bytes).

use crate::config::table::echo;
use crate::signal::envelope::{sample_ok, MAX_ABS_SAMPLE};
use crate::signal::{Input, ReadError};

/// Largest step deviation from the mean step accepted as uniform sampling.
pub(crate) const UNIFORM_TOL: f64 = 0.01;

/// A signal column with its time column, checked: finite samples within
/// ±[`MAX_ABS_SAMPLE`], uniformly sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The time column's name, or `None` when the rate was given.
    pub time_name: Option<String>,
    /// The time column's unit (`s`, `ms`, ...), when there is one.
    pub time_unit: Option<&'static str>,
    /// The signal column's name.
    pub name: String,
    /// Whether the file had a header row.
    pub header: bool,
    /// The signal's samples, in its own units.
    pub samples: Vec<f64>,
    /// 1 / the mean step, Hz (or as given).
    pub sample_rate_hz: f64,
}

/// The time units a column name may state, and their length in seconds.
pub const TIME_UNITS: [(&str, f64); 4] = [("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)];

/// The unit of the time column `name`: `Ok(None)` if the name is no time column's
/// (it does not start with `t` or `time`), an error for a unit not in
/// [`TIME_UNITS`].
/// # Errors
///
/// A time column whose unit is not one of [`TIME_UNITS`] ([`ReadError`]).
///
pub fn time_unit(name: &str) -> Result<Option<(&'static str, f64)>, ReadError> {
    let n = name.trim().to_ascii_lowercase();
    let rest = if let Some(r) = n.strip_prefix("time") {
        r
    } else if let Some(r) = n.strip_prefix('t') {
        r
    } else {
        return Ok(None);
    };
    if rest.is_empty() {
        return Ok(Some(TIME_UNITS[0]));
    }
    let unit = rest
        .trim_start_matches(['_', ' ', '[', '('])
        .trim_end_matches([']', ')'])
        .replace('µ', "u");
    if rest == unit {
        // `temperature`, `tacho`: not a time column at all.
        return Ok(None);
    }
    TIME_UNITS
        .iter()
        .find(|(u, _)| *u == unit)
        .map(|&(u, f)| Some((u, f)))
        .ok_or_else(|| {
            ReadError::from(format!(
                "time column {}: unknown unit {}; allowed s, ms, us, ns (t_s, t_ms, \
                 time_us, ...), or give {}",
                echo(name),
                echo(&unit),
                Input::SampleRateHz.mark()
            ))
        })
}

/// Parse `text` (at most `max_rows` data rows) and take the signal `column` against
/// the time `time_column` (module docs; `None`: the defaults of `bearing envelope`).
/// # Errors
///
/// As [`read_series_at`].
///
pub fn read_series(
    text: &str,
    max_rows: u64,
    time_column: Option<&str>,
    column: Option<&str>,
) -> Result<Series, ReadError> {
    read_series_at(text, max_rows, time_column, column, None)
}

/// [`read_series`], with the sample rate given or not (module docs).
/// # Errors
///
/// Text that is not a table of numbers, a column that is not there, a time
/// column that is not uniform or a sample that is not finite within
/// [`MAX_ABS_SAMPLE`] ([`ReadError`]).
///
pub fn read_series_at(
    text: &str,
    max_rows: u64,
    time_column: Option<&str>,
    column: Option<&str>,
    sample_rate_hz: Option<f64>,
) -> Result<Series, ReadError> {
    let table = CsvTable::parse(text, max_rows)?;
    if let Some(rate) = sample_rate_hz {
        if time_column.is_some() {
            return Err(format!(
                "{} and {}: give one of them",
                Input::TimeColumn.mark(),
                Input::SampleRateHz.mark()
            )
            .into());
        }
        let ix = table.signal_index(column, None)?;
        table.finite(ix)?;
        let mut columns = table.columns;
        return Ok(Series {
            time_name: None,
            time_unit: None,
            name: table.names[ix].clone(),
            header: table.header,
            samples: std::mem::take(&mut columns[ix]),
            sample_rate_hz: rate,
        });
    }
    if table.names.len() == 1 {
        return Err(format!(
            "one column and no time column: give its sample rate with {}",
            Input::SampleRateHz.mark()
        )
        .into());
    }
    let it = table.time_index(time_column)?;
    let time_name = table.names[it].clone();
    let (unit, seconds) = if table.header {
        time_unit(&time_name)?.ok_or_else(|| {
            ReadError::from(format!(
                "time column {}: its name states no unit; name it t_s, t_ms, t_us or \
                 t_ns, or give {}",
                echo(&time_name),
                Input::SampleRateHz.mark()
            ))
        })?
    } else {
        TIME_UNITS[0]
    };
    let ix = table.signal_index(column, Some(it))?;
    for c in [it, ix] {
        table.finite(c)?;
    }
    let t: Vec<f64> = table.columns[it].iter().map(|x| x * seconds).collect();
    let sample_rate_hz = uniform_rate(&t).map_err(|e| format!("time column `{time_name}`: {e}"))?;
    let mut columns = table.columns;
    Ok(Series {
        time_name: Some(time_name),
        time_unit: Some(unit),
        name: table.names[ix].clone(),
        header: table.header,
        samples: std::mem::take(&mut columns[ix]),
        sample_rate_hz,
    })
}

/// The sample rate of uniformly spaced times, 1 / mean step, Hz.
pub(crate) fn uniform_rate(t: &[f64]) -> Result<f64, String> {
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
pub(crate) struct CsvTable {
    pub names: Vec<String>,
    pub columns: Vec<Vec<f64>>,
    /// The line (from 1) of each data row.
    pub lines: Vec<usize>,
    /// Whether the first row was a header (not all numbers).
    pub header: bool,
}

impl CsvTable {
    /// Column `c`'s samples are finite and within ±[`MAX_ABS_SAMPLE`]; else the
    /// first that is not, by its line.
    pub fn finite(&self, c: usize) -> Result<(), ReadError> {
        match self.columns[c].iter().position(|x| !sample_ok(*x)) {
            None => Ok(()),
            Some(k) => Err(format!(
                "line {}, column `{}`: {}: every sample must be a finite number within \
                 ±{MAX_ABS_SAMPLE:e}",
                self.lines[k], self.names[c], self.columns[c][k]
            )
            .into()),
        }
    }

    /// Parse `text`, at most `max_rows` data rows.
    pub fn parse(text: &str, max_rows: u64) -> Result<CsvTable, ReadError> {
        let mut rows = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (i0, first) = rows.next().ok_or("no rows (the file is empty)")?;
        // A first row of numbers only is data, not a header.
        let header = !first.split(',').all(|c| c.trim().parse::<f64>().is_ok());
        let names: Vec<String> = if header {
            first
                .split(',')
                .map(|n| n.trim().trim_matches('"').to_string())
                .collect()
        } else {
            (1..=first.split(',').count())
                .map(|k| k.to_string())
                .collect()
        };
        let mut columns = vec![Vec::new(); names.len()];
        let mut lines = vec![];
        let data_first = (!header).then_some((i0, first));
        for (i, line) in data_first.into_iter().chain(rows) {
            if lines.len() as u64 == max_rows {
                return Err(format!(
                    "line {}: more than {} = {max_rows} rows of samples",
                    i + 1,
                    Input::MaxSamples.mark()
                )
                .into());
            }
            lines.push(i + 1);
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != names.len() {
                return Err(format!(
                    "line {}: {} fields, the first row has {}",
                    i + 1,
                    cells.len(),
                    names.len()
                )
                .into());
            }
            for (c, (cell, col)) in cells.iter().zip(&mut columns).enumerate() {
                let x: f64 = cell.trim().parse().map_err(|_| {
                    ReadError::from(format!(
                        "line {}, column `{}`: `{}` is not a number",
                        i + 1,
                        names[c],
                        echo(cell)
                    ))
                })?;
                col.push(x);
            }
        }
        Ok(CsvTable {
            names,
            columns,
            lines,
            header,
        })
    }

    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    fn missing(&self, input: Input, name: &str) -> ReadError {
        format!(
            "{} = {}: no such column; the columns are {}",
            input.mark(),
            echo(name),
            self.names.join(", ")
        )
        .into()
    }

    /// The time column: `given`, else the first whose name states a time unit
    /// ([`time_unit`]), else the first column.
    pub(crate) fn time_index(&self, given: Option<&str>) -> Result<usize, ReadError> {
        if let Some(name) = given {
            return self
                .find(name)
                .ok_or_else(|| self.missing(Input::TimeColumn, name));
        }
        if !self.header {
            return Ok(0);
        }
        Ok(self
            .names
            .iter()
            .position(|n| matches!(time_unit(n), Ok(Some(_))))
            .unwrap_or(0))
    }

    /// The signal column: `given` (a name, or for a headerless file its number from
    /// 1), else `ddv_m_per_s2`, else the first column that is not the time.
    pub(crate) fn signal_index(
        &self,
        given: Option<&str>,
        time: Option<usize>,
    ) -> Result<usize, ReadError> {
        let i = match given {
            Some(name) => self
                .find(name)
                .ok_or_else(|| self.missing(Input::Column, name))?,
            None => match self.find("ddv_m_per_s2") {
                Some(i) => i,
                None => (0..self.names.len())
                    .find(|&i| Some(i) != time)
                    .ok_or_else(|| {
                        ReadError::from("one column only; a time and a signal column are needed")
                    })?,
            },
        };
        if Some(i) == time {
            return Err(format!(
                "{} = {}: that is the time column",
                Input::Column.mark(),
                self.names[i]
            )
            .into());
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
        assert_eq!(t.signal_index(None, Some(0)).unwrap(), 1);
        assert!(t.signal_index(Some("time"), Some(0)).is_err());
        let e = t
            .signal_index(Some("acc"), Some(0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("acc") && e.contains("time, acc_g"), "{e}");
        let e = CsvTable::parse("t,x\n0,1\n1,oops\n", 10)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 3") && e.contains("`x`") && e.contains("oops"),
            "{e}"
        );
        assert!(CsvTable::parse("t,x\n0\n", 10)
            .unwrap_err()
            .to_string()
            .contains("1 fields"));
        assert!(t.header);
        assert!(CsvTable::parse("", 10).is_err());
        // simulate's own columns: the time is t_s, the signal v''.
        let s = CsvTable::parse("u_m,t_s,ddv_m_per_s2\n1,0,2\n", 10).unwrap();
        assert_eq!(
            (
                s.time_index(None).unwrap(),
                s.signal_index(None, Some(1)).unwrap()
            ),
            (1, 2)
        );
    }

    #[test]
    fn a_headerless_file_keeps_its_first_sample() {
        // Before, the first row was taken for a header and lost.
        let s = read_series("0,1.5\n0.001,2.5\n0.002,-1\n", 10, None, None).unwrap();
        assert!(!s.header);
        assert_eq!(s.samples, [1.5, 2.5, -1.0]);
        assert!((s.sample_rate_hz - 1000.0).abs() < 1e-9);
        assert_eq!((s.time_name.as_deref(), s.name.as_str()), (Some("1"), "2"));
        // A header of names is still a header.
        let s = read_series("t_s,x\n0,1.5\n0.001,2.5\n", 10, None, None).unwrap();
        assert!(s.header && s.samples == [1.5, 2.5]);
    }

    #[test]
    fn one_column_takes_a_given_rate_and_is_refused_without() {
        let text = "0.5\n-0.25\n1\n";
        let s = read_series_at(text, 10, None, None, Some(12000.0)).unwrap();
        assert_eq!(s.samples, [0.5, -0.25, 1.0]);
        assert_eq!(s.sample_rate_hz, 12000.0);
        let e = read_series(text, 10, None, None).unwrap_err();
        assert!(e.to_string().contains("sample_rate_hz"), "{e}");
        let worded = e.render(&crate::signal::read_error::tests::Shout);
        assert!(worded.contains("<SAMPLE_RATE_HZ>"), "{worded}");
        // With a header too; and a given rate ignores a time column.
        let s = read_series_at("acc_g\n1\n2\n", 10, None, None, Some(10.0)).unwrap();
        assert_eq!((s.name.as_str(), s.samples.len()), ("acc_g", 2));
        let s = read_series_at("t_s,x\n0,1\n9,2\n", 10, None, Some("x"), Some(10.0)).unwrap();
        assert_eq!(s.sample_rate_hz, 10.0);
    }

    #[test]
    fn the_time_unit_is_read_from_the_header_and_an_unknown_one_refused() {
        // 1 ms steps: 1000 Hz whether written in s, ms, us or ns.
        for (name, step) in [
            ("t_s", 0.001),
            ("time_ms", 1.0),
            ("t_ms", 1.0),
            ("time_us", 1000.0),
            ("T [us]", 1000.0),
            ("t_ns", 1e6),
            ("time", 0.001),
        ] {
            let text = format!("{name},x\n0,1\n{step},2\n{},3\n", 2.0 * step);
            let s = read_series(&text, 10, None, None).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!((s.sample_rate_hz - 1000.0).abs() < 1e-6, "{name}: {s:?}");
        }
        for bad in ["t_min", "time_h", "t_sec"] {
            let e = read_series(&format!("{bad},x\n0,1\n1,2\n"), 10, None, None).unwrap_err();
            let e = e.to_string();
            assert!(e.contains("unknown unit") && e.contains(bad), "{e}");
        }
        // A first column that names no unit is not taken for seconds.
        let e = read_series("sample,x\n0,1\n1,2\n", 10, None, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("states no unit"), "{e}");
        assert_eq!(time_unit("temperature").unwrap(), None);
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
