//! What a run may ask for, checked before any work starts: a sampling rate that
//! does not fold the lines the summary labels, a work budget in solver steps, and a
//! sane number of threads.
//!
//! # Aliasing
//!
//! A sampled signal shows a line at `f` above the Nyquist frequency `f_s / 2` at the
//! folded `|f - m f_s|` instead, indistinguishable from a real line there (at
//! `f_s` = 10 Hz and 280 rpm, `f_vc` = 16.33 Hz shows at 3.67 Hz). The summary labels
//! lines up to `2 f_vc` at least (the VC line, varying compliance, and its second
//! multiple), so the rate must exceed `2 x 2 max(f_vc, f_r)`; we ask for
//! [`ALIAS_MARGIN`] times the highest such line, `f_s >= 2.5 x 2 max(f_vc, f_r)`:
//! the margin keeps those lines off the top bins, where the window's leakage from
//! the folded image would bias them ([`min_sample_rate_hz`]).
//!
//! # Work
//!
//! The integrator's step is bounded by the contact mode's stability limit
//! ([`bearing_core::dynamics::run::MAX_STEP_CONTACT_RADIANS`] over its angular frequency
//! `omega_c`, [`RotorBearing::contact_mode_omega`]), so `T omega_c / 1.5` steps are
//! the fewest that cover `T` s of rotor time. A sweep covers, at each value and in
//! each direction, its transient and `samples` section periods, and one more
//! transient at the start of every block ([`sweep_min_steps`]). The run takes more
//! steps than the fewest (the step control halves the step in contact, the
//! Lyapunov shadow doubles the count), so an estimated step costs about
//! [`SECONDS_PER_ESTIMATED_STEP`] of one core (`crates/bearing-bench/benches/simulate.rs` measures a
//! run; the README gives the numbers), which turns the budgets below into times.

use bearing_core::config::Params;
use bearing_core::dynamics::steady::{RunPlan, SteadySpec};
use bearing_core::dynamics::sweep::{Direction, SpecError, SweepSpec};
use bearing_core::model::RotorBearing;
use bearing_core::naming::{Fields, Naming};

/// Sampling rate over the highest labelled line, at least (see the module docs).
pub const ALIAS_MARGIN: f64 = 2.5;

/// The highest line whose label the summary must be able to trust, Hz: the second
/// multiple of the larger of `f_vc` and `f_r` (0 at rest).
pub fn highest_labelled_hz(model: &RotorBearing) -> f64 {
    let f = model.f_vc().max(model.f_r());
    if f.is_finite() {
        2.0 * f
    } else {
        0.0
    }
}

/// The lowest sampling rate that does not alias the labelled lines, Hz:
/// [`ALIAS_MARGIN`] times [`highest_labelled_hz`].
pub fn min_sample_rate_hz(model: &RotorBearing) -> f64 {
    ALIAS_MARGIN * highest_labelled_hz(model)
}

/// The sampling rate to use: the one `given` when it does not alias (else an
/// error), or else `default`, raised to the lowest rate that does not alias (whole
/// Hz, rounded up) when it would. The note says what was raised, for the user.
///
/// # Errors
///
/// A given rate that aliases a labelled line ([`LimitError::Aliasing`]).
pub fn sample_rate_hz(
    model: &RotorBearing,
    given: Option<f64>,
    default: f64,
) -> Result<(f64, Option<RateRaised>), LimitError> {
    let min = min_sample_rate_hz(model);
    match given {
        Some(rate) if rate < min => Err(LimitError::Aliasing {
            rate_hz: rate,
            min_hz: min,
            f_vc_hz: model.f_vc(),
            f_r_hz: model.f_r(),
        }),
        Some(rate) => Ok((rate, None)),
        None if default < min => {
            let raised = min.ceil();
            let note = RateRaised {
                default_hz: default,
                raised_hz: raised,
                highest_labelled_hz: highest_labelled_hz(model),
            };
            Ok((raised, Some(note)))
        }
        None => Ok((default, None)),
    }
}

/// The default sampling rate was raised so that no labelled line aliases: a note
/// for the user ([`sample_rate_hz`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateRaised {
    /// The default rate, Hz.
    pub default_hz: f64,
    /// The rate used, Hz.
    pub raised_hz: f64,
    /// 2 f_vc, the highest labelled line, Hz.
    pub highest_labelled_hz: f64,
}

impl RateRaised {
    /// The note, naming the field `sample_rate_hz` through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        format!(
            "{} raised from the default {} Hz to {} Hz, {ALIAS_MARGIN} x the {:.1} Hz of 2 \
             f_vc, so that no labelled line is aliased",
            n.field("sample_rate_hz"),
            self.default_hz,
            self.raised_hz,
            self.highest_labelled_hz
        )
    }
}

impl std::fmt::Display for RateRaised {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

/// One core's time per estimated step, s: a conservative constant, checked against
/// the benches (see the module docs).
pub const SECONDS_PER_ESTIMATED_STEP: f64 = 6e-6;

/// Estimated solver steps one `simulate` may need by default: about a minute of
/// one core.
pub const SIMULATE_MAX_STEPS: f64 = 1.0e7;

/// Estimated solver steps one `sweep` may need by default: about ten minutes of one
/// core, 70 times the paper's speed sweep (0-6000 rpm every 50 rpm, both
/// directions: 1.4e6).
pub const SWEEP_MAX_STEPS: f64 = 1.0e8;

/// The fewest solver steps that cover `rotor_time_s` of model `m` (see the module
/// docs).
pub fn min_steps(m: &RotorBearing, rotor_time_s: f64) -> f64 {
    rotor_time_s * m.contact_mode_omega() / bearing_core::dynamics::run::MAX_STEP_CONTACT_RADIANS
}

/// Most uniform samples one steady run keeps (40 bytes each in memory, ~80 in CSV).
pub(crate) const MAX_SAMPLES: usize = 5_000_000;

/// Refuse, before any work, a steady run ([`bearing_core::dynamics::steady::analyse`]) that would
/// not fit in memory or in `max_steps`.
///
/// # Errors
///
/// A record of more than 5 000 000 samples ([`LimitError::TooManySamples`]),
/// or a budget that is not a positive number or is exceeded ([`check_budget`]).
pub fn check_steady_run(
    model: &RotorBearing,
    spec: &SteadySpec,
    max_steps: f64,
) -> Result<(), LimitError> {
    let plan = RunPlan::new(model, spec);
    if plan.samples > MAX_SAMPLES {
        return Err(LimitError::TooManySamples {
            window_s: plan.window,
            duration_s: spec.duration_s,
            rate_hz: spec.sample_rate_hz,
            samples: plan.samples,
        });
    }
    let what = format!(
        "this run covers {:.4} s of rotor time (transient, window and {} section periods) and",
        plan.t_end, spec.section_samples
    );
    check_budget(plan.min_steps(model), max_steps, &what)
}

/// The steady run of one operating point (`bearing simulate`) from what its caller
/// asks for: the transient (finite, ≥ 0 s) and the duration (finite, > 0 s) as
/// given, the sampling rate as given (finite, > 0 Hz, and not aliasing, see
/// [`sample_rate_hz`]) or else the default raised where it would alias, the other
/// settings [`SteadySpec`]'s defaults; checked against memory and `max_steps`
/// ([`SIMULATE_MAX_STEPS`] when `None`) by [`check_steady_run`]. The note says when
/// the default rate was raised.
///
/// # Errors
///
/// The first field out of its range ([`LimitError::Bad`]), an aliasing rate, or a
/// run beyond the limits ([`LimitError`]).
pub fn steady_spec(
    model: &RotorBearing,
    transient_s: f64,
    duration_s: f64,
    sample_rate_hz: Option<f64>,
    max_steps: Option<f64>,
) -> Result<(SteadySpec, Option<RateRaised>), LimitError> {
    let bad = |name, value, allowed| {
        Err(LimitError::Bad {
            name,
            value,
            allowed,
        })
    };
    if !(transient_s.is_finite() && transient_s >= 0.0) {
        return bad("transient_s", transient_s, "a finite number ≥ 0 s");
    }
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return bad("duration_s", duration_s, "a finite number > 0 s");
    }
    if let Some(rate) = sample_rate_hz.filter(|r| !(r.is_finite() && *r > 0.0)) {
        return bad("sample_rate_hz", rate, "a finite number > 0 Hz");
    }
    let default_rate = SteadySpec::default().sample_rate_hz;
    let (rate, raised) = self::sample_rate_hz(model, sample_rate_hz, default_rate)?;
    let spec = SteadySpec {
        transient_s,
        duration_s,
        sample_rate_hz: rate,
        ..SteadySpec::default()
    };
    check_steady_run(model, &spec, max_steps.unwrap_or(SIMULATE_MAX_STEPS))?;
    Ok((spec, raised))
}

/// What a sweep covers, known before it starts: rotor time and the fewest steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepWork {
    /// Rotor time over every value and direction, s.
    pub rotor_time_s: f64,
    /// The fewest solver steps of the main trajectories (the Lyapunov shadows add
    /// about as many again).
    pub steps: f64,
}

/// The work of `spec` on `params` (see the module docs); the spec's values must be
/// valid ([`SweepSpec::validate`]).
///
/// # Errors
///
/// A value of the sweep that is not valid for its parameter
/// ([`SweepSpec::params_at`]).
pub fn sweep_min_steps(params: &Params, spec: &SweepSpec) -> Result<SweepWork, SpecError> {
    let values = spec.values();
    let directions = match spec.direction {
        Direction::Both => 2.0,
        _ => 1.0,
    };
    let mut work = SweepWork {
        rotor_time_s: 0.0,
        steps: 0.0,
    };
    for (i, v) in values.iter().enumerate() {
        let m = RotorBearing::from_params(&spec.params_at(params, *v)?);
        let section_s = spec.section.sampling_period(&m);
        // A block's first value also settles one transient from rest (counted at
        // every block_size-th value: the down direction's blocks start elsewhere,
        // as many of them, at neighbouring values of about the same cost).
        let starts = if i % spec.block_size == 0 { 2.0 } else { 1.0 };
        let t = directions * (starts * spec.transient_s + spec.samples as f64 * section_s);
        work.rotor_time_s += t;
        work.steps += min_steps(&m, t);
    }
    Ok(work)
}

/// Refuse `steps` beyond `budget` (or a budget that is not a positive number);
/// `what` says what needs them, for the message.
///
/// # Errors
///
/// `budget` not finite and positive ([`LimitError::BadBudget`]), or `steps`
/// NaN or above it ([`LimitError::OverBudget`]).
pub fn check_budget(steps: f64, budget: f64, what: &str) -> Result<(), LimitError> {
    if !(budget.is_finite() && budget > 0.0) {
        return Err(LimitError::BadBudget { budget });
    }
    if steps.is_nan() || steps > budget {
        return Err(LimitError::OverBudget {
            what: what.to_string(),
            steps,
            budget,
        });
    }
    Ok(())
}

/// Threads one run may use, per core: beyond a few per core they only share it.
pub(crate) const THREADS_PER_CORE: usize = 4;

/// The most threads a run may ask for on this machine.
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    THREADS_PER_CORE * cores
}

/// `threads` when it is between 1 and [`max_threads`].
///
/// # Errors
///
/// `threads` 0 or above [`max_threads`] ([`LimitError::Threads`]).
pub fn check_threads(threads: usize) -> Result<usize, LimitError> {
    let max = max_threads();
    if (1..=max).contains(&threads) {
        Ok(threads)
    } else {
        Err(LimitError::Threads { threads, max })
    }
}

/// A run that asks for more than this machine should give; bad input. Its
/// messages name the fields (`max_steps`, `sample_rate_hz`); [`LimitError::render`]
/// names them otherwise.
#[derive(Debug, Clone, PartialEq)]
pub enum LimitError {
    /// A sampling rate that folds labelled lines onto false frequencies.
    Aliasing {
        /// The rate given, Hz.
        rate_hz: f64,
        /// The lowest rate allowed, Hz.
        min_hz: f64,
        /// The varying-compliance frequency, Hz.
        f_vc_hz: f64,
        /// The rotation frequency, Hz.
        f_r_hz: f64,
    },
    /// Work beyond the step budget.
    OverBudget {
        /// What needs the work (`this run`).
        what: String,
        /// The fewest solver steps it needs.
        steps: f64,
        /// The budget.
        budget: f64,
    },
    /// A steady window of more samples than a record may hold.
    TooManySamples {
        /// The window, s.
        window_s: f64,
        /// The duration given, s.
        duration_s: f64,
        /// The rate, Hz.
        rate_hz: f64,
        /// The samples the window would have.
        samples: usize,
    },
    /// A step budget that is not a finite number > 0.
    BadBudget {
        /// The budget given.
        budget: f64,
    },
    /// A field of a run's request outside what it allows (`transient_s` < 0).
    Bad {
        /// The field.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed (`a finite number > 0 s`).
        allowed: &'static str,
    },
    /// A thread count beyond what this machine has.
    Threads {
        /// The count given.
        threads: usize,
        /// The most allowed.
        max: usize,
    },
}

impl LimitError {
    /// The message, naming the fields through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        match self {
            LimitError::Aliasing {
                rate_hz,
                min_hz,
                f_vc_hz,
                f_r_hz,
            } => format!(
                "{} = {rate_hz}: the summary labels lines up to 2 f_vc = {:.1} Hz \
                 (f_vc, the varying-compliance frequency, is {f_vc_hz:.3} Hz and f_r \
                 {f_r_hz:.3} Hz), which a rate below {ALIAS_MARGIN} x that would fold onto \
                 false frequencies; allowed: {} ≥ {:.0} Hz",
                n.field("sample_rate_hz"),
                min_hz / ALIAS_MARGIN,
                n.field("sample_rate_hz"),
                min_hz.ceil()
            ),
            LimitError::OverBudget {
                what,
                steps,
                budget,
            } => format!(
                "{what} needs at least {steps:.2e} solver steps (about {:.0} s of one core), \
                 beyond the budget of {budget:.0e}: raise it with {}, or ask for less (fewer \
                 values or samples, a shorter transient or duration)",
                steps * SECONDS_PER_ESTIMATED_STEP,
                n.field("max_steps")
            ),
            LimitError::TooManySamples {
                window_s,
                duration_s,
                rate_hz,
                samples,
            } => format!(
                "the steady window is {window_s:.6} s ({} rounded to whole forcing periods, \
                 at least one) and at {} that is {samples} samples; at most {MAX_SAMPLES}: \
                 shorten the window, lower the rate, or raise the speed",
                n.setting("duration_s", &duration_s.to_string()),
                n.setting("sample_rate_hz", &rate_hz.to_string())
            ),
            LimitError::BadBudget { budget } => format!(
                "{} = {budget}: must be a finite number > 0",
                n.field("max_steps")
            ),
            LimitError::Bad {
                name,
                value,
                allowed,
            } => format!("{} = {value}: must be {allowed}", n.field(name)),
            LimitError::Threads { threads, max } => format!(
                "{} = {threads}: allowed: 1 ≤ threads ≤ {max} ({THREADS_PER_CORE} per core \
                 of this machine; more only share the cores)",
                n.field("threads")
            ),
        }
    }
}

impl std::fmt::Display for LimitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

impl std::error::Error for LimitError {}

#[cfg(test)]
mod tests {
    use super::*;
    use bearing_core::dynamics::poincare::SectionPeriod;

    fn model(rpm: &str) -> RotorBearing {
        RotorBearing::from_params(&Params::paper().set("speed_rpm", rpm).unwrap())
    }

    #[test]
    fn the_minimum_rate_is_two_and_a_half_times_twice_f_vc() {
        // The paper's bearing: f_vc = 3.5 f_r. At 6000 rpm f_r = 100 Hz, f_vc = 350
        // Hz (checked against the model), so 2.5 x 700 Hz = 1750 Hz.
        let m = model("6000");
        assert!(
            (m.f_vc() / m.f_r() - 3.5).abs() < 1e-2,
            "{}",
            m.f_vc() / m.f_r()
        );
        let want = 2.5 * 2.0 * m.f_vc();
        assert_eq!(min_sample_rate_hz(&m), want);
        assert!(want > 1700.0 && want < 1800.0, "{want}");
        // At rest nothing rotates: any rate will do.
        assert_eq!(min_sample_rate_hz(&model("0")), 0.0);
    }

    #[test]
    fn a_low_rate_is_refused_and_a_low_default_raised() {
        // Issue cases: 10 Hz at 280 rpm (f_vc = 16.3 Hz folds to 3.67 Hz), and the
        // default 5 kHz at 100 000 rpm (f_vc = 5.8 kHz).
        let slow = model("280");
        let err = sample_rate_hz(&slow, Some(10.0), 5000.0).unwrap_err();
        let text = err.to_string();
        let min = min_sample_rate_hz(&slow);
        assert!(
            text.contains("sample_rate_hz = 10")
                && text.contains(&format!("≥ {:.0} Hz", min.ceil())),
            "{text}"
        );
        assert_eq!(sample_rate_hz(&slow, None, 5000.0).unwrap(), (5000.0, None));
        assert_eq!(
            sample_rate_hz(&slow, Some(min), 5000.0).unwrap(),
            (min, None)
        );
        let fast = model("100000");
        let (rate, note) = sample_rate_hz(&fast, None, 5000.0).unwrap();
        assert_eq!(rate, min_sample_rate_hz(&fast).ceil());
        assert!(rate > 29_000.0, "{rate}");
        assert!(note
            .unwrap()
            .to_string()
            .contains("raised from the default 5000 Hz"));
        assert!(sample_rate_hz(&fast, Some(5000.0), 5000.0).is_err());
    }

    #[test]
    fn the_fewest_steps_are_rotor_time_over_the_stable_step() {
        let m = model("3000");
        let per_s = m.contact_mode_omega() / bearing_core::dynamics::run::MAX_STEP_CONTACT_RADIANS;
        assert_eq!(min_steps(&m, 2.0), 2.0 * per_s);
        // A sweep by hand: 3 speeds, block size 2, both directions: per direction
        // the transients 2 + 1 + 2 (blocks start at values 0 and 2) and 3 x 20 VC
        // periods.
        let spec = SweepSpec {
            parameter: bearing_core::dynamics::sweep::SweepParameter::SPEED,
            from: 1000.0,
            to: 3000.0,
            step: 1000.0,
            direction: Direction::Both,
            transient_s: 0.1,
            samples: 20,
            section: SectionPeriod::Vc,
            block_size: 2,
            load_follows_weight: false,
        };
        let work = sweep_min_steps(&Params::paper(), &spec).unwrap();
        let (mut t, mut steps) = (0.0, 0.0);
        for (rpm, starts) in [("1000", 2.0), ("2000", 1.0), ("3000", 2.0)] {
            let m = model(rpm);
            let ti = 2.0 * (starts * 0.1 + 20.0 / m.f_vc());
            t += ti;
            steps += min_steps(&m, ti);
        }
        assert!((work.rotor_time_s - t).abs() < 1e-12 * t, "{work:?} {t}");
        assert!((work.steps - steps).abs() < 1e-9 * steps);
    }

    #[test]
    fn work_beyond_the_budget_is_refused() {
        assert!(check_budget(1e7, SIMULATE_MAX_STEPS, "this run").is_ok());
        let e = check_budget(2e7, SIMULATE_MAX_STEPS, "this run").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("this run needs at least 2.00e7 solver steps (about 120 s")
                && e.to_string().contains("raise it with max_steps"),
            "{e}"
        );
        // NaN work (a broken estimate) is refused, not waved through.
        assert!(check_budget(f64::NAN, 1e8, "x").is_err());
        assert!(matches!(
            check_budget(1.0, 0.0, "x"),
            Err(LimitError::BadBudget { .. })
        ));
        assert!(check_budget(1.0, f64::INFINITY, "x").is_err());
    }

    #[test]
    fn a_steady_run_is_checked_for_memory_and_steps() {
        let m = model("280");
        let spec = SteadySpec::default();
        let plan = RunPlan::new(&m, &spec);
        assert!(check_steady_run(&m, &spec, plan.min_steps(&m) * 1.01).is_ok());
        assert!(matches!(
            check_steady_run(&m, &spec, plan.min_steps(&m) * 0.99),
            Err(LimitError::OverBudget { .. })
        ));
        // 1000 s at 10 kHz: 1e7 samples (the window rounds to whole 0.43 s periods).
        let long = SteadySpec {
            duration_s: 1000.0,
            sample_rate_hz: 1e4,
            ..spec
        };
        assert!(matches!(
            check_steady_run(&m, &long, f64::MAX),
            Err(LimitError::TooManySamples { .. })
        ));
    }

    #[test]
    fn threads_are_capped_at_a_few_per_core() {
        let max = max_threads();
        assert!(max >= THREADS_PER_CORE);
        assert_eq!(check_threads(1).unwrap(), 1);
        assert_eq!(check_threads(max).unwrap(), max);
        let e = check_threads(10_000).unwrap_err();
        assert!(e.to_string().contains(&format!("≤ {max}")), "{e}");
        assert!(check_threads(0).is_err());
    }
}
