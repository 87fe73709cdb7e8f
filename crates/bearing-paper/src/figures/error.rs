//! Why a figure could not be made: [`FigureError`], one variant per thing that
//! failed. A message names the figure, the table or field of `figures/specs.toml`,
//! the file and its row or column; never a command-line flag. Wrapped errors of the
//! model, the analysis and the outputs are kept as sources, so that a caller prints
//! the whole chain (`: ` between causes, [`chain`]) and matches on what it needs
//! (the binary: [`FigureError::UnknownFigure`] and [`FigureError::Plot`] are the
//! user's input, anything else a failure).

use super::plot_error::PlotError;
use bearing_campaign::io::{OutputError, PreflightError, WriteError};
use bearing_core::config::ParamError;
use bearing_core::dynamics::modes::ModesError;
use bearing_core::dynamics::sweep::SweepError;
use bearing_core::dynamics::AnalysisError;
use bearing_core::signal::envelope::EnvelopeError;
use bearing_core::solver::SolverError;
use std::error::Error;
use std::path::PathBuf;

/// What the figures return.
pub type Result<T, E = FigureError> = std::result::Result<T, E>;

/// Why a figure (or `bearing plot`'s drawing) could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// A figure id that is not one of [`super::figures`].
    #[error("figure `{id}` is not known; valid ids: {valid}")]
    UnknownFigure {
        /// The id asked for.
        id: String,
        /// The known ids, `, ` between them.
        valid: String,
    },

    /// `figures/specs.toml` is not TOML.
    #[error("figures/specs.toml")]
    SpecsToml(#[source] toml::de::Error),
    /// `figures/specs.toml` has no table for a figure.
    #[error("figures/specs.toml has no table [{id}]")]
    NoSpecTable {
        /// The figure.
        id: String,
    },
    /// A figure's profile entry (`[fig04.quick]`) that is not a table.
    #[error("[{id}.{profile}] must be a table")]
    ProfileNotTable {
        /// The figure.
        id: String,
        /// The profile's name.
        profile: &'static str,
    },
    /// A figure's merged spec that does not read as the generator's spec (a field
    /// missing, of the wrong type, or not known).
    #[error("figures/specs.toml [{id}] ({profile} profile)")]
    SpecFields {
        /// The figure.
        id: String,
        /// The profile's name.
        profile: &'static str,
        /// What the deserializer said, naming the field (boxed: it is large).
        #[source]
        source: Box<toml::de::Error>,
    },
    /// Fields of a sweep figure's spec that neither the sweep nor the figure knows.
    #[error("figures/specs.toml [{id}] ({profile} profile): unknown key(s) {}", keys.join(", "))]
    UnknownSpecKeys {
        /// The figure.
        id: &'static str,
        /// The profile's name.
        profile: &'static str,
        /// The fields not known.
        keys: Vec<String>,
    },
    /// A spec field whose value the figure cannot draw (`speeds_rpm` with two speeds
    /// for a single-speed figure, no `window_s`).
    #[error("{id} {needs}")]
    SpecNeeds {
        /// The figure.
        id: &'static str,
        /// The field.
        field: &'static str,
        /// What the figure needs of it ("takes one speed").
        needs: &'static str,
    },
    /// A spec field whose value is out of range for the model it draws.
    #[error("spec `{field}` = {value}: {why}")]
    SpecValue {
        /// The field.
        field: &'static str,
        /// Its value.
        value: String,
        /// The range it must lie in.
        why: String,
    },
    /// A spec's `params` that is not the name of a parameter set.
    #[error("figures/specs.toml [{id}]: params = {value}: expected a set name")]
    SetName {
        /// The figure.
        id: &'static str,
        /// The value given.
        value: toml::Value,
    },
    /// A spec's `params` naming a set that cannot be read.
    #[error("figures/specs.toml [{id}]")]
    Set {
        /// The figure.
        id: &'static str,
        /// Why the set cannot be read.
        #[source]
        source: ParamError,
    },
    /// A spec's `set` overrides that the parameter set refuses.
    #[error("{id}: spec `set`")]
    Overrides {
        /// The figure.
        id: &'static str,
        /// Which override, and why.
        #[source]
        source: ParamError,
    },
    /// A parameter value a generator derives (a speed of a speed axis) that the
    /// parameter set refuses.
    #[error(transparent)]
    Param(#[from] ParamError),

    /// A sweep (its spec or a run of it) that failed.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A run of the model whose solver gave up.
    #[error(transparent)]
    Solver(#[from] SolverError),
    /// A run or a measurement of the analysis that failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// A regime map that failed.
    #[error(transparent)]
    Map(#[from] bearing_campaign::map::MapError),
    /// The modes at one speed of a Campbell diagram.
    #[error("modes at {speed_rpm} rpm")]
    Modes {
        /// The speed, rpm.
        speed_rpm: f64,
        /// Why there are none.
        #[source]
        source: ModesError,
    },
    /// The envelope analysis of a figure's record.
    #[error("{id}: envelope")]
    Envelope {
        /// The figure.
        id: &'static str,
        /// Why there is none.
        #[source]
        source: EnvelopeError,
    },
    /// The envelope analysis chose its band without the kurtogram.
    #[error("{id}: the kurtogram chose no band")]
    NoKurtogramBand {
        /// The figure.
        id: &'static str,
    },
    /// A row or column of a data file a figure draws from.
    #[error(transparent)]
    Data(#[from] DataError),

    /// plotters could not draw (its error carries the backend's type, so it is kept
    /// as its debug text).
    #[error("drawing: {0}")]
    Drawing(String),
    /// An SVG that resvg cannot parse.
    #[error("parsing SVG")]
    ParseSvg(#[source] resvg::usvg::Error),
    /// An SVG of no area at the scale asked for.
    #[error("empty SVG")]
    EmptySvg,
    /// A pixmap of that size cannot be had.
    #[error("allocating the pixmap")]
    Pixmap,
    /// The PNG encoder failed.
    #[error("encoding PNG: {0}")]
    EncodePng(Box<dyn Error + Send + Sync>),

    /// The files `bearing plot` was given cannot be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),

    /// A figure's files (or the output directory) that cannot be written, found
    /// before any figure is computed.
    #[error(transparent)]
    Preflight(#[from] PreflightError),
    /// A figure's files that could not be written after it was computed.
    #[error(transparent)]
    Commit(#[from] WriteError),
    /// A file written whole (the run log) that could not be.
    #[error("writing {}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: OutputError,
    },
    /// A provenance record or run log that does not serialize.
    #[error(transparent)]
    Json(#[from] serde_json::Error),

    /// A figure's generator failed.
    #[error("{id} ({title})")]
    Generator {
        /// The figure.
        id: &'static str,
        /// Its title.
        title: &'static str,
        /// What failed.
        #[source]
        source: Box<FigureError>,
    },
    /// Some of the figures of a run failed; the others were written.
    #[error(
        "{} of {total} figures failed (the others were written; a failed figure's earlier files \
         are untouched):\n{}",
        failures.len(),
        failures.iter().map(|(id, e)| format!("{id}: {}", chain(e))).collect::<Vec<_>>().join("\n")
    )]
    Failed {
        /// How many figures the run made.
        total: usize,
        /// Each failed figure's id and error.
        failures: Vec<(&'static str, FigureError)>,
    },
}

/// Why a data file a figure draws from cannot be read: the committed conflict
/// matrix (`paper/calibration/conflicts.csv`), the diagnosis benchmark
/// (`figures/data/fig27-bench.csv`), or a regime map (committed, or given to
/// `bearing plot`). Each names the row or column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataError {
    /// `conflicts.csv` has no header.
    #[error("conflicts.csv is empty")]
    ConflictsEmpty,
    /// A row of `conflicts.csv` that is not the claim of the same column.
    #[error("conflicts.csv row {row}: `{claim}` is not column {row}")]
    ConflictsOrder {
        /// The row, from 1 after the header.
        row: usize,
        /// The claim the row names.
        claim: String,
    },
    /// A cell of `conflicts.csv` that is not a count.
    #[error("conflicts.csv row {claim}: `{cell}`")]
    ConflictsCell {
        /// The row's claim.
        claim: String,
        /// The cell.
        cell: String,
    },
    /// A row of `conflicts.csv` with another number of cells than claims.
    #[error("conflicts.csv row {claim}: {cells} cells")]
    ConflictsRowLength {
        /// The row's claim.
        claim: String,
        /// Its cells.
        cells: usize,
    },
    /// `conflicts.csv` with another number of rows than claims.
    #[error("conflicts.csv: {rows} rows for {claims} claims")]
    ConflictsRows {
        /// Rows.
        rows: usize,
        /// Claims (columns).
        claims: usize,
    },
    /// The benchmark CSV has no header.
    #[error("empty benchmark CSV")]
    BenchEmpty,
    /// A column the benchmark CSV lacks.
    #[error("no column {column}")]
    BenchColumn {
        /// The column.
        column: &'static str,
    },
    /// A benchmark row whose kinds are not known.
    #[error("benchmark CSV row {row}: `{line}`")]
    BenchRow {
        /// The line number in the file.
        row: usize,
        /// The line.
        line: String,
    },
    /// A map CSV that does not read (its message names the line).
    #[error("{0}")]
    MapCsv(String),
    /// A map with no cells.
    #[error("the map has no cells")]
    MapEmpty,
    /// A map whose cells are not whole rows.
    #[error("the map has {cells} cells, not whole rows of {row}")]
    MapRagged {
        /// Cells.
        cells: usize,
        /// Cells of the first row.
        row: usize,
    },
    /// A map row whose X values are not the first row's.
    #[error("the map's row at {y_key} = {y} is not a full row of X")]
    MapRow {
        /// The Y column.
        y_key: String,
        /// The row's Y.
        y: f64,
    },
    /// Map rows not by increasing Y.
    #[error("the map's rows are not by increasing {y_key}")]
    MapOrder {
        /// The Y column.
        y_key: String,
    },
}

/// The error and its causes on one line, `: ` between them.
pub fn chain(e: &(dyn Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

/// plotters' errors carry the backend's error type; keep their debug text.
pub(crate) fn plot_err<E: std::fmt::Debug>(e: E) -> FigureError {
    FigureError::Drawing(format!("{e:?}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A generator's failure, as `bearing figures` prints it: the run's count, then
    /// per figure its id and the chain from the generator down.
    #[test]
    fn a_failed_run_lists_each_figure_with_its_whole_chain() {
        let refused = bearing_core::config::Params::paper()
            .with_overrides(&["gap_um=-1".to_string()])
            .unwrap_err();
        let refused_text = chain(&refused);
        let failed = FigureError::Failed {
            total: 2,
            failures: vec![(
                "fig04",
                FigureError::Generator {
                    id: "fig04",
                    title: "Bifurcation diagram: Y vs speed",
                    source: Box::new(FigureError::Overrides {
                        id: "fig04",
                        source: refused,
                    }),
                },
            )],
        };
        assert_eq!(
            chain(&failed),
            format!(
                "1 of 2 figures failed (the others were written; a failed figure's earlier \
                 files are untouched):\nfig04: fig04 (Bifurcation diagram: Y vs speed): fig04: \
                 spec `set`: {}",
                refused_text
            )
        );
        assert!(failed.source().is_none(), "the chains are in the message");
    }

    #[test]
    fn a_wrapped_error_keeps_its_source_for_the_chain() {
        let e = FigureError::SpecFields {
            id: "fig04".into(),
            profile: "quick",
            source: toml::from_str::<toml::Table>("samples = [")
                .unwrap_err()
                .into(),
        };
        let text = chain(&e);
        assert!(
            text.starts_with("figures/specs.toml [fig04] (quick profile): ") && text.len() > 45,
            "{text}"
        );
        assert_eq!(e.to_string(), "figures/specs.toml [fig04] (quick profile)");
    }
}
