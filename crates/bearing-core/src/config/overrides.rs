//! `KEY=VALUE` overrides (the command line's `set`): parsed into typed values through the parameter
//! table, checked against each other, then applied together and validated once.
//!
//! Refused before anything is applied: text that is not `KEY=VALUE`, a control
//! character (a line break) anywhere in it, an unknown key, a value that is not of
//! the key's kind, the same key twice (also a `model` field beside `model=...`), and
//! `hertz_constant` beside a `[bearing.material]` key (C_b comes from one or the
//! other). Applying is then independent of order: each override writes its own
//! field, and [`Params::validate`] sees only the final set.

use super::table::{self, clip, Param, Section, Value};
use super::{Origin, OverrideFault, ParamError, Params};

/// One parsed override.
#[derive(Debug, Clone)]
pub struct Override {
    /// The parameter it sets.
    pub param: &'static Param,
    /// The value, typed.
    pub value: Value,
    /// How the user gave it, for messages (`gap_um=20`, the field `model`).
    pub origin: Origin,
}

/// A command's overrides, in the order given.
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    items: Vec<Override>,
}

impl Overrides {
    /// Parse assignments (`KEY=VALUE` each).
    ///
    /// # Errors
    ///
    /// The first assignment that cannot be read or applied ([`ParamError`]).
    pub fn parse<S: AsRef<str>>(sets: &[S]) -> Result<Overrides, ParamError> {
        let mut o = Overrides::default();
        for s in sets {
            o.push_assignment(s.as_ref())?;
        }
        Ok(o)
    }

    /// Parse assignments (`KEY=VALUE` each) that `origin` gave (a claims run), not
    /// the user.
    ///
    /// # Errors
    ///
    /// The first assignment that cannot be read or applied ([`ParamError`]).
    pub fn parse_from<S: AsRef<str>>(sets: &[S], origin: &Origin) -> Result<Overrides, ParamError> {
        let mut o = Overrides::default();
        for s in sets {
            let s = s.as_ref();
            let (key, value) = split_assignment(s)?;
            o.push(key, value, origin.clone())?;
        }
        Ok(o)
    }

    /// Add one `KEY=VALUE`.
    ///
    /// # Errors
    ///
    /// Text that is not `KEY=VALUE`, or a value that cannot be added ([`Overrides::push`]).
    pub(crate) fn push_assignment(&mut self, assignment: &str) -> Result<(), ParamError> {
        let (key, value) = split_assignment(assignment)?;
        self.push(key, value, Origin::Assignment(clip(assignment)))
    }

    /// Add `key` = `value` (the text as typed), given by `origin`.
    ///
    /// # Errors
    ///
    /// A control character, an unknown key, a value not of the key's kind, a key
    /// given twice, or `hertz_constant` beside a material key ([`ParamError`]).
    pub fn push(&mut self, key: &str, value: &str, origin: Origin) -> Result<(), ParamError> {
        if key.chars().chain(value.chars()).any(char::is_control) {
            return Err(ParamError::BadOverride {
                shown: table::echo(&format!("{key}={value}")),
                why: OverrideFault::ControlCharacterInPart,
            });
        }
        let param = table::param(key).ok_or_else(|| ParamError::UnknownKey {
            key: table::echo(key),
            known: table::keys().join(", "),
        })?;
        let value = param.parse(value)?;
        self.push_value(param, value, origin)
    }

    /// Add `param` = the typed `value`, given by `origin`.
    ///
    /// # Errors
    ///
    /// A key given twice, or `hertz_constant` beside a material key ([`ParamError`]).
    pub fn push_value(
        &mut self,
        param: &'static Param,
        value: Value,
        origin: Origin,
    ) -> Result<(), ParamError> {
        let key = param.key;
        if let Some(first) = self.get(key) {
            return Err(ParamError::Twice {
                key: key.to_string(),
                first: Box::new(first.origin.clone()),
                second: Box::new(origin),
            });
        }
        let is_material = |p: &Param| p.section == Section::Material;
        let sources_clash = |a: &Param, b: &Param| {
            (a.key == "hertz_constant" && is_material(b))
                || (b.key == "hertz_constant" && is_material(a))
        };
        if let Some(other) = self.items.iter().find(|o| sources_clash(o.param, param)) {
            return Err(ParamError::Contradiction {
                first: Box::new(origin),
                second: Box::new(other.origin.clone()),
                why: "C_b is either given (`hertz_constant`) or computed from \
                      [bearing.material], not both"
                    .into(),
            });
        }
        self.items.push(Override {
            param,
            value,
            origin,
        });
        Ok(())
    }

    /// The override of `key`, if any.
    pub fn get(&self, key: &str) -> Option<&Override> {
        self.items.iter().find(|o| o.param.key == key)
    }

    /// The overrides, in the order given.
    pub fn iter(&self) -> impl Iterator<Item = &Override> {
        self.items.iter()
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// `base` with every override written in, validated once.
    /// # Errors
    ///
    /// A value the parameter's field cannot take, or a set that is not valid
    /// with them ([`ParamError`]).
    ///
    pub fn apply(&self, base: &Params) -> Result<Params, ParamError> {
        let mut p = base.clone();
        for o in &self.items {
            o.param.set(&mut p, o.value)?;
        }
        p.validate()?;
        Ok(p)
    }
}

/// `KEY=VALUE` split and trimmed.
fn split_assignment(assignment: &str) -> Result<(&str, &str), ParamError> {
    let bad = |why| ParamError::BadOverride {
        shown: table::echo(assignment),
        why,
    };
    if assignment.chars().any(char::is_control) {
        return Err(bad(OverrideFault::ControlCharacter));
    }
    let Some((key, value)) = assignment.split_once('=') else {
        return Err(bad(OverrideFault::NotAssignment));
    };
    let (key, value) = (key.trim(), value.trim());
    if key.is_empty() {
        return Err(bad(OverrideFault::NotAssignment));
    }
    Ok((key, value))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ContactModel;

    #[test]
    fn keys_are_found_in_any_section() {
        let p = Params::paper();
        let q = Overrides::parse(&["gap_um=20", "model=traditional", "balls = 9 "])
            .unwrap()
            .apply(&p)
            .unwrap();
        assert_eq!(q.bearing.gap_um, 20.0);
        assert_eq!(q.operating.model, ContactModel::Traditional);
        assert_eq!(q.bearing.balls, 9);
    }

    #[test]
    fn plain_messages_for_values_that_are_not_numbers() {
        for (text, shown) in [
            ("abc", "`abc`"),
            ("NaN", "`NaN`"),
            ("0,6", "`0,6`"),
            ("", "nothing"),
        ] {
            let err = Params::paper()
                .set("mass_kg", text)
                .unwrap_err()
                .to_string();
            assert!(
                err.starts_with(&format!("`mass_kg` = {shown}: not a number"))
                    && err.ends_with("allowed: 0.001 ≤ mass_kg ≤ 10000 kg"),
                "{err}"
            );
        }
        let err = Params::paper().set("balls", "8.5").unwrap_err().to_string();
        assert!(err.contains("not a whole number"), "{err}");
        let err = Params::paper()
            .set("model", "fast")
            .unwrap_err()
            .to_string();
        assert!(err.contains("traditional or improved"), "{err}");
    }

    #[test]
    fn contradictions_are_refused() {
        let twice = Overrides::parse(&["gap_um=20", "gap_um=20"]).unwrap_err();
        assert!(matches!(twice, ParamError::Twice { .. }), "{twice}");
        let mut o = Overrides::parse(&["model=traditional"]).unwrap();
        let err = o
            .push(
                "model",
                "improved",
                Origin::Field {
                    field: "model",
                    value: "improved".into(),
                },
            )
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("override model=traditional") && err.contains("model = improved"),
            "{err}"
        );
        let err = Overrides::parse(&["poisson_ratio=0.3", "hertz_constant=1e10"]).unwrap_err();
        assert!(matches!(err, ParamError::Contradiction { .. }), "{err}");
        let err = Overrides::parse(&["gap_um=1\n2"]).unwrap_err().to_string();
        assert!(err.contains("line break") && err.contains("\\n"), "{err}");
    }

    #[test]
    fn validation_does_not_depend_on_the_order() {
        // Pitch 5 mm with the paper's 6.35 mm balls is refused on its own, but with
        // 1 mm balls the pair is valid, in either order.
        let p = Params::paper();
        assert!(p.set("pitch_diameter_mm", "5").is_err());
        let a = p
            .with_overrides(&["pitch_diameter_mm=5", "ball_diameter_mm=1"])
            .unwrap();
        let b = p
            .with_overrides(&["ball_diameter_mm=1", "pitch_diameter_mm=5"])
            .unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn a_long_value_is_echoed_short() {
        let long = "9".repeat(100_000);
        let err = Params::paper()
            .set("gap_um", &long)
            .unwrap_err()
            .to_string();
        assert!(err.len() < 300, "{} bytes", err.len());
        assert!(err.contains("1e99999") || err.contains('…'), "{err}");
    }
}
