//! The committed claims verdict is current: the table in `paper/REPRODUCTION.md` is
//! the one `paper/claims.json` gives, and a fresh paper-profile evaluation gives that
//! JSON byte for byte (same measurements, same verdicts). When a change to the model,
//! the analysis or `paper/claims.toml` moves a result, regenerate both with
//!
//! ```sh
//! cargo run --release -- claims --profile paper --out paper/claims.json --update-report paper/REPRODUCTION.md
//! ```
//!
//! and say in the commit which claims moved.

use bearing_core::config::Params;
use bearing_paper::claims::{self, report, ClaimSet, Profile, Readings};
use std::path::Path;

const REGENERATE: &str = "regenerate with `cargo run --release -- claims --profile paper \
    --out paper/claims.json --update-report paper/REPRODUCTION.md`";

fn read(rel: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(rel))
        .unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn the_report_table_is_the_committed_json() {
    let json: serde_json::Value = serde_json::from_str(&read("paper/claims.json")).unwrap();
    let report_text = read("paper/REPRODUCTION.md");
    let regenerated = report::replace_table(&report_text, &report::markdown_table(&json))
        .expect("paper/REPRODUCTION.md has the claims table markers");
    assert!(
        regenerated == report_text,
        "the claims table in paper/REPRODUCTION.md is not the one paper/claims.json gives; {REGENERATE}"
    );
}

#[test]
fn a_fresh_paper_evaluation_is_the_committed_json() {
    let params = Params::paper();
    let started = std::time::Instant::now();
    let evaluation = claims::evaluate(
        &ClaimSet::embedded(),
        &params,
        Profile::Paper,
        Readings::default(),
    )
    .unwrap();
    eprintln!(
        "paper-profile evaluation: {:.1} s",
        started.elapsed().as_secs_f64()
    );
    let fresh = serde_json::to_string_pretty(&report::json(&evaluation, &params)).unwrap() + "\n";
    let committed = read("paper/claims.json");
    if fresh != committed {
        let committed: serde_json::Value = serde_json::from_str(&committed).unwrap();
        let fresh: serde_json::Value = serde_json::from_str(&fresh).unwrap();
        let empty = vec![];
        let moved: Vec<String> = fresh["claims"]
            .as_array()
            .unwrap_or(&empty)
            .iter()
            .filter(|c| {
                !committed["claims"]
                    .as_array()
                    .unwrap_or(&empty)
                    .iter()
                    .any(|o| o == *c)
            })
            .map(|c| format!("{} ({})", c["id"], c["measured"]))
            .collect();
        panic!(
            "paper/claims.json is stale; claims whose measurement moved: {moved:?}; {REGENERATE}"
        );
    }
}

/// `paper/sets/NAME.claims.json` for every named set (crates/bearing-core/src/config/sets.rs).
fn set_json_path(name: &str) -> String {
    format!("paper/sets/{name}.claims.json")
}

#[test]
fn every_named_sets_committed_claims_are_current() {
    use bearing_core::config::sets;
    use rayon::prelude::*;
    let stale: Vec<String> = sets::SETS
        .par_iter()
        .filter_map(|s| {
            let params = sets::named(s.name).unwrap();
            let mut readings = Readings::default();
            readings
                .set(&format!("regime={}", s.regime_reading))
                .unwrap();
            let evaluation =
                claims::evaluate(&ClaimSet::embedded(), &params, Profile::Paper, readings)
                    .unwrap();
            let fresh =
                serde_json::to_string_pretty(&report::json(&evaluation, &params)).unwrap() + "\n";
            (fresh != read(&set_json_path(s.name))).then(|| {
                format!(
                    "{}: regenerate with `cargo run --release -- claims --params paper/sets/{0}.toml \
                     --reading regime={} --profile paper --out {}`",
                    s.name,
                    s.regime_reading,
                    set_json_path(s.name)
                )
            })
        })
        .collect();
    assert!(stale.is_empty(), "stale: {stale:#?}");
}

#[test]
fn the_calibration_reports_sets_table_is_the_committed_json() {
    use bearing_core::config::sets;
    let parse = |rel: &str| -> serde_json::Value { serde_json::from_str(&read(rel)).unwrap() };
    let mut columns = vec![("paper", parse("paper/claims.json"))];
    for s in sets::SETS {
        columns.push((s.name, parse(&set_json_path(s.name))));
    }
    let text = read("paper/CALIBRATION.md");
    let regenerated = report::replace_between(
        &text,
        report::SETS_BEGIN,
        report::SETS_END,
        &report::sets_table(&columns),
    )
    .expect("paper/CALIBRATION.md has the sets table markers");
    if std::env::var_os("BLESS").is_some() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("paper/CALIBRATION.md");
        std::fs::write(path, &regenerated).unwrap();
        return;
    }
    assert!(
        regenerated == text,
        "the sets table in paper/CALIBRATION.md is stale; regenerate it with \
         `BLESS=1 cargo test --release --test claims_committed`"
    );
}
