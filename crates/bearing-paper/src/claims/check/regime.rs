//! A point's regime against the classes a claim wants, with a continuous distance.
//!
//! The class is the classifier's ([`bearing_core::dynamics::classify`]). The distance says
//! how far the point is from the wanted class:
//! - wanted periodic (or equilibrium): `ln` of the periodicity residual (the widest
//!   spread of one phase of the forcing-period section over the clustering tolerance,
//!   minimised over the periods up to [`MAX_PERIOD`]; at most 1 exactly when the
//!   classifier finds a period);
//! - wanted chaotic: how far the Lyapunov exponent per forcing period falls short of
//!   [`LYAPUNOV_CHAOS_PER_PERIOD`];
//! - wanted a torus (or the visual quasi-periodic): from a chaotic point, how far the
//!   exponent lies above the chaos threshold; from the forced two-frequency
//!   response, `ln` of how far the exponent lies below the torus threshold
//!   ([`TORUS_PER_PERIOD`], in its units); from a periodic one, `ln(1 / residual)`;
//! - wanted the forced two-frequency response: from a torus or chaos, 1 plus how far
//!   the exponent lies above the torus threshold in its units (1 when the exponent
//!   is below it and a line off the lattice made the torus); from a periodic one,
//!   `ln(1 / residual)`.
//!
//! Of several wanted classes the nearest counts.

use super::{Class, Outcome};
use bearing_core::dynamics::classify::{
    cluster_tolerance, LYAPUNOV_CHAOS_PER_PERIOD, MAX_PERIOD, TORUS_PER_PERIOD,
};
use bearing_core::dynamics::steady::SteadyRun;

/// The regime of a point against the wanted classes (see the module docs).
pub(crate) fn class_outcome(p: &SteadyRun, classes: &[Class]) -> Outcome {
    let class = Class::of(p.obs.regime);
    let residual = periodicity_residual(p);
    let per_period = p.obs.lyapunov * forcing_period(p);
    let distance = classes
        .iter()
        .map(|want| class_distance(*want, class, residual, per_period))
        .fold(f64::INFINITY, f64::min);
    let wanted: Vec<&str> = classes.iter().map(|c| c.name()).collect();
    Outcome::new(
        format!(
            "{} (λ1 = {:.1} ± {:.1} 1/s = {per_period:.3} per forcing period, λ2 = {:.1} 1/s; section spread {residual:.3} of the clustering tolerance{}); wanted {}",
            p.obs.regime,
            p.obs.lyapunov,
            p.obs.lyapunov_error,
            p.obs.lyapunov_2,
            match p.obs.lattice.and_then(|l| l.off) {
                Some(o) => format!(
                    "; a line off the lattice at {:.1} Hz ({:.0} % of the strongest)",
                    o.freq_hz,
                    100.0 * o.relative
                ),
                None => String::new(),
            },
            wanted.join(" or ")
        ),
        per_period,
        classes.contains(&class),
        distance,
    )
}

/// Distance of a point of class `class` (periodicity `residual`, Lyapunov exponent
/// `per_period` per forcing period) from the class `want`.
pub(crate) fn class_distance(want: Class, class: Class, residual: f64, per_period: f64) -> f64 {
    match (want, class) {
        (w, c) if w == c => 0.0,
        // A rotor out of its bearing is no nearer any class than another.
        (_, Class::Escape) | (Class::Escape, _) => crate::claims::MAX_DISTANCE,
        (Class::Equilibrium | Class::Periodic, _) => residual.ln().max(0.0),
        (Class::Chaotic, _) => (LYAPUNOV_CHAOS_PER_PERIOD - per_period).max(0.0),
        (Class::Torus | Class::QuasiPeriodic, Class::Chaotic) => {
            (per_period - LYAPUNOV_CHAOS_PER_PERIOD).max(0.0)
        }
        (Class::Torus | Class::QuasiPeriodic, Class::ForcedTwoFrequency) => {
            (-per_period / TORUS_PER_PERIOD).ln().max(0.0)
        }
        (Class::ForcedTwoFrequency, Class::Torus | Class::QuasiPeriodic | Class::Chaotic) => {
            1.0 + ((per_period + TORUS_PER_PERIOD) / TORUS_PER_PERIOD).max(0.0)
        }
        (Class::Torus | Class::QuasiPeriodic | Class::ForcedTwoFrequency, _) => {
            (1.0 / residual).ln().max(0.0)
        }
    }
}

/// How far a point's forcing-period section is from repeating (see the module docs).
pub(crate) fn periodicity_residual(p: &SteadyRun) -> f64 {
    section_residual(
        &forcing_section_y(p),
        cluster_tolerance(p.obs.y_max - p.obs.y_min),
    )
}

/// The smallest, over periods k up to [`MAX_PERIOD`] with at least two returns, of
/// the widest spread of one phase's points of `section` over `tol`; infinite when the
/// section is too short for any period.
pub(crate) fn section_residual(section: &[f64], tol: f64) -> f64 {
    (1..=MAX_PERIOD)
        .take_while(|k| section.len() >= 2 * k)
        .map(|k| {
            (0..k)
                .map(|r| {
                    let (lo, hi) = section[r..]
                        .iter()
                        .step_by(k)
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                            (lo.min(*y), hi.max(*y))
                        });
                    hi - lo
                })
                .fold(0.0, f64::max)
                / tol
        })
        .fold(f64::INFINITY, f64::min)
}

/// The forcing period of a point's run, s (see [`bearing_core::dynamics::poincare`]): the
/// common period of the shaft and the VC forcing when Bn is rational, the shaft
/// period otherwise, and the static section period at rest.
pub fn forcing_period(p: &SteadyRun) -> f64 {
    if p.f_r > 0.0 {
        match bearing_core::dynamics::poincare::rational_bn(p.f_vc / p.f_r) {
            Some((_, q)) => f64::from(q) / p.f_r,
            None => 1.0 / p.f_r,
        }
    } else {
        bearing_core::dynamics::poincare::STATIC_SECTION_S
    }
}

/// Y of a point's section thinned to the forcing period (every m-th VC-section point
/// when the forcing period is m section periods).
pub(crate) fn forcing_section_y(p: &SteadyRun) -> Vec<f64> {
    let ratio = forcing_period(p) / p.obs.section_period_s;
    let m = ratio.round();
    let step = if m >= 1.0 && (ratio - m).abs() < 1e-6 {
        m as usize
    } else {
        1
    };
    p.obs.section.iter().step_by(step).map(|s| s[1]).collect()
}
