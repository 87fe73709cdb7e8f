//! Fuzz the part file reader of `bearing merge` and what merging a part does.
//!
//! Input: any bytes, read twice: as they are (a damaged file: almost always refused
//! by its checksum), and, when they are a JSON object, resealed with the checksum of
//! their content (a crafted part, which the checksum does not stop). Checked:
//! - neither `Part::from_text`, `shard::merge` nor `shard::assemble` panics, and no
//!   allocation follows a size the part claims (the fuzzer's RSS limit catches one);
//! - a merged campaign's pieces are exactly its units, in order;
//! - every assembled file is its header and whole lines (a fragment never joins two
//!   rows), and the summed counts are the pieces' counts summed without wrapping.

#![no_main]

use bearing_campaign::shard::{self, assemble, Part};
use libfuzzer_sys::fuzz_target;

fn check(bytes: &[u8]) {
    let Ok(part) = Part::from_text("fuzz", bytes) else {
        return;
    };
    let Ok(m) = shard::merge(vec![("fuzz".into(), part.clone())]) else {
        return;
    };
    assert_eq!(m.pieces.len(), m.campaign.units, "a merged campaign holds every unit");
    for (i, p) in m.pieces.iter().enumerate() {
        assert_eq!(p.unit, i);
    }
    let a = assemble(&m.campaign, &m.pieces);
    for (k, t) in a.texts.iter().enumerate() {
        assert!(t.starts_with(&m.campaign.headers[k]));
        assert!(t.is_empty() || t.ends_with('\n'), "file {k} ends inside a row");
        let lines = m.campaign.headers[k].matches('\n').count()
            + m.pieces.iter().map(|p| p.texts[k].matches('\n').count()).sum::<usize>();
        assert_eq!(t.matches('\n').count(), lines, "rows joined in file {k}");
    }
    for (key, total) in &a.totals {
        let sum: u128 = m.pieces.iter().map(|p| u128::from(*p.counts.get(key).unwrap_or(&0))).sum();
        assert_eq!(u128::from(*total), sum, "{key} wrapped");
    }
}

fuzz_target!(|data: &[u8]| {
    check(data);
    if let Ok(v @ serde_json::Value::Object(_)) = serde_json::from_slice::<serde_json::Value>(data) {
        let sealed = serde_json::to_vec(&shard::resealed(v)).expect("JSON serialises");
        check(&sealed);
    }
});
