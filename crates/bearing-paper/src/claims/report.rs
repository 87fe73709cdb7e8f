//! An evaluation as a terminal table, as JSON with its provenance, and as the Markdown
//! table of `paper/REPRODUCTION.md` (generated, never edited by hand).

use super::{Evaluation, Judged};
use bearing_core::config::Params;
use std::fmt::Write as _;

/// Echoes of user input are cut to this many characters.
pub const ECHO_CHARS: usize = 40;

/// `s`, cut to [`ECHO_CHARS`] characters with an ellipsis.
pub fn shorten(s: &str) -> String {
    if s.chars().count() <= ECHO_CHARS {
        s.to_string()
    } else {
        s.chars().take(ECHO_CHARS).collect::<String>() + "…"
    }
}

fn verdict(c: &Judged) -> &'static str {
    if c.outcome.pass {
        "pass"
    } else {
        "FAIL"
    }
}

/// The table for a terminal: id, paper, measured, verdict, distance.
pub fn text_table(e: &Evaluation) -> String {
    let id_w = e
        .claims
        .iter()
        .map(|c| c.id.len())
        .max()
        .unwrap_or(2)
        .max(2);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<id_w$}  {:<4}  {:>8}  paper / measured",
        "id", "", "distance"
    );
    for c in &e.claims {
        let _ = writeln!(
            s,
            "{:<id_w$}  {:<4}  {:>8.3}  {}",
            c.id,
            verdict(c),
            c.outcome.distance,
            c.paper
        );
        let _ = writeln!(
            s,
            "{:<id_w$}  {:<4}  {:>8}  → {}",
            "", "", "", c.outcome.measured
        );
    }
    let _ = write!(
        s,
        "{} of {} claims hold ({} of {} groups); summed distance {:.3} ({} profile, regime reading {})",
        e.passed(),
        e.claims.len(),
        e.groups_passed(),
        e.groups().len(),
        e.total_distance(),
        e.profile.name(),
        e.readings.regime.name(),
    );
    s
}

/// The evaluation as JSON: the claims, the summary and what made them. Everything
/// in it is deterministic (no wall time, no host), so a committed copy changes only
/// when a result does.
pub fn json(e: &Evaluation, params: &Params) -> serde_json::Value {
    serde_json::json!({
        "program": "bearing-dynamics",
        "version": env!("CARGO_PKG_VERSION"),
        "claims_file": "paper/claims.toml",
        "profile": e.profile,
        "readings": e.readings,
        "params": params,
        "summary": {
            "claims": e.claims.len(),
            "passed": e.passed(),
            "failed": e.failed(),
            "groups": e.groups().len(),
            "groups_passed": e.groups_passed(),
            "total_distance": e.total_distance(),
        },
        "groups": e.groups().iter().map(|(g, ok)| serde_json::json!({"group": g, "pass": ok})).collect::<Vec<_>>(),
        "claims": e.claims,
    })
}

/// Markdown table rows from an evaluation's JSON (as written by [`json`]), so that the
/// committed report can be regenerated from the committed JSON alone.
pub fn markdown_table(evaluation: &serde_json::Value) -> String {
    let mut s = String::from(
        "| id | the paper's words | measured here | holds? | distance |\n|---|---|---|---|---|\n",
    );
    let cell = |v: &serde_json::Value| v.as_str().unwrap_or("").replace('|', "\\|");
    for c in evaluation["claims"].as_array().into_iter().flatten() {
        let pass = c["pass"].as_bool().unwrap_or(false);
        let mut measured = cell(&c["measured"]);
        if let Some(strict) = c["strict"].as_str() {
            let _ = write!(measured, " (strict: {})", strict.replace('|', "\\|"));
        }
        if let Some(reading) = c["regime_reading"].as_str() {
            let _ = write!(measured, " [{reading} reading]");
        }
        let _ = writeln!(
            s,
            "| `{}` | “{}” ({}) | {} | {} | {:.3} |",
            cell(&c["id"]),
            cell(&c["quote"]),
            cell(&c["figure"]),
            measured,
            if pass { "yes" } else { "**no**" },
            c["distance"].as_f64().unwrap_or(f64::NAN)
        );
    }
    let sum = &evaluation["summary"];
    let _ = write!(
        s,
        "\n{} of {} claims hold, {} of {} groups; summed distance {:.3} ({} profile, regime reading {}).\n",
        sum["passed"],
        sum["claims"],
        sum["groups_passed"],
        sum["groups"],
        sum["total_distance"].as_f64().unwrap_or(f64::NAN),
        evaluation["profile"].as_str().unwrap_or("?"),
        evaluation["readings"]["regime"].as_str().unwrap_or("?"),
    );
    s
}

/// The groups of claims against several evaluations (the paper's set and the named
/// sets, `paper/sets/`): one row per group, one column per evaluation; a cell says
/// whether the group holds and how many of its claims pass. `columns` are
/// `(name, evaluation JSON)` as `bearing claims` writes it to its output.
pub fn sets_table(columns: &[(&str, serde_json::Value)]) -> String {
    let mut s = String::from("| group |");
    for (name, _) in columns {
        let _ = write!(s, " `{name}` |");
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(columns.len()));
    s.push('\n');
    let groups: Vec<String> = columns
        .first()
        .and_then(|(_, e)| e["claims"].as_array())
        .into_iter()
        .flatten()
        .filter_map(|c| c["group"].as_str().map(str::to_string))
        .fold(Vec::new(), |mut v, g| {
            if !v.contains(&g) {
                v.push(g);
            }
            v
        });
    for g in &groups {
        let _ = write!(s, "| {g} |");
        for (_, e) in columns {
            let of_group: Vec<&serde_json::Value> = e["claims"]
                .as_array()
                .into_iter()
                .flatten()
                .filter(|c| c["group"].as_str() == Some(g))
                .collect();
            let pass = of_group
                .iter()
                .filter(|c| c["pass"].as_bool() == Some(true))
                .count();
            let verdict = if pass == of_group.len() {
                "**holds**"
            } else {
                "no"
            };
            let _ = write!(s, " {verdict} ({pass}/{}) |", of_group.len());
        }
        s.push('\n');
    }
    s.push_str("| claims / groups |");
    for (_, e) in columns {
        let sum = &e["summary"];
        let _ = write!(
            s,
            " {}/{} claims, {}/{} groups |",
            sum["passed"], sum["claims"], sum["groups_passed"], sum["groups"]
        );
    }
    s.push_str("\n| regime reading |");
    for (_, e) in columns {
        let _ = write!(s, " {} |", e["readings"]["regime"].as_str().unwrap_or("?"));
    }
    s.push('\n');
    s
}

/// Markers around the generated sets table in `paper/CALIBRATION.md`.
pub const SETS_BEGIN: &str = "<!-- sets table: generated from paper/claims.json and paper/sets/*.claims.json; do not edit -->";
/// The marker after the generated sets table ([`SETS_BEGIN`] is the one before).
pub const SETS_END: &str = "<!-- end of sets table -->";

/// Markers around the generated table in `paper/REPRODUCTION.md`.
pub const TABLE_BEGIN: &str =
    "<!-- claims table: generated from paper/claims.json; do not edit -->";
/// The marker after the generated claims table ([`TABLE_BEGIN`] is the one before).
pub const TABLE_END: &str = "<!-- end of claims table -->";

/// `report` with the text between the markers replaced by `table`; `None` when the
/// markers are missing.
pub fn replace_table(report: &str, table: &str) -> Option<String> {
    replace_between(report, TABLE_BEGIN, TABLE_END, table)
}

/// `text` with what lies between the markers `begin` and `end` replaced by `table`.
pub fn replace_between(text: &str, begin: &str, end: &str, table: &str) -> Option<String> {
    let start = text.find(begin)? + begin.len();
    let stop = text[start..].find(end)? + start;
    Some(format!("{}\n{}{}", &text[..start], table, &text[stop..]))
}

/// Markers around the generated verdict in `paper/REPRODUCTION.md`.
pub const VERDICT_BEGIN: &str =
    "<!-- verdict: generated from paper/claims.json and paper/sets/*.claims.json; do not edit -->";
/// The marker after the generated verdict ([`VERDICT_BEGIN`] is the one before).
pub const VERDICT_END: &str = "<!-- end of verdict -->";

/// Markers around the generated model facts in `paper/REPRODUCTION.md`.
pub const FACTS_BEGIN: &str =
    "<!-- model facts: generated from paper/params.toml and paper/sets/*.toml; do not edit -->";
/// The marker after the generated model facts ([`FACTS_BEGIN`] is the one before).
pub const FACTS_END: &str = "<!-- end of model facts -->";

fn claims_of(e: &serde_json::Value) -> impl Iterator<Item = &serde_json::Value> {
    e["claims"].as_array().into_iter().flatten()
}

/// The verdict over several evaluations (`(name, evaluation JSON)`, the paper's set
/// first): each set's claims and groups, the best, which groups and claims some set
/// holds and which none does, and the assumptions the claims make.
pub fn verdict_block(columns: &[(&str, serde_json::Value)]) -> String {
    let mut s = String::from(
        "| set | regime reading | claims that hold | groups that hold |\n|---|---|---|---|\n",
    );
    let count = |e: &serde_json::Value, key: &str| e["summary"][key].as_u64().unwrap_or(0);
    for (name, e) in columns {
        let _ = writeln!(
            s,
            "| `{name}` | {} | {} of {} | {} of {} |",
            e["readings"]["regime"].as_str().unwrap_or("?"),
            count(e, "passed"),
            count(e, "claims"),
            count(e, "groups_passed"),
            count(e, "groups"),
        );
    }
    // Best: most groups, then most claims (the calibration ranks by claims first; a
    // reader asks about figures first). Ties keep the first.
    if let Some((name, e)) = columns.iter().reduce(|best, c| {
        let key = |e: &serde_json::Value| (count(e, "groups_passed"), count(e, "passed"));
        if key(&c.1) > key(&best.1) {
            c
        } else {
            best
        }
    }) {
        let _ = writeln!(
            s,
            "\nMost figure groups: `{name}`, {} of {} groups and {} of {} claims.",
            count(e, "groups_passed"),
            count(e, "groups"),
            count(e, "passed"),
            count(e, "claims"),
        );
    }
    let groups: Vec<String> = columns
        .first()
        .map(|(_, e)| {
            claims_of(e)
                .filter_map(|c| c["group"].as_str().map(str::to_string))
                .fold(Vec::new(), |mut v, g| {
                    if !v.contains(&g) {
                        v.push(g);
                    }
                    v
                })
        })
        .unwrap_or_default();
    let holds_group = |e: &serde_json::Value, g: &str| {
        e["groups"]
            .as_array()
            .into_iter()
            .flatten()
            .any(|x| x["group"].as_str() == Some(g) && x["pass"].as_bool() == Some(true))
    };
    let (some, none): (Vec<&String>, Vec<&String>) = groups
        .iter()
        .partition(|g| columns.iter().any(|(_, e)| holds_group(e, g)));
    let names = |v: &[&String]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.iter().map(|g| g.as_str()).collect::<Vec<_>>().join(", ")
        }
    };
    let _ = writeln!(
        s,
        "Groups held by at least one set: {} ({} of {}). Held by none: {}.",
        names(&some),
        some.len(),
        groups.len(),
        names(&none)
    );
    let ids: Vec<(String, String)> = columns
        .first()
        .map(|(_, e)| {
            claims_of(e)
                .map(|c| {
                    (
                        c["id"].as_str().unwrap_or("").to_string(),
                        c["paper"].as_str().unwrap_or("").to_string(),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let never: Vec<String> = ids
        .iter()
        .filter(|(id, _)| {
            !columns.iter().any(|(_, e)| {
                claims_of(e)
                    .any(|c| c["id"].as_str() == Some(id) && c["pass"].as_bool() == Some(true))
            })
        })
        .map(|(id, paper)| format!("`{id}` ({paper})"))
        .collect();
    let _ = writeln!(
        s,
        "\nClaims no set makes hold ({} of {}): {}.",
        never.len(),
        ids.len(),
        if never.is_empty() {
            "none".to_string()
        } else {
            never.join("; ")
        }
    );
    let mut assumptions: Vec<(String, Vec<String>)> = vec![];
    for c in columns
        .first()
        .map(|(_, e)| claims_of(e).collect::<Vec<_>>())
        .unwrap_or_default()
    {
        if let Some(a) = c["assumption"].as_str() {
            let id = c["id"].as_str().unwrap_or("").to_string();
            match assumptions.iter_mut().find(|(x, _)| x == a) {
                Some((_, v)) => v.push(id),
                None => assumptions.push((a.to_string(), vec![id])),
            }
        }
    }
    if !assumptions.is_empty() {
        s.push_str("\nWhat the claims assume that the paper does not say:\n");
        for (a, ids) in assumptions {
            let ids: Vec<String> = ids.iter().map(|i| format!("`{i}`")).collect();
            let _ = writeln!(s, "- {a} ({}).", ids.join(", "));
        }
    }
    s
}

/// Facts of the model under each parameter set, computed here so that the report's
/// prose has numbers to point at: Bn, the static ball load net of the support, the
/// linearised natural frequencies at 1200 rpm (cage-averaged, `bearing modes`), and
/// the size of the difference between the two contact models for a deflection of
/// one radial clearance.
pub fn facts_block(sets: &[(&str, &Params)]) -> String {
    use bearing_core::dynamics::modes;
    use bearing_core::model::RotorBearing;
    let mut s = String::from(
        "| set | Bn | radial clearance c_r | load W | support K | W − K·c_r | modes at 1200 rpm (ζ) | model difference for a deflection c_r |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (name, params) in sets {
        let mut p = (*params).clone();
        p.operating.speed_rpm = 1200.0;
        let m = RotorBearing::from_params(&p);
        let c_r = m.bearing.gap / 2.0;
        let modes_text = match modes::modes(&m) {
            Ok(md) => md
                .modes
                .iter()
                .map(|x| format!("{:.1} Hz ({:.3})", x.natural_hz, x.damping_ratio))
                .collect::<Vec<_>>()
                .join(", "),
            Err(e) => format!("none ({e})"),
        };
        // The improved and the traditional deformations differ at second order:
        // |q_perp|^2 / (2 r_mean) for a displacement q_perp across the ball's line.
        let diff = c_r * c_r / (2.0 * m.bearing.r_mean);
        let _ = writeln!(
            s,
            "| `{name}` | {:.4} | {:.2} µm | {:.2} N | {} N/m | {:.2} N | {modes_text} | {:.3} nm ({:.1e} of c_r) |",
            m.bearing.bn(),
            c_r * 1e6,
            m.load,
            sig(m.stiffness),
            m.load - m.stiffness * c_r,
            diff * 1e9,
            diff / c_r,
        );
    }
    s
}

/// `x` for a table cell: `0` for zero; in scientific notation with four
/// significant digits (`1.090e6`) when `|x| >= 1e5` or `|x| < 1e-2`; otherwise
/// with four decimals, trailing zeros kept (`2421.0000`). Not the calibration
/// report's `short_number`, which drops them (`0.706`): each committed report has
/// its own form.
fn sig(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e5 || x.abs() < 1e-2 {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}
