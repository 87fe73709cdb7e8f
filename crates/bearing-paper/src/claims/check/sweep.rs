//! Statistics along a sweep: where a regime starts or ends, what fraction of a band
//! has a class, whether up and down differ, the mean response over a band, stable
//! windows.
//!
//! Each value of one sweep direction gets a class under the regime reading (see
//! [`crate::claims::RegimeReading`]): the strict class, or the visual one (one line in
//! the bifurcation diagram when its section points spread over less than
//! [`VISUAL_LINE_FRACTION`] of the diagram's Y range).
//!
//! Distances: a boundary off by `d` against a tolerance `tol` counts `(d - tol) / tol`
//! (and `d / tol` from the sweep's end when the class never comes); a fraction `f`
//! short of `min_fraction` counts `(min_fraction - f) / min_fraction`; `n` values of
//! `min_values` count `(min_values - n) / min_values`; a response ratio `r` short of
//! `min_ratio` counts `ln(min_ratio / r)`; stable windows add the shortfall in windows
//! (over `min_windows`) and the excess of the stable fraction (over its maximum).

use super::{pct, Check, Class, Outcome, Way};
use crate::claims::{RegimeReading, VISUAL_LINE_FRACTION};
use bearing_core::dynamics::sweep::{PointResult, SweepResult};

/// Judge a check that reads a sweep run.
pub fn judge_sweep(check: &Check, s: &SweepResult, reading: RegimeReading) -> Outcome {
    let unit = s.spec.parameter.unit();
    let seq = |way: Way| Sequence::new(s, way, reading);
    match check {
        Check::FirstDeparture {
            direction,
            from_classes,
            target,
            tolerance,
        } => {
            let seq = seq(*direction);
            let first = seq.first(|c| !from_classes.contains(&c));
            boundary(&seq, first, *target, *tolerance, unit, "first departure")
        }
        Check::FirstClass {
            direction,
            classes,
            target,
            tolerance,
        } => {
            let seq = seq(*direction);
            let first = seq.first(|c| classes.contains(&c));
            boundary(&seq, first, *target, *tolerance, unit, "first")
        }
        Check::Fraction {
            direction,
            from,
            to,
            classes,
            min_fraction,
        } => fraction(&seq(*direction), [*from, *to], classes, *min_fraction, unit),
        Check::Hysteresis { min_values } => hysteresis(&seq(Way::Up), &seq(Way::Down), *min_values),
        Check::ResponseRatio {
            direction,
            band,
            reference,
            min_ratio,
        } => response_ratio(&seq(*direction), *band, *reference, *min_ratio, unit),
        Check::StableWindows {
            direction,
            min_windows,
            max_stable_fraction,
        } => stable_windows(&seq(*direction), *min_windows, *max_stable_fraction),
        _ => Outcome::unmeasurable(format!("{} needs a sweep run", check.name())),
    }
}

/// Of the values in `range`, the fraction with a class in `classes`.
fn fraction(
    seq: &Sequence,
    range: [f64; 2],
    classes: &[Class],
    min_fraction: f64,
    unit: &str,
) -> Outcome {
    let [from, to] = range;
    let inside: Vec<Class> = seq.classes_in(from, to);
    if inside.is_empty() {
        return Outcome::unmeasurable(format!("no value in {from}-{to} {unit}"));
    }
    let hits = inside.iter().filter(|c| classes.contains(c)).count();
    let frac = hits as f64 / inside.len() as f64;
    let mut o = Outcome::new(
        format!(
            "{hits} of {} values in {from}-{to} {unit}: {}",
            inside.len(),
            seq.census(from, to)
        ),
        frac,
        frac >= min_fraction,
        (min_fraction - frac) / min_fraction,
    );
    o.strict = seq.strict_census(from, to);
    o
}

/// The values where the up and the down sweep settle on different kinds of regime
/// (stable vs unstable).
fn hysteresis(up: &Sequence, down: &Sequence, min_values: usize) -> Outcome {
    let differing: Vec<f64> = up
        .values
        .iter()
        .zip(&up.classes)
        .filter(|(v, c)| down.class_at(**v).is_some_and(|d| d.stable() != c.stable()))
        .map(|(v, _)| *v)
        .collect();
    let n = differing.len();
    let shown: Vec<String> = differing.iter().take(6).map(ToString::to_string).collect();
    Outcome::new(
        format!(
            "up and down differ at {n} values{}{}",
            if n > 0 { ": " } else { "" },
            shown.join(", ") + if n > 6 { ", …" } else { "" }
        ),
        n as f64,
        n >= min_values,
        (min_values as f64 - n as f64) / min_values as f64,
    )
}

/// Mean peak-to-peak Y over `band` against that over `reference`.
fn response_ratio(
    seq: &Sequence,
    band: [f64; 2],
    reference: [f64; 2],
    min_ratio: f64,
    unit: &str,
) -> Outcome {
    let (b, r) = (seq.mean_ptp(band), seq.mean_ptp(reference));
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
        ratio >= min_ratio,
        (min_ratio / ratio).ln(),
    )
}

/// Runs of consecutive stable values ("windows") and the stable fraction.
fn stable_windows(seq: &Sequence, min_windows: usize, max_stable_fraction: f64) -> Outcome {
    let stable: Vec<bool> = seq.classes.iter().map(|c| c.stable()).collect();
    let windows = stable
        .iter()
        .enumerate()
        .filter(|(i, st)| **st && (*i == 0 || !stable[i - 1]))
        .count();
    let frac = stable.iter().filter(|s| **s).count() as f64 / stable.len().max(1) as f64;
    let short = (min_windows as f64 - windows as f64).max(0.0) / min_windows.max(1) as f64;
    let over = (frac - max_stable_fraction).max(0.0) / max_stable_fraction.max(1e-9);
    Outcome::new(
        format!(
            "{windows} stable windows, {} of the values stable",
            pct(frac)
        ),
        frac,
        windows >= min_windows && frac <= max_stable_fraction,
        short + over,
    )
}

/// One direction of a sweep in sweep order, each value with its class under the
/// reading.
pub struct Sequence<'a> {
    pub values: Vec<f64>,
    pub classes: Vec<Class>,
    points: Vec<&'a PointResult>,
    reading: RegimeReading,
}

impl<'a> Sequence<'a> {
    pub fn new(s: &'a SweepResult, way: Way, reading: RegimeReading) -> Sequence<'a> {
        let points: Vec<&PointResult> = s
            .points
            .iter()
            .filter(|p| p.direction == way.direction())
            .collect();
        let (lo, hi) = span(points.iter().flat_map(|p| p.obs.section_y()));
        let plot_range = hi - lo;
        let classes = points
            .iter()
            .map(|p| match reading {
                RegimeReading::Strict => Class::of(p.obs.regime),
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
    pub fn first(&self, pred: impl Fn(Class) -> bool) -> Option<f64> {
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

    pub fn classes_in(&self, from: f64, to: f64) -> Vec<Class> {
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
                    .map(|i| Class::of(self.points[i].obs.regime))
                    .collect::<Vec<_>>(),
            )
        })
    }

    /// Mean peak-to-peak Y of the values in `range`, m (NaN when there are none).
    pub fn mean_ptp(&self, range: [f64; 2]) -> f64 {
        let idx = self.indices_in(range[0], range[1]);
        idx.iter()
            .map(|&i| self.points[i].obs.y_max - self.points[i].obs.y_min)
            .sum::<f64>()
            / idx.len() as f64
    }
}

/// Smallest and largest of `ys` (infinities when empty).
fn span(ys: impl Iterator<Item = f64>) -> (f64, f64) {
    ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    })
}

/// `3 periodic, 1 chaotic`, in the order of the classes; `none` when empty.
pub fn census(classes: &[Class]) -> String {
    let order = [
        Class::Equilibrium,
        Class::Periodic,
        Class::ForcedTwoFrequency,
        Class::Torus,
        Class::QuasiPeriodic,
        Class::Chaotic,
        Class::Escape,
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

/// What the bifurcation diagram shows at one value (see [`crate::claims::RegimeReading`]).
pub fn visual_class(p: &PointResult, plot_range: f64) -> Class {
    match Class::of(p.obs.regime) {
        c @ (Class::Equilibrium | Class::Chaotic | Class::Escape) => c,
        _ => {
            let (lo, hi) = span(p.obs.section_y());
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
