//! The search space: every free dimension maps the unit interval onto its values, so
//! the search works in the unit cube `[0, 1]^d`.
//!
//! - `KEY=LO..HI`: `v = LO + u (HI - LO)`;
//! - `KEY=log:LO..HI` (LO > 0): `v = LO (HI / LO)^u`;
//! - `KEY=a|b|c`: choice `floor(u n)` of the `n` values (the last for `u = 1`);
//! - a reading `regime=strict|visual` (the field `reading`) is a choice too, and
//!   `regime=visual` a fixed reading.
//!
//! Integer parameters (`balls`) take the value rounded to the nearest integer.

use crate::claims::{ClaimSet, ClaimsError, Profile, Readings};
use bearing_core::config::table::{self, Access, Value as ParamValue};
use bearing_core::config::{ParamError, Params};
use bearing_core::naming::{Fields, Naming};
use serde::Serialize;
use std::collections::BTreeMap;

/// How one free parameter's unit interval maps to its values.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "scale", rename_all = "lowercase")]
pub enum Scale {
    /// `lo + u (hi - lo)`.
    Linear {
        /// The value at u = 0, in the key's units.
        lo: f64,
        /// The value at u = 1, in the key's units.
        hi: f64,
    },
    /// `lo (hi / lo)^u`.
    Log {
        /// The value at u = 0, in the key's units (> 0).
        lo: f64,
        /// The value at u = 1, in the key's units.
        hi: f64,
    },
    /// One of `values`, the unit interval cut into as many equal parts.
    Choice {
        /// The choices, as given.
        values: Vec<String>,
    },
}

/// One free dimension: a parameter key or a reading, and its scale.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Dim {
    /// A parameter key (`damping_ns_per_m`) or `reading:regime`.
    pub key: String,
    /// How its unit interval maps to its values.
    #[serde(flatten)]
    pub scale: Scale,
}

/// A value of one dimension at a point.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number: a parameter's value in its key's units.
    Number(f64),
    /// A choice: a parameter's text value or a reading.
    Text(String),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Number(v) => write!(f, "{v:?}"),
            Value::Text(s) => f.write_str(s),
        }
    }
}

/// Prefix of the dimension keys that are readings, not parameters.
pub(crate) const READING_PREFIX: &str = "reading:";

/// Bad search input: which field (`free`, `reading`), what was given, why.
/// [`SpaceError::render`] names the fields otherwise.
#[derive(Debug)]
pub enum SpaceError {
    /// No free parameter.
    Empty,
    /// A free parameter that cannot be searched.
    Free {
        /// The text given, cut short.
        given: String,
        /// Why.
        reason: String,
    },
    /// A reading that is not `NAME=VALUE` or `NAME=a|b`.
    Reading {
        /// The text given, cut short.
        given: String,
        /// Why.
        reason: String,
    },
    /// A reading the claims do not take.
    ReadingValue {
        /// The text given, cut short.
        given: String,
        /// Why.
        error: Box<ClaimsError>,
    },
}

impl SpaceError {
    /// The message, naming the fields through `n`.
    pub fn render(&self, n: &dyn Naming) -> String {
        match self {
            SpaceError::Empty => format!(
                "{}: no free parameter given (e.g. {})",
                n.field("free"),
                n.setting("free", "damping_ns_per_m=100..400")
            ),
            SpaceError::Free { given, reason } => {
                format!("{} `{given}`: {reason}", n.field("free"))
            }
            SpaceError::Reading { given, reason } => {
                format!("{} `{given}`: {reason}", n.field("reading"))
            }
            SpaceError::ReadingValue { given, error } => {
                format!("{} `{given}`: {}", n.field("reading"), error.render(n))
            }
        }
    }
}

impl std::fmt::Display for SpaceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&Fields))
    }
}

impl std::error::Error for SpaceError {}

fn free_err(given: &str, reason: impl Into<String>) -> SpaceError {
    SpaceError::Free {
        given: crate::claims::report::shorten(given),
        reason: reason.into(),
    }
}

impl Dim {
    /// Parse `KEY=LO..HI`, `KEY=log:LO..HI` or `KEY=a|b|c`.
    /// # Errors
    ///
    /// Text of none of these forms, bounds that are not finite numbers with
    /// `LO < HI` (LO > 0 for `log:`), or fewer than two non-empty choices
    /// ([`SpaceError::Free`]).
    ///
    pub fn parse(given: &str) -> Result<Dim, SpaceError> {
        let (key, spec) = given
            .split_once('=')
            .ok_or_else(|| free_err(given, "expected KEY=LO..HI, KEY=log:LO..HI or KEY=a|b"))?;
        let (key, spec) = (key.trim().to_string(), spec.trim());
        if spec.contains('|') {
            let values: Vec<String> = spec.split('|').map(|v| v.trim().to_string()).collect();
            if values.iter().any(String::is_empty) || values.len() < 2 {
                return Err(free_err(
                    given,
                    "a choice needs two or more non-empty values",
                ));
            }
            return Ok(Dim {
                key,
                scale: Scale::Choice { values },
            });
        }
        let (log, range) = match spec.strip_prefix("log:") {
            Some(r) => (true, r),
            None => (false, spec),
        };
        let (lo, hi) = range
            .split_once("..")
            .ok_or_else(|| free_err(given, "expected LO..HI, e.g. 100..400"))?;
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| free_err(given, format!("`{}` is not a finite number", s.trim())))
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        if lo >= hi {
            return Err(free_err(
                given,
                format!("LO = {lo} must be below HI = {hi}"),
            ));
        }
        if log && lo <= 0.0 {
            return Err(free_err(
                given,
                format!("a log range needs LO > 0, got {lo}"),
            ));
        }
        let scale = if log {
            Scale::Log { lo, hi }
        } else {
            Scale::Linear { lo, hi }
        };
        Ok(Dim { key, scale })
    }

    /// The value at `u` in `[0, 1]`.
    pub fn value(&self, u: f64) -> Value {
        let u = u.clamp(0.0, 1.0);
        match &self.scale {
            Scale::Linear { lo, hi } => Value::Number(lo + u * (hi - lo)),
            Scale::Log { lo, hi } => Value::Number(lo * (hi / lo).powf(u)),
            Scale::Choice { values } => {
                let i = ((u * values.len() as f64) as usize).min(values.len() - 1);
                Value::Text(values[i].clone())
            }
        }
    }

    /// The reading's name when this dimension is a reading.
    pub fn reading(&self) -> Option<&str> {
        self.key.strip_prefix(READING_PREFIX)
    }
}

/// The free dimensions and the fixed readings of a search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Space {
    /// The free dimensions, parameters first, then the readings with several choices.
    pub dims: Vec<Dim>,
    /// `reading` values with one choice, as given.
    pub fixed_readings: Vec<String>,
}

impl Space {
    /// Parse `free` items and `reading` items, and check each against the base
    /// parameter set and the claims' runs.
    /// # Errors
    ///
    /// No free parameter, a key given twice or that is not a parameter the claims'
    /// runs can vary, or a reading that is malformed or that the claims do not take
    /// ([`SpaceError`]).
    ///
    pub fn parse(
        free: &[String],
        readings: &[String],
        base: &Params,
        set: &ClaimSet,
    ) -> Result<Space, SpaceError> {
        let mut dims = vec![];
        for f in free.iter().filter(|f| !f.trim().is_empty()) {
            let d = Dim::parse(f)?;
            check_key(&d, f, base, set)?;
            if dims.iter().any(|o: &Dim| o.key == d.key) {
                return Err(free_err(f, format!("`{}` is free twice", d.key)));
            }
            dims.push(d);
        }
        if dims.is_empty() {
            return Err(SpaceError::Empty);
        }
        let mut fixed_readings = vec![];
        for r in readings {
            let bad = |reason: String| SpaceError::Reading {
                given: crate::claims::report::shorten(r),
                reason,
            };
            let (name, values) = r
                .split_once('=')
                .ok_or_else(|| bad("expected NAME=VALUE or NAME=a|b".into()))?;
            for v in values.split('|') {
                Readings::default()
                    .set(&format!("{}={}", name.trim(), v.trim()))
                    .map_err(|error| SpaceError::ReadingValue {
                        given: crate::claims::report::shorten(r),
                        error: Box::new(error),
                    })?;
            }
            if values.contains('|') {
                let values = values.split('|').map(|v| v.trim().to_string()).collect();
                dims.push(Dim {
                    key: format!("{READING_PREFIX}{}", name.trim()),
                    scale: Scale::Choice { values },
                });
            } else {
                fixed_readings.push(r.trim().to_string());
            }
        }
        Ok(Space {
            dims,
            fixed_readings,
        })
    }

    /// The parameter set and readings at the unit-cube point `u`.
    /// # Errors
    ///
    /// A value the parameter table refuses for its key ([`ParamError`]).
    ///
    pub fn at(&self, base: &Params, u: &[f64]) -> Result<(Params, Readings), ParamError> {
        let mut params = base.clone();
        let mut readings = Readings::default();
        for r in &self.fixed_readings {
            readings.set(r).expect("checked when parsed");
        }
        for (d, &x) in self.dims.iter().zip(u) {
            let v = d.value(x);
            match d.reading() {
                Some(name) => readings
                    .set(&format!("{name}={v}"))
                    .expect("checked when parsed"),
                None => params = set_param(&params, &d.key, &v)?,
            }
        }
        Ok((params, readings))
    }

    /// The values at `u`, one per dimension.
    pub fn values(&self, u: &[f64]) -> Vec<Value> {
        self.dims.iter().zip(u).map(|(d, &x)| d.value(x)).collect()
    }
}

/// Set one parameter from a search value, typed: integer parameters (`balls`)
/// take the number rounded; a choice is read by the parameter table.
pub(crate) fn set_param(params: &Params, key: &str, value: &Value) -> Result<Params, ParamError> {
    let param = table::param(key).ok_or_else(|| ParamError::UnknownKey {
        key: table::echo(key),
        known: table::keys().join(", "),
    })?;
    let typed = match value {
        Value::Text(s) => param.parse(s)?,
        Value::Number(v) => match param.access {
            Access::Count { .. } => ParamValue::Real(v.round()),
            _ => ParamValue::Real(*v),
        },
    };
    params.with(key, typed)
}

/// A free key must be a parameter that the runs do not all set, and its ends (or
/// every choice) must make a valid parameter set.
fn check_key(d: &Dim, given: &str, base: &Params, set: &ClaimSet) -> Result<(), SpaceError> {
    if d.key.starts_with(READING_PREFIX) || !Params::keys().contains(&d.key.as_str()) {
        return Err(free_err(
            given,
            format!(
                "`{}` is not a parameter; known: {}",
                d.key,
                Params::keys().join(", ")
            ),
        ));
    }
    let overrides = overridden_keys(set);
    let runs = set.runs_needed();
    if overrides
        .get(&d.key)
        .is_some_and(|by| by.len() == runs.len())
    {
        return Err(free_err(
            given,
            format!(
                "`{}` is set by every claims run ({}), so freeing it changes nothing",
                d.key,
                runs.join(", ")
            ),
        ));
    }
    let probes: Vec<Value> = match &d.scale {
        Scale::Choice { values } => values.iter().map(|v| Value::Text(v.clone())).collect(),
        _ => vec![d.value(0.0), d.value(0.5), d.value(1.0)],
    };
    for v in probes {
        set_param(base, &d.key, &v)
            .map_err(|e| free_err(given, format!("at {} = {v}: {e}", d.key)))?;
    }
    Ok(())
}

/// For each parameter key some claims run sets itself, the runs that set it.
pub(crate) fn overridden_keys(set: &ClaimSet) -> BTreeMap<String, Vec<String>> {
    let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for run in set.runs_needed() {
        let spec = set
            .run_spec(&run, Profile::Quick)
            .expect("checked when the claims were read");
        for key in spec.overridden_keys() {
            out.entry(key).or_default().push(run.clone());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dimensions_map_the_unit_interval() {
        let lin = Dim::parse("gap_um=10..20").unwrap();
        assert_eq!(lin.value(0.25), Value::Number(12.5));
        let log = Dim::parse("damping_ns_per_m=log:10..1000").unwrap();
        let Value::Number(mid) = log.value(0.5) else {
            panic!()
        };
        assert!((mid - 100.0).abs() < 1e-9, "geometric middle: {mid}");
        let c = Dim::parse("model=improved|traditional").unwrap();
        assert_eq!(c.value(0.49), Value::Text("improved".into()));
        assert_eq!(c.value(0.5), Value::Text("traditional".into()));
        assert_eq!(c.value(1.0), Value::Text("traditional".into()));
    }

    #[test]
    fn bad_dimensions_name_the_problem() {
        for (given, needle) in [
            ("gap_um", "KEY=LO..HI"),
            ("gap_um=20..10", "below HI"),
            ("gap_um=5..5", "below HI"),
            ("gap_um=a..10", "`a`"),
            ("gap_um=log:0..10", "LO > 0"),
            ("model=improved|", "non-empty"),
        ] {
            let e = Dim::parse(given).unwrap_err().to_string();
            assert!(e.contains(needle), "{given}: {e}");
        }
    }

    #[test]
    fn the_untried_readings_can_be_freed_like_gap_reading() {
        use bearing_core::config::{AngleReading, TraditionalClearance};
        let set = ClaimSet::embedded();
        let base = Params::paper();
        let free = [
            "angle_reading=atan2|atan".to_string(),
            "traditional_clearance=half|full".to_string(),
            "gap_reading=diametral|radial".to_string(),
        ];
        let space = Space::parse(&free, &[], &base, &set).unwrap();
        let (p, _) = space.at(&base, &[0.0, 0.0, 0.0]).unwrap();
        assert_eq!(p.bearing.angle_reading, AngleReading::Atan2);
        assert_eq!(p.bearing.traditional_clearance, TraditionalClearance::Half);
        let (p, _) = space.at(&base, &[0.9, 0.7, 0.2]).unwrap();
        assert_eq!(p.bearing.angle_reading, AngleReading::Atan);
        assert_eq!(p.bearing.traditional_clearance, TraditionalClearance::Full);
        let bad = Space::parse(&["angle_reading=atan2|tan".into()], &[], &base, &set);
        assert!(bad.unwrap_err().to_string().contains("tan"));
    }

    #[test]
    fn integer_parameters_are_rounded() {
        let p = set_param(&Params::paper(), "balls", &Value::Number(8.6)).unwrap();
        assert_eq!(p.bearing.balls, 9);
    }

    #[test]
    fn free_keys_are_checked_against_the_runs() {
        let set = ClaimSet::embedded();
        let base = Params::paper();
        let parse = |free: &str| Space::parse(&[free.to_string()], &[], &base, &set);
        assert!(parse("speed_rpm=100..200")
            .unwrap_err()
            .to_string()
            .contains("every claims run"));
        assert!(parse("gap_mm=1..2")
            .unwrap_err()
            .to_string()
            .contains("not a parameter"));
        assert!(parse("mass_kg=0..2")
            .unwrap_err()
            .to_string()
            .contains("mass_kg"));
        // Swept by one run, set for the others: allowed.
        assert!(parse("gap_um=5..20").is_ok());
        let overrides = overridden_keys(&set);
        assert_eq!(overrides["gap_um"], vec!["sweep-gap".to_string()]);
        assert!(overrides["model"].contains(&"compare-840".to_string()));
    }
}
