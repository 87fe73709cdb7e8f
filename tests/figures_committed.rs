//! The committed figures are the code's: every paper-profile figure rendered now is
//! byte-identical to `figures/<id>.svg` and its data to `figures/<id>.csv`. Fails
//! when a change to the model, the analysis or a generator was committed without
//! regenerating the figures (`cargo run --release -- figures`). About 12 s of the
//! suite on 2 cores.

use bearing_dynamics::figures::{self, Profile};
use rayon::prelude::*;
use std::path::PathBuf;

#[test]
fn committed_figures_are_what_the_code_draws() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("figures");
    let stale: Vec<String> = figures::figures()
        .par_iter()
        .filter_map(|fig| {
            let r = match figures::render(fig, Profile::Paper) {
                Ok(r) => r,
                Err(e) => return Some(format!("{}: {e:#}", fig.id)),
            };
            let svg = std::fs::read_to_string(dir.join(format!("{}.svg", fig.id)));
            let csv = std::fs::read_to_string(dir.join(format!("{}.csv", fig.id)));
            match (svg, csv) {
                (Ok(svg), Ok(csv)) if svg == r.svg && csv == r.csv => None,
                (Ok(svg), Ok(_)) if svg == r.svg => Some(format!("{}: CSV differs", fig.id)),
                (Ok(_), Ok(_)) => Some(format!("{}: SVG differs", fig.id)),
                _ => Some(format!("{}: not committed", fig.id)),
            }
        })
        .collect();
    assert!(
        stale.is_empty(),
        "committed figures are stale; regenerate with `cargo run --release -- figures`:\n{}",
        stale.join("\n")
    );
}
