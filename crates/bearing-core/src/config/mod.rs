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
//!
//! [defect]                    # optional: a localized spall, none by default
//! defect_kind = "none"        # or "outer", "inner", "ball"
//! ```
//!
//! The `[defect]` table (beyond the paper, [`defect`]) may be left out, and so may
//! any of its keys; a set without a defect is written without it.
//!
//! Every key is described once, in the parameter table ([`table::PARAMS`]): its
//! section, unit, physical range and where that comes from, typed access to its
//! field. Validation, overrides, the command line's help, the sweepable
//! parameters and the figures' axis labels all read that table.
//!
//! Overrides (`gap_um=20`, [`Overrides`]) use the flat key names. All of a
//! command's overrides are parsed first (a key given twice, or two that contradict
//! each other, are refused), then applied, then the whole set is validated once, so
//! a value set on the command line passes exactly the checks a value in a file does,
//! whatever the order of the overrides.

pub mod defect;
mod keys;
mod overrides;
mod param;
pub mod read;
pub mod sets;
pub mod table;
mod text;

pub use defect::{Defect, DefectKind};
pub use overrides::{Override, Overrides};
pub use table::{fmt_num, Param, Value, PARAMS};

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use crate::naming::{Fields, Naming};

/// The parameter set the paper is reproduced with (`paper/params.toml`), compiled
/// in so that a program can default to it from any working directory.
pub const PAPER_PARAMS_TOML: &str = include_str!("../../../../paper/params.toml");

/// Which contact geometry computes the ball deformations (docs/DESIGN.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// Ring centres and contact collinear: `delta = u cos(theta) + v sin(theta) - c/2`.
    Traditional,
    /// Exact distance from the outer-ring centre to the ball (eqs. 18-23).
    #[default]
    Improved,
}

crate::named_enum!(ContactModel, "model", { Traditional => "traditional", Improved => "improved" });

impl ContactModel {
    /// The other model.
    pub fn toggled(self) -> Self {
        match self {
            ContactModel::Traditional => ContactModel::Improved,
            ContactModel::Improved => ContactModel::Traditional,
        }
    }
}

/// How the paper's stated gap is read (docs/DESIGN.md §1, "Reading notes"): eq. 17
/// adds c/2 to the outer radius, so c is diametral; but "a gap of 10 µm" may also
/// mean the radial clearance, which is c/2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum GapReading {
    /// `gap_um` is c: the centred rotor has `gap_um / 2` of clearance on every ball.
    #[default]
    Diametral,
    /// `gap_um` is the radial clearance c/2: the model's c is `2 gap_um`.
    Radial,
}

crate::named_enum!(GapReading, "gap reading", { Diametral => "diametral", Radial => "radial" });

impl GapReading {
    /// The model's diametral gap c per unit of `gap_um`.
    pub(crate) fn diametral_factor(self) -> f64 {
        match self {
            GapReading::Diametral => 1.0,
            GapReading::Radial => 2.0,
        }
    }
}

/// How eq. (20)'s `theta~_i = tan^-1(R_y / R_x)` is evaluated (docs/DESIGN.md,
/// "Readings of the model's text"): quadrant-correct, or as a principal-value
/// arctangent (Matlab's `atan`), which is off by pi wherever `R_x < 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum AngleReading {
    /// `atan2(R_y, R_x)`: theta~ points from O to the ball centre (eqs. 20-23 as
    /// geometry, the project's reading).
    #[default]
    Atan2,
    /// `atan(R_y / R_x)` in (-pi/2, pi/2), eqs. (21)-(23) then applied as printed:
    /// for a ball with `R_x < 0` the point R_t falls on the inner side of the ball
    /// (`|R_t| = |R_c| - r_b`), so `delta = |R_c| - r_mean - 2 r_b - c/2 < 0` and
    /// that ball never carries load (its force direction is reversed too, but its
    /// force is zero). Only the balls right of the outer-ring centre push, all
    /// towards -x, so the rotor needs the support stiffness for equilibrium in x.
    Atan,
}

crate::named_enum!(AngleReading, "angle reading", { Atan2 => "atan2", Atan => "atan" });

impl AngleReading {
    pub(crate) fn is_default(&self) -> bool {
        *self == AngleReading::default()
    }
}

/// The clearance the traditional model subtracts from `u cos theta + v sin theta`
/// (docs/DESIGN.md, "Readings of the model's text"). Eq. (17) puts c/2 on the outer
/// radius, so the centred rotor has c/2 on every ball in both models ("half"). The
/// collinear model of the literature it is compared with (Harsha; Tiwari et al.)
/// writes `delta = x cos theta + y sin theta - gamma` with the clearance itself;
/// if the authors' traditional code subtracted their c there ("full"), the
/// traditional rotor has twice the improved one's clearance, and the two models
/// differ at first order in c. The improved model is not affected by this key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum TraditionalClearance {
    /// `delta = u cos theta + v sin theta - c/2` (r_outer = r_mean + r_b + c/2, eq. 17).
    #[default]
    Half,
    /// `delta = u cos theta + v sin theta - c` (r_outer = r_mean + r_b + c).
    Full,
}

crate::named_enum!(TraditionalClearance, "traditional clearance", { Half => "half", Full => "full" });

impl TraditionalClearance {
    pub(crate) fn is_default(&self) -> bool {
        *self == TraditionalClearance::default()
    }
}

/// Where the radial load W comes from. The paper's eq. (1) has none; a rotor needs
/// one to stay in contact at low speed (docs/DESIGN.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum LoadReading {
    /// W = `radial_load_n` (0 for none).
    #[default]
    Given,
    /// W = m g, the rotor's weight at whatever mass (`radial_load_n` is not used).
    Weight,
}

crate::named_enum!(LoadReading, "load reading", { Given => "given", Weight => "weight" });

/// `[operating]`: speed, load and contact model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operating {
    /// Shaft speed n.
    pub speed_rpm: f64,
    /// Constant radial load W acting in -y (the rotor's weight by default).
    pub radial_load_n: f64,
    /// Whether W is `radial_load_n` or the rotor's weight (absent: given).
    #[serde(default)]
    pub load_reading: LoadReading,
    /// Which contact geometry computes the ball deformations.
    pub model: ContactModel,
}

/// `[rotor]`: the rotor's mass, support and unbalance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    /// Rotor mass m.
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
    /// Young's modulus E of balls and races, GPa.
    pub youngs_modulus_gpa: f64,
    /// Poisson's ratio ν of balls and races.
    pub poisson_ratio: f64,
    /// Groove radius over ball diameter, inner race (f_i, typically 0.51-0.53).
    pub inner_groove_curvature: f64,
    /// Groove radius over ball diameter, outer race (f_o).
    pub outer_groove_curvature: f64,
}

impl Material {
    /// Through-hardened bearing steel (AISI 52100, E = 208 GPa, ν = 0.3; Harris,
    /// *Rolling Bearing Analysis*, table of material properties) in grooves of
    /// f = 0.515, the middle of the usual 0.51-0.52: where `--set` of a material key
    /// starts from when a set gives C_b directly.
    pub const BEARING_STEEL: Material = Material {
        youngs_modulus_gpa: 208.0,
        poisson_ratio: 0.3,
        inner_groove_curvature: 0.515,
        outer_groove_curvature: 0.515,
    };
}

/// `[bearing]`: geometry, clearance and contact stiffness.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bearing {
    /// Number of balls N_b.
    pub balls: u32,
    /// Pitch diameter D (ball-centre circle).
    pub pitch_diameter_mm: f64,
    /// Ball diameter d.
    pub ball_diameter_mm: f64,
    /// The gap as stated: the diametral gap c (eq. 17), or the radial clearance c/2,
    /// as `gap_reading` says.
    pub gap_um: f64,
    /// How `gap_um` is read (absent: diametral).
    #[serde(default)]
    pub gap_reading: GapReading,
    /// How eq. (20)'s arctangent is read (absent: atan2). Left out of records at
    /// its default, so that records made before the key existed stay valid; a
    /// parameter file ([`Params::to_toml_string`]) always shows it.
    #[serde(default, skip_serializing_if = "AngleReading::is_default")]
    pub angle_reading: AngleReading,
    /// The traditional model's clearance (absent: half, eq. 17); as `angle_reading`
    /// in records and files.
    #[serde(default, skip_serializing_if = "TraditionalClearance::is_default")]
    pub traditional_clearance: TraditionalClearance,
    /// Contact angle in degrees (absent: 0, the deep-groove case); it sets the
    /// kinematics (cage speed, defect frequencies), not the radial contact forces.
    /// Left out of records at 0, as `angle_reading`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub contact_angle_deg: f64,
    /// Hertz constant C_b in N/m^1.5, given directly (eq. 9) ...
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hertz_constant: Option<f64>,
    /// ... or computed from the material and groove shape (eqs. 10-12).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<Material>,
}

/// `[solver]`: the integrator's tolerances.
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
    /// `[operating]`.
    pub operating: Operating,
    /// `[rotor]`.
    pub rotor: Rotor,
    /// `[bearing]`.
    pub bearing: Bearing,
    /// `[solver]`.
    pub solver: Solver,
    /// A localized defect (beyond the paper); none when the file has no `[defect]`.
    #[serde(default, skip_serializing_if = "Defect::is_default")]
    pub defect: Defect,
}

/// Where a parameter value came from, for messages: each caller says which, none
/// invents another's words. The `bearing` binary renders [`Origin::Assignment`] as
/// as its override flag and [`Origin::Field`] as the flag that sets the field.
#[derive(Debug, Clone, PartialEq)]
pub enum Origin {
    /// A parameter file.
    File(PathBuf),
    /// An override `KEY=VALUE`, the text as given (cut short, [`table::clip`]).
    Assignment(String),
    /// A field of a command's input other than an override, with its value as
    /// given: `model` = `improved`.
    Field {
        /// The field (`model`).
        field: &'static str,
        /// Its value, as given.
        value: String,
    },
    /// A key press on the dashboard.
    Dashboard,
    /// A run of a claims file, by its name.
    Claims(String),
    /// What a caller writes itself, in its own words (`` `bearing sweep speed` ``:
    /// a sweep writes its key at every value).
    Caller(String),
}

impl Origin {
    /// How a message names this origin, through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        match self {
            Origin::File(path) => format!("parameter file {}", path.display()),
            Origin::Assignment(text) => n.assignment(text),
            Origin::Field { field, value } => n.setting(field, value),
            Origin::Dashboard => "the dashboard".to_string(),
            Origin::Claims(run) => format!("claims run `{run}`"),
            Origin::Caller(text) => text.clone(),
        }
    }
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

/// What is wrong with the text of an override.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OverrideFault {
    /// A line break or another control character in `KEY=VALUE`.
    ControlCharacter,
    /// A line break or another control character in a key or a value given apart.
    ControlCharacterInPart,
    /// Not `KEY=VALUE`.
    NotAssignment,
}

/// Everything that can be wrong with a parameter set. All of these are bad input
/// (exit code 2). Values the user typed are echoed cut short ([`table::echo`]).
/// The messages name overrides and fields through a [`Naming`]
/// ([`ParamError::render`]); `Display` is [`Fields`].
#[derive(Debug)]
pub enum ParamError {
    /// A parameter file that cannot be read.
    Read {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// A parameter file that is not a parameter set.
    Parse {
        /// The file, or the name of the embedded set.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// `value` is already formatted: a number ([`fmt_num`]) or the echoed text.
    OutOfRange {
        /// The key.
        key: String,
        /// The value.
        value: String,
        /// What is wrong with it.
        reason: String,
        /// What is allowed.
        allowed: String,
    },
    /// An override whose text cannot be read.
    BadOverride {
        /// The text, echoed.
        shown: String,
        /// Why.
        why: OverrideFault,
    },
    /// A named parameter set that does not exist.
    UnknownSet {
        /// The name given.
        name: String,
        /// The names that exist.
        known: String,
    },
    /// An override of a key that does not exist.
    UnknownKey {
        /// The key, echoed.
        key: String,
        /// The keys that exist.
        known: String,
    },
    /// The same key given twice.
    Twice {
        /// The key.
        key: String,
        /// Who gave it first.
        first: Box<Origin>,
        /// Who gave it again.
        second: Box<Origin>,
    },
    /// Two inputs that cannot both hold.
    Contradiction {
        /// One.
        first: Box<Origin>,
        /// The other.
        second: Box<Origin>,
        /// Why not.
        why: String,
    },
    /// A material key on a set that gives C_b directly.
    NoMaterial(String),
    /// Both or neither of `hertz_constant` and `[bearing.material]`.
    HertzSource,
}

impl ParamError {
    /// The message, naming overrides and fields through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        match self {
            ParamError::Read { path, reason } => {
                format!("cannot read parameter file {path}: {reason}")
            }
            ParamError::Parse { origin, message } => {
                format!("parameter file {origin}: {message}")
            }
            ParamError::OutOfRange {
                key,
                value,
                reason,
                allowed,
            } => format!("`{key}` = {value}: {reason}; allowed: {allowed}"),
            ParamError::BadOverride { shown, why } => {
                let why = match why {
                    OverrideFault::ControlCharacter => format!(
                        "contains a line break or another control character; give one value \
                         per {}",
                        n.assignment("").trim_end()
                    ),
                    OverrideFault::ControlCharacterInPart => {
                        "contains a line break or another control character".to_string()
                    }
                    OverrideFault::NotAssignment => {
                        format!("expected KEY=VALUE, e.g. {}", n.assignment("gap_um=20"))
                    }
                };
                format!("{}: {why}", n.assignment(shown))
            }
            ParamError::UnknownSet { name, known } => {
                format!("no parameter set named `{name}`; known sets: {known}")
            }
            ParamError::UnknownKey { key, known } => format!(
                "{}: no such parameter; known keys: {known}",
                n.assignment(key)
            ),
            ParamError::Twice { key, first, second } => format!(
                "`{key}` is given twice, by {} and by {}: give it once",
                first.render(n),
                second.render(n)
            ),
            ParamError::Contradiction { first, second, why } => format!(
                "{} contradicts {}: {why}",
                first.render(n),
                second.render(n)
            ),
            ParamError::NoMaterial(key) => format!(
                "{}: this parameter set gives C_b directly (`hertz_constant`), so it has no \
                 [bearing.material] to change; give the material in a parameter file instead",
                n.assignment(&format!("`{key}`"))
            ),
            ParamError::HertzSource => "bearing: give exactly one of `hertz_constant` (C_b in \
                                        N/m^1.5) and `[bearing.material]`"
                .to_string(),
        }
    }
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

impl std::error::Error for ParamError {}

/// Largest damping rate c/m the solver is asked to resolve, 1/s.
pub(crate) const MAX_DAMPING_RATE: f64 = 1.0e6;

/// Most characters of one line of a TOML parser message (it quotes the offending
/// line, which may be megabytes long).
const PARSE_LINE_CHARS: usize = 160;

/// The allowed ranges, for display (the dashboard's parameter panel). They are the
/// table's; see [`table::PARAMS`] for each range's source.
pub mod ranges {
    /// `(min, max, unit)` of a numeric key.
    pub fn of(key: &str) -> Option<(f64, f64, &'static str)> {
        let p = super::table::param(key)?;
        p.range.map(|r| (r.min, r.max, p.unit))
    }
}

impl Params {
    /// The set the paper is reproduced with (`paper/params.toml`).
    pub fn paper() -> Params {
        Params::from_toml_str(PAPER_PARAMS_TOML, "paper/params.toml")
            .expect("paper/params.toml is valid (guarded by a test)")
    }

    /// Parse and validate; `origin` names the source in error messages.
    ///
    /// # Errors
    ///
    /// Text that is not a parameter set, or a set that is not valid ([`ParamError`]).
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Params, ParamError> {
        let params: Params = toml::from_str(text).map_err(|e| ParamError::Parse {
            origin: origin.to_string(),
            message: clip_lines(&e.to_string()),
        })?;
        params.validate()?;
        Ok(params)
    }

    /// Read and validate the parameter file `path`: a regular file or a pipe, at
    /// most [`read::TEXT_CAP_BYTES`] (64 MiB).
    ///
    /// # Errors
    ///
    /// A file that cannot be read ([`ParamError::Read`]), is not a parameter set
    /// ([`ParamError::Parse`]), or holds a value out of range or contradicting
    /// another.
    pub fn load(path: &Path) -> Result<Params, ParamError> {
        let text =
            read::read_capped_text(path, read::TEXT_CAP_BYTES).map_err(|e| ParamError::Read {
                path: path.display().to_string(),
                reason: e.reason(),
            })?;
        Params::from_toml_str(&text, &path.display().to_string())
    }

    /// The parameter file `path` if given, the paper's set otherwise.
    ///
    /// # Errors
    ///
    /// As [`Params::load`].
    pub fn load_or_paper(path: Option<&Path>) -> Result<Params, ParamError> {
        match path {
            Some(p) => Params::load(p),
            None => Ok(Params::paper()),
        }
    }

    /// The set as a complete parameter file. The reading keys that records leave
    /// out at their defaults (`angle_reading`, `traditional_clearance`) are written
    /// here in any case, after `gap_reading`, so that a file shows every key.
    pub fn to_toml_string(&self) -> String {
        let text = toml::to_string(self).expect("Params serialises to TOML");
        let b = &self.bearing;
        let mut missing = String::new();
        if b.angle_reading.is_default() {
            missing += &format!("angle_reading = \"{}\"\n", b.angle_reading.name());
        }
        if b.traditional_clearance.is_default() {
            missing += &format!(
                "traditional_clearance = \"{}\"\n",
                b.traditional_clearance.name()
            );
        }
        if missing.is_empty() {
            return text;
        }
        let anchor = format!("gap_reading = \"{}\"\n", b.gap_reading.name());
        match text.find(&anchor) {
            Some(at) => {
                let end = at + anchor.len();
                format!("{}{missing}{}", &text[..end], &text[end..])
            }
            None => unreachable!("[bearing] always has gap_reading"),
        }
    }

    /// Apply several overrides (`KEY=VALUE` each): all parsed, all applied, then
    /// validated once, so the order does not matter. A key given twice is refused.
    /// # Errors
    ///
    /// An override that is not `KEY=VALUE`, an unknown key, a value not of its
    /// key's kind, a key given twice, or a set that is not valid with them
    /// ([`ParamError`]).
    ///
    pub fn with_overrides<S: AsRef<str>>(&self, sets: &[S]) -> Result<Params, ParamError> {
        Overrides::parse(sets)?.apply(self)
    }

    /// Set the flat key `key` to `value`, written as text (`20`, `1.5e-6`,
    /// `improved`), and validate the whole set again. A program that has the value
    /// typed uses [`Params::with`].
    ///
    /// # Errors
    ///
    /// An unknown key, a value that is not of the key's kind, or a set that is not
    /// valid with it ([`ParamError`]).
    pub fn set(&self, key: &str, value: &str) -> Result<Params, ParamError> {
        let mut o = Overrides::default();
        o.push(
            key,
            value,
            Origin::Assignment(format!("{}={}", table::clip(key), table::clip(value))),
        )?;
        o.apply(self)
    }

    /// Set the flat key `key` to the typed `value` through the parameter table (no
    /// text round trip), and validate the whole set again.
    ///
    /// # Errors
    ///
    /// An unknown key, a value of the wrong kind, or a set that is not valid with it
    /// ([`ParamError`]).
    pub fn with(&self, key: &str, value: Value) -> Result<Params, ParamError> {
        let param = table::param(key).ok_or_else(|| ParamError::UnknownKey {
            key: table::echo(key),
            known: table::keys().join(", "),
        })?;
        let mut p = self.clone();
        param.set(&mut p, value)?;
        p.validate()?;
        Ok(p)
    }

    /// The flat key names that an override accepts.
    pub fn keys() -> Vec<&'static str> {
        table::keys()
    }

    /// Check every value against its range in the table, then the constraints
    /// between keys. Depends only on the final values, never on how they were set.
    /// # Errors
    ///
    /// The first value out of its range, or the first constraint between keys
    /// that does not hold ([`ParamError`]).
    ///
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.bearing.hertz_constant.is_some() == self.bearing.material.is_some() {
            return Err(ParamError::HertzSource);
        }
        for p in PARAMS {
            if let Some(x) = p.real(self) {
                p.check(x)?;
            }
        }
        self.check_damping_rate()?;
        self.check_balls_fit()?;
        self.check_defect_width()
    }

    /// A spall wider than the ball spacing would hold two balls at once; the
    /// model's check, in radians, with the message in degrees.
    fn check_defect_width(&self) -> Result<(), ParamError> {
        let d = &self.defect;
        if d.width_rad() <= defect::ball_spacing_rad(self.bearing.balls) {
            return Ok(());
        }
        Err(ParamError::OutOfRange {
            key: "defect_width_deg".into(),
            value: fmt_num(d.defect_width_deg),
            reason: format!("wider than the spacing of {} balls", self.bearing.balls),
            allowed: format!(
                "0 ≤ defect_width_deg ≤ 360° / balls = 360° / {} = {}°",
                self.bearing.balls,
                fmt_num(360.0 / f64::from(self.bearing.balls))
            ),
        })
    }

    /// The damping's own time scale m/c must stay resolvable by the explicit
    /// solver: c/m above 1e6 1/s would need ~1e6 steps per second of rotor time
    /// for stability alone.
    fn check_damping_rate(&self) -> Result<(), ParamError> {
        let decay = self.rotor.damping_ns_per_m / self.rotor.mass_kg;
        if decay <= MAX_DAMPING_RATE {
            return Ok(());
        }
        Err(ParamError::OutOfRange {
            key: "damping_ns_per_m".into(),
            value: fmt_num(self.rotor.damping_ns_per_m),
            reason: format!(
                "damping over mass is {} 1/s, too stiff for the explicit solver",
                fmt_num(decay)
            ),
            allowed: format!(
                "damping_ns_per_m / mass_kg ≤ {} 1/s, here damping_ns_per_m ≤ {} N s/m",
                fmt_num(MAX_DAMPING_RATE),
                fmt_num(MAX_DAMPING_RATE * self.rotor.mass_kg)
            ),
        })
    }

    /// N balls of diameter D_b on the pitch circle D_p touch their neighbours when
    /// D_b = D_p sin(π/N); larger balls overlap (and for N ≥ 3 this also keeps a
    /// ball smaller than the pitch diameter).
    fn check_balls_fit(&self) -> Result<(), ParamError> {
        let b = &self.bearing;
        let n = f64::from(b.balls);
        let largest = b.pitch_diameter_mm * (std::f64::consts::PI / n).sin();
        if b.ball_diameter_mm <= largest {
            return Ok(());
        }
        let reason = if b.ball_diameter_mm >= b.pitch_diameter_mm {
            "a ball must be smaller than the pitch diameter".to_string()
        } else {
            format!("{} balls of this size overlap on the pitch circle", b.balls)
        };
        Err(ParamError::OutOfRange {
            key: "ball_diameter_mm".into(),
            value: fmt_num(b.ball_diameter_mm),
            reason,
            allowed: format!(
                "ball_diameter_mm ≤ pitch_diameter_mm · sin(π / balls) = {} · sin(π / {}) = {} mm",
                fmt_num(b.pitch_diameter_mm),
                b.balls,
                fmt_num((largest * 1e3).floor() / 1e3)
            ),
        })
    }
}

/// A parser message with each line cut to [`PARSE_LINE_CHARS`].
fn clip_lines(message: &str) -> String {
    message
        .lines()
        .map(|l| {
            if l.chars().count() > PARSE_LINE_CHARS {
                l.chars().take(PARSE_LINE_CHARS).collect::<String>() + "…"
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Whether a value that defaults to 0 is at its default (serde's
/// `skip_serializing_if`).
#[allow(clippy::trivially_copy_pass_by_ref)]
fn is_zero(x: &f64) -> bool {
    *x == 0.0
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
    fn the_reading_keys_are_set_shown_and_left_out_of_records_at_their_defaults() {
        let p = Params::paper();
        let text = p.to_toml_string();
        assert!(
            text.contains("gap_reading = \"diametral\"\nangle_reading = \"atan2\"\ntraditional_clearance = \"half\"\n"),
            "{text}"
        );
        // Records (JSON) made before the keys existed stay as they were.
        let json = serde_json::to_string(&p).unwrap();
        assert!(!json.contains("angle_reading") && !json.contains("traditional_clearance"));
        let q = p
            .with_overrides(&["angle_reading=atan", "traditional_clearance=full"])
            .unwrap();
        assert_eq!(q.bearing.angle_reading, AngleReading::Atan);
        assert_eq!(q.bearing.traditional_clearance, TraditionalClearance::Full);
        let json = serde_json::to_string(&q).unwrap();
        assert!(json.contains("\"angle_reading\":\"atan\""), "{json}");
        let text = q.to_toml_string();
        assert_eq!(text.matches("angle_reading").count(), 1, "{text}");
        assert_eq!(Params::from_toml_str(&text, "round trip").unwrap(), q);
        assert!(p.set("angle_reading", "tan").is_err());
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
