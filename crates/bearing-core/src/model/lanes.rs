//! The model for `K` trajectories at once, in lanes ([`crate::solver::lanes`]): the
//! physics of [`super`] (written once over [`Lane`]) instantiated for [`L`]`<K>`, so
//! that lane `l` of [`RotorLanes`]' right-hand side is, bit for bit, what lane `l`'s
//! [`RotorBearing`] gives on its own.
//!
//! Every number of a trajectory may differ from lane to lane (speed, gap, masses,
//! eccentricity, load, Hertz constant, geometry, angle reading, the traditional
//! clearance, a defect or none); what the lanes share is the shape of the loop over
//! the balls: the ball count (and so the balls' base angles) and the contact model.
//! [`lane_groups`] sorts models into groups that can share lanes. What is not
//! `+ - * /` or `sqrt` stays scalar per lane, as the one-trajectory code calls it:
//! the `sin_cos` of the cage and unbalance phases, the `hypot` of the stiffness,
//! and a defect's drop (only for the balls in contact, only in the lanes with a
//! defect).

use super::defect::DefectPhase;
use super::{external_force, force_and_stiffness, force_sum, jacobian_from, motion, Contact};
use super::{ContactModel, RotorBearing};
use crate::solver::lanes::{use_avx2, Lane, LaneSystem, Lanes, Mask, L};
use std::cell::Cell;

/// Why models cannot share one group of lanes.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LaneError {
    /// No models, more models than lanes, or a lane index beyond the lanes.
    #[error("lanes: {models} models for {lanes} lanes; allowed: 1 to {lanes}")]
    Count {
        /// The models given (for a lane index, the index + 1).
        models: usize,
        /// K, the lanes.
        lanes: usize,
    },
    /// A model that differs from the group's in what lanes share.
    #[error(
        "lanes: lane {lane} has {what} {other}, lane 0 {first}; models that differ in it \
         go in separate groups (lane_groups)"
    )]
    Mismatch {
        /// The lane of the model.
        lane: usize,
        /// What differs: `contact model` or `ball count`.
        what: &'static str,
        /// The group's (lane 0's) value.
        first: String,
        /// The model's value.
        other: String,
    },
}

/// Group the models that can share lanes (the same contact model and ball count):
/// the indices of each group, in the order of their first model.
pub fn lane_groups(models: &[&RotorBearing]) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, m) in models.iter().enumerate() {
        match groups
            .iter_mut()
            .find(|g| compatible(models[g[0]], m).is_none())
        {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    groups
}

/// What differs between `a` and `b` that lanes must share, if anything.
fn compatible(a: &RotorBearing, b: &RotorBearing) -> Option<(&'static str, String, String)> {
    if a.model != b.model {
        return Some(("contact model", a.model.to_string(), b.model.to_string()));
    }
    let bits = |m: &RotorBearing| -> Vec<[u64; 2]> {
        m.bearing
            .base()
            .iter()
            .map(|b| b.map(f64::to_bits))
            .collect()
    };
    if a.bearing.n_balls != b.bearing.n_balls || bits(a) != bits(b) {
        return Some((
            "ball count",
            a.bearing.n_balls.to_string(),
            b.bearing.n_balls.to_string(),
        ));
    }
    None
}

/// The [`LaneSystem`] of a type whose `#[inline(always)] fn rhs_body` evaluates its
/// `$n` states in lanes: the body compiled twice, as is (the portable fallback) and
/// inlined into an AVX2 function, chosen at run time (see [`crate::solver::lanes`]).
macro_rules! lane_system {
    ($ty:ident, $n:literal) => {
        impl<const K: usize> $ty<K> {
            /// `rhs_body` compiled for AVX2 (see [`crate::solver::lanes`]).
            #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
            #[target_feature(enable = "avx2")]
            fn rhs_avx2(
                &self,
                active: &[bool; K],
                t: &Lanes<K>,
                y: &[Lanes<K>; $n],
                dy: &mut [Lanes<K>; $n],
            ) {
                self.rhs_body(active, t, y, dy);
            }
        }

        impl<const K: usize> LaneSystem<$n, K> for $ty<K> {
            #[inline]
            fn rhs_lanes(
                &self,
                active: &[bool; K],
                t: &Lanes<K>,
                y: &[Lanes<K>; $n],
                dy: &mut [Lanes<K>; $n],
            ) {
                #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
                if use_avx2::<K>() {
                    // SAFETY: the CPU has AVX2 (use_avx2 detected it at run time).
                    return unsafe { self.rhs_avx2(active, t, y, dy) };
                }
                self.rhs_body(active, t, y, dy);
            }
        }
    };
}

/// Up to `K` rotor models side by side, one per lane: a [`LaneSystem`] of the
/// equations of motion. Lanes beyond the models given repeat the first model and
/// are never asked for (a driver leaves them inactive). It keeps a copy of each
/// lane's model, so that a lane can take its next unit of work ([`Self::replace`])
/// while the others go on.
#[derive(Debug, Clone)]
pub struct RotorLanes<const K: usize> {
    /// The model the group was made with: the shape every lane shares.
    group: RotorBearing,
    models: [RotorBearing; K],
    len: usize,
    model: ContactModel,
    contact: Contact<L<K>>,
    /// w_c = w (w_c / w), rad/s.
    cage_speed: L<K>,
    omega: L<K>,
    /// m e w^2, N.
    unbalance: L<K>,
    load: L<K>,
    damping: L<K>,
    stiffness: L<K>,
    inv_mass: L<K>,
    /// Lanes with a defect.
    defect: Mask<K>,
    /// The phases of each lane's last evaluation: stages 6 and 7 of a step are at
    /// the same instant, whose `sin_cos` need not be computed twice.
    last: Cell<Phases<K>>,
}

/// Two lane values: a (cos, sin) or (sin, cos) of a phase.
type Pair<const K: usize> = (L<K>, L<K>);

/// `sin_cos` of the cage and unbalance angles at an instant, per lane.
#[derive(Debug, Clone, Copy)]
struct Phases<const K: usize> {
    /// The instant (NaN: none yet).
    t: [f64; K],
    /// (sin, cos) of w_c t.
    cage: ([f64; K], [f64; K]),
    /// (sin, cos) of w t.
    unbalance: ([f64; K], [f64; K]),
}

impl<const K: usize> RotorLanes<K> {
    /// Put `models` (1 to `K` of them, able to share lanes: see [`lane_groups`]) in
    /// lanes `0..models.len()`.
    ///
    /// # Errors
    ///
    /// [`LaneError::Count`] for no models or more than `K`;
    /// [`LaneError::Mismatch`] for a model whose contact model or ball count is not
    /// the first's.
    pub fn new(models: &[&RotorBearing]) -> Result<Self, LaneError> {
        if models.is_empty() || models.len() > K {
            return Err(LaneError::Count {
                models: models.len(),
                lanes: K,
            });
        }
        for (lane, m) in models.iter().enumerate() {
            if let Some((what, first, other)) = compatible(models[0], m) {
                return Err(LaneError::Mismatch {
                    lane,
                    what,
                    first,
                    other,
                });
            }
        }
        let first = models[0];
        let z = L([0.0; K]);
        let mut lanes = RotorLanes {
            group: first.clone(),
            models: std::array::from_fn(|_| first.clone()),
            len: models.len(),
            model: first.model,
            contact: Contact {
                r_mean: z,
                half_gap: z,
                clearance: z,
                rb2: z,
                c_b: z,
                atan: Mask([0; K]),
            },
            cage_speed: z,
            omega: z,
            unbalance: z,
            load: z,
            damping: z,
            stiffness: z,
            inv_mass: z,
            defect: Mask([0; K]),
            last: Cell::new(Phases {
                t: [f64::NAN; K],
                cage: ([0.0; K], [0.0; K]),
                unbalance: ([0.0; K], [0.0; K]),
            }),
        };
        for l in 0..K {
            lanes.fill(l, models.get(l).copied().unwrap_or(first));
        }
        Ok(lanes)
    }

    /// Put `model` in lane `l` in place of what it held (a lane taking its next
    /// unit of work), if it can share the group's lanes.
    ///
    /// # Errors
    ///
    /// [`LaneError::Count`] for `l >= K`; [`LaneError::Mismatch`] for a model whose
    /// contact model or ball count is not the group's. The lane is left as it was.
    pub fn replace(&mut self, l: usize, model: &RotorBearing) -> Result<(), LaneError> {
        if l >= K {
            return Err(LaneError::Count {
                models: l + 1,
                lanes: K,
            });
        }
        if let Some((what, first, other)) = compatible(&self.group, model) {
            return Err(LaneError::Mismatch {
                lane: l,
                what,
                first,
                other,
            });
        }
        self.fill(l, model);
        self.len = self.len.max(l + 1);
        Ok(())
    }

    /// Lane `l`'s numbers from `m` (which shares the group's contact model and balls).
    fn fill(&mut self, l: usize, m: &RotorBearing) {
        self.models[l] = m.clone();
        let c = m.contact();
        self.contact.r_mean.0[l] = c.r_mean;
        self.contact.half_gap.0[l] = c.half_gap;
        self.contact.clearance.0[l] = c.clearance;
        self.contact.rb2.0[l] = c.rb2;
        self.contact.c_b.0[l] = c.c_b;
        self.contact.atan.set(l, c.atan);
        self.cage_speed.0[l] = m.cage_speed();
        self.omega.0[l] = m.omega;
        self.unbalance.0[l] = m.unbalance_force();
        self.load.0[l] = m.load;
        self.damping.0[l] = m.damping;
        self.stiffness.0[l] = m.stiffness;
        self.inv_mass.0[l] = 1.0 / m.mass;
        self.defect.set(l, m.defect.is_some());
        let mut last = self.last.get();
        last.t[l] = f64::NAN;
        self.last.set(last);
    }

    /// How many lanes hold a model.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Never true: a group holds at least one model.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The model of lane `l`.
    pub fn model(&self, l: usize) -> &RotorBearing {
        &self.models[l]
    }

    /// The cage phase `(cos, sin) w_c t`, the unbalance phase `(sin, cos) w t` and
    /// the defect's phase of the lanes of `active` at their `t`.
    #[inline(always)]
    fn cage_and_drops(
        &self,
        active: &[bool; K],
        t: L<K>,
    ) -> (Pair<K>, Pair<K>, [Option<DefectPhase<'_>>; K]) {
        let mut last = self.last.get();
        let fresh = Mask::from_bools(std::array::from_fn(|l| {
            active[l] && last.t[l].to_bits() != t.0[l].to_bits()
        }));
        if L::<K>::any(fresh) {
            let (cs, cc) = (self.cage_speed * t).sin_cos_where(fresh);
            let (us, uc) = (self.omega * t).sin_cos_where(fresh);
            for l in (0..K).filter(|&l| fresh.get(l)) {
                last.t[l] = t.0[l];
                (last.cage.0[l], last.cage.1[l]) = (cs.0[l], cc.0[l]);
                (last.unbalance.0[l], last.unbalance.1[l]) = (us.0[l], uc.0[l]);
            }
            self.last.set(last);
        }
        let (s, c) = (L(last.cage.0), L(last.cage.1));
        let unbalance = (L(last.unbalance.0), L(last.unbalance.1));
        let phases = std::array::from_fn(|l| {
            if active[l] && self.defect.get(l) {
                let m = &self.models[l];
                m.defect
                    .as_ref()
                    .map(|d| d.phase(t.0[l], m.omega, m.bearing.cage_ratio))
            } else {
                None
            }
        });
        ((c, s), unbalance, phases)
    }

    #[inline(always)]
    fn rhs_body(
        &self,
        active: &[bool; K],
        t: &Lanes<K>,
        y: &[Lanes<K>; 4],
        dy: &mut [Lanes<K>; 4],
    ) {
        let (t, y) = (L(*t), y.map(L));
        let q = [y[0], y[1]];
        let base = self.group.bearing.base();
        let (cage, unbalance, phases) = self.cage_and_drops(active, t);
        let with_defect = L::<K>::and(Mask::from_bools(*active), self.defect);
        let fb = if L::<K>::any(with_defect) {
            force_sum(self.model, &self.contact, base, cage, q, |i, touch| {
                L::splat(0.0).map_where(L::<K>::and(touch, with_defect), |l, _| {
                    phases[l].as_ref().map_or(0.0, |ph| ph.drop(i))
                })
            })
        } else {
            force_sum(self.model, &self.contact, base, cage, q, |_, _| {
                L::splat(0.0)
            })
        };
        let fe = external_force(self.unbalance, self.load, unbalance);
        let d = motion(fb, fe, y, self.damping, self.stiffness, self.inv_mass);
        *dy = d.map(|v| v.0);
    }

    /// The equations of motion into `dy` and their Jacobian, in the lanes of
    /// `active`: each lane's [`RotorBearing::rhs_and_jacobian`].
    #[inline(always)]
    pub(crate) fn rhs_and_jacobian_body(
        &self,
        active: &[bool; K],
        t: &Lanes<K>,
        y: &[Lanes<K>; 4],
        dy: &mut [Lanes<K>; 4],
    ) -> [[L<K>; 4]; 4] {
        let (t, y) = (L(*t), y.map(L));
        let q = [y[0], y[1]];
        let base = self.group.bearing.base();
        let (cage, unbalance, phases) = self.cage_and_drops(active, t);
        let with_defect = L::<K>::and(Mask::from_bools(*active), self.defect);
        // Two instances of one loop, so that the healthy one makes no call.
        let (fb, kb) = if L::<K>::any(with_defect) {
            force_and_stiffness(self.model, &self.contact, base, cage, q, |i, go| {
                L::splat(0.0).map_where(L::<K>::and(go, with_defect), |l, _| {
                    phases[l].as_ref().map_or(0.0, |ph| ph.drop(i))
                })
            })
        } else {
            force_and_stiffness(self.model, &self.contact, base, cage, q, |_, _| {
                L::splat(0.0)
            })
        };
        let fe = external_force(self.unbalance, self.load, unbalance);
        *dy = motion(fb, fe, y, self.damping, self.stiffness, self.inv_mass).map(|v| v.0);
        jacobian_from(kb, self.damping, self.stiffness, self.inv_mass)
    }
}

lane_system!(RotorLanes, 4);

/// The rotor's tangent system ([`Tangent`](crate::dynamics::exponents::Tangent) of
/// [`RotorBearing`] with two vectors) for `K` trajectories in lanes: lane `l` gives,
/// bit for bit, lane `l`'s `Tangent` (the model's laned [`RotorLanes`] pass over the balls, then the
/// vectors' products with the Jacobian summed in `Tangent`'s order).
#[derive(Debug, Clone)]
pub struct RotorTangentLanes<const K: usize>(pub RotorLanes<K>);

impl<const K: usize> RotorTangentLanes<K> {
    #[inline(always)]
    fn rhs_body(
        &self,
        active: &[bool; K],
        t: &Lanes<K>,
        y: &[Lanes<K>; 12],
        dy: &mut [Lanes<K>; 12],
    ) {
        let s: [Lanes<K>; 4] = std::array::from_fn(|i| y[i]);
        let mut ds = [[0.0; K]; 4];
        let j = self.0.rhs_and_jacobian_body(active, t, &s, &mut ds);
        dy[..4].copy_from_slice(&ds);
        // `Tangent` sums with `Iterator::sum`, a fold from the empty sum's value.
        let start = L::<K>::splat(std::iter::empty::<f64>().sum());
        for k in (4..12).step_by(4) {
            for r in 0..4 {
                let mut acc = start;
                for c in 0..4 {
                    acc = acc + j[r][c] * L(y[k + c]);
                }
                dy[k + r] = acc.0;
            }
        }
    }
}

lane_system!(RotorTangentLanes, 12);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Params;
    use crate::dynamics::run::{solver_params, static_equilibrium};
    use crate::solver::{Attempt, Dopri5, Dopri5Params, LaneDopri5, System};

    fn set(over: &[&str]) -> (Params, RotorBearing) {
        let p = Params::paper().with_overrides(over).unwrap();
        let m = RotorBearing::from_params(&p);
        (p, m)
    }

    /// Four parameter sets of one contact model: different speeds, gaps, masses,
    /// eccentricities, loads, angle readings, clearances, and defects (none, an
    /// outer-race spall with slip, a ball spall, an inner-race spall).
    fn four(model: &str) -> Vec<(Params, RotorBearing)> {
        let m = format!("model={model}");
        vec![
            // The atan reading's force jumps where a loaded ball crosses R_x = 0;
            // held near the centre by a stiff support the rotor keeps clear of it.
            set(&[
                &m,
                "speed_rpm=1200",
                "gap_um=10",
                "stiffness_n_per_m=1e6",
                "angle_reading=atan",
            ]),
            set(&[
                &m,
                "speed_rpm=1200",
                "gap_um=25",
                "mass_kg=0.9",
                "eccentricity_um=4",
                "defect_kind=outer",
                "defect_depth_um=5",
                "defect_width_deg=6",
                "defect_position_deg=270",
                "defect_slip_percent=2",
            ]),
            set(&[
                &m,
                "speed_rpm=4500",
                "gap_um=2",
                "radial_load_n=20",
                "traditional_clearance=full",
                "defect_kind=ball",
                "defect_depth_um=20",
                "defect_width_deg=20",
            ]),
            set(&[
                &m,
                "speed_rpm=700",
                "gap_um=40",
                "damping_ns_per_m=300",
                "defect_kind=inner",
                "defect_depth_um=10",
                "defect_width_deg=3",
            ]),
        ]
    }

    fn bits<const N: usize>(y: &[f64; N]) -> [u64; N] {
        y.map(f64::to_bits)
    }

    #[test]
    fn each_lane_of_the_right_hand_side_is_its_models_own() {
        for model in ["improved", "traditional"] {
            let sets = four(model);
            let models: Vec<&RotorBearing> = sets.iter().map(|(_, m)| m).collect();
            let lanes = RotorLanes::<4>::new(&models).unwrap();
            let (mut touched, mut flipped, mut dropped) = (0, 0, 0);
            for k in 0..4000u32 {
                let x = f64::from(k);
                let t = [1e-4 * x, 3e-4 * x + 0.01, 7e-5 * x, 2e-4 * x + 1.0];
                // Positions from well inside the gap to well beyond it, all around.
                let y: [[f64; 4]; 4] = std::array::from_fn(|l| {
                    let r = 1e-6 * (0.5 + 0.02 * f64::from((k * 7 + l as u32 * 13) % 2000));
                    let a = 0.37 * x + l as f64;
                    [
                        r * a.cos(),
                        r * a.sin(),
                        1e-3 * (0.1 * x).sin(),
                        -2e-3 * (0.3 * x).cos(),
                    ]
                });
                let ys: [Lanes<4>; 4] = std::array::from_fn(|i| std::array::from_fn(|l| y[l][i]));
                // A lane not asked keeps what was in dy; the others get their model's.
                let active = [true, k % 5 != 0, true, k % 3 != 1];
                let mut dy = [[f64::NAN; 4]; 4];
                lanes.rhs_lanes(&active, &t, &ys, &mut dy);
                for l in (0..4).filter(|&l| active[l]) {
                    let mut want = [0.0; 4];
                    models[l].rhs(t[l], &y[l], &mut want);
                    // The one-trajectory path is still the code of before the lanes.
                    assert_eq!(
                        bits(&want),
                        bits(&super::before::rhs(models[l], t[l], &y[l]))
                    );
                    let got: [f64; 4] = std::array::from_fn(|i| dy[i][l]);
                    assert_eq!(bits(&got), bits(&want), "{model} lane {l} k {k}");
                    let contacts = models[l].ball_contacts(t[l], [y[l][0], y[l][1]]);
                    touched += contacts.iter().filter(|b| b.deformation > 0.0).count();
                    dropped += contacts.iter().filter(|b| b.defect_drop > 0.0).count();
                    flipped += contacts
                        .iter()
                        .filter(|b| b.centre[0] < 0.0 && l == 0)
                        .count();
                }
                // The Jacobian pass too.
                let mut dyj = [[0.0; 4]; 4];
                let j = lanes.rhs_and_jacobian_body(&active, &t, &ys, &mut dyj);
                for l in (0..4).filter(|&l| active[l]) {
                    let mut want = [0.0; 4];
                    let wj = models[l].rhs_and_jacobian(t[l], &y[l], &mut want);
                    let (old_dy, old_j) = super::before::rhs_and_jacobian(models[l], t[l], &y[l]);
                    assert_eq!(bits(&want), bits(&old_dy));
                    for r in 0..4 {
                        assert_eq!(
                            bits(&wj[r]),
                            bits(&old_j[r]),
                            "{model} J of before, lane {l} k {k}"
                        );
                    }
                    let got: [f64; 4] = std::array::from_fn(|i| dyj[i][l]);
                    assert_eq!(bits(&got), bits(&want), "{model} lane {l} k {k}");
                    for r in 0..4 {
                        let got: [f64; 4] = std::array::from_fn(|c| j[r][c].0[l]);
                        assert_eq!(bits(&got), bits(&wj[r]), "{model} J lane {l} k {k}");
                    }
                }
            }
            // The states reached contact, the spalls and (atan reading, lane 0) the
            // balls left of the outer-ring centre.
            assert!(
                touched > 1000 && dropped > 20 && flipped > 1000,
                "{touched} {dropped} {flipped}"
            );
        }
    }

    /// Four trajectories of four sets integrated in lanes, each to its own end:
    /// every lane's steps, states, step counts and dense output are its own run's.
    #[test]
    fn four_trajectories_in_lanes_are_their_own_runs() {
        for model in ["improved", "traditional"] {
            let sets = four(model);
            let models: Vec<&RotorBearing> = sets.iter().map(|(_, m)| m).collect();
            let lanes = RotorLanes::<4>::new(&models).unwrap();
            let ps: [Dopri5Params<4>; 4] =
                std::array::from_fn(|l| solver_params(&sets[l].1, &sets[l].0));
            let y0: [[f64; 4]; 4] = std::array::from_fn(|l| {
                let q = static_equilibrium(models[l], 0.0);
                [q[0], q[1], 0.0, 0.0]
            });
            let t_end = [0.05, 0.08, 0.03, 0.065];
            let mut k = LaneDopri5::<4, 4>::new(&lanes, ps, [0.0; 4], y0);
            let mut solo: Vec<Dopri5<4>> = (0..4)
                .map(|l| Dopri5::new(models[l], ps[l], 0.0, y0[l]))
                .collect();
            let mut mixed = 0;
            loop {
                let go: [bool; 4] = std::array::from_fn(|l| k.t()[l] < t_end[l]);
                if !go.contains(&true) {
                    break;
                }
                let out = k.attempt(&lanes, &go);
                if out.contains(&Attempt::Rejected) && out.contains(&Attempt::Accepted) {
                    mixed += 1;
                }
                for l in (0..4).filter(|&l| out[l] == Attempt::Accepted) {
                    solo[l].step(models[l]).unwrap();
                    assert_eq!(
                        k.t()[l].to_bits(),
                        solo[l].t().to_bits(),
                        "{model} lane {l}"
                    );
                    assert_eq!(bits(&k.y_lane(l)), bits(solo[l].y()), "{model} lane {l}");
                    let (a, b) = solo[l].last_step();
                    let t = a + 0.3 * (b - a);
                    assert_eq!(bits(&k.dense_lane(l, t)), bits(&solo[l].dense(t)));
                }
                assert!(
                    !out.iter().any(|o| matches!(o, Attempt::Failed(_))),
                    "{out:?}"
                );
            }
            assert!(
                mixed > 5,
                "{model}: a lane must reject while others accept ({mixed})"
            );
            for l in 0..4 {
                let (a, b) = (k.stats(l), solo[l].stats());
                assert_eq!(
                    (a.accepted_steps, a.rejected_steps, a.rhs_evals),
                    (b.accepted_steps, b.rejected_steps, b.rhs_evals),
                    "{model} lane {l}"
                );
                assert!(k.t()[l] >= t_end[l] && k.t()[l] < t_end[l] + 1e-3);
            }
            // The ends are different instants: the lanes stopped one by one.
            assert!(k.t().windows(2).all(|w| w[0] != w[1]));
        }
    }

    /// Eight lanes (two AVX2 vectors), some empty, through advance_lanes_to.
    #[test]
    fn eight_lanes_with_empty_ones_advance_to_their_samples() {
        let mut sets = four("improved");
        sets.extend(four("improved").into_iter().take(2).map(|(p, _)| {
            let p = p.with_overrides(&["eccentricity_um=9"]).unwrap();
            let m = RotorBearing::from_params(&p);
            (p, m)
        }));
        let models: Vec<&RotorBearing> = sets.iter().map(|(_, m)| m).collect();
        let n = models.len();
        let lanes = RotorLanes::<8>::new(&models).unwrap();
        assert_eq!(lanes.len(), 6);
        let ps: [Dopri5Params<4>; 8] =
            std::array::from_fn(|l| solver_params(&sets[l % n].1, &sets[l % n].0));
        let y0: [[f64; 4]; 8] = std::array::from_fn(|l| {
            let q = static_equilibrium(models[l % n], 0.0);
            [q[0], q[1], 0.0, 0.0]
        });
        let mut k = LaneDopri5::<4, 8>::new(&lanes, ps, [0.0; 8], y0);
        let mut solo: Vec<Dopri5<4>> = (0..n)
            .map(|l| Dopri5::new(models[l], ps[l], 0.0, y0[l]))
            .collect();
        let active: [bool; 8] = std::array::from_fn(|l| l < n);
        for s in 1..200 {
            let target: [f64; 8] =
                std::array::from_fn(|l| 1.7e-4 * (1.0 + 0.1 * l as f64) * f64::from(s));
            let out = k.advance_lanes_to(&lanes, &active, &target);
            for l in 0..8 {
                if l >= n {
                    assert!(out[l].is_none());
                    continue;
                }
                let want = solo[l].advance_to(models[l], target[l]).unwrap();
                assert_eq!(
                    bits(out[l].as_ref().unwrap().as_ref().unwrap()),
                    bits(&want),
                    "lane {l} s {s}"
                );
            }
        }
    }

    #[test]
    fn models_that_cannot_share_lanes_are_grouped_apart() {
        let (_, imp) = set(&["model=improved"]);
        let (_, imp2) = set(&["model=improved", "gap_um=30", "speed_rpm=100"]);
        let (_, trad) = set(&["model=traditional"]);
        let (_, nine) = set(&["model=improved", "balls=9"]);
        let ms = [&imp, &trad, &imp2, &nine, &trad];
        assert_eq!(lane_groups(&ms), vec![vec![0, 2], vec![1, 4], vec![3]]);
        let e = RotorLanes::<4>::new(&[&imp, &trad])
            .unwrap_err()
            .to_string();
        assert!(e.contains("contact model") && e.contains("lane 1"), "{e}");
        let e = RotorLanes::<4>::new(&[&imp, &nine])
            .unwrap_err()
            .to_string();
        assert!(e.contains("ball count") && e.contains('9'), "{e}");
        let e = RotorLanes::<2>::new(&[&imp, &imp, &imp])
            .unwrap_err()
            .to_string();
        assert!(e.contains("3 models for 2 lanes"), "{e}");
        assert!(RotorLanes::<4>::new(&[&imp, &imp2]).is_ok());
    }
}

/// The model's right-hand side and Jacobian as they were written before the lanes
/// (commit 1f4554e), for the tests only: the one-trajectory path, now the physics
/// written once over [`Lane`], must still give their bits.
#[cfg(test)]
mod before {
    use super::super::{AngleReading, ContactModel, RotorBearing, TraditionalClearance};

    fn deformation(m: &RotorBearing, q: [f64; 2], e: [f64; 2]) -> (f64, [f64; 2]) {
        let half_gap = 0.5 * m.bearing.gap;
        match m.model {
            ContactModel::Traditional => {
                let clearance = match m.traditional_clearance {
                    TraditionalClearance::Half => half_gap,
                    TraditionalClearance::Full => m.bearing.gap,
                };
                (q[0] * e[0] + q[1] * e[1] - clearance, e)
            }
            ContactModel::Improved => {
                let r = m.bearing.r_mean;
                let rc = [q[0] + r * e[0], q[1] + r * e[1]];
                let norm = (rc[0] * rc[0] + rc[1] * rc[1]).sqrt();
                let qe = q[0] * e[0] + q[1] * e[1];
                let qq = q[0] * q[0] + q[1] * q[1];
                let delta = (2.0 * r * qe + qq) / (norm + r) - half_gap;
                if m.angle_reading == AngleReading::Atan && rc[0] < 0.0 {
                    let rb2 = 2.0 * m.bearing.r_ball;
                    return (delta - rb2, [-rc[0] / norm, -rc[1] / norm]);
                }
                (delta, [rc[0] / norm, rc[1] / norm])
            }
        }
    }

    fn cage_phase(m: &RotorBearing, t: f64) -> (f64, f64) {
        let (s, c) = (m.cage_speed() * t).sin_cos();
        (c, s)
    }

    fn direction(m: &RotorBearing, i: usize, cp: f64, sp: f64) -> [f64; 2] {
        let [c, s] = m.bearing.base()[i];
        [c * cp - s * sp, s * cp + c * sp]
    }

    fn bearing_force(m: &RotorBearing, t: f64, q: [f64; 2]) -> [f64; 2] {
        let phase = m.defect_phase(t);
        let (cp, sp) = cage_phase(m, t);
        let mut f = [0.0, 0.0];
        for i in 0..m.bearing.n_balls {
            let e = direction(m, i, cp, sp);
            let (delta, dir) = deformation(m, q, e);
            if delta > 0.0 {
                let delta = delta - phase.map_or(0.0, |ph| ph.drop(i));
                if delta > 0.0 {
                    let mag = m.bearing.c_b * delta * delta.sqrt();
                    f[0] -= mag * dir[0];
                    f[1] -= mag * dir[1];
                }
            }
        }
        f
    }

    fn force_and_stiffness(m: &RotorBearing, t: f64, q: [f64; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
        let (cp, sp) = cage_phase(m, t);
        let phase = m.defect_phase(t);
        let mut f = [0.0; 2];
        let mut j = [[0.0; 2]; 2];
        for i in 0..m.bearing.n_balls {
            let e = direction(m, i, cp, sp);
            let (delta, n) = deformation(m, q, e);
            if delta <= 0.0 {
                continue;
            }
            let delta = delta - phase.as_ref().map_or(0.0, |ph| ph.drop(i));
            if delta <= 0.0 {
                continue;
            }
            let root = delta.sqrt();
            let mag = m.bearing.c_b * delta * root;
            f[0] -= mag * n[0];
            f[1] -= mag * n[1];
            let turn = match m.model {
                ContactModel::Traditional => 0.0,
                ContactModel::Improved => {
                    let r = m.bearing.r_mean;
                    mag / (q[0] + r * e[0]).hypot(q[1] + r * e[1])
                }
            };
            let radial = 1.5 * m.bearing.c_b * root;
            for (a, row) in j.iter_mut().enumerate() {
                for (c, v) in row.iter_mut().enumerate() {
                    let eye = if a == c { 1.0 } else { 0.0 };
                    *v -= radial * n[a] * n[c] + turn * (eye - n[a] * n[c]);
                }
            }
        }
        (f, j)
    }

    fn external_force(m: &RotorBearing, t: f64) -> [f64; 2] {
        let fu = m.mass * m.eccentricity * m.omega * m.omega;
        let (s, c) = (m.omega * t).sin_cos();
        [fu * c, fu * s - m.load]
    }

    /// `rhs` of before.
    pub(super) fn rhs(m: &RotorBearing, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let fb = bearing_force(m, t, [y[0], y[1]]);
        let fe = external_force(m, t);
        let inv_m = 1.0 / m.mass;
        [
            y[2],
            y[3],
            (fb[0] + fe[0] - m.damping * y[2] - m.stiffness * y[0]) * inv_m,
            (fb[1] + fe[1] - m.damping * y[3] - m.stiffness * y[1]) * inv_m,
        ]
    }

    /// `rhs_and_jacobian` of before.
    pub(super) fn rhs_and_jacobian(
        m: &RotorBearing,
        t: f64,
        y: &[f64; 4],
    ) -> ([f64; 4], [[f64; 4]; 4]) {
        let (fb, kb) = force_and_stiffness(m, t, [y[0], y[1]]);
        let fe = external_force(m, t);
        let inv_m = 1.0 / m.mass;
        let dy = [
            y[2],
            y[3],
            (fb[0] + fe[0] - m.damping * y[2] - m.stiffness * y[0]) * inv_m,
            (fb[1] + fe[1] - m.damping * y[3] - m.stiffness * y[1]) * inv_m,
        ];
        let mut a = [[0.0; 4]; 4];
        a[0][2] = 1.0;
        a[1][3] = 1.0;
        for r in 0..2 {
            for c in 0..2 {
                let eye = if r == c { 1.0 } else { 0.0 };
                a[2 + r][c] = (kb[r][c] - m.stiffness * eye) * inv_m;
                a[2 + r][2 + c] = -m.damping * inv_m * eye;
            }
        }
        (dy, a)
    }
}
