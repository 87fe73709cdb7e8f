//! One parameter of the table: its section, unit, range, documentation, sweep name
//! and typed access to its field of [`Params`]. The entries
//! themselves are in `keys.rs`; the lookups over them in [`super::table`].

use super::text::{echo, fmt_num, parse_number};
use super::{ParamError, Params};

/// The file section that holds a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// `[operating]`.
    Operating,
    /// `[rotor]`.
    Rotor,
    /// `[bearing]`.
    Bearing,
    /// `[bearing.material]`, present only when C_b is computed from it.
    Material,
    /// `[solver]`.
    Solver,
    /// `[defect]`, optional: a localized spall (beyond the paper).
    Defect,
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
            Section::Defect => "defect",
        }
    }
}

/// A typed parameter value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A real number, in the key's unit.
    Real(f64),
    /// A whole number (`balls`).
    Count(u32),
    /// One of a key's named options (`improved`, `radial`).
    Choice(&'static str),
}

/// Typed access to one field of [`Params`]. `None` from a getter (and
/// `Err(Absent)` from a setter) means the field's section is absent from this set:
/// the material keys when C_b is given directly, `hertz_constant` when it comes
/// from the material.
#[derive(Clone, Copy)]
pub enum Access {
    /// A real number, `None` where the section is absent.
    Real {
        /// Reads the field (`None` where its section is absent).
        get: fn(&Params) -> Option<f64>,
        /// Writes the field (`Err(Absent)` where its section is absent).
        set: fn(&mut Params, f64) -> Result<(), Absent>,
    },
    /// A whole number.
    Count {
        /// Reads the field.
        get: fn(&Params) -> u32,
        /// Writes the field.
        set: fn(&mut Params, u32),
    },
    /// One of `options`, by name (the contact model, the readings).
    Choice {
        /// The names allowed.
        options: &'static [&'static str],
        /// Reads the field, as one of `options`.
        get: fn(&Params) -> &'static str,
        /// Writes the field from one of `options`.
        set: fn(&mut Params, &'static str),
    },
}

/// The section a setter would write is not in this parameter set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Absent;

/// A closed interval. (Physical bounds are never zero where zero is meaningless:
/// the least pitch diameter is a millimetre, not "> 0".)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The least value allowed.
    pub min: f64,
    /// The largest value allowed.
    pub max: f64,
}

impl Range {
    /// Whether `x` lies in the interval (bounds included).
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

/// One parameter: everything the program knows about a key.
#[derive(Clone, Copy)]
pub struct Param {
    /// The flat key, as in the file and in an override (`gap_um`).
    pub key: &'static str,
    /// The file section that holds it.
    pub section: Section,
    /// Display unit of the values (`µm`); empty for counts and ratios.
    pub unit: &'static str,
    /// Allowed values (`None`: a choice, see [`Access::Choice`]).
    pub range: Option<Range>,
    /// What it is, one line.
    pub doc: &'static str,
    /// Where the range comes from.
    pub source: &'static str,
    /// Quantity and symbol for axis labels (`gap c`); the unit is appended.
    pub axis: &'static str,
    /// Short name for `bearing sweep NAME`, if the key can be swept.
    pub sweep: Option<&'static str>,
    /// How to read and write its field of [`Params`].
    pub access: Access,
}

impl std::fmt::Debug for Param {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Param").field("key", &self.key).finish()
    }
}

impl Param {
    pub(super) const fn new(
        key: &'static str,
        section: Section,
        unit: &'static str,
        access: Access,
    ) -> Self {
        Param {
            key,
            section,
            unit,
            range: None,
            doc: "",
            source: "",
            axis: key,
            sweep: None,
            access,
        }
    }
    pub(super) const fn range(mut self, min: f64, max: f64) -> Self {
        self.range = Some(Range { min, max });
        self
    }
    pub(super) const fn doc(mut self, doc: &'static str, source: &'static str) -> Self {
        self.doc = doc;
        self.source = source;
        self
    }
    pub(super) const fn axis(mut self, axis: &'static str) -> Self {
        self.axis = axis;
        self
    }
    pub(super) const fn sweep(mut self, name: &'static str) -> Self {
        self.sweep = Some(name);
        self
    }

    /// The value in `p` (`None` if its section is absent).
    pub fn get(&self, p: &Params) -> Option<Value> {
        match self.access {
            Access::Real { get, .. } => get(p).map(Value::Real),
            Access::Count { get, .. } => Some(Value::Count(get(p))),
            Access::Choice { get, .. } => Some(Value::Choice(get(p))),
        }
    }

    /// A numeric value as f64 (counts too); `None` for a choice or an absent key.
    pub fn real(&self, p: &Params) -> Option<f64> {
        match self.get(p)? {
            Value::Real(x) => Some(x),
            Value::Count(n) => Some(f64::from(n)),
            Value::Choice(_) => None,
        }
    }

    /// Whether the key takes a number (a sweep or a dashboard step can move it).
    pub fn is_numeric(&self) -> bool {
        !matches!(self.access, Access::Choice { .. })
    }

    /// Write `v` into `p` without validating (see [`Params::validate`]). A whole
    /// real is accepted for a count; any other kind mismatch is refused.
    /// Setting `hertz_constant` on a set whose C_b comes from the material switches
    /// the source to the given C_b.
    /// # Errors
    ///
    /// A value of another kind ([`ParamError`]), or a key whose section is absent
    /// from `p` ([`ParamError::NoMaterial`]).
    ///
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
            (Access::Choice { set, options, .. }, Value::Choice(name)) => {
                match options.iter().find(|o| **o == name) {
                    Some(o) => {
                        set(p, o);
                        Ok(())
                    }
                    None => Err(self.bad(name, "not one of the allowed names")),
                }
            }
            (_, v) => Err(self.bad(&format!("{v:?}"), "of the wrong kind")),
        }
    }

    /// Read an override's value written for this key: a number (`20`, `1.5e-6`) or a
    /// model name. Plain messages for what is not one, naming the allowed values.
    /// # Errors
    ///
    /// Text that is not a number (a whole one for a count) or not one of the
    /// key's names ([`ParamError`]).
    ///
    pub fn parse(&self, text: &str) -> Result<Value, ParamError> {
        let shown = echo(text);
        match self.access {
            Access::Choice { options, .. } => {
                let unquoted = text.trim().trim_matches('"');
                options
                    .iter()
                    .find(|o| **o == unquoted)
                    .map(|o| Value::Choice(o))
                    .ok_or_else(|| self.bad(&shown, "not one of the allowed names"))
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
    /// # Errors
    ///
    /// A value out of the key's range ([`ParamError`]).
    ///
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

    /// The allowed values, as error messages and help texts state them.
    pub fn allowed(&self) -> String {
        match self.range {
            Some(r) => r.describe(self.key, self.unit),
            None => match self.access {
                Access::Choice { options, .. } => options.join(" or "),
                _ => String::new(),
            },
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
