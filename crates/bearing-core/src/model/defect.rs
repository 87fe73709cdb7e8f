//! Localized defects (spalls) on the outer race, the inner race or a ball, and how
//! they change a ball's contact deformation. Beyond the paper; default off.
//!
//! # Sources
//!
//! The standard dynamic models of a localized defect reduce the contact deformation
//! of a ball while it is over the spall: Rafsanjani et al. 2009 ("Nonlinear dynamic
//! modeling of surface defects in rolling element bearing systems", JSV 319) and
//! Patil et al. 2010 ("A theoretical model to predict the effect of localized defect
//! on vibrations associated with ball bearing", Int. J. Mech. Sci. 52) on a 2-DOF
//! rotor like ours; Sawalhi & Randall 2008 ("Simulating gear and bearing
//! interactions in the presence of faults, Part I", MSSP 22) with the depth limited
//! by the size of the ball and a random slip of the ball angles. That a ball of
//! finite size cannot drop into a spall at once, but rolls over its edge, is
//! Moazen Ahmadi et al. 2015 ("A nonlinear dynamic vibration model of defective
//! bearings - the importance of modelling the finite size of rolling elements",
//! MSSP 52-53).
//!
//! # Geometry
//!
//! Ball `i` sits at the cage angle `theta_i = 2 pi i / N + w_c t` (eq. 14). A spall
//! of depth `h` and angular width `w` is centred at the angle `phi_0` on its surface,
//! whose radius `R` turns angles into arc lengths (`s = w R`):
//!
//! | kind  | surface, R             | psi, angle of ball i to the spall centre | P      |
//! |-------|------------------------|------------------------------------------|--------|
//! | outer | outer race, r_mean + r_b | `theta_i - phi_0` (outer ring fixed)   | `2 pi` |
//! | inner | inner race, r_mean - r_b | `theta_i - phi_0 - w t` (with shaft)   | `2 pi` |
//! | ball  | ball 0, r_b            | `phi_0 + w_s t`, `w_s = 2 pi BSF`        | `pi`   |
//!
//! For a ball spall `psi` is the spin angle of the spall in the cage frame (0: facing
//! the outer race); the spall meets a race twice per spin revolution, the outer race
//! at `psi = 0` and the inner race at `psi = pi`, hence the period `pi` and the line
//! at `2 BSF`. Ball 0 carries it, so it also turns with the cage through the load
//! zone (FTF sidebands). `psi` is reduced to the nearest pass, `psi^ = psi - k P`,
//! `k = round(psi / P)`, and the ball is over the spall while `|psi^| < w/2`, at the
//! arc distance `x = (w/2 - |psi^|) R` from the nearer edge.
//!
//! # The deformation
//!
//! The ball rolls over the edge: its surface touches the edge until it reaches the
//! bottom (flat-race approximation, Moazen Ahmadi et al. 2015), so over the spall its
//! deformation `delta_i` (eqs. 13, 23) drops by
//!
//! ```text
//! Delta(x) = min(h, r_b - sqrt(r_b^2 - x^2)),        0 <= x <= s/2,
//! Delta_max = Delta(s/2) = min(h, r_b - sqrt(r_b^2 - (s/2)^2)),
//! ```
//!
//! `Delta_max` being how deep a ball can enter a spall of that width. (`x` is capped
//! at `r_b`: a spall wider than the ball lets it in up to its equator, never
//! further, so `Delta` never jumps.) `Delta` is continuous in time: the ball leaves
//! the load on entering and is struck back at the far edge, where `Delta` falls to
//! 0 at a rate `x/r_b` times the rolling speed, the impact of the field's models.
//! Because `Delta` is continuous, the integrator's
//! step control handles the impacts with no event location: it shortens the step
//! where the force turns fast (smallest steps ~2 µs with a 50 µm spall at 6000
//! rpm). A drop by `Delta_max` over the whole span, the rectangular profile, would
//! switch the force on and off at the edges; measured at 3000 rpm with a 50 µm,
//! 2 degree outer-race spall it costs 1.73 times the healthy run's right-hand-side
//! evaluations, against 1.43 times for the rolling edge.
//!
//! A ball over the spall carries nothing once `Delta` exceeds its deflection plus
//! what the rotor drops meanwhile (about 1 µm under the paper's 5.9 N), so deeper
//! spalls of the same width give the same response, to the bit: the ball never
//! reaches their bottom. Width and speed, not depth, then set the impact.
//!
//! The flat-race approximation neglects the race's curvature in the rolling
//! direction, which changes `r_b - sqrt(r_b^2 - x^2)` by the factor `1 -+ r_b / R`
//! (-11 % on the concave outer race, +14 % on the convex inner race of the paper's
//! bearing) where the width rather than the depth limits the drop.
//!
//! The drop is looked up by the cage angle `theta_i`; the improved model's contact
//! lies along `theta~_i` (eq. 20), which differs by at most `|q| / r_mean` (~1e-4 rad
//! here, 0.3 % of a 2 degree spall), neglected. The drop does not depend on the
//! rotor's position, so the force stays minus the gradient of the potential.
//!
//! # Random slip
//!
//! The phenomenological fault models jitter the impacts by 1-2 % of their spacing
//! (Antoni & Randall 2003; Randall & Antoni 2011). Here ball `i`'s `k`-th pass
//! over the spall is shifted, `psi^ += sigma P_imp u(seed, i, k)`, with `u`
//! uniform on `[-1, 1]` from a hash of the seed, the ball and the pass (so a run is
//! deterministic, and the same whatever the thread count), `sigma` the slip fraction
//! and `P_imp` the spacing of the impacts in `psi`: the ball spacing `2 pi / N` for a
//! race spall, `pi` for a ball spall. The shift changes only when the ball is half a
//! period away from the spall, never while it is over it.

use super::Bearing;
use std::f64::consts::PI;

pub use crate::config::DefectKind;

/// A defect as given, in SI; [`DefectModel::new`] validates it against a bearing.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefectParams {
    /// Where the spall is: none, the outer race, the inner race or ball 0.
    pub kind: DefectKind,
    /// Spall depth h, m.
    pub depth_m: f64,
    /// Angular width w on the defective surface (about the bearing centre for a race
    /// spall, about the ball centre for a ball spall), rad.
    pub width_rad: f64,
    /// Centre phi_0: angle on the outer race, angle on the inner race at t = 0, or
    /// the spall's spin angle at t = 0 (0: facing the outer race), rad.
    pub position_rad: f64,
    /// Random slip sigma, a fraction of the spacing of the impacts (0.01 = 1 %).
    pub slip_fraction: f64,
    /// Seed of the slip sequence.
    pub seed: u64,
}

impl DefectParams {
    /// The `[defect]` table of a parameter set, in SI (the angles converted as
    /// [`crate::config::Params::validate`] checks them).
    pub fn from_config(d: &crate::config::Defect) -> DefectParams {
        DefectParams {
            kind: d.defect_kind,
            depth_m: d.defect_depth_um * 1e-6,
            width_rad: d.width_rad(),
            position_rad: d.position_rad(),
            slip_fraction: d.defect_slip_percent / 100.0,
            seed: u64::from(d.defect_seed),
        }
    }
}

/// Largest random slip accepted, as a fraction of the impact spacing.
pub const MAX_SLIP_FRACTION: f64 = 0.1;

/// Why a [`DefectParams`] is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DefectError {
    /// A depth, width, position or slip that is NaN or infinite.
    #[error("defect {name} = {value} is not a finite number")]
    NotFinite {
        /// The quantity (`depth`, `width`, `position`, `slip`).
        name: &'static str,
        /// Its value, in SI as given ([`DefectParams`]).
        value: f64,
    },
    /// A depth below 0.
    #[error("defect depth {depth_um} µm is negative; allowed: depth ≥ 0")]
    NegativeDepth {
        /// The depth, µm.
        depth_um: f64,
    },
    /// A width below 0 or wider than the spacing of the balls, 2 pi / N (also for a
    /// ball spall, whose width is about the ball centre).
    #[error(
        "defect width {width_deg}° is outside 0 ≤ width ≤ {spacing_deg}°, the ball spacing \
         of {n_balls} balls"
    )]
    WidthOutOfRange {
        /// The width, degrees.
        width_deg: f64,
        /// The ball spacing 360° / N, degrees.
        spacing_deg: f64,
        /// N, the bearing's balls.
        n_balls: usize,
    },
    /// A slip below 0 or above [`MAX_SLIP_FRACTION`].
    #[error(
        "defect slip {slip_percent} % is outside 0 ≤ slip ≤ {} % of the impact spacing",
        100.0 * MAX_SLIP_FRACTION
    )]
    SlipOutOfRange {
        /// The slip, per cent of the impact spacing.
        slip_percent: f64,
    },
    /// A position outside 0 to 2 pi.
    #[error("defect position {position_deg}° is outside 0 ≤ position ≤ 360°")]
    PositionOutOfRange {
        /// The position, degrees.
        position_deg: f64,
    },
}

/// A validated defect on a given bearing, with what its deformation drop needs.
#[derive(Debug, Clone, PartialEq)]
pub struct DefectModel {
    params: DefectParams,
    /// w / 2, rad.
    half_width: f64,
    /// R, the radius of the defective surface (arc length per radian), m.
    surface_radius: f64,
    r_ball: f64,
    /// Delta_max, m.
    max_drop: f64,
    /// P and 1 / P: the angle psi between two passes of one ball.
    period: f64,
    inv_period: f64,
    /// The ball spacing 2 pi / N, by which psi differs from ball to ball.
    ball_spacing: f64,
    /// sigma P_imp, rad.
    slip_amplitude: f64,
    /// BSF / f_r, for the spin of a ball spall.
    spin_ratio: f64,
}

impl DefectModel {
    /// Check `p` against `bearing` and derive the geometry.
    ///
    /// # Errors
    ///
    /// The first check `p` fails, in this order: a quantity that is not finite
    /// ([`DefectError::NotFinite`]), a negative depth, a width outside 0 to the
    /// ball spacing, a slip outside 0 to [`MAX_SLIP_FRACTION`], a position outside 0
    /// to 2 pi (also for the kind `none`).
    pub fn new(p: &DefectParams, bearing: &Bearing) -> Result<DefectModel, DefectError> {
        for (name, value) in [
            ("depth", p.depth_m),
            ("width", p.width_rad),
            ("position", p.position_rad),
            ("slip", p.slip_fraction),
        ] {
            if !value.is_finite() {
                return Err(DefectError::NotFinite { name, value });
            }
        }
        if p.depth_m < 0.0 {
            return Err(DefectError::NegativeDepth {
                depth_um: p.depth_m * 1e6,
            });
        }
        let ball_spacing = 2.0 * PI / bearing.n_balls as f64;
        if !(0.0..=ball_spacing).contains(&p.width_rad) {
            return Err(DefectError::WidthOutOfRange {
                width_deg: p.width_rad.to_degrees(),
                spacing_deg: ball_spacing.to_degrees(),
                n_balls: bearing.n_balls,
            });
        }
        if !(0.0..=MAX_SLIP_FRACTION).contains(&p.slip_fraction) {
            return Err(DefectError::SlipOutOfRange {
                slip_percent: p.slip_fraction * 100.0,
            });
        }
        if !(0.0..=2.0 * PI).contains(&p.position_rad) {
            return Err(DefectError::PositionOutOfRange {
                position_deg: p.position_rad.to_degrees(),
            });
        }
        let r_ball = bearing.r_ball;
        let (surface_radius, period, impact_spacing) = match p.kind {
            DefectKind::None | DefectKind::Outer => {
                (bearing.r_mean + r_ball, 2.0 * PI, ball_spacing)
            }
            DefectKind::Inner => (bearing.r_mean - r_ball, 2.0 * PI, ball_spacing),
            DefectKind::Ball => (r_ball, PI, PI),
        };
        let half_width = 0.5 * p.width_rad;
        let mut m = DefectModel {
            params: *p,
            half_width,
            surface_radius,
            r_ball,
            max_drop: 0.0,
            period,
            inv_period: 1.0 / period,
            ball_spacing,
            slip_amplitude: p.slip_fraction * impact_spacing,
            spin_ratio: bearing.spin_ratio(),
        };
        m.max_drop = m.edge_drop(half_width * surface_radius);
        Ok(m)
    }

    /// The defect as given.
    pub fn params(&self) -> &DefectParams {
        &self.params
    }

    /// Where the spall is.
    pub fn kind(&self) -> DefectKind {
        self.params.kind
    }

    /// Delta_max, the deepest a ball gets into the spall, m.
    pub fn max_drop(&self) -> f64 {
        self.max_drop
    }

    /// The spall's arc length s = w R on its surface, m.
    pub fn arc_length(&self) -> f64 {
        self.params.width_rad * self.surface_radius
    }

    /// Delta(x) at arc distance `x` from the nearer edge (module docs), m.
    #[inline]
    fn edge_drop(&self, x: f64) -> f64 {
        let r = self.r_ball;
        let x = x.min(r);
        // r - sqrt(r^2 - x^2) without the cancellation of two near-equal radii.
        (x * x / (r + (r * r - x * x).sqrt())).min(self.params.depth_m)
    }

    /// The spall at time `t` for shaft speed `omega` (rad/s) and cage ratio
    /// w_c / w: what [`DefectPhase::drop`] needs for every ball.
    #[inline]
    pub fn phase(&self, t: f64, omega: f64, cage_ratio: f64) -> DefectPhase<'_> {
        let phi0 = self.params.position_rad;
        let psi0 = match self.params.kind {
            DefectKind::None | DefectKind::Outer => omega * cage_ratio * t - phi0,
            DefectKind::Inner => omega * (cage_ratio - 1.0) * t - phi0,
            DefectKind::Ball => omega * self.spin_ratio * t + phi0,
        };
        DefectPhase { model: self, psi0 }
    }

    /// The drop of ball `i` at the angle `psi` to the spall centre.
    #[inline]
    fn drop_at(&self, i: usize, psi: f64) -> f64 {
        let k = floor_i64(psi * self.inv_period + 0.5);
        let mut psi = psi - k as f64 * self.period;
        // Most balls are far from the spall: decide that before any hashing.
        if psi.abs() >= self.half_width + self.slip_amplitude {
            return 0.0;
        }
        if self.slip_amplitude > 0.0 {
            psi += self.slip_amplitude * unit_noise(self.params.seed, i, k);
        }
        let x = (self.half_width - psi.abs()) * self.surface_radius;
        if x > 0.0 {
            self.edge_drop(x)
        } else {
            0.0
        }
    }
}

/// A [`DefectModel`] at one instant.
#[derive(Debug, Clone, Copy)]
pub struct DefectPhase<'a> {
    model: &'a DefectModel,
    /// psi of ball 0, rad.
    psi0: f64,
}

impl DefectPhase<'_> {
    /// Delta for ball `i`, m: how much the spall takes off its deformation.
    #[inline]
    pub fn drop(&self, i: usize) -> f64 {
        let m = self.model;
        match m.params.kind {
            DefectKind::None => 0.0,
            DefectKind::Outer | DefectKind::Inner => {
                m.drop_at(i, self.psi0 + i as f64 * m.ball_spacing)
            }
            DefectKind::Ball if i == 0 => m.drop_at(0, self.psi0),
            DefectKind::Ball => 0.0,
        }
    }
}

/// floor(x) as an integer, for |x| < 2^62, without a libm call (the baseline x86-64
/// target has no rounding instruction): truncate, then step down for negatives.
#[inline]
fn floor_i64(x: f64) -> i64 {
    let k = x as i64;
    if (k as f64) > x {
        k - 1
    } else {
        k
    }
}

/// A uniform number on [-1, 1] from (seed, ball, pass): SplitMix64's finaliser over
/// a combination of the three, so that neighbouring balls and passes decorrelate.
#[inline]
fn unit_noise(seed: u64, ball: usize, pass: i64) -> f64 {
    let mut z = seed
        ^ (ball as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (pass as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
}

#[cfg(test)]
mod tests {
    //! References: the spall geometry written out independently (a ball centre over
    //! a gap between two edges), and pass counts from the characteristic frequencies.
    use super::*;
    use crate::config::Params;
    use crate::model::RotorBearing;

    fn model() -> RotorBearing {
        let mut m = RotorBearing::from_params(&Params::paper());
        m.omega = 2.0 * PI * 50.0; // 3000 rpm
        m
    }

    fn spall(kind: DefectKind, depth_m: f64, width_deg: f64, position_deg: f64) -> DefectParams {
        DefectParams {
            kind,
            depth_m,
            width_rad: width_deg.to_radians(),
            position_rad: position_deg.to_radians(),
            slip_fraction: 0.0,
            seed: 7,
        }
    }

    /// The drop of every ball at time t, from the model's own ball geometry.
    fn drops(m: &RotorBearing, t: f64) -> Vec<f64> {
        m.ball_contacts(t, [0.0, 0.0])
            .iter()
            .map(|b| b.defect_drop)
            .collect()
    }

    #[test]
    fn the_drop_follows_a_ball_rolling_over_the_edges() {
        // An outer-race spall of 2 degrees at 270 degrees. Ball 6 sits at 6 * 45 = 270
        // degrees at t = 0 and moves at w_c; at time t it is the angle w_c t past the
        // spall centre. Reference: a ball of radius r_b whose surface rests on an edge
        // at horizontal distance x from its centre sits r_b - sqrt(r_b^2 - x^2) lower
        // than on the flat race, x = (w/2 - |angle|) R_o, and at most the depth h.
        // The model forms the angle from phases of size 2 pi (rounding ~1e-15 rad,
        // 3e-17 m of x on R_o = 28.6 mm), which moves the drop by x / r_b <= 0.16
        // times that: 1e-17 m bounds it (the drops are ~1e-5 m).
        let mut m = model();
        for depth in [10e-6, 1.0] {
            m.set_defect(&spall(DefectKind::Outer, depth, 2.0, 270.0))
                .unwrap();
            let d = m.defect.clone().unwrap();
            let (rb, ro) = (m.bearing.r_ball, m.bearing.r_mean + m.bearing.r_ball);
            let half = 1f64.to_radians();
            for j in -12..=12 {
                let angle = half * f64::from(j) / 10.0;
                let t = angle / m.cage_speed();
                let x = (half - angle.abs()) * ro;
                let want = if x > 0.0 {
                    (rb - (rb * rb - x * x).sqrt()).min(depth)
                } else {
                    0.0
                };
                let got = drops(&m, t);
                assert!((got[6] - want).abs() < 1e-17, "{j}: {} vs {want}", got[6]);
                assert!(got.iter().enumerate().all(|(i, g)| i == 6 || *g == 0.0));
            }
            // The deepest point: the brief's min(h, r_b - sqrt(r_b^2 - (s/2)^2)).
            let s = d.arc_length();
            let reach = rb - (rb * rb - s * s / 4.0).sqrt();
            assert!((d.max_drop() - reach.min(depth)).abs() < 1e-18);
            assert_eq!(drops(&m, 0.0)[6], d.max_drop());
        }
        // 10 um is shallower than the 2 degree spall's reach (39.4 um): depth-limited.
        assert!(m.defect.as_ref().unwrap().max_drop() > 39e-6);
    }

    /// Times in [0, t_end) at which some ball enters the spall, found on a grid of
    /// `n` instants (by the phase directly: `drops` is the same but slower).
    fn entries(m: &RotorBearing, t_end: f64, n: usize) -> Vec<f64> {
        let d = m.defect.as_ref().unwrap();
        let mut inside = vec![false; m.bearing.n_balls];
        let mut out = vec![];
        for k in 0..n {
            let t = t_end * k as f64 / n as f64;
            let phase = d.phase(t, m.omega, m.bearing.cage_ratio);
            for (i, inside) in inside.iter_mut().enumerate() {
                let d = phase.drop(i);
                if d > 0.0 && !*inside && k > 0 {
                    out.push(t);
                }
                *inside = d > 0.0;
            }
        }
        out
    }

    #[test]
    fn passes_come_at_the_defect_frequencies() {
        // Over 1 s at 3000 rpm a spall is met BPFO = 175, BPFI = 225 or 2 BSF =
        // 393.75 times (module docs and kinematics): counting entries on a grid of
        // 1 us (a 4 degree spall on the ball lasts 4 deg / (360 deg * 196.9 Hz) =
        // 56 us, on the races >= 1.3 ms) gives that count to within one pass at
        // each end of the second.
        let mut m = model();
        let f = m.characteristic_frequencies();
        for (kind, rate) in [
            (DefectKind::Outer, f.bpfo),
            (DefectKind::Inner, f.bpfi),
            (DefectKind::Ball, f.ball_defect()),
        ] {
            m.set_defect(&spall(kind, 1e-6, 4.0, 100.0)).unwrap();
            let n = entries(&m, 1.0, 1_000_000).len() as f64;
            assert!((n - rate).abs() <= 1.0, "{kind}: {n} passes, rate {rate}");
        }
    }

    #[test]
    fn the_inner_spall_turns_with_the_shaft_and_the_ball_spall_with_the_spin() {
        let mut m = model();
        let w = m.omega;
        // Inner spall at 0 degrees at t = 0, so at w t later. Ball i is over it when
        // its cage angle 2 pi i / N + w_c t equals w t (mod 2 pi): for ball 1 first at
        // t = (2 pi / 8) / (w - w_c).
        m.set_defect(&spall(DefectKind::Inner, 1e-6, 2.0, 0.0))
            .unwrap();
        let t1 = (2.0 * PI / 8.0) / (w - m.cage_speed());
        let d = drops(&m, t1);
        assert!(
            d[1] > 0.0 && d.iter().filter(|x| **x > 0.0).count() == 1,
            "{d:?}"
        );
        assert_eq!(d[1], m.defect.as_ref().unwrap().max_drop());
        // Ball spall facing the outer race at t = 0: over a race again after half a
        // spin revolution relative to the cage (the inner race), on ball 0 only.
        m.set_defect(&spall(DefectKind::Ball, 1e-6, 10.0, 0.0))
            .unwrap();
        let half_spin = PI / (w * m.bearing.spin_ratio());
        for t in [0.0, half_spin, 2.0 * half_spin] {
            let d = drops(&m, t);
            assert!(d[0] > 0.0 && d[1..].iter().all(|x| *x == 0.0), "{t}: {d:?}");
        }
        assert!(drops(&m, 0.5 * half_spin)[0] == 0.0);
    }

    #[test]
    fn zero_depth_takes_nothing_off() {
        let mut m = model();
        for kind in [DefectKind::Outer, DefectKind::Inner, DefectKind::Ball] {
            m.set_defect(&spall(kind, 0.0, 20.0, 270.0)).unwrap();
            for k in 0..1000 {
                assert!(drops(&m, f64::from(k) * 1e-5).iter().all(|d| *d == 0.0));
            }
        }
    }

    #[test]
    fn slip_shifts_each_pass_by_at_most_its_share_of_the_spacing() {
        // With 5 % slip an outer-race pass starts up to 5 % of the ball spacing early
        // or late: entries stay within 0.05 / BPFO of the slip-free ones (plus the
        // 1 us grid), are not all on time, repeat with the seed and change with it.
        let mut m = model();
        let mut p = spall(DefectKind::Outer, 1e-6, 4.0, 100.0);
        m.set_defect(&p).unwrap();
        let exact = entries(&m, 0.2, 200_000);
        p.slip_fraction = 0.05;
        m.set_defect(&p).unwrap();
        let slipped = entries(&m, 0.2, 200_000);
        assert_eq!(slipped, entries(&m, 0.2, 200_000));
        assert_eq!(exact.len(), slipped.len());
        let bound = 0.05 / m.characteristic_frequencies().bpfo + 1e-6;
        let shifts: Vec<f64> = exact.iter().zip(&slipped).map(|(a, b)| b - a).collect();
        assert!(shifts.iter().all(|s| s.abs() <= bound), "{shifts:?}");
        assert!(shifts.iter().filter(|s| s.abs() > 0.2 * bound).count() > exact.len() / 2);
        p.seed += 1;
        m.set_defect(&p).unwrap();
        assert_ne!(entries(&m, 0.2, 200_000), slipped);
    }

    #[test]
    fn unit_noise_is_uniform_on_plus_minus_one() {
        // 1e5 draws: mean 0 and variance 1/3 to within ~5 standard errors
        // (sd of the mean 0.0018, of the variance ~0.0009).
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|k| unit_noise(3, k % 8, k as i64 / 8)).collect();
        assert!(xs.iter().all(|x| (-1.0..=1.0).contains(x)));
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0 / 3.0).abs() < 0.005, "{var}");
    }

    #[test]
    fn floor_matches_the_library_floor() {
        for x in [
            -2.5,
            -2.0,
            -1e-300,
            -0.0,
            0.0,
            0.3,
            1.0,
            7.9999,
            -7.9999,
            1e15 + 0.5,
        ] {
            assert_eq!(floor_i64(x) as f64, x.floor(), "{x}");
        }
    }

    #[test]
    fn bad_defects_are_refused_by_name() {
        let b = model().bearing;
        let ok = spall(DefectKind::Outer, 50e-6, 2.0, 270.0);
        let err = |p: DefectParams| DefectModel::new(&p, &b).unwrap_err().to_string();
        let e = err(DefectParams {
            depth_m: -1e-6,
            ..ok
        });
        assert!(e.contains("depth") && e.contains("-1"), "{e}");
        let e = err(DefectParams {
            width_rad: 46f64.to_radians(),
            ..ok
        });
        assert!(
            e.contains("width") && e.contains("46") && e.contains("45"),
            "{e}"
        );
        let e = err(DefectParams {
            width_rad: -0.1,
            ..ok
        });
        assert!(e.contains("width"), "{e}");
        let e = err(DefectParams {
            slip_fraction: 0.12,
            ..ok
        });
        assert!(
            e.contains("slip") && e.contains("12") && e.contains("10 %"),
            "{e}"
        );
        let e = err(DefectParams {
            position_rad: -0.1,
            ..ok
        });
        assert!(e.contains("position") && e.contains("360"), "{e}");
        let e = err(DefectParams {
            position_rad: 7.0,
            ..ok
        });
        assert!(e.contains("position") && e.contains("401"), "{e}");
        let e = err(DefectParams {
            depth_m: f64::NAN,
            ..ok
        });
        assert!(e.contains("depth") && e.contains("NaN"), "{e}");
        let e = "cracked".parse::<DefectKind>().unwrap_err().to_string();
        assert!(e.contains("cracked") && e.contains("outer"), "{e}");
        // The edges of the ranges are allowed.
        for p in [
            DefectParams {
                width_rad: 2.0 * PI / 8.0,
                ..ok
            },
            DefectParams {
                slip_fraction: 0.1,
                ..ok
            },
            DefectParams {
                position_rad: 2.0 * PI,
                ..ok
            },
            DefectParams { depth_m: 0.0, ..ok },
        ] {
            assert!(DefectModel::new(&p, &b).is_ok(), "{p:?}");
        }
        for k in DefectKind::ALL {
            assert_eq!(k.name().parse::<DefectKind>().unwrap(), k);
        }
    }
}
