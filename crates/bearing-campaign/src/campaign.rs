//! A sweep as a campaign ([`super::shard`]): its units are the warm-start blocks of
//! [`SweepSpec::blocks`], its outputs the Poincaré samples and the per-value table
//! (the CSVs of [`super::report`]), its provenance the sweep's identity with the
//! summed solver statistics ([`with_totals`], shared with the maps).
//!
//! `bearing sweep` without a shard computes every block here and assembles them
//! as a merge would, so its files are the merge's bytes whatever the shard count.

use crate::report::{samples_header, samples_rows, sweep_identity, table_header, table_rows};
use crate::shard::{Campaign, Piece};
use bearing_core::config::Params;
use bearing_core::dynamics::sweep::{run_blocks, PointResult, SweepError, SweepSpec};
use bearing_core::solver::Stats;
use serde_json::{json, Value};
use std::collections::BTreeMap;

/// The counts of a piece that are solver statistics (summed into the provenance's
/// `solver.statistics`); every other count goes to the provenance's top level.
const STAT_KEYS: [&str; 3] = ["accepted_steps", "rejected_steps", "rhs_evals"];

/// A piece's counts of solver work and of `what` (`points`, `cells`): `n` of them.
pub fn counts(stats: Stats, what: &str, n: usize) -> BTreeMap<String, u64> {
    BTreeMap::from([
        (STAT_KEYS[0].to_string(), stats.accepted_steps),
        (STAT_KEYS[1].to_string(), stats.rejected_steps),
        (STAT_KEYS[2].to_string(), stats.rhs_evals),
        (what.to_string(), n as u64),
    ])
}

/// The provenance of a finished campaign: its identity, the summed solver
/// statistics under `solver.statistics`, the other totals (`points`) beside them.
/// Deterministic: the wall times are in the run log, not here.
pub fn with_totals(identity: &Value, totals: &BTreeMap<String, u64>) -> Value {
    let mut v = identity.clone();
    let stats: serde_json::Map<String, Value> = STAT_KEYS
        .iter()
        .map(|k| (k.to_string(), json!(totals.get(*k).copied().unwrap_or(0))))
        .collect();
    v["solver"]["statistics"] = Value::Object(stats);
    for (k, n) in totals {
        if !STAT_KEYS.contains(&k.as_str()) {
            v[k] = json!(n);
        }
    }
    v
}

/// The sweep's campaign: blocks as units, the samples and table CSVs as outputs.
pub fn sweep_campaign(params: &Params, spec: &SweepSpec) -> Campaign {
    Campaign {
        command: "sweep".into(),
        unit: "block".into(),
        units: spec.blocks().len(),
        headers: vec![samples_header(spec), table_header(spec)],
        identity: sweep_identity(params, spec),
    }
}

/// The units and output headers [`sweep_campaign`] plans for the sweep its
/// `identity` describes (`identity.sweep`), for `bearing merge` to check a part's
/// campaign against (see [`crate::map::planned`]).
///
/// # Errors
/// `identity.sweep` is missing, is not a sweep spec, or its grid is one no sweep
/// may have (not finite, descending, more than the most values, no block size).
pub fn sweep_planned(identity: &Value) -> Result<(usize, Vec<String>), String> {
    let spec: SweepSpec = serde_json::from_value(identity["sweep"].clone())
        .map_err(|e| format!("identity.sweep is not a sweep's spec: {e}"))?;
    spec.check_plan().map_err(|e| {
        format!(
            "identity.sweep: {}",
            e.render(&bearing_core::naming::Fields)
        )
    })?;
    Ok((
        spec.blocks().len(),
        vec![samples_header(&spec), table_header(&spec)],
    ))
}

/// The piece of block `unit`: its points' sample rows and table rows.
fn piece(unit: usize, points: &[PointResult]) -> Piece {
    let stats = points
        .iter()
        .fold(Stats::default(), |acc, p| acc.merged(p.obs.stats));
    Piece {
        unit,
        texts: vec![samples_rows(points), table_rows(points)],
        counts: counts(stats, "points", points.len()),
    }
}

/// Compute the blocks `units` (indices into [`SweepSpec::blocks`], increasing) with
/// the sweep's own loop ([`run_blocks`], `lanes` blocks per thread) and write each
/// as a piece;
/// `progress(done, total)` as points finish. The spec must have been validated.
///
/// # Errors
/// The first point that fails.
pub fn sweep_pieces(
    params: &Params,
    spec: &SweepSpec,
    units: &[usize],
    lanes: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Piece>, SweepError> {
    let blocks = run_blocks(params, spec, units, lanes, progress)?;
    Ok(units
        .iter()
        .zip(&blocks)
        .map(|(&u, points)| piece(u, points))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::SweepReport;
    use crate::shard::assemble;
    use bearing_core::dynamics::poincare::SectionPeriod;
    use bearing_core::dynamics::sweep::{run_sweep, Direction, SweepParameter};

    /// 2000-3000 rpm by 250 both ways at a short transient, in blocks of 2.
    fn small_sweep() -> SweepSpec {
        SweepSpec {
            parameter: SweepParameter::SPEED,
            from: 2000.0,
            to: 3000.0,
            step: 250.0,
            direction: Direction::Both,
            transient_s: 0.05,
            samples: 20,
            section: SectionPeriod::Vc,
            block_size: 2,
            load_follows_weight: false,
        }
    }

    #[test]
    fn a_sweep_identity_plans_its_own_campaign_and_refuses_an_absurd_grid() {
        let params = Params::paper();
        let spec = small_sweep();
        let c = sweep_campaign(&params, &spec);
        assert_eq!(sweep_planned(&c.identity), Ok((c.units, c.headers.clone())));
        // A crafted identity whose grid would plan 1e303 blocks is refused before
        // any block is listed.
        let mut v = c.identity.clone();
        v["sweep"]["step"] = json!(1e-300);
        let e = sweep_planned(&v).unwrap_err();
        assert!(e.contains("identity.sweep") && e.contains("step"), "{e}");
        v["sweep"] = json!("none");
        assert!(sweep_planned(&v)
            .unwrap_err()
            .contains("not a sweep's spec"));
    }

    #[test]
    fn assembled_blocks_are_the_sweep_s_own_reports() {
        // The reference is `run_sweep` and its reports, the path the figures use:
        // the campaign's assembly of all blocks must give the same bytes and the
        // same statistics.
        let params = Params::paper();
        let spec = small_sweep();
        let r = run_sweep(&params, &spec, 1, &|_, _| {}).unwrap();
        let c = sweep_campaign(&params, &spec);
        assert_eq!(c.units, 6);
        let all: Vec<usize> = (0..c.units).collect();
        let pieces = sweep_pieces(&params, &spec, &all, 4, &|_, _| {}).unwrap();
        let a = assemble(&c, &pieces);
        assert_eq!(a.texts, vec![r.samples_csv(), r.table_csv()]);
        let mut want = r.provenance_json();
        want["solver"]["statistics"]
            .as_object_mut()
            .unwrap()
            .remove("wall_s");
        for k in ["threads", "wall_s"] {
            want.as_object_mut().unwrap().remove(k);
        }
        assert_eq!(with_totals(&c.identity, &a.totals), want);
    }
}
