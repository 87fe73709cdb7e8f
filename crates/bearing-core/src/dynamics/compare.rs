//! Comparing two responses, and reading one line of a spectrum: the measurements
//! behind Fig. 3 (the improved against the traditional contact model, which the
//! paper compares by eye) and Figs. 7-10 (the amplitude of `f_vc − 3 f_r`).
//!
//! # Lag
//!
//! For two records `a`, `b` sampled alike (`n` = the shorter length), with means
//! `ā`, `b̄` over the first `n` samples, the cross-correlation at lag `L` samples is
//!
//! ```text
//! c(L) = sum_{i, 0 <= i + L < n} (a_i − ā) (b_{i+L} − b̄),    |L| <= max_lag,
//! ```
//!
//! and [`best_lag`] returns the `L` that maximises it (the first one on a tie, from
//! `−max_lag` up). `L > 0` means `b` lags `a`: `b_{i+L}` repeats `a_i`. The sum is
//! not normalised by its number of terms, which favours small lags slightly; that is
//! what the figure wants (the shift under one VC period that aligns two nearly
//! equal oscillations), and it is O(n max_lag), fine for the seconds of a figure.
//!
//! # RMS difference
//!
//! `sqrt( sum_{i < n} (a_i − b_i)^2 / n )` over the common length `n`, without any
//! alignment: the two runs of Fig. 3 sample the same instants.
//!
//! # Amplitude at a frequency
//!
//! The amplitude of the bin nearest `f` (bin `round(f / df)`); with a record of whole
//! forcing periods every combination line lies on a bin (see [`crate::signal::spectrum`]).

use crate::signal::spectrum::Spectrum;

/// Shift of `b` against `a` (same sampling) that best aligns them, within
/// ±`max_lag` samples, by the cross-correlation of the mean-removed signals (see the
/// module docs). Positive: `b` lags. Empty records give 0.
pub fn best_lag(a: &[f64], b: &[f64], max_lag: usize) -> isize {
    let n = a.len().min(b.len());
    if n == 0 {
        return 0;
    }
    let ma = a[..n].iter().sum::<f64>() / n as f64;
    let mb = b[..n].iter().sum::<f64>() / n as f64;
    let mut best = (f64::NEG_INFINITY, 0isize);
    for lag in -(max_lag as isize)..=(max_lag as isize) {
        let mut acc = 0.0;
        for (i, ai) in a.iter().enumerate().take(n) {
            let j = i as isize + lag;
            if j >= 0 && (j as usize) < n {
                acc += (ai - ma) * (b[j as usize] - mb);
            }
        }
        if acc > best.0 {
            best = (acc, lag);
        }
    }
    best.1
}

/// Root-mean-square of `a − b` over their common length (0 for empty records).
pub fn rms_difference(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()).max(1);
    (a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / n as f64).sqrt()
}

/// The spectrum's amplitude at the bin nearest `f_hz` (signal units); NaN for a
/// negative frequency, one beyond the last bin, or an empty spectrum.
pub fn amplitude_at(spectrum: &Spectrum, f_hz: f64) -> f64 {
    let df = spectrum.df;
    if df.is_nan() || df <= 0.0 || f_hz < 0.0 {
        return f64::NAN;
    }
    let k = (f_hz / df).round() as usize;
    spectrum.amp.get(k).copied().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    //! References: shifts built by hand (the lag is an integer, so it must come back
    //! exactly), the analytic RMS of two phase-shifted sines, and a spectrum of a sine
    //! on a bin, whose amplitude the spectrum module makes exact.
    use super::*;
    use crate::signal::spectrum::amplitude_spectrum;
    use std::f64::consts::PI;

    /// A fixed-seed pseudo-random sequence in [-1, 1) (64-bit LCG, Knuth's MMIX
    /// constants): white enough that its autocorrelation peaks only at lag 0.
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    #[test]
    fn best_lag_recovers_a_known_shift_with_its_sign() {
        let a = noise(2000, 7);
        for shift in [-9isize, -3, 0, 1, 4, 12] {
            // b_{i + shift} = a_i: b lags a by `shift` samples (leads when negative).
            let b: Vec<f64> = (0..a.len() as isize)
                .map(|j| a[(j - shift).rem_euclid(a.len() as isize) as usize])
                .collect();
            assert_eq!(best_lag(&a, &b, 15), shift, "shift {shift}");
        }
    }

    #[test]
    fn best_lag_of_a_delayed_sine_is_the_delay_within_the_window() {
        // 50 Hz at 4 kHz: 80 samples a period; b is a delayed by 6 samples. Searching
        // within half a period (40) finds 6 and not 6 − 80.
        let (f, rate, delay) = (50.0, 4000.0, 6.0);
        let a: Vec<f64> = (0..4000)
            .map(|i| (2.0 * PI * f * f64::from(i) / rate).sin())
            .collect();
        let b: Vec<f64> = (0..4000)
            .map(|i| (2.0 * PI * f * (f64::from(i) - delay) / rate).sin())
            .collect();
        assert_eq!(best_lag(&a, &b, 40), 6);
        // A window too narrow to reach the true lag stops at its edge.
        assert_eq!(best_lag(&a, &b, 3), 3);
        assert_eq!(best_lag(&[], &b, 3), 0);
    }

    #[test]
    fn rms_difference_of_phase_shifted_sines_is_analytic() {
        // sin x − sin(x + φ) = −2 sin(φ/2) cos(x + φ/2), whose RMS over whole periods
        // is √2 |sin(φ/2)|. With 100 samples a period, the discrete mean of cos² over
        // whole periods is exactly 1/2, so only rounding remains: 1e-12.
        for phi in [0.0, 0.3, PI / 2.0, 2.5] {
            let x: Vec<f64> = (0..1000).map(|i| 2.0 * PI * f64::from(i) / 100.0).collect();
            let a: Vec<f64> = x.iter().map(|x| x.sin()).collect();
            let b: Vec<f64> = x.iter().map(|x| (x + phi).sin()).collect();
            let want = 2f64.sqrt() * (phi / 2.0).sin().abs();
            assert!((rms_difference(&a, &b) - want).abs() < 1e-12, "φ = {phi}");
        }
        // Unequal lengths: the common part only.
        assert_eq!(rms_difference(&[1.0, 1.0, 5.0], &[0.0, 0.0]), 1.0);
        assert_eq!(rms_difference(&[], &[]), 0.0);
    }

    #[test]
    fn amplitude_at_reads_the_nearest_bin() {
        // 1000 samples at 1 kHz: df = 1 Hz; a 0.3-amplitude sine at 40 Hz lies on
        // bin 40, where the Hann-corrected spectrum is exact up to rounding (1e-12).
        let x: Vec<f64> = (0..1000)
            .map(|i| 0.3 * (2.0 * PI * 40.0 * f64::from(i) / 1000.0).sin())
            .collect();
        let s = amplitude_spectrum(&x, 1000.0);
        assert!((amplitude_at(&s, 40.0) - 0.3).abs() < 1e-12);
        // 40.4 Hz rounds to bin 40, 40.6 Hz to bin 41 (the window's side lobe: half).
        assert_eq!(amplitude_at(&s, 40.4), amplitude_at(&s, 40.0));
        assert!((amplitude_at(&s, 40.6) - 0.15).abs() < 1e-12);
        assert!(amplitude_at(&s, -1.0).is_nan());
        assert!(amplitude_at(&s, 1e4).is_nan());
        assert!(amplitude_at(&amplitude_spectrum(&[1.0], 1000.0), 0.0).is_nan());
    }
}
