//! Parameter files: TOML read with serde into [`Params`], validated once.
//!
//! A parameter file has four sections; every key carries its unit in its name
//! (`gap_um`, `mass_kg`), and the library converts to SI when it builds the model.
//!
//! ```toml
//! [operating]
//! speed_rpm = 280.0
//! radial_load_n = 5.886
//! model = "improved"          # or "traditional"
//!
//! [rotor]
//! mass_kg = 0.6
//! damping_ns_per_m = 250.0
//! stiffness_n_per_m = 0.0
//! eccentricity_um = 10.0
//!
//! [bearing]
//! balls = 8
//! pitch_diameter_mm = 50.8
//! ball_diameter_mm = 6.35
//! gap_um = 10.0
//! hertz_constant = 13.34e9    # C_b in N/m^1.5; or give [bearing.material] instead
//!
//! [solver]
//! rel_tol = 1e-6
//! abs_tol_nm = 1e-3
//! ```
//!
//! Overrides (`--set gap_um=20`) use the flat key names: a key is found in whichever
//! section holds it, replaced, and the whole set is validated again, so a value set
//! on the command line passes exactly the checks a value in a file does.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// The parameter set the paper is reproduced with (`paper/params.toml`), compiled
/// in so that `--params` can default to it from any working directory.
pub const PAPER_PARAMS_TOML: &str = include_str!("../paper/params.toml");

/// Which contact geometry computes the ball deformations (DESIGN.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// Ring centres and contact collinear: `delta = u cos(theta) + v sin(theta) - c/2`.
    Traditional,
    /// Exact distance from the outer-ring centre to the ball (eqs. 18-23).
    #[default]
    Improved,
}

impl ContactModel {
    pub fn name(self) -> &'static str {
        match self {
            ContactModel::Traditional => "traditional",
            ContactModel::Improved => "improved",
        }
    }

    pub fn toggled(self) -> Self {
        match self {
            ContactModel::Traditional => ContactModel::Improved,
            ContactModel::Improved => ContactModel::Traditional,
        }
    }
}

impl fmt::Display for ContactModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ContactModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "traditional" => Ok(ContactModel::Traditional),
            "improved" => Ok(ContactModel::Improved),
            other => Err(format!(
                "model `{other}` is not known: allowed are `traditional` and `improved`"
            )),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operating {
    /// Shaft speed n.
    pub speed_rpm: f64,
    /// Constant radial load W acting in -y (the rotor's weight by default).
    pub radial_load_n: f64,
    pub model: ContactModel,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    pub mass_kg: f64,
    /// c_x = c_y (eq. 4).
    pub damping_ns_per_m: f64,
    /// k_x = k_y (eq. 5).
    pub stiffness_n_per_m: f64,
    /// Mass eccentricity e (eq. 6).
    pub eccentricity_um: f64,
}

/// Bearing material and groove shape, from which C_b follows (eqs. 10-12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub youngs_modulus_gpa: f64,
    pub poisson_ratio: f64,
    /// Groove radius over ball diameter, inner race (f_i, typically 0.51-0.53).
    pub inner_groove_curvature: f64,
    /// Groove radius over ball diameter, outer race (f_o).
    pub outer_groove_curvature: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bearing {
    pub balls: u32,
    pub pitch_diameter_mm: f64,
    pub ball_diameter_mm: f64,
    /// Diametral gap c: the centred rotor has radial clearance c/2 on every ball (eq. 17).
    pub gap_um: f64,
    /// Hertz constant C_b in N/m^1.5, given directly (eq. 9) ...
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hertz_constant: Option<f64>,
    /// ... or computed from the material and groove shape (eqs. 10-12).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<Material>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Solver {
    /// Relative tolerance of the Dormand-Prince step control.
    pub rel_tol: f64,
    /// Absolute tolerance on the displacements, in nanometres; the velocities get
    /// this times the contact-mode angular frequency.
    pub abs_tol_nm: f64,
}

/// A validated parameter set. Build it with [`Params::from_toml_str`],
/// [`Params::load`] or [`Params::paper`]; change it with [`Params::set`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub operating: Operating,
    pub rotor: Rotor,
    pub bearing: Bearing,
    pub solver: Solver,
}

/// Everything that can be wrong with a parameter set. All of these are bad input
/// (exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    #[error("cannot read parameter file {path}: {reason}")]
    Read { path: String, reason: String },
    #[error("parameter file {origin}: {message}")]
    Parse { origin: String, message: String },
    #[error("parameter `{key}` = {value}: {reason}; allowed: {allowed}")]
    OutOfRange {
        key: String,
        value: String,
        reason: String,
        allowed: String,
    },
    #[error("--set `{0}`: expected KEY=VALUE, e.g. --set gap_um=20")]
    BadOverride(String),
    #[error("--set `{key}`: no such parameter; known keys: {known}")]
    UnknownKey { key: String, known: String },
    #[error(
        "--set `{0}`: this parameter set gives C_b directly (`hertz_constant`), so it has no \
         [bearing.material] to change; give the material in a parameter file instead"
    )]
    NoMaterial(String),
    #[error(
        "bearing: give exactly one of `hertz_constant` (C_b in N/m^1.5) and `[bearing.material]`"
    )]
    HertzSource,
}

/// The allowed range of one scalar parameter, inclusive unless marked open.
struct Range {
    key: &'static str,
    min: f64,
    max: f64,
    min_open: bool,
    unit: &'static str,
}

impl Range {
    const fn closed(key: &'static str, min: f64, max: f64, unit: &'static str) -> Self {
        Range {
            key,
            min,
            max,
            min_open: false,
            unit,
        }
    }
    const fn open_min(key: &'static str, min: f64, max: f64, unit: &'static str) -> Self {
        Range {
            key,
            min,
            max,
            min_open: true,
            unit,
        }
    }

    fn describe(&self) -> String {
        let lo = if self.min_open { "<" } else { "≤" };
        format!(
            "{} {lo} {} ≤ {} {}",
            self.min, self.key, self.max, self.unit
        )
        .trim_end()
        .to_string()
    }

    fn check(&self, value: f64) -> Result<(), ParamError> {
        let bad = |reason: &str| ParamError::OutOfRange {
            key: self.key.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
            allowed: self.describe(),
        };
        if !value.is_finite() {
            return Err(bad("not a finite number"));
        }
        let below = if self.min_open {
            value <= self.min
        } else {
            value < self.min
        };
        if below || value > self.max {
            return Err(bad("out of range"));
        }
        Ok(())
    }
}

/// The keys of `[bearing.material]`.
const MATERIAL_KEYS: [&str; 4] = [
    "youngs_modulus_gpa",
    "poisson_ratio",
    "inner_groove_curvature",
    "outer_groove_curvature",
];

/// Largest damping rate c/m the solver is asked to resolve, 1/s.
pub const MAX_DAMPING_RATE: f64 = 1.0e6;

/// The ranges the tool accepts. They are wide on purpose (any sensible rotor fits)
/// but exclude what the model cannot mean: no mass, a negative gap, a ball as big
/// as the bearing. The TUI shows these same ranges.
pub mod ranges {
    use super::Range;
    pub(super) const SPEED: Range = Range::closed("speed_rpm", 0.0, 100_000.0, "rpm");
    pub(super) const LOAD: Range = Range::closed("radial_load_n", 0.0, 1.0e6, "N");
    /// At least a gram: lighter rotors make the contact mode (and c/m) so fast that
    /// an explicit solver needs millions of steps per second of rotor time.
    pub(super) const MASS: Range = Range::closed("mass_kg", 1.0e-3, 1.0e4, "kg");
    pub(super) const DAMPING: Range = Range::closed("damping_ns_per_m", 0.0, 1.0e7, "N s/m");
    pub(super) const STIFFNESS: Range = Range::closed("stiffness_n_per_m", 0.0, 1.0e12, "N/m");
    pub(super) const ECCENTRICITY: Range = Range::closed("eccentricity_um", 0.0, 1.0e4, "µm");
    pub(super) const BALLS: Range = Range::closed("balls", 3.0, 64.0, "");
    pub(super) const PITCH: Range = Range::open_min("pitch_diameter_mm", 0.0, 1.0e4, "mm");
    pub(super) const GAP: Range = Range::closed("gap_um", 0.0, 1.0e4, "µm");
    pub(super) const HERTZ: Range = Range::open_min("hertz_constant", 0.0, 1.0e14, "N/m^1.5");
    pub(super) const YOUNG: Range = Range::open_min("youngs_modulus_gpa", 0.0, 1.0e4, "GPa");
    pub(super) const POISSON: Range = Range::closed("poisson_ratio", 0.0, 0.499, "");
    pub(super) const REL_TOL: Range = Range::closed("rel_tol", 1e-13, 1e-2, "");
    pub(super) const ABS_TOL: Range = Range::closed("abs_tol_nm", 1e-9, 1e3, "nm");

    /// `(key, min, max, unit)` for display, e.g. in the dashboard's parameter panel.
    pub fn of(key: &str) -> Option<(f64, f64, &'static str)> {
        [
            &SPEED,
            &LOAD,
            &MASS,
            &DAMPING,
            &STIFFNESS,
            &ECCENTRICITY,
            &GAP,
            &BALLS,
            &PITCH,
            &HERTZ,
        ]
        .into_iter()
        .find(|r| r.key == key)
        .map(|r| (r.min, r.max, r.unit))
    }
}

impl Params {
    /// The set the paper is reproduced with (`paper/params.toml`).
    pub fn paper() -> Params {
        Params::from_toml_str(PAPER_PARAMS_TOML, "paper/params.toml")
            .expect("paper/params.toml is valid (guarded by a test)")
    }

    /// Parse and validate; `origin` names the source in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Params, ParamError> {
        let params: Params = toml::from_str(text).map_err(|e| ParamError::Parse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        params.validate()?;
        Ok(params)
    }

    pub fn load(path: &Path) -> Result<Params, ParamError> {
        let text = std::fs::read_to_string(path).map_err(|e| ParamError::Read {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Params::from_toml_str(&text, &path.display().to_string())
    }

    /// `--params FILE` if given, the paper's set otherwise.
    pub fn load_or_paper(path: Option<&Path>) -> Result<Params, ParamError> {
        match path {
            Some(p) => Params::load(p),
            None => Ok(Params::paper()),
        }
    }

    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("Params serialises to TOML")
    }

    /// Apply one `KEY=VALUE` override and validate the result.
    pub fn set_override(&self, assignment: &str) -> Result<Params, ParamError> {
        let (key, value) = assignment
            .split_once('=')
            .ok_or_else(|| ParamError::BadOverride(assignment.to_string()))?;
        self.set(key.trim(), value.trim())
    }

    /// Apply several overrides in order.
    pub fn with_overrides<S: AsRef<str>>(&self, sets: &[S]) -> Result<Params, ParamError> {
        let mut p = self.clone();
        for s in sets {
            p = p.set_override(s.as_ref())?;
        }
        Ok(p)
    }

    /// Set the flat key `key` (in whichever section holds it) to `value`, written as a
    /// TOML value (`20`, `1.5e-6`, `improved`), and validate the whole set again.
    pub fn set(&self, key: &str, value: &str) -> Result<Params, ParamError> {
        let mut root = toml::Table::try_from(self).expect("Params is a TOML table");
        let parsed = parse_value(value);
        let mut found = false;
        for (_, section) in root.iter_mut() {
            if let Some(table) = section.as_table_mut() {
                if let Some(slot) = table.get_mut(key) {
                    *slot = coerce_like(slot, parsed.clone());
                    found = true;
                    break;
                }
                if let Some(material) = table.get_mut("material").and_then(|m| m.as_table_mut()) {
                    if let Some(slot) = material.get_mut(key) {
                        *slot = coerce_like(slot, parsed.clone());
                        found = true;
                        break;
                    }
                }
            }
        }
        if !found {
            // `hertz_constant` may be absent when C_b comes from the material: setting
            // it switches the source.
            if key == "hertz_constant" {
                let bearing = root["bearing"].as_table_mut().expect("bearing is a table");
                bearing.insert(key.to_string(), parsed);
                bearing.remove("material");
            } else if MATERIAL_KEYS.contains(&key) {
                return Err(ParamError::NoMaterial(key.to_string()));
            } else {
                return Err(ParamError::UnknownKey {
                    key: key.to_string(),
                    known: Params::keys().join(", "),
                });
            }
        }
        let text = toml::to_string(&root).expect("table serialises");
        Params::from_toml_str(&text, &format!("--set {key}={value}"))
    }

    /// The flat key names that `--set` accepts.
    pub fn keys() -> Vec<&'static str> {
        vec![
            "speed_rpm",
            "radial_load_n",
            "model",
            "mass_kg",
            "damping_ns_per_m",
            "stiffness_n_per_m",
            "eccentricity_um",
            "balls",
            "pitch_diameter_mm",
            "ball_diameter_mm",
            "gap_um",
            "hertz_constant",
            "youngs_modulus_gpa",
            "poisson_ratio",
            "inner_groove_curvature",
            "outer_groove_curvature",
            "rel_tol",
            "abs_tol_nm",
        ]
    }

    /// Check every value against its allowed range and the cross-constraints.
    pub fn validate(&self) -> Result<(), ParamError> {
        use ranges::*;
        SPEED.check(self.operating.speed_rpm)?;
        LOAD.check(self.operating.radial_load_n)?;
        MASS.check(self.rotor.mass_kg)?;
        DAMPING.check(self.rotor.damping_ns_per_m)?;
        // The damping's own time scale m/c must stay resolvable by the explicit
        // solver: c/m above 1e6 1/s would need ~1e6 steps per second of rotor time
        // for stability alone.
        let decay = self.rotor.damping_ns_per_m / self.rotor.mass_kg;
        if decay > MAX_DAMPING_RATE {
            return Err(ParamError::OutOfRange {
                key: "damping_ns_per_m".into(),
                value: self.rotor.damping_ns_per_m.to_string(),
                reason: format!(
                    "damping over mass is {decay:e} 1/s, too stiff for the explicit solver"
                ),
                allowed: format!(
                    "damping_ns_per_m / mass_kg ≤ {MAX_DAMPING_RATE:e} 1/s, here damping_ns_per_m ≤ {} N s/m",
                    MAX_DAMPING_RATE * self.rotor.mass_kg
                ),
            });
        }
        STIFFNESS.check(self.rotor.stiffness_n_per_m)?;
        ECCENTRICITY.check(self.rotor.eccentricity_um)?;
        BALLS.check(f64::from(self.bearing.balls))?;
        PITCH.check(self.bearing.pitch_diameter_mm)?;
        let ball = Range::open_min(
            "ball_diameter_mm",
            0.0,
            self.bearing.pitch_diameter_mm,
            "mm",
        );
        ball.check(self.bearing.ball_diameter_mm)?;
        if self.bearing.ball_diameter_mm >= self.bearing.pitch_diameter_mm {
            return Err(ParamError::OutOfRange {
                key: "ball_diameter_mm".into(),
                value: self.bearing.ball_diameter_mm.to_string(),
                reason: "a ball must be smaller than the pitch diameter".into(),
                allowed: format!(
                    "0 < ball_diameter_mm < pitch_diameter_mm = {} mm",
                    self.bearing.pitch_diameter_mm
                ),
            });
        }
        GAP.check(self.bearing.gap_um)?;
        match (&self.bearing.hertz_constant, &self.bearing.material) {
            (Some(cb), None) => HERTZ.check(*cb)?,
            (None, Some(m)) => {
                YOUNG.check(m.youngs_modulus_gpa)?;
                POISSON.check(m.poisson_ratio)?;
                // A groove conforming exactly (f = 0.5) has an infinite contact
                // ellipse; real bearings have f between 0.505 and 0.6.
                Range::open_min("inner_groove_curvature", 0.5, 1.0, "")
                    .check(m.inner_groove_curvature)?;
                Range::open_min("outer_groove_curvature", 0.5, 1.0, "")
                    .check(m.outer_groove_curvature)?;
            }
            _ => return Err(ParamError::HertzSource),
        }
        REL_TOL.check(self.solver.rel_tol)?;
        ABS_TOL.check(self.solver.abs_tol_nm)?;
        Ok(())
    }
}

/// Read a `--set` value as TOML (numbers, booleans), falling back to a bare string
/// so that `--set model=traditional` needs no quotes.
fn parse_value(value: &str) -> toml::Value {
    let doc = format!("v = {value}");
    match toml::from_str::<toml::Table>(&doc) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(value.into())),
        Err(_) => toml::Value::String(value.to_string()),
    }
}

/// Integers given for float keys (`gap_um=20`) become floats, so serde accepts them.
fn coerce_like(slot: &toml::Value, new: toml::Value) -> toml::Value {
    match (slot, &new) {
        (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(*i as f64),
        _ => new,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_set_is_valid_and_round_trips() {
        let p = Params::paper();
        let again = Params::from_toml_str(&p.to_toml_string(), "round trip").unwrap();
        assert_eq!(p, again);
    }

    #[test]
    fn set_finds_keys_in_any_section_and_validates() {
        let p = Params::paper();
        assert_eq!(p.set("gap_um", "20").unwrap().bearing.gap_um, 20.0);
        assert_eq!(
            p.set("model", "traditional").unwrap().operating.model,
            ContactModel::Traditional
        );
        let err = p.set("gap_um", "-1").unwrap_err().to_string();
        assert!(
            err.contains("gap_um") && err.contains("-1") && err.contains("≤"),
            "{err}"
        );
        assert!(matches!(
            p.set("nope", "1"),
            Err(ParamError::UnknownKey { .. })
        ));
    }

    #[test]
    fn ball_must_be_smaller_than_pitch() {
        let err = Params::paper()
            .set("ball_diameter_mm", "60")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("ball_diameter_mm") && err.contains("60"),
            "{err}"
        );
    }
}
