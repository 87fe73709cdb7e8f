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
//! Regime classes for points are the classifier's ([`bearing_core::dynamics::classify`]);
//! their distance is continuous too: a point that should be periodic and is not
//! counts `ln` of its periodicity residual (the spread of its forcing-period section
//! over the clustering tolerance, 1 at the boundary), one that should be chaotic counts
//! how far its Lyapunov exponent per forcing period falls short of the chaos
//! threshold.

//!
//! The statistics live by the kind of run they read: [`spectral`] (a point's
//! spectrum), [`regime`] (a point's class), [`compare`] (the two contact models at one
//! speed) and [`sweep`] (the classes and amplitudes along a sweep).

pub mod compare;
pub mod regime;
pub mod spectral;
pub mod sweep;

#[cfg(test)]
mod tests;

use super::runs::{RunKind, RunOutput};
use super::{Readings, MAX_DISTANCE};
use bearing_core::dynamics::classify::Regime;
use bearing_core::dynamics::sweep::Direction;
use bearing_core::signal::spectrum::Label;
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

/// A regime as the claims name it. The strict reading gives every class but
/// `quasi-periodic`, which is the visual reading's band (not one line in the
/// bifurcation diagram, not chaotic; [`sweep::visual_class`]); the visual reading
/// gives `equilibrium`, `periodic` (one line), `quasi-periodic`, `chaotic` and
/// `escape`. A claim of the paper's "quasi-periodic" lists both `torus` (strict) and
/// `quasi-periodic` (visual), so that it means in each reading what that reading can
/// tell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Class {
    Equilibrium,
    Periodic,
    /// The plain response to the two incommensurate forcings
    /// ([`Regime::ForcedTwoFrequency`]): what the paper, reading by eye with a
    /// rational `Bn` in mind, calls periodic.
    ForcedTwoFrequency,
    /// A torus of the rotor's own ([`Regime::Torus`]): the paper's quasi-periodic
    /// motion in the strict reading.
    Torus,
    /// The visual reading's band (see above); never a strict class.
    QuasiPeriodic,
    Chaotic,
    /// The rotor left the bearing ([`Regime::Escape`]); no claim of the paper wants it.
    Escape,
}

impl Class {
    pub fn of(r: Regime) -> Class {
        match r {
            Regime::Equilibrium => Class::Equilibrium,
            Regime::Periodic { .. } => Class::Periodic,
            Regime::ForcedTwoFrequency => Class::ForcedTwoFrequency,
            Regime::Torus => Class::Torus,
            Regime::Chaotic => Class::Chaotic,
            Regime::Escape => Class::Escape,
        }
    }

    /// At rest, periodic or the forced response ([`Regime::is_stable`]).
    pub fn stable(self) -> bool {
        matches!(
            self,
            Class::Equilibrium | Class::Periodic | Class::ForcedTwoFrequency
        )
    }

    pub fn name(self) -> &'static str {
        match self {
            Class::Equilibrium => "equilibrium",
            Class::Periodic => "periodic",
            Class::ForcedTwoFrequency => "forced two-frequency",
            Class::Torus => "torus",
            Class::QuasiPeriodic => "quasi-periodic (visual)",
            Class::Chaotic => "chaotic",
            Class::Escape => "escape",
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
    pub fn direction(self) -> Direction {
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
    /// An outcome with its distance clamped to `0..=MAX_DISTANCE` (0 when it passes,
    /// [`MAX_DISTANCE`] when the miss is not a finite number).
    pub fn new(measured: String, value: f64, pass: bool, distance: f64) -> Outcome {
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

    pub fn unmeasurable(why: String) -> Outcome {
        Outcome::new(why, f64::NAN, false, MAX_DISTANCE)
    }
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
        match self {
            Check::LinesPresent {
                lines,
                min_relative,
            } => {
                nonempty("lines", lines.len())?;
                fraction("min_relative", *min_relative)
            }
            Check::LineAbsent { max_relative, .. } => fraction("max_relative", *max_relative),
            Check::LineGrows { runs, .. } if runs.len() < 2 => {
                Err("`runs` needs at least two runs".into())
            }
            Check::Class { classes } => nonempty("classes", classes.len()),
            Check::FirstDeparture {
                from_classes: classes,
                tolerance,
                ..
            }
            | Check::FirstClass {
                classes, tolerance, ..
            } => {
                nonempty("classes", classes.len())?;
                positive("tolerance", *tolerance)
            }
            Check::Fraction {
                from,
                to,
                classes,
                min_fraction,
                ..
            } => {
                ordered("from", "to", *from, *to)?;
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
                ordered("band[0]", "band[1]", band[0], band[1])?;
                ordered("reference[0]", "reference[1]", reference[0], reference[1])?;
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
        if let Check::LineGrows { line, runs } = self {
            return spectral::line_grows_in(*line, runs, outputs);
        }
        match outputs.get(run) {
            Some(RunOutput::Point(p)) => spectral::judge_point(self, p),
            Some(RunOutput::Compare {
                improved,
                traditional,
            }) => compare::judge_compare(self, improved, traditional),
            Some(RunOutput::Sweep(s)) => sweep::judge_sweep(self, s, readings.regime),
            None => Outcome::unmeasurable(format!("run `{run}` was not made")),
        }
    }
}

fn positive(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("`{name}` = {v}: must be a finite number > 0"))
    }
}

fn fraction(name: &str, v: f64) -> Result<(), String> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(format!("`{name}` = {v}: must lie in 0..=1"))
    }
}

fn nonempty(name: &str, n: usize) -> Result<(), String> {
    if n > 0 {
        Ok(())
    } else {
        Err(format!("`{name}` is empty"))
    }
}

/// `lo <= hi`, both numbers.
fn ordered(lo_name: &str, hi_name: &str, lo: f64, hi: f64) -> Result<(), String> {
    if lo <= hi {
        Ok(())
    } else {
        Err(format!(
            "`{lo_name}` = {lo} must be a number not above `{hi_name}` = {hi}"
        ))
    }
}

/// `x` as a percentage with sensible digits.
pub(crate) fn pct(x: f64) -> String {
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
