//! Statistics of one point's spectrum: which line is strongest, which lines are
//! present or absent, how a line grows from run to run.
//!
//! A line `a f_vc + b f_r` is measured at that frequency of the run's own f_vc and f_r:
//! its amplitude is the largest spectrum bin within [`LABEL_TOL_BINS`] bins of it (the
//! Hann main lobe is 2 bins wide, and a line between two bins shows in both). Relative
//! amplitudes are over the spectrum's strongest peak.
//!
//! Distances: a line that should be the strongest and reaches a fraction `r` of it
//! counts `ln(1/r)`; a line that should reach `min_relative` and reaches `r` counts
//! `ln(min_relative / r)` (summed over the lines asked for); a line that should stay
//! below `max_relative` counts `ln(r / max_relative)`.

use super::{pct, regime, Check, Line, Outcome};
use crate::claims::runs::RunOutput;
use bearing_core::dynamics::steady::SteadyRun;
use bearing_core::signal::spectrum::{Label, Peak, LABEL_TOL_BINS};
use std::collections::BTreeMap;

/// Judge a check that reads one point run.
pub fn judge_point(check: &Check, p: &SteadyRun) -> Outcome {
    if let Check::Class { classes } = check {
        return regime::class_outcome(p, classes);
    }
    let Some(strongest) = p.peaks.first() else {
        return Outcome::unmeasurable(format!("no spectral line ({})", p.obs.regime));
    };
    match check {
        Check::StrongestLine { line } => strongest_line(p, strongest, *line),
        Check::NotStrongestLine { line } => not_strongest_line(p, *line),
        Check::LinesPresent {
            lines,
            min_relative,
        } => lines_present(p, strongest, lines, *min_relative),
        Check::LineAbsent { line, max_relative } => line_absent(p, strongest, *line, *max_relative),
        Check::StrongestIsCombination {} => strongest_is_combination(p, strongest),
        _ => Outcome::unmeasurable(format!("{} needs a point run", check.name())),
    }
}

/// `line` relative to the strongest peak.
fn relative(p: &SteadyRun, strongest: &Peak, line: Line) -> f64 {
    line_amplitude(p, line.0) / strongest.amplitude
}

fn strongest_line(p: &SteadyRun, strongest: &Peak, line: Line) -> Outcome {
    let r = relative(p, strongest, line);
    Outcome::new(
        format!("strongest {}; {line} at {}", describe_peak(p, 0), pct(r)),
        r,
        r >= 1.0,
        (1.0 / r).ln(),
    )
}

/// The line against the strongest peak that is not at the line.
fn not_strongest_line(p: &SteadyRun, line: Line) -> Outcome {
    let a = line_amplitude(p, line.0);
    let other = p
        .peaks
        .iter()
        .find(|pk| !at_line(p, pk.freq_hz, line.0))
        .map_or(0.0, |pk| pk.amplitude);
    let ratio = a / other;
    Outcome::new(
        format!(
            "strongest {}; {line} is {ratio:.2} x the strongest other line",
            describe_peak(p, 0)
        ),
        ratio,
        ratio < 1.0,
        ratio.ln(),
    )
}

fn lines_present(p: &SteadyRun, strongest: &Peak, lines: &[Line], min_relative: f64) -> Outcome {
    let rels: Vec<f64> = lines.iter().map(|l| relative(p, strongest, *l)).collect();
    let miss: f64 = rels.iter().map(|r| (min_relative / r).ln().max(0.0)).sum();
    let text = lines
        .iter()
        .zip(&rels)
        .map(|(l, r)| format!("{l} {}", pct(*r)))
        .collect::<Vec<_>>()
        .join(", ");
    let weakest = rels.iter().copied().fold(f64::INFINITY, f64::min);
    Outcome::new(
        format!("{text} of the strongest ({})", describe_peak(p, 0)),
        weakest,
        weakest >= min_relative,
        miss,
    )
}

fn line_absent(p: &SteadyRun, strongest: &Peak, line: Line, max_relative: f64) -> Outcome {
    let r = relative(p, strongest, line);
    Outcome::new(
        format!(
            "{line} at {} of the strongest ({})",
            pct(r),
            describe_peak(p, 0)
        ),
        r,
        r <= max_relative,
        (r / max_relative).ln(),
    )
}

/// The strongest combination peak `a f_vc + b f_r` (a, b both non-zero) against the
/// strongest peak.
fn strongest_is_combination(p: &SteadyRun, strongest: &Peak) -> Outcome {
    let best = p
        .peaks
        .iter()
        .find(|pk| pk.label.is_some_and(|l| l.a != 0 && l.b != 0));
    let r = best.map_or(0.0, |pk| pk.amplitude / strongest.amplitude);
    let name = best
        .and_then(|pk| pk.label)
        .map_or("none".to_string(), |l| l.ascii());
    Outcome::new(
        format!(
            "strongest {}; strongest combination {name} at {}",
            describe_peak(p, 0),
            pct(r)
        ),
        r,
        r >= 1.0,
        (1.0 / r).ln(),
    )
}

/// [`line_grows`] over the named point runs; unmeasurable when one is missing.
pub fn line_grows_in(
    line: Line,
    runs: &[String],
    outputs: &BTreeMap<String, RunOutput>,
) -> Outcome {
    let points: Option<Vec<&SteadyRun>> = runs
        .iter()
        .map(|r| match outputs.get(r) {
            Some(RunOutput::Point(p)) => Some(p.as_ref()),
            _ => None,
        })
        .collect();
    match points {
        Some(p) => line_grows(line, &p),
        None => Outcome::unmeasurable(format!("line_grows needs the point runs {runs:?}")),
    }
}

/// The line's relative amplitude grows strictly from run to run; each fall by a
/// factor `q` counts `ln q`.
pub fn line_grows(line: Line, runs: &[&SteadyRun]) -> Outcome {
    let rels: Vec<f64> = runs
        .iter()
        .map(|p| {
            p.peaks
                .first()
                .map_or(f64::NAN, |s| line_amplitude(p, line.0) / s.amplitude)
        })
        .collect();
    let grows = rels.windows(2).all(|w| w[1] > w[0]);
    let miss: f64 = rels.windows(2).map(|w| (w[0] / w[1]).ln().max(0.0)).sum();
    let text = rels.iter().map(|r| pct(*r)).collect::<Vec<_>>().join(" → ");
    Outcome::new(format!("{line} relative: {text}"), miss, grows, miss)
}

/// `70.0 Hz (f_vc)` for peak `i`.
pub(super) fn describe_peak(p: &SteadyRun, i: usize) -> String {
    p.peaks.get(i).map_or("none".into(), |pk| {
        format!(
            "{:.1} Hz{}",
            pk.freq_hz,
            pk.label
                .map(|l| format!(" ({})", l.ascii()))
                .unwrap_or_default()
        )
    })
}

/// Whether `f` falls within the labelling window of `label`.
fn at_line(p: &SteadyRun, f: f64, label: Label) -> bool {
    (f - label.frequency(p.f_vc, p.f_r)).abs() <= LABEL_TOL_BINS * p.spectrum.df
}

/// Amplitude of line `label`: the largest bin within [`LABEL_TOL_BINS`] of its
/// frequency, 0 when the frequency is not positive or beyond the spectrum.
pub fn line_amplitude(p: &SteadyRun, label: Label) -> f64 {
    let f = label.frequency(p.f_vc, p.f_r);
    let df = p.spectrum.df;
    if !(f > 0.0 && df > 0.0) {
        return 0.0;
    }
    let lo = ((f / df - LABEL_TOL_BINS).ceil().max(1.0)) as usize;
    let hi = (f / df + LABEL_TOL_BINS).floor() as usize;
    (lo..=hi)
        .filter_map(|k| p.spectrum.amp.get(k).copied())
        .fold(0.0, f64::max)
}
