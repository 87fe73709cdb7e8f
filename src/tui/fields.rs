//! The parameter panel's rows and how ←/→ steps them. The rows are [`PANEL`], keyed
//! by the parameter table's keys: adding a row is one line there, the key's unit,
//! range and kind come from the table. A numeric row steps by its panel steps; a choice row (the contact model, and any other named-option key
//! the table gives a panel row) steps through its options. Values change only
//! through [`Params::with`], typed, so a step from the keyboard passes exactly the
//! validation a value from a file does.

use bearing_core::config::table::{self, Access, Value};
use bearing_core::config::{ranges, Params};

/// One row of the parameter panel: the `Params::set` key, its label, and the steps
/// of ←/→ (fine) and Shift+←/→ (coarse) in the key's unit; `options` for a choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    pub key: &'static str,
    pub label: &'static str,
    pub fine: f64,
    pub coarse: f64,
    /// The named options of a choice key, `None` for a number.
    pub options: Option<&'static [&'static str]>,
}

impl Field {
    pub fn is_choice(&self) -> bool {
        self.options.is_some()
    }
}

/// The contact model's key (the `m` key toggles it from anywhere).
pub const MODEL_KEY: &str = "model";

/// The panel, row by row: the parameter key, its short label, and the steps of ←/→
/// (fine) and Shift+←/→ (coarse) in the key's unit (0 for a choice).
pub const PANEL: &[(&str, &str, f64, f64)] = &[
    ("speed_rpm", "speed", 10.0, 100.0),
    ("gap_um", "gap", 0.5, 5.0),
    ("eccentricity_um", "eccentr.", 0.5, 5.0),
    ("mass_kg", "mass", 0.05, 0.5),
    ("damping_ns_per_m", "damping", 10.0, 100.0),
    ("radial_load_n", "load", 0.5, 5.0),
    ("model", "model", 0.0, 0.0),
    ("defect_kind", "defect", 0.0, 0.0),
    ("defect_depth_um", "depth", 1.0, 10.0),
    ("defect_slip_percent", "slip", 0.5, 2.0),
];

/// The panel's rows, in order: [`PANEL`] with each key's entry of the parameter
/// table.
pub fn fields() -> &'static [Field] {
    static FIELDS: std::sync::OnceLock<Vec<Field>> = std::sync::OnceLock::new();
    FIELDS.get_or_init(|| {
        PANEL
            .iter()
            .map(|&(key, label, fine, coarse)| {
                let p = table::param(key).expect("the panel's keys are the table's");
                let options = match p.access {
                    Access::Choice { options, .. } => Some(options),
                    _ => None,
                };
                Field {
                    key: p.key,
                    label,
                    fine,
                    coarse,
                    options,
                }
            })
            .collect()
    })
}

/// The value of one of the panel's numeric keys, through the parameter table
/// (NaN for a key whose section is absent from this set).
pub fn value_of(p: &Params, key: &str) -> f64 {
    table::param(key)
        .and_then(|q| q.real(p))
        .unwrap_or(f64::NAN)
}

/// The value of any panel key as shown: a choice by name, a number trimmed.
pub fn shown_value(p: &Params, field: &Field) -> String {
    match table::param(field.key).and_then(|q| q.get(p)) {
        Some(Value::Choice(name)) => name.to_string(),
        Some(_) => exact_text(value_of(p, field.key)),
        None => "–".into(),
    }
}

/// The value [`Params::with`] is given for one step of `field` from its value in
/// `p` (`sign` +1 or -1): clamped into a number's allowed range, or the next
/// (previous) option of a choice, wrapping.
pub fn stepped(p: &Params, field: Field, sign: f64, coarse: bool) -> Value {
    if let Some(options) = field.options {
        let now = shown_value(p, &field);
        let i = options.iter().position(|o| *o == now).unwrap_or(0);
        let n = options.len();
        let j = if sign > 0.0 {
            (i + 1) % n
        } else {
            (i + n - 1) % n
        };
        return Value::Choice(options[j]);
    }
    let step = if coarse { field.coarse } else { field.fine };
    let mut v = value_of(p, field.key) + sign * step;
    if let Some((lo, hi, _)) = ranges::of(field.key) {
        v = v.clamp(lo, hi);
    }
    // Rounded to the step's precision so repeated steps stay on clean decimals
    // (0.6 - 0.05 is 0.55, not 0.5499999999999999).
    let decimals = (-step.log10().floor()).max(0.0) as i32 + 2;
    Value::Real(round_decimals(v, decimals))
}

/// `x` rounded to `decimals` places: the nearest double to a whole number of
/// 10^-decimals (a clean decimal such as 0.55).
pub fn round_decimals(x: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (x * scale).round() / scale
}

/// A value as the entry prompt pre-fills it and the panel shows it: plain decimals
/// for ordinary magnitudes, an exponent outside 1e-3..1e6 (so that 1e308 is
/// `1e308`, never 309 digits, and 1e-9 is not `0`).
pub fn exact_text(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() {
        format!("{x}")
    } else if x == 0.0 || (1e-3..1e6).contains(&a) {
        trim_number(&format!("{x:.6}"))
    } else {
        // Shortest round-trip mantissa: `1.5e-6`, `1e308`.
        format!("{x:e}")
    }
}

/// `280.000` → `280`, `0.550` → `0.55`.
pub fn trim_number(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_panel_steps_only_numbers_and_names_each_key_once() {
        let keys: std::collections::BTreeSet<_> = fields().iter().map(|f| f.key).collect();
        assert_eq!(keys.len(), PANEL.len());
        for f in fields() {
            assert_eq!(f.is_choice(), f.fine == 0.0, "{}", f.key);
        }
    }

    #[test]
    fn steps_are_clean_decimals_and_clamped() {
        let p = Params::paper();
        let mass = *fields().iter().find(|f| f.key == "mass_kg").unwrap();
        assert_eq!(stepped(&p, mass, -1.0, false), Value::Real(0.55));
        let speed = fields()[0];
        assert_eq!(speed.key, "speed_rpm");
        assert_eq!(stepped(&p, speed, 1.0, true), Value::Real(380.0));
        let slow = p.set("speed_rpm", "5").unwrap();
        assert_eq!(stepped(&slow, speed, -1.0, false), Value::Real(0.0));
    }

    #[test]
    fn choice_rows_step_through_their_options_and_wrap() {
        let p = Params::paper();
        let model = *fields().iter().find(|f| f.key == MODEL_KEY).unwrap();
        assert!(model.is_choice());
        assert_eq!(shown_value(&p, &model), "improved");
        let next = stepped(&p, model, 1.0, false);
        assert_ne!(next, Value::Choice("improved"));
        let q = p.with(MODEL_KEY, next).unwrap();
        // Two options: one more step in either direction is back at the start.
        assert_eq!(stepped(&q, model, 1.0, false), Value::Choice("improved"));
        assert_eq!(stepped(&q, model, -1.0, true), Value::Choice("improved"));
    }

    #[test]
    fn exact_text_never_spells_out_huge_or_tiny_numbers() {
        assert_eq!(exact_text(280.0), "280");
        assert_eq!(exact_text(0.55), "0.55");
        assert_eq!(exact_text(1e308), "1e308");
        assert_eq!(exact_text(1.5e-6), "1.5e-6");
        assert_eq!(exact_text(2.5e6), "2.5e6");
        assert_eq!(exact_text(0.0), "0");
        // What is shown parses back to the value.
        for x in [1e308, 1.5e-6, 123456.789, 0.001] {
            assert_eq!(exact_text(x).parse::<f64>().unwrap(), x);
        }
    }
}
