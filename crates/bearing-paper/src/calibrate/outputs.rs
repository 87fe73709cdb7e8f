//! What a search writes in DIR, all from its evaluations in index order:
//!
//! - `evaluations.csv`: every evaluated set: index, phase, whether it was pruned,
//!   the free values, the readings, failed count, summed distance, then each claim's
//!   pass (1/0) and distance, and an error where the set could not be evaluated. A
//!   pruned set ([`super::evaluator`]: it could not outrank the set it was compared
//!   with) has empty cells for the claims it did not judge, and the failed count and
//!   distance of those it did;
//! - `best.toml`: the best set as a complete parameter file, with comments saying where
//!   it came from, its score and which claims it passes;
//! - `pareto.csv`: the Pareto front of claim subsets: every distinct set of passed
//!   claims that is not a strict subset of another evaluation's, with how many
//!   evaluations passed exactly it and the best of them;
//! - `conflicts.csv`: for every pair of claims, how many evaluated sets passed both
//!   (0: a conflict no evaluated set resolved); the diagonal counts each claim alone;
//! - `groups.csv`: for every group of claims (a figure or phenomenon of the paper; it
//!   holds when all its claims pass), how many evaluated sets pass it and the best of
//!   them; then the cover: the fewest sets, chosen greedily, that between them pass
//!   every group some evaluated set passes (which set reproduces which figures);
//! - `search.json`: the search's identity, the program revision, and the result
//!   (with the number of pruned sets).
//!
//! The best set, the Pareto front, the conflicts and the groups are of the sets
//! evaluated whole; a pruned set, which ranks below the set it was compared with,
//! takes no part in them (the design, which they need most, is never pruned).

use super::evaluator::Entry;
use super::space::{Scale, Value};
use super::{identity_json, Search};
use crate::claims::ClaimSet;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The output files, in the order [`render`] returns them.
pub const FILES: [&str; 6] = [
    "evaluations.csv",
    "best.toml",
    "pareto.csv",
    "conflicts.csv",
    "groups.csv",
    "search.json",
];

/// The index of the best entry evaluated whole: fewest failed, then smallest
/// distance, then first.
pub fn best(entries: &[Entry]) -> Option<usize> {
    whole(entries).min_by(|&a, &b| {
        let (fa, da) = entries[a].record.rank();
        let (fb, db) = entries[b].record.rank();
        fa.cmp(&fb).then(da.total_cmp(&db)).then(a.cmp(&b))
    })
}

/// The indices of the entries evaluated whole (not pruned).
pub fn whole(entries: &[Entry]) -> impl Iterator<Item = usize> + '_ {
    (0..entries.len()).filter(|&i| !entries[i].record.pruned())
}

/// Entries that were pruned.
pub fn pruned_count(entries: &[Entry]) -> usize {
    entries.iter().filter(|e| e.record.pruned()).count()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Dimension headers: the parameter keys, then `reading:NAME`.
fn value_cells(search: &Search, e: &Entry) -> Vec<String> {
    search
        .space
        .values(&e.record.u)
        .iter()
        .map(Value::to_string)
        .collect()
}

pub(crate) fn evaluations_csv(search: &Search, set: &ClaimSet, entries: &[Entry]) -> String {
    let mut s = String::from("index,phase,pruned");
    for d in &search.space.dims {
        let _ = write!(s, ",{}", d.key);
    }
    s.push_str(",fixed_readings,failed,distance");
    for c in &set.claims {
        let _ = write!(s, ",{0}:pass,{0}:distance", c.id);
    }
    s.push_str(",error\n");
    let fixed = search.space.fixed_readings.join(" ");
    for (i, e) in entries.iter().enumerate() {
        let _ = write!(s, "{i},{},{}", e.phase.name(), u8::from(e.record.pruned()));
        for v in value_cells(search, e) {
            let _ = write!(s, ",{}", csv_field(&v));
        }
        let r = &e.record;
        let _ = write!(
            s,
            ",{},{},{:?}",
            csv_field(&fixed),
            r.failed(),
            r.distance()
        );
        for c in &r.claims {
            match c {
                Some(c) => {
                    let _ = write!(s, ",{},{:?}", u8::from(c.pass), c.distance);
                }
                None => s.push_str(",,"),
            }
        }
        let _ = writeln!(s, ",{}", csv_field(r.error.as_deref().unwrap_or("")));
    }
    s
}

/// Whether claim `i` of an entry was judged and passed.
fn passes(e: &Entry, i: usize) -> bool {
    e.record.claims[i].is_some_and(|c| c.pass)
}

/// The passed claims of an entry, as indices.
fn passed(e: &Entry) -> Vec<usize> {
    (0..e.record.claims.len())
        .filter(|&i| passes(e, i))
        .collect()
}

pub(crate) fn pareto_csv(search: &Search, set: &ClaimSet, entries: &[Entry]) -> String {
    // Distinct passed sets, each with its evaluations.
    let mut groups: BTreeMap<Vec<usize>, Vec<usize>> = BTreeMap::new();
    for i in whole(entries) {
        groups.entry(passed(&entries[i])).or_default().push(i);
    }
    let subsets: Vec<&Vec<usize>> = groups.keys().collect();
    let strict_subset = |a: &Vec<usize>, b: &Vec<usize>| {
        a.len() < b.len() && a.iter().all(|x| b.binary_search(x).is_ok())
    };
    let mut front: Vec<(&Vec<usize>, &Vec<usize>)> = groups
        .iter()
        .filter(|(k, _)| !subsets.iter().any(|o| strict_subset(k, o)))
        .collect();
    // Most claims first, then by the best evaluation's index.
    front.sort_by_key(|(k, v)| (std::cmp::Reverse(k.len()), v[0]));
    let mut s = String::from("passed,evaluations,best_index,best_distance");
    for d in &search.space.dims {
        let _ = write!(s, ",{}", d.key);
    }
    s.push_str(",claims_passed\n");
    for (k, members) in front {
        let best_i = *members
            .iter()
            .min_by(|&&a, &&b| {
                entries[a]
                    .record
                    .distance()
                    .total_cmp(&entries[b].record.distance())
                    .then(a.cmp(&b))
            })
            .expect("a group has members");
        let e = &entries[best_i];
        let _ = write!(
            s,
            "{},{},{best_i},{:?}",
            k.len(),
            members.len(),
            e.record.distance()
        );
        for v in value_cells(search, e) {
            let _ = write!(s, ",{}", csv_field(&v));
        }
        let ids: Vec<&str> = k.iter().map(|&i| set.claims[i].id.as_str()).collect();
        let _ = writeln!(s, ",{}", ids.join(" "));
    }
    s
}

/// `claim,<id>...` then one row per claim: how many sets passed both.
pub(crate) fn conflicts_csv(set: &ClaimSet, entries: &[Entry]) -> String {
    let n = set.claims.len();
    let mut both = vec![vec![0usize; n]; n];
    for i in whole(entries) {
        let p = passed(&entries[i]);
        for &a in &p {
            for &b in &p {
                both[a][b] += 1;
            }
        }
    }
    let mut s = String::from("claim");
    for c in &set.claims {
        let _ = write!(s, ",{}", c.id);
    }
    s.push('\n');
    for (a, c) in set.claims.iter().enumerate() {
        s.push_str(&c.id);
        for count in &both[a] {
            let _ = write!(s, ",{count}");
        }
        s.push('\n');
    }
    s
}

/// The claim groups in the claims' order, each with the indices of its claims.
fn claim_groups(set: &ClaimSet) -> Vec<(&str, Vec<usize>)> {
    let mut groups: Vec<(&str, Vec<usize>)> = Vec::new();
    for (i, c) in set.claims.iter().enumerate() {
        match groups.iter_mut().find(|(g, _)| *g == c.group) {
            Some((_, members)) => members.push(i),
            None => groups.push((&c.group, vec![i])),
        }
    }
    groups
}

/// For every entry, which groups it passes (all of the group's claims pass); none
/// for a pruned entry.
fn group_passes(groups: &[(&str, Vec<usize>)], entries: &[Entry]) -> Vec<Vec<bool>> {
    entries
        .iter()
        .map(|e| {
            groups
                .iter()
                .map(|(_, members)| !e.record.pruned() && members.iter().all(|&i| passes(e, i)))
                .collect()
        })
        .collect()
}

/// The better of two entries: fewest failed claims, then smallest distance, then
/// the earlier index.
fn better(entries: &[Entry], a: usize, b: usize) -> std::cmp::Ordering {
    let (fa, da) = entries[a].record.rank();
    let (fb, db) = entries[b].record.rank();
    fa.cmp(&fb).then(da.total_cmp(&db)).then(a.cmp(&b))
}

/// A greedy cover of the groups: repeatedly the entry that passes the most groups
/// not yet covered (ties: the better entry). Greedy is within a factor ln(groups) of
/// the smallest cover; with ten groups it is what a reader would pick by hand.
pub(crate) fn group_cover(set: &ClaimSet, entries: &[Entry]) -> Vec<(usize, Vec<usize>)> {
    let groups = claim_groups(set);
    let passes = group_passes(&groups, entries);
    let mut covered = vec![false; groups.len()];
    let mut cover = Vec::new();
    loop {
        let gain = |i: usize| {
            (0..groups.len())
                .filter(|&g| passes[i][g] && !covered[g])
                .count()
        };
        let pick = (0..entries.len())
            .filter(|&i| gain(i) > 0)
            .min_by(|&a, &b| gain(b).cmp(&gain(a)).then(better(entries, a, b)));
        let Some(i) = pick else { break };
        let new: Vec<usize> = (0..groups.len())
            .filter(|&g| passes[i][g] && !covered[g])
            .collect();
        for &g in &new {
            covered[g] = true;
        }
        cover.push((i, new));
    }
    cover
}

/// `groups.csv`: one row per group, then one row per set of the cover.
pub(crate) fn groups_csv(search: &Search, set: &ClaimSet, entries: &[Entry]) -> String {
    let groups = claim_groups(set);
    let passes = group_passes(&groups, entries);
    let mut s = String::from("row,group,claims,evaluations_passing,index,failed,distance");
    for d in &search.space.dims {
        let _ = write!(s, ",{}", d.key);
    }
    s.push_str(",groups_passed\n");
    let row = |s: &mut String, kind: &str, name: &str, claims: usize, count: usize, i: usize| {
        let e = &entries[i];
        let _ = write!(
            s,
            "{kind},{name},{claims},{count},{i},{},{:?}",
            e.record.failed(),
            e.record.distance()
        );
        for v in value_cells(search, e) {
            let _ = write!(s, ",{}", csv_field(&v));
        }
        let names: Vec<&str> = (0..groups.len())
            .filter(|&g| passes[i][g])
            .map(|g| groups[g].0)
            .collect();
        let _ = writeln!(s, ",{}", names.join(" "));
    };
    for (g, (name, members)) in groups.iter().enumerate() {
        let passing: Vec<usize> = (0..entries.len()).filter(|&i| passes[i][g]).collect();
        match passing
            .iter()
            .copied()
            .min_by(|&a, &b| better(entries, a, b))
        {
            Some(i) => row(&mut s, "group", name, members.len(), passing.len(), i),
            None => {
                let _ = write!(s, "group,{name},{},0,,,", members.len());
                s.push_str(&",".repeat(search.space.dims.len()));
                s.push('\n');
            }
        }
    }
    for (i, new) in group_cover(set, entries) {
        let names: Vec<&str> = new.iter().map(|&g| groups[g].0).collect();
        row(&mut s, "cover", &names.join(" "), new.len(), 1, i);
    }
    s
}

pub(crate) fn best_toml(search: &Search, set: &ClaimSet, entries: &[Entry]) -> String {
    let Some(b) = best(entries) else {
        return "# no evaluation\n".into();
    };
    let e = &entries[b];
    let (params, readings) = match search.space.at(&search.params, &e.record.u) {
        Ok(x) => x,
        Err(err) => return format!("# the best point is not a valid parameter set: {err}\n"),
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The best set of a `bearing calibrate` search (search.json beside this file):\n\
         # evaluation {b} of {}, seed {}, {} profile, method {}.",
        entries.len(),
        search.seed,
        search.profile,
        search.method.name()
    );
    let values: Vec<String> = search
        .space
        .dims
        .iter()
        .zip(search.space.values(&e.record.u))
        .map(|(d, v)| format!("{} = {v}", d.key))
        .collect();
    let _ = writeln!(s, "# Free values: {}.", values.join(", "));
    let _ = writeln!(
        s,
        "# Judged with the regime reading `{}`.",
        readings.regime.name()
    );
    let _ = writeln!(
        s,
        "# Score: {} of {} claims fail, summed distance {:.4}.",
        e.record.failed(),
        e.record.claims.len(),
        e.record.distance()
    );
    let (pass, fail): (Vec<_>, Vec<_>) = set
        .claims
        .iter()
        .zip(&e.record.claims)
        .partition(|(_, r)| r.is_some_and(|r| r.pass));
    let ids = |v: Vec<(&crate::claims::Claim, _)>| {
        v.iter()
            .map(|(c, _)| c.id.as_str())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let _ = writeln!(s, "# Passes: {}", ids(pass));
    let _ = writeln!(s, "# Fails: {}", ids(fail));
    s.push('\n');
    s.push_str(&params.to_toml_string());
    s
}

/// `search.json`: the identity, the revision, and (when finished) the result.
pub fn search_json(
    search: &Search,
    set: &ClaimSet,
    entries: &[Entry],
    finished: bool,
) -> serde_json::Value {
    let best = best(entries).map(|b| {
        let e = &entries[b];
        serde_json::json!({
            "index": b,
            "failed": e.record.failed(),
            "distance": e.record.distance(),
            "values": search.space.values(&e.record.u).iter().map(Value::to_string).collect::<Vec<_>>(),
            "passes": set.claims.iter().zip(&e.record.claims).filter(|(_, r)| r.is_some_and(|r| r.pass)).map(|(c, _)| c.id.as_str()).collect::<Vec<_>>(),
        })
    });
    let groups = claim_groups(set);
    let passes = group_passes(&groups, entries);
    let most_groups = passes
        .iter()
        .map(|p| p.iter().filter(|&&x| x).count())
        .max()
        .unwrap_or(0);
    let cover: Vec<serde_json::Value> = group_cover(set, entries)
        .into_iter()
        .map(|(i, new)| {
            let names: Vec<&str> = new.iter().map(|&g| groups[g].0).collect();
            serde_json::json!({"index": i, "adds": names})
        })
        .collect();
    // The best score after each improvement: how the search converged.
    let mut trace = vec![];
    let mut best_so_far: Option<(usize, f64)> = None;
    for i in whole(entries) {
        let r = entries[i].record.rank();
        if best_so_far.is_none_or(|(f, d)| r.0 < f || (r.0 == f && r.1 < d)) {
            best_so_far = Some(r);
            trace.push(serde_json::json!([i, r.0, r.1]));
        }
    }
    let ranges: Vec<String> = search
        .space
        .dims
        .iter()
        .map(|d| match &d.scale {
            Scale::Linear { lo, hi } => format!("{}={lo}..{hi}", d.key),
            Scale::Log { lo, hi } => format!("{}=log:{lo}..{hi}", d.key),
            Scale::Choice { values } => format!("{}={}", d.key, values.join("|")),
        })
        .collect();
    serde_json::json!({
        "program": "bearing-dynamics",
        "version": env!("CARGO_PKG_VERSION"),
        "revision": bearing_campaign::provenance::git_revision(),
        "search": identity_json(search),
        "free": ranges,
        "status": if finished { "finished" } else { "running" },
        "result": {
            "evaluations": entries.len(),
            "pruned": pruned_count(entries),
            "best": best,
            "improvements": trace,
        },
        "groups": {
            "most_in_one_set": most_groups,
            "cover": cover,
        },
    })
}

/// Every output of a finished search, in [`FILES`] order.
pub fn render(search: &Search, set: &ClaimSet, entries: &[Entry]) -> Vec<String> {
    let json = serde_json::to_string_pretty(&search_json(search, set, entries, true))
        .expect("JSON serialises")
        + "\n";
    vec![
        evaluations_csv(search, set, entries),
        best_toml(search, set, entries),
        pareto_csv(search, set, entries),
        conflicts_csv(set, entries),
        groups_csv(search, set, entries),
        json,
    ]
}

/// A search's outputs as Markdown for `paper/CALIBRATION.md`, from the files it
/// wrote (`search.json`, `groups.csv`, `conflicts.csv`; `dir` names the directory):
/// what was searched, the best set, the groups, and the claims and pairs of claims no
/// evaluated set passed.
pub fn summary_markdown(dir: &str, search_json: &str, groups: &str, conflicts: &str) -> String {
    let j: serde_json::Value = match serde_json::from_str(search_json) {
        Ok(j) => j,
        Err(e) => return format!("`{dir}/search.json` does not parse: {e}\n"),
    };
    let s = &j["search"];
    let r = &j["result"];
    let claims = s["claims"].as_array().map_or(0, Vec::len);
    let mut out = String::new();
    // Searches written before pruning say nothing of it.
    let pruned = match r["pruned"].as_u64() {
        Some(p) if p > 0 => {
            format!(" ({p} of them pruned: they could not outrank the set they were compared with)")
        }
        _ => String::new(),
    };
    let _ = writeln!(
        out,
        "`{dir}/`: {} evaluations{pruned} of {claims} claims ({} profile, seed {}; a Sobol design of {}, then {}), {}.\n",
        r["evaluations"],
        s["profile"].as_str().unwrap_or("?"),
        s["seed"],
        s["design"],
        s["method"].as_str().unwrap_or("?"),
        j["status"].as_str().unwrap_or("?"),
    );
    out.push_str("| dimension | range | scale |\n|---|---|---|\n");
    let dims = s["space"]["dims"].as_array().cloned().unwrap_or_default();
    for d in &dims {
        let range = match d["values"].as_array() {
            Some(c) => c
                .iter()
                .filter_map(|x| x.as_str())
                .collect::<Vec<_>>()
                .join(" \\| "),
            None => format!("{}..{}", d["lo"], d["hi"]),
        };
        let _ = writeln!(
            out,
            "| {} | {range} | {} |",
            d["key"].as_str().unwrap_or("?"),
            d["scale"].as_str().unwrap_or("choice")
        );
    }
    let best = &r["best"];
    let passes = best["passes"].as_array().map_or(0, Vec::len);
    let _ = writeln!(
        out,
        "\nBest: evaluation {}, {} of {claims} claims failed (summed distance {:.3}), {passes} passed; its values: {}.",
        best["index"],
        best["failed"],
        best["distance"].as_f64().unwrap_or(f64::NAN),
        dims.iter()
            .zip(best["values"].as_array().into_iter().flatten())
            .map(|(d, v)| format!("{} = {}", d["key"].as_str().unwrap_or("?"), v.as_str().map_or(v.to_string(), short_number)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    out.push_str("\n| group | claims | sets passing it | best of them (failed claims) |\n|---|---|---|---|\n");
    for line in groups.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.first() == Some(&"group") && f.len() > 6 {
            let best = if f[3] == "0" {
                "-".to_string()
            } else {
                format!("{} ({})", f[4], f[5])
            };
            let _ = writeln!(out, "| {} | {} | {} | {best} |", f[1], f[2], f[3]);
        }
    }
    // conflicts.csv: a header of claim ids, then one row per claim; the diagonal
    // counts the sets passing each claim alone.
    let mut rows = conflicts.lines();
    let ids: Vec<&str> = rows
        .next()
        .map(|h| h.split(',').skip(1).collect())
        .unwrap_or_default();
    let counts: Vec<Vec<u64>> = rows
        .map(|l| {
            l.split(',')
                .skip(1)
                .filter_map(|x| x.parse().ok())
                .collect()
        })
        .collect();
    let alone = |i: usize| counts.get(i).and_then(|r| r.get(i)).copied().unwrap_or(0);
    let never: Vec<&str> = (0..ids.len())
        .filter(|&i| alone(i) == 0)
        .map(|i| ids[i])
        .collect();
    let mut pairs = vec![];
    for a in 0..ids.len() {
        for b in a + 1..ids.len() {
            if alone(a) > 0 && alone(b) > 0 && counts[a].get(b) == Some(&0) {
                pairs.push(format!("{} + {}", ids[a], ids[b]));
            }
        }
    }
    let _ = writeln!(
        out,
        "\nClaims no evaluated set passed ({} of {}): {}.",
        never.len(),
        ids.len(),
        if never.is_empty() {
            "none".to_string()
        } else {
            never.join(", ")
        }
    );
    let _ = writeln!(
        out,
        "Pairs of claims each passed by some set but never together ({}): {}.",
        pairs.len(),
        if pairs.is_empty() {
            "none".to_string()
        } else {
            pairs.join("; ")
        }
    );
    out
}

/// A number the search wrote as text (full precision), shortened: in scientific
/// notation with four significant digits (`1.221e10`) when `|x| >= 1e5` or
/// `|x| < 1e-2` (0 excepted); otherwise rounded to four decimals and written
/// without trailing zeros (`0.706`, `3972.8957`); text that is not a number (a
/// choice such as `radial`) as it is. Not the claims report's `sig`, which keeps
/// the trailing zeros (`2421.0000`): each committed report has its own form.
fn short_number(s: &str) -> String {
    match s.parse::<f64>() {
        Ok(x) if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-2) => format!("{x:.3e}"),
        Ok(x) => format!("{}", (x * 1e4).round() / 1e4),
        Err(_) => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calibrate::evaluator::{ClaimResult, Record};
    use crate::calibrate::Phase;

    /// An entry passing exactly the claims whose ids are in `pass`; every failed
    /// claim at `distance`.
    fn entry(set: &ClaimSet, pass: &[String], distance: f64) -> Entry {
        let claims = set
            .claims
            .iter()
            .map(|c| {
                let ok = pass.contains(&c.id);
                Some(ClaimResult {
                    pass: ok,
                    distance: if ok { 0.0 } else { distance },
                    value: 0.0,
                })
            })
            .collect();
        Entry {
            batch: 0,
            order: 0,
            phase: Phase::Design,
            record: Record {
                u: vec![],
                claims,
                error: None,
            },
        }
    }

    fn ids_of(set: &ClaimSet, groups: &[&str]) -> Vec<String> {
        set.claims
            .iter()
            .filter(|c| groups.contains(&c.group.as_str()))
            .map(|c| c.id.clone())
            .collect()
    }

    /// A search without free dimensions (no value columns).
    fn bare_search() -> Search {
        Search {
            space: crate::calibrate::space::Space {
                dims: vec![],
                fixed_readings: vec![],
            },
            claims: vec![],
            seed: 1,
            budget: 1,
            design: 1,
            method: crate::calibrate::Method::NelderMead,
            profile: crate::claims::Profile::Quick,
            params: bearing_core::config::Params::paper(),
        }
    }

    #[test]
    fn the_cover_takes_the_set_with_most_new_groups_first_and_stops_when_done() {
        let set = ClaimSet::embedded();
        let g6 = ids_of(&set, &["fig06"]);
        let entries = vec![
            entry(&set, &g6, 1.0),
            // Part of fig11 only: passes no group.
            entry(&set, &ids_of(&set, &["fig11"])[..1], 1.0),
            entry(&set, &ids_of(&set, &["fig06", "fig07"]), 1.0),
            entry(&set, &ids_of(&set, &["fig11"]), 1.0),
        ];
        let groups = claim_groups(&set);
        let named: Vec<(usize, Vec<&str>)> = group_cover(&set, &entries)
            .into_iter()
            .map(|(i, g)| (i, g.iter().map(|&k| groups[k].0).collect()))
            .collect();
        assert_eq!(named, [(2, vec!["fig06", "fig07"]), (3, vec!["fig11"])]);
        let csv = groups_csv(&bare_search(), &set, &entries);
        // fig06 is passed by entries 0 and 2; the better (fewer failed) is 2.
        let row = csv.lines().find(|l| l.starts_with("group,fig06,")).unwrap();
        assert!(
            row.starts_with(&format!("group,fig06,{},2,2,", g6.len())),
            "{row}"
        );
        assert!(row.ends_with(",fig06 fig07"), "{row}");
        let none = csv.lines().find(|l| l.starts_with("group,fig04,")).unwrap();
        assert!(none.contains(",0,,"), "no set passes fig04: {none}");
        assert_eq!(csv.lines().filter(|l| l.starts_with("cover,")).count(), 2);
    }
}
