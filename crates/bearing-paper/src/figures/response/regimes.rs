//! Fig. 5: periodic, quasi-periodic and chaotic responses, one column per speed:
//! (a-c) Y from rest, (d-f) the steady state, (g-i) its spectrum, (j-l) the Poincaré
//! section (once per VC period unless the spec says otherwise).

use super::panels;
use super::{
    black, decimated, marks, push_series, run_json, section_points, spectrum_points, tail,
    ResponseSpec, LONG_HEADER,
};
use crate::figures::plot::{Area, PeakMark};
use crate::figures::{render, sections};
use crate::figures::{Ctx, Rendered};
use crate::figures::{FigureError, Result};
use bearing_core::config::Params;
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::steady::SteadyRun;
use serde_json::{json, Map, Value};

/// Canvas, px: four rows (history from rest, steady state, spectrum, section) of
/// three columns (speeds).
const SIZE: (u32, u32) = (1500, 1560);
const ROWS: usize = 4;
const SPEEDS: usize = 3;

/// Panel letter of row `row`, column `col`: row by row, a-c on top.
fn letter(row: usize, col: usize) -> char {
    (b'a' + (row * SPEEDS + col) as u8) as char
}

/// One column of Fig. 5: a speed, its run, and what its four panels plot.
struct Column {
    speed: f64,
    params: Params,
    run: SteadyRun,
    /// Decimated Y from rest, and of the steady window (µm against s).
    full: Vec<(f64, f64)>,
    steady: Vec<(f64, f64)>,
    /// Spectrum up to `f_max_hz`, and its labelled lines.
    spectrum: Vec<(f64, f64)>,
    peaks: Vec<PeakMark>,
    /// Poincaré points (µm, mm/s), and the period they are taken at.
    section: Vec<(f64, f64)>,
    section_period: SectionPeriod,
}

impl Column {
    fn new(ctx: &Ctx, s: &ResponseSpec, speed: f64) -> Result<Column> {
        let (params, run) = s.run(ctx, speed, None)?;
        Ok(Column {
            full: decimated(&run.full),
            steady: decimated(&tail(&run.steady, s.window_s)),
            spectrum: spectrum_points(&run, s.f_max_hz),
            peaks: marks(&run, s),
            section: section_points(&run),
            section_period: s.section,
            speed,
            params,
            run,
        })
    }

    /// Its rows of the CSV, panel by panel.
    fn csv(&self, col: usize, csv: &mut String) {
        let v = self.speed;
        push_series(
            csv,
            &letter(0, col).to_string(),
            v,
            "t_s",
            "Y_um",
            &self.full,
        );
        push_series(
            csv,
            &letter(1, col).to_string(),
            v,
            "t_s",
            "Y_um",
            &self.steady,
        );
        let amp = "amplitude_um";
        push_series(
            csv,
            &letter(2, col).to_string(),
            v,
            "f_hz",
            amp,
            &self.spectrum,
        );
        let (y, dy) = ("Y_um", "dYdt_mm_per_s");
        push_series(csv, &letter(3, col).to_string(), v, y, dy, &self.section);
    }

    /// Its four panels, in column `col` of the grid `panels` (row-major).
    fn draw(&self, root: &Area, panels: &[Area], col: usize, f_max: f64) -> Result<()> {
        let at = |row: usize| &panels[row * SPEEDS + col];
        let note = format!("{} rpm", self.speed);
        panels::history(root, at(0), &[black(&self.full)], letter(0, col), &note)?;
        panels::history(root, at(1), &[black(&self.steady)], letter(1, col), &note)?;
        let spectrum = [black(&self.spectrum)];
        panels::spectrum(
            root,
            at(2),
            &spectrum,
            &self.peaks,
            f_max,
            letter(2, col),
            "",
        )?;
        panels::section(
            root,
            at(3),
            &self.section,
            letter(3, col),
            &self.section_note(),
        )
    }

    /// "900 rpm, period-1" and, below it, how many points one forcing period puts
    /// in this section, so that seven points do not read as period-7.
    fn section_note(&self) -> String {
        let head = format!("{} rpm, {}", self.speed, self.run.obs.regime);
        match sections::reading(&self.params, self.section_period) {
            Some(r) => format!("{head}\n{r}"),
            None => head,
        }
    }
}

/// Fig. 5: at three speeds, (a-c) the full history from rest, (d-f) the steady state,
/// (g-i) its spectrum, (j-l) the Poincaré section (VC period).
pub fn fig05(ctx: &Ctx) -> Result<Rendered> {
    let s: ResponseSpec = ctx.spec()?;
    if s.speeds_rpm.len() != SPEEDS {
        return Err(FigureError::SpecNeeds {
            id: ctx.id,
            field: "speeds_rpm",
            needs: "takes three speeds",
        });
    }
    let mut columns = Vec::new();
    for (k, &speed) in s.speeds_rpm.iter().enumerate() {
        columns.push(Column::new(ctx, &s, speed)?);
        ctx.progress(k + 1, SPEEDS);
    }
    let mut csv = String::from(LONG_HEADER);
    for (col, c) in columns.iter().enumerate() {
        c.csv(col, &mut csv);
    }
    let svg = render::svg(SIZE, |root| {
        let panels = root.split_evenly((ROWS, SPEEDS));
        for (col, c) in columns.iter().enumerate() {
            c.draw(root, &panels, col, s.f_max_hz)?;
        }
        Ok(())
    })?;
    Ok(Rendered {
        svg,
        csv,
        caption: caption(&columns),
        provenance: provenance(&columns, &s),
    })
}

fn caption(columns: &[Column]) -> String {
    let speeds: Vec<String> = columns.iter().map(|c| c.speed.to_string()).collect();
    let regimes: Vec<String> = columns
        .iter()
        .map(|c| format!("{} rpm {}", c.speed, c.run.obs.regime))
        .collect();
    let reading = columns
        .first()
        .and_then(|c| sections::reading(&c.params, c.section_period))
        .map(|r| format!(" ({r})"))
        .unwrap_or_default();
    format!(
        "Responses at {} rpm: (a-c) Y from rest, (d-f) the steady state, (g-i) its spectrum, \
         (j-l) the Poincaré section once per VC period{reading}. Classified: {}.",
        speeds.join(", "),
        regimes.join("; ")
    )
}

/// The first column's parameters (the others differ in speed only) and every run.
fn provenance(columns: &[Column], s: &ResponseSpec) -> Map<String, Value> {
    let mut prov = Map::new();
    prov.insert("params".into(), json!(columns.first().map(|c| &c.params)));
    prov.insert(
        "runs".into(),
        Value::Array(
            columns
                .iter()
                .map(|c| run_json(c.speed, &c.run, s))
                .collect(),
        ),
    );
    prov
}
