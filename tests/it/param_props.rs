//! Property tests of the parameter loader and the `--set` parser (proptest, default
//! 256 cases each; a failure prints the shrunk input): random TOML documents and
//! override strings never panic, and every set that is accepted passes validation,
//! lies within the table's ranges, round-trips through the file format and builds
//! a model with a finite, positive C_b. Overrides are order-independent: reversed,
//! the same list is accepted or refused alike, with the same result.

use bearing_core::config::table::Access;
use bearing_core::config::{Params, PARAMS};
use bearing_core::model::RotorBearing;
use proptest::prelude::*;

/// The paper's set with C_b from the material instead (a 6306-class steel bearing).
fn material_set() -> Params {
    let text = bearing_core::config::PAPER_PARAMS_TOML.replace(
        "hertz_constant = 13.34e9",
        "[bearing.material]\nyoungs_modulus_gpa = 208.0\npoisson_ratio = 0.3\n\
         inner_groove_curvature = 0.515\nouter_groove_curvature = 0.515",
    );
    Params::from_toml_str(&text, "material set").unwrap()
}

/// What must hold for any accepted set.
fn accepted_is_sound(p: &Params) -> Result<(), TestCaseError> {
    prop_assert!(p.validate().is_ok());
    for q in PARAMS {
        if let (Some(x), Some(r)) = (q.real(p), q.range) {
            prop_assert!(x.is_finite() && r.min <= x && x <= r.max, "{} = {x}", q.key);
        }
    }
    let again = Params::from_toml_str(&p.to_toml_string(), "round trip");
    prop_assert_eq!(again.as_ref().ok(), Some(p));
    let model = RotorBearing::from_params(p);
    prop_assert!(model.bearing.c_b.is_finite() && model.bearing.c_b > 0.0);
    prop_assert!(model.contact_mode_omega().is_finite());
    Ok(())
}

/// A value as a user might type it: numbers of every size and form, model names,
/// junk, control characters, decimal commas, nothing.
fn value_text() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|x| format!("{x}")),
        any::<f64>().prop_map(|x| format!("{x:e}")),
        (-1.0e4f64..1.0e4).prop_map(|x| format!("{x}")),
        (0.0f64..100.0).prop_map(|x| format!("{x:.3}")),
        any::<i64>().prop_map(|n| n.to_string()),
        (0u32..100).prop_map(|n| n.to_string()),
        Just("improved".to_string()),
        Just("traditional".to_string()),
        Just("\"improved\"".to_string()),
        Just("0,6".to_string()),
        Just("1_000".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just(String::new()),
        "[ -~]{0,12}",
        "\\PC{0,8}",
        "[0-9.eE+_-]{1,10}\n?[0-9]{0,3}",
    ]
}

fn key_text() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(PARAMS.iter().map(|p| p.key).collect::<Vec<_>>())
            .prop_map(str::to_string),
        1 => "[a-z_]{0,12}",
        1 => "\\PC{0,6}",
    ]
}

fn assignment() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => (key_text(), value_text()).prop_map(|(k, v)| format!("{k}={v}")),
        1 => (key_text(), value_text()).prop_map(|(k, v)| format!(" {k} = {v} ")),
        1 => key_text(),
        1 => "\\PC{0,20}",
    ]
}

/// A TOML document: the paper's file with lines replaced, dropped or added.
fn document() -> impl Strategy<Value = String> {
    let base: Vec<String> = bearing_core::config::PAPER_PARAMS_TOML
        .lines()
        .map(str::to_string)
        .collect();
    let n = base.len();
    let edit = prop_oneof![
        (key_text(), value_text()).prop_map(|(k, v)| format!("{k} = {v}")),
        (key_text(), any::<f64>()).prop_map(|(k, x)| format!("{k} = {x:?}")),
        (key_text(), -1.0e12f64..1.0e12).prop_map(|(k, x)| format!("{k} = {x:?}")),
        Just("[bearing.material]".to_string()),
        Just("youngs_modulus_gpa = 208.0".to_string()),
        Just("poisson_ratio = 0.3".to_string()),
        Just("inner_groove_curvature = 0.515".to_string()),
        Just("outer_groove_curvature = 0.52".to_string()),
        Just(String::new()),
        "\\PC{0,30}",
    ];
    prop::collection::vec((0..n + 1, edit, any::<bool>()), 0..6).prop_map(move |edits| {
        let mut lines = base.clone();
        for (at, line, replace) in edits {
            let at = at.min(lines.len());
            if replace && at < lines.len() {
                lines[at] = line;
            } else {
                lines.insert(at, line);
            }
        }
        lines.join("\n")
    })
}

proptest! {
    #[test]
    fn arbitrary_text_never_panics_the_loader(text in "\\PC{0,300}") {
        if let Ok(p) = Params::from_toml_str(&text, "random") {
            accepted_is_sound(&p)?;
        }
    }

    #[test]
    fn edited_documents_load_or_are_refused_never_panic(text in document()) {
        if let Ok(p) = Params::from_toml_str(&text, "edited") {
            accepted_is_sound(&p)?;
        }
    }

    #[test]
    fn overrides_never_panic_and_accepted_sets_are_valid(
        sets in prop::collection::vec(assignment(), 0..6),
        from_material in any::<bool>(),
    ) {
        let base = if from_material { material_set() } else { Params::paper() };
        let forward = base.with_overrides(&sets);
        let mut reversed = sets.clone();
        reversed.reverse();
        let backward = base.with_overrides(&reversed);
        match (&forward, &backward) {
            (Ok(a), Ok(b)) => {
                prop_assert_eq!(a, b);
                accepted_is_sound(a)?;
            }
            (Err(_), Err(_)) => {}
            _ => prop_assert!(false, "order matters: {forward:?} vs {backward:?}"),
        }
        if let Err(e) = forward {
            // Messages stay short whatever was typed (echoes are cut).
            prop_assert!(e.to_string().chars().count() < 700, "{e}");
        }
    }

    #[test]
    fn in_range_values_of_every_key_are_accepted_alone(
        index in 0..PARAMS.len(),
        t in 0.0f64..=1.0,
    ) {
        // Any value inside a key's range (whole for a count) is accepted on the
        // paper's set, unless a cross-constraint refuses it (ball size, damping
        // rate, a spall wider than the ball spacing), and then the message names
        // the constraint.
        let q = &PARAMS[index];
        let Some(r) = q.range else { return Ok(()) };
        let mut x = r.min + t * (r.max - r.min);
        if matches!(q.access, Access::Count { .. }) {
            x = x.round();
        }
        let base = if q.section.name() == "bearing.material" { material_set() } else { Params::paper() };
        match base.set(q.key, &format!("{x}")) {
            Ok(p) => { prop_assert_eq!(q.real(&p), Some(x)); accepted_is_sound(&p)?; }
            Err(e) => {
                let m = e.to_string();
                prop_assert!(
                    m.contains("pitch circle") || m.contains("pitch diameter")
                        || m.contains("too stiff") || m.contains("spacing of"),
                    "{} = {x} refused: {m}", q.key
                );
            }
        }
    }
}
