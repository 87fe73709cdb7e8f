//! The dashboard's state that is plain data: the mode (normal, help, a prompt, an
//! overwrite question), the prompt's text, the plot options, the message line and
//! the measured latencies. [`super::app::App`] holds them and changes them; the
//! drawing reads them.

use super::view::Variable;
use bearing_core::config::Params;
use bearing_core::model::DefectKind;
use bearing_core::signal::envelope::{Band, BandChoice};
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
/// whether the envelope spectrum replaces the spectrum, and its band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlotOptions {
    /// The variable chosen with `v`; `None` until then: [`PlotOptions::variable`]
    /// picks it from the parameters.
    pub chosen: Option<Variable>,
    /// Amplitudes in dB (re 1 µm, 1 mm/s or 1 m/s²) instead of linear.
    pub db: bool,
    /// Top of the spectrum's frequency axis in multiples of f_vc.
    pub f_max_vc: f64,
    pub envelope: bool,
    /// The envelope's band: the kurtogram's (`auto` falls back to the resonance
    /// rule where the kurtogram offers none), the resonance rule, or a given one.
    pub band: BandChoice,
}

impl PlotOptions {
    /// The plotted variable at `params`: the one chosen with `v`; before that, with
    /// a defect set, the vertical acceleration Y'' (what `bearing simulate`
    /// demodulates and diagnoses), else Y (what the paper plots).
    pub fn variable(&self, params: &Params) -> Variable {
        self.chosen
            .unwrap_or(if params.defect.defect_kind == DefectKind::None {
                Variable::Y
            } else {
                Variable::Ay
            })
    }
}

/// The band choice the `b` key moves to from `b`: auto → kurtogram → resonance →
/// auto; a given band back to auto.
pub fn next_band(b: BandChoice) -> BandChoice {
    match b {
        BandChoice::Auto => BandChoice::Kurtogram,
        BandChoice::Kurtogram => BandChoice::Resonance,
        BandChoice::Resonance | BandChoice::Given(_) => BandChoice::Auto,
    }
}

/// A band choice as typed and shown: `auto`, `kurtogram`, `resonance`, `LO:HI`.
pub fn band_text(b: BandChoice) -> String {
    match b {
        BandChoice::Auto => "auto".into(),
        BandChoice::Kurtogram => "kurtogram".into(),
        BandChoice::Resonance => "resonance".into(),
        BandChoice::Given(b) => format!(
            "{}:{}",
            super::fields::exact_text(b.lo_hz),
            super::fields::exact_text(b.hi_hz)
        ),
    }
}

/// What the band prompt accepts, as `bearing envelope --band` does.
pub const BAND_ALLOWED: &str = "auto, kurtogram, resonance, or LO:HI in Hz with 0 ≤ LO < HI";

/// Read a typed band choice: `auto`, `kurtogram`, `resonance` or `LO:HI` in Hz.
///
/// # Errors
/// The text, why it is refused and what is allowed ([`BAND_ALLOWED`]).
pub fn parse_band(text: &str) -> Result<BandChoice, String> {
    let text = text.trim();
    let bad = |why: &str| format!("band = {text:?}: {why}; allowed: {BAND_ALLOWED}");
    match text {
        "auto" => return Ok(BandChoice::Auto),
        "kurtogram" => return Ok(BandChoice::Kurtogram),
        "resonance" => return Ok(BandChoice::Resonance),
        _ => {}
    }
    let (lo, hi) = text
        .split_once(':')
        .ok_or_else(|| bad("not a method nor of the form LO:HI"))?;
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad("not two numbers"))
    };
    Band::new(num(lo)?, num(hi)?)
        .map(BandChoice::Given)
        .map_err(|_| bad("not a band"))
}

/// The spectrum shows up to 4.5 f_vc at first: f_vc and its first multiples, as
/// the paper's spectra; `+`/`-` double or halve it within these bounds.
pub const F_MAX_VC: f64 = 4.5;
pub const F_MAX_VC_RANGE: (f64, f64) = (F_MAX_VC / 8.0, F_MAX_VC * 64.0);

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            chosen: None,
            db: false,
            f_max_vc: F_MAX_VC,
            envelope: false,
            band: BandChoice::Auto,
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
    /// The envelope's band (`auto`, `kurtogram`, `resonance`, `LO:HI`).
    Band,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_are_typed_as_bearing_envelope_takes_them() {
        assert_eq!(parse_band("auto"), Ok(BandChoice::Auto));
        assert_eq!(parse_band(" kurtogram "), Ok(BandChoice::Kurtogram));
        assert_eq!(parse_band("resonance"), Ok(BandChoice::Resonance));
        let given = parse_band("2000:4000").unwrap();
        assert_eq!(given, BandChoice::Given(Band::new(2000.0, 4000.0).unwrap()));
        assert_eq!(band_text(given), "2000:4000");
        assert_eq!(parse_band(&band_text(given)), Ok(given));
        for bad in ["2000", "4000:2000", "a:b", "-1:5", "nan:5", "1:inf", ""] {
            let e = parse_band(bad).unwrap_err();
            assert!(e.contains("band") && e.contains(BAND_ALLOWED), "{bad}: {e}");
        }
    }

    #[test]
    fn the_band_key_cycles_the_methods() {
        let mut b = BandChoice::Auto;
        let mut seen = vec![];
        for _ in 0..3 {
            b = next_band(b);
            seen.push(band_text(b));
        }
        assert_eq!(seen, ["kurtogram", "resonance", "auto"]);
        let given = BandChoice::Given(Band::new(1.0, 2.0).unwrap());
        assert_eq!(next_band(given), BandChoice::Auto);
    }

    #[test]
    fn a_defect_makes_the_vertical_acceleration_the_default_variable() {
        let healthy = Params::paper();
        let outer = healthy.set("defect_kind", "outer").unwrap();
        let o = PlotOptions::default();
        assert_eq!(o.variable(&healthy), Variable::Y);
        assert_eq!(o.variable(&outer), Variable::Ay);
        // A variable chosen with `v` stays, defect or not.
        let chosen = PlotOptions {
            chosen: Some(Variable::Vx),
            ..o
        };
        assert_eq!(chosen.variable(&outer), Variable::Vx);
        assert_eq!(chosen.variable(&healthy), Variable::Vx);
    }
}
