//! The dashboard's background work: one thread for the run on screen, one for the
//! speed-bifurcation strip. Both receive jobs over `mpsc` channels and report back
//! through a sink; neither ever touches the terminal.
//!
//! Stale work is dropped by generation: every job carries the generation it was
//! submitted at, and the submitter bumps a shared counter. The run thread skips
//! any job older than the counter (so a burst of key presses costs one run, the
//! last); the strip thread checks the counter between speed points and stops as
//! soon as its job is stale.
//!
//! The physics and the analysis are not here: a run is [`analyse_run`] (which calls
//! `crate::analysis`) turned into a [`RunView`], the few screen-ready vectors the
//! panels plot.

use crate::analysis::run::{Simulation, TimeSeries};
use crate::analysis::spectrum::{self, Peak};
use crate::config::Params;
use crate::solver::Stats;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::Arc;
use std::thread;
use std::time::{Duration, Instant};

/// How long the dashboard's runs are. Chosen so one run stays well under the
/// 150 ms budget at the paper's speeds (a second of rotor time costs about 7 ms at
/// 3000 rpm): the transient of the rest-start decays with `c / 2m ≈ 200 /s`, so
/// 0.2 s leaves `e^-40` of it; one second of steady state gives 1 Hz bins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    pub transient_s: f64,
    pub duration_s: f64,
    pub sample_rate_hz: f64,
    /// Points of the Poincaré section (once per VC period).
    pub section_samples: usize,
}

pub const DASHBOARD_RUN: RunSpec = RunSpec {
    transient_s: 0.2,
    duration_s: 1.0,
    sample_rate_hz: 5000.0,
    section_samples: 64,
};

/// The speed-bifurcation strip: the paper's Fig. 4 grid (0-6000 rpm in 50 rpm steps,
/// without the standstill point, where there is no VC period).
pub const STRIP_STEP_RPM: f64 = 50.0;
pub const STRIP_MAX_RPM: f64 = 6000.0;
/// Transient per strip point after the warm start from the previous point, s.
const STRIP_TRANSIENT_S: f64 = 0.2;
/// Poincaré points per strip point (once per VC period).
const STRIP_SECTION_SAMPLES: usize = 24;

/// Everything the panels show of one run, in display units (µm, Hz), computed off
/// the UI thread so that drawing only reads.
#[derive(Debug, Clone, Default)]
pub struct RunView {
    /// The parameters this run was made with.
    pub speed_rpm: f64,
    /// Steady-state samples (SI), kept for the CSV export.
    pub steady: TimeSeries,
    /// (u, v) in µm.
    pub orbit_um: Vec<(f64, f64)>,
    /// (t in s, Y = v in µm), the last few shaft periods of the steady state.
    pub y_history_um: Vec<(f64, f64)>,
    /// (f in Hz, amplitude of Y in µm), up to a few times f_vc.
    pub spectrum_um: Vec<(f64, f64)>,
    /// The strongest lines, strongest first: (f in Hz, amplitude in µm, label).
    pub peaks: Vec<PeakView>,
    /// Poincaré section (u, v) in µm.
    pub section_um: Vec<(f64, f64)>,
    pub regime: String,
    /// Largest Lyapunov exponent, 1/s (NaN when not estimated).
    pub lyapunov: f64,
    pub dominant_hz: Option<f64>,
    pub f_r: f64,
    pub f_vc: f64,
    pub stats: Stats,
    /// Wall time of the analysis on the worker.
    pub compute: Duration,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PeakView {
    pub freq_hz: f64,
    pub amplitude_um: f64,
    pub label: Option<String>,
}

impl From<&Peak> for PeakView {
    fn from(p: &Peak) -> Self {
        PeakView {
            freq_hz: p.freq_hz,
            amplitude_um: p.amplitude * 1e6,
            label: p.label.map(|l| l.to_string()),
        }
    }
}

/// One run of the model at `params`, analysed.
// TODO(steady): replace the body by `crate::analysis::steady::analyse` once it lands;
// until then the run is sampled here with `Simulation` and only the spectrum is
// analysed (regime and Lyapunov exponent are left unknown).
pub fn analyse_run(params: &Params, spec: &RunSpec) -> Result<RunView, String> {
    let started = Instant::now();
    let mut sim = Simulation::new(params);
    let (f_r, f_vc) = (sim.model.f_r(), sim.model.f_vc());
    let err = |e: crate::solver::SolverError| e.to_string();
    sim.advance_to(spec.transient_s).map_err(err)?;
    let n = (spec.duration_s * spec.sample_rate_hz).round() as usize;
    let dt = 1.0 / spec.sample_rate_hz;
    let steady = sim.sample_uniform(spec.transient_s, dt, n).map_err(err)?;
    let mut section = Vec::new();
    if f_vc > 0.0 {
        let t0 = sim.t();
        let period = 1.0 / f_vc;
        sim.sample_at(
            (1..=spec.section_samples).map(|k| t0 + k as f64 * period),
            |_, y| section.push(*y),
        )
        .map_err(err)?;
    }
    let spec_y = spectrum::amplitude_spectrum(&steady.y(), spec.sample_rate_hz);
    let peaks = spectrum::find_peaks(&spec_y, f_vc, f_r, 8, 0.02);
    let dominant_hz = peaks.first().map(|p| p.freq_hz);
    let mut view = RunView {
        speed_rpm: params.operating.speed_rpm,
        regime: "…".into(),
        lyapunov: f64::NAN,
        dominant_hz,
        f_r,
        f_vc,
        stats: sim.stats(),
        ..RunView::default()
    };
    view.fill(steady, &spec_y.freq, &spec_y.amp, &peaks, &section);
    view.compute = started.elapsed();
    Ok(view)
}

impl RunView {
    /// Convert the analysis' SI vectors into the display vectors.
    fn fill(
        &mut self,
        steady: TimeSeries,
        freq: &[f64],
        amp: &[f64],
        peaks: &[Peak],
        section: &[[f64; 4]],
    ) {
        self.orbit_um = steady
            .states
            .iter()
            .map(|s| (s[0] * 1e6, s[1] * 1e6))
            .collect();
        // Six shaft periods (at least 50 ms) show the shape of the response; the whole
        // window would be a solid band at high speed.
        let t_end = steady.t.last().copied().unwrap_or(0.0);
        let window = if self.f_r > 0.0 {
            (6.0 / self.f_r).max(0.05)
        } else {
            f64::INFINITY
        };
        self.y_history_um = steady
            .t
            .iter()
            .zip(&steady.states)
            .filter(|(t, _)| **t >= t_end - window)
            .map(|(t, s)| (*t, s[1] * 1e6))
            .collect();
        // Up to 4.5 f_vc shows f_vc and its first multiples (the paper's spectra).
        let f_max = if self.f_vc > 0.0 {
            4.5 * self.f_vc
        } else {
            f64::INFINITY
        };
        self.spectrum_um = freq
            .iter()
            .zip(amp)
            .filter(|(f, _)| **f <= f_max)
            .map(|(f, a)| (*f, a * 1e6))
            .collect();
        self.peaks = peaks.iter().map(PeakView::from).collect();
        self.section_um = section.iter().map(|s| (s[0] * 1e6, s[1] * 1e6)).collect();
        self.steady = steady;
    }
}

/// The Poincaré values of Y (µm) at one speed of the strip, and the state to
/// warm-start the next speed from.
// TODO(sweep): replace by the single-point evaluation of `crate::analysis::sweep`.
pub fn strip_point(
    params: &Params,
    warm: Option<[f64; 4]>,
) -> Result<(Vec<f64>, [f64; 4]), String> {
    let mut sim = match warm {
        Some(y) => Simulation::from_state(params, 0.0, y),
        None => Simulation::new(params),
    };
    let f_vc = sim.model.f_vc();
    if f_vc <= 0.0 {
        return Err("no VC period at standstill".into());
    }
    let period = 1.0 / f_vc;
    let err = |e: crate::solver::SolverError| e.to_string();
    sim.advance_to(STRIP_TRANSIENT_S.max(10.0 * period))
        .map_err(err)?;
    let t0 = sim.t();
    let mut ys = Vec::with_capacity(STRIP_SECTION_SAMPLES);
    sim.sample_at(
        (1..=STRIP_SECTION_SAMPLES).map(|k| t0 + k as f64 * period),
        |_, y| ys.push(y[1] * 1e6),
    )
    .map_err(err)?;
    Ok((ys, sim.state()))
}

/// The speeds of the strip, rpm.
pub fn strip_speeds() -> Vec<f64> {
    let n = (STRIP_MAX_RPM / STRIP_STEP_RPM).round() as usize;
    (1..=n).map(|k| k as f64 * STRIP_STEP_RPM).collect()
}

/// Run `params` (speed ignored) at each of `speeds_rpm[start..]`.
#[derive(Debug, Clone)]
pub struct StripJob {
    pub generation: u64,
    pub params: Params,
    pub speeds_rpm: Vec<f64>,
    pub start: usize,
}

#[derive(Debug, Clone)]
pub struct RunJob {
    pub generation: u64,
    pub params: Params,
}

/// What the workers send back.
#[derive(Debug, Clone)]
pub enum Report {
    Run {
        generation: u64,
        result: Result<Box<RunView>, String>,
    },
    StripPoint {
        generation: u64,
        index: usize,
        result: Result<Vec<f64>, String>,
    },
}

/// Handles to the two worker threads (or, in tests, to nothing: see
/// [`Workers::detached`]).
pub struct Workers {
    run_tx: Sender<RunJob>,
    strip_tx: Sender<StripJob>,
    run_generation: Arc<AtomicU64>,
    strip_generation: Arc<AtomicU64>,
}

impl Workers {
    /// Start both threads; each report goes to `sink`, which returns `false` once
    /// nobody listens (then the thread ends).
    pub fn spawn<S>(sink: S) -> std::io::Result<Workers>
    where
        S: Fn(Report) -> bool + Send + Clone + 'static,
    {
        let (run_tx, run_rx) = mpsc::channel::<RunJob>();
        let (strip_tx, strip_rx) = mpsc::channel::<StripJob>();
        let run_generation = Arc::new(AtomicU64::new(0));
        let strip_generation = Arc::new(AtomicU64::new(0));
        {
            let latest = Arc::clone(&run_generation);
            let sink = sink.clone();
            thread::Builder::new()
                .name(RUN_THREAD.into())
                .spawn(move || run_loop(&run_rx, &latest, &sink))?;
        }
        {
            let latest = Arc::clone(&strip_generation);
            thread::Builder::new()
                .name(STRIP_THREAD.into())
                .spawn(move || strip_loop(&strip_rx, &latest, &sink))?;
        }
        Ok(Workers {
            run_tx,
            strip_tx,
            run_generation,
            strip_generation,
        })
    }

    /// Workers without threads: the jobs land in the returned receivers, for tests
    /// of the state update that inspect what was submitted.
    pub fn detached() -> (Workers, Receiver<RunJob>, Receiver<StripJob>) {
        let (run_tx, run_rx) = mpsc::channel();
        let (strip_tx, strip_rx) = mpsc::channel();
        let w = Workers {
            run_tx,
            strip_tx,
            run_generation: Arc::new(AtomicU64::new(0)),
            strip_generation: Arc::new(AtomicU64::new(0)),
        };
        (w, run_rx, strip_rx)
    }

    /// Ask for a run; everything submitted earlier becomes stale.
    pub fn submit_run(&self, job: RunJob) {
        self.run_generation.store(job.generation, Ordering::SeqCst);
        // A closed channel means the thread is gone; the UI notices by never getting
        // a report and says so (`App::worker_lost`), it must not panic here.
        let _ = self.run_tx.send(job);
    }

    /// Ask for (part of) a strip; an older strip stops at its next point.
    pub fn submit_strip(&self, job: StripJob) {
        self.strip_generation
            .store(job.generation, Ordering::SeqCst);
        let _ = self.strip_tx.send(job);
    }

    /// Stop the strip at its next point without starting another.
    pub fn cancel_strip(&self, generation: u64) {
        self.strip_generation.store(generation, Ordering::SeqCst);
    }
}

impl Drop for Workers {
    fn drop(&mut self) {
        // Make any job in flight stale so the threads finish quickly; the closed
        // channels then end their loops.
        self.run_generation.store(u64::MAX, Ordering::SeqCst);
        self.strip_generation.store(u64::MAX, Ordering::SeqCst);
    }
}

const RUN_THREAD: &str = "bearing-tui-run";
const STRIP_THREAD: &str = "bearing-tui-strip";

/// On one of the worker threads (whose panics are caught and reported, so the
/// panic hook must leave the terminal alone).
pub fn is_worker_thread() -> bool {
    matches!(thread::current().name(), Some(RUN_THREAD | STRIP_THREAD))
}

/// `f()`, with a panic turned into an error naming it.
fn guarded<T>(what: &str, f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(format!("{what} failed: {msg}"))
        }
    }
}

fn run_loop(rx: &Receiver<RunJob>, latest: &AtomicU64, sink: &impl Fn(Report) -> bool) {
    while let Ok(mut job) = rx.recv() {
        // Only the newest queued job matters.
        while let Ok(newer) = rx.try_recv() {
            job = newer;
        }
        if job.generation < latest.load(Ordering::SeqCst) {
            continue;
        }
        let result = guarded("the run", || analyse_run(&job.params, &DASHBOARD_RUN)).map(Box::new);
        if job.generation < latest.load(Ordering::SeqCst) {
            continue;
        }
        let report = Report::Run {
            generation: job.generation,
            result,
        };
        if !sink(report) {
            return;
        }
    }
}

fn strip_loop(rx: &Receiver<StripJob>, latest: &AtomicU64, sink: &impl Fn(Report) -> bool) {
    while let Ok(mut job) = rx.recv() {
        while let Ok(newer) = rx.try_recv() {
            job = newer;
        }
        let mut warm = None;
        for index in job.start..job.speeds_rpm.len() {
            if job.generation != latest.load(Ordering::SeqCst) {
                break;
            }
            let speed = job.speeds_rpm[index];
            let result = guarded("the strip point", || {
                let p = job
                    .params
                    .set("speed_rpm", &speed.to_string())
                    .map_err(|e| e.to_string())?;
                strip_point(&p, warm)
            });
            let result = match result {
                Ok((ys, end)) => {
                    warm = Some(end);
                    Ok(ys)
                }
                Err(e) => {
                    warm = None;
                    Err(e)
                }
            };
            let report = Report::StripPoint {
                generation: job.generation,
                index,
                result,
            };
            if !sink(report) {
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashboard_run_has_orbit_section_and_spectrum() {
        let view = analyse_run(&Params::paper(), &DASHBOARD_RUN).unwrap();
        assert_eq!(view.orbit_um.len(), 5000);
        assert_eq!(view.section_um.len(), DASHBOARD_RUN.section_samples);
        assert!(!view.spectrum_um.is_empty());
        // 280 rpm: the paper's pure-VC case, the strongest line is f_vc = 16.3 Hz.
        let f = view.dominant_hz.unwrap();
        assert!((f - 16.3).abs() < 1.0, "dominant {f} Hz");
    }

    #[test]
    fn stale_strip_job_stops_between_points() {
        let (tx, rx) = mpsc::channel();
        let w = Workers::spawn(move |r| tx.send(r).is_ok()).unwrap();
        w.submit_strip(StripJob {
            generation: 1,
            params: Params::paper(),
            speeds_rpm: strip_speeds(),
            start: 0,
        });
        // Wait for the first point, then make the job stale.
        let first = rx.recv_timeout(Duration::from_secs(5)).unwrap();
        assert!(matches!(
            first,
            Report::StripPoint {
                generation: 1,
                index: 0,
                ..
            }
        ));
        w.cancel_strip(2);
        let mut more = 0;
        while rx.recv_timeout(Duration::from_millis(300)).is_ok() {
            more += 1;
        }
        // At most the point in flight when the counter moved.
        assert!(more <= 1, "{more} points after cancelling");
    }
}
