//! fig20 (beyond the paper): the conflict matrix of a calibration search. Cell (i, j)
//! counts the evaluated parameter sets that passed both claim i and claim j (the
//! diagonal: claim i alone); a red cell is a pair no evaluated set passed together,
//! a conflict the search never resolved. Drawn from the committed copy of a search's
//! `conflicts.csv` (`paper/calibration/conflicts.csv`, written by `bearing calibrate`).

use super::render::{self, palette, plot_err};
use super::{Ctx, Rendered};
use crate::figures::{DataError, Result};
use plotters::prelude::*;
use serde::Deserialize;
use serde_json::json;

/// The committed conflict matrix, compiled in like the specs.
pub(crate) const CONFLICTS_CSV: &str = include_str!("../../../../paper/calibration/conflicts.csv");

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConflictSpec {
    /// Where the matrix came from, for the caption.
    source: String,
}

/// Claim ids and the matrix of `conflicts.csv` (`claim,<id>...` then one row per claim).
pub fn parse(csv: &str) -> Result<(Vec<String>, Vec<Vec<u64>>)> {
    let mut lines = csv.lines();
    let header = lines.next().ok_or(DataError::ConflictsEmpty)?;
    let ids: Vec<String> = header.split(',').skip(1).map(str::to_string).collect();
    let mut rows = vec![];
    for (i, line) in lines.enumerate() {
        let mut cells = line.split(',');
        let id = cells.next().unwrap_or("");
        if ids.get(i).map(String::as_str) != Some(id) {
            return Err(DataError::ConflictsOrder {
                row: i + 1,
                claim: id.to_string(),
            }
            .into());
        }
        let row: Vec<u64> = cells
            .map(|c| {
                c.parse().map_err(|_| DataError::ConflictsCell {
                    claim: id.to_string(),
                    cell: c.to_string(),
                })
            })
            .collect::<Result<_, _>>()?;
        if row.len() != ids.len() {
            return Err(DataError::ConflictsRowLength {
                claim: id.to_string(),
                cells: row.len(),
            }
            .into());
        }
        rows.push(row);
    }
    if rows.len() != ids.len() {
        return Err(DataError::ConflictsRows {
            rows: rows.len(),
            claims: ids.len(),
        }
        .into());
    }
    Ok((ids, rows))
}

/// A cell's colour: red for a pair never passed together, else blue by the count's
/// share of the largest count.
fn cell_color(count: u64, max: u64) -> RGBColor {
    if count == 0 {
        return palette::RED;
    }
    let t = count as f64 / max.max(1) as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + t * (f64::from(b) - f64::from(a))).round() as u8;
    RGBColor(mix(235, 0), mix(242, 90), mix(250, 160))
}

pub fn fig20(ctx: &Ctx) -> Result<Rendered> {
    let spec: ConflictSpec = ctx.spec()?;
    let (ids, m) = parse(CONFLICTS_CSV)?;
    let n = ids.len();
    let max = m.iter().flatten().copied().max().unwrap_or(0);
    let evaluations_hint = (0..n).map(|i| m[i][i]).max().unwrap_or(0);
    let (left, top, cell) = (330i32, 60i32, 30i32);
    let size = (
        (left + cell * n as i32 + 40) as u32,
        (top + cell * n as i32 + 80) as u32,
    );
    let svg = render::svg(size, |root| {
        let small = render::tick_font();
        root.draw_text(
            "pairs of claims passed together (red: never)",
            &render::label_font(),
            (left, 20),
        )
        .map_err(plot_err)?;
        for (i, id) in ids.iter().enumerate() {
            let y = top + cell * i as i32;
            root.draw_text(&format!("{id} {:>2}", i + 1), &small, (10, y + 8))
                .map_err(plot_err)?;
            root.draw_text(
                &format!("{}", i + 1),
                &small,
                (left + cell * i as i32 + 6, top - 20),
            )
            .map_err(plot_err)?;
            for (j, &count) in m[i].iter().enumerate() {
                let x = left + cell * j as i32;
                root.draw(&Rectangle::new(
                    [(x, y), (x + cell - 1, y + cell - 1)],
                    cell_color(count, max).filled(),
                ))
                .map_err(plot_err)?;
            }
        }
        root.draw_text(
            &format!("largest count {max}; each claim's passes on the diagonal"),
            &small,
            (left, top + cell * n as i32 + 20),
        )
        .map_err(plot_err)
    })?;
    let never = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .filter(|&(i, j)| m[i][j] == 0)
        .count();
    Ok(Rendered {
        svg,
        csv: CONFLICTS_CSV.to_string(),
        caption: format!(
            "Conflict matrix of {}: for each pair of the {n} claims, how many evaluated sets passed both; {never} of {} pairs were never passed together.",
            spec.source,
            n * (n - 1) / 2
        ),
        provenance: json!({
            "source": spec.source,
            "claims": n,
            "pairs_never_together": never,
            "most_passes_of_one_claim": evaluations_hint,
        })
        .as_object()
        .cloned()
        .unwrap_or_default(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::FigureError;

    #[test]
    fn the_committed_matrix_reads_and_is_symmetric() {
        let (ids, m) = parse(CONFLICTS_CSV).unwrap();
        assert!(!ids.is_empty());
        for (i, row) in m.iter().enumerate() {
            for (j, &count) in row.iter().enumerate() {
                assert_eq!(count, m[j][i]);
                assert!(
                    count <= row[i],
                    "a pair cannot pass more often than one claim"
                );
            }
        }
        let data = |csv: &str| match parse(csv) {
            Err(FigureError::Data(e)) => e,
            other => panic!("{csv:?}: {other:?}"),
        };
        assert_eq!(
            data("claim,a,b\na,1,0\n"),
            DataError::ConflictsRows { rows: 1, claims: 2 },
            "a missing row"
        );
        assert_eq!(
            data("claim,a\nb,1\n").to_string(),
            "conflicts.csv row 1: `b` is not column 1",
            "a row for another claim"
        );
        assert_eq!(
            data("claim,a\na,x\n"),
            DataError::ConflictsCell {
                claim: "a".into(),
                cell: "x".into()
            }
        );
        assert_eq!(data(""), DataError::ConflictsEmpty);
    }

    #[test]
    fn zero_is_red_and_counts_darken() {
        assert_eq!(cell_color(0, 10), palette::RED);
        assert!(cell_color(10, 10).0 < cell_color(1, 10).0);
    }
}
