//! The search: a space-filling design, then refinement.
//!
//! The design is the first points of an Owen-scrambled Sobol sequence
//! (`sobol_burley`, scrambled with the search's seed). Refinement methods:
//! `cmaes` (CMA-ES from the best design point, step 0.2 of the cube, restarted from the
//! best point so far with the next seed when it converges), `sobol` (the design
//! sequence continued), `pso` (argmin's particle swarm) and `nelder-mead` (argmin's
//! method, from a simplex around the best design point). Points outside the cube are
//! folded back into it (a reflection at each face), so every method searches the cube.
//!
//! # Pruning
//!
//! Two methods need less than a whole evaluation of some sets, and say so
//! ([`Need::Outrank`], [`super::evaluator`]); what they do next is the same whether the
//! set was evaluated whole or not, so a search with pruning visits the same points
//! in the same order as one without, and ends at the same best set:
//! - the Sobol sequence continued never looks at a score: of a batch it needs only
//!   whether a set outranks the incumbent (the best set before the batch);
//! - Nelder-Mead ([`nelder_mead_core`], argmin 0.11's method step for step) compares a
//!   reflected point with the best, second-worst and worst vertices, and keeps its
//!   score only when it enters the simplex or is compared again (an outside
//!   contraction): a reflected point that has failed more claims than the worst
//!   vertex takes the inside contraction whatever its score. Likewise an expanded or
//!   contracted point is compared with one point only (the reflected point or the
//!   worst vertex). Vertices (the first simplex, a shrink) are evaluated whole.
//!
//! CMA-ES ranks a whole generation and particle swarm compares each particle with
//! its own best: they evaluate every set whole.

use super::evaluator::{Evaluator, Need, Scored};
use super::Phase;
use rayon::prelude::*;

/// A refinement method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// CMA-ES (the `cmaes` crate).
    Cmaes,
    /// The scrambled Sobol design continued: no refinement.
    Sobol,
    /// Particle swarm (argmin).
    Pso,
    /// Nelder-Mead (argmin), from the best design points.
    NelderMead,
}

impl Method {
    /// Every method, in the order the command line lists them.
    pub const ALL: [Method; 4] = [
        Method::Cmaes,
        Method::Sobol,
        Method::Pso,
        Method::NelderMead,
    ];
}

// The names on the command line and in `search.json`.
bearing_core::named_enum!(Method, "method", {
    Cmaes => "cmaes",
    Sobol => "sobol",
    Pso => "pso",
    NelderMead => "nelder-mead",
});

/// Point `i` of the scrambled Sobol sequence in `dims` dimensions.
pub(crate) fn sobol_point(i: usize, dims: usize, seed: u32) -> Vec<f64> {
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
    batch_for(ev, phase, points, Need::All)
        .into_iter()
        .map(|s| s.score)
        .collect()
}

/// [`batch`], each point as far as `need` asks.
fn batch_for(ev: &Evaluator, phase: Phase, points: &[Vec<f64>], need: Need) -> Vec<Scored> {
    ev.next_batch(phase);
    points
        .par_iter()
        .enumerate()
        .map(|(i, u)| ev.score_for(u, i, need))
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

/// The best point so far (lowest score, then lowest index) of the sets evaluated
/// whole (a pruned set ranks below the set it was compared with anyway).
fn best_point(ev: &Evaluator) -> Vec<f64> {
    ev.entries()
        .into_iter()
        .filter(|e| !e.record.pruned())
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
        // Only the best set matters here: a set that cannot outrank the incumbent
        // (the best before the batch, so the same on any thread) may stop early.
        let need = ev
            .incumbent()
            .map_or(Need::All, |failed| Need::Outrank { failed });
        batch_for(ev, Phase::Refine, &points, need);
        next += n;
    }
}

/// CMA-ES population for `dims` dimensions (the usual 4 + 3 ln n).
pub(crate) fn cmaes_population(dims: usize) -> usize {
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
    // Every cost is one batch; a spent budget or a stopped search ends the method.
    let mut cost = |x: &[f64], need: Need| -> Option<Scored> {
        if ev.remaining() == 0 || ev.interrupted() {
            return None;
        }
        ev.next_batch(Phase::Refine);
        let u: Vec<f64> = x.iter().map(|v| reflect(*v)).collect();
        let s = ev.score_for(&u, 0, need);
        (!ev.interrupted()).then_some(s)
    };
    nelder_mead_core(simplex, max_iters(ev), &mut cost);
}

/// Nelder-Mead as argmin 0.11 runs it (`argmin::solver::neldermead` with its
/// coefficients: reflection 1, expansion 2, contraction and shrink 0.5, and no
/// tolerance): the same points in the same order, the same comparisons, for at most
/// `max_iters` iterations. `cost(x, need)` answers a point, `None` to stop (as
/// argmin stops at a cost that fails). `need` says what the step needs to know (see
/// the module docs); an answer that is pruned ([`Scored::pruned`]) has failed more
/// claims than the vertex `need` names, and takes the branch its whole score would.
pub fn nelder_mead_core(
    simplex: Vec<Vec<f64>>,
    max_iters: u64,
    cost: &mut dyn FnMut(&[f64], Need) -> Option<Scored>,
) {
    const ALPHA: f64 = 1.0;
    const GAMMA: f64 = 2.0;
    const RHO: f64 = 0.5;
    const SIGMA: f64 = 0.5;
    // argmin-math's Vec arithmetic: element by element, a scalar multiplies.
    let add = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + y).collect() };
    let sub = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x - y).collect() };
    let mul = |a: &[f64], k: f64| -> Vec<f64> { a.iter().map(|x| x * k).collect() };
    // x0 + (x - x0) k, as argmin's expand, contract and shrink write it; reflect is
    // x0 + (x0 - x) alpha.
    let toward = |x0: &[f64], x: &[f64], k: f64| add(x0, &mul(&sub(x, x0), k));
    let sort = |v: &mut Vec<(Vec<f64>, Scored)>| {
        v.sort_by(|a, b| {
            a.1.score
                .partial_cmp(&b.1.score)
                .unwrap_or(std::cmp::Ordering::Equal)
        });
    };
    let mut params: Vec<(Vec<f64>, Scored)> = Vec::with_capacity(simplex.len());
    for x in simplex {
        let Some(c) = cost(&x, Need::All) else { return };
        params.push((x, c));
    }
    sort(&mut params);
    let n = params.len();
    if n < 2 {
        return;
    }
    let outrank = |s: &Scored| Need::Outrank { failed: s.failed };
    for _ in 0..max_iters {
        // The centroid of all vertices but the worst.
        let x0 = mul(
            &params[1..n - 1]
                .iter()
                .fold(params[0].0.clone(), |acc, p| add(&acc, &p.0)),
            1.0 / (n - 1) as f64,
        );
        let (best, second_worst, worst) = (params[0].1, params[n - 2].1, params[n - 1].1);
        let xr = add(&x0, &mul(&sub(&x0, &params[n - 1].0), ALPHA));
        // Pruned only when it has failed more claims than the worst vertex: then it
        // is worse than all three, and only the inside contraction follows.
        let Some(r) = cost(&xr, outrank(&worst)) else {
            return;
        };
        if !r.pruned && r.score < second_worst.score && r.score >= best.score {
            params[n - 1] = (xr, r);
        } else if !r.pruned && r.score < best.score {
            let xe = toward(&x0, &xr, GAMMA);
            let Some(e) = cost(&xe, outrank(&r)) else {
                return;
            };
            params[n - 1] = if !e.pruned && e.score < r.score {
                (xe, e)
            } else {
                (xr, r)
            };
        } else if r.pruned || r.score >= second_worst.score {
            let contracted = if !r.pruned && r.score < worst.score {
                // Outside.
                let xc = toward(&x0, &xr, RHO);
                let Some(c) = cost(&xc, outrank(&r)) else {
                    return;
                };
                (!c.pruned && c.score <= r.score).then_some((xc, c))
            } else {
                // Inside.
                let xc = toward(&x0, &params[n - 1].0, RHO);
                let Some(c) = cost(&xc, outrank(&worst)) else {
                    return;
                };
                (!c.pruned && c.score < worst.score).then_some((xc, c))
            };
            match contracted {
                Some(v) => params[n - 1] = v,
                None => {
                    // Shrink toward the best vertex.
                    let xb = params[0].0.clone();
                    for p in params.iter_mut().skip(1) {
                        p.0 = toward(&xb, &p.0, SIGMA);
                        let Some(c) = cost(&p.0, Need::All) else {
                            return;
                        };
                        p.1 = c;
                    }
                }
            }
        } else {
            // A NaN score: argmin stops here ("unreachable").
            return;
        }
        sort(&mut params);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::MAX_DISTANCE;
    use std::sync::Mutex;

    /// A synthetic claims evaluation over the cube: `CLAIMS` claims judged in three
    /// stages, each passing where a wavy function of the point is negative, missing by
    /// a distance that grows with it; scored as the search scores a record.
    const CLAIMS: usize = 6;
    const STAGES: [&[usize]; 3] = [&[0, 1, 2], &[3, 4], &[5]];

    fn claim(x: &[f64], j: usize) -> (bool, f64) {
        let u: Vec<f64> = x.iter().map(|v| reflect(*v)).collect();
        let jf = j as f64;
        let g = (3.1 * u[0] * (jf + 1.0) + 1.7 * u[1] - 0.9 * jf).sin()
            + 0.5 * (2.3 * u[2] * jf + u[0]).cos()
            - 0.2;
        (
            g < 0.0,
            if g < 0.0 {
                0.0
            } else {
                (3.0 * g).min(MAX_DISTANCE)
            },
        )
    }

    /// The synthetic evaluation as far as `need` asks (stage by stage, stopping as
    /// `stops` says), as a score.
    fn synthetic(x: &[f64], need: Need, stops: &dyn Fn(Need, usize) -> bool) -> Scored {
        let (mut failed, mut distance, mut judged) = (0, 0.0, 0);
        for (k, stage) in STAGES.iter().enumerate() {
            for &j in *stage {
                let (pass, d) = claim(x, j);
                failed += usize::from(!pass);
                distance += d;
                judged += 1;
            }
            if k + 1 < STAGES.len() && stops(need, failed) {
                break;
            }
        }
        let n = CLAIMS as f64;
        Scored {
            score: failed as f64 * (n * MAX_DISTANCE + 1.0) + distance,
            failed,
            pruned: judged < CLAIMS,
        }
    }

    /// The points [`nelder_mead_core`] asks for from `simplex` with `budget` answers,
    /// each answered by `synthetic` under `stops`; with the number pruned.
    fn ours(
        simplex: &[Vec<f64>],
        budget: usize,
        stops: &dyn Fn(Need, usize) -> bool,
    ) -> (Vec<Vec<f64>>, usize) {
        let mut asked = vec![];
        let mut pruned = 0;
        let mut cost = |x: &[f64], need: Need| {
            if asked.len() == budget {
                return None;
            }
            asked.push(x.to_vec());
            let s = synthetic(x, need, stops);
            pruned += usize::from(s.pruned);
            Some(s)
        };
        nelder_mead_core(simplex.to_vec(), 10_000, &mut cost);
        (asked, pruned)
    }

    /// The points argmin's Nelder-Mead asks for from `simplex`, every claim judged;
    /// its cost fails once `budget` points were asked for, which ends its run.
    fn argmins(simplex: &[Vec<f64>], budget: usize) -> Vec<Vec<f64>> {
        struct Problem<'a> {
            asked: &'a Mutex<Vec<Vec<f64>>>,
            budget: usize,
        }
        impl argmin::core::CostFunction for Problem<'_> {
            type Param = Vec<f64>;
            type Output = f64;
            fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
                let mut asked = self.asked.lock().unwrap();
                if asked.len() == self.budget {
                    return Err(argmin::core::Error::msg("budget spent"));
                }
                asked.push(x.clone());
                Ok(synthetic(x, Need::All, &|_, _| false).score)
            }
        }
        let asked = Mutex::new(vec![]);
        let solver = argmin::solver::neldermead::NelderMead::<Vec<f64>, f64>::new(simplex.to_vec())
            .with_sd_tolerance(0.0)
            .unwrap();
        let problem = Problem {
            asked: &asked,
            budget,
        };
        // It ends with the budget's error.
        let _ = argmin::core::Executor::new(problem, solver)
            .configure(|s| s.max_iters(10_000))
            .run();
        asked.into_inner().unwrap()
    }

    fn simplex(start: [f64; 3]) -> Vec<Vec<f64>> {
        let mut s = vec![start.to_vec()];
        for d in 0..3 {
            let mut v = start.to_vec();
            v[d] = if v[d] > 0.5 { v[d] - 0.2 } else { v[d] + 0.2 };
            s.push(v);
        }
        s
    }

    /// Starting points: each simplex a different walk (a Sobol sequence's first).
    fn starts() -> Vec<[f64; 3]> {
        (0..40)
            .map(|i| {
                let p = sobol_point(i, 3, 5);
                [p[0], p[1], p[2]]
            })
            .collect()
    }

    #[test]
    fn nelder_mead_asks_for_the_points_argmins_does() {
        // Reference: argmin 0.11's Nelder-Mead itself, on a score with plateaus of
        // failed claims (ties, every branch, shrinks), every claim judged. Both end
        // when the budget is spent.
        for start in starts() {
            let s = simplex(start);
            let (whole, pruned) = ours(&s, 400, &|_, _| false);
            assert_eq!((whole.len(), pruned), (400, 0));
            assert!(
                whole == argmins(&s, 400),
                "from {start:?}: the points differ"
            );
        }
    }

    #[test]
    fn pruning_changes_no_step_of_nelder_mead_and_failing_as_many_is_not_enough() {
        // With the search's rule (stop once a point has failed more claims than the
        // vertex it is compared with) the method asks for the same points as with
        // every claim judged, and some are pruned. With a rule one claim more eager
        // (stop once it has failed as many) it goes elsewhere on this very case: a
        // point that ties on failed claims and wins on distance is lost, so the
        // first check fails if the search's rule is made too eager.
        let mut pruned_somewhere = false;
        let mut eager_differs = false;
        for start in starts() {
            let s = simplex(start);
            let whole = ours(&s, 400, &|_, _| false).0;
            let (pruning, pruned) = ours(&s, 400, &|need, failed| need.stops(failed));
            assert!(
                pruning == whole,
                "from {start:?}: pruning changed the search"
            );
            pruned_somewhere |= pruned > 0;
            let eager = |need: Need, failed: usize| match need {
                Need::All => false,
                Need::Outrank { failed: other } => failed >= other,
            };
            eager_differs |= ours(&s, 400, &eager).0 != whole;
        }
        assert!(
            pruned_somewhere,
            "the case prunes nothing: it tests nothing"
        );
        assert!(
            eager_differs,
            "the case cannot tell the rule from a more eager one"
        );
    }

    #[test]
    fn a_set_stops_only_once_it_has_failed_more_than_the_other() {
        let need = Need::Outrank { failed: 3 };
        assert!(!need.stops(3), "as many failed: the distance decides");
        assert!(need.stops(4));
        assert!(!Need::All.stops(usize::MAX));
    }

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
