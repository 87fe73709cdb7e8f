//! The largest Lyapunov exponents by QR on the variational equations (Benettin,
//! Galgani, Giorgilli & Strelcyn, Meccanica 15 (1980) 9-20, part 2; Shimada &
//! Nagashima, Prog. Theor. Phys. 61 (1979) 1605).
//!
//! Along the main trajectory `y(t)` of `y' = f(t, y)`, `K` tangent vectors obey the
//! variational equations `w_j' = J(t, y) w_j`, `J = df/dy` (for the rotor
//! [`RotorBearing::jacobian`], the model's own derivative). Over each interval
//! between renormalisations `t_{k-1} .. t_k` they are integrated from an
//! orthonormal set, together with a copy of the state restarted at the main
//! trajectory's `y(t_{k-1})` (the main trajectory itself is someone else's: the
//! observation's [`Simulation`]); at `t_k` the vectors, in the scaled norm
//! `|w| = sqrt(sum_i (w_i / scale_i)^2)`, are orthonormalised by Gram-Schmidt (the QR
//! factorisation `W = Q R`), `ln R_jj` is added to the sum of exponent `j`, and the
//! columns of `Q` start the next interval. Then
//!
//! ```text
//! lambda_j = (1 / (t_n - t_0)) sum_{k=1}^{n} ln R_jj(t_k)      (1/s),
//! ```
//!
//! `lambda_1 >= lambda_2 >= ...`: the first vector's growth is the largest exponent,
//! the area the first two span grows at `lambda_1 + lambda_2`. Unlike two nearby
//! trajectories ([`super::lyapunov`]) the tangent has no separation to choose: it is
//! linear at every size, and the solver's relative tolerance bounds its error
//! relative to itself.
//!
//! # Forced systems
//!
//! The forcing phases are time, not state: a system forced at one or two
//! frequencies has exactly the exponents of its `(q, q')` flow, and no zero exponent
//! for the phases. Its plain forced response (periodic or two-frequency) has all
//! exponents negative; a torus of its own (a Neimark-Sacker bifurcation of that
//! response) has `lambda_1 = 0`; chaos `lambda_1 > 0` (issue 18).
//!
//! # Error bar
//!
//! The intervals' `ln R_11` are split into [`BATCHES`] consecutive batches of equal
//! length; the standard error of `lambda_1` is the standard deviation of the
//! batches' exponents over `sqrt(BATCHES)`. Correlations shorter than a batch do not
//! bias it; the warm-up ([`crate::dynamics::lyapunov::warmup_for`]) is left out of both.
//!
//! # Tolerances
//!
//! The state copy has the run's tolerances. The tangent vectors, orthonormal in the
//! scaled norm at each restart, have components of the size of their scale; their
//! absolute tolerance is [`TANGENT_TOL_FACTOR`] times the run's relative tolerance
//! times that scale. The tangent is less smooth than the state (the contact
//! stiffness goes as `delta^0.5`, with an infinite slope where a ball comes into
//! contact), so held to the state's tolerance it would take the steps.

use crate::config::Params;
use crate::dynamics::lanes::{now, Steps};
use crate::dynamics::lyapunov::rotor_scale;
use crate::dynamics::run::{solver_params, Simulation};
use crate::dynamics::AnalysisError;
use crate::model::{RotorBearing, State};
use crate::solver::{Dopri5, Dopri5Params, Stats, System};

/// Batches the error bar of `lambda_1` is estimated from (see the module docs): ten,
/// enough for a standard deviation within about a quarter of itself, few enough that
/// a batch of a 60-interval sweep observation still spans 5 intervals.
pub const BATCHES: usize = 10;

/// The tangent vectors' tolerance over the state's (see the module docs). Measured
/// on the paper's set at 1200 rpm against the Floquet exponent (-172.89 1/s): a
/// sweep point +0.49 % off at 1, +0.30 % at 10, +1.4 % at 100; a single run +0.39 %,
/// +0.73 %, +1.4 %. At 1 the tangent takes 40 % more steps than the state; at 10
/// the steps are the state's.
pub const TANGENT_TOL_FACTOR: f64 = 10.0;

/// A system whose Jacobian is known: what the variational equations need.
pub trait Linearised<const N: usize>: System<N> {
    /// `df/dy` at `(t, y)`, row-major (row `r`, column `c`: `df_r/dy_c`).
    fn jacobian(&self, t: f64, y: &[f64; N]) -> [[f64; N]; N];

    /// `f(t, y)` into `dy` and the Jacobian: a system that shares work between the
    /// two (the rotor's pass over its balls) says so here.
    #[inline]
    fn rhs_and_jacobian(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) -> [[f64; N]; N] {
        self.rhs(t, y, dy);
        self.jacobian(t, y)
    }
}

impl Linearised<4> for RotorBearing {
    #[inline]
    fn jacobian(&self, t: f64, y: &[f64; 4]) -> [[f64; 4]; 4] {
        RotorBearing::jacobian(self, t, y)
    }

    #[inline]
    fn rhs_and_jacobian(&self, t: f64, y: &[f64; 4], dy: &mut [f64; 4]) -> [[f64; 4]; 4] {
        RotorBearing::rhs_and_jacobian(self, t, y, dy)
    }
}

/// The state and `K = M / N - 1` tangent vectors of a system of dimension `N`, as one
/// system of dimension `M`: `y` in `[0, N)`, vector `j` in `[N (j + 1), N (j + 2))`.
#[derive(Debug, Clone)]
pub struct Tangent<S, const N: usize, const M: usize>(pub S);

impl<S: Linearised<N>, const N: usize, const M: usize> System<M> for Tangent<S, N, M> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; M], dy: &mut [f64; M]) {
        let mut s = [0.0; N];
        s.copy_from_slice(&y[..N]);
        let mut ds = [0.0; N];
        let j = self.0.rhs_and_jacobian(t, &s, &mut ds);
        dy[..N].copy_from_slice(&ds);
        for k in (N..M).step_by(N) {
            for r in 0..N {
                dy[k + r] = (0..N).map(|c| j[r][c] * y[k + c]).sum();
            }
        }
    }
}

/// The exponents measured so far, and their error bar.
#[derive(Clone, Debug, PartialEq)]
pub struct Exponents {
    /// `lambda_1 >= lambda_2 >= ...`, 1/s (`NaN` before an interval after the
    /// warm-up).
    pub values: Vec<f64>,
    /// Standard error of `lambda_1` from [`BATCHES`] batches, 1/s (`NaN` with fewer
    /// intervals than batches).
    pub error: f64,
    /// Time averaged over, s.
    pub duration: f64,
}

/// `K` tangent vectors along a main trajectory, orthonormalised at each
/// renormalisation (see the module docs).
#[derive(Debug, Clone)]
pub struct ExponentTracker<S, const N: usize, const M: usize> {
    sys: Tangent<S, N, M>,
    params: Dopri5Params<M>,
    solver: Steps<M>,
    scale: [f64; N],
    /// `sum ln R_jj` after the warm-up.
    log_sums: Vec<f64>,
    /// `ln R_11` of every interval after the warm-up.
    first: Vec<f64>,
    t_start: f64,
    t_last: f64,
    intervals: usize,
    warmup: usize,
    retired: Stats,
}

impl<S: Linearised<N>, const N: usize, const M: usize> ExponentTracker<S, N, M> {
    /// Start the tangent vectors at the main trajectory's `(t, main_state)`: the
    /// first `K` unit vectors of the scaled norm; `params` are the tolerances of the
    /// state (see the module docs for the vectors'); every interval counts until
    /// [`Self::with_warmup`].
    ///
    /// # Errors
    ///
    /// `M` not `N (K + 1)` for `1 <= K <= N`, a scale that is not finite and
    /// positive, or tolerances the solver refuses.
    pub fn new(
        sys: S,
        params: Dopri5Params<N>,
        t: f64,
        main_state: &[f64; N],
        scale: [f64; N],
    ) -> Result<Self, AnalysisError> {
        Self::started(sys, params, t, main_state, scale, |sys, p, y0| {
            Steps::Own(Dopri5::new(sys, p, t, y0))
        })
    }

    /// [`Self::new`] with the tangent integrator that `start(system, tolerances,
    /// start state)` makes.
    fn started(
        sys: S,
        params: Dopri5Params<N>,
        t: f64,
        main_state: &[f64; N],
        scale: [f64; N],
        start: impl FnOnce(&Tangent<S, N, M>, Dopri5Params<M>, [f64; M]) -> Steps<M>,
    ) -> Result<Self, AnalysisError> {
        let k = M / N;
        if N == 0 || !M.is_multiple_of(N) || k < 2 || k > N + 1 {
            return Err(AnalysisError::BadArgument {
                what: "Lyapunov exponents",
                name: "dimension",
                value: M as f64,
                allowed: "N (K + 1) for 1 <= K <= N tangent vectors",
            });
        }
        if let Some(s) = scale.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
            return Err(AnalysisError::BadArgument {
                what: "Lyapunov exponents",
                name: "scale",
                value: *s,
                allowed: "finite numbers > 0 for every component",
            });
        }
        let p = tangent_params(&params, &scale)?;
        let sys = Tangent(sys);
        let solver = start(&sys, p, tangent_start(main_state, &scale));
        Ok(ExponentTracker {
            sys,
            params: p,
            solver,
            scale,
            log_sums: vec![0.0; k - 1],
            first: vec![],
            t_start: t,
            t_last: t,
            intervals: 0,
            warmup: 0,
            retired: Stats::default(),
        })
    }

    /// Leave the first `intervals` renormalisations out of the averages.
    pub fn with_warmup(mut self, intervals: usize) -> Self {
        self.warmup = intervals;
        self
    }

    /// Integrate the vectors to `t`, where the main trajectory is at `main_state`;
    /// orthonormalise them, add their `ln R_jj` (after the warm-up), and restart the
    /// state copy at `main_state`. Returns the interval's `ln R_jj`.
    ///
    /// # Errors
    ///
    /// A `t` not after the previous renormalisation, the solver's error, or
    /// vectors that are no longer finite.
    ///
    /// # Panics
    ///
    /// For a tracker seated in a lane, which its executor drives.
    pub fn renormalise_at(
        &mut self,
        main_state: &[f64; N],
        t: f64,
    ) -> Result<Vec<f64>, AnalysisError> {
        now(self.renormalise(main_state, t))
    }

    /// [`Self::renormalise_at`], waiting for the lane's steps if the tracker sits in
    /// one.
    pub(crate) async fn renormalise(
        &mut self,
        main_state: &[f64; N],
        t: f64,
    ) -> Result<Vec<f64>, AnalysisError> {
        if t.is_nan() || t <= self.t_last {
            return Err(AnalysisError::BadArgument {
                what: "Lyapunov exponents",
                name: "t",
                value: t,
                allowed: "a time after the previous renormalisation",
            });
        }
        let y = self.solver.advance(&self.sys, t).await?;
        let k = M / N - 1;
        // Gram-Schmidt, twice (modified, with one re-orthogonalisation: the vectors
        // of a strongly contracting flow turn nearly parallel in one interval).
        let mut q: Vec<[f64; N]> = Vec::with_capacity(k);
        let mut growth = Vec::with_capacity(k);
        for j in 0..k {
            let mut v = [0.0; N];
            for i in 0..N {
                v[i] = y[N * (j + 1) + i] / self.scale[i];
            }
            let mut r_jj = norm(&v);
            for _ in 0..2 {
                for u in &q {
                    let d: f64 = (0..N).map(|i| u[i] * v[i]).sum();
                    for i in 0..N {
                        v[i] -= d * u[i];
                    }
                }
            }
            let n = norm(&v);
            if !(n.is_finite() && r_jj.is_finite()) {
                return Err(AnalysisError::NonFinite {
                    what: "the tangent vectors of the Lyapunov exponents",
                    t,
                });
            }
            r_jj = n;
            if n > 0.0 {
                v.iter_mut().for_each(|x| *x /= n);
            } else {
                // Contracted beyond the float resolution: ln 0 = -inf is the
                // honest growth; go on along a unit vector not in the span.
                v = [0.0; N];
                v[j] = 1.0;
            }
            growth.push(r_jj.ln());
            q.push(v);
        }
        let (a, b) = self.solver.last_step();
        let mut p = self.params;
        if b > a {
            p = p.with_h_init(b - a);
        }
        self.retired = self.retired.merged(self.solver.stats());
        self.solver
            .restart(&self.sys, p, t, packed(main_state, &q, &self.scale));
        self.intervals += 1;
        if self.intervals <= self.warmup {
            self.t_start = t;
        } else {
            for (s, g) in self.log_sums.iter_mut().zip(&growth) {
                *s += g;
            }
            self.first.push(growth[0]);
        }
        self.t_last = t;
        Ok(growth)
    }

    /// The exponents so far and the error bar of the largest (see the module docs).
    pub fn exponents(&self) -> Exponents {
        let duration = self.t_last - self.t_start;
        if self.intervals <= self.warmup {
            return Exponents {
                values: vec![f64::NAN; self.log_sums.len()],
                error: f64::NAN,
                duration: 0.0,
            };
        }
        Exponents {
            values: self.log_sums.iter().map(|s| s / duration).collect(),
            error: batch_error(&self.first, duration / self.first.len() as f64),
            duration,
        }
    }

    /// Renormalisations so far, the warm-up included.
    pub fn intervals(&self) -> usize {
        self.intervals
    }

    /// The solver costs of the tangent integration (all its restarts).
    pub fn stats(&self) -> Stats {
        self.retired.merged(self.solver.stats())
    }
}

/// Two exponents of the rotor: its state and two tangent vectors.
pub type RotorExponents = ExponentTracker<RotorBearing, 4, 12>;

impl RotorExponents {
    /// The tracker for a running rotor simulation whose main trajectory is at
    /// `main_state` at time `t`: the same model and tolerances, [`rotor_scale`].
    ///
    /// # Errors
    ///
    /// [`AnalysisError::BadArgument`] for a scale that is not finite and > 0, and
    /// [`AnalysisError::Solver`] for tangent tolerances [`tangent_params`] refuses
    /// (neither happens for a validated parameter set).
    pub fn for_rotor(
        sim: &Simulation,
        params: &Params,
        t: f64,
        main_state: &State,
    ) -> Result<Self, AnalysisError> {
        let model = sim.model.clone();
        let sp = solver_params(&model, params);
        let scale = rotor_scale(&model);
        // In the run's lane if it sits in one.
        ExponentTracker::started(model, sp, t, main_state, scale, |sys, p, y0| {
            match sim.seat() {
                Some(seat) => seat.tangent(&sys.0, sys, p, t, y0),
                None => Steps::Own(Dopri5::new(sys, p, t, y0)),
            }
        })
    }
}

/// The standard error of the mean rate of `growths` (ln per interval of `dt` s):
/// [`BATCHES`] consecutive batches of equal length (the remainder, fewer than
/// `BATCHES` intervals at the end, left out), the standard deviation of their
/// rates over `sqrt(BATCHES)`. `NaN` with fewer intervals than batches.
pub fn batch_error(growths: &[f64], dt: f64) -> f64 {
    let len = growths.len() / BATCHES;
    if len == 0 {
        return f64::NAN;
    }
    let rates: Vec<f64> = growths
        .chunks_exact(len)
        .take(BATCHES)
        .map(|c| c.iter().sum::<f64>() / (len as f64 * dt))
        .collect();
    let mean = rates.iter().sum::<f64>() / BATCHES as f64;
    let var = rates.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (BATCHES - 1) as f64;
    (var / BATCHES as f64).sqrt()
}

fn norm<const N: usize>(v: &[f64; N]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The tolerances of the tangent system `M = N (K + 1)` from the state's `params`
/// and the vectors' `scale` (see the module docs).
///
/// # Errors
///
/// [`SolverError::BadParameter`](crate::solver::SolverError::BadParameter) when a
/// tangent component's tolerance is not a finite number > 0 (a `scale` component
/// that is not, or a product that overflows).
pub fn tangent_params<const N: usize, const M: usize>(
    params: &Dopri5Params<N>,
    scale: &[f64; N],
) -> Result<Dopri5Params<M>, crate::solver::SolverError> {
    let mut abs = [0.0; M];
    abs[..N].copy_from_slice(&params.abs_tol);
    for (i, a) in abs.iter_mut().enumerate().skip(N) {
        *a = TANGENT_TOL_FACTOR * params.rel_tol * scale[i % N];
    }
    let mut p = Dopri5Params::new(params.rel_tol, abs)?.with_h_max(params.h_max);
    p.max_steps = params.max_steps;
    Ok(p)
}

/// The start of the tangent system at `y`: the first `K` unit vectors of the scaled
/// norm.
pub fn tangent_start<const N: usize, const M: usize>(y: &[f64; N], scale: &[f64; N]) -> [f64; M] {
    let q: Vec<[f64; N]> = (0..M / N - 1)
        .map(|j| {
            let mut v = [0.0; N];
            v[j] = 1.0;
            v
        })
        .collect();
    packed(y, &q, scale)
}

/// The state and the vectors `q_j` (scaled norm) as one state of the tangent system.
fn packed<const N: usize, const M: usize>(
    y: &[f64; N],
    q: &[[f64; N]],
    scale: &[f64; N],
) -> [f64; M] {
    let mut out = [0.0; M];
    out[..N].copy_from_slice(y);
    for (j, v) in q.iter().enumerate() {
        for i in 0..N {
            out[N * (j + 1) + i] = v[i] * scale[i];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    //! References: linear systems whose exponents are the real parts of their
    //! eigenvalues; the batch error of known sequences; the rotor's Floquet
    //! exponents. The three test systems of issue 18 are in
    //! [`crate::dynamics::classify`]'s tests, through the classifier.
    use super::*;
    use crate::dynamics::test_systems::{lyapunov_exponents, Forced2};

    #[test]
    fn a_diagonal_linear_system_has_its_eigenvalues_as_exponents() {
        // y' = diag(-1, -3, 0.5) y, seen in a rotated frame z = R y so that the
        // start vectors (the first two unit vectors) miss no eigen-direction: the
        // two largest exponents are 0.5 and -1. The offset of the start vectors'
        // expansion in the eigenvectors fades as 1 / T (T = 100 here).
        #[derive(Clone)]
        struct Diag;
        impl System<3> for Diag {
            fn rhs(&self, _t: f64, y: &[f64; 3], dy: &mut [f64; 3]) {
                dy[0] = -y[0];
                dy[1] = -3.0 * y[1];
                dy[2] = 0.5 * y[2];
            }
        }
        impl Linearised<3> for Diag {
            fn jacobian(&self, _t: f64, _y: &[f64; 3]) -> [[f64; 3]; 3] {
                [[-1.0, 0.0, 0.0], [0.0, -3.0, 0.0], [0.0, 0.0, 0.5]]
            }
        }
        let p = Dopri5Params::new(1e-10, [1e-12; 3]).unwrap();
        let est =
            lyapunov_exponents::<_, 3, 9>(&Rotated(Diag), p, (0.0, [0.0; 3]), [1.0; 3], 0.5, 200);
        eprintln!("diagonal: {est:?}");
        assert!((est.values[0] - 0.5).abs() < 0.01, "{est:?}");
        assert!((est.values[1] + 1.0).abs() < 0.01, "{est:?}");
        // A constant growth has no scatter: the error bar is the rounding's.
        assert!(est.error < 1e-6, "{est:?}");
    }

    /// `z = R y` with a fixed rotation mixing every axis, so that no start vector
    /// misses an eigen-direction.
    #[derive(Clone)]
    struct Rotated<S>(S);
    const ROT: [[f64; 3]; 3] = [[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]];
    impl<S: Linearised<3>> System<3> for Rotated<S> {
        fn rhs(&self, t: f64, z: &[f64; 3], dz: &mut [f64; 3]) {
            // y = R^T z, dz = R f(R^T z).
            let y: [f64; 3] = std::array::from_fn(|i| (0..3).map(|k| ROT[k][i] * z[k]).sum());
            let mut dy = [0.0; 3];
            self.0.rhs(t, &y, &mut dy);
            for i in 0..3 {
                dz[i] = (0..3).map(|k| ROT[i][k] * dy[k]).sum();
            }
        }
    }
    impl<S: Linearised<3>> Linearised<3> for Rotated<S> {
        fn jacobian(&self, t: f64, z: &[f64; 3]) -> [[f64; 3]; 3] {
            let y: [f64; 3] = std::array::from_fn(|i| (0..3).map(|k| ROT[k][i] * z[k]).sum());
            let j = self.0.jacobian(t, &y);
            // R J R^T
            std::array::from_fn(|r| {
                std::array::from_fn(|c| {
                    (0..3)
                        .map(|a| (0..3).map(|b| ROT[r][a] * j[a][b] * ROT[c][b]).sum::<f64>())
                        .sum()
                })
            })
        }
    }

    #[test]
    fn the_batch_error_is_the_scatter_of_batch_means() {
        // Alternating +1, -1 in batches of 1 interval: batch rates +-1 / dt.
        let g: Vec<f64> = (0..10)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let e = batch_error(&g, 0.5);
        // Rates +-2, mean 0, sample variance 4 * 10 / 9, over 10.
        assert!((e - (4.0 / 9.0f64).sqrt()).abs() < 1e-12, "{e}");
        assert!(batch_error(&g[..9], 0.5).is_nan());
        assert!(batch_error(&[0.3; 40], 1.0) < 1e-15);
    }

    /// Four rotors' tangent systems in lanes: each lane's right-hand side and
    /// integration are its own `Tangent`'s, bit for bit.
    #[test]
    fn the_tangent_in_lanes_is_each_lanes_tangent() {
        use crate::dynamics::run::static_equilibrium;
        use crate::model::{RotorLanes, RotorTangentLanes};
        use crate::solver::{Attempt, LaneDopri5};
        let sets: Vec<(Params, RotorBearing)> = [
            vec!["speed_rpm=3000", "gap_um=10"],
            vec![
                "speed_rpm=1200",
                "gap_um=25",
                "mass_kg=0.9",
                "defect_kind=outer",
                "defect_depth_um=5",
                "defect_width_deg=6",
                "defect_position_deg=270",
            ],
            vec!["speed_rpm=4500", "gap_um=2", "radial_load_n=20"],
            vec!["speed_rpm=700", "gap_um=40", "model=traditional"],
        ]
        .into_iter()
        .map(|o| {
            let p = Params::paper().with_overrides(&o).unwrap();
            let m = RotorBearing::from_params(&p);
            (p, m)
        })
        .collect();
        for group in [&sets[..3], &sets[3..]] {
            let models: Vec<&RotorBearing> = group.iter().map(|(_, m)| m).collect();
            let n = models.len();
            let lanes = RotorTangentLanes::<4>(RotorLanes::new(&models).unwrap());
            let scalar: Vec<Tangent<RotorBearing, 4, 12>> =
                models.iter().map(|m| Tangent((*m).clone())).collect();
            let ps: [Dopri5Params<12>; 4] = std::array::from_fn(|l| {
                let (p, m) = &group[l % n];
                tangent_params(&solver_params(m, p), &rotor_scale(m)).unwrap()
            });
            let y0: [[f64; 12]; 4] = std::array::from_fn(|l| {
                let m = models[l % n];
                let q = static_equilibrium(m, 0.0);
                tangent_start(&[q[0], q[1], 0.0, 0.0], &rotor_scale(m))
            });
            let active: [bool; 4] = std::array::from_fn(|l| l < n);
            let mut k = LaneDopri5::<12, 4>::new(&lanes, ps, [0.0; 4], y0);
            let mut solo: Vec<Dopri5<12>> = (0..n)
                .map(|l| Dopri5::new(&scalar[l], ps[l], 0.0, y0[l]))
                .collect();
            let t_end = 0.02;
            while (0..n).any(|l| k.t()[l] < t_end) {
                let go: [bool; 4] = std::array::from_fn(|l| active[l] && k.t()[l] < t_end);
                let out = k.attempt(&lanes, &go);
                for l in (0..n).filter(|&l| out[l] == Attempt::Accepted) {
                    solo[l].step(&scalar[l]).unwrap();
                    assert_eq!(
                        k.y_lane(l).map(f64::to_bits),
                        solo[l].y().map(f64::to_bits),
                        "lane {l}"
                    );
                }
            }
            for (l, s) in solo.iter().enumerate() {
                let (a, b) = (k.stats(l), s.stats());
                assert_eq!(
                    (a.accepted_steps, a.rejected_steps),
                    (b.accepted_steps, b.rejected_steps)
                );
                assert!(a.accepted_steps > 50, "{a}");
            }
        }
    }

    #[test]
    fn the_tracker_refuses_bad_dimensions_and_times() {
        let osc = Forced2::linear(0.1, 1.0);
        let p = Dopri5Params::new(1e-8, [1e-10; 2]).unwrap();
        assert!(ExponentTracker::<_, 2, 2>::new(osc.clone(), p, 0.0, &[0.0; 2], [1.0; 2]).is_err());
        assert!(ExponentTracker::<_, 2, 5>::new(osc.clone(), p, 0.0, &[0.0; 2], [1.0; 2]).is_err());
        assert!(
            ExponentTracker::<_, 2, 6>::new(osc.clone(), p, 0.0, &[0.0; 2], [0.0, 1.0]).is_err()
        );
        let mut t = ExponentTracker::<_, 2, 6>::new(osc, p, 0.0, &[0.0; 2], [1.0; 2]).unwrap();
        assert!(t.exponents().values[0].is_nan());
        t.renormalise_at(&[0.0; 2], 1.0).unwrap();
        assert!(t.renormalise_at(&[0.0; 2], 1.0).is_err());
        assert_eq!(t.intervals(), 1);
    }
}
