//! Statistics along a sweep: where a regime starts (or starts to last), what
//! fraction of a band has a class, jumps of the response between neighbouring
//! values, a local fluctuation, the mean response over a band, stable windows.
//!
//! Each value of one sweep direction gets a class under the regime reading (see
//! [`crate::claims::RegimeReading`]): the strict class, or the visual one (one line in
//! the bifurcation diagram when its section points gather in at most
//! [`VISUAL_MAX_DOTS`] dots, each narrower than [`VISUAL_LINE_FRACTION`] of the
//! diagram's Y range).
//!
//! Distances: a boundary off by `d` against a tolerance `tol` counts `(d - tol) / tol`
//! (and `d / tol` from the sweep's end when the class never comes); a fraction `f`
//! short of `min_fraction` counts `(min_fraction - f) / min_fraction`; `n` jumps
//! against `min_jumps` count `(min_jumps - n) / min_jumps`, above `max_jumps`
//! `(n - max_jumps) / max_jumps`; a fluctuation `d` short of `min_deviation` counts
//! `ln(min_deviation / d)`; a response ratio `r` short of
//! `min_ratio` counts `ln(min_ratio / r)`; stable windows add the shortfall in windows
//! (over `min_windows`) and the excess of the stable fraction (over its maximum).

use super::{pct, Check, Class, Outcome, Way};
use crate::claims::{RegimeReading, VISUAL_LINE_FRACTION, VISUAL_MAX_DOTS};
use bearing_core::dynamics::sweep::{PointResult, SweepResult};

/// Judge a check that reads a sweep run.
pub(crate) fn judge_sweep(check: &Check, s: &SweepResult, reading: RegimeReading) -> Outcome {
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
            boundary(&seq, first, *target, *tolerance, unit, "first departure at")
        }
        Check::FirstClass {
            direction,
            classes,
            target,
            tolerance,
            sustain,
        } => {
            let seq = seq(*direction);
            let first = seq.first_sustained(|c| classes.contains(&c), *sustain);
            let what = if *sustain > 0.0 {
                format!("first lasting {sustain} {unit} from")
            } else {
                "first at".to_string()
            };
            boundary(&seq, first, *target, *tolerance, unit, &what)
        }
        Check::Fraction {
            direction,
            from,
            to,
            classes,
            min_fraction,
        } => fraction(&seq(*direction), [*from, *to], classes, *min_fraction, unit),
        Check::Jumps {
            direction,
            from,
            to,
            min_jumps,
            max_jumps,
            min_ratio,
            min_step,
        } => jumps(
            &seq(*direction),
            [*from, *to],
            (*min_jumps, *max_jumps),
            *min_ratio,
            *min_step,
            unit,
        ),
        Check::LocalFluctuation {
            direction,
            band,
            reference,
            min_deviation,
        } => local_fluctuation(&seq(*direction), *band, *reference, *min_deviation, unit),
        Check::ResponseRatio {
            direction,
            band,
            reference,
            min_ratio,
        } => response_ratio(&seq(*direction), *band, *reference, *min_ratio, unit),
        Check::StableWindows {
            direction,
            from,
            min_windows,
            max_stable_fraction,
        } => stable_windows(
            &seq(*direction),
            from.unwrap_or(f64::NEG_INFINITY),
            *min_windows,
            *max_stable_fraction,
        ),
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

/// Jumps among the values in `range` (see [`Check::Jumps`]).
fn jumps(
    seq: &Sequence,
    range: [f64; 2],
    (min_jumps, max_jumps): (usize, Option<usize>),
    min_ratio: f64,
    min_step: f64,
    unit: &str,
) -> Outcome {
    let idx = seq.indices_in(range[0], range[1]);
    let ptp = |i: usize| seq.points[i].obs.y_max - seq.points[i].obs.y_min;
    let largest = (0..seq.values.len()).map(ptp).fold(0.0, f64::max);
    // At rest (0 rpm, no forcing) the response is no branch to jump from.
    let regular = |i: usize| {
        !matches!(
            seq.classes[i],
            Class::Chaotic | Class::Escape | Class::Equilibrium
        )
    };
    let found: Vec<(f64, f64)> = idx
        .windows(2)
        .filter(|w| w[1] == w[0] + 1 && regular(w[0]) && regular(w[1]))
        .filter(|w| {
            let (a, b) = (ptp(w[0]), ptp(w[1]));
            a.max(b) >= min_ratio * a.min(b) && (a - b).abs() >= min_step * largest
        })
        .map(|w| (seq.values[w[0]], seq.values[w[1]]))
        .collect();
    let n = found.len();
    let shown: Vec<String> = found
        .iter()
        .take(6)
        .map(|(a, b)| format!("{a}-{b}"))
        .collect();
    let short = (min_jumps as f64 - n as f64).max(0.0) / min_jumps.max(1) as f64;
    let over = max_jumps.map_or(0.0, |m| (n as f64 - m as f64).max(0.0) / m.max(1) as f64);
    Outcome::new(
        format!(
            "{n} jumps in {}-{} {unit}{}{}",
            range[0],
            range[1],
            if n > 0 { ": " } else { "" },
            shown.join(", ") + if n > 6 { ", …" } else { "" }
        ),
        n as f64,
        n >= min_jumps && max_jumps.is_none_or(|m| n <= m),
        short + over,
    )
}

/// The largest departure of a value's section spread in `band` from the median
/// spread of the values of `reference` outside the band, over that median.
fn local_fluctuation(
    seq: &Sequence,
    band: [f64; 2],
    reference: [f64; 2],
    min_deviation: f64,
    unit: &str,
) -> Outcome {
    let spread = |i: usize| {
        let (lo, hi) = span(seq.points[i].obs.section_y());
        hi - lo
    };
    let inside = seq.indices_in(band[0], band[1]);
    let mut around: Vec<f64> = seq
        .indices_in(reference[0], reference[1])
        .into_iter()
        .filter(|i| !inside.contains(i))
        .map(spread)
        .collect();
    if inside.is_empty() || around.is_empty() {
        return Outcome::unmeasurable(format!(
            "no value in {}-{} {unit}, or none around it",
            band[0], band[1]
        ));
    }
    around.sort_by(f64::total_cmp);
    let median = around[around.len() / 2];
    let (at, dev) = inside
        .iter()
        .map(|&i| (seq.values[i], (spread(i) - median).abs() / median))
        .fold((f64::NAN, f64::NEG_INFINITY), |best, x| {
            if x.1 > best.1 {
                x
            } else {
                best
            }
        });
    Outcome::new(
        format!(
            "section spread departs by {} from the median {:.3} µm of {}-{} {unit} (at {at} {unit})",
            pct(dev),
            median * 1e6,
            reference[0],
            reference[1]
        ),
        dev,
        dev >= min_deviation,
        (min_deviation / dev).ln(),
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
fn stable_windows(
    seq: &Sequence,
    from: f64,
    min_windows: usize,
    max_stable_fraction: f64,
) -> Outcome {
    let stable: Vec<bool> = seq
        .values
        .iter()
        .zip(&seq.classes)
        .filter(|(v, _)| **v >= from)
        .map(|(_, c)| c.stable())
        .collect();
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
pub(crate) struct Sequence<'a> {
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

    /// The first value (in sweep order) from which `pred` holds for every value
    /// within `sustain` of it, the sweep reaching that far.
    pub(crate) fn first_sustained(
        &self,
        pred: impl Fn(Class) -> bool,
        sustain: f64,
    ) -> Option<f64> {
        (0..self.values.len()).find_map(|i| {
            let v = self.values[i];
            let mut reached = sustain <= 0.0;
            for j in i..self.values.len() {
                if (self.values[j] - v).abs() > sustain + 1e-9 * sustain.max(1.0) {
                    break;
                }
                if !pred(self.classes[j]) {
                    return None;
                }
                reached |= (self.values[j] - v).abs() >= sustain - 1e-9 * sustain.max(1.0);
            }
            reached.then_some(v)
        })
    }

    fn indices_in(&self, from: f64, to: f64) -> Vec<usize> {
        (0..self.values.len())
            .filter(|&i| self.values[i] >= from && self.values[i] <= to)
            .collect()
    }

    pub(crate) fn classes_in(&self, from: f64, to: f64) -> Vec<Class> {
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
    pub(crate) fn mean_ptp(&self, range: [f64; 2]) -> f64 {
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
            let width = VISUAL_LINE_FRACTION * plot_range;
            if dots(p.obs.section_y().collect(), width).is_some_and(|n| n <= VISUAL_MAX_DOTS) {
                Class::Periodic
            } else {
                Class::QuasiPeriodic
            }
        }
    }
}

/// How many dots `ys` make on a diagram column: the sorted values split where
/// neighbours lie more than `width` apart; `None` when a piece is itself wider than
/// `width` (a stroke or a band, not a dot).
pub fn dots(mut ys: Vec<f64>, width: f64) -> Option<usize> {
    ys.sort_by(f64::total_cmp);
    let mut n = 0;
    let mut start = 0;
    for i in 0..ys.len() {
        if i + 1 == ys.len() || ys[i + 1] - ys[i] > width {
            if ys[i] - ys[start] > width {
                return None;
            }
            n += 1;
            start = i + 1;
        }
    }
    Some(n)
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
        Some(v) => (v, format!("{what} {v} {unit}")),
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
