//! The statistics a claim can be checked by, and how each turns a measurement into a
//! verdict and a distance.
//!
//! Distances are in units of the claim's own tolerance, so that claims of different
//! kinds add up: a fraction short of its target by `x` counts `x / target`; a boundary
//! off by `d` beyond its tolerance `tol` counts `d / tol`; an amplitude ratio short of
//! its target by a factor `r` counts `ln r` (a factor e of a miss counts 1). A claim
//! that cannot be measured (no spectral line at all) counts [`MAX_DISTANCE`], and no
//! claim counts more.
//!
//! Regime classes for points are the classifier's ([`crate::analysis::classify`]);
//! their distance is continuous too: a point that should be periodic and is not
//! counts `ln` of its periodicity residual (the spread of its forcing-period section
//! over the clustering tolerance, 1 at the boundary), one that should be chaotic counts
//! how far its Lyapunov exponent per forcing period falls short of the chaos
//! threshold.

use super::runs::RunOutput;
use super::{Readings, RegimeReading, MAX_DISTANCE, VISUAL_LINE_FRACTION};
use crate::analysis::classify::{cluster_tolerance, Regime, LYAPUNOV_CHAOS_PER_PERIOD, MAX_PERIOD};
use crate::analysis::spectrum::{Label, LABEL_TOL_BINS};
use crate::analysis::steady::SteadyRun;
use crate::analysis::sweep::{Direction, PointResult, SweepResult};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;

/// A spectral line `a f_vc + b f_r`, written as in the claims file (`f_vc-3f_r`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct Line(pub Label);

impl TryFrom<String> for Line {
    type Error = String;
    fn try_from(s: String) -> Result<Line, String> {
        s.parse().map(Line)
    }
}

impl From<Line> for String {
    fn from(l: Line) -> String {
        l.0.ascii()
    }
}

impl fmt::Display for Line {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0.ascii())
    }
}

/// A regime as the claims name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Class {
    Equilibrium,
    Periodic,
    QuasiPeriodic,
    Chaotic,
}

impl Class {
    pub fn of(r: Regime) -> Class {
        match r {
            Regime::Equilibrium => Class::Equilibrium,
            Regime::Periodic { .. } => Class::Periodic,
            Regime::QuasiPeriodic => Class::QuasiPeriodic,
            Regime::Chaotic => Class::Chaotic,
        }
    }

    fn stable(self) -> bool {
        matches!(self, Class::Equilibrium | Class::Periodic)
    }

    fn name(self) -> &'static str {
        match self {
            Class::Equilibrium => "equilibrium",
            Class::Periodic => "periodic",
            Class::QuasiPeriodic => "quasi-periodic",
            Class::Chaotic => "chaotic",
        }
    }
}

/// One direction of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Way {
    Up,
    Down,
}

impl Way {
    fn direction(self) -> Direction {
        match self {
            Way::Up => Direction::Up,
            Way::Down => Direction::Down,
        }
    }
}

/// The statistic of a claim, with its target and tolerance (`[claim.check]`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "measure", rename_all = "snake_case", deny_unknown_fields)]
pub enum Check {
    /// The spectrum's strongest line is `line`.
    StrongestLine { line: Line },
    /// The spectrum's strongest line is not `line`.
    NotStrongestLine { line: Line },
    /// Every line reaches `min_relative` of the strongest.
    LinesPresent { lines: Vec<Line>, min_relative: f64 },
    /// The line stays below `max_relative` of the strongest.
    LineAbsent { line: Line, max_relative: f64 },
    /// The line's relative amplitude grows strictly along `runs` (point runs).
    LineGrows { line: Line, runs: Vec<String> },
    /// The strongest line is a combination `a f_vc + b f_r` with `a, b` both non-zero.
    StrongestIsCombination {},
    /// A point's regime is one of `classes`.
    Class { classes: Vec<Class> },
    /// The first value of a sweep direction whose class is not in `from_classes` lies
    /// within `tolerance` of `target`.
    FirstDeparture {
        direction: Way,
        from_classes: Vec<Class>,
        target: f64,
        tolerance: f64,
    },
    /// The first value whose class is in `classes` lies within `tolerance` of `target`.
    FirstClass {
        direction: Way,
        classes: Vec<Class>,
        target: f64,
        tolerance: f64,
    },
    /// Of the values in `[from, to]`, at least `min_fraction` have a class in `classes`.
    Fraction {
        direction: Way,
        from: f64,
        to: f64,
        classes: Vec<Class>,
        min_fraction: f64,
    },
    /// Up and down sweeps differ (stable vs unstable) at `min_values` values at least.
    Hysteresis { min_values: usize },
    /// Mean peak-to-peak Y over `band` is `min_ratio` times that over `reference`.
    ResponseRatio {
        direction: Way,
        band: [f64; 2],
        reference: [f64; 2],
        min_ratio: f64,
    },
    /// At least `min_windows` runs of stable values, and at most
    /// `max_stable_fraction` of the values stable.
    StableWindows {
        direction: Way,
        min_windows: usize,
        max_stable_fraction: f64,
    },
    /// Both models' strongest lines within `tolerance_bins` bins.
    SameDominant { tolerance_bins: f64 },
    /// The phase of Y at the dominant line differs by `min_degrees` at least.
    PhaseDifference { min_degrees: f64 },
    /// The dominant line's amplitudes differ by `min_relative` at least.
    AmplitudeDifference { min_relative: f64 },
}

/// What one claim measured, and the verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    /// The measurement in words and numbers, for the table.
    pub measured: String,
    /// The statistic the predicate tests (NaN, written as null, when unmeasurable).
    pub value: f64,
    /// The strict classes behind a regime claim, where the reading was not strict.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub strict: Option<String>,
    pub pass: bool,
    /// 0 when the claim holds; see the module docs.
    pub distance: f64,
}

impl Outcome {
    fn new(measured: String, value: f64, pass: bool, distance: f64) -> Outcome {
        let distance = if pass {
            0.0
        } else if distance.is_finite() {
            distance.clamp(0.0, MAX_DISTANCE)
        } else {
            MAX_DISTANCE
        };
        Outcome {
            measured,
            value,
            strict: None,
            pass,
            distance,
        }
    }

    fn unmeasurable(why: String) -> Outcome {
        Outcome::new(why, f64::NAN, false, MAX_DISTANCE)
    }
}

/// Which kind of run a check reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunKind {
    Point,
    Compare,
    Sweep,
}

impl Check {
    /// The `measure` name of the check.
    pub fn name(&self) -> &'static str {
        match self {
            Check::StrongestLine { .. } => "strongest_line",
            Check::NotStrongestLine { .. } => "not_strongest_line",
            Check::LinesPresent { .. } => "lines_present",
            Check::LineAbsent { .. } => "line_absent",
            Check::LineGrows { .. } => "line_grows",
            Check::StrongestIsCombination {} => "strongest_is_combination",
            Check::Class { .. } => "class",
            Check::FirstDeparture { .. } => "first_departure",
            Check::FirstClass { .. } => "first_class",
            Check::Fraction { .. } => "fraction",
            Check::Hysteresis { .. } => "hysteresis",
            Check::ResponseRatio { .. } => "response_ratio",
            Check::StableWindows { .. } => "stable_windows",
            Check::SameDominant { .. } => "same_dominant",
            Check::PhaseDifference { .. } => "phase_difference",
            Check::AmplitudeDifference { .. } => "amplitude_difference",
        }
    }

    /// The kind of run the check reads.
    pub fn kind(&self) -> RunKind {
        match self {
            Check::StrongestLine { .. }
            | Check::NotStrongestLine { .. }
            | Check::LinesPresent { .. }
            | Check::LineAbsent { .. }
            | Check::LineGrows { .. }
            | Check::StrongestIsCombination {}
            | Check::Class { .. } => RunKind::Point,
            Check::SameDominant { .. }
            | Check::PhaseDifference { .. }
            | Check::AmplitudeDifference { .. } => RunKind::Compare,
            _ => RunKind::Sweep,
        }
    }

    /// The runs the check reads: its claim's run, or its own list.
    pub fn runs<'a>(&'a self, run: &'a str) -> Vec<&'a str> {
        match self {
            Check::LineGrows { runs, .. } => runs.iter().map(String::as_str).collect(),
            _ => vec![run],
        }
    }

    /// Targets and tolerances that make sense, as a message naming the key.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("`{name}` = {v}: must be a finite number > 0"))
            }
        };
        let fraction = |name: &str, v: f64| {
            if (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(format!("`{name}` = {v}: must lie in 0..=1"))
            }
        };
        let nonempty = |name: &str, n: usize| {
            if n > 0 {
                Ok(())
            } else {
                Err(format!("`{name}` is empty"))
            }
        };
        match self {
            Check::LinesPresent {
                lines,
                min_relative,
            } => nonempty("lines", lines.len()).and(fraction("min_relative", *min_relative)),
            Check::LineAbsent { max_relative, .. } => fraction("max_relative", *max_relative),
            Check::LineGrows { runs, .. } if runs.len() < 2 => {
                Err("`runs` needs at least two runs".into())
            }
            Check::Class { classes } => nonempty("classes", classes.len()),
            Check::FirstDeparture {
                from_classes,
                tolerance,
                ..
            } => {
                nonempty("from_classes", from_classes.len()).and(positive("tolerance", *tolerance))
            }
            Check::FirstClass {
                classes, tolerance, ..
            } => nonempty("classes", classes.len()).and(positive("tolerance", *tolerance)),
            Check::Fraction {
                from,
                to,
                classes,
                min_fraction,
                ..
            } => {
                if !(from <= to) {
                    return Err(format!("`from` = {from} must not exceed `to` = {to}"));
                }
                nonempty("classes", classes.len())?;
                positive("min_fraction", *min_fraction)?;
                fraction("min_fraction", *min_fraction)
            }
            Check::Hysteresis { min_values } => nonempty("min_values", *min_values),
            Check::ResponseRatio {
                band,
                reference,
                min_ratio,
                ..
            } => {
                for (name, r) in [("band", band), ("reference", reference)] {
                    if !(r[0] <= r[1]) {
                        return Err(format!("`{name}` = {r:?} must be [low, high]"));
                    }
                }
                positive("min_ratio", *min_ratio)
            }
            Check::StableWindows {
                max_stable_fraction,
                ..
            } => fraction("max_stable_fraction", *max_stable_fraction),
            Check::SameDominant { tolerance_bins } => positive("tolerance_bins", *tolerance_bins),
            Check::PhaseDifference { min_degrees } => positive("min_degrees", *min_degrees),
            Check::AmplitudeDifference { min_relative } => positive("min_relative", *min_relative),
            _ => Ok(()),
        }
    }

    /// Judge the claim on the runs' outputs.
    pub fn judge(
        &self,
        run: &str,
        outputs: &BTreeMap<String, RunOutput>,
        readings: Readings,
    ) -> Outcome {
        let missing =
            || Outcome::unmeasurable(format!("run `{run}` is not a {:?} run", self.kind()));
        match (self, outputs.get(run)) {
            (Check::LineGrows { line, runs }, _) => {
                let points: Option<Vec<&SteadyRun>> = runs
                    .iter()
                    .map(|r| match outputs.get(r) {
                        Some(RunOutput::Point(p)) => Some(p.as_ref()),
                        _ => None,
                    })
                    .collect();
                match points {
                    Some(p) => line_grows(*line, &p),
                    None => missing(),
                }
            }
            (_, Some(RunOutput::Point(p))) => self.judge_point(p),
            (
                _,
                Some(RunOutput::Compare {
                    improved,
                    traditional,
                }),
            ) => self.judge_compare(improved, traditional),
            (_, Some(RunOutput::Sweep(s))) => self.judge_sweep(s, readings),
            (_, None) => missing(),
        }
    }

    fn judge_point(&self, p: &SteadyRun) -> Outcome {
        let Some(strongest) = p.peaks.first() else {
            return Outcome::unmeasurable(format!("no spectral line ({})", p.regime));
        };
        let rel = |l: Line| line_amplitude(p, l.0) / strongest.amplitude;
        let top = describe_peak(p, 0);
        match self {
            Check::StrongestLine { line } => {
                let r = rel(*line);
                Outcome::new(
                    format!("strongest {top}; {line} at {}", pct(r)),
                    r,
                    r >= 1.0,
                    (1.0 / r).ln(),
                )
            }
            Check::NotStrongestLine { line } => {
                let a = line_amplitude(p, line.0);
                let other = p
                    .peaks
                    .iter()
                    .find(|pk| !at_line(p, pk.freq_hz, line.0))
                    .map_or(0.0, |pk| pk.amplitude);
                let ratio = a / other;
                Outcome::new(
                    format!("strongest {top}; {line} is {ratio:.2} x the strongest other line"),
                    ratio,
                    ratio < 1.0,
                    ratio.ln(),
                )
            }
            Check::LinesPresent {
                lines,
                min_relative,
            } => {
                let rels: Vec<f64> = lines.iter().map(|l| rel(*l)).collect();
                let miss: f64 = rels.iter().map(|r| (min_relative / r).ln().max(0.0)).sum();
                let text = lines
                    .iter()
                    .zip(&rels)
                    .map(|(l, r)| format!("{l} {}", pct(*r)))
                    .collect::<Vec<_>>()
                    .join(", ");
                let weakest = rels.iter().copied().fold(f64::INFINITY, f64::min);
                Outcome::new(
                    format!("{text} of the strongest ({top})"),
                    weakest,
                    weakest >= *min_relative,
                    miss,
                )
            }
            Check::LineAbsent { line, max_relative } => {
                let r = rel(*line);
                Outcome::new(
                    format!("{line} at {} of the strongest ({top})", pct(r)),
                    r,
                    r <= *max_relative,
                    (r / max_relative).ln(),
                )
            }
            Check::StrongestIsCombination {} => {
                let mixed = |pk: &&crate::analysis::spectrum::Peak| {
                    pk.label.is_some_and(|l| l.a != 0 && l.b != 0)
                };
                let best = p.peaks.iter().find(mixed);
                let r = best.map_or(0.0, |pk| pk.amplitude / strongest.amplitude);
                let name = best
                    .and_then(|pk| pk.label)
                    .map_or("none".to_string(), |l| l.ascii());
                Outcome::new(
                    format!(
                        "strongest {top}; strongest combination {name} at {}",
                        pct(r)
                    ),
                    r,
                    r >= 1.0,
                    (1.0 / r).ln(),
                )
            }
            Check::Class { classes } => class_outcome(p, classes),
            _ => Outcome::unmeasurable(format!("{} needs a point run", self.name())),
        }
    }

    fn judge_compare(&self, imp: &SteadyRun, trad: &SteadyRun) -> Outcome {
        let (Some(pi), Some(pt)) = (imp.peaks.first(), trad.peaks.first()) else {
            return Outcome::unmeasurable("a model shows no spectral line".into());
        };
        match self {
            Check::SameDominant { tolerance_bins } => {
                let bins = (pi.freq_hz - pt.freq_hz).abs() / imp.spectrum.df;
                Outcome::new(
                    format!(
                        "improved {:.2} Hz, traditional {:.2} Hz ({bins:.2} bins apart)",
                        pi.freq_hz, pt.freq_hz
                    ),
                    bins,
                    bins <= *tolerance_bins,
                    (bins - tolerance_bins) / tolerance_bins,
                )
            }
            Check::PhaseDifference { min_degrees } => {
                let f = pi.freq_hz;
                let d = (phase_at(imp, f) - phase_at(trad, f)).to_degrees();
                let d = (d + 180.0).rem_euclid(360.0) - 180.0;
                Outcome::new(
                    format!("phase of Y at {f:.2} Hz differs by {d:.4}°"),
                    d,
                    d.abs() >= *min_degrees,
                    (min_degrees / d.abs()).ln(),
                )
            }
            Check::AmplitudeDifference { min_relative } => {
                let r = (pi.amplitude - pt.amplitude).abs() / pt.amplitude;
                Outcome::new(
                    format!(
                        "dominant line {:.4} µm (improved) vs {:.4} µm (traditional): {}",
                        pi.amplitude * 1e6,
                        pt.amplitude * 1e6,
                        pct(r)
                    ),
                    r,
                    r >= *min_relative,
                    (min_relative / r).ln(),
                )
            }
            _ => Outcome::unmeasurable(format!("{} needs a compare run", self.name())),
        }
    }

    fn judge_sweep(&self, s: &SweepResult, readings: Readings) -> Outcome {
        let unit = s.spec.parameter.unit();
        match self {
            Check::FirstDeparture {
                direction,
                from_classes,
                target,
                tolerance,
            } => {
                let seq = Sequence::new(s, *direction, readings.regime);
                let first = seq.first(|c| !from_classes.contains(&c));
                boundary(&seq, first, *target, *tolerance, unit, "first departure")
            }
            Check::FirstClass {
                direction,
                classes,
                target,
                tolerance,
            } => {
                let seq = Sequence::new(s, *direction, readings.regime);
                let first = seq.first(|c| classes.contains(&c));
                boundary(&seq, first, *target, *tolerance, unit, "first")
            }
            Check::Fraction {
                direction,
                from,
                to,
                classes,
                min_fraction,
            } => {
                let seq = Sequence::new(s, *direction, readings.regime);
                let inside: Vec<Class> = seq.classes_in(*from, *to);
                if inside.is_empty() {
                    return Outcome::unmeasurable(format!("no value in {from}-{to} {unit}"));
                }
                let hits = inside.iter().filter(|c| classes.contains(c)).count();
                let frac = hits as f64 / inside.len() as f64;
                let mut o = Outcome::new(
                    format!(
                        "{hits} of {} values in {from}-{to} {unit}: {}",
                        inside.len(),
                        seq.census(*from, *to)
                    ),
                    frac,
                    frac >= *min_fraction,
                    (min_fraction - frac) / min_fraction,
                );
                o.strict = seq.strict_census(*from, *to);
                o
            }
            Check::Hysteresis { min_values } => {
                let up = Sequence::new(s, Way::Up, readings.regime);
                let down = Sequence::new(s, Way::Down, readings.regime);
                let differing: Vec<f64> = up
                    .values
                    .iter()
                    .zip(&up.classes)
                    .filter(|(v, c)| down.class_at(**v).is_some_and(|d| d.stable() != c.stable()))
                    .map(|(v, _)| *v)
                    .collect();
                let n = differing.len();
                let shown: Vec<String> = differing.iter().take(6).map(|v| v.to_string()).collect();
                Outcome::new(
                    format!(
                        "up and down differ at {n} values{}{}",
                        if n > 0 { ": " } else { "" },
                        shown.join(", ") + if n > 6 { ", …" } else { "" }
                    ),
                    n as f64,
                    n >= *min_values,
                    (*min_values as f64 - n as f64) / *min_values as f64,
                )
            }
            Check::ResponseRatio {
                direction,
                band,
                reference,
                min_ratio,
            } => {
                let seq = Sequence::new(s, *direction, readings.regime);
                let (b, r) = (seq.mean_ptp(*band), seq.mean_ptp(*reference));
                let ratio = b / r;
                Outcome::new(
                    format!(
                        "mean peak-to-peak Y {:.3} µm in {}-{} {unit} vs {:.3} µm in {}-{}: {ratio:.2} x",
                        b * 1e6,
                        band[0],
                        band[1],
                        r * 1e6,
                        reference[0],
                        reference[1]
                    ),
                    ratio,
                    ratio >= *min_ratio,
                    (min_ratio / ratio).ln(),
                )
            }
            Check::StableWindows {
                direction,
                min_windows,
                max_stable_fraction,
            } => {
                let seq = Sequence::new(s, *direction, readings.regime);
                let stable: Vec<bool> = seq.classes.iter().map(|c| c.stable()).collect();
                let windows = stable
                    .iter()
                    .enumerate()
                    .filter(|(i, st)| **st && (*i == 0 || !stable[i - 1]))
                    .count();
                let frac =
                    stable.iter().filter(|s| **s).count() as f64 / stable.len().max(1) as f64;
                let short =
                    (*min_windows as f64 - windows as f64).max(0.0) / (*min_windows).max(1) as f64;
                let over = (frac - max_stable_fraction).max(0.0) / max_stable_fraction.max(1e-9);
                Outcome::new(
                    format!(
                        "{windows} stable windows, {} of the values stable",
                        pct(frac)
                    ),
                    frac,
                    windows >= *min_windows && frac <= *max_stable_fraction,
                    short + over,
                )
            }
            _ => Outcome::unmeasurable(format!("{} needs a sweep run", self.name())),
        }
    }
}

/// `x` as a percentage with sensible digits.
fn pct(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    let p = 100.0 * x;
    if p >= 10.0 {
        format!("{p:.0} %")
    } else {
        format!("{p:.1} %")
    }
}

/// `70.0 Hz (f_vc)` for peak `i`.
fn describe_peak(p: &SteadyRun, i: usize) -> String {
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

/// Phase of the steady Y at frequency `f`, rad: the argument of its Fourier
/// coefficient over the steady window (a whole number of forcing periods, so a line
/// of the forcing sits on it exactly).
fn phase_at(p: &SteadyRun, f: f64) -> f64 {
    let y = p.steady.y();
    let mean = y.iter().sum::<f64>() / y.len().max(1) as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (t, v) in p.steady.t.iter().zip(&y) {
        let (s, c) = (2.0 * std::f64::consts::PI * f * t).sin_cos();
        re += (v - mean) * c;
        im -= (v - mean) * s;
    }
    im.atan2(re)
}

fn line_grows(line: Line, runs: &[&SteadyRun]) -> Outcome {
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

/// The regime of a point against the wanted classes, with a continuous distance (see
/// the module docs).
fn class_outcome(p: &SteadyRun, classes: &[Class]) -> Outcome {
    let class = Class::of(p.regime);
    let residual = periodicity_residual(p);
    let forcing_hz = 1.0 / forcing_period(p);
    let per_period = p.lyapunov / forcing_hz;
    let distance = classes
        .iter()
        .map(|want| match (want, class) {
            (w, c) if *w == c => 0.0,
            (Class::Equilibrium | Class::Periodic, _) => residual.ln().max(0.0),
            (Class::Chaotic, _) => (LYAPUNOV_CHAOS_PER_PERIOD - per_period).max(0.0),
            (Class::QuasiPeriodic, Class::Chaotic) => {
                (per_period - LYAPUNOV_CHAOS_PER_PERIOD).max(0.0)
            }
            (Class::QuasiPeriodic, _) => (1.0 / residual).ln().max(0.0),
        })
        .fold(f64::INFINITY, f64::min);
    let wanted: Vec<&str> = classes.iter().map(|c| c.name()).collect();
    Outcome::new(
        format!(
            "{} (λ = {:.1} 1/s = {per_period:.3} per forcing period; section spread {residual:.3} of the clustering tolerance); wanted {}",
            p.regime,
            p.lyapunov,
            wanted.join(" or ")
        ),
        per_period,
        classes.contains(&class),
        distance,
    )
}

/// How far a point's forcing-period section is from repeating: the smallest, over
/// periods k up to [`MAX_PERIOD`], of the widest spread of one phase's points over the
/// clustering tolerance. At most 1 exactly when the classifier finds a period.
fn periodicity_residual(p: &SteadyRun) -> f64 {
    let section = forcing_section_y(p);
    let tol = cluster_tolerance(p.y_max - p.y_min);
    (1..=MAX_PERIOD)
        .take_while(|k| section.len() >= 2 * k)
        .map(|k| {
            (0..k)
                .map(|r| {
                    let (lo, hi) = section[r..]
                        .iter()
                        .step_by(k)
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                            (lo.min(*y), hi.max(*y))
                        });
                    hi - lo
                })
                .fold(0.0, f64::max)
                / tol
        })
        .fold(f64::INFINITY, f64::min)
}

/// One direction of a sweep in sweep order, each value with its class under the
/// reading.
struct Sequence<'a> {
    values: Vec<f64>,
    classes: Vec<Class>,
    points: Vec<&'a PointResult>,
    reading: RegimeReading,
}

impl<'a> Sequence<'a> {
    fn new(s: &'a SweepResult, way: Way, reading: RegimeReading) -> Sequence<'a> {
        let points: Vec<&PointResult> = s
            .points
            .iter()
            .filter(|p| p.direction == way.direction())
            .collect();
        let (lo, hi) = points
            .iter()
            .flat_map(|p| p.section_y.iter())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                (lo.min(*y), hi.max(*y))
            });
        let plot_range = hi - lo;
        let classes = points
            .iter()
            .map(|p| match reading {
                RegimeReading::Strict => Class::of(p.regime),
                RegimeReading::Visual => visual_class(p, plot_range),
            })
            .collect();
        Sequence {
            values: points.iter().map(|p| p.value).collect(),
            classes,
            points,
            reading,
        }
    }

    /// The first value (in sweep order) whose class satisfies `pred`.
    fn first(&self, pred: impl Fn(Class) -> bool) -> Option<f64> {
        self.values
            .iter()
            .zip(&self.classes)
            .find(|(_, c)| pred(**c))
            .map(|(v, _)| *v)
    }

    fn class_at(&self, value: f64) -> Option<Class> {
        self.values
            .iter()
            .position(|v| *v == value)
            .map(|i| self.classes[i])
    }

    fn indices_in(&self, from: f64, to: f64) -> Vec<usize> {
        (0..self.values.len())
            .filter(|&i| self.values[i] >= from && self.values[i] <= to)
            .collect()
    }

    fn classes_in(&self, from: f64, to: f64) -> Vec<Class> {
        self.indices_in(from, to)
            .into_iter()
            .map(|i| self.classes[i])
            .collect()
    }

    /// `12 periodic, 3 quasi-periodic` over the values in `[from, to]`.
    fn census(&self, from: f64, to: f64) -> String {
        census(&self.classes_in(from, to))
    }

    /// The strict classes' census, where the reading was not strict.
    fn strict_census(&self, from: f64, to: f64) -> Option<String> {
        (self.reading != RegimeReading::Strict).then(|| {
            census(
                &self
                    .indices_in(from, to)
                    .into_iter()
                    .map(|i| Class::of(self.points[i].regime))
                    .collect::<Vec<_>>(),
            )
        })
    }

    fn mean_ptp(&self, range: [f64; 2]) -> f64 {
        let idx = self.indices_in(range[0], range[1]);
        idx.iter()
            .map(|&i| self.points[i].y_max - self.points[i].y_min)
            .sum::<f64>()
            / idx.len() as f64
    }
}

fn census(classes: &[Class]) -> String {
    let order = [
        Class::Equilibrium,
        Class::Periodic,
        Class::QuasiPeriodic,
        Class::Chaotic,
    ];
    let parts: Vec<String> = order
        .iter()
        .filter_map(|c| {
            let n = classes.iter().filter(|x| *x == c).count();
            (n > 0).then(|| format!("{n} {}", c.name()))
        })
        .collect();
    if parts.is_empty() {
        "none".into()
    } else {
        parts.join(", ")
    }
}

/// What the bifurcation diagram shows at one value (see [`super::RegimeReading`]).
fn visual_class(p: &PointResult, plot_range: f64) -> Class {
    match Class::of(p.regime) {
        c @ (Class::Equilibrium | Class::Chaotic) => c,
        _ => {
            let (lo, hi) = p
                .section_y
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                    (lo.min(*y), hi.max(*y))
                });
            if hi - lo <= VISUAL_LINE_FRACTION * plot_range {
                Class::Periodic
            } else {
                Class::QuasiPeriodic
            }
        }
    }
}

/// A sweep boundary against its target: the measured value, or the end of the sweep
/// when the class never comes.
fn boundary(
    seq: &Sequence,
    first: Option<f64>,
    target: f64,
    tolerance: f64,
    unit: &str,
    what: &str,
) -> Outcome {
    let (value, text) = match first {
        Some(v) => (v, format!("{what} at {v} {unit}")),
        None => {
            let end = seq.values.last().copied().unwrap_or(f64::NAN);
            (end, format!("none up to {end} {unit}"))
        }
    };
    let off = (value - target).abs();
    let mut o = Outcome::new(
        format!("{text} (paper {target} ± {tolerance})"),
        value,
        first.is_some() && off <= tolerance,
        if first.is_some() {
            (off - tolerance) / tolerance
        } else {
            off / tolerance
        },
    );
    if seq.reading != RegimeReading::Strict {
        o.strict = Some(format!("regime reading {}", seq.reading.name()));
    }
    o
}

/// The forcing period of a point's run, s (see [`crate::analysis::poincare`]).
fn forcing_period(p: &SteadyRun) -> f64 {
    if !(p.f_r > 0.0) {
        return crate::analysis::steady::STATIC_SECTION_S;
    }
    match crate::analysis::poincare::rational_bn(p.f_vc / p.f_r) {
        Some((_, q)) => f64::from(q) / p.f_r,
        None => 1.0 / p.f_r,
    }
}

/// Y of a point's section thinned to the forcing period (every m-th VC-section point
/// when the forcing period is m section periods).
fn forcing_section_y(p: &SteadyRun) -> Vec<f64> {
    let ratio = forcing_period(p) / p.section_period_s;
    let m = ratio.round();
    let step = if m >= 1.0 && (ratio - m).abs() < 1e-6 {
        m as usize
    } else {
        1
    };
    p.section.iter().step_by(step).map(|s| s[1]).collect()
}
