//! `bearing figures`: every figure of the paper, and a few beyond it, as SVG with the
//! data behind it (CSV) and a provenance record (JSON).
//!
//! Each figure has exactly one generator (one function in this folder), reads its
//! spec (ranges, steps, transients, samples) from `figures/specs.toml` under the
//! chosen [`Profile`], calls the model and the analysis, and returns a [`Rendered`]:
//! the SVG, the CSV and what the provenance record should say beyond the common
//! fields. [`run`] writes the three files atomically ([`bearing_campaign::io::write_atomic`]):
//! a figure whose generator fails leaves its earlier files untouched.
//!
//! All three are deterministic (no time, no path, no machine in them): the same spec
//! and program give them byte for byte. Wall times, thread counts, the host and the
//! git revision go to the run log beside them instead (`record`).
//!
//! | id | paper | generator |
//! |---|---|---|
//! | fig01, fig02 | Figs. 1-2 | `schematic` |
//! | fig03, fig05-fig10 | Figs. 3, 5-10 | `response` |
//! | fig04, fig11-fig13 | Figs. 4, 11-13 | `bifurcation` |
//! | fig14-fig19 | beyond the paper | `bifurcation` |
//! | fig20 | beyond the paper: the calibration's conflict matrix | `conflicts` |
//! | fig21-fig23 | beyond the paper: localized defects, envelope analysis | `defects` |
//! | fig24 | beyond the paper: the paper-profile regime map (committed data) | `bifurcation` |
//! | fig25 | beyond the paper: the Campbell diagram (modes against speed) | `campbell` |
//! | fig26, fig27 | beyond the paper: the kurtogram, the diagnosis benchmark's confusion matrix (committed runs) | [`diagnosis`] |
//!
//! The generators draw what [`bearing_core::dynamics`] measured; the drawing kits are
//! `render` (canvas, font, text with subscripts, palette), `plot` (charts: axes,
//! lines, labelled peaks, S/U shading, legends) and `sheet` (the schematics'
//! model-coordinate drawing).

pub(crate) mod bifurcation;
pub(crate) mod campbell;
pub(crate) mod classes;
pub(crate) mod conflicts;
pub(crate) mod defects;
pub mod diagnosis;
pub(crate) mod error;
pub(crate) mod labels;
pub(crate) mod plot;
pub(crate) mod plot_error;
pub(crate) mod record;
pub(crate) mod render;
pub(crate) mod response;
pub(crate) mod schematic;
pub(crate) mod sections;
pub(crate) mod sheet;
pub(crate) mod spec;
pub mod user;

pub use error::{chain, DataError, FigureError, Result};
pub use record::{RUN_LOG, VOLATILE_KEYS};
pub use render::{rasterize, rasterize_png};

use record::LogEntry;

use bearing_core::config::Params;
use serde_json::{Map, Value};
use std::fmt;
use std::path::PathBuf;
use std::time::{Duration, Instant};

pub use crate::Profile;

/// What `bearing figures` was asked to do.
#[derive(Debug, Clone)]
pub struct Options {
    /// How long and fine the runs are.
    pub profile: Profile,
    /// Figure ids to make (`fig04`, ...); empty means all.
    pub only: Vec<String>,
    /// Output directory (created if missing).
    pub out: PathBuf,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            profile: Profile::Paper,
            only: Vec::new(),
            out: PathBuf::from("figures"),
        }
    }
}

/// One figure: its stable id, the paper's figure it reproduces, and its generator.
#[derive(Clone, Copy)]
pub struct Figure {
    /// The figure's stable id (`fig04`): its files' stem and its key in
    /// `figures/specs.toml`.
    pub id: &'static str,
    /// "Fig. 4", or "beyond the paper".
    pub paper: &'static str,
    /// # Errors
    ///
    /// An empty CSV, one without the `kind` and `called` columns, or a row whose
    /// kinds are not ones of the matrix ([`DataError`]).
    ///
    pub title: &'static str,
    /// Draws it.
    pub generate: fn(&Ctx) -> Result<Rendered>,
}

impl fmt::Debug for Figure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Figure").field("id", &self.id).finish()
    }
}

/// What a generator is given: its merged spec, the parameter set, and a progress hook.
pub struct Ctx<'a> {
    /// The figure's id.
    pub id: &'static str,
    /// The runs' profile.
    pub profile: Profile,
    /// The figure's entry in `figures/specs.toml`, profile merged.
    pub table: toml::Table,
    /// The paper's parameter set (`paper/params.toml`); a spec's `set` overrides are
    /// applied by the generator that reads them.
    pub params: Params,
    progress: &'a (dyn Fn(usize, usize) + Sync),
}

impl Ctx<'_> {
    /// The merged spec as the generator's typed struct.
    /// # Errors
    ///
    /// A field missing, of the wrong type or not known ([`FigureError`]).
    ///
    pub fn spec<T: serde::de::DeserializeOwned>(&self) -> Result<T> {
        spec::typed(self.id, self.profile, &self.table)
    }

    /// Report `done` of `total` units of work (shown on a terminal only).
    pub fn progress(&self, done: usize, total: usize) {
        (self.progress)(done, total);
    }

    /// The progress hook, for passing on to a sweep.
    pub(crate) fn progress_hook(&self) -> &(dyn Fn(usize, usize) + Sync) {
        self.progress
    }

    /// The paper's set with `KEY=VALUE` overrides.
    /// # Errors
    ///
    /// An override that is not a `KEY=VALUE` the parameter table takes
    /// ([`FigureError::Overrides`]).
    ///
    pub fn params_with(&self, sets: &[String]) -> Result<Params> {
        self.params
            .with_overrides(sets)
            .map_err(|source| FigureError::Overrides {
                id: self.id,
                source,
            })
    }
}

/// A generator's output: the drawing, its data, and what the provenance adds.
#[derive(Debug, Clone, Default)]
pub struct Rendered {
    /// The figure, as SVG.
    pub svg: String,
    /// The plotted data; first line a header with units.
    pub csv: String,
    /// One or two sentences for the README and the provenance record.
    pub caption: String,
    /// Figure-specific provenance: parameters, solver statistics, measured values.
    pub provenance: Map<String, Value>,
}

/// What [`run`] did for one figure.
#[derive(Debug, Clone)]
pub struct FigureReport {
    /// The figure's id.
    pub id: &'static str,
    /// The files written, SVG first.
    pub files: Vec<PathBuf>,
    /// The time it took.
    pub wall: Duration,
}

/// What [`run`] did.
#[derive(Debug, Clone)]
pub struct Report {
    /// The runs' profile.
    pub profile: Profile,
    /// The output directory.
    pub out: PathBuf,
    /// Each figure made, in the order of [`figures`].
    pub figures: Vec<FigureReport>,
    /// The time all of it took.
    pub wall: Duration,
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for r in &self.figures {
            writeln!(
                f,
                "{}  {:6.2} s  {}",
                r.id,
                r.wall.as_secs_f64(),
                r.files
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )?;
        }
        write!(
            f,
            "{} figures ({} profile) in {:.1} s wall, written to {}",
            self.figures.len(),
            self.profile,
            self.wall.as_secs_f64(),
            self.out.display()
        )
    }
}

/// One registry entry.
const fn fig(
    id: &'static str,
    paper: &'static str,
    title: &'static str,
    generate: fn(&Ctx) -> Result<Rendered>,
) -> Figure {
    Figure {
        id,
        paper,
        title,
        generate,
    }
}

/// The registry: one id, one generator, in id order.
static FIGURES: [Figure; 27] = [
    fig(
        "fig01",
        "Fig. 1",
        "Traditional vs improved contact geometry",
        schematic::fig01,
    ),
    fig(
        "fig02",
        "Fig. 2",
        "The non-collinear contact of one ball",
        schematic::fig02,
    ),
    fig(
        "fig03",
        "Fig. 3",
        "Improved vs traditional model: time history and spectrum",
        response::fig03,
    ),
    fig(
        "fig04",
        "Fig. 4",
        "Bifurcation diagram: Y vs speed",
        bifurcation::fig04,
    ),
    fig(
        "fig05",
        "Fig. 5",
        "Periodic, quasi-periodic and chaotic responses at 900, 1980, 4980 rpm",
        response::fig05,
    ),
    fig(
        "fig06",
        "Fig. 6",
        "Pure VC vibration at 280 rpm",
        response::fig06,
    ),
    fig("fig07", "Fig. 7", "Spectrum at 1200 rpm", response::fig07),
    fig("fig08", "Fig. 8", "Spectrum at 1600 rpm", response::fig08),
    fig("fig09", "Fig. 9", "Spectrum at 1800 rpm", response::fig09),
    fig("fig10", "Fig. 10", "Spectrum at 2000 rpm", response::fig10),
    fig(
        "fig11",
        "Fig. 11",
        "Bifurcation diagram: Y vs gap",
        bifurcation::fig11,
    ),
    fig(
        "fig12",
        "Fig. 12",
        "Bifurcation diagram: Y vs eccentricity",
        bifurcation::fig12,
    ),
    fig(
        "fig13",
        "Fig. 13",
        "Bifurcation diagram: Y vs rotor mass",
        bifurcation::fig13,
    ),
    fig(
        "fig14",
        "beyond the paper",
        "Regime map: speed x gap",
        bifurcation::fig14,
    ),
    fig(
        "fig15",
        "beyond the paper",
        "Up- and down-sweeps overlaid (hysteresis)",
        bifurcation::fig15,
    ),
    fig(
        "fig16",
        "beyond the paper",
        "Traditional vs improved model: bifurcation diagrams",
        bifurcation::fig16,
    ),
    fig(
        "fig17",
        "beyond the paper (Fig. 11, alternative set)",
        "Bifurcation diagram: Y vs gap with support stiffness 1e5 N/m",
        bifurcation::fig17,
    ),
    fig(
        "fig18",
        "beyond the paper (Fig. 4, alternative set)",
        "Bifurcation diagram: Y vs speed with support stiffness 1e5 N/m",
        bifurcation::fig18,
    ),
    fig(
        "fig19",
        "beyond the paper",
        "Regime map: speed x damping",
        bifurcation::fig19,
    ),
    fig(
        "fig20",
        "beyond the paper (calibration)",
        "Conflict matrix of the claims over a calibration search",
        conflicts::fig20,
    ),
    fig(
        "fig21",
        "beyond the paper (defects)",
        "Healthy vs outer, inner, ball spall: acceleration and its spectrum",
        defects::fig21,
    ),
    fig(
        "fig22",
        "beyond the paper (defects)",
        "Healthy vs outer, inner, ball spall: envelope spectra, lines labelled",
        defects::fig22,
    ),
    fig(
        "fig23",
        "beyond the paper (defects)",
        "The envelope's defect line against speed",
        defects::fig23,
    ),
    fig(
        "fig24",
        "beyond the paper",
        "Regime map: speed x gap, 50 rpm x 1 um (committed map)",
        bifurcation::fig24,
    ),
    fig(
        "fig25",
        "beyond the paper (modes)",
        "Campbell diagram: natural frequencies and excitation lines against speed",
        campbell::fig25,
    ),
    fig(
        "fig26",
        "beyond the paper (diagnosis)",
        "Kurtogram of a spalled 6205: the envelope's band",
        diagnosis::fig26,
    ),
    fig(
        "fig27",
        "beyond the paper (diagnosis)",
        "Confusion matrix of the diagnosis benchmark (committed runs)",
        diagnosis::fig27,
    ),
];

/// Every figure, in id order.
pub fn figures() -> &'static [Figure] {
    &FIGURES
}

/// The figures `only` names, in id order; all when `only` is empty.
///
/// # Errors
/// [`FigureError::UnknownFigure`] for an id that is not one of [`figures`] (bad
/// input), listing the valid ones.
pub fn select(only: &[String]) -> Result<Vec<Figure>> {
    let all = figures();
    for id in only {
        if !all.iter().any(|f| f.id == id) {
            return Err(FigureError::UnknownFigure {
                id: id.clone(),
                valid: all.iter().map(|f| f.id).collect::<Vec<_>>().join(", "),
            });
        }
    }
    Ok(all
        .iter()
        .filter(|f| only.is_empty() || only.iter().any(|id| id == f.id))
        .copied()
        .collect())
}

/// Run one generator with the embedded specs, writing nothing. For tests and for
/// callers that want the SVG in memory.
/// # Errors
///
/// The embedded specs do not read, or the generator fails ([`FigureError`]).
///
pub fn render(fig: &Figure, profile: Profile) -> Result<Rendered> {
    let specs = spec::Specs::embedded()?;
    render_with(fig, profile, &specs, &|_, _| {})
}

fn render_with(
    fig: &Figure,
    profile: Profile,
    specs: &spec::Specs,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Rendered> {
    let mut table = specs.merged(fig.id, profile)?;
    // `params = "NAME"`: the figure is drawn with a named set (paper/sets/), not the
    // paper's; the provenance says which.
    let set_name = match table.remove("params") {
        Some(toml::Value::String(name)) => Some(name),
        Some(value) => return Err(FigureError::SetName { id: fig.id, value }),
        None => None,
    };
    let params = match &set_name {
        Some(name) => bearing_core::config::sets::named(name)
            .map_err(|source| FigureError::Set { id: fig.id, source })?,
        None => Params::paper(),
    };
    let ctx = Ctx {
        id: fig.id,
        profile,
        table,
        params,
        progress,
    };
    let mut rendered = (fig.generate)(&ctx).map_err(|e| FigureError::Generator {
        id: fig.id,
        title: fig.title,
        source: Box::new(e),
    })?;
    if let Some(name) = set_name {
        rendered.provenance.insert(
            "parameter_set".into(),
            Value::String(format!("paper/sets/{name}.toml")),
        );
    }
    Ok(rendered)
}

/// What [`run_observed`] tells while it works, from the threads that draw the figures:
/// a figure started, how much of its work is done, it finished. The library draws
/// no progress bar; the binary's observer does, on a terminal.
pub trait Observer: Sync {
    /// Figure `id` has started.
    fn started(&self, _id: &'static str) {}
    /// Figure `id` has done `done` of `total` units of its work.
    fn progress(&self, _id: &'static str, _done: usize, _total: usize) {}
    /// Figure `id` is written (or has failed).
    fn finished(&self, _id: &'static str) {}
}

/// The observer that is told nothing.
pub struct Silent;

impl Observer for Silent {}

/// Make the figures `opts` asks for and write them under `opts.out`.
///
/// # Errors
/// An unknown figure id ([`FigureError::UnknownFigure`]), an output that cannot be written, or a
/// figure whose generator failed (the others are still written).
pub fn run(opts: &Options) -> Result<Report> {
    run_observed(opts, &Silent)
}

/// [`run`], telling `observer` how the work goes.
///
/// # Errors
/// As [`run`].
pub fn run_observed(opts: &Options, observer: &dyn Observer) -> Result<Report> {
    let figs = select(&opts.only)?;
    run_figures(opts, &figs, observer)
}

/// [`run`] on an explicit list of figures (a test passes one whose generator fails).
///
/// # Errors
/// As [`run`].
pub fn run_figures(opts: &Options, figs: &[Figure], observer: &dyn Observer) -> Result<Report> {
    use rayon::prelude::*;
    let start = Instant::now();
    let specs = spec::Specs::embedded()?;
    // Read once, before any output: the revision the run started from.
    let _ = bearing_campaign::provenance::git_revision();
    // Every figure's files are checked and locked before any is computed.
    let outputs = record::prepare_outputs(&opts.out, figs)?;
    // Figures are independent; run them in parallel (a sweep inside one also uses
    // rayon, and work stealing balances the two). Results come back in id order.
    let results: Vec<(Figure, Result<(FigureReport, LogEntry)>)> = figs
        .par_iter()
        .zip(outputs.into_par_iter())
        .map(|(fig, files)| {
            observer.started(fig.id);
            let hook = |done: usize, total: usize| observer.progress(fig.id, done, total);
            let t0 = Instant::now();
            let out = render_with(fig, opts.profile, &specs, &hook).and_then(|r| {
                let wall = t0.elapsed();
                let (files, volatile) = record::write_figure(files, fig, opts.profile, &r, &specs)?;
                let id = fig.id;
                Ok((
                    FigureReport { id, files, wall },
                    LogEntry { id, wall, volatile },
                ))
            });
            observer.finished(fig.id);
            (*fig, out)
        })
        .collect();
    let mut report = Report {
        profile: opts.profile,
        out: opts.out.clone(),
        figures: Vec::new(),
        wall: Duration::ZERO,
    };
    let (mut log, mut failures) = (Vec::new(), Vec::new());
    for (fig, r) in results {
        match r {
            Ok((fr, entry)) => {
                report.figures.push(fr);
                log.push(entry);
            }
            Err(e) => failures.push((fig.id, e)),
        }
    }
    if !log.is_empty() {
        record::update_run_log(&opts.out, opts.profile, &log)?;
    }
    report.wall = start.elapsed();
    if !failures.is_empty() {
        return Err(FigureError::Failed {
            total: figs.len(),
            failures,
        });
    }
    Ok(report)
}

/// A CSV line from already formatted fields.
pub(crate) fn csv_line(out: &mut String, fields: &[String]) {
    out.push_str(&fields.join(","));
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_figure_ids_are_listed_with_the_valid_ones() {
        let err = select(&["fig99".to_string()]).unwrap_err();
        assert!(matches!(err, FigureError::UnknownFigure { .. }), "{err:?}");
        let e = err.to_string();
        assert!(
            e.contains("fig99") && e.contains("fig01") && e.contains("fig13"),
            "{e}"
        );
        assert_eq!(select(&["fig04".into(), "fig02".into()]).unwrap().len(), 2);
        assert_eq!(select(&[]).unwrap().len(), figures().len());
    }

    #[test]
    fn every_figure_has_a_spec_for_both_profiles() {
        let specs = spec::Specs::embedded().unwrap();
        for f in figures() {
            for p in [Profile::Quick, Profile::Paper] {
                specs.merged(f.id, p).unwrap();
            }
        }
    }

    #[test]
    fn profile_parses() {
        assert_eq!("quick".parse::<Profile>(), Ok(Profile::Quick));
        assert!("fast"
            .parse::<Profile>()
            .unwrap_err()
            .to_string()
            .contains("quick"));
    }
}
