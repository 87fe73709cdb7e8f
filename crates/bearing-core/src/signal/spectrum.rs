//! One-sided amplitude spectra of a steady-state signal, their peaks, and the
//! labelling of each peak as a combination `a f_vc + b f_r` of the two forcing
//! frequencies.
//!
//! # The spectrum
//!
//! For `N` samples `x_n` at rate `f_s`, the mean is removed and the periodic Hann
//! window `w_n = (1 - cos(2 pi n / N)) / 2` applied; then
//!
//! ```text
//! X_k = sum_n w_n (x_n - mean) exp(-2 pi i k n / N),   k = 0 .. N/2,
//! A_k = |X_k| / (sum_n w_n / 2)   (A_0 and, for even N, A_{N/2}: half of that)
//! ```
//!
//! at `f_k = k f_s / N`, `df = f_s / N`. The scaling (the window's coherent gain)
//! makes a sine `A sin(2 pi f t + phi)` with `f` exactly on a bin show amplitude `A`
//! on that bin; the periodic window (denominator `N`, not `N - 1`) is what makes this
//! exact, because its DFT is then non-zero on bins `-1, 0, 1` only. Off a bin the
//! line shows up to 15 % low (Hann's 1.42 dB scalloping loss), which is why callers
//! should make the record a whole number of forcing periods
//! ([`whole_periods_duration`]): then every combination of `f_r` and `f_vc` with a
//! rational `Bn` lies on a bin.
//!
//! # Peaks
//!
//! A peak is a bin strictly above both neighbours (bin 0, the removed mean, and the
//! last bin, which has one neighbour, are never peaks). Its frequency is refined by
//! the vertex of the parabola through the log amplitudes of the three bins
//! (Gaussian interpolation):
//!
//! ```text
//! delta = (ln A_{k-1} - ln A_{k+1}) / (2 (ln A_{k-1} - 2 ln A_k + ln A_{k+1})),
//! f = (k + delta) df,   |delta| <= 1/2.
//! ```
//!
//! The amplitude reported is the bin's own (exact on a bin, see above).
//!
//! # Labels
//!
//! With `Bn = f_vc / f_r = 3.5` (the paper's bearing) the combinations fall on a grid
//! of `f_r / 2`, so one frequency has many spellings: `f_r / 2 = f_vc - 3 f_r =
//! -f_vc + 4 f_r`. [`label_frequency`] picks the simplest: fewest harmonics
//! `|a| + |b|`, then the fewest shaft harmonics `|b|`, then `a >= 0`. That is how the
//! paper names the line ("f_vc - 3 f_r"), and why 7 f_r is `2f_vc`.

use rustfft::{num_complex::Complex, FftPlanner};
use std::fmt;

/// A one-sided amplitude spectrum: `amp[k]` (signal units) at `freq[k] = k df` (Hz).
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// The bins' frequencies, Hz (`k df`).
    pub freq: Vec<f64>,
    /// The bins' amplitudes, in the signal's units.
    pub amp: Vec<f64>,
    /// Bin spacing `f_s / N`, Hz.
    pub df: f64,
}

/// Highest order `|a|`, `|b|` tried when labelling a peak.
pub const LABEL_MAX_ORDER: i32 = 5;

/// Half-width of the labelling window, in bins. The Hann main lobe is 2 bins wide on
/// each side, so two lines closer than about 2 bins merge into one peak whose maximum
/// can lie anywhere between them, and the log-parabola refinement itself is biased
/// by up to 0.02 bin off a bin. 1.5 bins tolerates both, yet stays inside the main
/// lobe: a combination 2 or more bins away from the peak would have shown as a peak
/// of its own, so it must not lend the peak its name.
pub const LABEL_TOL_BINS: f64 = 1.5;

/// Amplitude spectrum of `signal` sampled at `sample_rate_hz`: mean removed, periodic
/// Hann window, amplitude-corrected (see the module docs). A signal of fewer than 2
/// samples has no spectrum: empty vectors and `df = NaN`.
///
/// # Panics
/// When `sample_rate_hz` is not a finite number > 0.
pub fn amplitude_spectrum(signal: &[f64], sample_rate_hz: f64) -> Spectrum {
    assert!(
        sample_rate_hz.is_finite() && sample_rate_hz > 0.0,
        "amplitude_spectrum: sample_rate_hz = {sample_rate_hz} must be a finite number > 0"
    );
    let n = signal.len();
    if n < 2 {
        return Spectrum {
            freq: vec![],
            amp: vec![],
            df: f64::NAN,
        };
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let window = hann(n);
    let gain: f64 = window.iter().sum();
    let mut buf: Vec<Complex<f64>> = signal
        .iter()
        .zip(&window)
        .map(|(x, w)| Complex::new((x - mean) * w, 0.0))
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);

    let df = sample_rate_hz / n as f64;
    let bins = n / 2 + 1;
    let freq = (0..bins).map(|k| k as f64 * df).collect();
    let amp = (0..bins)
        .map(|k| {
            // Bins 0 and N/2 (even N) have no mirror image to fold in.
            let one_sided = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
            one_sided * buf[k].norm() / gain
        })
        .collect();
    Spectrum { freq, amp, df }
}

/// The periodic Hann window of length `n`.
fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos()))
        .collect()
}

/// The largest whole number of periods that fits in `duration_s` (at least one
/// period), in s: the record length that puts the forcing lines on bins. A period
/// that is not a finite number > 0 (no forcing) leaves `duration_s` unchanged.
pub fn whole_periods_duration(duration_s: f64, period_s: f64) -> f64 {
    if !(period_s.is_finite() && period_s > 0.0) {
        return duration_s;
    }
    // The relative slack keeps 3 T from counting as 2.999... T after rounding.
    let periods = (duration_s / period_s * (1.0 + 1e-12)).floor().max(1.0);
    periods * period_s
}

/// A combination frequency `a f_vc + b f_r`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Label {
    /// The multiple of f_vc.
    pub a: i32,
    /// The multiple of f_r.
    pub b: i32,
}

impl Label {
    /// The frequency this label names, Hz.
    pub fn frequency(&self, f_vc: f64, f_r: f64) -> f64 {
        f64::from(self.a) * f_vc + f64::from(self.b) * f_r
    }

    /// Plain-ASCII spelling for CSV and JSON: `f_vc-3f_r`.
    pub fn ascii(&self) -> String {
        self.spell("-")
    }

    fn spell(&self, minus: &str) -> String {
        fn term(k: i32, name: &str) -> String {
            match k.unsigned_abs() {
                1 => name.to_string(),
                m => format!("{m}{name}"),
            }
        }
        let (a, b) = (self.a, self.b);
        let sign = |k: i32| if k < 0 { minus } else { "+" };
        match (a, b) {
            (0, 0) => "DC".to_string(),
            (0, b) => format!("{}{}", if b < 0 { minus } else { "" }, term(b, "f_r")),
            (a, 0) => format!("{}{}", if a < 0 { minus } else { "" }, term(a, "f_vc")),
            (a, b) => format!(
                "{}{}{}{}",
                if a < 0 { minus } else { "" },
                term(a, "f_vc"),
                sign(b),
                term(b, "f_r")
            ),
        }
    }
}

impl fmt::Display for Label {
    /// `f_vc`, `2f_vc`, `f_vc−3f_r`, `−f_vc+4f_r` (Unicode minus sign).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.spell("\u{2212}"))
    }
}

/// The simplest `(a, b)` with `|a|, |b| <= max_order`, `a f_vc + b f_r > 0` and
/// `|a f_vc + b f_r - f| <= tol_hz`: fewest `|a| + |b|`, then fewest `|b|`, then
/// `a >= 0`, then the closest. `None` when no combination is that close.
pub fn label_frequency(f: f64, f_vc: f64, f_r: f64, tol_hz: f64, max_order: i32) -> Option<Label> {
    let mut best: Option<((i32, i32, bool, f64), Label)> = None;
    for a in -max_order..=max_order {
        for b in -max_order..=max_order {
            let label = Label { a, b };
            let g = label.frequency(f_vc, f_r);
            let err = (g - f).abs();
            if !(g > 0.0 && err <= tol_hz) {
                continue;
            }
            let key = (a.abs() + b.abs(), b.abs(), a < 0, err);
            let better = match &best {
                None => true,
                Some((k, _)) => {
                    (key.0, key.1, key.2) < (k.0, k.1, k.2)
                        || ((key.0, key.1, key.2) == (k.0, k.1, k.2) && key.3 < k.3)
                }
            };
            if better {
                best = Some((key, label));
            }
        }
    }
    best.map(|(_, l)| l)
}

/// A spectral line: refined frequency, bin amplitude, and its name if it has one.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Peak {
    /// The line's frequency, refined between bins, Hz.
    pub freq_hz: f64,
    /// Its bin's amplitude, in the signal's units.
    pub amplitude: f64,
    /// Its name `a f_vc + b f_r`, when one lies close enough.
    pub label: Option<Label>,
}

/// The local maxima of `spec` with amplitude at least `min_relative` times the
/// largest, strongest first, at most `max_peaks`, each refined and labelled (see the
/// module docs; labels within [`LABEL_TOL_BINS`] bins, orders up to
/// [`LABEL_MAX_ORDER`]).
pub fn find_peaks(
    spec: &Spectrum,
    f_vc: f64,
    f_r: f64,
    max_peaks: usize,
    min_relative: f64,
) -> Vec<Peak> {
    let a = &spec.amp;
    if a.len() < 3 {
        return vec![];
    }
    let mut maxima: Vec<usize> = (1..a.len() - 1)
        .filter(|&k| a[k] > a[k - 1] && a[k] > a[k + 1])
        .collect();
    let largest = maxima.iter().map(|&k| a[k]).fold(0.0, f64::max);
    maxima.retain(|&k| a[k] >= min_relative * largest);
    // Stable sort: equal amplitudes keep ascending frequency, so output is deterministic.
    maxima.sort_by(|&i, &j| a[j].total_cmp(&a[i]));
    maxima.truncate(max_peaks);
    let tol = LABEL_TOL_BINS * spec.df;
    maxima
        .into_iter()
        .map(|k| {
            let freq_hz = (k as f64 + parabolic_offset(a[k - 1], a[k], a[k + 1])) * spec.df;
            Peak {
                freq_hz,
                amplitude: a[k],
                label: label_frequency(freq_hz, f_vc, f_r, tol, LABEL_MAX_ORDER),
            }
        })
        .collect()
}

/// Vertex of the parabola through `(−1, ln l), (0, ln c), (1, ln r)`, in bins; 0 when
/// a log is undefined (a zero bin) or the three points are not a strict maximum.
fn parabolic_offset(l: f64, c: f64, r: f64) -> f64 {
    if !(l > 0.0 && c > 0.0 && r > 0.0) {
        return 0.0;
    }
    let (ll, lc, lr) = (l.ln(), c.ln(), r.ln());
    let denom = ll - 2.0 * lc + lr;
    if denom.is_nan() || denom >= 0.0 {
        return 0.0;
    }
    (0.5 * (ll - lr) / denom).clamp(-0.5, 0.5)
}

impl std::str::FromStr for Label {
    type Err = String;
    /// Read the spelling [`Label::ascii`] writes: `f_vc`, `2f_vc`, `f_r`, `f_vc-3f_r`,
    /// `-f_vc+4f_r` (terms in either order, each at most once).
    fn from_str(s: &str) -> Result<Label, String> {
        let bad =
            || format!("line `{s}` is not a f_vc + b f_r (e.g. `f_vc`, `2f_vc`, `f_vc-3f_r`)");
        let text: String = s.chars().filter(|c| !c.is_whitespace()).collect();
        let text = text.replace('\u{2212}', "-");
        let (mut a, mut b) = (None, None);
        let mut rest = text.as_str();
        while !rest.is_empty() {
            let (sign, body) = match rest.as_bytes()[0] {
                b'-' => (-1, &rest[1..]),
                b'+' => (1, &rest[1..]),
                _ => (1, rest),
            };
            if body.is_empty() {
                return Err(bad());
            }
            let end = body[1..].find(['+', '-']).map_or(body.len(), |i| i + 1);
            let (term, tail) = body.split_at(end);
            let digits = term.find('f').ok_or_else(bad)?;
            let k: i32 = match &term[..digits] {
                "" => 1,
                d => d.parse().map_err(|_| bad())?,
            };
            let slot = match &term[digits..] {
                "f_vc" => &mut a,
                "f_r" => &mut b,
                _ => return Err(bad()),
            };
            if slot.replace(sign * k).is_some() {
                return Err(bad());
            }
            rest = tail;
        }
        let label = Label {
            a: a.unwrap_or(0),
            b: b.unwrap_or(0),
        };
        if label == (Label { a: 0, b: 0 }) {
            return Err(bad());
        }
        Ok(label)
    }
}

#[cfg(test)]
mod tests {
    //! References: a naive O(N^2) DFT with the same window, and sines of known
    //! amplitude and frequency.
    use super::*;
    use std::f64::consts::PI;

    fn naive_amplitudes(x: &[f64]) -> Vec<f64> {
        let n = x.len();
        let mean = x.iter().sum::<f64>() / n as f64;
        let w = hann(n);
        let gain: f64 = w.iter().sum();
        (0..=n / 2)
            .map(|k| {
                let (mut re, mut im) = (0.0, 0.0);
                for (j, (xj, wj)) in x.iter().zip(&w).enumerate() {
                    let ph = -2.0 * PI * (k * j % n) as f64 / n as f64;
                    re += (xj - mean) * wj * ph.cos();
                    im += (xj - mean) * wj * ph.sin();
                }
                let s = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
                s * (re * re + im * im).sqrt() / gain
            })
            .collect()
    }

    /// A deterministic pseudo-random signal (a linear congruential sequence).
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    }

    #[test]
    fn fft_spectrum_matches_a_naive_dft() {
        // Both sum the same ~N terms of size <= 1 in double precision; the FFT's
        // rounding error is ~log2(N) eps and the naive sum's ~N eps, so 1e-12 of the
        // largest bin bounds the difference with margin, for even and odd lengths.
        for n in [256usize, 255, 300, 97] {
            let x = noise(n, n as u64);
            let spec = amplitude_spectrum(&x, 1000.0);
            let naive = naive_amplitudes(&x);
            assert_eq!(spec.amp.len(), naive.len());
            let top = naive.iter().cloned().fold(0.0, f64::max);
            for (k, (a, b)) in spec.amp.iter().zip(&naive).enumerate() {
                assert!(
                    (a - b).abs() < 1e-12 * top,
                    "n {n} bin {k}: fft {a} naive {b}"
                );
            }
            assert!((spec.df - 1000.0 / n as f64).abs() < 1e-12);
            assert!((spec.freq[3] - 3.0 * spec.df).abs() < 1e-12);
        }
    }

    #[test]
    fn on_bin_sines_show_their_amplitude() {
        // On a bin the periodic Hann window's coherent-gain correction is exact, so
        // only rounding (~1e-15 relative) separates the bin from the amplitude; the
        // DC offset must vanish with the mean. Bins 2 away from a line are exactly
        // zero in theory (the window's DFT spans bins -1..1): rounding again.
        let fs = 1024.0;
        let n = 2048;
        let (a1, f1, a2, f2) = (0.7, 50.0, 0.02, 123.5);
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = f64::from(i) / fs;
                3.0 + a1 * (2.0 * PI * f1 * t + 0.3).sin() + a2 * (2.0 * PI * f2 * t - 1.1).cos()
            })
            .collect();
        let spec = amplitude_spectrum(&x, fs);
        assert_eq!(spec.df, 0.5);
        let bin = |f: f64| (f / spec.df).round() as usize;
        assert!(
            (spec.amp[bin(f1)] - a1).abs() < 1e-12,
            "{}",
            spec.amp[bin(f1)]
        );
        assert!(
            (spec.amp[bin(f2)] - a2).abs() < 1e-12,
            "{}",
            spec.amp[bin(f2)]
        );
        assert!((spec.amp[bin(f1) + 1] - a1 / 2.0).abs() < 1e-12);
        assert!(spec.amp[bin(f1) + 2] < 1e-12);
        assert!(spec.amp[0] < 1e-12);
    }

    #[test]
    fn peaks_are_sorted_refined_and_labelled() {
        // f_r = 10 Hz, f_vc = 35 Hz (Bn = 3.5); lines at f_vc, 2 f_vc and f_r/2 on
        // bins, plus an off-bin line at 81.325 Hz. The log-parabola vertex on a Hann
        // window is biased by at most 0.02 bin off a bin (see the next test); on a
        // bin it is exact.
        let fs = 1000.0;
        let n = 4000; // df = 0.25 Hz
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = f64::from(i) / fs;
                1.0 * (2.0 * PI * 35.0 * t).sin()
                    + 0.3 * (2.0 * PI * 70.0 * t).sin()
                    + 0.1 * (2.0 * PI * 5.0 * t).sin()
                    + 0.05 * (2.0 * PI * 81.325 * t).sin()
            })
            .collect();
        let spec = amplitude_spectrum(&x, fs);
        let peaks = find_peaks(&spec, 35.0, 10.0, 10, 0.01);
        assert_eq!(peaks.len(), 4, "{peaks:?}");
        let want = [
            (35.0, 1.0, "f_vc"),
            (70.0, 0.3, "2f_vc"),
            (5.0, 0.1, "f_vc−3f_r"),
        ];
        for (p, (f, a, l)) in peaks.iter().zip(want) {
            // The off-bin line leaks into the others through the Hann sidelobes,
            // |W(x)/W(0)| = |sin(pi x) / (pi x (x^2 - 1))| at x bins: 2.8e-6 at the
            // 45.3 bins between 81.3 and 70 Hz, i.e. 1.4e-7 of the 0.05 amplitude.
            // That bounds the amplitude errors (2e-7), and shifts the refined
            // frequency by about the relative leakage into the neighbours, ~1e-6 bin.
            assert!((p.freq_hz - f).abs() < 1e-6 * spec.df, "{p:?}");
            assert!((p.amplitude - a).abs() < 2e-7, "{p:?}");
            assert_eq!(p.label.unwrap().to_string(), l);
        }
        // 81.325 Hz is 0.3 bin off; bias bound 0.02 bin = 0.005 Hz.
        assert!(
            (peaks[3].freq_hz - 81.325).abs() < 0.02 * spec.df,
            "{:?}",
            peaks[3]
        );
        // Nearest combination within 1.5 bins: 2 f_vc + f_r = 80 Hz is 5 bins away,
        // so the line has no name.
        assert_eq!(peaks[3].label, None);
        // min_relative drops the weak lines, max_peaks truncates.
        assert_eq!(find_peaks(&spec, 35.0, 10.0, 10, 0.2).len(), 2);
        let strongest = find_peaks(&spec, 35.0, 10.0, 1, 0.0);
        assert_eq!(strongest.len(), 1);
        assert_eq!(strongest[0].label, Some(Label { a: 1, b: 0 }));
    }

    #[test]
    fn log_parabola_bias_is_small_off_bin() {
        // The bound quoted for LABEL_TOL_BINS: over offsets 0..0.5 bin, the refined
        // frequency of a lone Hann-windowed line is within 0.02 bin of the truth
        // (measured: 0.016 bin, near a quarter-bin offset).
        let fs = 256.0;
        let n = 256;
        let mut worst: f64 = 0.0;
        for j in 0..=10 {
            let f = 20.0 + 0.05 * f64::from(j);
            let x: Vec<f64> = (0..n)
                .map(|i| (2.0 * PI * f * f64::from(i) / fs).sin())
                .collect();
            let spec = amplitude_spectrum(&x, fs);
            let p = &find_peaks(&spec, 1000.0, 1000.0, 1, 0.0)[0];
            worst = worst.max((p.freq_hz - f).abs() / spec.df);
        }
        assert!(worst < 0.02, "worst bias {worst} bin");
        assert!(worst > 0.0, "off-bin lines must show some bias");
    }

    #[test]
    fn labels_prefer_the_simplest_combination() {
        let (f_r, f_vc) = (10.0, 35.0); // Bn = 3.5
        let l = |f: f64| label_frequency(f, f_vc, f_r, 0.01, 5);
        assert_eq!(l(35.0), Some(Label { a: 1, b: 0 }));
        assert_eq!(l(10.0), Some(Label { a: 0, b: 1 }));
        // f_r / 2: f_vc - 3 f_r (order 4) rather than -f_vc + 4 f_r (order 5).
        assert_eq!(l(5.0), Some(Label { a: 1, b: -3 }));
        // 7 f_r: 2 f_vc (order 2); 7 f_r itself is beyond order 5 anyway.
        assert_eq!(l(70.0), Some(Label { a: 2, b: 0 }));
        // f_vc - f_r = 25 Hz: order 2.
        assert_eq!(l(25.0), Some(Label { a: 1, b: -1 }));
        assert_eq!(l(33.3), None);
        // With an irrational ratio the tie-breaks on |b| and the sign of a matter:
        // f_vc = 10 Hz, f_r = 3 Hz: 4 Hz = f_vc - 2 f_r (order 3).
        assert_eq!(
            label_frequency(4.0, 10.0, 3.0, 0.01, 5),
            Some(Label { a: 1, b: -2 })
        );
        // f_vc = f_r: both order 1, the fewer shaft harmonics win.
        assert_eq!(
            label_frequency(5.0, 5.0, 5.0, 0.01, 5),
            Some(Label { a: 1, b: 0 })
        );
        // 1 Hz = f_vc - 3 f_r needs |b| = 3: found with max_order 3, not with 2.
        assert_eq!(
            label_frequency(1.0, 10.0, 3.0, 0.01, 3),
            Some(Label { a: 1, b: -3 })
        );
        assert_eq!(label_frequency(1.0, 10.0, 3.0, 0.01, 2), None);
        // No positive combination for a zero frequency, nor without forcing.
        assert_eq!(label_frequency(0.0, f_vc, f_r, 0.01, 5), None);
        assert_eq!(label_frequency(5.0, 0.0, 0.0, 1.0, 5), None);
    }

    #[test]
    fn labels_spell_like_the_paper() {
        let s = |a, b| Label { a, b }.to_string();
        assert_eq!(s(1, 0), "f_vc");
        assert_eq!(s(2, 0), "2f_vc");
        assert_eq!(s(0, 1), "f_r");
        assert_eq!(s(1, -3), "f_vc\u{2212}3f_r");
        assert_eq!(s(3, 2), "3f_vc+2f_r");
        assert_eq!(s(-1, 4), "\u{2212}f_vc+4f_r");
        assert_eq!(s(1, 1), "f_vc+f_r");
        assert_eq!(s(0, 0), "DC");
        assert_eq!(Label { a: 1, b: -3 }.ascii(), "f_vc-3f_r");
        assert_eq!(Label { a: -2, b: 5 }.ascii(), "-2f_vc+5f_r");
    }

    #[test]
    fn whole_periods_fit_the_record() {
        assert_eq!(whole_periods_duration(1.0, 0.3), 3.0 * 0.3);
        // 3 periods of 0.1 s computed in floating point are 0.30000000000000004 s.
        assert_eq!(whole_periods_duration(0.3, 0.1), 3.0 * 0.1);
        // Shorter than one period: one period.
        assert_eq!(whole_periods_duration(0.05, 0.1), 0.1);
        assert_eq!(whole_periods_duration(2.0, f64::INFINITY), 2.0);
    }

    #[test]
    fn short_signals_have_no_spectrum() {
        let s = amplitude_spectrum(&[1.0], 10.0);
        assert!(s.amp.is_empty() && s.df.is_nan());
        assert!(find_peaks(&s, 1.0, 1.0, 5, 0.0).is_empty());
    }

    #[test]
    fn labels_read_back_what_ascii_writes() {
        for a in -5..=5 {
            for b in -5..=5 {
                let l = Label { a, b };
                if (a, b) != (0, 0) {
                    assert_eq!(l.ascii().parse::<Label>(), Ok(l), "{}", l.ascii());
                }
            }
        }
        assert_eq!("f_r - 2 f_vc".parse(), Ok(Label { a: -2, b: 1 }));
        for bad in ["", "f_x", "2", "f_vc+f_vc", "DC", "f_vc-", "xf_r"] {
            assert!(bad.parse::<Label>().is_err(), "{bad}");
        }
    }
}
