//! One steady-state observation of a running simulation: the one way the crate
//! measures a response, for a single operating point ([`super::steady`]) and for
//! every point of a sweep ([`super::sweep`]).
//!
//! From `t_0`, the first whole forcing period after the transient (so that sections
//! of different runs share the phase of the forcing, [`aligned_start`]), in one pass
//! of the integrator through the merged instants:
//! - the Poincaré section at `t_k = t_0 + k T` ([`Strobe`], the clock of
//!   [`crate::dynamics::poincare::section`]), each instant also renormalising the two tangent
//!   vectors of a [`RotorExponents`] (QR on the variational equations, warm-up
//!   [`warmup_for`]): the two largest Lyapunov exponents and the error bar of the
//!   first;
//! - [`SUBSAMPLES`] points per section period for the range of Y, so that the range
//!   the classifier compares with sees the whole orbit, not only the section, and
//!   for the spectrum of Y whose lines the lattice test checks
//!   ([`super::lattice`]: sampled at `SUBSAMPLES / T`, a multiple of `f_vc` or of
//!   the forcing frequency);
//! - optionally a uniform time series (for the spectrum of [`super::steady`]).
//!
//! At the section instants and their sub-samples it also notes where the rotor is:
//! its largest `|q|` and whether any ball touches ([`RotorBearing::balls_in_contact`],
//! the model's own deformations), for telling a rotor that left the bearing
//! ([`crate::dynamics::classify::Whereabouts`]).
//!
//! Then the response is classified ([`super::classify`]) from the section at the
//! forcing period ([`forcing_subsection`]), the range of Y, the 0-1 test of the
//! section ([`crate::signal::zero_one`]), the Lyapunov exponents, the lattice test (made only
//! when the section does not repeat: a periodic response needs none) and the
//! whereabouts, and a regular verdict the exponent contradicts is flagged
//! ([`crate::dynamics::classify::check`]).

use super::{AnalysisError, Outcome};
use crate::config::Params;
use crate::dynamics::classify::{
    self, classify, escape_radius, Evidence, Inconsistency, Regime, Whereabouts,
};
use crate::dynamics::exponents::RotorExponents;
use crate::dynamics::lanes::now;
use crate::dynamics::lattice::{lattice_test, LatticeTest};
use crate::dynamics::lyapunov::{rotor_scale, warmup_for, ROTOR_D0};
use crate::dynamics::poincare::{forcing_subsection, SectionPeriod, Strobe};
use crate::dynamics::run::{Simulation, TimeSeries};
use crate::model::{RotorBearing, State};
use crate::signal::spectrum::amplitude_spectrum;
use crate::signal::zero_one::zero_one_test;
use crate::solver::Stats;

/// Uniform sub-samples per section period for the min/max of Y, the section instant
/// included (dense output evaluations only; no extra integration).
pub const SUBSAMPLES: usize = 8;

/// Longest stretch of rotor time between two progress reports, s: half a
/// rotor-second, about 5000 solver steps with the paper's set (a rotor-second takes
/// about 9700 at 1200 rpm and 12 000 at 3000 rpm), so that a stale dashboard run
/// stops soon even where samples are far apart (low speeds).
pub const PROGRESS_INTERVAL_S: f64 = 0.5;

/// What one steady-state observation found: the measurements a single run
/// ([`crate::dynamics::steady::SteadyRun`]) and a sweep point ([`crate::dynamics::sweep::PointResult`])
/// both carry.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Observation {
    /// States `[u, v, u', v']` at the section instants `t_0 + k T`.
    pub section: Vec<State>,
    /// `T`, s.
    pub section_period_s: f64,
    /// `t_0`, s.
    pub t0: f64,
    /// `T_F`, the forcing period the regime is judged at, s.
    pub forcing_period_s: f64,
    /// The kind of response ([`crate::dynamics::classify`]).
    pub regime: Regime,
    /// 0-1 test K of the section's Y.
    pub k01: f64,
    /// Largest Lyapunov exponent `lambda_1`, 1/s.
    pub lyapunov: f64,
    /// The second largest, `lambda_2`, 1/s.
    pub lyapunov_2: f64,
    /// Standard error of `lambda_1`, 1/s (NaN with fewer than 10 intervals).
    pub lyapunov_error: f64,
    /// The lattice test of the spectrum of Y (None when the section repeats and the
    /// test is not needed).
    pub lattice: Option<LatticeTest>,
    /// Lowest Y over the observation, m: over [`SUBSAMPLES`] points per section
    /// period, the section instants among them (for a single run, its uniform
    /// samples too).
    pub y_min: f64,
    /// Highest Y over the observation, m (as `y_min`).
    pub y_max: f64,
    /// Where the rotor went: largest `|q|`, escape radius, longest stretch without
    /// a ball in contact (what an escape is decided by).
    pub whereabouts: Whereabouts,
    /// A regular regime that the exponent contradicts, and why (None when they
    /// agree).
    pub inconsistency: Option<Inconsistency>,
    /// Cost of the observation: the main trajectory's steps from `t_0` on plus the
    /// tangent integration's.
    pub stats: Stats,
}

impl Observation {
    /// Y at the section instants, m.
    pub fn section_y(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.section.iter().map(|s| s[1])
    }
}

/// The forcing period of a model: the common period of the shaft and VC forcing
/// (2 shaft revolutions for Bn = 3.5), or the static section period at n = 0.
pub fn forcing_period(model: &RotorBearing) -> f64 {
    SectionPeriod::Forcing.sampling_period(model)
}

/// The first whole forcing period at or after `t`: where the unbalance points along
/// +x and the balls stand where they stood at t = 0, whatever the speed.
pub fn aligned_start(model: &RotorBearing, t: f64) -> f64 {
    let tf = forcing_period(model);
    (t / tf - 1e-9).ceil() * tf
}

/// What an observation samples from its aligned start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// The period of the section.
    pub section: SectionPeriod,
    /// Section instants, the first at the start.
    pub samples: usize,
    /// A uniform time series `(dt, n)` from the start, recorded in the same pass.
    pub uniform: Option<(f64, usize)>,
}

/// Drop `transient_s`, then observe `samples` section instants of period `section`
/// (no time series). The simulation is left at the last section instant (or a
/// little beyond).
///
/// # Errors
///
/// A run that failed, or a `section` or `samples` the strobe refuses.
pub fn observe(
    sim: &mut Simulation,
    params: &Params,
    transient_s: f64,
    section: SectionPeriod,
    samples: usize,
) -> Result<Observation, AnalysisError> {
    now(observe_seated(sim, params, transient_s, section, samples))
}

/// [`observe`] of a run that may sit in a lane ([`crate::dynamics::lanes`]).
pub(crate) async fn observe_seated(
    sim: &mut Simulation,
    params: &Params,
    transient_s: f64,
    section: SectionPeriod,
    samples: usize,
) -> Result<Observation, AnalysisError> {
    let t0 = aligned_start(&sim.model, sim.t() + transient_s);
    let y0 = sim.advance(t0).await?;
    let window = Window {
        section,
        samples,
        uniform: None,
    };
    let (obs, _) =
        never_stopped(observe_from_seated(sim, params, (t0, y0), &window, &|_| true).await?);
    Ok(obs)
}

/// [`observe`] from an aligned `t0` already reached (state `y0` there), with the
/// uniform series of `window` if it asks for one. `progress` gets the rotor time
/// reached, s, at every sample and at least every [`PROGRESS_INTERVAL_S`] of rotor
/// time, and stops the run by returning false ([`Outcome::Interrupted`]).
///
/// # Errors
///
/// As [`observe`].
pub fn observe_from(
    sim: &mut Simulation,
    params: &Params,
    start: (f64, State),
    window: &Window,
    progress: &dyn Fn(f64) -> bool,
) -> Result<Outcome<(Observation, TimeSeries)>, AnalysisError> {
    now(observe_from_seated(sim, params, start, window, progress))
}

/// [`observe_from`] of a run that may sit in a lane.
async fn observe_from_seated(
    sim: &mut Simulation,
    params: &Params,
    (t0, y0): (f64, State),
    window: &Window,
    progress: &dyn Fn(f64) -> bool,
) -> Result<Outcome<(Observation, TimeSeries)>, AnalysisError> {
    let main_before = sim.stats();
    let strobe = Strobe::new(
        t0,
        window.section.sampling_period(&sim.model),
        window.samples,
    )?;
    let tracker =
        RotorExponents::for_rotor(sim, params, t0, &y0)?.with_warmup(warmup_for(window.samples));
    let mut rec = Recorder::new(tracker, t0, window);
    for (t, kind) in schedule(&strobe, window.uniform) {
        let y = try_completed!(advance_checked(sim, t, progress).await?);
        if !progress(t) {
            return Ok(Outcome::Interrupted { t_s: t });
        }
        rec.record(&sim.model, kind, t, &y).await?;
    }
    let main = stats_between(main_before, sim.stats());
    let rel_tol = params.solver.rel_tol;
    Ok(Outcome::Completed(
        rec.finish(&sim.model, &strobe, main, rel_tol),
    ))
}

/// The result of a run that was never asked to stop (its progress callback always
/// says go on).
pub(crate) fn never_stopped<T>(outcome: Outcome<T>) -> T {
    match outcome {
        Outcome::Completed(v) => v,
        Outcome::Interrupted { t_s } => unreachable!("a run nobody stops stopped at {t_s} s"),
    }
}

/// `sim.advance_to(t)` in slices of at most [`PROGRESS_INTERVAL_S`], asking
/// `progress` after each whether to go on.
pub(crate) async fn advance_checked(
    sim: &mut Simulation,
    t: f64,
    progress: &dyn Fn(f64) -> bool,
) -> Result<Outcome<State>, AnalysisError> {
    while sim.t() + PROGRESS_INTERVAL_S < t {
        let next = sim.t() + PROGRESS_INTERVAL_S;
        sim.advance(next).await?;
        if !progress(next) {
            return Ok(Outcome::Interrupted { t_s: next });
        }
    }
    Ok(Outcome::Completed(sim.advance(t).await?))
}

/// What an instant of the pass is sampled for; at equal times the section comes
/// first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Sample {
    Section,
    Range,
    Uniform,
}

/// The instants of one pass in time order: the section and its sub-samples, and
/// the uniform series.
fn schedule(strobe: &Strobe, uniform: Option<(f64, usize)>) -> Vec<(f64, Sample)> {
    let extra = uniform.map_or(0, |(_, n)| n);
    let mut times = Vec::with_capacity(strobe.len() * SUBSAMPLES + extra);
    for k in 0..strobe.len() {
        for j in 0..SUBSAMPLES {
            let kind = if j == 0 {
                Sample::Section
            } else {
                Sample::Range
            };
            times.push((strobe.at(k as f64 + j as f64 / SUBSAMPLES as f64), kind));
        }
    }
    if let Some((dt, n)) = uniform {
        times.extend((0..n).map(|k| (strobe.t0() + k as f64 * dt, Sample::Uniform)));
    }
    times.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    times
}

/// What the pass has seen so far.
struct Recorder {
    t0: f64,
    tracker: RotorExponents,
    section: Vec<State>,
    /// Y at the section instants and their sub-samples, in time order.
    y_samples: Vec<f64>,
    y_min: f64,
    y_max: f64,
    series: TimeSeries,
    /// The rotor's path at the section instants and sub-samples.
    path: Path,
}

/// Where the rotor went, at the section instants and their sub-samples.
struct Path {
    /// Largest |q|, m.
    q_max: f64,
    /// Largest |y_i| of every state component, SI.
    state_max: State,
    /// The first and the last instant with a ball in contact, s.
    contact: Option<(f64, f64)>,
    /// Longest stretch between two instants in contact, s.
    contact_free: f64,
    /// The last instant seen, s.
    t_last: f64,
}

impl Path {
    fn new(t0: f64) -> Path {
        Path {
            q_max: 0.0,
            state_max: [0.0; 4],
            contact: None,
            contact_free: 0.0,
            t_last: t0,
        }
    }

    fn visit(&mut self, model: &RotorBearing, t: f64, y: &State) {
        // NaN would be lost by max: keep it, the classifier treats it as escape.
        let q = y[0].hypot(y[1]);
        self.q_max = if q.is_nan() { q } else { self.q_max.max(q) };
        for (m, v) in self.state_max.iter_mut().zip(y) {
            *m = m.max(v.abs());
        }
        if model.balls_in_contact(t, [y[0], y[1]]) > 0 {
            self.contact = Some(match self.contact {
                None => (t, t),
                Some((first, last)) => {
                    self.contact_free = self.contact_free.max(t - last);
                    (first, t)
                }
            });
        }
        self.t_last = t;
    }

    fn whereabouts(&self, model: &RotorBearing, t0: f64) -> Whereabouts {
        let contact_free = match self.contact {
            None => self.t_last - t0,
            Some((first, last)) => self.contact_free.max(first - t0).max(self.t_last - last),
        };
        Whereabouts {
            displacement_max_m: self.q_max,
            escape_radius_m: escape_radius(model.bearing.gap, 2.0 * model.bearing.r_ball),
            contact_free_s: contact_free,
            touched: self.contact.is_some(),
        }
    }

    /// The solver's allowed error on this path over the Lyapunov shadow's
    /// separation: `rel_tol max_i(|y_i| / scale_i) / d0` (see
    /// [`Inconsistency::solver_noise_ratio`]).
    fn noise_ratio(&self, model: &RotorBearing, rel_tol: f64) -> f64 {
        let scale = rotor_scale(model);
        let largest = (0..4)
            .map(|i| self.state_max[i] / scale[i])
            .fold(0.0, f64::max);
        rel_tol * largest / ROTOR_D0
    }
}

impl Recorder {
    fn new(tracker: RotorExponents, t0: f64, window: &Window) -> Recorder {
        let mut series = TimeSeries::default();
        if let Some((_, n)) = window.uniform {
            series.t.reserve(n);
            series.states.reserve(n);
        }
        Recorder {
            t0,
            tracker,
            section: Vec::with_capacity(window.samples),
            y_samples: Vec::with_capacity(window.samples * SUBSAMPLES),
            y_min: f64::INFINITY,
            y_max: f64::NEG_INFINITY,
            series,
            path: Path::new(t0),
        }
    }

    async fn record(
        &mut self,
        model: &RotorBearing,
        kind: Sample,
        t: f64,
        y: &State,
    ) -> Result<(), AnalysisError> {
        match kind {
            Sample::Section => {
                // The shadow starts at t_0; every later instant closes an interval.
                if t > self.t0 {
                    self.tracker.renormalise(y, t).await?;
                }
                self.section.push(*y);
                self.widen(y[1]);
                self.path.visit(model, t, y);
            }
            Sample::Range => {
                self.widen(y[1]);
                self.path.visit(model, t, y);
            }
            Sample::Uniform => {
                self.series.t.push(t);
                self.series.states.push(*y);
            }
        }
        Ok(())
    }

    fn widen(&mut self, y: f64) {
        self.y_samples.push(y);
        self.y_min = self.y_min.min(y);
        self.y_max = self.y_max.max(y);
    }

    /// Classify what was seen; `main` is the main trajectory's cost of the pass,
    /// `rel_tol` the solver's relative tolerance.
    fn finish(
        self,
        model: &RotorBearing,
        strobe: &Strobe,
        main: Stats,
        rel_tol: f64,
    ) -> (Observation, TimeSeries) {
        let section_y: Vec<f64> = self.section.iter().map(|s| s[1]).collect();
        let k01 = zero_one_test(&section_y);
        let exponents = self.tracker.exponents();
        let (lyapunov, lyapunov_2) = (exponents.values[0], exponents.values[1]);
        let tf = forcing_period(model);
        let whereabouts = self.path.whereabouts(model, self.t0);
        let mut evidence = Evidence {
            section: forcing_subsection(&section_y, strobe.period(), tf),
            signal_range: self.y_max - self.y_min,
            k01,
            lyapunov,
            lyapunov_2,
            lyapunov_error: exponents.error,
            lattice: None,
            forcing_frequency_hz: 1.0 / tf,
            forced: model.omega != 0.0,
            whereabouts,
        };
        let mut regime = classify(&evidence);
        // Only a response that is neither regular nor escaped needs its lines.
        if matches!(regime, Regime::ForcedTwoFrequency | Regime::Torus) {
            let spec = amplitude_spectrum(&self.y_samples, SUBSAMPLES as f64 / strobe.period());
            evidence.lattice = Some(lattice_test(&spec, model.f_vc(), model.f_r()));
            regime = classify(&evidence);
        }
        let noise = (self.path.noise_ratio(model, rel_tol), rel_tol);
        let inconsistency = classify::check(&evidence, regime, noise);
        let obs = Observation {
            section: self.section,
            section_period_s: strobe.period(),
            t0: self.t0,
            forcing_period_s: tf,
            regime,
            k01,
            lyapunov,
            lyapunov_2,
            lyapunov_error: exponents.error,
            lattice: evidence.lattice,
            y_min: self.y_min,
            y_max: self.y_max,
            whereabouts,
            inconsistency,
            stats: main.merged(self.tracker.stats()),
        };
        (obs, self.series)
    }
}

/// The cost between two readings of one integrator's statistics.
fn stats_between(before: Stats, after: Stats) -> Stats {
    Stats {
        accepted_steps: after.accepted_steps - before.accepted_steps,
        rejected_steps: after.rejected_steps - before.rejected_steps,
        rhs_evals: after.rhs_evals - before.rhs_evals,
        wall: after.wall - before.wall,
    }
}

#[cfg(test)]
mod tests {
    //! References: the tested pieces themselves, run on their own on a copy of the
    //! same simulation ([`super::super::poincare::section`] and a
    //! [`RotorExponents`] fed by it), which the observation must reproduce bit for
    //! bit: the code the tests check is the code that runs. The exponent against an
    //! independent answer (the Floquet exponent) is in `steady` and `sweep`.
    use super::*;
    use crate::dynamics::poincare::section;

    /// The paper's set at `rpm`, run from rest for 0.2 s to an aligned start.
    fn settled(rpm: &str) -> (Params, Simulation, f64, State) {
        let params = Params::paper().set("speed_rpm", rpm).unwrap();
        let mut sim = Simulation::new(&params);
        let t0 = aligned_start(&sim.model, 0.2);
        let y0 = sim.advance_to(t0).unwrap();
        (params, sim, t0, y0)
    }

    #[test]
    fn the_observation_is_the_section_sampler_and_the_tracker() {
        // 3000 rpm is chaotic: any difference in the instants or the states the
        // shadow is renormalised against would show in every digit.
        let (params, mut sim, t0, y0) = settled("3000");
        let mut alone = sim.clone();
        let n = 50;
        let window = Window {
            section: SectionPeriod::Vc,
            samples: n,
            uniform: Some((1e-4, 300)),
        };
        let (obs, series) =
            never_stopped(observe_from(&mut sim, &params, (t0, y0), &window, &|_| true).unwrap());

        let period = SectionPeriod::Vc.seconds(&alone.model);
        let mut tracker = RotorExponents::for_rotor(&alone, &params, t0, &y0)
            .unwrap()
            .with_warmup(warmup_for(n));
        let states = section(&mut alone, t0, period, n).unwrap();
        for (k, y) in states.iter().enumerate().skip(1) {
            tracker.renormalise_at(y, t0 + k as f64 * period).unwrap();
        }
        assert_eq!(obs.section, states);
        let ex = tracker.exponents();
        assert_eq!(obs.lyapunov.to_bits(), ex.values[0].to_bits());
        assert_eq!(obs.lyapunov_2.to_bits(), ex.values[1].to_bits());
        assert_eq!(obs.lyapunov_error.to_bits(), ex.error.to_bits());
        assert!(obs.lyapunov_2 < obs.lyapunov);
        assert_eq!(obs.section_period_s, period);
        assert_eq!(obs.t0, t0);
        assert!(obs.lyapunov > 0.0, "3000 rpm is chaotic: {}", obs.lyapunov);
        // The uniform series of the same pass: from t0, dt apart.
        assert_eq!(series.t.len(), 300);
        assert_eq!(series.t[0], t0);
        assert_eq!(series.states[0], obs.section[0]);
        assert!((series.t[299] - (t0 + 299e-4)).abs() < 1e-15);
        // The range covers the section (and the sub-samples between).
        assert!(obs
            .section_y()
            .all(|y| (obs.y_min..=obs.y_max).contains(&y)));
        // Costs: the shadow's and the main trajectory's from t0 on.
        assert!(obs.stats.accepted_steps > tracker.stats().accepted_steps);
    }

    #[test]
    fn observe_drops_the_transient_from_an_aligned_start() {
        // observe = advance to the first whole forcing period after the transient,
        // then observe_from there: the same observation as by hand.
        let params = Params::paper().set("speed_rpm", "1200").unwrap();
        let mut a = Simulation::new(&params);
        let obs = observe(&mut a, &params, 0.25, SectionPeriod::Vc, 30).unwrap();
        // T_F = 0.1 s at 1200 rpm: 0.25 s rounds up to 0.3 s.
        assert!((obs.t0 - 0.3).abs() < 1e-12, "{}", obs.t0);
        let mut b = Simulation::new(&params);
        let (t0, y0) = (obs.t0, b.advance_to(obs.t0).unwrap());
        let window = Window {
            section: SectionPeriod::Vc,
            samples: 30,
            uniform: None,
        };
        let (by_hand, _) =
            never_stopped(observe_from(&mut b, &params, (t0, y0), &window, &|_| true).unwrap());
        assert_eq!(obs.section, by_hand.section);
        assert_eq!(obs.regime, Regime::Periodic { period: 1 });
        // Left at the last section instant or a little beyond.
        assert!(a.t() >= obs.t0 + 29.0 * obs.section_period_s);
    }

    #[test]
    fn aligned_starts_are_whole_forcing_periods() {
        let (_, sim, _, _) = settled("1200");
        let tf = forcing_period(&sim.model);
        assert!((tf - 0.1).abs() < 1e-15, "2 shaft turns at 20 Hz");
        // A time on the grid stays (up to the 1e-9 slack), one past it moves up.
        assert!((aligned_start(&sim.model, 0.3) - 0.3).abs() < 1e-12);
        assert!((aligned_start(&sim.model, 0.3 + 1e-6) - 0.4).abs() < 1e-12);
        assert_eq!(aligned_start(&sim.model, 0.0), 0.0);
    }

    #[test]
    fn the_schedule_is_in_time_order_with_the_section_first() {
        let strobe = Strobe::new(1.0, 0.01, 4).unwrap();
        // Uniform samples every 5 ms fall on section instants and sub-samples.
        let times = schedule(&strobe, Some((0.005, 8)));
        assert_eq!(times.len(), 4 * SUBSAMPLES + 8);
        assert!(times.windows(2).all(|w| w[0] <= w[1]));
        let sections: Vec<f64> = times
            .iter()
            .filter(|(_, k)| *k == Sample::Section)
            .map(|(t, _)| *t)
            .collect();
        assert_eq!(sections, strobe.instants().collect::<Vec<_>>());
        // At t0 both a section and a uniform sample: the section comes first.
        assert_eq!(times[0], (1.0, Sample::Section));
        assert_eq!(times[1], (1.0, Sample::Uniform));
    }

    #[test]
    fn a_stop_is_reported_where_it_happened() {
        // Stop at the first report past t0 + 0.05 s: the outcome says where, and
        // the simulation has gone no further than the next sample or slice.
        let (params, mut sim, t0, y0) = settled("1200");
        let window = Window {
            section: SectionPeriod::Vc,
            samples: 100,
            uniform: None,
        };
        let stop_after = t0 + 0.05;
        let outcome =
            observe_from(&mut sim, &params, (t0, y0), &window, &|t| t <= stop_after).unwrap();
        match outcome {
            Outcome::Interrupted { t_s } => {
                // The sub-samples are T_vc / 8 = 1.8 ms apart.
                assert!(t_s > stop_after && t_s < stop_after + 0.002, "{t_s}");
            }
            Outcome::Completed(_) => panic!("the run was asked to stop"),
        }
    }
}
