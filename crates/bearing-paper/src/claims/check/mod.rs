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
use super::{Readings, RegimeReading, MAX_DISTANCE};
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
/// `quasi-periodic`, which is the visual reading's band (not a few dots in the
/// bifurcation diagram, not chaotic; [`sweep::visual_class`]); the visual reading
/// gives `equilibrium`, `periodic` (a few dots), `quasi-periodic`, `chaotic` and
/// `escape`. A claim of the paper's "quasi-periodic" lists both `torus` (strict) and
/// `quasi-periodic` (visual), so that it means in each reading what that reading can
/// tell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Class {
    /// At rest ([`Regime::Equilibrium`]).
    Equilibrium,
    /// A periodic orbit ([`Regime::Periodic`]), whatever its period.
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
    /// Chaotic ([`Regime::Chaotic`]).
    Chaotic,
    /// The rotor left the bearing ([`Regime::Escape`]); no claim of the paper wants it.
    Escape,
}

impl Class {
    /// A regime's class in the strict reading.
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

    /// The class's name as the claims file and the report write it.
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
    /// Increasing values.
    Up,
    /// Decreasing values.
    Down,
}

impl Way {
    /// The sweep direction this is.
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
    StrongestLine {
        /// The line.
        line: Line,
    },
    /// The spectrum's strongest line is not `line`.
    NotStrongestLine {
        /// The line.
        line: Line,
    },
    /// Every line reaches `min_relative` of the strongest.
    LinesPresent {
        /// The lines.
        lines: Vec<Line>,
        /// The least amplitude of each, as a fraction of the strongest line's.
        min_relative: f64,
    },
    /// The line stays below `max_relative` of the strongest.
    LineAbsent {
        /// The line.
        line: Line,
        /// The amplitude it must stay below, as a fraction of the strongest line's.
        max_relative: f64,
    },
    /// The line's relative amplitude grows strictly along `runs` (point runs).
    LineGrows {
        /// The line.
        line: Line,
        /// The point runs, in the order of growth.
        runs: Vec<String>,
    },
    /// The summed relative amplitude of the combination lines (`a f_vc + b f_r`, a
    /// and b both non-zero, among the spectrum's peaks) grows strictly along `runs`.
    CombinationsGrow {
        /// The point runs, in the order of growth.
        runs: Vec<String>,
    },
    /// The line's lead over the strongest other line (their amplitude ratio) falls
    /// strictly along `runs`.
    DominanceFalls {
        /// The line.
        line: Line,
        /// The point runs, in the order of the fall.
        runs: Vec<String>,
    },
    /// The strongest line is a combination `a f_vc + b f_r` with `a, b` both non-zero.
    StrongestIsCombination {},
    /// The strongest peak lies below the frequency of `line`.
    StrongestBelow {
        /// The line.
        line: Line,
    },
    /// Every peak reaching `min_relative` of the strongest is a whole multiple of
    /// `line`.
    OnlyMultiples {
        /// The fundamental.
        line: Line,
        /// The peaks counted: those reaching this fraction of the strongest.
        min_relative: f64,
    },
    /// A peak reaching `min_relative` of the strongest sits at a fraction `k / q` of
    /// f_r below f_r (`1 <= k < q <= max_denominator`): a subharmonic, the paper's
    /// "frequency division".
    FractionalLine {
        /// The largest denominator `q`.
        max_denominator: u32,
        /// The peaks counted: those reaching this fraction of the strongest.
        min_relative: f64,
    },
    /// A point's regime is one of `classes`.
    Class {
        /// The classes allowed.
        classes: Vec<Class>,
    },
    /// The first value of a sweep direction whose class is not in `from_classes` lies
    /// within `tolerance` of `target`.
    FirstDeparture {
        /// The sweep direction read.
        direction: Way,
        /// The classes the sweep starts in.
        from_classes: Vec<Class>,
        /// The expected value, in the swept parameter's units.
        target: f64,
        /// The largest distance from `target` that holds, in the same units.
        tolerance: f64,
    },
    /// The first value whose class is in `classes`, and stays so for `sustain` (in
    /// the parameter's units; 0: the first such value), lies within `tolerance` of
    /// `target`.
    FirstClass {
        /// The sweep direction read.
        direction: Way,
        /// The classes looked for.
        classes: Vec<Class>,
        /// The expected value, in the swept parameter's units.
        target: f64,
        /// The largest distance from `target` that holds, in the same units.
        tolerance: f64,
        /// How long the class must last, in the swept parameter's units.
        #[serde(default)]
        sustain: f64,
    },
    /// Of the values in `[from, to]`, at least `min_fraction` have a class in `classes`.
    Fraction {
        /// The sweep direction read.
        direction: Way,
        /// The first value counted, in the swept parameter's units.
        from: f64,
        /// The last value counted, in the same units.
        to: f64,
        /// The classes counted.
        classes: Vec<Class>,
        /// The least fraction of the values that must have them.
        min_fraction: f64,
    },
    /// Between `min_jumps` and `max_jumps` (when given) jumps among the values in
    /// `[from, to]`: neighbouring values, neither chaotic, escaped nor at rest, whose
    /// peak-to-peak Y differ by a factor `min_ratio` and by `min_step` of the
    /// direction's largest peak-to-peak Y.
    Jumps {
        /// The sweep direction read.
        direction: Way,
        /// The first value counted, in the swept parameter's units.
        from: f64,
        /// The last value counted, in the same units.
        to: f64,
        /// The fewest jumps that hold.
        min_jumps: usize,
        /// The most jumps that hold, when given.
        #[serde(default)]
        max_jumps: Option<usize>,
        /// The least ratio of the two peak-to-peak Y of a jump.
        min_ratio: f64,
        /// The least change of a jump, as a fraction of the direction's largest
        /// peak-to-peak Y.
        min_step: f64,
    },
    /// The section's spread at some value of `band` departs from the median spread
    /// of the values of `reference` outside the band by `min_deviation` of it.
    LocalFluctuation {
        /// The sweep direction read.
        direction: Way,
        /// The values looked in, `[from, to]`, in the swept parameter's units.
        band: [f64; 2],
        /// The values the median spread is taken over (outside `band`), `[from, to]`.
        reference: [f64; 2],
        /// The least departure from the median spread, as a fraction of it.
        min_deviation: f64,
    },
    /// Mean peak-to-peak Y over `band` is `min_ratio` times that over `reference`.
    ResponseRatio {
        /// The sweep direction read.
        direction: Way,
        /// The values of the response, `[from, to]`, in the swept parameter's units.
        band: [f64; 2],
        /// The values it is compared with, `[from, to]`.
        reference: [f64; 2],
        /// The least ratio of the two means.
        min_ratio: f64,
    },
    /// At least `min_windows` runs of stable values, and at most
    /// `max_stable_fraction` of the values stable.
    /// Only values from `from` on count, when it is given.
    StableWindows {
        /// The sweep direction read.
        direction: Way,
        /// The first value counted, in the swept parameter's units, when given.
        #[serde(default)]
        from: Option<f64>,
        /// The fewest runs of stable values.
        min_windows: usize,
        /// The largest fraction of the values that may be stable.
        max_stable_fraction: f64,
    },
    /// Both models' strongest lines within `tolerance_bins` bins.
    SameDominant {
        /// The largest distance between the two lines, in spectrum bins.
        tolerance_bins: f64,
    },
    /// The phase of Y at the dominant line differs by `min_degrees` at least.
    PhaseDifference {
        /// The least phase difference, degrees.
        min_degrees: f64,
    },
    /// The dominant line's amplitudes differ by `min_relative` at least, and by
    /// `max_relative` at most when it is given.
    AmplitudeDifference {
        /// The least difference, as a fraction of the traditional model's amplitude.
        min_relative: f64,
        /// The largest difference, as the same fraction, when given.
        #[serde(default)]
        max_relative: Option<f64>,
    },
}

/// The least distance of a claim that fails.
pub const MIN_MISS: f64 = 0.01;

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
    /// Whether the claim holds.
    pub pass: bool,
    /// 0 when the claim holds; see the module docs.
    pub distance: f64,
}

impl Outcome {
    /// An outcome with its distance clamped to `MIN_MISS..=MAX_DISTANCE` (0 when it
    /// passes, [`MAX_DISTANCE`] when the miss is not a finite number): a claim that
    /// fails never counts as one that holds, even where its measure sits right at the
    /// boundary (a torus whose section repeats within the clustering tolerance).
    pub fn new(measured: String, value: f64, pass: bool, distance: f64) -> Outcome {
        let distance = if pass {
            0.0
        } else if distance.is_finite() {
            distance.clamp(MIN_MISS, MAX_DISTANCE)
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

    /// The outcome of a claim that could not be measured: it fails at
    /// [`MAX_DISTANCE`], its value NaN, `why` its measurement.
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
            Check::CombinationsGrow { .. } => "combinations_grow",
            Check::DominanceFalls { .. } => "dominance_falls",
            Check::StrongestIsCombination {} => "strongest_is_combination",
            Check::StrongestBelow { .. } => "strongest_below",
            Check::OnlyMultiples { .. } => "only_multiples",
            Check::FractionalLine { .. } => "fractional_line",
            Check::Class { .. } => "class",
            Check::FirstDeparture { .. } => "first_departure",
            Check::FirstClass { .. } => "first_class",
            Check::Fraction { .. } => "fraction",
            Check::Jumps { .. } => "jumps",
            Check::LocalFluctuation { .. } => "local_fluctuation",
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
            | Check::CombinationsGrow { .. }
            | Check::DominanceFalls { .. }
            | Check::StrongestIsCombination {}
            | Check::StrongestBelow { .. }
            | Check::OnlyMultiples { .. }
            | Check::FractionalLine { .. }
            | Check::Class { .. } => RunKind::Point,
            Check::SameDominant { .. }
            | Check::PhaseDifference { .. }
            | Check::AmplitudeDifference { .. } => RunKind::Compare,
            _ => RunKind::Sweep,
        }
    }

    /// The regime reading its verdict uses under `readings` (see [`Judged`]).
    ///
    /// [`Judged`]: crate::claims::Judged
    pub fn regime_reading(&self, readings: Readings) -> Option<RegimeReading> {
        match self {
            Check::Class { .. } => Some(RegimeReading::Strict),
            Check::FirstDeparture { .. }
            | Check::FirstClass { .. }
            | Check::Fraction { .. }
            | Check::Jumps { .. }
            | Check::StableWindows { .. } => Some(readings.regime),
            _ => None,
        }
    }

    /// The runs the check reads: its claim's run, or its own list.
    pub fn runs<'a>(&'a self, run: &'a str) -> Vec<&'a str> {
        match self {
            Check::LineGrows { runs, .. }
            | Check::CombinationsGrow { runs }
            | Check::DominanceFalls { runs, .. } => runs.iter().map(String::as_str).collect(),
            _ => vec![run],
        }
    }

    /// Targets and tolerances that make sense, as a message naming the key.
    /// # Errors
    ///
    /// A target or tolerance out of its range, as a message naming its key.
    ///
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
            Check::LineGrows { runs, .. }
            | Check::CombinationsGrow { runs }
            | Check::DominanceFalls { runs, .. }
                if runs.len() < 2 =>
            {
                Err("`runs` needs at least two runs".into())
            }
            Check::OnlyMultiples { min_relative, .. } => fraction("min_relative", *min_relative),
            Check::FractionalLine {
                max_denominator,
                min_relative,
            } => {
                if *max_denominator < 2 {
                    return Err(format!(
                        "`max_denominator` = {max_denominator}: must be at least 2"
                    ));
                }
                fraction("min_relative", *min_relative)
            }
            Check::Class { classes } => nonempty("classes", classes.len()),
            Check::FirstDeparture {
                from_classes: classes,
                tolerance,
                ..
            } => {
                nonempty("classes", classes.len())?;
                positive("tolerance", *tolerance)
            }
            Check::FirstClass {
                classes,
                tolerance,
                sustain,
                ..
            } => {
                nonempty("classes", classes.len())?;
                positive("tolerance", *tolerance)?;
                if sustain.is_finite() && *sustain >= 0.0 {
                    Ok(())
                } else {
                    Err(format!(
                        "`sustain` = {sustain}: must be a finite number >= 0"
                    ))
                }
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
            Check::Jumps {
                from,
                to,
                min_jumps,
                max_jumps,
                min_ratio,
                min_step,
                ..
            } => {
                ordered("from", "to", *from, *to)?;
                if let Some(max) = max_jumps {
                    if max < min_jumps {
                        return Err(format!(
                            "`max_jumps` = {max} must not be below `min_jumps` = {min_jumps}"
                        ));
                    }
                }
                positive("min_ratio", *min_ratio - 1.0)
                    .map_err(|_| format!("`min_ratio` = {min_ratio}: must be above 1"))?;
                fraction("min_step", *min_step)
            }
            Check::LocalFluctuation {
                band,
                reference,
                min_deviation,
                ..
            } => {
                ordered("band[0]", "band[1]", band[0], band[1])?;
                ordered("reference[0]", "reference[1]", reference[0], reference[1])?;
                positive("min_deviation", *min_deviation)
            }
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
                min_windows,
                max_stable_fraction,
                ..
            } => {
                nonempty("min_windows", *min_windows)?;
                fraction("max_stable_fraction", *max_stable_fraction)
            }
            Check::SameDominant { tolerance_bins } => positive("tolerance_bins", *tolerance_bins),
            Check::PhaseDifference { min_degrees } => positive("min_degrees", *min_degrees),
            Check::AmplitudeDifference {
                min_relative,
                max_relative,
            } => {
                positive("min_relative", *min_relative)?;
                match max_relative {
                    Some(max) if max.is_nan() || max <= min_relative => Err(format!(
                        "`max_relative` = {max} must be above `min_relative` = {min_relative}"
                    )),
                    _ => Ok(()),
                }
            }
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
        if let Check::LineGrows { runs, .. }
        | Check::CombinationsGrow { runs }
        | Check::DominanceFalls { runs, .. } = self
        {
            return spectral::judge_points(self, runs, outputs);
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
