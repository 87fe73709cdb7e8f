//! Statistics of the two contact models at one speed (Fig. 3): the same dominant
//! line, and how much its phase and amplitude differ.
//!
//! Distances: two dominant lines `n` bins apart against a tolerance of `tol` bins count
//! `(n - tol) / tol`; a phase difference `d` short of `min_degrees` counts
//! `ln(min_degrees / |d|)`, a relative amplitude difference `r` short of
//! `min_relative` counts `ln(min_relative / r)`, one above `max_relative` counts
//! `ln(r / max_relative)`.

use super::{pct, Check, Outcome};
use bearing_core::dynamics::steady::SteadyRun;

/// Judge a check that reads a compare run (`imp`: improved model, `trad`: traditional).
pub(crate) fn judge_compare(check: &Check, imp: &SteadyRun, trad: &SteadyRun) -> Outcome {
    let (Some(pi), Some(pt)) = (imp.peaks.first(), trad.peaks.first()) else {
        return Outcome::unmeasurable("a model shows no spectral line".into());
    };
    match check {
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
            let d = wrap_degrees((phase_at(imp, f) - phase_at(trad, f)).to_degrees());
            Outcome::new(
                format!("phase of Y at {f:.2} Hz differs by {d:.4}°"),
                d,
                d.abs() >= *min_degrees,
                (min_degrees / d.abs()).ln(),
            )
        }
        Check::AmplitudeDifference {
            min_relative,
            max_relative,
        } => {
            let r = (pi.amplitude - pt.amplitude).abs() / pt.amplitude;
            let max = max_relative.unwrap_or(f64::INFINITY);
            Outcome::new(
                format!(
                    "dominant line {:.4} µm (improved) vs {:.4} µm (traditional): {}",
                    pi.amplitude * 1e6,
                    pt.amplitude * 1e6,
                    pct(r)
                ),
                r,
                r >= *min_relative && r <= max,
                if r < *min_relative {
                    (min_relative / r).ln()
                } else {
                    (r / max).ln()
                },
            )
        }
        _ => Outcome::unmeasurable(format!("{} needs a compare run", check.name())),
    }
}

/// An angle in degrees, wrapped into `[-180, 180)`.
pub(crate) fn wrap_degrees(d: f64) -> f64 {
    (d + 180.0).rem_euclid(360.0) - 180.0
}

/// Phase of the steady Y at frequency `f`, rad: the argument of its Fourier
/// coefficient over the steady window (a whole number of forcing periods, so a line
/// of the forcing sits on it exactly). The phase of `cos(2 pi f t + phi)` is `phi`.
pub(crate) fn phase_at(p: &SteadyRun, f: f64) -> f64 {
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
