//! Whether a spectrum is the forced response's: every strong line on the lattice of
//! combinations `a f_vc + b f_r` of the two forcing frequencies (issue 18).
//!
//! A response driven by the forcing alone is a function of the two forcing phases,
//! so its spectrum has lines at `|a f_vc + b f_r|` only; a torus of its own (a
//! Neimark-Sacker bifurcation) adds a frequency that is no such combination. The
//! test takes the spectrum's peaks ([`find_peaks`]) of at least
//! [`LATTICE_STRONG_REL`] of the strongest, and for each the distance to the nearest
//! `|a f_vc + b f_r|` with `|a|, |b| <= LATTICE_ORDER`, in bins; a line farther than
//! [`LATTICE_TOL_BINS`] is off the lattice.
//!
//! # Resolution
//!
//! Ten orders of two frequencies make a dense set: with `Bn` near 7/2,
//! `2 f_vc - 7 f_r` is a hundredth of `f_r`, and the lattice points lie about
//! `f_r / 20` apart on average. In a short record (a sweep observes 60 VC periods,
//! bins of `f_vc / 60`) half of the bins lie within the tolerance of some
//! combination, and a line of the rotor's own has about even odds of passing for a
//! combination; the Lyapunov exponent then decides. What fraction of the bins lies
//! within the tolerance of the lattice is reported ([`LatticeTest::coverage`]), so
//! that a reader sees how much the test could tell.
//!
//! # Aliasing
//!
//! The observation's record is sampled at a whole multiple of `f_vc` (VC section) or
//! of the forcing frequency, itself a lattice point: a lattice line above the Nyquist
//! frequency folds onto another lattice point, and an off-lattice line stays off.

use crate::signal::spectrum::{find_peaks, Spectrum};

/// Highest `|a|`, `|b|` of the lattice (issue 18: "|a|, |b| <= ~10").
pub const LATTICE_ORDER: i32 = 10;

/// Half-width of the lattice's lines, bins. The Hann main lobe is 2 bins wide either
/// side: two lines closer than that merge into one peak whose refined frequency can
/// lie anywhere between them, and a line off a bin is refined to within a few
/// hundredths of a bin. A line 2 bins or more from every combination is resolved
/// from all of them.
pub const LATTICE_TOL_BINS: f64 = 2.0;

/// Lines tested, relative to the strongest: about twice the Hann window's highest
/// side lobe (-31.5 dB, 2.7 %), so that no side lobe of a strong lattice line is
/// taken for a line of its own.
pub const LATTICE_STRONG_REL: f64 = 0.05;

/// What the lattice test found.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LatticeTest {
    /// Peaks tested (at least [`LATTICE_STRONG_REL`] of the strongest).
    pub lines: usize,
    /// The strongest of them off the lattice, if any.
    pub off: Option<OffLattice>,
    /// Fraction of the spectrum's bins (DC and the last excluded) within
    /// [`LATTICE_TOL_BINS`] of the lattice: 1 when the test cannot fail.
    pub coverage: f64,
}

/// A strong line that is no combination of the two forcing frequencies.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct OffLattice {
    /// Its frequency, Hz.
    pub freq_hz: f64,
    /// Amplitude relative to the strongest line.
    pub relative: f64,
    /// Distance to the nearest lattice line, bins.
    pub bins: f64,
}

/// The lattice frequencies `|a f_vc + b f_r|`, `|a|, |b| <= LATTICE_ORDER`, Hz,
/// ascending, duplicates kept.
pub fn lattice(f_vc: f64, f_r: f64) -> Vec<f64> {
    let mut out: Vec<f64> = (-LATTICE_ORDER..=LATTICE_ORDER)
        .flat_map(|a| (-LATTICE_ORDER..=LATTICE_ORDER).map(move |b| (a, b)))
        .map(|(a, b)| (f64::from(a) * f_vc + f64::from(b) * f_r).abs())
        .collect();
    out.sort_by(f64::total_cmp);
    out
}

/// Distance from `f` to the nearest of the sorted `lattice`, Hz.
fn distance(lattice: &[f64], f: f64) -> f64 {
    let i = lattice.partition_point(|g| *g < f);
    let above = lattice.get(i).map_or(f64::INFINITY, |g| g - f);
    let below = i.checked_sub(1).map_or(f64::INFINITY, |j| f - lattice[j]);
    above.min(below)
}

/// The lattice test of `spec` for forcing frequencies `f_vc` and `f_r`, Hz (see the
/// module docs). A spectrum without bins tests nothing: no lines, coverage 1.
pub(crate) fn lattice_test(spec: &Spectrum, f_vc: f64, f_r: f64) -> LatticeTest {
    let peaks = find_peaks(spec, f_vc, f_r, usize::MAX, LATTICE_STRONG_REL);
    if spec.amp.len() < 3 || peaks.is_empty() {
        return LatticeTest {
            lines: 0,
            off: None,
            coverage: 1.0,
        };
    }
    let grid = lattice(f_vc, f_r);
    let tol = LATTICE_TOL_BINS * spec.df;
    let strongest = peaks[0].amplitude;
    // Peaks come strongest first: the first off the lattice is the strongest.
    let off = peaks.iter().find_map(|p| {
        let d = distance(&grid, p.freq_hz);
        (d > tol).then(|| OffLattice {
            freq_hz: p.freq_hz,
            relative: p.amplitude / strongest,
            bins: d / spec.df,
        })
    });
    let inner = &spec.freq[1..spec.freq.len() - 1];
    let near = inner.iter().filter(|f| distance(&grid, **f) <= tol).count();
    LatticeTest {
        lines: peaks.len(),
        off,
        coverage: near as f64 / inner.len() as f64,
    }
}

#[cfg(test)]
mod tests {
    //! References: sums of sines whose frequencies are or are not combinations of
    //! two given ones.
    use super::*;
    use crate::signal::spectrum::amplitude_spectrum;
    use std::f64::consts::PI;

    fn spectrum_of(lines: &[(f64, f64)], fs: f64, n: usize) -> Spectrum {
        let x: Vec<f64> = (0..n)
            .map(|k| {
                let t = k as f64 / fs;
                lines
                    .iter()
                    .map(|(a, f)| a * (2.0 * PI * f * t).sin())
                    .sum()
            })
            .collect();
        amplitude_spectrum(&x, fs)
    }

    #[test]
    fn combinations_are_on_the_lattice_and_a_foreign_line_is_not() {
        // f_r = 1, f_vc = sqrt(2) (incommensurate), 200 s at 20 Hz: 0.005 Hz bins.
        // Lattice lines only, up to order 3 (one at 5 %: tested, on the lattice).
        let (f_r, f_vc) = (1.0, 2f64.sqrt());
        let on = [
            (1.0, f_r),
            (0.5, f_vc),
            (0.2, f_vc - f_r),
            (0.1, 2.0 * f_vc + 3.0 * f_r),
            (0.06, 3.0 * f_vc - 2.0 * f_r),
        ];
        let s = spectrum_of(&on, 20.0, 4000);
        let t = lattice_test(&s, f_vc, f_r);
        assert_eq!(t.off, None, "{t:?}");
        assert!(t.lines >= 5, "{t:?}");
        // The lattice of order 10 covers a part of the band, not all of it: the
        // test can fail here.
        assert!(t.coverage > 0.05 && t.coverage < 0.9, "{t:?}");
        // Add a line at 0.3 Hz, 30 % of the strongest, farther than 2 bins from
        // every |a sqrt 2 + b| with |a|, |b| <= 10 (checked first).
        let foreign = 0.3;
        let d = distance(&lattice(f_vc, f_r), foreign);
        assert!(d > 2.0 * s.df, "0.3 Hz is {d} Hz from the lattice");
        let mut with = on.to_vec();
        with.push((0.3, foreign));
        let t = lattice_test(&spectrum_of(&with, 20.0, 4000), f_vc, f_r);
        let off = t.off.expect("0.3 Hz is off the lattice");
        assert!((off.freq_hz - foreign).abs() < 0.2 * s.df, "{off:?}");
        assert!((off.relative - 0.3).abs() < 0.02, "{off:?}");
        // Below 5 % it is not tested.
        with.pop();
        with.push((0.03, foreign));
        assert_eq!(
            lattice_test(&spectrum_of(&with, 20.0, 4000), f_vc, f_r).off,
            None
        );
    }

    #[test]
    fn a_short_record_tells_less() {
        // Bn = 3.4956, 60 VC periods sampled 8 times each (a sweep observation):
        // about half of the bins of f_vc / 60 are near a combination (measured 48 %),
        // against 8 % in a record ten times longer.
        let f_r = 33.0;
        let f_vc = 3.4956 * f_r;
        let lines = [(1.0, f_vc), (0.5, f_vc - 3.0 * f_r)];
        let short = lattice_test(&spectrum_of(&lines, 8.0 * f_vc, 480), f_vc, f_r);
        let long = lattice_test(&spectrum_of(&lines, 8.0 * f_vc, 4800), f_vc, f_r);
        eprintln!("short {short:?}, long {long:?}");
        assert!(short.coverage > 0.3 && short.coverage < 0.7, "{short:?}");
        assert!(long.coverage < 0.1, "{long:?}");
        assert_eq!((short.off, long.off), (None, None));
        // No spectrum, no test.
        let empty = Spectrum {
            freq: vec![],
            amp: vec![],
            df: f64::NAN,
        };
        assert_eq!(lattice_test(&empty, f_vc, f_r).coverage, 1.0);
    }
}
