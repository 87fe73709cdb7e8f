//! The 0-1 test for chaos, correlation method (Gottwald & Melbourne, "On the
//! implementation of the 0-1 test for chaos", SIAM J. Appl. Dyn. Syst. 8 (2009)
//! 129-145).
//!
//! For a series `phi(j)`, `j = 1 .. N`, and a frequency `c` in `(0, pi)`, the
//! translation variables
//!
//! ```text
//! p_c(n) = sum_{j=1}^{n} phi(j) cos(j c),   q_c(n) = sum_{j=1}^{n} phi(j) sin(j c)
//! ```
//!
//! stay bounded for regular dynamics and behave like a Brownian motion for chaotic
//! dynamics. Their mean-square displacement, with the oscillating term that does not
//! grow removed (the "modified" `D_c`),
//!
//! ```text
//! M_c(n) = 1/(N - n) sum_{j=1}^{N-n} [p_c(j+n) - p_c(j)]^2 + [q_c(j+n) - q_c(j)]^2
//! D_c(n) = M_c(n) - (E phi)^2 (1 - cos n c) / (1 - cos c),
//! ```
//!
//! is computed for `n = 1 .. n_cut`, `n_cut = N / 10`, and
//! `K_c = corr(n, D_c(n))` (Pearson). `K` is the median of `K_c` over 100 values of
//! `c` drawn uniformly from `(pi/5, 4 pi/5)` by a fixed-seed splitmix64 generator,
//! the median discarding the few `c` in resonance with the signal. `K` near 0 means
//! regular (periodic or quasi-periodic), near 1 chaotic.
//!
//! `M_c` for all `n` at once: with `z(j) = p_c(j) + i q_c(j)`,
//! `sum_j |z(j+n) - z(j)|^2 = S_hi(n) + S_lo(n) - 2 Re sum_j z(j+n) conj z(j)`, the last
//! sum an autocorrelation done by FFT (zero-padded to `2N`), the first two prefix
//! sums of `|z|^2`. That is `O(N log N)` per `c` instead of `O(N n_cut)`.
//!
//! Caveats (the paper's): the series must not be oversampled (a stroboscopic section
//! is ideal), and noise makes `p, q` diffuse too, so a periodic section blurred by
//! solver error would score high. Rule out period-k by clustering first
//! ([`crate::dynamics::classify`] does).

use rustfft::{num_complex::Complex, FftPlanner};
use std::f64::consts::PI;

/// Number of values of `c` whose `K_c` are medianed.
pub(crate) const N_C: usize = 100;
/// Seed of the generator drawing `c`; fixed so that `K` is reproducible.
pub(crate) const C_SEED: u64 = 0x0123_4567_89ab_cdef;
/// Shortest series the test accepts (`n_cut = 10`).
pub const MIN_LEN: usize = 100;

/// `K` of the 0-1 test for `series` (see the module docs); `NaN` for fewer than
/// [`MIN_LEN`] values or a non-finite value, `0` for a constant series (its `D_c` is
/// identically zero: the most regular series there is).
pub(crate) fn zero_one_test(series: &[f64]) -> f64 {
    let n = series.len();
    if n < MIN_LEN || series.iter().any(|x| !x.is_finite()) {
        return f64::NAN;
    }
    if series.iter().all(|x| *x == series[0]) {
        return 0.0;
    }
    let mut rng = SplitMix64(C_SEED);
    let mut work = Workspace::new(n);
    let mut ks: Vec<f64> = (0..N_C)
        .map(|_| {
            let c = PI / 5.0 + 3.0 * PI / 5.0 * rng.next_unit();
            k_c_with(series, c, &mut work)
        })
        .collect();
    median(&mut ks)
}

/// The modified mean-square displacement `D_c(n)`, `n = 1 ..= n_cut`.
pub fn displacement(series: &[f64], c: f64) -> Vec<f64> {
    let mut w = Workspace::new(series.len());
    displacement_with(series, c, &mut w)
}

struct Workspace {
    fft: std::sync::Arc<dyn rustfft::Fft<f64>>,
    ifft: std::sync::Arc<dyn rustfft::Fft<f64>>,
    buf: Vec<Complex<f64>>,
}

impl Workspace {
    fn new(n: usize) -> Workspace {
        let mut planner = FftPlanner::new();
        Workspace {
            fft: planner.plan_fft_forward(2 * n),
            ifft: planner.plan_fft_inverse(2 * n),
            buf: vec![Complex::new(0.0, 0.0); 2 * n],
        }
    }
}

fn k_c_with(series: &[f64], c: f64, w: &mut Workspace) -> f64 {
    let d = displacement_with(series, c, w);
    let xi: Vec<f64> = (1..=d.len()).map(|n| n as f64).collect();
    correlation(&xi, &d)
}

fn displacement_with(series: &[f64], c: f64, w: &mut Workspace) -> Vec<f64> {
    let n = series.len();
    let n_cut = n / 10;
    let mean = series.iter().sum::<f64>() / n as f64;
    // z(j) for j = 1..N stored at index j-1.
    let mut z = Vec::with_capacity(n);
    let mut acc = Complex::new(0.0, 0.0);
    for (i, phi) in series.iter().enumerate() {
        let j = (i + 1) as f64;
        acc += Complex::from_polar(*phi, j * c);
        z.push(acc);
    }
    // prefix[k] = sum_{i<k} |z_i|^2
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for zi in &z {
        let last = *prefix.last().expect("non-empty");
        prefix.push(last + zi.norm_sqr());
    }
    // Autocorrelation r(m) = sum_i z(i+m) conj z(i) through |FFT|^2 of the padded z.
    w.buf[..n].copy_from_slice(&z);
    w.buf[n..].fill(Complex::new(0.0, 0.0));
    w.fft.process(&mut w.buf);
    for b in w.buf.iter_mut() {
        *b = Complex::new(b.norm_sqr(), 0.0);
    }
    w.ifft.process(&mut w.buf);
    let scale = 1.0 / (2 * n) as f64;
    (1..=n_cut)
        .map(|m| {
            let count = n - m;
            // sum over i = 0 .. N-m-1 of |z(i+m)|^2 and of |z(i)|^2
            let hi = prefix[n] - prefix[m];
            let lo = prefix[count];
            // The unnormalised inverse FFT of |Z|^2 at lag m is 2N sum_i z(i+m)
            // conj z(i); the padding keeps the circular sum from wrapping.
            let cross = w.buf[m].re * scale;
            let msd = (hi + lo - 2.0 * cross) / count as f64;
            let mf = m as f64;
            msd - mean * mean * (1.0 - (mf * c).cos()) / (1.0 - c.cos())
        })
        .collect()
}

/// Pearson correlation; 0 when either side has no variance.
fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        return 0.0;
    }
    sxy / (sxx * syy).sqrt()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// splitmix64 (Steele, Lea & Flood 2014): a tiny, fast, well-mixed generator,
/// enough for drawing test frequencies.
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    pub(crate) fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    //! References: the naive O(N n_cut) mean-square displacement, and series of
    //! known character (periodic, quasi-periodic, the fully chaotic logistic map).
    use super::*;
    use crate::dynamics::test_systems::logistic;

    fn naive_displacement(phi: &[f64], c: f64) -> Vec<f64> {
        let n = phi.len();
        let mean = phi.iter().sum::<f64>() / n as f64;
        let (mut p, mut q) = (vec![0.0; n], vec![0.0; n]);
        let (mut sp, mut sq) = (0.0, 0.0);
        for j in 0..n {
            let jc = (j + 1) as f64 * c;
            sp += phi[j] * jc.cos();
            sq += phi[j] * jc.sin();
            p[j] = sp;
            q[j] = sq;
        }
        (1..=n / 10)
            .map(|m| {
                let s: f64 = (0..n - m)
                    .map(|j| (p[j + m] - p[j]).powi(2) + (q[j + m] - q[j]).powi(2))
                    .sum();
                s / (n - m) as f64 - mean * mean * (1.0 - (m as f64 * c).cos()) / (1.0 - c.cos())
            })
            .collect()
    }

    #[test]
    fn fft_displacement_matches_the_naive_sum() {
        // The FFT route computes sum |z(j+n)|^2 + |z(j)|^2 - 2 Re(...) with terms of
        // size N max|z|^2 and a cancellation down to M_c; for this chaotic series
        // max|z|^2 ~ N and M_c(n) ~ n, so relative rounding ~ N eps * N / n ~ 1e-9 at
        // worst; allow 1e-8 of the largest value.
        let phi = logistic(4.0, 0.3, 1000, 100);
        for c in [0.7, 1.3, 2.4] {
            let fast = displacement(&phi, c);
            let slow = naive_displacement(&phi, c);
            let top = slow.iter().map(|v| v.abs()).fold(0.0, f64::max);
            assert_eq!(fast.len(), 100);
            for (m, (a, b)) in fast.iter().zip(&slow).enumerate() {
                assert!((a - b).abs() < 1e-8 * top, "c {c} n {}: {a} vs {b}", m + 1);
            }
        }
    }

    #[test]
    fn logistic_map_at_r4_is_chaotic() {
        // Fully developed chaos: G&M report K within a few 1e-3 of 1 for N ~ 1000s.
        let k = zero_one_test(&logistic(4.0, 0.3, 2000, 100));
        eprintln!("K logistic r=4: {k}");
        assert!(k > 0.9, "K = {k}");
    }

    #[test]
    fn periodic_series_are_regular() {
        // A period-4 orbit of the logistic map (r = 3.5) and a sampled continuous
        // periodic signal (sample step 0.37 of a period-2pi signal, not oversampled).
        let p4 = zero_one_test(&logistic(3.5, 0.3, 2000, 1000));
        let wave: Vec<f64> = (0..2000)
            .map(|j| {
                let t = 0.37 * f64::from(j);
                t.sin() + 0.4 * (2.0 * t + 0.5).cos()
            })
            .collect();
        let pw = zero_one_test(&wave);
        eprintln!("K period-4: {p4}, K periodic wave: {pw}");
        assert!(p4 < 0.1 && pw < 0.1, "K = {p4}, {pw}");
    }

    #[test]
    fn quasi_periodic_series_is_regular() {
        // Two incommensurate frequencies (1 and sqrt 2), sampled at 0.37.
        let qp: Vec<f64> = (0..2000)
            .map(|j| {
                let t = 0.37 * f64::from(j);
                t.sin() + 0.7 * (2f64.sqrt() * t).sin()
            })
            .collect();
        let k = zero_one_test(&qp);
        eprintln!("K quasi-periodic: {k}");
        assert!(k < 0.1, "K = {k}");
    }

    #[test]
    fn degenerate_series() {
        assert_eq!(zero_one_test(&[0.5; 500]), 0.0);
        assert!(zero_one_test(&[0.5; 50]).is_nan());
        let mut s = logistic(4.0, 0.3, 500, 0);
        s[7] = f64::NAN;
        assert!(zero_one_test(&s).is_nan());
    }

    #[test]
    fn splitmix_matches_its_reference_sequence() {
        // First outputs for seed 1234567, from the reference C implementation
        // (Vigna, prng.di.unimi.it/splitmix64.c).
        let mut r = SplitMix64(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
        assert_eq!(r.next_u64(), 9817491932198370423);
        let u = SplitMix64(1).next_unit();
        assert!((0.0..1.0).contains(&u));
    }
}
