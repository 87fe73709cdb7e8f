//! `bearing figures`: every figure of the paper, and a few beyond it, as SVG with the
//! data behind it (CSV) and a provenance record (JSON).
//!
//! Each figure has exactly one generator (one function in this folder), reads its
//! spec (ranges, steps, transients, samples) from `figures/specs.toml` under the
//! chosen [`Profile`], calls the model and the analysis, and returns a [`Rendered`]:
//! the SVG, the CSV and what the provenance record should say beyond the common
//! fields. [`run`] writes the three files atomically ([`crate::io::write_atomic`]):
//! a figure whose generator fails leaves its earlier files untouched.
//!
//! The SVG is deterministic (no time, no path, no machine in it): the same spec and
//! program give it byte for byte. Wall time and the git revision go in the JSON only.
//!
//! | id | paper | generator |
//! |---|---|---|
//! | fig01, fig02 | Figs. 1-2 | [`schematic`] |
//! | fig03, fig05-fig10 | Figs. 3, 5-10 | [`response`] |
//! | fig04, fig11-fig13 | Figs. 4, 11-13 | [`bifurcation`] |
//! | fig14-fig19 | beyond the paper | [`bifurcation`] |

pub mod bifurcation;
pub mod conflicts;
pub mod plot;
pub mod render;
pub mod response;
pub mod schematic;
pub mod spec;

pub use render::{rasterize, rasterize_png};

use crate::config::Params;
use anyhow::{anyhow, Context, Result};
use serde_json::{json, Map, Value};
use std::fmt;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// How much work a figure gets: `quick` for tests (seconds for the whole set), `paper`
/// for the committed figures (the fidelity the paper's text states).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Profile {
    Quick,
    #[default]
    Paper,
}

impl Profile {
    pub fn name(self) -> &'static str {
        match self {
            Profile::Quick => "quick",
            Profile::Paper => "paper",
        }
    }
}

impl fmt::Display for Profile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Profile {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "quick" => Ok(Profile::Quick),
            "paper" => Ok(Profile::Paper),
            other => Err(format!(
                "profile `{other}` is not known: allowed are `quick` and `paper`"
            )),
        }
    }
}

/// What `bearing figures` was asked to do.
#[derive(Debug, Clone)]
pub struct Options {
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
    pub id: &'static str,
    /// "Fig. 4", or "beyond the paper".
    pub paper: &'static str,
    pub title: &'static str,
    pub generate: fn(&Ctx) -> Result<Rendered>,
}

impl fmt::Debug for Figure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Figure").field("id", &self.id).finish()
    }
}

/// What a generator is given: its merged spec, the parameter set, and a progress hook.
pub struct Ctx<'a> {
    pub id: &'static str,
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
    pub fn spec<T: serde::de::DeserializeOwned>(&self) -> Result<T> {
        spec::typed(self.id, self.profile, &self.table)
    }

    /// Report `done` of `total` units of work (shown on a terminal only).
    pub fn progress(&self, done: usize, total: usize) {
        (self.progress)(done, total)
    }

    /// The progress hook, for passing on to a sweep.
    pub fn progress_hook(&self) -> &(dyn Fn(usize, usize) + Sync) {
        self.progress
    }

    /// The paper's set with `KEY=VALUE` overrides.
    pub fn params_with(&self, sets: &[String]) -> Result<Params> {
        self.params
            .with_overrides(sets)
            .with_context(|| format!("{}: spec `set`", self.id))
    }
}

/// A generator's output: the drawing, its data, and what the provenance adds.
#[derive(Debug, Clone, Default)]
pub struct Rendered {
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
    pub id: &'static str,
    pub files: Vec<PathBuf>,
    pub wall: Duration,
}

/// What [`run`] did.
#[derive(Debug, Clone)]
pub struct Report {
    pub profile: Profile,
    pub out: PathBuf,
    pub figures: Vec<FigureReport>,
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

/// Every figure, in id order.
pub fn figures() -> &'static [Figure] {
    &[
        Figure {
            id: "fig01",
            paper: "Fig. 1",
            title: "Traditional vs improved contact geometry",
            generate: schematic::fig01,
        },
        Figure {
            id: "fig02",
            paper: "Fig. 2",
            title: "The non-collinear contact of one ball",
            generate: schematic::fig02,
        },
        Figure {
            id: "fig03",
            paper: "Fig. 3",
            title: "Improved vs traditional model: time history and spectrum",
            generate: response::fig03,
        },
        Figure {
            id: "fig04",
            paper: "Fig. 4",
            title: "Bifurcation diagram: Y vs speed",
            generate: bifurcation::fig04,
        },
        Figure {
            id: "fig05",
            paper: "Fig. 5",
            title: "Periodic, quasi-periodic and chaotic responses at 900, 1980, 4980 rpm",
            generate: response::fig05,
        },
        Figure {
            id: "fig06",
            paper: "Fig. 6",
            title: "Pure VC vibration at 280 rpm",
            generate: response::fig06,
        },
        Figure {
            id: "fig07",
            paper: "Fig. 7",
            title: "Spectrum at 1200 rpm",
            generate: response::fig07,
        },
        Figure {
            id: "fig08",
            paper: "Fig. 8",
            title: "Spectrum at 1600 rpm",
            generate: response::fig08,
        },
        Figure {
            id: "fig09",
            paper: "Fig. 9",
            title: "Spectrum at 1800 rpm",
            generate: response::fig09,
        },
        Figure {
            id: "fig10",
            paper: "Fig. 10",
            title: "Spectrum at 2000 rpm",
            generate: response::fig10,
        },
        Figure {
            id: "fig11",
            paper: "Fig. 11",
            title: "Bifurcation diagram: Y vs gap",
            generate: bifurcation::fig11,
        },
        Figure {
            id: "fig12",
            paper: "Fig. 12",
            title: "Bifurcation diagram: Y vs eccentricity",
            generate: bifurcation::fig12,
        },
        Figure {
            id: "fig13",
            paper: "Fig. 13",
            title: "Bifurcation diagram: Y vs rotor mass",
            generate: bifurcation::fig13,
        },
        Figure {
            id: "fig14",
            paper: "beyond the paper",
            title: "Regime map: speed x gap",
            generate: bifurcation::fig14,
        },
        Figure {
            id: "fig15",
            paper: "beyond the paper",
            title: "Up- and down-sweeps overlaid (hysteresis)",
            generate: bifurcation::fig15,
        },
        Figure {
            id: "fig16",
            paper: "beyond the paper",
            title: "Traditional vs improved model: bifurcation diagrams",
            generate: bifurcation::fig16,
        },
        Figure {
            id: "fig17",
            paper: "beyond the paper (Fig. 11, alternative set)",
            title: "Bifurcation diagram: Y vs gap with support stiffness 1e5 N/m",
            generate: bifurcation::fig17,
        },
        Figure {
            id: "fig18",
            paper: "beyond the paper (Fig. 4, alternative set)",
            title: "Bifurcation diagram: Y vs speed with support stiffness 1e5 N/m",
            generate: bifurcation::fig18,
        },
        Figure {
            id: "fig19",
            paper: "beyond the paper",
            title: "Regime map: speed x damping",
            generate: bifurcation::fig19,
        },
        Figure {
            id: "fig20",
            paper: "beyond the paper (calibration)",
            title: "Conflict matrix of the claims over a calibration search",
            generate: conflicts::fig20,
        },
    ]
}

/// A figure id that is not one of [`figures`]: bad input (the CLI's exit code 2; find
/// it with `err.downcast_ref::<UnknownFigure>()`).
#[derive(Debug, Clone, thiserror::Error)]
#[error("figure `{id}` is not known; valid ids: {valid}")]
pub struct UnknownFigure {
    pub id: String,
    pub valid: String,
}

/// The figures `only` names, in id order; all when `only` is empty.
pub fn select(only: &[String]) -> Result<Vec<Figure>> {
    let all = figures();
    for id in only {
        if !all.iter().any(|f| f.id == id) {
            return Err(UnknownFigure {
                id: id.clone(),
                valid: all.iter().map(|f| f.id).collect::<Vec<_>>().join(", "),
            }
            .into());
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
    let ctx = Ctx {
        id: fig.id,
        profile,
        table: specs.merged(fig.id, profile)?,
        params: Params::paper(),
        progress,
    };
    (fig.generate)(&ctx).with_context(|| format!("{} ({})", fig.id, fig.title))
}

/// Make the figures `opts` asks for and write them under `opts.out`.
pub fn run(opts: &Options) -> Result<Report> {
    let figs = select(&opts.only)?;
    run_figures(opts, &figs)
}

/// [`run`] on an explicit list of figures (a test passes one whose generator fails).
pub fn run_figures(opts: &Options, figs: &[Figure]) -> Result<Report> {
    use rayon::prelude::*;
    let start = Instant::now();
    let specs = spec::Specs::embedded()?;
    let git = crate::provenance::git_revision();
    let bars = Bars::new(figs.len());
    // Figures are independent; run them in parallel (a sweep inside one also uses
    // rayon, and work stealing balances the two). Results come back in id order.
    let results: Vec<(Figure, Result<FigureReport>)> = figs
        .par_iter()
        .map(|fig| {
            let bar = bars.start(fig.id);
            let hook = |done: usize, total: usize| bars.set(&bar, done, total);
            let t0 = Instant::now();
            let out = render_with(fig, opts.profile, &specs, &hook).and_then(|r| {
                let wall = t0.elapsed();
                let files = write_figure(&opts.out, fig, opts.profile, &r, &specs, &git, wall)?;
                Ok(FigureReport {
                    id: fig.id,
                    files,
                    wall,
                })
            });
            bars.finish(bar, fig.id);
            (*fig, out)
        })
        .collect();
    bars.done();
    let mut report = Report {
        profile: opts.profile,
        out: opts.out.clone(),
        figures: Vec::new(),
        wall: Duration::ZERO,
    };
    let mut failures = Vec::new();
    for (fig, r) in results {
        match r {
            Ok(fr) => report.figures.push(fr),
            Err(e) => failures.push(format!("{}: {e:#}", fig.id)),
        }
    }
    report.wall = start.elapsed();
    if !failures.is_empty() {
        return Err(anyhow!(
            "{} of {} figures failed (the others were written; a failed figure's earlier files are untouched):\n{}",
            failures.len(),
            figs.len(),
            failures.join("\n")
        ));
    }
    Ok(report)
}

/// Write `<id>.svg`, `<id>.csv`, `<id>.json`, each atomically.
fn write_figure(
    out: &Path,
    fig: &Figure,
    profile: Profile,
    r: &Rendered,
    specs: &spec::Specs,
    git: &str,
    wall: Duration,
) -> Result<Vec<PathBuf>> {
    let svg = out.join(format!("{}.svg", fig.id));
    let csv = out.join(format!("{}.csv", fig.id));
    let json_path = out.join(format!("{}.json", fig.id));
    let mut prov = Map::new();
    prov.insert("id".into(), json!(fig.id));
    prov.insert("paper".into(), json!(fig.paper));
    prov.insert("title".into(), json!(fig.title));
    prov.insert("caption".into(), json!(r.caption));
    prov.insert("profile".into(), json!(profile.name()));
    prov.insert(
        "spec".into(),
        serde_json::to_value(specs.merged(fig.id, profile)?)?,
    );
    prov.insert(
        "program".into(),
        json!({
            "name": env!("CARGO_PKG_NAME"),
            "version": env!("CARGO_PKG_VERSION"),
            "git_revision": git,
        }),
    );
    prov.insert("wall_s".into(), json!(wall.as_secs_f64()));
    prov.insert(
        "files".into(),
        json!([
            format!("{}.svg", fig.id),
            format!("{}.csv", fig.id),
            format!("{}.json", fig.id)
        ]),
    );
    for (k, v) in &r.provenance {
        prov.insert(k.clone(), v.clone());
    }
    let mut json_text = serde_json::to_string_pretty(&Value::Object(prov))?;
    json_text.push('\n');
    // The figure, its data and its provenance land together or not at all.
    crate::io::write_all_atomic(&[
        (svg.as_path(), r.svg.as_bytes()),
        (csv.as_path(), r.csv.as_bytes()),
        (json_path.as_path(), json_text.as_bytes()),
    ])
    .with_context(|| format!("writing {}", svg.display()))?;
    Ok(vec![svg, csv, json_path])
}

/// Progress bars on a terminal (stderr), nothing otherwise.
struct Bars {
    multi: Option<(indicatif::MultiProgress, indicatif::ProgressBar)>,
    lock: Mutex<()>,
}

impl Bars {
    fn new(n: usize) -> Bars {
        let multi = std::io::stderr().is_terminal().then(|| {
            let m = indicatif::MultiProgress::new();
            let total = m.add(indicatif::ProgressBar::new(n as u64));
            total.set_style(
                indicatif::ProgressStyle::with_template(
                    "figures [{bar:30}] {pos}/{len} {elapsed_precise}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            (m, total)
        });
        Bars {
            multi,
            lock: Mutex::new(()),
        }
    }

    fn start(&self, id: &str) -> Option<indicatif::ProgressBar> {
        let (m, _) = self.multi.as_ref()?;
        let _g = self.lock.lock().ok();
        let bar = m.add(indicatif::ProgressBar::new(1));
        bar.set_style(
            indicatif::ProgressStyle::with_template("  {msg:6} [{bar:30}] {pos}/{len}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        bar.set_message(id.to_string());
        Some(bar)
    }

    fn set(&self, bar: &Option<indicatif::ProgressBar>, done: usize, total: usize) {
        if let Some(b) = bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    }

    fn finish(&self, bar: Option<indicatif::ProgressBar>, _id: &str) {
        if let (Some((m, total)), Some(b)) = (&self.multi, bar) {
            let _g = self.lock.lock().ok();
            b.finish_and_clear();
            m.remove(&b);
            total.inc(1);
        }
    }

    fn done(&self) {
        if let Some((_, total)) = &self.multi {
            total.finish_and_clear();
        }
    }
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
        assert!(err.downcast_ref::<UnknownFigure>().is_some());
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
        assert!("fast".parse::<Profile>().unwrap_err().contains("quick"));
    }
}
