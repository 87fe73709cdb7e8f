//! What kind of response a run shows: escape (free flight), equilibrium, period-k,
//! the forced two-frequency response, a torus of its own, or chaos. The paper judges
//! by eye; we measure.
//!
//! The evidence is the steady-state peak-to-peak range of Y, the Poincaré section of
//! Y at the forcing period `T_F` ([`crate::dynamics::poincare::SectionPeriod::Forcing`]), the
//! two largest Lyapunov exponents `lambda_1 >= lambda_2` of the `(q, q')` flow and
//! the error bar of `lambda_1` ([`super::exponents`]: QR on the variational
//! equations), the 0-1 test's `K` ([`crate::signal::zero_one`]), the lattice test of the
//! spectrum of Y ([`super::lattice`]: is every strong line a combination `a f_vc + b
//! f_r`?), and where the rotor was: its largest displacement `|q|` and the longest
//! stretch without a ball in contact. In this order:
//!
//! 0. **escape / free flight** when the rotor has left the bearing: `|q|` beyond
//!    [`escape_radius`] (`c/2 + ESCAPE_DEFORMATION_OF_BALL * D_b`, a deformation no
//!    real bearing survives, where the Hertz law no longer holds); the time without
//!    a ball in contact is reported beside it ([`Whereabouts`]), not used, since
//!    contact sampled 8 times per section period misses brief impacts;
//! 1. **equilibrium** when the range is below [`EQUILIBRIUM_RANGE_M`];
//! 2. **period-k** when the section repeats with period `k <= MAX_PERIOD`
//!    ([`poincare_period`]): at the forcing period a periodic response is a finite
//!    set of points, `k` of them for a response of period `k T_F`, each the same to
//!    within `PERIOD_TOL_REL * range + PERIOD_TOL_ABS_M`;
//! 3. **chaotic** when `lambda_1 > LYAPUNOV_CHAOS_PER_PERIOD * f_F` (separations
//!    grow by more than `e^0.01` per forcing period on average) and `lambda_1` stands
//!    [`CLEAR_SIGMAS`] error bars above 0; or when `K > K_CHAOS` and `lambda_1` is
//!    not negative (missing, or positive but small): `K` may tip a weak positive
//!    exponent, never overrule a contracting one, because solver noise on a
//!    long-period orbit also makes `K` large;
//! 4. **forced two-frequency** when every exponent is clearly negative (`lambda_1 <
//!    -TORUS_PER_PERIOD * f_F`, and [`CLEAR_SIGMAS`] error bars below 0) and every
//!    strong line of the spectrum lies on the lattice `a f_vc + b f_r`: the plain
//!    response to two incommensurate forcings (`Bn` irrational), a function of the
//!    two forcing phases that attracts its neighbours (issue 18);
//! 5. **torus** otherwise: a section that does not repeat, whose largest exponent is
//!    about 0 (a frequency of the rotor's own, the Neimark-Sacker torus of the
//!    paper's route to chaos), or that shows a strong line off the lattice. (A
//!    periodic orbit of period above `MAX_PERIOD T_F`, or a transient not yet
//!    decayed, also lands here: both show lines off the lattice.)
//!
//! The exponents are those of the `(q, q')` flow: the forcing phases are time, not
//! state, so a torus has `lambda_1 = 0` there, while the forced response has every
//! exponent negative (for the rotor about `-c/2m`). When `Bn` is irrational the
//! forcing section is the shaft period and never repeats exactly; then steps 3-5
//! decide. With `Bn` rational the forced response is periodic and step 2 finds it.
//! In a short record the lattice of 10 orders is denser than the bins and every
//! line lies on it ([`super::lattice`]); the exponent then decides alone.
//!
//! A regular verdict (equilibrium or period-k) beside an exponent above the chaos
//! threshold is a contradiction: a periodic orbit's exponent is <= 0. [`check`]
//! reports it as an [`Inconsistency`] instead of letting the verdict stand without
//! comment: either the section's tolerance is coarser than the chaos (a thin
//! strange attractor on a large orbit), or the exponent measures the solver's
//! noise rather than the dynamics (then a tighter `rel_tol` changes it).

use crate::dynamics::lattice::LatticeTest;
use std::fmt;

/// Steady-state peak-to-peak range of Y below which the rotor is at rest, m: ten
/// times the solver's default absolute tolerance (1e-3 nm). Motion that has decayed
/// below the absolute tolerance is not resolved; the integrator's steps then grow to
/// their stability limit and leave noise of a few tolerances (3.5 x on the damped
/// oscillator of the tests). 1e-11 m is still 1e-6 of a 10 µm gap.
pub const EQUILIBRIUM_RANGE_M: f64 = 1e-11;

/// Clustering tolerance of the section, relative to the range of Y. A periodic
/// section scatters by the solver's error (relative tolerance 1e-6 by default) and
/// by what is left of the transient; 1e-3 of the range is a thousand times that,
/// yet far below the spread of a quasi-periodic or chaotic section, which fills a
/// good fraction of the range. (A torus thinner than 1e-3 of the range would pass
/// for periodic: that is the resolution of this classifier.)
pub const PERIOD_TOL_REL: f64 = 1e-3;

/// Absolute part of the clustering tolerance, m: the noise floor of
/// [`EQUILIBRIUM_RANGE_M`], so that a nearly still response still clusters.
pub const PERIOD_TOL_ABS_M: f64 = 1e-11;

/// Largest period, in forcing periods, reported as period-k.
pub const MAX_PERIOD: usize = 32;

/// Chaos threshold on the largest Lyapunov exponent per forcing period (nats). A
/// regular response has exponent <= 0 exactly; a finite-time estimate over `n`
/// forcing periods is off by `O(1) / n` per period, below 0.01 for the few hundred
/// periods a sweep averages over. The rotor's chaotic responses are far above it:
/// the paper's set at 3000 rpm measures lambda = 34 1/s = 1.4 per forcing period
/// (f_F = 25 Hz).
pub const LYAPUNOV_CHAOS_PER_PERIOD: f64 = 0.01;

/// How far below 0, per forcing period (nats), the largest exponent must lie for
/// every exponent to count as clearly negative (the forced response); above it the
/// exponent is about 0 (a torus). A finite-time estimate of an exponent that is 0
/// exactly is off by about `ln(stretch) / n` per period over `n` periods, the
/// stretch being the largest distortion of the tangent along the torus: within 0.1
/// for the few tens of periods a sweep observes. The rotor's forced response lies
/// far below: `-c/2m = -54.8 1/s` is -0.55 per period even at 6000 rpm (f_F = f_r
/// = 100 Hz, the shortest forcing period of the sweeps).
pub const TORUS_PER_PERIOD: f64 = 0.1;

/// Error bars (standard errors of `lambda_1`, [`super::exponents`]) by which an
/// exponent must clear 0 to count as positive (chaos) or clearly negative (the
/// forced response): two, a chance of 2.3 % for a normal scatter. Three would be
/// surer, but a sweep observes 60 VC periods, and a chaotic rotor's growth scatters
/// so much from one period to the next that its exponent is then known to about a
/// third (3000 rpm with the paper's set: 38 +- 13 1/s): three error bars would call
/// it a torus.
pub const CLEAR_SIGMAS: f64 = 2.0;

/// `K` of the 0-1 test above which the series counts as chaotic: midway between
/// the test's two limits 0 and 1 (Gottwald & Melbourne's own cut).
pub const K_CHAOS: f64 = 0.5;

/// Ball deformation, as a fraction of the ball diameter `D_b`, beyond which the
/// rotor has left the bearing. The elastic deformation at a steel ball bearing's
/// static load rating (4.2 GPa contact stress, ISO 76, where the permanent dent is
/// already 1e-4 D_b) is about 0.6 % of D_b (the paper's bearing: 37 µm for a 3 kN
/// ball load); 1 % is more than twice that load. No real bearing runs there, and
/// the Hertz law of eq. (9), for contacts small beside the ball, no longer
/// describes it. The paper's bearing: 64 µm, six gaps.
pub const ESCAPE_DEFORMATION_OF_BALL: f64 = 0.01;

/// The largest `|q|` at which the bearing still holds the rotor, m: the clearance
/// `c/2` plus [`ESCAPE_DEFORMATION_OF_BALL`] of the ball diameter `D_b` (both m).
pub fn escape_radius(gap: f64, ball_diameter: f64) -> f64 {
    0.5 * gap + ESCAPE_DEFORMATION_OF_BALL * ball_diameter
}

/// The kind of response.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Regime {
    /// The rotor left the bearing (deformed the balls beyond
    /// [`ESCAPE_DEFORMATION_OF_BALL`]) or flew free of every ball for a whole
    /// forcing period: not a state of the bearing the model describes.
    Escape,
    /// At rest: the motion settles on the static equilibrium.
    Equilibrium,
    /// Period `period` forcing periods.
    Periodic {
        /// The period, in forcing periods.
        period: u32,
    },
    /// The plain response to two incommensurate forcings: quasi-periodic, every
    /// line a combination `a f_vc + b f_r`, every exponent clearly negative.
    ForcedTwoFrequency,
    /// A torus of the rotor's own: quasi-periodic with a frequency that is no
    /// combination of the forcing's, or a largest exponent about 0.
    Torus,
    /// Chaotic: a largest Lyapunov exponent clearly positive.
    Chaotic,
}

impl Regime {
    /// Short name for CSV columns: `ESC`, `E`, `P1`, `P2`, ..., `F2`, `T`, `C`
    /// ([`CLASS_CODES`] says what each means).
    pub fn short_name(&self) -> String {
        match self {
            Regime::Escape => "ESC".into(),
            Regime::Equilibrium => "E".into(),
            Regime::Periodic { period } => format!("P{period}"),
            Regime::ForcedTwoFrequency => "F2".into(),
            Regime::Torus => "T".into(),
            Regime::Chaotic => "C".into(),
        }
    }

    /// The regime a [`Self::short_name`] names (the period of `Pk` included);
    /// `None` for anything else.
    pub fn from_short_name(code: &str) -> Option<Regime> {
        Some(match code {
            "ESC" => Regime::Escape,
            "E" => Regime::Equilibrium,
            "F2" => Regime::ForcedTwoFrequency,
            "T" => Regime::Torus,
            "C" => Regime::Chaotic,
            p => Regime::Periodic {
                period: p.strip_prefix('P')?.parse().ok().filter(|k| *k > 0)?,
            },
        })
    }

    /// At rest, periodic, or the forced two-frequency response: the paper's "S"
    /// (relatively stable) regions, where the rotor follows its forcing; "U" (a
    /// torus of its own or chaos, and an escape) otherwise. With `Bn` irrational the
    /// forced response is never periodic, and it is what the paper's "periodic"
    /// regions are.
    pub fn is_stable(&self) -> bool {
        matches!(
            self,
            Regime::Equilibrium | Regime::Periodic { .. } | Regime::ForcedTwoFrequency
        )
    }
}

/// The class codes of [`Regime::short_name`] and what each means, for the help
/// texts and the outputs that use the codes.
pub const CLASS_CODES: &[(&str, &str)] = &[
    ("ESC", "escape / free flight: the rotor left the bearing (|q| beyond the clearance plus 1 % of the ball diameter, a ball deformation no bearing survives)"),
    ("E", "equilibrium: at rest (peak-to-peak Y below 1e-11 m)"),
    ("Pk", "period-k: the section at the forcing period repeats every k forcing periods (P1, P2, ..., P32)"),
    ("F2", "forced two-frequency: the plain response to the incommensurate f_r and f_vc; the section does not repeat, every strong spectral line is a f_vc + b f_r (|a|, |b| <= 10, within 2 bins), both Lyapunov exponents below -0.1 per forcing period"),
    ("T", "torus: quasi-periodic with a frequency of its own (a strong line off the lattice a f_vc + b f_r, or a largest Lyapunov exponent about 0: above -0.1 per forcing period); also a period above 32 or an undecayed transient"),
    ("C", "chaotic: nearby trajectories separate (largest Lyapunov exponent above 0.01 per forcing period and 2 error bars above 0, or the 0-1 test's K above 0.5)"),
];

/// [`CLASS_CODES`] on one line: `ESC = escape / ...; E = ...`.
#[cfg(test)]
pub(crate) fn class_codes_text() -> String {
    CLASS_CODES
        .iter()
        .map(|(code, what)| format!("{code} = {what}"))
        .collect::<Vec<_>>()
        .join("; ")
}

impl fmt::Display for Regime {
    /// `escape / free flight`, `equilibrium`, `period-2`, `forced two-frequency`,
    /// `torus`, `chaotic`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Regime::Escape => f.write_str("escape / free flight"),
            Regime::Equilibrium => f.write_str("equilibrium"),
            Regime::Periodic { period } => write!(f, "period-{period}"),
            Regime::ForcedTwoFrequency => f.write_str("forced two-frequency"),
            Regime::Torus => f.write_str("torus"),
            Regime::Chaotic => f.write_str("chaotic"),
        }
    }
}

/// The smallest `k <= max_period` such that the section is `k`-periodic: for every
/// phase `r < k`, the points `p[r], p[r + k], p[r + 2k], ...` all lie within `tol` of
/// each other (their span is at most `tol`). That is stricter than
/// `|p[j + k] - p[j]| <= tol` for all `j`, which a slow drift passes. `k` is only
/// tried when there are at least two full repeats, `points.len() >= 2k`, so that
/// every phase is compared at least once. `None` when no such `k`.
pub fn poincare_period(points: &[f64], tol: f64, max_period: usize) -> Option<usize> {
    (1..=max_period)
        .take_while(|k| points.len() >= 2 * k)
        .find(|&k| {
            (0..k).all(|r| {
                let (lo, hi) = points[r..]
                    .iter()
                    .step_by(k)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        (lo.min(*p), hi.max(*p))
                    });
                hi - lo <= tol
            })
        })
}

/// Peak-to-peak range of a signal (0 for an empty one).
#[cfg(test)]
pub(crate) fn peak_to_peak(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    hi - lo
}

/// What [`classify`] judges by (see the module docs for how each is obtained).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Evidence {
    /// Y at the forcing period after the transient, m.
    pub section: Vec<f64>,
    /// Peak-to-peak range of Y in the steady state, m.
    pub signal_range: f64,
    /// `K` of the 0-1 test (`NaN` when not measured).
    pub k01: f64,
    /// Largest Lyapunov exponent `lambda_1`, 1/s (`NaN` when not measured).
    pub lyapunov: f64,
    /// The second `lambda_2 <= lambda_1`, 1/s (`NaN` when not measured).
    pub lyapunov_2: f64,
    /// Standard error of `lambda_1`, 1/s (`NaN` when not known: then the exponent
    /// counts as exact).
    pub lyapunov_error: f64,
    /// The lattice test of the spectrum of Y (`None` when not made: then the
    /// exponent decides alone).
    pub lattice: Option<LatticeTest>,
    /// `f_F = 1 / T_F`, the frequency of the section, Hz.
    pub forcing_frequency_hz: f64,
    /// Whether anything forces the system. An unforced damped system (the rotor at
    /// n = 0: no unbalance, no cage motion) can only settle, so a response that does
    /// not separate nearby trajectories is an equilibrium still being approached,
    /// not a torus.
    pub forced: bool,
    /// Where the rotor was (see [`Whereabouts`]).
    pub whereabouts: Whereabouts,
}

/// Where the rotor went during an observation, sampled at its instants: what tells
/// a rotor the bearing carries from one that left it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Whereabouts {
    /// Largest `|q|` seen, m.
    pub displacement_max_m: f64,
    /// [`escape_radius`] of the bearing, m.
    pub escape_radius_m: f64,
    /// Longest stretch between two instants with a ball in contact (from the start
    /// or to the end of the observation when the first or last had none), s: the
    /// whole observation when no instant had one.
    pub contact_free_s: f64,
    /// Whether any sampled instant had a ball in contact. A rotor at the edge of a
    /// wide clearance touches the passing balls in brief impacts that fall between
    /// the samples (8 per section period), so a long gap between sampled contacts is
    /// no free flight; a rotor no sample finds in contact is.
    pub touched: bool,
}

impl Whereabouts {
    /// A rotor in the bearing: always in contact, never beyond the escape radius.
    pub const HELD: Whereabouts = Whereabouts {
        displacement_max_m: 0.0,
        escape_radius_m: f64::INFINITY,
        contact_free_s: 0.0,
        touched: true,
    };

    /// Whether the rotor left the bearing: beyond the escape radius, or no longer a
    /// number. The time without contact is reported, not used: at the edge of a wide
    /// clearance (the calibrated sets' 40-60 µm) the rotor touches the passing balls
    /// in impacts between the samples, and sampled contact called those free flight
    /// (`_forcing_period`, s, is for the rule once contact is tracked between samples).
    pub fn escaped(&self, _forcing_period: f64) -> bool {
        self.displacement_max_m > self.escape_radius_m || !self.displacement_max_m.is_finite()
    }
}

/// The clustering tolerance for a response of peak-to-peak range `range`, m.
pub fn cluster_tolerance(range: f64) -> f64 {
    PERIOD_TOL_REL * range + PERIOD_TOL_ABS_M
}

/// The regime the evidence shows (see the module docs for the rules).
pub fn classify(e: &Evidence) -> Regime {
    if e.whereabouts.escaped(1.0 / e.forcing_frequency_hz) {
        return Regime::Escape;
    }
    if e.signal_range < EQUILIBRIUM_RANGE_M {
        return Regime::Equilibrium;
    }
    // NaN compares false: an unforced run without an exponent is not called settled.
    if !e.forced && e.lyapunov < 0.0 {
        return Regime::Equilibrium;
    }
    if let Some(k) = poincare_period(&e.section, cluster_tolerance(e.signal_range), MAX_PERIOD) {
        return Regime::Periodic { period: k as u32 };
    }
    let lambda_per_period = e.lyapunov / e.forcing_frequency_hz;
    // A missing error bar counts as none.
    let bar = if e.lyapunov_error.is_nan() {
        0.0
    } else {
        CLEAR_SIGMAS * e.lyapunov_error
    };
    if lambda_per_period > LYAPUNOV_CHAOS_PER_PERIOD && e.lyapunov > bar {
        return Regime::Chaotic;
    }
    // NaN compares false: a missing exponent does not block K.
    let contracting = e.lyapunov < 0.0;
    if e.k01 > K_CHAOS && !contracting {
        return Regime::Chaotic;
    }
    // NaN compares false: a missing exponent is not clearly negative.
    let clearly_negative = lambda_per_period < -TORUS_PER_PERIOD && e.lyapunov < -bar;
    let on_lattice = e.lattice.is_none_or(|l| l.off.is_none());
    if clearly_negative && on_lattice {
        Regime::ForcedTwoFrequency
    } else {
        Regime::Torus
    }
}

/// Lyapunov exponent per forcing period (nats) above which a regular verdict is
/// contradicted: ten times the chaos threshold [`LYAPUNOV_CHAOS_PER_PERIOD`], far
/// beyond what a finite average does to an exponent that is <= 0 (at a bifurcation,
/// where the exponent crosses 0, the estimate stays within about the threshold),
/// yet below any real chaos of the rotor (1.4 per period at 3000 rpm).
pub(crate) const INCONSISTENT_PER_PERIOD: f64 = 10.0 * LYAPUNOV_CHAOS_PER_PERIOD;

/// [`Inconsistency::solver_noise_ratio`] above which the exponent may be the
/// solver's noise: the errors the step control allows, 1/100 of the shadow's
/// separation, no longer negligible beside it ([`super::lyapunov`]).
pub const NOISE_RATIO_SUSPECT: f64 = 0.01;

/// A regular verdict that the exponent contradicts (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Inconsistency {
    /// The largest Lyapunov exponent over the forcing frequency, nats per forcing
    /// period.
    pub lyapunov_per_forcing_period: f64,
    /// The error the solver's step control allows on this orbit (its relative
    /// tolerance times the largest state component in the shadow's norm,
    /// [`crate::dynamics::lyapunov::rotor_scale`]), over the shadow's separation `d0`
    /// (dimensionless). Above [`NOISE_RATIO_SUSPECT`] the exponent may be noise.
    pub solver_noise_ratio: f64,
    /// The run's relative tolerance (dimensionless).
    pub rel_tol: f64,
}

impl Inconsistency {
    /// The code of the flag in a CSV column.
    pub const CODE: &'static str = "regular-but-lambda-positive";

    /// Whether the solver's noise may explain the exponent.
    pub(crate) fn noise_suspected(&self) -> bool {
        self.solver_noise_ratio > NOISE_RATIO_SUSPECT
    }
}

impl fmt::Display for Inconsistency {
    /// Why the verdict is in doubt and what to try.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "inconsistent: the section repeats, yet nearby trajectories separate by {:+.2} \
             per forcing period (above {INCONSISTENT_PER_PERIOD}; a periodic orbit has <= 0); ",
            self.lyapunov_per_forcing_period
        )?;
        if self.noise_suspected() {
            write!(
                f,
                "the solver's allowed error here is {:.2} of the exponent's separation, so the \
                 exponent may be solver noise: rerun with a smaller rel_tol (about {:.0e})",
                self.solver_noise_ratio,
                self.rel_tol * NOISE_RATIO_SUSPECT / self.solver_noise_ratio
            )
        } else {
            f.write_str(
                "the chaos may be finer than the section's tolerance (1e-3 of the range of Y): \
                 try --section forcing and more samples, or a sweep around this point",
            )
        }
    }
}

/// The contradiction between a regular `regime` and the evidence's exponent, if
/// there is one; `solver_noise_ratio` and `rel_tol` as in [`Inconsistency`].
pub fn check(
    e: &Evidence,
    regime: Regime,
    (solver_noise_ratio, rel_tol): (f64, f64),
) -> Option<Inconsistency> {
    let per_period = e.lyapunov / e.forcing_frequency_hz;
    let regular = matches!(regime, Regime::Equilibrium | Regime::Periodic { .. });
    // NaN compares false: a missing exponent contradicts nothing.
    (regular && per_period > INCONSISTENT_PER_PERIOD).then_some(Inconsistency {
        lyapunov_per_forcing_period: per_period,
        solver_noise_ratio,
        rel_tol,
    })
}

#[cfg(test)]
mod tests {
    //! Known answers: the logistic map's period-doubling cascade and its fully
    //! chaotic r = 4 (exponent ln 2 per iterate), damped and forced linear
    //! oscillators (analytic steady states, exponent -zeta w), and a linear
    //! oscillator forced at two incommensurate frequencies (a torus).
    use super::*;
    use crate::dynamics::test_systems::largest_lyapunov;
    use crate::dynamics::test_systems::logistic;
    use crate::signal::zero_one::zero_one_test;
    use crate::solver::{Dopri5, Dopri5Params, System};
    use std::f64::consts::PI;

    #[test]
    fn logistic_cascade_periods() {
        // After 2000 iterates the orbits have converged to double precision (the
        // multipliers are |f'| < 0.9 on these cycles), so a 1e-9 tolerance is ample.
        assert_eq!(
            poincare_period(&logistic(2.8, 0.3, 64, 2000), 1e-9, 32),
            Some(1)
        );
        assert_eq!(
            poincare_period(&logistic(3.2, 0.3, 64, 2000), 1e-9, 32),
            Some(2)
        );
        assert_eq!(
            poincare_period(&logistic(3.5, 0.3, 64, 2000), 1e-9, 32),
            Some(4)
        );
        assert_eq!(
            poincare_period(&logistic(3.56, 0.3, 64, 2000), 1e-9, 32),
            Some(8)
        );
        assert_eq!(
            poincare_period(&logistic(4.0, 0.3, 64, 2000), 1e-9, 32),
            None
        );
    }

    #[test]
    fn period_needs_two_repeats_and_no_drift() {
        assert_eq!(poincare_period(&[1.0, 2.0, 1.0], 1e-9, 8), None);
        assert_eq!(poincare_period(&[1.0, 2.0, 1.0, 2.0], 1e-9, 8), Some(2));
        assert_eq!(poincare_period(&[], 1e-9, 8), None);
        // Each step 0.5 tol, 100 steps: |p[j+1] - p[j]| <= tol everywhere, but the
        // points span 50 tol; this is a drift, not a fixed point.
        let drift: Vec<f64> = (0..100).map(|j| 0.5e-6 * f64::from(j)).collect();
        assert_eq!(poincare_period(&drift, 1e-6, 8), None);
    }

    /// x'' + 2 zeta w x' + w^2 x = sum_i f_i cos(W_i t).
    struct Oscillator {
        zeta: f64,
        w: f64,
        forcing: Vec<(f64, f64)>,
    }
    impl System<2> for Oscillator {
        fn rhs(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
            let f: f64 = self
                .forcing
                .iter()
                .map(|(a, big_w)| a * (big_w * t).cos())
                .sum();
            dy[0] = y[1];
            dy[1] = f - 2.0 * self.zeta * self.w * y[1] - self.w * self.w * y[0];
        }
    }

    /// Evidence from a run of `osc`: transient to `t_ss`, then the section at
    /// `period` (n points), the range from 20 samples per section period, K from
    /// the section, lambda over the same stretch.
    fn evidence(osc: &Oscillator, t_ss: f64, period: f64, n: usize) -> Evidence {
        let p = Dopri5Params::new(1e-10, [1e-13; 2]).unwrap();
        let mut s = Dopri5::new(osc, p, 0.0, [1.0, 0.0]);
        let y_ss = s.advance_to(osc, t_ss).unwrap();
        let mut section = vec![];
        let mut y = vec![];
        for k in 0..n {
            for j in 0..20 {
                let t = t_ss + (k as f64 + f64::from(j) / 20.0) * period;
                let v = s.advance_to(osc, t).unwrap()[0];
                if j == 0 {
                    section.push(v);
                }
                y.push(v);
            }
        }
        let lyap = largest_lyapunov(osc, p, (t_ss, y_ss), [1.0, osc.w], 1e-6, period, n);
        Evidence {
            k01: zero_one_test(&section),
            signal_range: peak_to_peak(&y),
            section,
            lyapunov: lyap.exponent,
            lyapunov_2: f64::NAN,
            lyapunov_error: f64::NAN,
            lattice: None,
            forcing_frequency_hz: 1.0 / period,
            forced: !osc.forcing.is_empty(),
            whereabouts: Whereabouts::HELD,
        }
    }

    #[test]
    fn damped_oscillator_comes_to_rest() {
        // zeta w = 1.26 1/s: by t = 40 s the motion is e^-50 ~ 2e-22 of the start;
        // what the run shows is the solver's noise at its absolute tolerance 1e-13
        // (measured 3.5e-13), and that is below the floor.
        let osc = Oscillator {
            zeta: 0.2,
            w: 2.0 * PI,
            forcing: vec![],
        };
        let e = evidence(&osc, 40.0, 1.0, 200);
        assert!(e.signal_range < 10.0 * 1e-13, "{}", e.signal_range);
        assert_eq!(classify(&e), Regime::Equilibrium);
        // Observed early (t = 2 s, still e^-2.5 of the start: far above the floor),
        // the unforced decay is an equilibrium being approached ...
        let early = evidence(&osc, 2.0, 1.0, 10);
        assert!(early.signal_range > 1e-3 && early.lyapunov < 0.0);
        assert_eq!(classify(&early), Regime::Equilibrium);
        // ... while the same non-repeating, contracting section of a forced system
        // would be its forced two-frequency response (the exponent, -1.26 1/s, is
        // -1.26 per 1 s period: clearly negative; no spectrum to contradict it).
        let as_if_forced = Evidence {
            forced: true,
            ..early
        };
        assert_eq!(classify(&as_if_forced), Regime::ForcedTwoFrequency);
    }

    #[test]
    fn forced_oscillator_is_period_1_and_subharmonic_forcing_period_2() {
        // zeta w = 1.26 1/s, transient to 40 s: what is left (~1e-22) is far below
        // the tolerance 1e-3 x range. Forcing at W = 3 rad/s, section at 2 pi / W.
        let big_w = 3.0;
        let osc = Oscillator {
            zeta: 0.2,
            w: 2.0 * PI,
            forcing: vec![(10.0, big_w)],
        };
        let e = evidence(&osc, 40.0, 2.0 * PI / big_w, 200);
        assert!(e.lyapunov < 0.0);
        assert_eq!(classify(&e), Regime::Periodic { period: 1 });
        // Adding W/2: sampled at 2 pi / W the section alternates.
        let osc2 = Oscillator {
            forcing: vec![(10.0, big_w), (10.0, big_w / 2.0)],
            ..osc
        };
        let e2 = evidence(&osc2, 40.0, 2.0 * PI / big_w, 200);
        assert_eq!(classify(&e2), Regime::Periodic { period: 2 });
        assert_eq!(classify(&e2).to_string(), "period-2");
    }

    #[test]
    fn without_an_exponent_or_a_spectrum_the_forced_response_is_not_claimed() {
        // Forcing at W and sqrt(2) W, section at 2 pi / W: the points trace the
        // sqrt(2) W component's circle and never repeat; K near 0. With the exponent
        // (-zeta w = -1.26 1/s, -2.6 per forcing period) it is the forced
        // two-frequency response; without it nothing says every exponent is
        // negative, and it is called a torus.
        let big_w = 3.0;
        let osc = Oscillator {
            zeta: 0.2,
            w: 2.0 * PI,
            forcing: vec![(10.0, big_w), (10.0, 2f64.sqrt() * big_w)],
        };
        let e = evidence(&osc, 40.0, 2.0 * PI / big_w, 400);
        assert!(e.k01 < 0.1, "K = {}", e.k01);
        assert_eq!(classify(&e), Regime::ForcedTwoFrequency);
        let e = Evidence {
            lyapunov: f64::NAN,
            ..e
        };
        assert_eq!(classify(&e), Regime::Torus);
    }

    /// The rule of each class on one set of evidence, changed one piece at a time:
    /// a forced two-frequency response (lambda_1 = -2 per period, error 0.01 per
    /// period, every line on the lattice).
    #[test]
    fn each_piece_of_evidence_moves_the_class_as_documented() {
        use crate::dynamics::lattice::{LatticeTest, OffLattice};
        let on = LatticeTest {
            lines: 4,
            off: None,
            coverage: 0.3,
        };
        let base = Evidence {
            section: (0..100).map(|k| (0.7 * f64::from(k)).sin()).collect(),
            signal_range: 2.0,
            k01: 0.02,
            lyapunov: -2.0,
            lyapunov_2: -2.5,
            lyapunov_error: 0.01,
            lattice: Some(on),
            forcing_frequency_hz: 1.0,
            forced: true,
            whereabouts: Whereabouts::HELD,
        };
        assert_eq!(classify(&base), Regime::ForcedTwoFrequency);
        // A strong line off the lattice: a frequency of its own.
        let off = Evidence {
            lattice: Some(LatticeTest {
                off: Some(OffLattice {
                    freq_hz: 0.3,
                    relative: 0.2,
                    bins: 5.0,
                }),
                ..on
            }),
            ..base.clone()
        };
        assert_eq!(classify(&off), Regime::Torus);
        // lambda_1 about 0 (above -0.1 per period), or not clearly below 0 against
        // its error bar: a torus.
        let flat = Evidence {
            lyapunov: -0.05,
            ..base.clone()
        };
        assert_eq!(classify(&flat), Regime::Torus);
        let blurred = Evidence {
            lyapunov: -0.2,
            lyapunov_error: 0.1,
            ..base.clone()
        };
        assert_eq!(classify(&blurred), Regime::Torus);
        // Positive beyond the threshold and its error bar: chaos; within two error
        // bars of 0: not yet.
        let growing = Evidence {
            lyapunov: 0.05,
            ..base.clone()
        };
        assert_eq!(classify(&growing), Regime::Chaotic);
        let unsure = Evidence {
            lyapunov_error: 0.03,
            ..growing
        };
        assert_eq!(classify(&unsure), Regime::Torus);
        // No lattice test: the exponent decides alone.
        let blind = Evidence {
            lattice: None,
            ..base
        };
        assert_eq!(classify(&blind), Regime::ForcedTwoFrequency);
    }

    /// Issue 18's three systems with known answers, each through the whole
    /// evidence (section, exponents and their error bar, spectrum and lattice),
    /// classified differently: the linear oscillator forced at 1 and sqrt 2 rad/s
    /// (forced two-frequency, lambda_1 = lambda_2 = -zeta w), the forced van der Pol
    /// oscillator drifting (torus, lambda_1 = 0), Ueda's Duffing oscillator (chaos).
    #[test]
    fn the_three_test_systems_are_forced_torus_and_chaos() {
        use crate::dynamics::test_systems::{forced_evidence, Forced2, Oscillator};
        let two_pi = 2.0 * PI;

        // x'' + 2 zeta w x' + w^2 x = cos t + cos(sqrt 2 t), zeta w = 0.1 1/s.
        // Exponents: the real part of the eigenvalues, -zeta w, twice (the forcing
        // does not enter the variational equations). Transient 400 s (e^-40), then
        // 300 shaft periods (2 pi s each, 10 of them warm-up). For a linear system
        // the renormalised growth telescopes: each exponent is off by at most
        // ln cond(V) / T, V the eigenvectors in the scaled norm (cond 1.106 for
        // zeta = 0.1, w = 1: 5.5e-5 1/s over T = 1816 s); 1e-4 is that and the
        // solver's share. (Measured: -0.099983 and -0.100017.)
        let (zeta, w) = (0.1, 1.0);
        let linear = Forced2 {
            kind: Oscillator::Linear { zeta, w },
            forcing: vec![(1.0, 1.0), (1.0, 2f64.sqrt())],
        };
        let f1 = 1.0 / two_pi;
        let (e, ex) = forced_evidence(
            &linear,
            [0.0; 2],
            200.0 * two_pi,
            two_pi,
            300,
            (2f64.sqrt() * f1, f1),
        );
        eprintln!("linear: {ex:?}, lattice {:?}, K = {}", e.lattice, e.k01);
        for l in &ex.values {
            assert!((l + zeta * w).abs() < 1e-4, "{ex:?}");
        }
        let lat = e.lattice.unwrap();
        assert!(
            lat.off.is_none() && lat.lines >= 2 && lat.coverage < 0.9,
            "{lat:?}"
        );
        assert_eq!(classify(&e), Regime::ForcedTwoFrequency);

        // x'' - mu (1 - x^2) x' + x = A cos(W t), mu = 0.2, A = 0.1, W = 1.15: the
        // limit cycle (near 1 rad/s, amplitude 2) is too strong for the weak forcing
        // to entrain; the response drifts on a torus. Checked by the spectrum: a
        // strong line off the lattice of multiples of W / 2 pi (the free
        // oscillation, the strongest line, at 0.999 rad/s), and the exponent: 0
        // along the drift (finite-time estimate within 0.005 per forcing period over
        // 400 periods, 50 times below the torus threshold; measured 1.2e-4); the
        // second is the limit cycle's attraction, about -mu (measured -0.197).
        let vdp = Forced2 {
            kind: Oscillator::VanDerPol { mu: 0.2 },
            forcing: vec![(0.1, 1.15)],
        };
        let tw = two_pi / 1.15;
        let fw = 1.15 / two_pi;
        let (e, ex) = forced_evidence(&vdp, [2.0, 0.0], 100.0 * tw, tw, 400, (fw, fw));
        eprintln!(
            "van der Pol: {ex:?}, lattice {:?}, K = {}",
            e.lattice, e.k01
        );
        let off = e
            .lattice
            .unwrap()
            .off
            .expect("the free oscillation is off the lattice");
        assert!(
            off.relative > 0.5 && (off.freq_hz * two_pi - 1.0).abs() < 0.1,
            "{off:?}"
        );
        assert!((ex.values[0] * tw).abs() < 0.005, "{ex:?}");
        assert!(ex.values[1] * tw < -0.5, "{ex:?}");
        assert_eq!(classify(&e), Regime::Torus);

        // x'' + 0.05 x' + x^3 = 7.5 cos t (Ueda 1979): chaotic, largest exponent
        // about 0.1 1/s (0.10-0.11 in the literature, e.g. Ueda's "Japanese
        // attractor"); the sum of the two is the divergence, -0.05, exactly (to the
        // solver's error, 1e-10 relative). Over 1000 forcing periods the estimate is
        // within 0.02 of it (measured 0.1044 +- 0.0038, and -0.1544).
        let ueda = Forced2 {
            kind: Oscillator::Duffing { k: 0.05 },
            forcing: vec![(7.5, 1.0)],
        };
        let (e, ex) = forced_evidence(&ueda, [2.5, 0.0], 100.0 * two_pi, two_pi, 1000, (f1, f1));
        eprintln!("Ueda: {ex:?}, lattice {:?}, K = {}", e.lattice, e.k01);
        assert!((ex.values[0] - 0.1).abs() < 0.02, "{ex:?}");
        assert!((ex.values[0] + ex.values[1] + 0.05).abs() < 1e-5, "{ex:?}");
        assert!(ex.values[0] > CLEAR_SIGMAS * ex.error, "{ex:?}");
        assert_eq!(classify(&e), Regime::Chaotic);
    }

    #[test]
    fn logistic_map_at_r4_is_chaotic() {
        // One iterate per "forcing period" of 1 s. The exponent is measured along the
        // orbit as the mean of ln |f'(x)| = ln |4 (1 - 2x)|; for r = 4 it is ln 2
        // exactly (the map is conjugate to the tent map), and 2000 iterates give it
        // within 0.05 (the sum's fluctuation ~ pi / sqrt(2000 * 6)); that is 69 times
        // the chaos threshold. K is measured.
        let section = logistic(4.0, 0.3, 2000, 2000);
        let lyapunov = section
            .iter()
            .map(|x| (4.0 * (1.0 - 2.0 * x)).abs().ln())
            .sum::<f64>()
            / section.len() as f64;
        assert!((lyapunov - 2f64.ln()).abs() < 0.05, "lambda = {lyapunov}");
        let e = Evidence {
            signal_range: peak_to_peak(&section),
            k01: zero_one_test(&section),
            section,
            lyapunov,
            lyapunov_2: f64::NAN,
            lyapunov_error: f64::NAN,
            lattice: None,
            forcing_frequency_hz: 1.0,
            forced: true,
            whereabouts: Whereabouts::HELD,
        };
        eprintln!("logistic r = 4: K = {}", e.k01);
        assert_eq!(classify(&e), Regime::Chaotic);
        // Either indicator alone suffices: K alone (no exponent) ...
        let k_only = Evidence {
            lyapunov: f64::NAN,
            ..e.clone()
        };
        assert_eq!(classify(&k_only), Regime::Chaotic);
        // ... the exponent alone (K not measured) ...
        let l_only = Evidence {
            k01: f64::NAN,
            ..e.clone()
        };
        assert_eq!(classify(&l_only), Regime::Chaotic);
        // ... but K does not overrule a contracting exponent.
        let contracting = Evidence {
            lyapunov: -0.1,
            ..e
        };
        assert_eq!(classify(&contracting), Regime::Torus);
    }

    #[test]
    fn names() {
        let p3 = Regime::Periodic { period: 3 };
        assert_eq!(p3.to_string(), "period-3");
        assert_eq!(p3.short_name(), "P3");
        assert_eq!(Regime::Equilibrium.to_string(), "equilibrium");
        assert_eq!(
            Regime::ForcedTwoFrequency.to_string(),
            "forced two-frequency"
        );
        assert_eq!(Regime::Torus.to_string(), "torus");
        assert_eq!(Regime::Chaotic.to_string(), "chaotic");
        assert_eq!(Regime::ForcedTwoFrequency.short_name(), "F2");
        assert_eq!(Regime::Torus.short_name(), "T");
        for r in [
            Regime::Escape,
            Regime::Equilibrium,
            p3,
            Regime::ForcedTwoFrequency,
            Regime::Torus,
            Regime::Chaotic,
        ] {
            assert_eq!(Regime::from_short_name(&r.short_name()), Some(r));
        }
        for bad in ["QP", "P", "P0", "Px", ""] {
            assert_eq!(Regime::from_short_name(bad), None, "{bad}");
        }
        assert_eq!(Regime::Chaotic.short_name(), "C");
        assert_eq!(Regime::Equilibrium.short_name(), "E");
    }

    #[test]
    fn stable_is_equilibrium_or_periodic() {
        assert!(Regime::Equilibrium.is_stable());
        assert!(Regime::Periodic { period: 4 }.is_stable());
        assert!(Regime::ForcedTwoFrequency.is_stable());
        assert!(!Regime::Torus.is_stable());
        assert!(!Regime::Chaotic.is_stable());
        assert!(!Regime::Escape.is_stable());
    }

    #[test]
    fn escape_has_its_names_and_every_code_is_documented() {
        assert_eq!(Regime::Escape.to_string(), "escape / free flight");
        assert_eq!(Regime::Escape.short_name(), "ESC");
        let codes: Vec<&str> = CLASS_CODES.iter().map(|(c, _)| *c).collect();
        for r in [
            Regime::Escape,
            Regime::Equilibrium,
            Regime::ForcedTwoFrequency,
            Regime::Torus,
            Regime::Chaotic,
        ] {
            assert!(codes.contains(&r.short_name().as_str()), "{r}");
        }
        assert!(codes.contains(&"Pk") && Regime::Periodic { period: 7 }.short_name() == "P7");
        assert!(class_codes_text().starts_with("ESC = escape / free flight"));
    }

    #[test]
    fn the_escape_radius_is_the_clearance_and_a_hundredth_of_the_ball() {
        // The paper's bearing by hand: c/2 = 5 µm, D_b / 100 = 63.5 µm.
        assert!((escape_radius(10e-6, 6.35e-3) - 68.5e-6).abs() < 1e-15);
        assert!((escape_radius(0.0, 1e-3) - 1e-5).abs() < 1e-18);
    }

    /// A periodic section (period 1 at T_F = 0.1 s) over a 10 µm range,
    /// contracting: what a held rotor at 1200 rpm shows; `w` says where it was.
    fn held_periodic(w: Whereabouts) -> Evidence {
        Evidence {
            section: vec![-5e-6; 40],
            signal_range: 1e-5,
            k01: 0.0,
            lyapunov: -170.0,
            lyapunov_2: -170.0,
            lyapunov_error: 1.0,
            lattice: None,
            forcing_frequency_hz: 10.0,
            forced: true,
            whereabouts: w,
        }
    }

    #[test]
    fn a_rotor_beyond_the_escape_radius_or_free_for_a_forcing_period_escaped() {
        let inside = Whereabouts {
            displacement_max_m: 60e-6,
            escape_radius_m: 68.5e-6,
            contact_free_s: 0.099,
            touched: false,
        };
        assert_eq!(
            classify(&held_periodic(inside)),
            Regime::Periodic { period: 1 }
        );
        // Beyond the radius, whatever else the evidence says (here a clean period-1,
        // and below at rest).
        let out = Whereabouts {
            displacement_max_m: 70e-6,
            ..inside
        };
        assert_eq!(classify(&held_periodic(out)), Regime::Escape);
        let at_rest = Evidence {
            signal_range: 0.0,
            ..held_periodic(out)
        };
        assert_eq!(classify(&at_rest), Regime::Escape);
        // No ball in contact for a whole forcing period (0.1 s), at rest or not.
        let free = Whereabouts {
            contact_free_s: 0.1,
            ..inside
        };
        assert_eq!(
            classify(&held_periodic(free)),
            Regime::Periodic { period: 1 }
        );
        // A long gap between sampled contacts is brief impacts missed, not flight.
        let rattling = Whereabouts {
            touched: true,
            contact_free_s: 0.5,
            ..inside
        };
        assert_eq!(
            classify(&held_periodic(rattling)),
            Regime::Periodic { period: 1 }
        );
        assert_eq!(
            classify(&Evidence {
                signal_range: 0.0,
                ..held_periodic(free)
            }),
            Regime::Equilibrium
        );
        // A state that is no longer a number has left too.
        let lost = Whereabouts {
            displacement_max_m: f64::NAN,
            ..inside
        };
        assert_eq!(classify(&held_periodic(lost)), Regime::Escape);
        assert!(!Whereabouts::HELD.escaped(1e-9));
    }

    #[test]
    fn a_regular_verdict_with_a_growing_exponent_is_inconsistent() {
        let noise = (0.5, 1e-4);
        // lambda = 2 1/s at f_F = 10 Hz: 0.2 per forcing period, above the 0.1 line.
        let e = Evidence {
            lyapunov: 2.0,
            ..held_periodic(Whereabouts::HELD)
        };
        let p1 = classify(&e);
        assert_eq!(p1, Regime::Periodic { period: 1 });
        let i = check(&e, p1, noise).expect("period-1 with 0.2 per period");
        assert!((i.lyapunov_per_forcing_period - 0.2).abs() < 1e-12);
        assert!(i.noise_suspected());
        let text = i.to_string();
        // The suggested tolerance: 1e-4 x 0.01 / 0.5 = 2e-6.
        assert!(
            text.contains("+0.20 per forcing period") && text.contains("rel_tol (about 2e-6)"),
            "{text}"
        );
        // Without noise the other explanation.
        let quiet = check(&e, p1, (1e-3, 1e-6)).unwrap();
        assert!(!quiet.noise_suspected());
        assert!(quiet
            .to_string()
            .contains("finer than the section's tolerance"));
        assert!(check(&e, Regime::Equilibrium, noise).is_some());
        // Below the line (0.05 per period), in a non-regular regime, or without an
        // exponent: nothing to say.
        let weak = Evidence {
            lyapunov: 0.5,
            ..e.clone()
        };
        assert_eq!(check(&weak, p1, noise), None);
        assert_eq!(check(&e, Regime::Chaotic, noise), None);
        assert_eq!(check(&e, Regime::Escape, noise), None);
        let none = Evidence {
            lyapunov: f64::NAN,
            ..e
        };
        assert_eq!(check(&none, p1, noise), None);
    }
}
