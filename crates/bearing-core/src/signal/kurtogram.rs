//! The fast kurtogram: the demodulation band in which a signal is most impulsive.
//! Beyond the paper.
//!
//! Antoni 2007 ("Fast computation of the kurtogram for the detection of transient
//! faults", MSSP 21) splits `[0, f_s/2]` by a 1/3-binary tree: level `k` holds `2^k`
//! bands of width `f_s / 2^(k+1)`, and between the binary levels `k` and `k+1` the
//! level `k + log2(3) - 1` (printed `k.6`) holds `3 2^(k-1)` bands of width
//! `f_s / (3 2^k)`. For each band the spectral kurtosis of its complex envelope
//! `c_n` is
//!
//! ```text
//! K = <|c|^4> / <|c|^2>^2 - 2,
//! ```
//!
//! 0 for stationary Gaussian noise (a circular complex Gaussian has `<|c|^4> = 2
//! <|c|^2>^2`), -1 for a pure tone (constant `|c|`), and large for a train of
//! impacts: the band where the impacts ring the structure's resonance stands out
//! from the forcing lines (tones, negative) and the noise (zero).
//!
//! Antoni's tree filters with quasi-analytic FIR filters and decimates. Here each
//! band is cut from the one DFT of the whole record with the same brick-wall gains as
//! [`super::envelope::analytic_signal`] (so the band chosen is exactly the band the
//! envelope is then taken in), shifted to 0 Hz and inverse-transformed on `2 B`
//! points, `B` the band's bins: the complex envelope decimated to twice its
//! bandwidth, which is what the tree's decimation does. The cost is one forward DFT
//! of `N` points and, per level, inverse DFTs of `2 N` points in all.
//!
//! Bands narrower than `min_width_hz` are not offered: an envelope spectrum holds
//! only frequencies below its band's width, and the diagnosis reads lines up to
//! [`super::envelope::envelope_top`]. Levels stop where the bands would be
//! narrower, or at [`MAX_LEVEL`].

use crate::signal::band::Band;
use rustfft::{num_complex::Complex, FftPlanner};

/// The deepest binary level tried (Antoni: `log2(N) - 7` at most; 8 gives 256 bands
/// of `f_s / 512`).
pub const MAX_LEVEL: u32 = 8;

/// One band of the kurtogram.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct KurtogramCell {
    /// The level as Antoni prints it: 0, 1, 1.6, 2, 2.6, ... (`log2(f_s / 2 / width)`).
    pub level: f64,
    /// The band.
    pub band: Band,
    /// Spectral kurtosis of the band's complex envelope.
    pub kurtosis: f64,
}

/// The kurtogram of a record: every level's bands and the most impulsive one.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Kurtogram {
    /// Levels from the widest band down; each level's bands from 0 Hz up.
    pub levels: Vec<Vec<KurtogramCell>>,
    /// The band of largest kurtosis (the first, widest, on a tie).
    pub best: KurtogramCell,
}

/// The band widths tried, widest first, with their number of bands: `(level, count)`.
fn tree(nyquist_hz: f64, min_width_hz: f64) -> Vec<(f64, usize)> {
    let mut out = vec![];
    for k in 0..=MAX_LEVEL {
        let binary = 1usize << k;
        if nyquist_hz / binary as f64 >= min_width_hz {
            out.push((f64::from(k), binary));
        }
        // The 1/3 level between k and k + 1: 3 2^(k-1) bands, from k = 1 (3 bands).
        if (1..MAX_LEVEL).contains(&k) {
            let third = 3usize << (k - 1);
            if nyquist_hz / third as f64 >= min_width_hz {
                out.push((f64::from(k) + 3f64.log2() - 1.0, third));
            }
        }
    }
    out
}

/// Spectral kurtosis `<|c|^4> / <|c|^2>^2 - 2` of a complex envelope; `NaN` for a
/// band that holds nothing.
pub(crate) fn complex_kurtosis(c: &[Complex<f64>]) -> f64 {
    let n = c.len() as f64;
    let m2 = c.iter().map(Complex::norm_sqr).sum::<f64>() / n;
    let m4 = c.iter().map(|z| z.norm_sqr() * z.norm_sqr()).sum::<f64>() / n;
    if m2 > 0.0 {
        m4 / (m2 * m2) - 2.0
    } else {
        f64::NAN
    }
}

/// The fast kurtogram of `signal` (module docs), bands at least `min_width_hz` wide;
/// `None` if no band is that wide, or the record is shorter than 16 samples.
pub fn kurtogram(signal: &[f64], sample_rate_hz: f64, min_width_hz: f64) -> Option<Kurtogram> {
    let n = signal.len();
    if n < 16 {
        return None;
    }
    let nyquist = 0.5 * sample_rate_hz;
    let mean = signal.iter().sum::<f64>() / n as f64;
    let mut spec: Vec<Complex<f64>> = signal
        .iter()
        .map(|&x| Complex::new(x - mean, 0.0))
        .collect();
    let mut planner = FftPlanner::new();
    planner.plan_fft_forward(n).process(&mut spec);
    let df = sample_rate_hz / n as f64;
    let last_bin = n / 2;
    let mut levels = vec![];
    let mut best: Option<KurtogramCell> = None;
    for (level, count) in tree(nyquist, min_width_hz.max(4.0 * df)) {
        let width = nyquist / count as f64;
        let mut cells = Vec::with_capacity(count);
        for j in 0..count {
            let (lo, hi) = (j as f64 * width, (j + 1) as f64 * width);
            // The bins of the band, as `analytic_signal` takes them: lo <= f <= hi.
            let k_lo = (lo / df).ceil() as usize;
            let k_hi = ((hi / df).floor() as usize).min(last_bin);
            let kurtosis = if k_hi < k_lo {
                f64::NAN
            } else {
                let bins = k_hi - k_lo + 1;
                let m = 2 * bins;
                let mut buf = vec![Complex::new(0.0, 0.0); m];
                for (b, k) in buf.iter_mut().zip(k_lo..=k_hi) {
                    // Gains 2 off DC and Nyquist; a constant factor, which the
                    // kurtosis does not see, except where it differs within a band.
                    let g = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
                    *b = spec[k] * g;
                }
                planner.plan_fft_inverse(m).process(&mut buf);
                complex_kurtosis(&buf)
            };
            let cell = KurtogramCell {
                level,
                band: Band {
                    lo_hz: lo,
                    hi_hz: hi,
                },
                kurtosis,
            };
            if kurtosis.is_finite() && best.is_none_or(|b| kurtosis > b.kurtosis) {
                best = Some(cell);
            }
            cells.push(cell);
        }
        levels.push(cells);
    }
    Some(Kurtogram {
        levels,
        best: best?,
    })
}

#[cfg(test)]
mod tests {
    //! References: a tone (kurtosis -1), a closed-form impulse train through a
    //! resonance (the band holding the resonance wins), seeded Gaussian noise
    //! (kurtosis 0 within its sampling error).
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_tree_is_antonis_one_third_binary_tree() {
        let t = tree(6000.0, 100.0);
        let counts: Vec<usize> = t.iter().map(|&(_, c)| c).collect();
        assert_eq!(counts, [1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48]);
        assert!((t[2].0 - 1.585).abs() < 1e-3 && (t[4].0 - 2.585).abs() < 1e-3);
        // Bands below the minimum width are not offered; all of them if it is too wide.
        assert_eq!(tree(6000.0, 2001.0).len(), 2);
        assert!(tree(6000.0, 7000.0).is_empty());
    }

    #[test]
    fn a_tone_has_kurtosis_minus_one_and_noise_zero() {
        // A constant modulus gives <|c|^4> = <|c|^2>^2: exactly -1 to rounding.
        let c: Vec<Complex<f64>> = (0..100)
            .map(|k| Complex::from_polar(2.0, 0.1 * f64::from(k)))
            .collect();
        assert!((complex_kurtosis(&c) + 1.0).abs() < 1e-12);
        // Circular Gaussian noise from a seeded Box-Muller: K = 0 with a standard error
        // of about sqrt(4 / n) / ... ~ 0.02 at n = 40000; 0.1 is five of them.
        let mut s = 12345u64;
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let c: Vec<Complex<f64>> = (0..40000)
            .map(|_| {
                let (r, th) = ((-2.0 * u().ln()).sqrt(), 2.0 * PI * u());
                Complex::from_polar(r, th)
            })
            .collect();
        assert!(complex_kurtosis(&c).abs() < 0.1, "{}", complex_kurtosis(&c));
        assert!(complex_kurtosis(&[Complex::new(0.0, 0.0); 4]).is_nan());
    }

    #[test]
    fn the_band_of_the_ringing_impacts_wins_over_strong_tones() {
        // Impacts at 97.3 Hz ringing 3.5 kHz (damping 5 %) under two tones 30 times
        // stronger at 50 and 300 Hz, 12 kHz sampling, 1 s: the most impulsive band
        // holds none of the tones (the impacts' sharp onsets are impulsive at and
        // above the resonance), and its kurtosis is well above 0.
        let (fs, n, rate, f_n) = (12000.0, 12000, 97.3, 3500.0);
        let (zeta, wn): (f64, f64) = (0.05, 2.0 * PI * f_n);
        let x: Vec<f64> = (0..n)
            .map(|k| {
                let t = f64::from(k) / fs;
                let last = (t * rate).floor() as i64;
                let ring: f64 = (last - 20..=last)
                    .filter(|&j| j >= 0)
                    .map(|j| {
                        let tau = t - j as f64 / rate;
                        (-zeta * wn * tau).exp() * (wn * tau).sin()
                    })
                    .sum();
                ring + 30.0 * (2.0 * PI * 50.0 * t).sin() + 30.0 * (2.0 * PI * 300.0 * t).sin()
            })
            .collect();
        let kg = kurtogram(&x, fs, 500.0).unwrap();
        let b = kg.best.band;
        assert!(b.lo_hz > 300.0 && b.hi_hz > 3500.0, "{:?}", kg.best);
        assert!(kg.best.kurtosis > 1.0, "{:?}", kg.best);
        // Level 0 holds the tones, which dominate its energy: near the tones' -1.
        assert!(kg.levels[0][0].kurtosis < 0.0, "{:?}", kg.levels[0][0]);
        // Every band of every level is there, from 0 Hz up, side by side.
        for level in &kg.levels {
            for w in level.windows(2) {
                assert!((w[0].band.hi_hz - w[1].band.lo_hz).abs() < 1e-9);
            }
            assert!((level.last().unwrap().band.hi_hz - 6000.0).abs() < 1e-9);
        }
        assert!(kurtogram(&x[..10], fs, 500.0).is_none());
        assert!(kurtogram(&x, fs, 7000.0).is_none());
    }
}
