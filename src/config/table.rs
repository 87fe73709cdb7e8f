//! The parameter table: every key of a parameter file once, with its section, unit,
//! allowed range (and where the range comes from), a one-line doc, whether and
//! under which short name it can be swept, how the dashboard steps it, how a
//! figure labels its axis, and typed access to its field of [`Params`].
//!
//! Everything that lists parameters is derived from [`PARAMS`]: the keys `--set`
//! accepts and the key list of `bearing --help` ([`key_list_text`]), the range
//! checks of [`Params::validate`](super::Params::validate), the dashboard's
//! parameter panel ([`panel_params`]), the parameters `bearing sweep` accepts
//! ([`sweepable`]) and the axis labels of the figures ([`Param::axis_label`]).
//! Adding a parameter is one entry here (and its field in the serde structs, which
//! fix the file format).
//!
//! The ranges are physical: each says which real bearings or rotors bound it, with
//! margin, so that a value outside cannot describe a ball bearing (a C_b of
//! 1e-300 N/m^1.5 is refused, not run). Cross-constraints between keys (a ball
//! smaller than the pitch circle, damping resolvable by the solver) are checked by
//! `Params::validate` after all values are in place.

use super::{ContactModel, Material, ParamError, Params};
use std::fmt::Write as _;

/// The file section that holds a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    Operating,
    Rotor,
    Bearing,
    /// `[bearing.material]`, present only when C_b is computed from it.
    Material,
    Solver,
}

impl Section {
    /// The TOML table name.
    pub fn name(self) -> &'static str {
        match self {
            Section::Operating => "operating",
            Section::Rotor => "rotor",
            Section::Bearing => "bearing",
            Section::Material => "bearing.material",
            Section::Solver => "solver",
        }
    }
}

/// A typed parameter value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Count(u32),
    Model(ContactModel),
}

/// Typed access to one field of [`Params`]. `None` from a getter (and
/// `Err(Absent)` from a setter) means the field's section is absent from this set:
/// the material keys when C_b is given directly, `hertz_constant` when it comes
/// from the material.
#[derive(Clone, Copy)]
pub enum Access {
    Real {
        get: fn(&Params) -> Option<f64>,
        set: fn(&mut Params, f64) -> Result<(), Absent>,
    },
    Count {
        get: fn(&Params) -> u32,
        set: fn(&mut Params, u32),
    },
    Model {
        get: fn(&Params) -> ContactModel,
        set: fn(&mut Params, ContactModel),
    },
}

/// The section a setter would write is not in this parameter set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Absent;

/// A closed interval. (Physical bounds are never zero where zero is meaningless:
/// the least pitch diameter is a millimetre, not "> 0".)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

impl Range {
    pub fn contains(&self, x: f64) -> bool {
        (self.min..=self.max).contains(&x)
    }

    /// `0.001 ≤ mass_kg ≤ 10000 kg`.
    pub fn describe(&self, key: &str, unit: &str) -> String {
        format!(
            "{} ≤ {key} ≤ {} {unit}",
            fmt_num(self.min),
            fmt_num(self.max)
        )
        .trim_end()
        .to_string()
    }
}

/// How the dashboard's parameter panel shows a key: its row (panel order), a short
/// label, and the steps of ←/→ (fine) and Shift+←/→ (coarse) in the key's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    pub row: u8,
    pub label: &'static str,
    pub fine: f64,
    pub coarse: f64,
}

/// One parameter: everything the program knows about a key.
#[derive(Clone, Copy)]
pub struct Param {
    /// The flat key, as in the file and in `--set` (`gap_um`).
    pub key: &'static str,
    pub section: Section,
    /// Display unit of the values (`µm`); empty for counts and ratios.
    pub unit: &'static str,
    /// Allowed values (`None`: a choice, see [`Access::Model`]).
    pub range: Option<Range>,
    /// What it is, one line.
    pub doc: &'static str,
    /// Where the range comes from.
    pub source: &'static str,
    /// Quantity and symbol for axis labels (`gap c`); the unit is appended.
    pub axis: &'static str,
    /// Short name for `bearing sweep NAME`, if the key can be swept.
    pub sweep: Option<&'static str>,
    /// Row in the dashboard's parameter panel, if shown there.
    pub panel: Option<Panel>,
    pub access: Access,
}

impl std::fmt::Debug for Param {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Param").field("key", &self.key).finish()
    }
}

impl Param {
    const fn new(key: &'static str, section: Section, unit: &'static str, access: Access) -> Self {
        Param {
            key,
            section,
            unit,
            range: None,
            doc: "",
            source: "",
            axis: key,
            sweep: None,
            panel: None,
            access,
        }
    }
    const fn range(mut self, min: f64, max: f64) -> Self {
        self.range = Some(Range { min, max });
        self
    }
    const fn doc(mut self, doc: &'static str, source: &'static str) -> Self {
        self.doc = doc;
        self.source = source;
        self
    }
    const fn axis(mut self, axis: &'static str) -> Self {
        self.axis = axis;
        self
    }
    const fn sweep(mut self, name: &'static str) -> Self {
        self.sweep = Some(name);
        self
    }
    const fn panel(mut self, row: u8, label: &'static str, fine: f64, coarse: f64) -> Self {
        self.panel = Some(Panel {
            row,
            label,
            fine,
            coarse,
        });
        self
    }

    /// The value in `p` (`None` if its section is absent).
    pub fn get(&self, p: &Params) -> Option<Value> {
        match self.access {
            Access::Real { get, .. } => get(p).map(Value::Real),
            Access::Count { get, .. } => Some(Value::Count(get(p))),
            Access::Model { get, .. } => Some(Value::Model(get(p))),
        }
    }

    /// A numeric value as f64 (counts too); `None` for the model or an absent key.
    pub fn real(&self, p: &Params) -> Option<f64> {
        match self.get(p)? {
            Value::Real(x) => Some(x),
            Value::Count(n) => Some(f64::from(n)),
            Value::Model(_) => None,
        }
    }

    /// Whether the key takes a number (a sweep or a dashboard step can move it).
    pub fn is_numeric(&self) -> bool {
        !matches!(self.access, Access::Model { .. })
    }

    /// Write `v` into `p` without validating (see [`Params::validate`]). A whole
    /// real is accepted for a count; any other kind mismatch is refused.
    /// Setting `hertz_constant` on a set whose C_b comes from the material switches
    /// the source to the given C_b.
    pub fn set(&self, p: &mut Params, v: Value) -> Result<(), ParamError> {
        match (self.access, v) {
            (Access::Real { set, .. }, Value::Real(x)) => {
                set(p, x).map_err(|Absent| ParamError::NoMaterial(self.key.to_string()))
            }
            (Access::Real { set, .. }, Value::Count(n)) => {
                set(p, f64::from(n)).map_err(|Absent| ParamError::NoMaterial(self.key.to_string()))
            }
            (Access::Count { set, .. }, Value::Count(n)) => {
                set(p, n);
                Ok(())
            }
            (Access::Count { set, .. }, Value::Real(x)) => {
                set(p, self.count_from(x, &fmt_num(x))?);
                Ok(())
            }
            (Access::Model { set, .. }, Value::Model(m)) => {
                set(p, m);
                Ok(())
            }
            (_, v) => Err(self.bad(&format!("{v:?}"), "of the wrong kind")),
        }
    }

    /// Read a `--set` value written for this key: a number (`20`, `1.5e-6`) or a
    /// model name. Plain messages for what is not one, naming the allowed values.
    pub fn parse(&self, text: &str) -> Result<Value, ParamError> {
        let shown = echo(text);
        match self.access {
            Access::Model { .. } => {
                let unquoted = text.trim_matches('"');
                unquoted
                    .parse::<ContactModel>()
                    .map(Value::Model)
                    .map_err(|_| self.bad(&shown, "not a contact model"))
            }
            Access::Real { .. } => parse_number(text)
                .map(Value::Real)
                .map_err(|why| self.bad(&shown, why)),
            Access::Count { .. } => {
                let x = parse_number(text).map_err(|why| self.bad(&shown, why))?;
                self.count_from(x, &shown).map(Value::Count)
            }
        }
    }

    fn count_from(&self, x: f64, shown: &str) -> Result<u32, ParamError> {
        if x.fract() != 0.0 {
            return Err(self.bad(shown, "not a whole number"));
        }
        if !(0.0..=f64::from(u32::MAX)).contains(&x) {
            return Err(self.bad(shown, "out of range"));
        }
        Ok(x as u32)
    }

    /// Check a value against the range (not the cross-constraints).
    pub fn check(&self, x: f64) -> Result<(), ParamError> {
        let Some(range) = self.range else {
            return Ok(());
        };
        if x.is_nan() {
            return Err(self.bad("NaN", "not a number"));
        }
        if !x.is_finite() {
            return Err(self.bad(&fmt_num(x), "not a finite number"));
        }
        if !range.contains(x) {
            return Err(self.bad(&fmt_num(x), "out of range"));
        }
        Ok(())
    }

    /// The allowed values, as error messages and `--help` state them.
    pub fn allowed(&self) -> String {
        match self.range {
            Some(r) => r.describe(self.key, self.unit),
            None => "traditional or improved".into(),
        }
    }

    /// `gap c (µm)`.
    pub fn axis_label(&self) -> String {
        if self.unit.is_empty() {
            self.axis.to_string()
        } else {
            format!("{} ({})", self.axis, self.unit)
        }
    }

    fn bad(&self, value: &str, reason: &str) -> ParamError {
        ParamError::OutOfRange {
            key: self.key.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
            allowed: self.allowed(),
        }
    }
}

/// A real field that is always present.
macro_rules! real {
    ($section:ident . $field:ident) => {
        Access::Real {
            get: |p| Some(p.$section.$field),
            set: |p, v| {
                p.$section.$field = v;
                Ok(())
            },
        }
    };
}

/// A field of `[bearing.material]`.
macro_rules! material {
    ($field:ident) => {
        Access::Real {
            get: |p| p.bearing.material.as_ref().map(|m: &Material| m.$field),
            set: |p, v| match p.bearing.material.as_mut() {
                Some(m) => {
                    m.$field = v;
                    Ok(())
                }
                None => Err(Absent),
            },
        }
    };
}

use Section::{Bearing, Operating, Rotor, Solver};

/// Every parameter, in file order.
pub static PARAMS: &[Param] = &[
    // ---- [operating]
    Param::new("speed_rpm", Operating, "rpm", real!(operating.speed_rpm))
        .range(0.0, 1.0e5)
        .doc(
            "shaft speed n",
            "from standstill to the fastest ball-bearing spindles (machine-tool and \
             turbocharger ball bearings run to ~1e5 rpm)",
        )
        .axis("speed n")
        .sweep("speed")
        .panel(0, "speed", 10.0, 100.0),
    Param::new(
        "radial_load_n",
        Operating,
        "N",
        real!(operating.radial_load_n),
    )
    .range(0.0, 1.0e6)
    .doc(
        "constant radial load W, acting in -y",
        "up to the static load rating of the largest deep-groove ball bearings \
             (~1 MN at 1 m bore)",
    )
    .axis("radial load W")
    .sweep("load")
    .panel(5, "load", 0.5, 5.0),
    Param::new(
        "model",
        Operating,
        "",
        Access::Model {
            get: |p| p.operating.model,
            set: |p, m| p.operating.model = m,
        },
    )
    .doc(
        "contact model: improved (eqs. 18-23) or traditional (collinear)",
        "the two models the paper compares",
    )
    .axis("contact model")
    .panel(6, "model", 0.0, 0.0),
    // ---- [rotor]
    Param::new("mass_kg", Rotor, "kg", real!(rotor.mass_kg))
        .range(1.0e-3, 1.0e4)
        .doc(
            "rotor mass m carried by the bearing",
            "a gram (lighter rotors make the contact mode too fast for an explicit \
             solver: millions of steps per second of rotor time) to 10 t per bearing",
        )
        .axis("rotor mass m")
        .sweep("mass")
        .panel(3, "mass", 0.05, 0.5),
    Param::new(
        "damping_ns_per_m",
        Rotor,
        "N s/m",
        real!(rotor.damping_ns_per_m),
    )
    .range(0.0, 1.0e6)
    .doc(
        "viscous damping c_x = c_y (eq. 4)",
        "from none to squeeze-film dampers, the most strongly damped bearing \
             supports (1e4-1e5 N s/m in aero engines), with ten times margin",
    )
    .axis("damping c")
    .sweep("damping")
    .panel(4, "damping", 10.0, 100.0),
    Param::new(
        "stiffness_n_per_m",
        Rotor,
        "N/m",
        real!(rotor.stiffness_n_per_m),
    )
    .range(0.0, 1.0e10)
    .doc(
        "support stiffness k_x = k_y (eq. 5)",
        "from none (the paper's model) to rigid machine-tool housings (~1e9 N/m), \
             with ten times margin",
    )
    .axis("support stiffness k")
    .sweep("stiffness"),
    Param::new("eccentricity_um", Rotor, "µm", real!(rotor.eccentricity_um))
        .range(0.0, 1.0e4)
        .doc(
            "mass eccentricity e of the unbalance (eq. 6)",
            "up to the coarsest balance grade of ISO 21940-11, G 4000 (e ω = 4 m/s: \
             10 mm at 4000 rpm)",
        )
        .axis("eccentricity e")
        .sweep("eccentricity")
        .panel(2, "eccentr.", 0.5, 5.0),
    // ---- [bearing]
    Param::new(
        "balls",
        Bearing,
        "",
        Access::Count {
            get: |p| p.bearing.balls,
            set: |p, n| p.bearing.balls = n,
        },
    )
    .range(3.0, 64.0)
    .doc(
        "number of balls N",
        "three balls locate a ring; thin-section and large bearings have up to ~60",
    )
    .axis("balls N"),
    Param::new(
        "pitch_diameter_mm",
        Bearing,
        "mm",
        real!(bearing.pitch_diameter_mm),
    )
    .range(1.0, 1.0e4)
    .doc(
        "pitch diameter D_p",
        "from miniature bearings (1 mm bore, ~2 mm pitch) to ball slewing rings \
             of several metres",
    )
    .axis("pitch diameter D_p"),
    Param::new(
        "ball_diameter_mm",
        Bearing,
        "mm",
        real!(bearing.ball_diameter_mm),
    )
    .range(0.1, 300.0)
    .doc(
        "ball diameter D_b; the balls must fit on the pitch circle",
        "from the smallest bearing balls (0.1-0.3 mm) to the largest (~200 mm)",
    )
    .axis("ball diameter D_b"),
    Param::new("gap_um", Bearing, "µm", real!(bearing.gap_um))
        .range(0.0, 1.0e3)
        .doc(
            "diametral gap c: c/2 on every ball of the centred rotor (eq. 17)",
            "from none to the loosest standard clearance, ISO 5753-1 group C5, which \
             stays below ~1 mm even for the largest bores",
        )
        .axis("gap c")
        .sweep("gap")
        .panel(1, "gap", 0.5, 5.0),
    Param::new(
        "hertz_constant",
        Bearing,
        "N/m^1.5",
        Access::Real {
            get: |p| p.bearing.hertz_constant,
            set: |p, v| {
                p.bearing.hertz_constant = Some(v);
                p.bearing.material = None;
                Ok(())
            },
        },
    )
    .range(1.0e8, 1.0e11)
    .doc(
        "Hertz constant C_b (eq. 9), or give [bearing.material] instead",
        "eqs. 10-12 give ~1e8 for all-plastic bearings (acetal, E = 3 GPa), 2e9 for \
         steel miniature bearings (0.35 mm balls), 4e10 for 100 mm steel balls and \
         9e10 for large ceramic ones in tight grooves",
    )
    .axis("Hertz constant C_b")
    .sweep("hertz"),
    // ---- [bearing.material]
    Param::new(
        "youngs_modulus_gpa",
        Section::Material,
        "GPa",
        material!(youngs_modulus_gpa),
    )
    .range(1.0, 1.0e3)
    .doc(
        "Young's modulus E of balls and races (eqs. 11-12)",
        "from plastic bearings (acetal, ~3 GPa) to tungsten carbide (~650 GPa)",
    )
    .axis("Young's modulus E"),
    Param::new(
        "poisson_ratio",
        Section::Material,
        "",
        material!(poisson_ratio),
    )
    .range(0.0, 0.49)
    .doc(
        "Poisson's ratio ν of balls and races",
        "bearing materials lie between 0.2 (ceramics) and 0.45 (polymers); 0.5, \
             incompressible, is excluded",
    )
    .axis("Poisson's ratio ν"),
    Param::new(
        "inner_groove_curvature",
        Section::Material,
        "",
        material!(inner_groove_curvature),
    )
    .range(0.505, 0.6)
    .doc(
        "inner groove radius over ball diameter f_i",
        "real ball bearings have f between 0.505 and 0.6; f = 0.5 (a conforming \
         groove) has an infinite contact ellipse",
    )
    .axis("inner groove curvature f_i"),
    Param::new(
        "outer_groove_curvature",
        Section::Material,
        "",
        material!(outer_groove_curvature),
    )
    .range(0.505, 0.6)
    .doc(
        "outer groove radius over ball diameter f_o",
        "as the inner groove",
    )
    .axis("outer groove curvature f_o"),
    // ---- [solver]
    Param::new("rel_tol", Solver, "", real!(solver.rel_tol))
        .range(1.0e-13, 1.0e-2)
        .doc(
            "relative tolerance of the Dormand-Prince step control",
            "numerical: below 1e-13 round-off (f64, 2e-16) stalls the step control; \
             above 1e-2 the spectrum's lines are not resolved",
        )
        .axis("relative tolerance"),
    Param::new("abs_tol_nm", Solver, "nm", real!(solver.abs_tol_nm))
        .range(1.0e-9, 1.0e3)
        .doc(
            "absolute tolerance on the displacements",
            "numerical: 1e-9 nm is round-off on micrometre motions; 1 µm is a tenth \
             of the paper's gap",
        )
        .axis("absolute tolerance"),
];

/// The entry of `key`.
pub fn param(key: &str) -> Option<&'static Param> {
    PARAMS.iter().find(|p| p.key == key)
}

/// The flat keys, in file order.
pub fn keys() -> Vec<&'static str> {
    PARAMS.iter().map(|p| p.key).collect()
}

/// The parameters `bearing sweep` accepts, in file order.
pub fn sweepable() -> impl Iterator<Item = &'static Param> {
    PARAMS.iter().filter(|p| p.sweep.is_some())
}

/// The parameters of the dashboard's panel, in panel order.
pub fn panel_params() -> Vec<&'static Param> {
    let mut v: Vec<&'static Param> = PARAMS.iter().filter(|p| p.panel.is_some()).collect();
    v.sort_by_key(|p| p.panel.map(|f| f.row));
    v
}

/// Index of `key` in [`PARAMS`], at compile time (panics in const evaluation if
/// the key is not in the table, so a typo cannot build).
pub const fn index_of(key: &str) -> usize {
    let mut i = 0;
    while i < PARAMS.len() {
        if const_str_eq(PARAMS[i].key, key) {
            return i;
        }
        i += 1;
    }
    panic!("no such key in the parameter table")
}

const fn const_str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The key list of `bearing --help`: one line per key with its unit, range and doc,
/// grouped by section.
pub fn key_list_text() -> String {
    let mut s = String::new();
    let mut section = None;
    for p in PARAMS {
        if section != Some(p.section) {
            section = Some(p.section);
            let _ = writeln!(s, "  [{}]", p.section.name());
        }
        let _ = writeln!(s, "    {:<23} {}", p.key, p.doc);
        let _ = writeln!(s, "    {:<23} {}", "", p.allowed());
    }
    s.trim_end().to_string()
}

/// A number for a message: plain when it is short, scientific when it is huge or
/// tiny (1e308, not 309 digits).
pub fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1.0e-3..1.0e6).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Most characters of a user's text echoed in a message.
pub const ECHO_CHARS: usize = 40;

/// A user's text for a message: in backticks, control characters escaped, cut to
/// [`ECHO_CHARS`] with "…" (a 50 MB value must not flood the terminal).
pub fn echo(text: &str) -> String {
    if text.is_empty() {
        return "nothing".into();
    }
    format!("`{}`", clip(text))
}

/// `text` with control characters escaped, cut to [`ECHO_CHARS`] characters.
pub fn clip(text: &str) -> String {
    let mut out = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == ECHO_CHARS {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

/// A finite decimal number as `--set` and the dashboard take it: `20`, `-1`,
/// `1.5e-6`, `1_000`. The reason when it is not one.
fn parse_number(text: &str) -> Result<f64, &'static str> {
    let t = text.trim();
    if t.is_empty() {
        return Err("not a number");
    }
    // TOML's digit separators, accepted where they sit between digits.
    let bytes = t.as_bytes();
    let separators_ok = bytes.iter().enumerate().all(|(i, &b)| {
        b != b'_'
            || (i > 0
                && i + 1 < bytes.len()
                && bytes[i - 1].is_ascii_digit()
                && bytes[i + 1].is_ascii_digit())
    });
    let plain = t.replace('_', "");
    // Rust's parser also takes `inf` and `nan`: a parameter is never either.
    let looks_numeric = plain
        .bytes()
        .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-'));
    match plain.parse::<f64>() {
        Ok(x) if separators_ok && looks_numeric && x.is_finite() => Ok(x),
        Ok(_) if separators_ok && looks_numeric => Err("not a finite number"),
        _ if t.contains(',') => Err("not a number (the decimal separator is `.`)"),
        _ => Err("not a number"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_parse_like_a_user_writes_them() {
        assert_eq!(parse_number("20"), Ok(20.0));
        assert_eq!(parse_number(" -1.5e-6 "), Ok(-1.5e-6));
        assert_eq!(parse_number("1_000"), Ok(1000.0));
        assert_eq!(parse_number("1e400"), Err("not a finite number"));
        for bad in [
            "",
            "abc",
            "NaN",
            "nan",
            "inf",
            "-infinity",
            "1__0",
            "_1",
            "0x10",
        ] {
            assert!(parse_number(bad).is_err(), "{bad}");
        }
        assert!(parse_number("0,6").unwrap_err().contains("separator"));
    }

    #[test]
    fn huge_and_tiny_numbers_print_short() {
        assert_eq!(fmt_num(1e308), "1e308");
        assert_eq!(fmt_num(1e-300), "1e-300");
        assert_eq!(fmt_num(0.001), "0.001");
        assert_eq!(fmt_num(600000.0), "600000");
        assert_eq!(fmt_num(13.34e9), "1.334e10");
        assert_eq!(fmt_num(-3.0), "-3");
        assert_eq!(fmt_num(0.0), "0");
    }

    #[test]
    fn echoes_are_cut_and_escaped() {
        let long = "x".repeat(1000);
        let e = echo(&long);
        assert_eq!(e.chars().count(), ECHO_CHARS + 3, "{e}");
        assert!(e.ends_with("…`"));
        assert_eq!(echo("a\nb"), "`a\\nb`");
        assert_eq!(echo(""), "nothing");
    }

    #[test]
    fn every_key_is_once_and_fully_described() {
        for (i, p) in PARAMS.iter().enumerate() {
            assert_eq!(index_of(p.key), i, "{} twice", p.key);
            assert!(!p.doc.is_empty() && !p.source.is_empty(), "{}", p.key);
            if let Some(r) = p.range {
                assert!(r.min < r.max && r.min.is_finite() && r.max.is_finite());
            }
            if p.sweep.is_some() || p.panel.is_some_and(|f| f.fine > 0.0) {
                assert!(p.is_numeric(), "{} is swept or stepped", p.key);
            }
        }
        let mut rows: Vec<u8> = panel_params()
            .iter()
            .map(|p| p.panel.unwrap().row)
            .collect();
        rows.dedup();
        assert_eq!(rows, (0..rows.len() as u8).collect::<Vec<_>>());
    }

    #[test]
    fn typed_get_and_set_reach_their_field() {
        // Each numeric key: a distinct value in range written, then read back from
        // the named field (not through the table), so a getter or setter wired to
        // the wrong field fails here.
        let mut p = Params::paper();
        p.bearing.hertz_constant = None;
        p.bearing.material = Some(Material {
            youngs_modulus_gpa: 200.0,
            poisson_ratio: 0.3,
            inner_groove_curvature: 0.52,
            outer_groove_curvature: 0.53,
        });
        for q in PARAMS
            .iter()
            .filter(|q| q.is_numeric() && q.key != "hertz_constant")
        {
            let r = q.range.unwrap();
            let v = if q.key == "balls" {
                9.0
            } else {
                r.min + 0.37 * (r.max - r.min)
            };
            q.set(&mut p, Value::Real(v)).unwrap();
            assert_eq!(q.real(&p), Some(v), "{}", q.key);
        }
        let m = p.bearing.material.clone().unwrap();
        let fields = [
            ("speed_rpm", p.operating.speed_rpm),
            ("radial_load_n", p.operating.radial_load_n),
            ("mass_kg", p.rotor.mass_kg),
            ("damping_ns_per_m", p.rotor.damping_ns_per_m),
            ("stiffness_n_per_m", p.rotor.stiffness_n_per_m),
            ("eccentricity_um", p.rotor.eccentricity_um),
            ("balls", f64::from(p.bearing.balls)),
            ("pitch_diameter_mm", p.bearing.pitch_diameter_mm),
            ("ball_diameter_mm", p.bearing.ball_diameter_mm),
            ("gap_um", p.bearing.gap_um),
            ("youngs_modulus_gpa", m.youngs_modulus_gpa),
            ("poisson_ratio", m.poisson_ratio),
            ("inner_groove_curvature", m.inner_groove_curvature),
            ("outer_groove_curvature", m.outer_groove_curvature),
            ("rel_tol", p.solver.rel_tol),
            ("abs_tol_nm", p.solver.abs_tol_nm),
        ];
        for (key, got) in fields {
            let r = param(key).unwrap().range.unwrap();
            let want = if key == "balls" {
                9.0
            } else {
                r.min + 0.37 * (r.max - r.min)
            };
            assert_eq!(got, want, "{key}");
        }
        // C_b switches the source; the model is a choice.
        let hz = param("hertz_constant").unwrap();
        hz.set(&mut p, Value::Real(2e9)).unwrap();
        assert_eq!(
            (p.bearing.hertz_constant, p.bearing.material.is_none()),
            (Some(2e9), true)
        );
        assert!(matches!(
            param("poisson_ratio")
                .unwrap()
                .set(&mut p, Value::Real(0.3)),
            Err(ParamError::NoMaterial(_))
        ));
        let model = param("model").unwrap();
        model
            .set(&mut p, Value::Model(ContactModel::Traditional))
            .unwrap();
        assert_eq!(p.operating.model, ContactModel::Traditional);
        assert!(model.set(&mut p, Value::Real(1.0)).is_err());
    }
}
