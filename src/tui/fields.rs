//! The parameter panel's rows and how ←/→ steps them. The rows are the parameter
//! table's entries that have a `panel` ([`table::panel_params`]): adding a row is
//! data in `src/config/keys.rs`, never code here. Values change only through
//! [`Params::set`], so a step from the keyboard passes exactly the validation a
//! value from a file does.

use crate::config::{ranges, table, Params};

/// One row of the parameter panel: the `Params::set` key, its label, and the steps
/// of ←/→ (fine) and Shift+←/→ (coarse) in the key's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    pub key: &'static str,
    pub label: &'static str,
    pub fine: f64,
    pub coarse: f64,
}

/// The one panel row that is a choice, not a number.
pub const MODEL_KEY: &str = "model";

/// The panel's rows, in order, derived once from the parameter table.
pub fn fields() -> &'static [Field] {
    static FIELDS: std::sync::OnceLock<Vec<Field>> = std::sync::OnceLock::new();
    FIELDS.get_or_init(|| {
        table::panel_params()
            .into_iter()
            .map(|p| {
                let panel = p.panel.expect("panel_params have a panel");
                Field {
                    key: p.key,
                    label: panel.label,
                    fine: panel.fine,
                    coarse: panel.coarse,
                }
            })
            .collect()
    })
}

/// The value of one of the panel's numeric keys, through the parameter table.
pub fn value_of(p: &Params, key: &str) -> f64 {
    table::param(key)
        .and_then(|q| q.real(p))
        .unwrap_or_else(|| unreachable!("`{key}` is not a numeric panel field"))
}

/// The text `Params::set` is given for one step of `field` from its value in `p`
/// (`sign` +1 or -1), clamped into the key's allowed range.
pub fn stepped(p: &Params, field: Field, sign: f64, coarse: bool) -> String {
    let step = if coarse { field.coarse } else { field.fine };
    let mut v = value_of(p, field.key) + sign * step;
    if let Some((lo, hi, _)) = ranges::of(field.key) {
        v = v.clamp(lo, hi);
    }
    // Print with the step's precision so repeated steps stay on clean decimals
    // (0.6 - 0.05 is 0.55, not 0.5499999999999999).
    let decimals = (-step.log10().floor()).max(0.0) as usize + 2;
    trim_number(&format!("{v:.decimals$}"))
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
    fn steps_are_clean_decimals_and_clamped() {
        let p = Params::paper();
        let mass = *fields().iter().find(|f| f.key == "mass_kg").unwrap();
        assert_eq!(stepped(&p, mass, -1.0, false), "0.55");
        let speed = fields()[0];
        assert_eq!(speed.key, "speed_rpm");
        assert_eq!(stepped(&p, speed, 1.0, true), "380");
        let slow = p.set("speed_rpm", "5").unwrap();
        assert_eq!(stepped(&slow, speed, -1.0, false), "0");
    }
}
