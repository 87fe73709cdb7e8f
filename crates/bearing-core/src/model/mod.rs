//! The rotor-bearing model of the paper's section 2, written once.
//!
//! Two degrees of freedom, the inner-ring (rotor) centre `q = (u, v)`, with the outer
//! ring fixed at the origin (eqs. 1-5):
//!
//! ```text
//! m u'' + c u' + k u = F_bx + m e w^2 cos(w t)
//! m v'' + c v' + k v = F_by + m e w^2 sin(w t) - W
//! ```
//!
//! `F_b` is the sum over the balls of Hertz forces `C_b max(delta_i, 0)^1.5` (eqs. 7-9,
//! 13), the balls sitting at `theta_i = 2 pi i / N + w_c t` (eq. 14) with the cage
//! speed `w_c = w (1 - D_b/D_p) / 2` (eq. 15). The two contact models differ in
//! `delta_i` and in the direction of the force; see [`ContactModel`].
//!
//! Reading of eq. (23): the extracted text gives `r_0 = (R_c + R_t)/2`, but the only
//! reading in which a centred rotor has clearance `c/2` on every ball is
//! `r_0 = r_outer(c)` of eq. (17), which we use. Then `delta_i = |R_t| - r_outer =
//! |R_c| - r_mean - c/2`, evaluated without cancellation (delta is micrometres on a
//! radius of centimetres).
//!
//! The physics below is written once, generic over [`Lane`]: for one trajectory
//! (`f64`, what [`RotorBearing`] evaluates) and for `K` trajectories in SIMD lanes
//! ([`lanes`], bit for bit each lane's one-trajectory result).
//!
//! Beyond the paper, an optional localized defect ([`defect`]) lowers the
//! deformation of the balls over a spall, in either contact model; with none (the
//! default) the model is the paper's. [`kinematics`] gives the defect frequencies.

pub mod defect;
pub mod hertz;
pub mod kinematics;
pub mod lanes;

pub use crate::config::ContactModel;
use crate::config::{AngleReading, LoadReading, Params, TraditionalClearance};
use crate::solver::lanes::Lane;
use crate::solver::System;
pub use defect::{DefectError, DefectKind, DefectModel, DefectParams};
pub use kinematics::CharacteristicFrequencies;
pub use lanes::{lane_groups, LaneError, RotorLanes, RotorTangentLanes};

/// The rotor's state `[u, v, u', v']`: the inner-ring centre's displacement from
/// the outer ring's, m, and its velocity, m/s.
pub type State = [f64; 4];
use std::f64::consts::PI;

/// Standard gravity, for the rotor's weight.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// The bearing: geometry and contact constant in SI, and the balls' base angles.
#[derive(Debug, Clone)]
pub struct Bearing {
    /// N, the number of balls.
    pub n_balls: usize,
    /// r_mean = D_p / 2 (eq. 16).
    pub r_mean: f64,
    /// r_bearing = D_b / 2.
    pub r_ball: f64,
    /// c, the diametral gap (eq. 17).
    pub gap: f64,
    /// C_b in N/m^1.5 (eq. 9).
    pub c_b: f64,
    /// w_c / w = (1 - D_b/D_p cos a) / 2 (eq. 15; a = 0 in the paper).
    pub cage_ratio: f64,
    /// The contact angle a, rad: in the kinematics only (the contact forces of
    /// eqs. 13 and 23 stay radial).
    pub contact_angle: f64,
    /// (cos, sin) of 2 pi i / N, so that the ball directions at any time follow by one
    /// rotation rather than N evaluations of sin and cos.
    base: Vec<[f64; 2]>,
}

impl Bearing {
    /// r_inner = r_mean - r_bearing (eq. 16).
    pub fn r_inner(&self) -> f64 {
        self.r_mean - self.r_ball
    }

    /// r_outer(c) = r_mean + r_bearing + c/2 (eq. 17).
    pub fn r_outer(&self) -> f64 {
        self.r_mean + self.r_ball + self.gap / 2.0
    }

    /// Bn = N (1 - D_b/D_p) / 2: the VC frequency in multiples of the shaft frequency.
    pub fn bn(&self) -> f64 {
        self.n_balls as f64 * self.cage_ratio
    }

    /// Unit vectors (cos theta_i, sin theta_i) for cage angle `phi = w_c t` (eq. 14).
    #[inline]
    fn ball_direction(&self, i: usize, cos_phi: f64, sin_phi: f64) -> [f64; 2] {
        ball_direction(self.base[i], cos_phi, sin_phi)
    }

    /// (cos, sin) of the balls' base angles 2 pi i / N.
    pub(crate) fn base(&self) -> &[[f64; 2]] {
        &self.base
    }
}

/// Ball `i`'s direction (cos theta_i, sin theta_i) from its base angle's (cos, sin)
/// and the cage angle's (eq. 14): one rotation.
#[inline(always)]
fn ball_direction<V: Lane>([c, s]: [f64; 2], cos_phi: V, sin_phi: V) -> [V; 2] {
    let (c, s) = (V::splat(c), V::splat(s));
    [c * cos_phi - s * sin_phi, s * cos_phi + c * sin_phi]
}

/// What the contact of a ball reads of a trajectory's bearing, in SI: one
/// trajectory's numbers (`V = f64`) or `K` lanes' ([`lanes`]). The physics below is
/// written once over [`Lane`], for both.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Contact<V: Lane> {
    pub(crate) r_mean: V,
    /// c / 2.
    pub(crate) half_gap: V,
    /// What the traditional model subtracts: c / 2, or c under
    /// `traditional_clearance = "full"`.
    pub(crate) clearance: V,
    /// 2 r_bearing.
    pub(crate) rb2: V,
    pub(crate) c_b: V,
    /// Eq. (20) read as a principal-value arctangent (`angle_reading = "atan"`).
    pub(crate) atan: V::Mask,
}

/// Deformation of a ball with direction `e`, and the unit vector along which its
/// force acts (pointing from O outwards; the force on the inner ring is minus this
/// times `C_b delta^1.5`).
#[inline(always)]
fn deformation<V: Lane>(model: ContactModel, c: &Contact<V>, q: [V; 2], e: [V; 2]) -> (V, [V; 2]) {
    match (model, V::any(c.atan)) {
        (ContactModel::Traditional, _) => deformation_in::<V, false, false>(c, q, e),
        (ContactModel::Improved, false) => deformation_in::<V, true, false>(c, q, e),
        (ContactModel::Improved, true) => deformation_in::<V, true, true>(c, q, e),
    }
}

/// Call `$f::<V, IMPROVED, ATAN>($args)` for the model and angle reading of `$c`
/// (`ATAN`: any lane reads eq. 20 as `atan`): the ball loops are compiled once per
/// case, so that no branch on the model or the reading is left inside them.
macro_rules! by_case {
    ($model:expr, $c:expr, $f:ident ($($arg:expr),*)) => {
        match ($model, V::any($c.atan)) {
            (ContactModel::Traditional, _) => $f::<V, false, false>($($arg),*),
            (ContactModel::Improved, false) => $f::<V, true, false>($($arg),*),
            (ContactModel::Improved, true) => $f::<V, true, true>($($arg),*),
        }
    };
}

/// [`deformation`] for the improved model or not and the `atan` reading or not.
#[inline(always)]
fn deformation_in<V: Lane, const IMPROVED: bool, const ATAN: bool>(
    c: &Contact<V>,
    q: [V; 2],
    e: [V; 2],
) -> (V, [V; 2]) {
    match IMPROVED {
        // Traditional: O, I and the contact collinear along e_i; the clearance
        // c/2 of eq. (17), or c under `traditional_clearance = "full"`.
        false => (q[0] * e[0] + q[1] * e[1] - c.clearance, e),
        // Improved, eqs. (18)-(23): R_c = q + r_mean e_i; delta = |R_c| - r_mean - c/2
        // written as (2 r_mean q.e + |q|^2) / (|R_c| + r_mean) - c/2 to avoid
        // cancellation; the force acts along R_c / |R_c| = (cos, sin) theta~_i.
        true => {
            let r = c.r_mean;
            let rc = [q[0] + r * e[0], q[1] + r * e[1]];
            let norm = (rc[0] * rc[0] + rc[1] * rc[1]).sqrt();
            let qe = q[0] * e[0] + q[1] * e[1];
            let qq = q[0] * q[0] + q[1] * q[1];
            let delta = (V::splat(2.0) * r * qe + qq) / (norm + r) - c.half_gap;
            let dir = [rc[0] / norm, rc[1] / norm];
            let flip = V::and(c.atan, rc[0].negative());
            if ATAN && V::any(flip) {
                // atan(R_y/R_x) = theta~ - pi: R_t = R_c - r_b R_c/|R_c| (eqs.
                // 21-22), so |R_t| - r_outer = delta - 2 r_b, along -R_c/|R_c|.
                return (
                    V::select(flip, delta - c.rb2, delta),
                    [
                        V::select(flip, -rc[0] / norm, dir[0]),
                        V::select(flip, -rc[1] / norm, dir[1]),
                    ],
                );
            }
            (delta, dir)
        }
    }
}

/// Sum of the ball forces on the inner ring, eqs. (7)-(9), the cage at
/// `(cos, sin) phi`, ball `i`'s deformation lowered by `drop(i, where)` (asked only
/// where the ball touches).
#[inline(always)]
fn force_sum<V: Lane>(
    model: ContactModel,
    c: &Contact<V>,
    base: &[[f64; 2]],
    cage: (V, V),
    q: [V; 2],
    drop: impl Fn(usize, V::Mask) -> V,
) -> [V; 2] {
    by_case!(model, c, force_sum_in(c, base, cage, q, drop))
}

/// [`force_sum`] for one case of [`deformation_in`].
#[inline(always)]
fn force_sum_in<V: Lane, const IMPROVED: bool, const ATAN: bool>(
    c: &Contact<V>,
    base: &[[f64; 2]],
    (cp, sp): (V, V),
    q: [V; 2],
    drop: impl Fn(usize, V::Mask) -> V,
) -> [V; 2] {
    let mut f = [V::splat(0.0); 2];
    for (i, &b) in base.iter().enumerate() {
        let e = ball_direction(b, cp, sp);
        let (delta, dir) = deformation_in::<V, IMPROVED, ATAN>(c, q, e);
        // A drop only ever lowers delta: balls out of contact need no look-up.
        let touch = delta.positive();
        if V::any(touch) {
            let delta = delta - drop(i, touch);
            let on = V::and(touch, delta.positive());
            if V::any(on) {
                // eq. (9) with the Heaviside switch of eq. (13)
                let mag = c.c_b * delta * delta.sqrt();
                f[0] = V::select(on, f[0] - mag * dir[0], f[0]);
                f[1] = V::select(on, f[1] - mag * dir[1], f[1]);
            }
        }
    }
    f
}

/// The bearing force and its stiffness matrix `dF_b/dq` in one pass over the balls
/// (see [`RotorBearing::bearing_stiffness`]).
#[inline(always)]
fn force_and_stiffness<V: Lane>(
    model: ContactModel,
    c: &Contact<V>,
    base: &[[f64; 2]],
    cage: (V, V),
    q: [V; 2],
    drop: impl Fn(usize, V::Mask) -> V,
) -> ([V; 2], [[V; 2]; 2]) {
    by_case!(model, c, force_and_stiffness_in(c, base, cage, q, drop))
}

/// [`force_and_stiffness`] for one case of [`deformation_in`].
#[inline(always)]
fn force_and_stiffness_in<V: Lane, const IMPROVED: bool, const ATAN: bool>(
    c: &Contact<V>,
    base: &[[f64; 2]],
    (cp, sp): (V, V),
    q: [V; 2],
    drop: impl Fn(usize, V::Mask) -> V,
) -> ([V; 2], [[V; 2]; 2]) {
    let zero = V::splat(0.0);
    let mut f = [zero; 2];
    let mut j = [[zero; 2]; 2];
    for (i, &b) in base.iter().enumerate() {
        let e = ball_direction(b, cp, sp);
        let (delta, n) = deformation_in::<V, IMPROVED, ATAN>(c, q, e);
        let go = delta.not_at_most_zero();
        if !V::any(go) {
            continue;
        }
        let delta = delta - drop(i, go);
        let go = V::and(go, delta.not_at_most_zero());
        if !V::any(go) {
            continue;
        }
        let root = delta.sqrt();
        let mag = c.c_b * delta * root;
        f[0] = V::select(go, f[0] - mag * n[0], f[0]);
        f[1] = V::select(go, f[1] - mag * n[1], f[1]);
        // The turning of the force direction: only the improved model's turns.
        let turn = match IMPROVED {
            false => zero,
            true => {
                let r = c.r_mean;
                let (x, y) = (q[0] + r * e[0], q[1] + r * e[1]);
                mag / x.hypot_where(y, go)
            }
        };
        let radial = V::splat(1.5) * c.c_b * root;
        for (a, row) in j.iter_mut().enumerate() {
            for (k, v) in row.iter_mut().enumerate() {
                let eye = V::splat(if a == k { 1.0 } else { 0.0 });
                *v = V::select(
                    go,
                    *v - (radial * n[a] * n[k] + turn * (eye - n[a] * n[k])),
                    *v,
                );
            }
        }
    }
    (f, j)
}

/// The external forcing for the unbalance force `fu = m e w^2` and the load, the
/// unbalance at `(sin, cos) w t` (eq. 6).
#[inline(always)]
fn external_force<V: Lane>(fu: V, load: V, (s, c): (V, V)) -> [V; 2] {
    [fu * c, fu * s - load]
}

/// The equations of motion (eqs. 1-2) for the bearing force `fb` and the external
/// force `fe`: `dy` of the state `y = [u, v, u', v']`.
#[inline(always)]
fn motion<V: Lane>(
    fb: [V; 2],
    fe: [V; 2],
    y: [V; 4],
    damping: V,
    stiffness: V,
    inv_m: V,
) -> [V; 4] {
    [
        y[2],
        y[3],
        (fb[0] + fe[0] - damping * y[2] - stiffness * y[0]) * inv_m,
        (fb[1] + fe[1] - damping * y[3] - stiffness * y[1]) * inv_m,
    ]
}

/// The Jacobian of [`motion`] for the bearing's stiffness `kb`, N/m.
#[inline(always)]
fn jacobian_from<V: Lane>(kb: [[V; 2]; 2], damping: V, stiffness: V, inv_m: V) -> [[V; 4]; 4] {
    let (zero, one) = (V::splat(0.0), V::splat(1.0));
    let mut a = [[zero; 4]; 4];
    a[0][2] = one;
    a[1][3] = one;
    for r in 0..2 {
        for c in 0..2 {
            let eye = if r == c { one } else { zero };
            a[2 + r][c] = (kb[r][c] - stiffness * eye) * inv_m;
            a[2 + r][2 + c] = -damping * inv_m * eye;
        }
    }
    a
}

/// What one ball does at one instant: for drawing the geometry (Figs. 1-2) and for
/// inspecting a state.
#[derive(Debug, Clone, Copy)]
pub struct BallContact {
    /// theta_i, the cage angle of the ball about the inner-ring centre (eq. 14).
    pub theta: f64,
    /// theta~_i, the angle of the ball centre about the outer-ring centre (eq. 20);
    /// equal to theta in the traditional model.
    pub theta_tilde: f64,
    /// Ball centre R_c (eqs. 18-19), m.
    pub centre: [f64; 2],
    /// R_t, the ball's point on the line from O through R_c (eqs. 21-22), m.
    pub outer_point: [f64; 2],
    /// delta_i, m (positive in contact), the defect's drop included.
    pub deformation: f64,
    /// How much a defect takes off delta_i here, m (0 without one).
    pub defect_drop: f64,
    /// Force of this ball on the inner ring, N.
    pub force: [f64; 2],
}

/// The rotor on its bearing: everything eqs. (1)-(23) need, in SI.
#[derive(Debug, Clone)]
pub struct RotorBearing {
    /// The bearing's geometry and contact constant.
    pub bearing: Bearing,
    /// Which deformation and force direction the balls have (traditional or
    /// improved, section 2 of the paper).
    pub model: ContactModel,
    /// Rotor mass m, kg.
    pub mass: f64,
    /// Support damping c (the same in x and y), N s/m.
    pub damping: f64,
    /// Support stiffness k (the same in x and y), N/m.
    pub stiffness: f64,
    /// Mass eccentricity e, m.
    pub eccentricity: f64,
    /// Shaft angular speed w = 2 pi n / 60, rad/s.
    pub omega: f64,
    /// Radial load W in -y, N.
    pub load: f64,
    /// A localized defect, none by default; set it with [`RotorBearing::set_defect`].
    pub defect: Option<DefectModel>,
    /// How eq. (20)'s arctangent is read (improved model only).
    pub angle_reading: AngleReading,
    /// The clearance the traditional model subtracts (traditional model only).
    pub traditional_clearance: TraditionalClearance,
}

impl RotorBearing {
    /// Build the model from a validated parameter set (units converted to SI here),
    /// with the set's `[defect]` if it has one.
    pub fn from_params(p: &Params) -> RotorBearing {
        let d_b = p.bearing.ball_diameter_mm * 1e-3;
        let d_p = p.bearing.pitch_diameter_mm * 1e-3;
        let c_b = match (&p.bearing.hertz_constant, &p.bearing.material) {
            (Some(c_b), _) => *c_b,
            (None, Some(m)) => {
                hertz::hertz_constant(&hertz::HertzInput {
                    ball_diameter_m: d_b,
                    pitch_diameter_m: d_p,
                    youngs_modulus_pa: m.youngs_modulus_gpa * 1e9,
                    poisson_ratio: m.poisson_ratio,
                    inner_groove_curvature: m.inner_groove_curvature,
                    outer_groove_curvature: m.outer_groove_curvature,
                })
                .c_b
            }
            (None, None) => unreachable!("Params::validate requires a source for C_b"),
        };
        let n = p.bearing.balls as usize;
        let base = (0..n)
            .map(|i| {
                let a = 2.0 * PI * i as f64 / n as f64;
                [a.cos(), a.sin()]
            })
            .collect();
        let mut model = RotorBearing {
            bearing: Bearing {
                n_balls: n,
                r_mean: d_p / 2.0,
                r_ball: d_b / 2.0,
                // The stated gap, read as diametral or radial (the reading key).
                gap: p.bearing.gap_um * 1e-6 * p.bearing.gap_reading.diametral_factor(),
                c_b,
                // eq. (15), with the contact angle's cos a (1 for the paper's
                // deep-groove bearing).
                cage_ratio: 0.5
                    * (1.0 - d_b / d_p * p.bearing.contact_angle_deg.to_radians().cos()),
                contact_angle: p.bearing.contact_angle_deg.to_radians(),
                base,
            },
            model: p.operating.model,
            mass: p.rotor.mass_kg,
            damping: p.rotor.damping_ns_per_m,
            stiffness: p.rotor.stiffness_n_per_m,
            eccentricity: p.rotor.eccentricity_um * 1e-6,
            omega: 2.0 * PI * p.operating.speed_rpm / 60.0,
            load: match p.operating.load_reading {
                LoadReading::Given => p.operating.radial_load_n,
                LoadReading::Weight => p.rotor.mass_kg * STANDARD_GRAVITY,
            },
            defect: None,
            angle_reading: p.bearing.angle_reading,
            traditional_clearance: p.bearing.traditional_clearance,
        };
        model
            .set_defect(&DefectParams::from_config(&p.defect))
            .expect("Params::validate checks the defect against the bearing");
        model
    }

    /// Give the bearing a defect (validated against its geometry); kind `none`
    /// removes it.
    ///
    /// # Errors
    ///
    /// A defect [`DefectModel::new`] refuses for this bearing ([`DefectError`]);
    /// the model keeps the defect it had.
    pub fn set_defect(&mut self, p: &DefectParams) -> Result<(), DefectError> {
        let d = DefectModel::new(p, &self.bearing)?;
        self.defect = (d.kind() != DefectKind::None).then_some(d);
        Ok(())
    }

    /// The defect's drop for each ball at time `t`, if there is a defect.
    #[inline]
    fn defect_phase(&self, t: f64) -> Option<defect::DefectPhase<'_>> {
        self.defect
            .as_ref()
            .map(|d| d.phase(t, self.omega, self.bearing.cage_ratio))
    }

    /// Shaft frequency f_r, Hz.
    pub fn f_r(&self) -> f64 {
        self.omega / (2.0 * PI)
    }

    /// VC frequency f_vc = N w_c / (2 pi) = Bn f_r, Hz.
    pub fn f_vc(&self) -> f64 {
        self.bearing.bn() * self.f_r()
    }

    /// Cage angular speed w_c (eq. 15), rad/s.
    pub fn cage_speed(&self) -> f64 {
        self.omega * self.bearing.cage_ratio
    }

    /// What the contact of a ball reads of this bearing ([`Contact`]).
    #[inline(always)]
    fn contact(&self) -> Contact<f64> {
        let half_gap = 0.5 * self.bearing.gap;
        Contact {
            r_mean: self.bearing.r_mean,
            half_gap,
            clearance: match self.traditional_clearance {
                TraditionalClearance::Half => half_gap,
                TraditionalClearance::Full => self.bearing.gap,
            },
            rb2: 2.0 * self.bearing.r_ball,
            c_b: self.bearing.c_b,
            atan: self.angle_reading == AngleReading::Atan,
        }
    }

    /// Deformation of a ball with direction `e`, and the unit vector along which its
    /// force acts (the model's [`deformation`]).
    #[inline(always)]
    fn deformation(&self, q: [f64; 2], e: [f64; 2]) -> (f64, [f64; 2]) {
        deformation(self.model, &self.contact(), q, e)
    }

    /// (cos, sin) of the cage angle w_c t.
    #[inline]
    fn cage_phase(&self, t: f64) -> (f64, f64) {
        let (s, c) = (self.cage_speed() * t).sin_cos();
        (c, s)
    }

    /// Resultant bearing force F_b on the inner ring at time `t`, eqs. (7)-(9).
    #[inline]
    pub fn bearing_force(&self, t: f64, q: [f64; 2]) -> [f64; 2] {
        let (x, y) = self.bearing_force_xy(t, q);
        [x, y]
    }

    /// [`Self::bearing_force`] as a pair, which a call returns in two registers
    /// (an array it returns through memory, in two halves that the caller's
    /// vector load then waits for).
    #[inline]
    fn bearing_force_xy(&self, t: f64, q: [f64; 2]) -> (f64, f64) {
        // Two instances of one loop, so that the healthy one carries no defect test.
        let [x, y] = match self.defect_phase(t) {
            None => self.force_sum(t, q, |_| 0.0),
            Some(ph) => self.force_sum(t, q, |i| ph.drop(i)),
        };
        (x, y)
    }

    /// Sum of the ball forces, ball `i`'s deformation lowered by `drop(i)`.
    #[inline(always)]
    fn force_sum(&self, t: f64, q: [f64; 2], drop: impl Fn(usize) -> f64) -> [f64; 2] {
        force_sum(
            self.model,
            &self.contact(),
            &self.bearing.base,
            self.cage_phase(t),
            q,
            |i, _| drop(i),
        )
    }

    /// The bearing's stiffness matrix `dF_b/dq` at time `t` and position `q`, N/m
    /// (row `a`, column `c`: `dF_a/dq_c`): the derivative of [`Self::bearing_force`],
    /// ball by ball, the defect's drop (a function of time only) included. With `n_i`
    /// the force direction and `delta_i > 0`:
    /// - traditional, `delta = q.e - c/2`, `n = e`: `-C_b 1.5 delta^0.5 e e^T`;
    /// - improved, `delta = |R_c| - r_mean - c/2`, `n = R_c / |R_c|`:
    ///   `-C_b [1.5 delta^0.5 n n^T + delta^1.5 (I - n n^T) / |R_c|]`.
    ///
    /// What the variational equations of the Lyapunov exponents and the Floquet
    /// check linearise with ([`Self::jacobian`]).
    pub fn bearing_stiffness(&self, t: f64, q: [f64; 2]) -> [[f64; 2]; 2] {
        self.force_and_stiffness(t, q).1
    }

    /// [`Self::bearing_force`] and [`Self::bearing_stiffness`] in one pass over the
    /// balls (what the variational equations evaluate at every stage).
    pub fn force_and_stiffness(&self, t: f64, q: [f64; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
        let phase = self.defect_phase(t);
        force_and_stiffness(
            self.model,
            &self.contact(),
            &self.bearing.base,
            self.cage_phase(t),
            q,
            |i, _| phase.as_ref().map_or(0.0, |ph| ph.drop(i)),
        )
    }

    /// The equations of motion and their Jacobian at `(t, y)` in one pass over the
    /// balls: `dy` as [`System::rhs`] writes it, and [`Self::jacobian`].
    pub fn rhs_and_jacobian(&self, t: f64, y: &State, dy: &mut [f64; 4]) -> [[f64; 4]; 4] {
        let (fb, kb) = self.force_and_stiffness(t, [y[0], y[1]]);
        let fe = self.external_force(t);
        *dy = motion(fb, fe, *y, self.damping, self.stiffness, 1.0 / self.mass);
        self.jacobian_from(kb)
    }

    /// The Jacobian `d(dy/dt)/dy` of the equations of motion at `(t, y)`, row-major
    /// over `[u, v, u', v']`: the bearing's stiffness ([`Self::bearing_stiffness`])
    /// less the support's, over the mass, and the damping.
    pub fn jacobian(&self, t: f64, y: &State) -> [[f64; 4]; 4] {
        self.jacobian_from(self.bearing_stiffness(t, [y[0], y[1]]))
    }

    /// The Jacobian for the bearing's stiffness `kb`, N/m.
    fn jacobian_from(&self, kb: [[f64; 2]; 2]) -> [[f64; 4]; 4] {
        jacobian_from(kb, self.damping, self.stiffness, 1.0 / self.mass)
    }

    /// Hertz potential of the balls, sum of 0.4 C_b delta^2.5 over loaded balls, plus
    /// the support spring 0.5 k |q|^2; the bearing force is minus its gradient.
    pub fn potential_energy(&self, t: f64, q: [f64; 2]) -> f64 {
        let (cp, sp) = self.cage_phase(t);
        let phase = self.defect_phase(t);
        let mut v = 0.5 * self.stiffness * (q[0] * q[0] + q[1] * q[1]);
        for i in 0..self.bearing.n_balls {
            let e = self.bearing.ball_direction(i, cp, sp);
            let (delta, _) = self.deformation(q, e);
            let delta = delta - phase.map_or(0.0, |ph| ph.drop(i));
            if delta > 0.0 {
                v += 0.4 * self.bearing.c_b * delta * delta * delta.sqrt();
            }
        }
        v
    }

    /// How many balls touch both rings at time `t` and position `q` (deformation
    /// `delta_i >= 0`, the defect's drop included): the same deformations as the
    /// force, counted rather than summed, for telling a rotor the bearing carries
    /// from one in free flight ([`crate::dynamics::classify`]).
    pub fn balls_in_contact(&self, t: f64, q: [f64; 2]) -> usize {
        let (cp, sp) = self.cage_phase(t);
        let phase = self.defect_phase(t);
        (0..self.bearing.n_balls)
            .filter(|&i| {
                let e = self.bearing.ball_direction(i, cp, sp);
                let (delta, _) = self.deformation(q, e);
                delta - phase.as_ref().map_or(0.0, |ph| ph.drop(i)) >= 0.0
            })
            .count()
    }

    /// Every ball's geometry and force at time `t` and position `q`.
    pub fn ball_contacts(&self, t: f64, q: [f64; 2]) -> Vec<BallContact> {
        let (cp, sp) = self.cage_phase(t);
        let phase = self.defect_phase(t);
        let phi = self.cage_speed() * t;
        (0..self.bearing.n_balls)
            .map(|i| {
                let e = self.bearing.ball_direction(i, cp, sp);
                let (delta, dir) = self.deformation(q, e);
                let defect_drop = phase.map_or(0.0, |ph| ph.drop(i));
                let delta = delta - defect_drop;
                let r = self.bearing.r_mean;
                let centre = [q[0] + r * e[0], q[1] + r * e[1]];
                // theta~ from the outer-ring centre (eq. 20): atan2 for the quadrant,
                // or the principal value under `angle_reading = "atan"`.
                let theta_tilde = match self.angle_reading {
                    AngleReading::Atan2 => centre[1].atan2(centre[0]),
                    AngleReading::Atan => (centre[1] / centre[0]).atan(),
                };
                let rb = self.bearing.r_ball;
                let (ct, st) = (theta_tilde.cos(), theta_tilde.sin());
                // The magnitude as the force sum computes it (`bearing_force`), so that
                // the balls' forces add up to the bearing's to the bit.
                let mag = if delta > 0.0 {
                    self.bearing.c_b * delta * delta.sqrt()
                } else {
                    0.0
                };
                BallContact {
                    theta: (2.0 * PI * i as f64 / self.bearing.n_balls as f64 + phi)
                        .rem_euclid(2.0 * PI),
                    theta_tilde: match self.model {
                        ContactModel::Traditional => {
                            (2.0 * PI * i as f64 / self.bearing.n_balls as f64 + phi)
                                .rem_euclid(2.0 * PI)
                        }
                        ContactModel::Improved => theta_tilde.rem_euclid(2.0 * PI),
                    },
                    centre,
                    // eqs. (21)-(22)
                    outer_point: [centre[0] + rb * ct, centre[1] + rb * st],
                    deformation: delta,
                    defect_drop,
                    force: [-mag * dir[0], -mag * dir[1]],
                }
            })
            .collect()
    }

    /// The external forcing at time `t`: unbalance (eq. 6) and the radial load.
    #[inline]
    pub fn external_force(&self, t: f64) -> [f64; 2] {
        external_force(
            self.unbalance_force(),
            self.load,
            (self.omega * t).sin_cos(),
        )
    }

    /// The unbalance force m e w^2, N.
    #[inline]
    pub(crate) fn unbalance_force(&self) -> f64 {
        self.mass * self.eccentricity * self.omega * self.omega
    }

    /// Angular frequency of the contact mode at the static rest position, rad/s:
    /// the natural scale of the velocities, used to set the solver's absolute
    /// tolerance on them. Estimated from the load-deflection slope of the most
    /// loaded ball, `1.5 C_b delta^0.5`, at least the support stiffness.
    pub fn contact_mode_omega(&self) -> f64 {
        let w = self.load.max(self.mass * STANDARD_GRAVITY * 1e-3);
        let delta = (w / self.bearing.c_b).powf(2.0 / 3.0);
        let k = 1.5 * self.bearing.c_b * delta.sqrt() + self.stiffness;
        (k / self.mass).sqrt()
    }

    /// The rotor's acceleration `(u'', v'')` in state `y = [u, v, u', v']` at time
    /// `t`, m/s^2: what an accelerometer on the rotor reads, straight from the
    /// equations of motion.
    pub fn acceleration(&self, t: f64, y: &State) -> [f64; 2] {
        let mut dy = [0.0; 4];
        self.rhs(t, y, &mut dy);
        [dy[2], dy[3]]
    }
}

/// The equations of motion (eqs. 1-2), state `[u, v, u', v']`.
impl System<4> for RotorBearing {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &State, dy: &mut [f64; 4]) {
        let (x, z) = self.bearing_force_xy(t, [y[0], y[1]]);
        let fb = [x, z];
        let fe = self.external_force(t);
        *dy = motion(fb, fe, *y, self.damping, self.stiffness, 1.0 / self.mass);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(kind: ContactModel) -> RotorBearing {
        let mut m = RotorBearing::from_params(&Params::paper());
        m.model = kind;
        m
    }

    /// 200 probe instants and rotor positions `(k, t, q)`: t by 1 ms, q turning by
    /// 0.37 rad and growing from 0.3 to 4.3 times the gap `c`, so that they cross
    /// the clearance and go well beyond it.
    fn probes(c: f64) -> impl Iterator<Item = (u32, f64, [f64; 2])> {
        (0..200).map(move |k| {
            let (t, a) = (1e-3 * f64::from(k), 0.37 * f64::from(k));
            let r = c * (0.3 + 0.02 * f64::from(k));
            (k, t, [r * a.cos(), r * a.sin()])
        })
    }

    #[test]
    fn the_readings_change_the_gap_and_the_load_as_documented() {
        let mut p = Params::paper();
        p.bearing.gap_reading = crate::config::GapReading::Radial;
        p.operating.load_reading = LoadReading::Weight;
        p.rotor.mass_kg = 2.0;
        let m = RotorBearing::from_params(&p);
        // A radial clearance of 10 um is a diametral gap of 20 um.
        assert_eq!(m.bearing.gap, 2.0 * p.bearing.gap_um * 1e-6);
        // The weight reading ignores radial_load_n and follows the mass.
        assert_eq!(m.load, 2.0 * STANDARD_GRAVITY);
        let paper = RotorBearing::from_params(&Params::paper());
        assert_eq!(paper.bearing.gap, Params::paper().bearing.gap_um * 1e-6);
        assert_eq!(paper.load, Params::paper().operating.radial_load_n);
    }

    #[test]
    fn the_atan_reading_unloads_the_balls_left_of_the_outer_ring_centre() {
        // Pushed 3 gaps down-left, with the cage at 0: ball 5 (225 degrees, R_x < 0)
        // and ball 6 (270 degrees, R_x = u + 0 < 0) are loaded under atan2; under
        // atan their R_t falls inside the ball, delta = delta_atan2 - 2 r_b, no load;
        // ball 7 (315 degrees, R_x > 0) is the same to the bit.
        let mut p = Params::paper();
        let atan2 = RotorBearing::from_params(&p);
        p.bearing.angle_reading = AngleReading::Atan;
        let atan = RotorBearing::from_params(&p);
        let c = atan2.bearing.gap;
        let q = [-c, -3.0 * c];
        let (a, b) = (atan2.ball_contacts(0.0, q), atan.ball_contacts(0.0, q));
        for i in [5, 6] {
            assert!(a[i].centre[0] < 0.0 && a[i].deformation > 0.0, "{:?}", a[i]);
            let want = a[i].deformation - 2.0 * atan2.bearing.r_ball;
            assert!((b[i].deformation - want).abs() < 1e-15, "{:?}", b[i]);
            assert_eq!(b[i].force, [0.0, 0.0]);
            // theta~ is off by pi there (eq. 20 as a principal value).
            let d = (a[i].theta_tilde - b[i].theta_tilde).rem_euclid(2.0 * PI);
            assert!((d - PI).abs() < 1e-12, "{d}");
        }
        assert!(a[7].centre[0] > 0.0 && a[7].deformation > 0.0);
        assert_eq!(a[7].deformation.to_bits(), b[7].deformation.to_bits());
        let (fa, fb) = (atan2.bearing_force(0.0, q), atan.bearing_force(0.0, q));
        // Without the left balls the bearing pushes the rotor less to the right.
        assert!(fb[0] < fa[0] - 1.0, "{fa:?} {fb:?}");
        // The traditional model has no theta~: the key changes no bit of it.
        p.operating.model = ContactModel::Traditional;
        let trad_atan = RotorBearing::from_params(&p);
        p.bearing.angle_reading = AngleReading::Atan2;
        let trad = RotorBearing::from_params(&p);
        assert_eq!(
            trad.bearing_force(0.0, q).map(f64::to_bits),
            trad_atan.bearing_force(0.0, q).map(f64::to_bits)
        );
    }

    #[test]
    fn the_full_traditional_clearance_doubles_the_clearance_of_the_traditional_model_only() {
        let mut p = Params::paper();
        p.operating.model = ContactModel::Traditional;
        let half = RotorBearing::from_params(&p);
        p.bearing.traditional_clearance = TraditionalClearance::Full;
        let full = RotorBearing::from_params(&p);
        let c = half.bearing.gap;
        // Centred: c/2 on every ball under half, c under full.
        for (h, f) in half
            .ball_contacts(0.01, [0.0, 0.0])
            .iter()
            .zip(full.ball_contacts(0.01, [0.0, 0.0]))
        {
            assert!((h.deformation + c / 2.0).abs() < 1e-18);
            assert!((f.deformation + c).abs() < 1e-18);
        }
        // Straight down by 0.75 c: ball 6 (270 degrees at t = 0) is loaded by c/4
        // under half and free under full.
        let q = [0.0, -0.75 * c];
        assert!(half.bearing_force(0.0, q)[1] > 0.0);
        assert_eq!(full.bearing_force(0.0, q), [0.0, 0.0]);
        // The improved model does not read the key.
        p.operating.model = ContactModel::Improved;
        let a = RotorBearing::from_params(&p);
        p.bearing.traditional_clearance = TraditionalClearance::Half;
        let b = RotorBearing::from_params(&p);
        let q = [1e-6, -9e-6];
        assert_eq!(
            a.bearing_force(0.0, q).map(f64::to_bits),
            b.bearing_force(0.0, q).map(f64::to_bits)
        );
    }

    #[test]
    fn paper_set_gives_bn_3_5_and_the_papers_vc_frequencies() {
        let mut m = model(ContactModel::Improved);
        assert!((m.bearing.bn() - 3.5).abs() < 1e-12);
        // The paper: 16.3 Hz at 280 rpm, 70.1 Hz at 1200 rpm (rounding of 16.33, 70.0).
        m.omega = 2.0 * PI * 280.0 / 60.0;
        assert!((m.f_vc() - 16.3).abs() < 0.05, "{}", m.f_vc());
        m.omega = 2.0 * PI * 1200.0 / 60.0;
        assert!((m.f_vc() - 70.1).abs() < 0.15, "{}", m.f_vc());
    }

    #[test]
    fn centred_rotor_has_half_gap_clearance_on_every_ball() {
        for kind in [ContactModel::Traditional, ContactModel::Improved] {
            let m = model(kind);
            for b in m.ball_contacts(0.0123, [0.0, 0.0]) {
                assert!((b.deformation + m.bearing.gap / 2.0).abs() < 1e-18);
                // R_t lies on r_outer(c) - c/2 = r_mean + r_ball from O (eqs. 17, 21-23)
                let rt = (b.outer_point[0].powi(2) + b.outer_point[1].powi(2)).sqrt();
                assert!((rt - (m.bearing.r_outer() - m.bearing.gap / 2.0)).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn balls_in_contact_counts_what_the_geometry_says() {
        // Centred with clearance: none. Pushed straight down by c/2 + 1 µm in the
        // traditional model, ball i touches when q.e_i = (c/2 + 1 µm)(-sin theta_i)
        // >= c/2, i.e. sin theta_i <= -c / (c + 2 µm) = -5/6 for the 10 µm gap: at
        // t = 0 (theta_i = 2 pi i / 8) only ball 6 (theta = 270°), checked by hand.
        let m = model(ContactModel::Traditional);
        let c = m.bearing.gap;
        assert_eq!(m.balls_in_contact(0.0, [0.0, 0.0]), 0);
        assert_eq!(m.balls_in_contact(0.0, [0.0, -(c / 2.0 + 1e-6)]), 1);
        // Far beyond the gap every ball with a downward direction touches (3 of 8
        // have sin theta < -0.5 ... here all with q.e_i >= c/2: 225°, 270°, 315°).
        assert_eq!(m.balls_in_contact(0.0, [0.0, -10.0 * c]), 3);
        // Against the per-ball geometry of ball_contacts, both models, many states.
        for kind in [ContactModel::Traditional, ContactModel::Improved] {
            let m = model(kind);
            for (k, t, q) in probes(c) {
                let by_geometry = m
                    .ball_contacts(t, q)
                    .iter()
                    .filter(|b| b.deformation >= 0.0)
                    .count();
                assert_eq!(m.balls_in_contact(t, q), by_geometry, "{kind:?} {k}");
            }
        }
    }

    #[test]
    fn the_balls_forces_add_up_to_the_bearing_force_to_the_bit() {
        // Reference: the force sum of the equations of motion. Summed in ball order
        // from zero, each ball's force of `ball_contacts` (what the schematic figures
        // draw) gives `bearing_force` exactly, in both models, at the probes across
        // the gap and well beyond it; a magnitude computed otherwise (`powf(1.5)`) differs in
        // the last bits of some states.
        for kind in [ContactModel::Traditional, ContactModel::Improved] {
            let m = model(kind);
            for (k, t, q) in probes(m.bearing.gap) {
                let sum = m
                    .ball_contacts(t, q)
                    .iter()
                    .fold([0.0, 0.0], |f, b| [f[0] + b.force[0], f[1] + b.force[1]]);
                let want = m.bearing_force(t, q);
                assert_eq!(
                    sum.map(f64::to_bits),
                    want.map(f64::to_bits),
                    "{kind:?} {k}: {sum:?} against {want:?}"
                );
            }
        }
    }

    #[test]
    fn theta_tilde_is_less_than_theta_only_ahead_of_the_displacement() {
        // Eq. (20) and the paper's "the angle of the new model is less than the
        // displacement angle of the traditional model": to first order in |q| / r_mean,
        // theta~ - theta = (|q| / r_mean) sin(phi_q - theta). Less for a ball ahead of
        // the displacement direction (sin(phi_q - theta) < 0), more behind it: a
        // statement about the drawn ball, not the response (paper/REPRODUCTION.md).
        let m = model(ContactModel::Improved);
        let (d, phi_q): (f64, f64) = (4.0e-6, 0.3);
        let q = [d * phi_q.cos(), d * phi_q.sin()];
        let (mut ahead, mut behind) = (0, 0);
        for b in m.ball_contacts(0.0123, q) {
            let diff = (b.theta_tilde - b.theta + PI).rem_euclid(2.0 * PI) - PI;
            let first_order = d / m.bearing.r_mean * (phi_q - b.theta).sin();
            assert!(
                (diff - first_order).abs() < 0.05 * first_order.abs() + 1e-12,
                "theta {}: {diff} vs {first_order}",
                b.theta
            );
            if first_order < -1e-9 {
                assert!(diff < 0.0);
                ahead += 1;
            } else if first_order > 1e-9 {
                assert!(diff > 0.0);
                behind += 1;
            }
        }
        assert!(ahead > 0 && behind > 0, "{ahead} ahead, {behind} behind");
    }

    #[test]
    fn improved_deformation_is_the_exact_distance() {
        // delta_i = |R_t| - r_outer(c) (eq. 23), computed the naive way.
        let m = model(ContactModel::Improved);
        let q = [3.0e-6, -7.0e-6];
        for b in m.ball_contacts(0.031, q) {
            let naive =
                (b.outer_point[0].powi(2) + b.outer_point[1].powi(2)).sqrt() - m.bearing.r_outer();
            // naive subtraction loses ~1e-17 m to rounding on a 3e-2 m radius
            assert!(
                (b.deformation - naive).abs() < 1e-14,
                "{} {}",
                b.deformation,
                naive
            );
        }
    }

    /// The model with a shallow outer-race spall under ball 6 (at 270 degrees at
    /// t = 0): the ball stays loaded but with less deformation.
    fn with_spall(kind: ContactModel) -> RotorBearing {
        let mut m = model(kind);
        m.set_defect(&DefectParams {
            kind: DefectKind::Outer,
            depth_m: 1e-6,
            width_rad: 4f64.to_radians(),
            position_rad: 1.5 * PI,
            slip_fraction: 0.0,
            seed: 0,
        })
        .unwrap();
        m
    }

    #[test]
    fn force_is_minus_gradient_of_potential_with_a_defect() {
        // The drop does not depend on q, so F = -grad V must survive it; same
        // central-difference bound as without a defect. Ball 6 must be in the spall
        // and still loaded for the test to test anything.
        for kind in [ContactModel::Traditional, ContactModel::Improved] {
            let m = with_spall(kind);
            let (t, q) = (1e-5, [1.0e-6, -1.2e-5]);
            let b = m.ball_contacts(t, q)[6];
            assert!(b.defect_drop > 0.0 && b.deformation > 0.0, "{b:?}");
            let f = m.bearing_force(t, q);
            let h = 1e-11;
            for axis in 0..2 {
                let (mut qp, mut qm) = (q, q);
                qp[axis] += h;
                qm[axis] -= h;
                let grad = (m.potential_energy(t, qp) - m.potential_energy(t, qm)) / (2.0 * h);
                assert!(
                    (f[axis] + grad).abs() < 1e-5 * f[axis].abs().max(1.0),
                    "{kind}: {} vs {}",
                    f[axis],
                    -grad
                );
            }
            // The ball forces that ball_contacts reports add up to the bearing force
            // (a second code path: powf and atan2 there), to rounding.
            let sum = m
                .ball_contacts(t, q)
                .iter()
                .fold([0.0, 0.0], |s, b| [s[0] + b.force[0], s[1] + b.force[1]]);
            for axis in 0..2 {
                assert!((sum[axis] - f[axis]).abs() < 1e-12 * f[axis].abs().max(1.0));
            }
        }
    }

    #[test]
    fn a_zero_depth_defect_changes_no_bit_of_the_force() {
        for kind in [ContactModel::Traditional, ContactModel::Improved] {
            let healthy = model(kind);
            for dk in [DefectKind::Outer, DefectKind::Inner, DefectKind::Ball] {
                let mut m = model(kind);
                m.set_defect(&DefectParams {
                    kind: dk,
                    depth_m: 0.0,
                    width_rad: 0.7,
                    position_rad: 4.0,
                    slip_fraction: 0.1,
                    seed: 3,
                })
                .unwrap();
                assert!(m.defect.is_some());
                for k in 0..200 {
                    let t = f64::from(k) * 1.3e-4;
                    let y = [1e-6 * f64::from(k).sin(), -6e-6, 1e-3, -2e-3];
                    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
                    healthy.rhs(t, &y, &mut a);
                    m.rhs(t, &y, &mut b);
                    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{dk} t {t}");
                }
            }
        }
    }

    #[test]
    fn acceleration_is_newtons_second_law() {
        // m a = sum of the ball forces (summed here from ball_contacts) + unbalance
        // and load - c v - k q, with a defect in play; to rounding.
        for kind in [ContactModel::Traditional, ContactModel::Improved] {
            let mut m = with_spall(kind);
            m.stiffness = 1e5;
            let (t, y) = (1e-5, [1.0e-6, -1.2e-5, 3e-3, -1e-3]);
            let fb = m
                .ball_contacts(t, [y[0], y[1]])
                .iter()
                .fold([0.0, 0.0], |s, b| [s[0] + b.force[0], s[1] + b.force[1]]);
            let fe = m.external_force(t);
            let a = m.acceleration(t, &y);
            for axis in 0..2 {
                let want = (fb[axis] + fe[axis] - m.damping * y[2 + axis] - m.stiffness * y[axis])
                    / m.mass;
                assert!(
                    (a[axis] - want).abs() < 1e-12 * want.abs().max(1.0),
                    "{a:?}"
                );
            }
        }
    }

    #[test]
    fn force_is_minus_gradient_of_potential() {
        for kind in [ContactModel::Traditional, ContactModel::Improved] {
            let m = model(kind);
            let q = [2.0e-6, -9.0e-6];
            let f = m.bearing_force(0.01, q);
            let h = 1e-11;
            for axis in 0..2 {
                let mut qp = q;
                let mut qm = q;
                qp[axis] += h;
                qm[axis] -= h;
                let grad =
                    (m.potential_energy(0.01, qp) - m.potential_energy(0.01, qm)) / (2.0 * h);
                // central difference error ~ h^2 V''' ~ 1e-6 relative here
                assert!(
                    (f[axis] + grad).abs() < 1e-5 * f[axis].abs().max(1.0),
                    "{kind}: {} vs {}",
                    f[axis],
                    -grad
                );
            }
        }
    }

    #[test]
    fn the_jacobian_is_the_derivative_of_the_equations_of_motion() {
        // Central differences of rhs in every state component, for both models, with
        // and without a spall (whose drop moves the balls in and out of contact); the
        // stiffness is also symmetric (the force is a gradient). A wrong factor (1 for
        // 1.5), a missing turning term or a sign fails by far more than the 1e-5.
        let with_spall = with_spall(ContactModel::Improved);
        for m in [
            model(ContactModel::Traditional),
            model(ContactModel::Improved),
            with_spall,
        ] {
            let (t, y) = (0.0123, [2.0e-6, -9.0e-6, 1e-3, -2e-3]);
            let a = m.jacobian(t, &y);
            let mut scale = [0.0f64; 4];
            for c in 0..4 {
                let h = if c < 2 { 1e-11 } else { 1e-6 };
                let (mut yp, mut ym) = (y, y);
                yp[c] += h;
                ym[c] -= h;
                let (mut fp, mut fm) = ([0.0; 4], [0.0; 4]);
                m.rhs(t, &yp, &mut fp);
                m.rhs(t, &ym, &mut fm);
                for r in 0..4 {
                    let fd = (fp[r] - fm[r]) / (2.0 * h);
                    scale[r] = scale[r].max(fd.abs());
                    assert!(
                        (a[r][c] - fd).abs() <= 1e-5 * fd.abs().max(1.0),
                        "{}: J[{r}][{c}] = {} vs {fd}",
                        m.model,
                        a[r][c]
                    );
                }
            }
            // The fused pass is the two separate ones, bit for bit.
            let mut dy = [0.0; 4];
            m.rhs(t, &y, &mut dy);
            let mut dy2 = [0.0; 4];
            assert_eq!(m.rhs_and_jacobian(t, &y, &mut dy2), a);
            assert_eq!(dy2, dy);
            let k = m.bearing_stiffness(t, [y[0], y[1]]);
            assert!((k[0][1] - k[1][0]).abs() <= 1e-12 * k[0][0].abs().max(k[1][1].abs()));
            assert!(k[1][1] < -1e6, "loaded below: {k:?}");
        }
    }
}
