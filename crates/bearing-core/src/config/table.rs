//! The parameter table: every key of a parameter file once, with its section, unit,
//! allowed range (and where the range comes from), a one-line doc, whether and
//! under which short name it can be swept, how a figure labels its axis, and
//! typed access to its field of [`super::Params`].
//!
//! Everything that lists parameters is derived from [`PARAMS`]: the keys an
//! override accepts and the key list of the command line's help
//! ([`key_list_text`]), the range checks of
//! [`Params::validate`](super::Params::validate), the sweepable parameters
//! ([`sweepable`]) and the axis labels of the figures ([`Param::axis_label`]).
//! Programs keep their own views of it (the dashboard's panel is the dashboard's).
//! Adding a parameter is one entry in [`PARAMS`] (`crates/bearing-core/src/config/keys.rs`), plus its
//! field in the serde structs of `config`, which fix the file format.
//!
//! The ranges are physical: each says which real bearings or rotors bound it, with
//! margin, so that a value outside cannot describe a ball bearing (a C_b of
//! 1e-300 N/m^1.5 is refused, not run). Cross-constraints between keys (a ball
//! smaller than the pitch circle, damping resolvable by the solver) are checked by
//! `Params::validate` after all values are in place.

pub use super::keys::PARAMS;
pub use super::text::{clip, echo, fmt_num, ECHO_CHARS};

pub use super::param::{Absent, Access, Param, Range, Section, Value};

use std::fmt::Write as _;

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

/// Index of `key` in [`PARAMS`], at compile time (panics in const evaluation if
/// the key is not in the table, so a typo cannot build).
pub(crate) const fn index_of(key: &str) -> usize {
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

/// The key list of the command line's help: one line per key with its unit, range and doc,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{ContactModel, DefectKind, Material, Params};

    #[test]
    fn every_key_is_once_and_fully_described() {
        for (i, p) in PARAMS.iter().enumerate() {
            assert_eq!(index_of(p.key), i, "{} twice", p.key);
            assert!(!p.doc.is_empty() && !p.source.is_empty(), "{}", p.key);
            if let Some(r) = p.range {
                assert!(r.min < r.max && r.min.is_finite() && r.max.is_finite());
            }
            if p.sweep.is_some() {
                assert!(p.is_numeric(), "{} is swept", p.key);
            }
        }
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
            let v = value_for(q);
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
            ("contact_angle_deg", p.bearing.contact_angle_deg),
            ("youngs_modulus_gpa", m.youngs_modulus_gpa),
            ("poisson_ratio", m.poisson_ratio),
            ("inner_groove_curvature", m.inner_groove_curvature),
            ("outer_groove_curvature", m.outer_groove_curvature),
            ("rel_tol", p.solver.rel_tol),
            ("abs_tol_nm", p.solver.abs_tol_nm),
            ("defect_depth_um", p.defect.defect_depth_um),
            ("defect_width_deg", p.defect.defect_width_deg),
            ("defect_position_deg", p.defect.defect_position_deg),
            ("defect_slip_percent", p.defect.defect_slip_percent),
            ("defect_seed", f64::from(p.defect.defect_seed)),
        ];
        assert_eq!(
            fields.len() + 1,
            PARAMS.iter().filter(|q| q.is_numeric()).count(),
            "every numeric key but hertz_constant is listed"
        );
        for (key, got) in fields {
            assert_eq!(got, value_for(param(key).unwrap()), "{key}");
        }
        // C_b switches the source; the model is a choice.
        let hz = param("hertz_constant").unwrap();
        hz.set(&mut p, Value::Real(2e9)).unwrap();
        assert_eq!(
            (p.bearing.hertz_constant, p.bearing.material.is_none()),
            (Some(2e9), true)
        );
        // A material key switches it back, from bearing steel.
        param("poisson_ratio")
            .unwrap()
            .set(&mut p, Value::Real(0.28))
            .unwrap();
        let m = p.bearing.material.clone().unwrap();
        assert_eq!(p.bearing.hertz_constant, None);
        assert_eq!(
            (m.poisson_ratio, m.youngs_modulus_gpa),
            (0.28, Material::BEARING_STEEL.youngs_modulus_gpa)
        );
        let model = param("model").unwrap();
        model.set(&mut p, Value::Choice("traditional")).unwrap();
        assert_eq!(p.operating.model, ContactModel::Traditional);
        assert!(model.set(&mut p, Value::Real(1.0)).is_err());
        let kind = param("defect_kind").unwrap();
        kind.set(&mut p, Value::Choice("ball")).unwrap();
        assert_eq!(p.defect.defect_kind, DefectKind::Ball);
        assert!(kind.set(&mut p, Value::Choice("improved")).is_err());
        assert!(model.set(&mut p, Value::Choice("ball")).is_err());
        assert_eq!(kind.parse("\"inner\"").unwrap(), Value::Choice("inner"));
        let e = kind.parse("cracked").unwrap_err().to_string();
        assert!(
            e.contains("defect_kind") && e.contains("cracked") && e.contains("none or outer"),
            "{e}"
        );
    }

    /// A distinct in-range value for a numeric key: 37 % of its range, whole for
    /// a count (9 balls: the paper's 8 and the range's 3 would hide a mix-up).
    fn value_for(q: &Param) -> f64 {
        let r = q.range.unwrap();
        match (q.key, q.access) {
            ("balls", _) => 9.0,
            (_, Access::Count { .. }) => (r.min + 0.37 * (r.max - r.min)).round(),
            _ => r.min + 0.37 * (r.max - r.min),
        }
    }
}
