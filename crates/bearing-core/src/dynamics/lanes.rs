//! Chains in lanes: `K` warm-started chains ([`super::sweep::Chain`]) integrated
//! together, each trajectory in its own SIMD lane of one [`LaneDopri5`]
//! ([`crate::solver::lanes`]), and a lane that finishes its chain taking the next.
//!
//! # How a chain runs in a lane
//!
//! The code that runs a point ([`super::sweep`], [`super::observe`],
//! [`super::exponents`]) is written once, as `async` functions whose only waits are
//! the integrator's `advance` (`Steps::advance`). A trajectory either owns its
//! integrator (`Steps::Own`, the one-trajectory path: the wait is over at once,
//! and [`now`] runs the function to its end) or sits in a lane (`Steps::Seated`):
//! `advance` posts its target to the lane's track and waits. The executor
//! (`run_in_lanes`, under [`super::sweep::run_chains`]) polls each lane's chain
//! until it waits, then lets one track (the main trajectory's or the tangent
//! system's) take attempted steps with all its waiting lanes at once until one of
//! them is answered, hands each lane that reached its target its state, and polls
//! that lane again. It keeps to one track until no lane waits on it, then turns to
//! the other, so that the lanes go through each together (stepping whichever track
//! more lanes waited on left them half and half, each attempt half full). Nothing
//! but the steps is shared: each lane's driver computes what the one-trajectory
//! code computes, in the same order, and each attempt is lane by
//! lane the one-trajectory attempt (the kernel's guarantee), so a chain gives the
//! same bits in any lane, beside any other chains, on any thread.
//!
//! Each lane has two tracks: its main trajectory (4 states, [`RotorLanes`]) and the
//! Lyapunov exponents' tangent system (12 states, [`RotorTangentLanes`]), which
//! waits on the main one at each section instant. A model that cannot share the
//! group's lanes (another contact model or ball count than the first one seated)
//! runs on its own integrator in its lane's driver, with the same bits.

use crate::model::{RotorBearing, RotorLanes, RotorTangentLanes, State};
use crate::solver::lanes::LaneSystem;
use crate::solver::{Attempt, Dopri5, Dopri5Params, LaneDopri5, SolverError, Stats, System};
use rayon::prelude::*;
use std::future::Future;
use std::pin::Pin;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::task::{Context, Poll, Waker};
use std::time::Instant;

/// Lane counts the executor runs: 1 (the one-trajectory path) and the widths of
/// whole f64 vectors, SSE2's 2, AVX2's 4, and two AVX2 vectors.
pub const LANE_COUNTS: [usize; 4] = [1, 2, 4, 8];

/// The lanes a run uses unless told otherwise: the f64 lanes of this machine's
/// vectors ([`crate::solver::lanes::native_lanes`]: 4 with AVX2, else 2).
pub fn default_lanes() -> usize {
    crate::solver::lanes::native_lanes()
}

/// The result of a future that never waits: a one-trajectory run, whose
/// integrator is its own.
///
/// # Panics
///
/// If the future waits, which only a trajectory seated in a lane does: such a run
/// belongs to its executor.
pub fn now<F: Future>(f: F) -> F::Output {
    let mut f = std::pin::pin!(f);
    match f.as_mut().poll(&mut Context::from_waker(Waker::noop())) {
        Poll::Ready(v) => v,
        Poll::Pending => panic!("a run seated in a lane waited outside its executor"),
    }
}

/// Where one lane stands in a track.
#[derive(Debug, Clone)]
enum Slot<const N: usize> {
    /// Nothing asked.
    Idle,
    /// Stepping to `target`; `steps` accepted so far.
    Waiting { target: f64, steps: u64 },
    /// The state at the target, or why there is none.
    Ready(Result<[f64; N], SolverError>),
}

/// A system of the model's lanes that a lane's model can be put in.
trait Seats<const N: usize, const K: usize>: LaneSystem<N, K> + Send {
    fn of(model: &RotorBearing) -> Self;
    fn seat(&mut self, l: usize, model: &RotorBearing) -> bool;
}

impl<const K: usize> Seats<4, K> for RotorLanes<K> {
    fn of(model: &RotorBearing) -> Self {
        RotorLanes::new(&[model]).expect("one model fits any group")
    }
    fn seat(&mut self, l: usize, model: &RotorBearing) -> bool {
        self.replace(l, model).is_ok()
    }
}

impl<const K: usize> Seats<12, K> for RotorTangentLanes<K> {
    fn of(model: &RotorBearing) -> Self {
        RotorTangentLanes(RotorLanes::of(model))
    }
    fn seat(&mut self, l: usize, model: &RotorBearing) -> bool {
        self.0.seat(l, model)
    }
}

/// `K` lanes of one system and their integrator: what the drivers of the lanes
/// ask of it, batched into attempted steps. Made by the first model seated.
struct Track<const N: usize, const K: usize, S> {
    lanes: Option<(LaneDopri5<N, K>, S)>,
    slots: [Slot<N>; K],
}

/// What a driver asks of its lane's track, whatever `K` (so that the executor and
/// the drivers are compiled once, here).
pub(crate) trait LaneTrack<const N: usize>: Send {
    /// Put `model` in lane `l`; false if it cannot share the group's lanes.
    fn seat(&mut self, l: usize, model: &RotorBearing) -> bool;
    /// Start lane `l` afresh at `(t0, y0)`, as [`Dopri5::new`] would.
    fn restart(&mut self, l: usize, params: Dopri5Params<N>, t0: f64, y0: [f64; N]);
    /// Ask for lane `l`'s state at `t`, as [`Dopri5::advance_to`] gives it: at once
    /// if the lane stands at or beyond `t`, else after the steps to it.
    fn request(&mut self, l: usize, t: f64);
    /// The answer to lane `l`'s request, once there is one.
    fn take(&mut self, l: usize) -> Option<Result<[f64; N], SolverError>>;
    /// Whether lane `l` waits for steps.
    fn waiting(&self, l: usize) -> bool;
    /// How many lanes wait for steps.
    fn waiting_lanes(&self) -> usize;
    /// Attempted steps of every waiting lane, together, until one of them is
    /// answered (it got to its target, or failed); answer those that got there.
    fn step(&mut self);
    fn t(&self, l: usize) -> f64;
    fn state(&self, l: usize) -> [f64; N];
    fn stats(&self, l: usize) -> Stats;
    fn last_step(&self, l: usize) -> (f64, f64);
}

impl<const N: usize, const K: usize, S: Seats<N, K>> Track<N, K, S> {
    fn new() -> Self {
        Track {
            lanes: None,
            slots: std::array::from_fn(|_| Slot::Idle),
        }
    }

    fn solver(&self) -> &LaneDopri5<N, K> {
        &self
            .lanes
            .as_ref()
            .expect("a lane is seated before it runs")
            .0
    }
}

impl<const N: usize, const K: usize, S: Seats<N, K>> LaneTrack<N> for Track<N, K, S> {
    fn seat(&mut self, l: usize, model: &RotorBearing) -> bool {
        match &mut self.lanes {
            Some((_, sys)) => sys.seat(l, model),
            None => {
                let sys = S::of(model);
                let p = Dopri5Params::new(1.0, [1.0; N]).expect("positive tolerances");
                // Every lane starts somewhere; each is restarted before it runs.
                let solver = LaneDopri5::new(&sys, [p; K], [0.0; K], [[0.0; N]; K]);
                self.lanes = Some((solver, sys));
                self.seat(l, model)
            }
        }
    }

    fn restart(&mut self, l: usize, params: Dopri5Params<N>, t0: f64, y0: [f64; N]) {
        let (solver, sys) = self
            .lanes
            .as_mut()
            .expect("a lane is seated before it runs");
        let which: [bool; K] = std::array::from_fn(|i| i == l);
        solver.restart(sys, &which, [params; K], [t0; K], [y0; K]);
        self.slots[l] = Slot::Idle;
    }

    fn request(&mut self, l: usize, t: f64) {
        let solver = self.solver();
        self.slots[l] = if solver.t()[l] < t {
            Slot::Waiting {
                target: t,
                steps: 0,
            }
        } else {
            Slot::Ready(solver.dense_at(l, t))
        };
    }

    fn take(&mut self, l: usize) -> Option<Result<[f64; N], SolverError>> {
        match std::mem::replace(&mut self.slots[l], Slot::Idle) {
            Slot::Ready(r) => Some(r),
            other => {
                self.slots[l] = other;
                None
            }
        }
    }

    fn waiting(&self, l: usize) -> bool {
        matches!(self.slots[l], Slot::Waiting { .. })
    }

    fn waiting_lanes(&self) -> usize {
        (0..K).filter(|&l| self.waiting(l)).count()
    }

    fn step(&mut self) {
        let go: [bool; K] = std::array::from_fn(|l| self.waiting(l));
        let lanes = go.iter().filter(|&&g| g).count();
        if lanes == 0 {
            return;
        }
        let (solver, sys) = self.lanes.as_mut().expect("a waiting lane is seated");
        // Until a lane is answered the same lanes wait, so the executor would choose
        // this track again: the attempts of that stretch are made here, and the
        // clock is read once for all of them.
        let start = Instant::now();
        let mut answered = false;
        while !answered {
            let done = solver.attempt(sys, &go);
            for l in (0..K).filter(|&l| go[l]) {
                let Slot::Waiting { target, steps } = &mut self.slots[l] else {
                    unreachable!("only waiting lanes step")
                };
                let target = *target;
                let failed = match &done[l] {
                    Attempt::Accepted => {
                        *steps += 1;
                        let max = solver.params(l).max_steps;
                        (*steps > max).then_some(SolverError::TooManySteps(max))
                    }
                    Attempt::Failed(e) => Some(e.clone()),
                    Attempt::Rejected | Attempt::Idle => None,
                };
                if let Some(e) = failed {
                    self.slots[l] = Slot::Ready(Err(e));
                    answered = true;
                } else if solver.t()[l] >= target {
                    self.slots[l] = Slot::Ready(solver.dense_at(l, target));
                    answered = true;
                }
            }
        }
        // The stretch's time, shared out by the lanes that took part.
        let wall = start.elapsed() / lanes as u32;
        for l in (0..K).filter(|&l| go[l]) {
            solver.add_wall(l, wall);
        }
    }

    fn t(&self, l: usize) -> f64 {
        self.solver().t()[l]
    }

    fn state(&self, l: usize) -> [f64; N] {
        self.solver().y_lane(l)
    }

    fn stats(&self, l: usize) -> Stats {
        self.solver().stats(l)
    }

    fn last_step(&self, l: usize) -> (f64, f64) {
        self.solver().last_step(l)
    }
}

type Shared<const N: usize> = Arc<Mutex<dyn LaneTrack<N>>>;

fn lock<const N: usize>(track: &Shared<N>) -> MutexGuard<'_, dyn LaneTrack<N> + 'static> {
    track
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// One lane of an executor: where a chain's trajectories run.
#[derive(Clone)]
pub struct Seat {
    lane: usize,
    main: Shared<4>,
    tangent: Shared<12>,
}

impl std::fmt::Debug for Seat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Seat(lane {})", self.lane)
    }
}

impl Seat {
    /// The integrator of a main trajectory of `model` from `(t0, y0)`: in this lane
    /// if the model can share it, else its own.
    pub(crate) fn main(
        &self,
        model: &RotorBearing,
        p: Dopri5Params<4>,
        t0: f64,
        y0: State,
    ) -> Steps<4> {
        seated(&self.main, self.lane, model, model, p, t0, y0)
    }

    /// The integrator of the tangent system `sys` of `model` from `(t0, y0)`, as
    /// [`Self::main`].
    pub(crate) fn tangent(
        &self,
        model: &RotorBearing,
        sys: &impl System<12>,
        p: Dopri5Params<12>,
        t0: f64,
        y0: [f64; 12],
    ) -> Steps<12> {
        seated(&self.tangent, self.lane, model, sys, p, t0, y0)
    }
}

/// `sys` (of `model`) in lane `lane` of `track`, or on its own integrator if the
/// model cannot share the track's lanes.
fn seated<const N: usize>(
    track: &Shared<N>,
    lane: usize,
    model: &RotorBearing,
    sys: &impl System<N>,
    p: Dopri5Params<N>,
    t0: f64,
    y0: [f64; N],
) -> Steps<N> {
    let mut t = lock(track);
    if t.seat(lane, model) {
        t.restart(lane, p, t0, y0);
        drop(t);
        Steps::Seated {
            lane,
            track: track.clone(),
        }
    } else {
        Steps::Own(Dopri5::new(sys, p, t0, y0))
    }
}

/// A trajectory's integrator: its own, or a lane of an executor's track.
#[derive(Clone)]
pub(crate) enum Steps<const N: usize> {
    /// The one-trajectory integrator.
    Own(Dopri5<N>),
    /// Lane `lane` of `track`.
    Seated {
        /// The lane.
        lane: usize,
        /// The lanes' integrator.
        track: Shared<N>,
    },
}

impl<const N: usize> std::fmt::Debug for Steps<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Steps::Own(d) => d.fmt(f),
            Steps::Seated { lane, .. } => write!(f, "Seated(lane {lane})"),
        }
    }
}

impl<const N: usize> Steps<N> {
    /// Step until `t >= t_target` and give the state at `t_target`, as
    /// [`Dopri5::advance_to`]; in a lane, after the executor's steps.
    ///
    /// # Errors
    ///
    /// As [`Dopri5::advance_to`].
    pub async fn advance<S: System<N>>(
        &mut self,
        sys: &S,
        t_target: f64,
    ) -> Result<[f64; N], SolverError> {
        match self {
            Steps::Own(d) => d.advance_to(sys, t_target),
            Steps::Seated { lane, track } => {
                lock(track).request(*lane, t_target);
                Answer { lane: *lane, track }.await
            }
        }
    }

    /// Start afresh at `(t0, y0)` with `params`, as [`Dopri5::new`].
    pub fn restart<S: System<N>>(
        &mut self,
        sys: &S,
        params: Dopri5Params<N>,
        t0: f64,
        y0: [f64; N],
    ) {
        match self {
            Steps::Own(d) => *d = Dopri5::new(sys, params, t0, y0),
            Steps::Seated { lane, track } => lock(track).restart(*lane, params, t0, y0),
        }
    }

    pub fn t(&self) -> f64 {
        match self {
            Steps::Own(d) => d.t(),
            Steps::Seated { lane, track } => lock(track).t(*lane),
        }
    }

    pub fn state(&self) -> [f64; N] {
        match self {
            Steps::Own(d) => *d.y(),
            Steps::Seated { lane, track } => lock(track).state(*lane),
        }
    }

    pub fn stats(&self) -> Stats {
        match self {
            Steps::Own(d) => d.stats(),
            Steps::Seated { lane, track } => lock(track).stats(*lane),
        }
    }

    /// `[t_old, t]` of the last accepted step.
    pub fn last_step(&self) -> (f64, f64) {
        match self {
            Steps::Own(d) => d.last_step(),
            Steps::Seated { lane, track } => lock(track).last_step(*lane),
        }
    }
}

/// The wait for a seated lane's answer.
struct Answer<'a, const N: usize> {
    lane: usize,
    track: &'a Shared<N>,
}

impl<const N: usize> Future for Answer<'_, N> {
    type Output = Result<[f64; N], SolverError>;
    fn poll(self: Pin<&mut Self>, _cx: &mut Context<'_>) -> Poll<Self::Output> {
        match lock(self.track).take(self.lane) {
            Some(r) => Poll::Ready(r),
            None => Poll::Pending,
        }
    }
}

/// A lane's work: a future run by the executor, seated in its lane.
pub(crate) type Driver<'a, T> = Pin<Box<dyn Future<Output = T> + 'a>>;

/// Run `n` units on the current rayon pool and give their outputs in unit order:
/// unit `j` is the future `make(j, seat)`. With one lane each unit is a rayon task
/// on its own integrators (`seat` is `None`, and [`now`] runs it); with more, each
/// thread is an executor of `lanes` lanes whose lanes take the next unit when theirs
/// ends. Fewer units per thread than `lanes` run at the largest lane count of
/// [`LANE_COUNTS`] they fill (more would compute empty lanes).
///
/// # Panics
///
/// If `lanes` is not one of [`LANE_COUNTS`].
pub(crate) fn run_in_lanes<'a, T: Send>(
    n: usize,
    lanes: usize,
    make: &(dyn Fn(usize, Option<Seat>) -> Driver<'a, T> + Sync),
) -> Vec<T> {
    assert!(
        LANE_COUNTS.contains(&lanes),
        "lanes = {lanes}: allowed are {LANE_COUNTS:?}"
    );
    let per_thread = n.div_ceil(rayon::current_num_threads());
    let fill = lanes.min(per_thread);
    match LANE_COUNTS.into_iter().filter(|&k| k <= fill).max() {
        Some(8) => in_lanes::<8, T>(n, make),
        Some(4) => in_lanes::<4, T>(n, make),
        Some(2) => in_lanes::<2, T>(n, make),
        _ => (0..n).into_par_iter().map(|j| now(make(j, None))).collect(),
    }
}

/// The executors of [`run_in_lanes`], `K` lanes each.
fn in_lanes<'a, const K: usize, T: Send>(
    n: usize,
    make: &(dyn Fn(usize, Option<Seat>) -> Driver<'a, T> + Sync),
) -> Vec<T> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<T>>> = Mutex::new((0..n).map(|_| None).collect());
    let threads = rayon::current_num_threads().min(n.div_ceil(K)).max(1);
    (0..threads).into_par_iter().for_each(|_| {
        let main: Shared<4> = Arc::new(Mutex::new(Track::<4, K, RotorLanes<K>>::new()));
        let tangent: Shared<12> = Arc::new(Mutex::new(Track::<12, K, RotorTangentLanes<K>>::new()));
        let take = || {
            let j = next.fetch_add(1, Ordering::Relaxed);
            (j < n).then_some(j)
        };
        let waits = |l: usize| lock(&main).waiting(l) || lock(&tangent).waiting(l);
        let mut lanes: Vec<Option<(usize, Driver<'a, T>)>> = (0..K).map(|_| None).collect();
        let mut cx = Context::from_waker(Waker::noop());
        let mut on_main = true;
        loop {
            let mut live = false;
            for (l, slot) in lanes.iter_mut().enumerate() {
                loop {
                    if slot.is_none() {
                        let Some(j) = take() else { break };
                        let seat = Seat {
                            lane: l,
                            main: main.clone(),
                            tangent: tangent.clone(),
                        };
                        *slot = Some((j, make(j, Some(seat))));
                    }
                    if waits(l) {
                        live = true;
                        break;
                    }
                    let (j, driver) = slot.as_mut().expect("filled above");
                    match driver.as_mut().poll(&mut cx) {
                        Poll::Ready(out) => {
                            results.lock().expect("no thread panics holding it")[*j] = Some(out);
                            *slot = None;
                        }
                        Poll::Pending => {
                            assert!(waits(l), "a lane's driver waits on nothing");
                            live = true;
                            break;
                        }
                    }
                }
            }
            if !live {
                break;
            }
            // Step one track until no lane waits on it, then the other: a lane done
            // with this track waits for the other until the rest are done with
            // this one too, so that the lanes go through both together and an
            // attempt's vector holds as many of them as it can.
            let (m, t) = (lock(&main).waiting_lanes(), lock(&tangent).waiting_lanes());
            if (on_main && m == 0) || (!on_main && t == 0) {
                on_main = !on_main;
            }
            if on_main {
                lock(&main).step();
            } else {
                lock(&tangent).step();
            }
        }
    });
    results
        .into_inner()
        .expect("no thread panicked holding it")
        .into_iter()
        .map(|r| r.expect("every unit ran"))
        .collect()
}
