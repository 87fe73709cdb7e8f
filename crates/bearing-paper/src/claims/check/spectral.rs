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
//! below `max_relative` counts `ln(r / max_relative)`; a quantity that should grow
//! (or fall) along runs counts `ln q` for each step that goes the wrong way by a
//! factor `q`; a strongest peak at `f` that should lie below a line at `f_line`
//! counts `0.1 + ln(f / f_line)`.

use super::{pct, regime, Check, Line, Outcome};
use crate::claims::runs::RunOutput;
use bearing_core::dynamics::steady::SteadyRun;
use bearing_core::signal::spectrum::{Label, Peak, LABEL_TOL_BINS};
use std::collections::BTreeMap;

/// Judge a check that reads one point run.
pub(crate) fn judge_point(check: &Check, p: &SteadyRun) -> Outcome {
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
        Check::StrongestBelow { line } => strongest_below(p, strongest, *line),
        Check::OnlyMultiples { line, min_relative } => {
            only_multiples(p, strongest, *line, *min_relative)
        }
        Check::FractionalLine {
            max_denominator,
            min_relative,
        } => fractional_line(p, strongest, *max_denominator, *min_relative),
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
    let ratio = lead(p, line);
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

/// A check that reads several point runs, in order (`line_grows`,
/// `combinations_grow`, `dominance_falls`); unmeasurable when one is missing.
pub(crate) fn judge_points(
    check: &Check,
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
    let Some(points) = points else {
        return Outcome::unmeasurable(format!("{} needs the point runs {runs:?}", check.name()));
    };
    match check {
        Check::LineGrows { line, .. } => line_grows(*line, &points),
        Check::CombinationsGrow { .. } => {
            let sums: Vec<f64> = points.iter().map(|p| combination_sum(p)).collect();
            monotone("combination lines summed, relative", &sums, Trend::Grows)
        }
        Check::DominanceFalls { line, .. } => {
            let leads: Vec<f64> = points.iter().map(|p| lead(p, *line)).collect();
            monotone(
                &format!("{line} over the strongest other line"),
                &leads,
                Trend::Falls,
            )
        }
        _ => Outcome::unmeasurable(format!("{} reads one run", check.name())),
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
    monotone(&format!("{line} relative"), &rels, Trend::Grows)
}

#[derive(Clone, Copy, PartialEq)]
enum Trend {
    Grows,
    Falls,
}

/// Whether `values` grow (fall) strictly; each step the wrong way by a factor `q`
/// counts `ln q`, and a value that is not a positive number counts [`MAX_DISTANCE`].
fn monotone(what: &str, values: &[f64], trend: Trend) -> Outcome {
    let ok = |a: f64, b: f64| match trend {
        Trend::Grows => b > a,
        Trend::Falls => b < a,
    };
    let miss: f64 = values
        .windows(2)
        .map(|w| {
            let q = if w[0] == w[1] {
                1.0
            } else {
                match trend {
                    Trend::Grows => w[0] / w[1],
                    Trend::Falls => w[1] / w[0],
                }
            };
            if q.is_finite() && q > 0.0 {
                q.ln().max(0.0)
            } else {
                crate::claims::MAX_DISTANCE
            }
        })
        .sum();
    let holds = values.windows(2).all(|w| ok(w[0], w[1]));
    let text = values
        .iter()
        .map(|r| match trend {
            Trend::Grows => pct(*r),
            Trend::Falls => format!("{r:.2} x"),
        })
        .collect::<Vec<_>>()
        .join(" → ");
    Outcome::new(format!("{what}: {text}"), miss, holds, miss)
}

/// Summed amplitude of the peaks labelled `a f_vc + b f_r` with `a, b` both
/// non-zero, over the strongest peak.
fn combination_sum(p: &SteadyRun) -> f64 {
    let Some(strongest) = p.peaks.first() else {
        return f64::NAN;
    };
    p.peaks
        .iter()
        .filter(|pk| pk.label.is_some_and(|l| l.a != 0 && l.b != 0))
        .fold(0.0, |sum, pk| sum + pk.amplitude)
        / strongest.amplitude
}

/// `line` over the strongest peak that is not at it.
fn lead(p: &SteadyRun, line: Line) -> f64 {
    let other = p
        .peaks
        .iter()
        .find(|pk| !at_line(p, pk.freq_hz, line.0))
        .map_or(0.0, |pk| pk.amplitude);
    line_amplitude(p, line.0) / other
}

/// The strongest peak below `line`'s frequency (and not at it).
fn strongest_below(p: &SteadyRun, strongest: &Peak, line: Line) -> Outcome {
    let f_line = line.0.frequency(p.f_vc, p.f_r);
    let below = strongest.freq_hz < f_line && !at_line(p, strongest.freq_hz, line.0);
    let ratio = strongest.freq_hz / f_line;
    Outcome::new(
        format!(
            "strongest {} against {line} at {f_line:.1} Hz",
            describe_peak(p, 0)
        ),
        ratio,
        below,
        0.1 + ratio.ln().max(0.0),
    )
}

/// The strongest peak reaching `min_relative` that is not a whole multiple of `line`.
fn only_multiples(p: &SteadyRun, strongest: &Peak, line: Line, min_relative: f64) -> Outcome {
    let base = line.0.frequency(p.f_vc, p.f_r);
    let tol = LABEL_TOL_BINS * p.spectrum.df;
    let is_multiple = |f: f64| {
        let k = (f / base).round();
        k >= 1.0 && (f - k * base).abs() <= tol
    };
    let stray = p.peaks.iter().find(|pk| !is_multiple(pk.freq_hz));
    let r = stray.map_or(0.0, |pk| pk.amplitude / strongest.amplitude);
    let text = match stray {
        Some(pk) => format!(
            "strongest line that is no multiple of {line}: {:.1} Hz{} at {}",
            pk.freq_hz,
            pk.label
                .map(|l| format!(" ({})", l.ascii()))
                .unwrap_or_default(),
            pct(r)
        ),
        None => format!("every peak a multiple of {line}"),
    };
    Outcome::new(text, r, r < min_relative, (r / min_relative).ln())
}

/// The strongest peak at a fraction `k / q` of f_r below f_r (`k < q`). Above f_r
/// the fractions would take in the VC lines themselves when Bn is a half-integer
/// (f_vc = 7/2 f_r for Bn = 3.5).
fn fractional_line(
    p: &SteadyRun,
    strongest: &Peak,
    max_denominator: u32,
    min_relative: f64,
) -> Outcome {
    let tol = LABEL_TOL_BINS * p.spectrum.df;
    let fraction_of = |f: f64| {
        (2..=max_denominator).find_map(|q| {
            let k = (f / p.f_r * f64::from(q)).round();
            (k >= 1.0 && k < f64::from(q) && (f - k * p.f_r / f64::from(q)).abs() <= tol)
                .then_some((k as u32, q))
        })
    };
    let found = p
        .peaks
        .iter()
        .find_map(|pk| fraction_of(pk.freq_hz).map(|kq| (pk, kq)));
    let r = found.map_or(0.0, |(pk, _)| pk.amplitude / strongest.amplitude);
    let text = match found {
        Some((pk, (k, q))) => format!(
            "strongest subharmonic {:.1} Hz = {k}/{q} f_r at {} of the strongest ({})",
            pk.freq_hz,
            pct(r),
            describe_peak(p, 0)
        ),
        None => format!(
            "no peak at a fraction k/q of f_r (q <= {max_denominator}); strongest {}",
            describe_peak(p, 0)
        ),
    };
    Outcome::new(text, r, r >= min_relative, (min_relative / r).ln())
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
