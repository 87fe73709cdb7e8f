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
//!
//! The named sets' committed verdicts (`paper/sets/*.claims.json`) are a
//! full-fidelity run of every set and are checked by `just verify` (`cargo test
//! --release --test it -- --ignored`), not by every `cargo test`.

use bearing_core::config::Params;
use bearing_core::dynamics::lanes::default_lanes;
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
        default_lanes(),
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
#[ignore = "full fidelity, every named set at the paper profile: `just verify`"]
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
                claims::evaluate(
                    &ClaimSet::embedded(),
                    &params,
                    Profile::Paper,
                    readings,
                    default_lanes(),
                )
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

/// The searches `paper/CALIBRATION.md` summarises, each a directory of
/// `bearing calibrate`'s outputs.
const SEARCHES: [&str; 5] = [
    "paper/calibration2",
    "paper/calibration2/local-paper",
    "paper/calibration",
    "paper/calibration/local-fig04",
    "paper/calibration/local-fig11",
];

fn search_markers(dir: &str) -> (String, String) {
    (
        format!("<!-- search summary: generated from {dir}/; do not edit -->"),
        format!("<!-- end of search summary: {dir}/ -->"),
    )
}

/// `paper/CALIBRATION.md` with its generated blocks regenerated: the sets table from
/// the committed evaluations, each search's summary from its output files.
fn regenerated_calibration() -> String {
    let text = read("paper/CALIBRATION.md");
    let mut text = report::replace_between(
        &text,
        report::SETS_BEGIN,
        report::SETS_END,
        &report::sets_table(&committed_columns()),
    )
    .expect("paper/CALIBRATION.md has the sets table markers");
    for dir in SEARCHES {
        let optional = |name: &str| {
            std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(dir).join(name))
                .unwrap_or_default()
        };
        let summary = bearing_paper::calibrate::outputs::summary_markdown(
            dir,
            &read(&format!("{dir}/search.json")),
            &read(&format!("{dir}/groups.csv")),
            &optional("conflicts.csv"),
        );
        let (begin, end) = search_markers(dir);
        text = report::replace_between(&text, &begin, &end, &summary)
            .unwrap_or_else(|| panic!("paper/CALIBRATION.md has the summary markers of {dir}"));
    }
    text
}

#[test]
fn the_calibration_reports_generated_blocks_are_current() {
    let regenerated = regenerated_calibration();
    if std::env::var_os("BLESS").is_some() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("paper/CALIBRATION.md");
        std::fs::write(path, &regenerated).unwrap();
        return;
    }
    assert!(
        regenerated == read("paper/CALIBRATION.md"),
        "a generated block of paper/CALIBRATION.md is stale; regenerate it with \
         `BLESS=1 cargo test --release --test it claims_committed`"
    );
}

#[test]
fn every_number_in_the_calibration_reports_prose_comes_from_data() {
    let text = read("paper/CALIBRATION.md");
    let markers: Vec<(String, String)> = SEARCHES
        .iter()
        .map(|d| search_markers(d))
        .chain([
            (report::SETS_BEGIN.to_string(), report::SETS_END.to_string()),
            (
                "<!-- measured:".to_string(),
                "<!-- end of measured -->".to_string(),
            ),
        ])
        .collect();
    let generated: Vec<(&str, &str)> = markers
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let unsourced = unsourced_numbers(&text, &generated);
    assert!(
        unsourced.is_empty(),
        "numbers in the prose of paper/CALIBRATION.md that no data holds: {unsourced:?}"
    );
}

/// The committed evaluations, the paper's set first: `(name, JSON)`.
fn committed_columns() -> Vec<(&'static str, serde_json::Value)> {
    use bearing_core::config::sets;
    let parse = |rel: &str| -> serde_json::Value { serde_json::from_str(&read(rel)).unwrap() };
    let mut columns = vec![("paper", parse("paper/claims.json"))];
    for s in sets::SETS {
        columns.push((s.name, parse(&set_json_path(s.name))));
    }
    columns
}

/// `paper/REPRODUCTION.md` with every generated block regenerated from the committed
/// data: the claims table, the verdict over all sets, the model facts.
fn regenerated_reproduction() -> String {
    use bearing_core::config::sets;
    let text = read("paper/REPRODUCTION.md");
    let columns = committed_columns();
    let text = report::replace_table(&text, &report::markdown_table(&columns[0].1))
        .expect("paper/REPRODUCTION.md has the claims table markers");
    let text = report::replace_between(
        &text,
        report::VERDICT_BEGIN,
        report::VERDICT_END,
        &report::verdict_block(&columns),
    )
    .expect("paper/REPRODUCTION.md has the verdict markers");
    let mut params = vec![("paper", Params::paper())];
    for s in sets::SETS {
        params.push((s.name, sets::named(s.name).unwrap()));
    }
    let refs: Vec<(&str, &Params)> = params.iter().map(|(n, p)| (*n, p)).collect();
    report::replace_between(
        &text,
        report::FACTS_BEGIN,
        report::FACTS_END,
        &report::facts_block(&refs),
    )
    .expect("paper/REPRODUCTION.md has the model facts markers")
}

#[test]
fn the_reproduction_reports_generated_blocks_are_current() {
    let regenerated = regenerated_reproduction();
    if std::env::var_os("BLESS").is_some() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("paper/REPRODUCTION.md");
        std::fs::write(path, &regenerated).unwrap();
        return;
    }
    assert!(
        regenerated == read("paper/REPRODUCTION.md"),
        "a generated block of paper/REPRODUCTION.md is stale; regenerate with \
         `BLESS=1 cargo test --release --test it claims_committed`"
    );
}

/// The numbers of a report's hand-written prose: outside its generated blocks, code
/// and links; whole numbers below 30 (counts, figure and equation numbers) left out.
fn prose_numbers(text: &str, generated: &[(&str, &str)]) -> Vec<String> {
    let mut prose = text.to_string();
    for (begin, end) in generated {
        if let (Some(a), Some(b)) = (prose.find(begin), prose.find(end)) {
            prose.replace_range(a..b + end.len(), "");
        }
    }
    let mut kept = String::new();
    let mut fenced = false;
    for line in prose.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced {
            kept.push_str(line);
            kept.push('\n');
        }
    }
    // Inline code and link targets carry names, not measurements.
    let mut plain = String::new();
    let mut in_code = false;
    let mut in_link = false;
    let chars: Vec<char> = kept.chars().collect();
    for (i, c) in chars.iter().enumerate() {
        match c {
            '`' => in_code = !in_code,
            '(' if i > 0 && chars[i - 1] == ']' => in_link = true,
            ')' if in_link => in_link = false,
            _ if in_code || in_link => {}
            _ => plain.push(*c),
        }
    }
    let mut out = vec![];
    let b = plain.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit()
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'))
        {
            let start = i;
            while i < b.len()
                && (b[i].is_ascii_digit()
                    || (b[i] == b'.' && i + 1 < b.len() && b[i + 1].is_ascii_digit()))
            {
                i += 1;
            }
            // Whole numbers below 30 are counts and references (figures, equations,
            // sections), not measurements; they are not checked.
            let small = plain[start..i]
                .parse::<f64>()
                .is_ok_and(|v| v.fract() == 0.0 && v < 30.0);
            if !small {
                out.push(plain[start..i].to_string());
            }
        } else {
            i += 1;
        }
    }
    out
}

/// Whether `token` occurs in `source` as a number of its own (not inside a longer one).
fn has_number(source: &str, token: &str) -> bool {
    let b = source.as_bytes();
    source.match_indices(token).any(|(i, _)| {
        let j = i + token.len();
        let digit = |k: usize| b.get(k).is_some_and(u8::is_ascii_digit);
        let before_ok = i == 0 || !(digit(i - 1) || (b[i - 1] == b'.' && i >= 2 && digit(i - 2)));
        let after_ok = !(digit(j) || b.get(j) == Some(&b'.') && digit(j + 1));
        before_ok && after_ok
    })
}

/// The numbers of `text`'s prose (outside the `generated` blocks) that no data holds:
/// not the generated blocks themselves, the claims (the paper's own numbers are in
/// their quotes and targets), the paper's parameter set nor the named sets.
fn unsourced_numbers(text: &str, generated: &[(&str, &str)]) -> Vec<String> {
    let mut sources = read("paper/claims.toml") + &read("paper/params.toml");
    for (begin, end) in generated {
        let a = text.find(begin).unwrap_or_else(|| panic!("no {begin}"));
        let b = text.find(end).unwrap_or_else(|| panic!("no {end}"));
        sources.push_str(&text[a..b]);
    }
    for s in bearing_core::config::sets::SETS {
        sources.push_str(s.text);
    }
    prose_numbers(text, generated)
        .into_iter()
        .filter(|n| !has_number(&sources, n))
        .collect()
}

#[test]
fn every_number_in_the_reproduction_reports_prose_comes_from_data() {
    let text = read("paper/REPRODUCTION.md");
    let generated = [
        (report::TABLE_BEGIN, report::TABLE_END),
        (report::VERDICT_BEGIN, report::VERDICT_END),
        (report::FACTS_BEGIN, report::FACTS_END),
    ];
    let unsourced = unsourced_numbers(&text, &generated);
    assert!(
        unsourced.is_empty(),
        "numbers in the prose of paper/REPRODUCTION.md that no data holds: {unsourced:?}"
    );
    // The check can fail: a stale number in prose is caught.
    let stale = text.replace(
        "## Why we differ",
        "## Why we differ\n\nλ = −63.7 1/s here.\n",
    );
    assert!(unsourced_numbers(&stale, &generated).contains(&"63.7".to_string()));
}
