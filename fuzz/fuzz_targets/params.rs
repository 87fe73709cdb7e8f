//! Fuzz the parameter loader and the `--set` parser.
//!
//! Input: UTF-8 text (invalid bytes replaced). Lines that start with `--set ` are
//! overrides (the rest of the line is the assignment); all other lines are a TOML
//! parameter document. Checked, as tests/it/param_props.rs does:
//! - neither `Params::from_toml_str` nor `with_overrides` panics;
//! - every accepted set validates, lies in the table's ranges, round-trips through
//!   the file format and builds a model with a finite, positive C_b;
//! - the overrides, applied in reverse order, are accepted or refused alike, with
//!   the same result (validation depends on the final set only);
//! - error messages stay short whatever the input (echoes are cut).

#![no_main]

use bearing_core::config::{Params, PARAMS};
use bearing_core::model::RotorBearing;
use libfuzzer_sys::fuzz_target;

fn check_accepted(p: &Params) {
    p.validate().expect("an accepted set validates");
    for q in PARAMS {
        if let (Some(x), Some(r)) = (q.real(p), q.range) {
            assert!(r.min <= x && x <= r.max, "{} = {x} out of its range", q.key);
        }
    }
    let again = Params::from_toml_str(&p.to_toml_string(), "round trip").expect("round trip");
    assert_eq!(&again, p);
    let model = RotorBearing::from_params(p);
    assert!(model.bearing.c_b.is_finite() && model.bearing.c_b > 0.0);
    assert!(model.contact_mode_omega().is_finite());
}

fn check_message(e: &impl std::fmt::Display) {
    // The loader quotes the offending line (cut to 160 characters) and echoes are
    // cut to 40, so a message stays within a few lines whatever the input.
    let m = e.to_string();
    assert!(m.chars().count() < 2000, "{} characters", m.chars().count());
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut doc = String::new();
    let mut sets: Vec<&str> = vec![];
    for line in text.split('\n') {
        match line.strip_prefix("--set ") {
            Some(a) => sets.push(a),
            None => {
                doc.push_str(line);
                doc.push('\n');
            }
        }
    }
    let base = match Params::from_toml_str(&doc, "fuzz") {
        Ok(p) => {
            check_accepted(&p);
            p
        }
        Err(e) => {
            check_message(&e);
            Params::paper()
        }
    };
    let forward = base.with_overrides(&sets);
    sets.reverse();
    let backward = base.with_overrides(&sets);
    match (&forward, &backward) {
        (Ok(a), Ok(b)) => {
            assert_eq!(a, b, "the order of --set changed the result");
            check_accepted(a);
        }
        (Err(e), Err(_)) => check_message(e),
        _ => panic!("the order of --set decides: {forward:?} vs {backward:?}"),
    }
});
