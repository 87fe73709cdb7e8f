//! The search: a space-filling design, then refinement.
//!
//! The design is the first points of an Owen-scrambled Sobol sequence
//! (`sobol_burley`, scrambled with the search's seed). Refinement methods:
//! `cmaes` (CMA-ES from the best design point, step 0.2 of the cube, restarted from the
//! best point so far with the next seed when it converges), `sobol` (the design
//! sequence continued), `pso` (argmin's particle swarm) and `nelder-mead` (argmin's,
//! from a simplex around the best design point). Points outside the cube are folded
//! back into it (a reflection at each face), so every method searches the cube.

use super::evaluator::Evaluator;
use super::Phase;
use rayon::prelude::*;

/// A refinement method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    Cmaes,
    Sobol,
    Pso,
    NelderMead,
}

impl Method {
    pub const ALL: [Method; 4] = [
        Method::Cmaes,
        Method::Sobol,
        Method::Pso,
        Method::NelderMead,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Method::Cmaes => "cmaes",
            Method::Sobol => "sobol",
            Method::Pso => "pso",
            Method::NelderMead => "nelder-mead",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                format!("method `{s}` is not known: allowed are cmaes, sobol, pso, nelder-mead")
            })
    }
}

/// Point `i` of the scrambled Sobol sequence in `dims` dimensions.
pub fn sobol_point(i: usize, dims: usize, seed: u32) -> Vec<f64> {
    (0..dims)
        .map(|d| f64::from(sobol_burley::sample(i as u32, d as u32, seed)))
        .collect()
}

/// `x` folded into `[0, 1]` by reflection at the faces.
pub fn reflect(x: f64) -> f64 {
    let t = x.rem_euclid(2.0);
    if t <= 1.0 {
        t
    } else {
        2.0 - t
    }
}

/// Evaluate a batch in parallel (each point's place in the batch is its order).
fn batch(ev: &Evaluator, phase: Phase, points: &[Vec<f64>]) -> Vec<f64> {
    ev.next_batch(phase);
    points
        .par_iter()
        .enumerate()
        .map(|(i, u)| ev.score(u, i))
        .collect()
}

/// The design: the first `n` Sobol points (fewer when the budget is smaller).
pub fn design(ev: &Evaluator, dims: usize, n: usize, seed: u32) {
    let n = n.min(ev.remaining());
    let points: Vec<Vec<f64>> = (0..n).map(|i| sobol_point(i, dims, seed)).collect();
    batch(ev, Phase::Design, &points);
}

/// Refine with `method` until the budget is spent or its next batch would not fit;
/// what is left (less than a batch) continues the Sobol design past the points the
/// design and the method took.
pub fn refine(ev: &Evaluator, method: Method, dims: usize, design_n: usize, seed: u32) {
    match method {
        Method::Cmaes => cmaes(ev, dims, seed),
        Method::Sobol => {}
        Method::Pso => pso(ev, dims, seed),
        Method::NelderMead => nelder_mead(ev, dims),
    }
    sobol_continued(ev, dims, design_n, seed);
}

/// The best point so far (lowest score, then lowest index).
fn best_point(ev: &Evaluator) -> Vec<f64> {
    ev.entries()
        .into_iter()
        .min_by(|a, b| a.record.score().total_cmp(&b.record.score()))
        .map(|e| e.record.u)
        .unwrap_or_default()
}

fn sobol_continued(ev: &Evaluator, dims: usize, design_n: usize, seed: u32) {
    // Batches of 16 keep both cores busy and the checkpoint fine-grained.
    let mut next = design_n;
    while ev.remaining() > 0 && !ev.interrupted() {
        let n = ev.remaining().min(16);
        let points: Vec<Vec<f64>> = (next..next + n)
            .map(|i| sobol_point(i, dims, seed))
            .collect();
        batch(ev, Phase::Refine, &points);
        next += n;
    }
}

/// CMA-ES population for `dims` dimensions (the usual 4 + 3 ln n).
pub fn cmaes_population(dims: usize) -> usize {
    4 + (3.0 * (dims as f64).ln()).floor() as usize
}

fn cmaes(ev: &Evaluator, dims: usize, seed: u32) {
    let lambda = cmaes_population(dims);
    let mut restart = 0u64;
    while ev.remaining() >= lambda && !ev.interrupted() {
        let start = best_point(ev);
        let f = |x: &cmaes::DVector<f64>| {
            let u: Vec<f64> = x.iter().map(|v| reflect(*v)).collect();
            ev.score(&u, 0)
        };
        let Ok(mut state) = cmaes::CMAESOptions::new(start, 0.2)
            .population_size(lambda)
            .seed(u64::from(seed) + restart)
            .build(f)
        else {
            return;
        };
        loop {
            if ev.remaining() < lambda || ev.interrupted() {
                return;
            }
            ev.next_batch(Phase::Refine);
            if state.next_parallel().is_some() {
                break;
            }
        }
        restart += 1;
    }
}

/// The search as an argmin problem: every cost is one evaluation at the folded point.
struct ArgminProblem<'a, 'b> {
    ev: &'a Evaluator<'b>,
    /// Cost calls still to be answered (with NaN) when the budget is spent or the
    /// search was stopped, instead of with an error: argmin's Nelder-Mead unwraps the
    /// costs of its initial simplex, so an error there would be a panic.
    lenient: std::sync::atomic::AtomicUsize,
}

impl<'a, 'b> ArgminProblem<'a, 'b> {
    fn new(ev: &'a Evaluator<'b>, lenient: usize) -> Self {
        ArgminProblem {
            ev,
            lenient: lenient.into(),
        }
    }
}

impl argmin::core::CostFunction for ArgminProblem<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        use std::sync::atomic::Ordering::SeqCst;
        let lenient = self
            .lenient
            .fetch_update(SeqCst, SeqCst, |n| n.checked_sub(1))
            .is_ok();
        if self.ev.remaining() == 0 || self.ev.interrupted() {
            if lenient {
                return Ok(f64::NAN);
            }
            return Err(argmin::core::Error::msg("budget spent"));
        }
        self.ev.next_batch(Phase::Refine);
        let u: Vec<f64> = x.iter().map(|v| reflect(*v)).collect();
        Ok(self.ev.score(&u, 0))
    }

    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, argmin::core::Error>
    where
        P: std::borrow::Borrow<Vec<f64>> + argmin::core::SyncAlias,
    {
        if self.ev.remaining() < params.len() || self.ev.interrupted() {
            return Err(argmin::core::Error::msg("budget spent"));
        }
        let points: Vec<Vec<f64>> = params
            .iter()
            .map(|p| p.borrow().iter().map(|v| reflect(*v)).collect())
            .collect();
        Ok(batch(self.ev, Phase::Refine, &points))
    }
}

fn pso(ev: &Evaluator, dims: usize, seed: u32) {
    use rand::SeedableRng;
    let n = 2 * cmaes_population(dims);
    let solver =
        argmin::solver::particleswarm::ParticleSwarm::new((vec![0.0; dims], vec![1.0; dims]), n)
            .with_rng_generator(rand::rngs::StdRng::seed_from_u64(u64::from(seed)));
    let _ = argmin::core::Executor::new(ArgminProblem::new(ev, 0), solver)
        .configure(|s| s.max_iters(max_iters(ev)))
        .run();
}

/// Iterations an argmin solver may take: answers from the cache cost no budget, so a
/// solver stuck on the same points would never spend it.
fn max_iters(ev: &Evaluator) -> u64 {
    10 * ev.budget as u64
}

/// Nelder-Mead from a simplex around the best point, when the budget left holds its
/// initial simplex (`dims + 1` evaluations); else nothing (the rest continues the
/// Sobol design: a design that spent the budget is a finished search).
fn nelder_mead(ev: &Evaluator, dims: usize) {
    let start = best_point(ev);
    if ev.remaining() < dims + 1 || ev.interrupted() || start.len() != dims {
        return;
    }
    let mut simplex = vec![start.clone()];
    for d in 0..dims {
        let mut v = start.clone();
        v[d] = if v[d] > 0.5 { v[d] - 0.2 } else { v[d] + 0.2 };
        simplex.push(v);
    }
    let Ok(solver) = argmin::solver::neldermead::NelderMead::<Vec<f64>, f64>::new(simplex)
        .with_sd_tolerance(0.0)
    else {
        return;
    };
    // The initial simplex's costs are unwrapped by argmin: answered, never refused.
    let _ = argmin::core::Executor::new(ArgminProblem::new(ev, dims + 1), solver)
        .configure(|s| s.max_iters(max_iters(ev)))
        .run();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_folds_into_the_cube() {
        for (x, want) in [
            (0.3, 0.3),
            (1.2, 0.8),
            (-0.25, 0.25),
            (2.5, 0.5),
            (1.0, 1.0),
        ] {
            assert!((reflect(x) - want).abs() < 1e-12, "{x}");
        }
    }

    #[test]
    fn sobol_points_are_seeded_and_fill_the_cube() {
        let a = sobol_point(3, 4, 1);
        assert_eq!(a, sobol_point(3, 4, 1));
        assert_ne!(a, sobol_point(3, 4, 2));
        // The first 16 points of a (0, m, s)-net put one point in each half of each
        // dimension 8 times.
        for d in 0..4 {
            let low = (0..16).filter(|&i| sobol_point(i, 4, 7)[d] < 0.5).count();
            assert_eq!(low, 8, "dimension {d}");
        }
    }
}
