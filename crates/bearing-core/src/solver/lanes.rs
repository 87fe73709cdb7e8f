//! Lanes: `K` independent trajectories integrated together, component by component
//! in SIMD registers, by one kernel ([`super::LaneDopri5`]) whose `K = 1` instance is
//! the one-trajectory [`super::Dopri5`].
//!
//! # Why the lanes give the one-trajectory bits
//!
//! A lane's arithmetic never mixes with another lane's: every vector operation is
//! lane-wise, and IEEE `+ - * /` and `sqrt` are correctly rounded in their scalar and
//! vector forms alike, so lane `l` of a vector expression is the scalar expression
//! of lane `l`'s numbers, bit for bit, as long as
//! - the expression is the scalar one, in the same order (no sum reordered, no
//!   factor hoisted differently);
//! - nothing fuses a multiply and an add: Rust never contracts `a * b + c` on its
//!   own, the code never calls `mul_add`, and the vector paths enable `avx2` only,
//!   not `fma`, so the compiler could not emit a fused instruction if it wanted;
//! - what is not `+ - * /` or `sqrt` stays scalar, per lane, exactly as the
//!   one-trajectory path calls it: the model's `sin_cos` (cage and unbalance
//!   phases), `hypot`, the defect's drop, and the step controller's `powf`.
//!
//! A branch of the one-trajectory code becomes a per-lane select ([`Lane::select`]):
//! both sides are computed, each lane keeps its own side, and a lane that the scalar
//! code would not touch is left as it was (never `x - 0 * y`, which can turn `-0`
//! into `+0` or a NaN into a different NaN).
//!
//! # SIMD: plain arrays, runtime-selected AVX2
//!
//! The lanes are plain `[f64; K]` arrays ([`Lanes`]) and loops over `0..K`, which
//! LLVM vectorises. Without target-cpu flags rustc targets x86-64's baseline, SSE2,
//! whose vectors hold two f64: the loops would run in f64x2. So each hot entry
//! point (one attempted step of [`super::LaneDopri5`], one laned right-hand side of
//! the model) exists twice, the same `#[inline(always)]` generic body compiled once
//! as is (the portable fallback) and once inlined into a
//! `#[target_feature(enable = "avx2")]` function, chosen at run time by
//! [`use_avx2`] (`is_x86_feature_detected!`, cached by std). The build needs no `-C target-cpu` and runs on any x86-64 (or any other
//! architecture, on the fallback). Why not a crate: `wide` selects its f64x4 by
//! compile-time target features (so it is f64x2 in a default build), and `pulp`'s
//! AVX2 level includes FMA, whose `mul_add` the kernel must never reach; plain
//! arrays need no dependency and keep every operation the scalar code's. Eight lanes
//! on AVX2 are two f64x4 per operation (`K = 8`); the machine's width is
//! [`native_lanes`].

/// `K` f64 values, one per lane.
pub type Lanes<const K: usize> = [f64; K];

/// A first-order system of `N` states evaluated for `K` lanes at once: lane `l` of
/// `t`, `y` and `dy` is trajectory `l`, in the layout `y[i][l]` (component `i` of
/// lane `l`), so that component `i` of all lanes is one vector.
pub trait LaneSystem<const N: usize, const K: usize> {
    /// Write `f(t_l, y_l)` into lane `l` of `dy` for every `l` with `active[l]`,
    /// bit for bit what the lane's one-trajectory system writes; the other lanes
    /// of `dy` may hold anything afterwards.
    fn rhs_lanes(
        &self,
        active: &[bool; K],
        t: &Lanes<K>,
        y: &[Lanes<K>; N],
        dy: &mut [Lanes<K>; N],
    );
}

/// A one-trajectory [`super::System`] as one lane.
pub struct One<'a, S>(pub &'a S);

impl<S: super::System<N>, const N: usize> LaneSystem<N, 1> for One<'_, S> {
    #[inline(always)]
    fn rhs_lanes(
        &self,
        _active: &[bool; 1],
        t: &Lanes<1>,
        y: &[Lanes<1>; N],
        dy: &mut [Lanes<1>; N],
    ) {
        let y: [f64; N] = std::array::from_fn(|i| y[i][0]);
        let mut d = [0.0; N];
        self.0.rhs(t[0], &y, &mut d);
        for i in 0..N {
            dy[i][0] = d[i];
        }
    }
}

/// `K` one-trajectory systems side by side, each evaluated on its own (the stages
/// of the solver still run in lanes): for systems with no laned right-hand side.
pub struct PerLane<'a, S, const K: usize>(pub [&'a S; K]);

impl<S: super::System<N>, const N: usize, const K: usize> LaneSystem<N, K> for PerLane<'_, S, K> {
    fn rhs_lanes(
        &self,
        active: &[bool; K],
        t: &Lanes<K>,
        y: &[Lanes<K>; N],
        dy: &mut [Lanes<K>; N],
    ) {
        for l in (0..K).filter(|&l| active[l]) {
            let yl: [f64; N] = std::array::from_fn(|i| y[i][l]);
            let mut d = [0.0; N];
            self.0[l].rhs(t[l], &yl, &mut d);
            for i in 0..N {
                dy[i][l] = d[i];
            }
        }
    }
}

/// Does this machine have AVX2 (detected once, then cached by std)?
#[inline]
pub fn avx2() -> bool {
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(any(target_arch = "x86", target_arch = "x86_64")))]
    {
        false
    }
}

/// f64 lanes in one vector register of this machine as the kernel uses it: 4 with
/// AVX2, else 2 (SSE2, the x86-64 baseline, or NEON).
pub fn native_lanes() -> usize {
    if avx2() {
        4
    } else {
        2
    }
}

/// Whether the lane kernels take their AVX2 instance: `K > 1` on a machine with
/// AVX2. (With one lane there is nothing to spread over a vector: the one-trajectory
/// path stays the baseline build's code.)
#[inline(always)]
pub fn use_avx2<const K: usize>() -> bool {
    K > 1 && avx2()
}

/// What the model's physics computes with ([`crate::model`] writes it once, generic
/// over this): one f64 for one trajectory, whose selects are branches, or [`L`], `K`
/// lanes, whose selects are blends. Only operations that are correctly rounded in
/// both forms; what is not (libm) goes through [`Lane::map_where`], per lane.
pub trait Lane:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    /// A condition per lane.
    type Mask: Copy;
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// The square root per lane (correctly rounded, as `f64::sqrt`).
    fn sqrt(self) -> Self;
    /// `self > 0` per lane (false for NaN).
    fn positive(self) -> Self::Mask;
    /// `self < 0` per lane (false for NaN).
    fn negative(self) -> Self::Mask;
    /// `!(self <= 0)` per lane (true for NaN).
    fn not_at_most_zero(self) -> Self::Mask;
    /// `a && b` per lane.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// A mask of one condition for every lane.
    fn mask(m: bool) -> Self::Mask;
    /// `if m { a } else { b }` per lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// Whether the condition holds in any lane. The physics branches on it, which
    /// for one trajectory is the scalar code's branch, and for lanes skips work no
    /// lane needs.
    fn any(m: Self::Mask) -> bool;
    /// `f(lane, value)` in the lanes where `m` holds, the value elsewhere: what stays
    /// scalar (a libm call, a defect's drop), evaluated only where the one-trajectory
    /// code evaluates it.
    fn map_where(self, m: Self::Mask, f: impl FnMut(usize, f64) -> f64) -> Self;
    /// `self.hypot(b)` (libm's) lane by lane where `m` holds, `self` elsewhere.
    fn hypot_where(self, b: Self, m: Self::Mask) -> Self;
    /// `(sin, cos)` lane by lane where `m` holds (libm's, as `f64::sin_cos`), the
    /// value itself elsewhere (for one trajectory, `(sin, cos)` whatever `m`).
    fn sin_cos_where(self, m: Self::Mask) -> (Self, Self);
}

impl Lane for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn positive(self) -> bool {
        self > 0.0
    }
    #[inline(always)]
    fn negative(self) -> bool {
        self < 0.0
    }
    #[inline(always)]
    // Not `self > 0`: NaN passes, as in the scalar code's `if delta <= 0 { continue }`.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    fn not_at_most_zero(self) -> bool {
        !(self <= 0.0)
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a && b
    }
    #[inline(always)]
    fn mask(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn map_where(self, m: bool, mut f: impl FnMut(usize, f64) -> f64) -> f64 {
        if m {
            f(0, self)
        } else {
            self
        }
    }
    #[inline(always)]
    fn hypot_where(self, b: f64, m: bool) -> f64 {
        if m {
            self.hypot(b)
        } else {
            self
        }
    }
    #[inline(always)]
    fn sin_cos_where(self, _m: bool) -> (f64, f64) {
        self.sin_cos()
    }
}

/// [`Lane::hypot_where`] of lanes, out of line: one call for all the lanes, so that
/// the vector code around it is not cut by one call per lane.
#[inline(never)]
fn hypot_lanes<const K: usize>(a: &[f64; K], b: &[f64; K], m: &[u64; K]) -> [f64; K] {
    let mut r = *a;
    for l in 0..K {
        if m[l] != 0 {
            r[l] = a[l].hypot(b[l]);
        }
    }
    r
}

/// `K` lanes of f64 as one value of the physics ([`Lane`]); every operation is lane
/// by lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct L<const K: usize>(pub [f64; K]);

macro_rules! lane_binop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const K: usize> std::ops::$tr for L<K> {
            type Output = L<K>;
            #[inline(always)]
            fn $f(self, b: L<K>) -> L<K> {
                let mut r = self.0;
                for l in 0..K {
                    r[l] = self.0[l] $op b.0[l];
                }
                L(r)
            }
        }
    };
}
lane_binop!(Add, add, +);
lane_binop!(Sub, sub, -);
lane_binop!(Mul, mul, *);
lane_binop!(Div, div, /);

impl<const K: usize> std::ops::Neg for L<K> {
    type Output = L<K>;
    #[inline(always)]
    fn neg(self) -> L<K> {
        L(self.0.map(|x| -x))
    }
}

/// A condition per lane of [`L`]: all ones (true) or zero, as a vector compare
/// leaves it, so that masks stay in vector registers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask<const K: usize>(pub [u64; K]);

impl<const K: usize> Mask<K> {
    /// The mask of one condition per lane.
    #[inline(always)]
    pub fn from_bools(b: [bool; K]) -> Mask<K> {
        Mask(b.map(|x| u64::from(x).wrapping_neg()))
    }

    /// Lane `l`'s condition.
    #[inline(always)]
    pub fn get(&self, l: usize) -> bool {
        self.0[l] != 0
    }

    /// Set lane `l`'s condition to `v`.
    #[inline(always)]
    pub fn set(&mut self, l: usize, v: bool) {
        self.0[l] = u64::from(v).wrapping_neg();
    }
}

impl<const K: usize> L<K> {
    #[inline(always)]
    fn cmp(self, f: impl Fn(f64) -> bool) -> Mask<K> {
        Mask(self.0.map(|x| u64::from(f(x)).wrapping_neg()))
    }
}

impl<const K: usize> Lane for L<K> {
    type Mask = Mask<K>;
    #[inline(always)]
    fn splat(x: f64) -> L<K> {
        L([x; K])
    }
    #[inline(always)]
    fn sqrt(self) -> L<K> {
        L(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn positive(self) -> Mask<K> {
        self.cmp(|x| x > 0.0)
    }
    #[inline(always)]
    fn negative(self) -> Mask<K> {
        self.cmp(|x| x < 0.0)
    }
    #[inline(always)]
    fn not_at_most_zero(self) -> Mask<K> {
        self.cmp(<f64 as Lane>::not_at_most_zero)
    }
    #[inline(always)]
    fn and(a: Mask<K>, b: Mask<K>) -> Mask<K> {
        let mut m = a;
        for l in 0..K {
            m.0[l] = a.0[l] & b.0[l];
        }
        m
    }
    #[inline(always)]
    fn mask(m: bool) -> Mask<K> {
        Mask([u64::from(m).wrapping_neg(); K])
    }
    #[inline(always)]
    // An index loop over the lanes with a conditional expression: the form LLVM
    // turns into one blend (written as a conditional store, it made the tangent
    // system in lanes slower: see the commit that chose this form).
    #[allow(clippy::needless_range_loop)]
    fn select(m: Mask<K>, a: L<K>, b: L<K>) -> L<K> {
        let mut r = b.0;
        for l in 0..K {
            r[l] = if m.0[l] != 0 { a.0[l] } else { b.0[l] };
        }
        L(r)
    }
    #[inline(always)]
    fn any(m: Mask<K>) -> bool {
        m.0.iter().fold(0, |a, &b| a | b) != 0
    }
    #[inline(always)]
    fn map_where(self, m: Mask<K>, mut f: impl FnMut(usize, f64) -> f64) -> L<K> {
        let mut r = self.0;
        for (l, r) in r.iter_mut().enumerate() {
            if m.0[l] != 0 {
                *r = f(l, *r);
            }
        }
        L(r)
    }
    #[inline(always)]
    fn hypot_where(self, b: L<K>, m: Mask<K>) -> L<K> {
        L(hypot_lanes(&self.0, &b.0, &m.0))
    }
    #[inline(always)]
    fn sin_cos_where(self, m: Mask<K>) -> (L<K>, L<K>) {
        let (mut s, mut c) = (self.0, self.0);
        for l in 0..K {
            if m.0[l] != 0 {
                (s[l], c[l]) = self.0[l].sin_cos();
            }
        }
        (L(s), L(c))
    }
}
