//! The dashboard's state that is plain data: the mode (normal, help, a prompt, an
//! overwrite question), the prompt's text, the plot options, the message line and
//! the measured latencies. [`super::app::App`] holds them and changes them; the
//! drawing reads them.

use super::view::Variable;
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Debug, Clone, PartialEq)]
pub enum Mode {
    Normal,
    Help,
    Input(Input),
    /// The files of a save or export exist: overwrite them?
    Confirm(Confirm),
}

/// A write waiting for `y`: what it is for, the text typed, the files that exist.
#[derive(Debug, Clone, PartialEq)]
pub struct Confirm {
    pub purpose: InputPurpose,
    pub text: String,
    pub existing: Vec<PathBuf>,
}

/// How the plots show the run: which variable, the spectrum's scale and range,
/// and whether the envelope spectrum replaces the spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlotOptions {
    pub variable: Variable,
    /// Amplitudes in dB (re 1 µm or 1 mm/s) instead of linear.
    pub db: bool,
    /// Top of the spectrum's frequency axis in multiples of f_vc.
    pub f_max_vc: f64,
    pub envelope: bool,
}

/// The spectrum shows up to 4.5 f_vc at first: f_vc and its first multiples, as
/// the paper's spectra; `+`/`-` double or halve it within these bounds.
pub const F_MAX_VC: f64 = 4.5;
pub const F_MAX_VC_RANGE: (f64, f64) = (F_MAX_VC / 8.0, F_MAX_VC * 64.0);

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            variable: Variable::Y,
            db: false,
            f_max_vc: F_MAX_VC,
            envelope: false,
        }
    }
}

/// What a line of typed text is for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InputPurpose {
    /// A value for `fields()[i]`.
    Value(usize),
    SavePath,
    ExportPath,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    pub purpose: InputPurpose,
    pub text: String,
    /// The text is the pre-filled value, selected: typing replaces it, Backspace
    /// clears it, ← → keep it for editing.
    pub selected: bool,
    /// Why the last Enter was refused (stays until the text changes).
    pub error: Option<String>,
}

impl Input {
    pub(super) fn new(purpose: InputPurpose, text: String) -> Input {
        Input {
            purpose,
            text,
            selected: true,
            error: None,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub text: String,
    pub is_error: bool,
}

/// Measured latencies, shown in the status line.
#[derive(Debug, Clone, Copy, Default)]
pub struct Timing {
    /// When the key that asked for the pending run arrived.
    pub requested_at: Option<Instant>,
    /// Key → new run on screen, of the last run shown.
    pub key_to_result: Option<Duration>,
    /// Key → frame drawn, of the last key.
    pub key_to_draw: Option<Duration>,
}
