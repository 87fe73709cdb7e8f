//! The measuring instrument: runs of the model, spectra, Poincaré sections,
//! parameter sweeps and the classification of each response.
//!
//! One observation path: [`observe`] samples a running [`run::Simulation`] at the
//! instants of a [`poincare::Strobe`], follows it with the two tangent vectors of
//! [`exponents::RotorExponents`] and classifies what it saw ([`classify`]); [`steady::analyse`] (one operating
//! point, with its time series and spectrum) and [`sweep`] (warm-started chains of
//! points) both measure through it, and both report an [`observe::Observation`].
//! Their reports (CSV, JSON, text) are in `bearing_campaign::report`; the signal
//! processing they use (spectra, envelopes, the 0-1 test) is in [`crate::signal`].
//!
//! Errors are [`AnalysisError`]; a run its caller stopped is not an error but an
//! [`Outcome::Interrupted`].

/// The value of a completed [`Outcome`], or else return its interruption from the
/// enclosing function (which returns `Result<Outcome<_>, _>`): `?` for stops.
macro_rules! try_completed {
    ($e:expr) => {
        match $e {
            $crate::dynamics::Outcome::Completed(v) => v,
            $crate::dynamics::Outcome::Interrupted { t_s } => {
                return Ok($crate::dynamics::Outcome::Interrupted { t_s })
            }
        }
    };
}

pub mod classify;
pub mod compare;
pub mod defect_scan;
pub mod exponents;
pub mod lanes;
pub mod lattice;
pub mod lyapunov;
pub mod modes;
pub mod observe;
pub mod poincare;
pub mod run;
pub mod steady;
pub mod sweep;
#[cfg(test)]
pub(crate) mod test_systems;

use crate::solver::SolverError;

/// Why an analysis could not give its result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// An argument the routine `what` does not accept (a caller's mistake: the
    /// command line and the figures validate their input before it gets here).
    #[error("{what}: {name} = {value} is not allowed; {allowed}")]
    BadArgument {
        /// The routine that refused it.
        what: &'static str,
        /// The argument's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed, in words.
        allowed: &'static str,
    },
    /// A measured quantity stopped being a finite number at rotor time `t`, s.
    #[error("{what} is no longer finite at t = {t} s")]
    NonFinite {
        /// The quantity.
        what: &'static str,
        /// The rotor time, s.
        t: f64,
    },
    /// The integration failed ([`SolverError`]).
    #[error(transparent)]
    Solver(#[from] SolverError),
}

/// How a run that its caller may stop ended: its result, or the stop, as data
/// (after argmin's `TerminationReason`): a dashboard that drops a stale run has
/// not met an error.
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub enum Outcome<T> {
    /// The run went to its end.
    Completed(T),
    /// The caller's progress callback asked the run to stop; it had reached rotor
    /// time `t_s`, s.
    Interrupted {
        /// The rotor time reached, s.
        t_s: f64,
    },
}

impl<T> Outcome<T> {
    /// The result of a completed run.
    pub fn completed(self) -> Option<T> {
        match self {
            Outcome::Completed(v) => Some(v),
            Outcome::Interrupted { .. } => None,
        }
    }

    /// The result mapped by `f`; an interruption stays one.
    pub fn map<U>(self, f: impl FnOnce(T) -> U) -> Outcome<U> {
        match self {
            Outcome::Completed(v) => Outcome::Completed(f(v)),
            Outcome::Interrupted { t_s } => Outcome::Interrupted { t_s },
        }
    }
}
