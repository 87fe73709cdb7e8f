//! The design of a search as a campaign ([`bearing_campaign::shard`]): its units
//! are the design points (the first `design` points of the scrambled Sobol
//! sequence, [`super::methods::design`]), each evaluated on its own, so shard `I/N`
//! evaluates points `I, I + N, ...` anywhere. The refinement that follows depends
//! on every design point and stays on one machine.
//!
//! The merge of the parts is the search directory as an uninterrupted search has it
//! once its design is done: `search.json` as written at its start (the campaign's
//! first header) and `checkpoint.log` with one line per design point in design
//! order (the pieces' second texts). A resumed `bearing calibrate` on that
//! directory answers the design from the checkpoint and refines, ending byte for
//! byte where the search run whole ends (`tests/it/shards.rs`).

use super::evaluator::{evaluate_point, Need};
use super::methods::sobol_point;
use super::{identity_json, outputs, Search};
use crate::claims::ClaimSet;
use bearing_campaign::shard::{Campaign, Piece};
use rayon::prelude::*;
use serde_json::json;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The number of design points the search evaluates (its design, within the budget).
pub fn design_points(search: &Search) -> usize {
    search.design.min(search.budget)
}

/// The design's campaign: two outputs, `search.json` (all in the header) and
/// `checkpoint.log` (a line per design point).
pub fn campaign(search: &Search, set: &ClaimSet) -> Campaign {
    let start = serde_json::to_string_pretty(&outputs::search_json(search, set, &[], false))
        .expect("a search serialises")
        + "\n";
    Campaign {
        command: "calibrate".into(),
        unit: "design point".into(),
        units: design_points(search),
        headers: vec![start, String::new()],
        identity: json!({
            "program": "bearing-dynamics",
            "version": env!("CARGO_PKG_VERSION"),
            "git_revision": bearing_campaign::provenance::git_revision(),
            "search": identity_json(search),
        }),
    }
}

/// Evaluate the design points `units` (increasing) in parallel, each set's sweeps
/// `lanes` chains to a thread (the pieces do not depend on it); `progress(done,
/// total)` after each.
pub fn design_pieces(
    search: &Search,
    set: &ClaimSet,
    lanes: usize,
    units: &[usize],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<Piece> {
    let dims = search.space.dims.len();
    let done = AtomicUsize::new(0);
    units
        .par_iter()
        .map(|&i| {
            let u = sobol_point(i, dims, search.seed);
            let r = evaluate_point(
                &search.space,
                &search.params,
                set,
                search.profile,
                lanes,
                &u,
                Need::All,
            );
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, units.len());
            Piece {
                unit: i,
                texts: vec![String::new(), r.to_line()],
                counts: BTreeMap::from([("evaluations".to_string(), 1)]),
            }
        })
        .collect()
}
