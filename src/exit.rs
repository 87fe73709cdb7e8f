//! What an error of the library means for the program that called it: the user's
//! input was wrong (exit code 2: the message names the parameter, its value and
//! the allowed range), or the work failed (exit code 1). Each error type says which
//! ([`HasExitKind`]), so that the binary takes its exit code from the type of the
//! error instead of guessing from its text.

use bearing_campaign::io::{OutputError, PreflightError, WriteError};
use bearing_campaign::limits::LimitError;
use bearing_campaign::map::MapError;
use bearing_campaign::shard::{MergeError, ShardError};
use bearing_core::config::ParamError;
use bearing_core::dynamics::sweep::{SpecError, SweepError};
use bearing_core::dynamics::AnalysisError;
use bearing_core::solver::SolverError;
use bearing_paper::calibrate::{space::SpaceError, CalibrateError};
use bearing_paper::claims::ClaimsError;
use bearing_paper::figures::FigureError;

/// How a failed command ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExitKind {
    /// The input cannot be used: exit code 2.
    BadInput,
    /// The work failed: exit code 1.
    Failure,
}

impl ExitKind {
    /// The process exit code.
    pub const fn code(self) -> u8 {
        match self {
            ExitKind::BadInput => 2,
            ExitKind::Failure => 1,
        }
    }
}

/// An error that knows whether it is bad input or a failure.
pub trait HasExitKind {
    fn exit_kind(&self) -> ExitKind;
}

impl HasExitKind for ParamError {
    /// Every parameter error is the input's: a file, a key or a value.
    fn exit_kind(&self) -> ExitKind {
        ExitKind::BadInput
    }
}

impl HasExitKind for SpecError {
    fn exit_kind(&self) -> ExitKind {
        ExitKind::BadInput
    }
}

impl HasExitKind for FigureError {
    /// An unknown figure id and a file `bearing plot` cannot draw are the user's
    /// input; everything else (a spec, a generator, a drawing, the outputs, whose
    /// directory `bearing figures` makes itself) is a failure.
    fn exit_kind(&self) -> ExitKind {
        match self {
            FigureError::UnknownFigure { .. } | FigureError::Plot(_) => ExitKind::BadInput,
            _ => ExitKind::Failure,
        }
    }
}

impl HasExitKind for SolverError {
    /// The inputs were validated before the run: a solver that gives up has failed.
    fn exit_kind(&self) -> ExitKind {
        ExitKind::Failure
    }
}

impl HasExitKind for AnalysisError {
    /// The analysis is handed validated input: an argument it refuses is the
    /// caller's bug, not the user's input.
    fn exit_kind(&self) -> ExitKind {
        ExitKind::Failure
    }
}

impl HasExitKind for SweepError {
    fn exit_kind(&self) -> ExitKind {
        match self {
            SweepError::Spec(e) => e.exit_kind(),
            SweepError::Analysis(e) => e.exit_kind(),
        }
    }
}

impl HasExitKind for PreflightError {
    /// An output that cannot be written (a missing directory, an output that is an
    /// input) is found before any work: the command line asked for it.
    fn exit_kind(&self) -> ExitKind {
        ExitKind::BadInput
    }
}

impl HasExitKind for WriteError {
    /// A write that fails after the preflight (a full disk) is a failure.
    fn exit_kind(&self) -> ExitKind {
        ExitKind::Failure
    }
}

impl HasExitKind for OutputError {
    fn exit_kind(&self) -> ExitKind {
        match self {
            OutputError::Preflight(e) => e.exit_kind(),
            OutputError::Write(e) => e.exit_kind(),
        }
    }
}

impl HasExitKind for ClaimsError {
    fn exit_kind(&self) -> ExitKind {
        if self.is_bad_input() {
            ExitKind::BadInput
        } else {
            ExitKind::Failure
        }
    }
}

impl HasExitKind for SpaceError {
    /// A search space is what `--free` and `--reading` said.
    fn exit_kind(&self) -> ExitKind {
        ExitKind::BadInput
    }
}

impl HasExitKind for CalibrateError {
    /// Everything but a corrupt checkpoint is the command line's (a budget of 0, a
    /// directory holding another search); a checkpoint that cannot be read is a
    /// failure.
    fn exit_kind(&self) -> ExitKind {
        match self {
            CalibrateError::Checkpoint(_) => ExitKind::Failure,
            _ => ExitKind::BadInput,
        }
    }
}

impl HasExitKind for bearing_core::config::read::ReadError {
    /// An input that is too large, not a file, or not text is the user's.
    fn exit_kind(&self) -> ExitKind {
        ExitKind::BadInput
    }
}

impl HasExitKind for LimitError {
    /// Work beyond a budget, or a rate that aliases, is what the command line asked.
    fn exit_kind(&self) -> ExitKind {
        ExitKind::BadInput
    }
}

impl HasExitKind for MapError {
    fn exit_kind(&self) -> ExitKind {
        match self {
            MapError::Bad { .. }
            | MapError::Descending { .. }
            | MapError::TooManyCells { .. }
            | MapError::Cell { .. } => ExitKind::BadInput,
            MapError::Failed { error, .. } => error.exit_kind(),
        }
    }
}

impl HasExitKind for ShardError {
    fn exit_kind(&self) -> ExitKind {
        ExitKind::BadInput
    }
}

impl HasExitKind for MergeError {
    /// Parts that do not make one whole campaign are the input's.
    fn exit_kind(&self) -> ExitKind {
        ExitKind::BadInput
    }
}

/// How `bearing` ends on a signal ([`bearing_campaign::interrupt::install`]): it
/// says so on standard error and exits with 128 + the signal's number (130 for
/// SIGINT, 143 for SIGTERM, 129 for SIGHUP, 131 for SIGQUIT), as a shell reports a
/// process its signal ended.
pub fn on_signal(e: &bearing_campaign::interrupt::Ending) -> ! {
    use std::io::{IsTerminal, Write};
    let mut err = std::io::stderr();
    // A progress bar may be half drawn on the line.
    let start = if err.is_terminal() { "\n" } else { "" };
    let _ = writeln!(
        err,
        "{start}bearing: stopped by {} (unfinished files removed: {})",
        e.name, e.removed
    );
    std::process::exit(128 + e.signal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bearing_core::config::Params;

    #[test]
    fn the_exit_code_follows_the_type_of_the_error() {
        let param = Params::paper().set("gap_um", "-1").unwrap_err();
        assert_eq!(param.exit_kind(), ExitKind::BadInput);
        let spec = SpecError::Bad {
            name: "step",
            value: "0".into(),
            allowed: "must be a finite number > 0".into(),
        };
        assert_eq!(spec.exit_kind(), ExitKind::BadInput);
        // Through the sweep's error, wrapped: still the input's.
        assert_eq!(SweepError::from(spec).exit_kind(), ExitKind::BadInput);
        let solver = SolverError::NonFinite(1.0);
        assert_eq!(
            SweepError::from(solver.clone()).exit_kind(),
            ExitKind::Failure
        );
        assert_eq!(AnalysisError::from(solver).exit_kind(), ExitKind::Failure);
        let figure = FigureError::UnknownFigure {
            id: "fig99".into(),
            valid: "fig01".into(),
        };
        assert_eq!(figure.exit_kind(), ExitKind::BadInput);
        // A generator's failure is a failure, even when it fails on a spec.
        let generator = FigureError::Generator {
            id: "fig03",
            title: "t",
            source: Box::new(FigureError::SpecNeeds {
                id: "fig03",
                field: "speeds_rpm",
                needs: "takes one speed",
            }),
        };
        assert_eq!(generator.exit_kind(), ExitKind::Failure);
        assert_eq!(
            (ExitKind::BadInput.code(), ExitKind::Failure.code()),
            (2, 1)
        );
    }
}
