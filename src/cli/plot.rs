//! `bearing plot`: a file one of our commands wrote, drawn as the paper's figures
//! are ([`bearing_paper::figures::user`]).

use super::{BadInput, Result};
use bearing_campaign::io::{self, Contention, OutputPlan};
use bearing_paper::figures::user::{self, Companions, DrawOptions, Kind, Note, PlotError, Remedy};
use bearing_paper::figures::FigureError;
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
#[command(after_help = "\
What it draws, recognised by the file's first line (its header) or, for a JSON file, \
by its keys; the files written beside it are found by the names their command gives \
them:
  sweep     bearing sweep --out S.csv (KEY,direction,sample,y_m), or S-table.csv or S.json:
            the bifurcation diagram, Y at the section against the swept value, the
            background shaded by each value's class from S-table.csv (ESC escape, E
            equilibrium, Pk period-k, F2 forced two-frequency, T torus, C chaotic; see
            `bearing sweep --help`), the legend with the classes present and, from
            S.json, how many dots a period-k value shows. Up and down sweeps are
            drawn in two colours, shaded by the up-sweep's classes.
  map       bearing map --out M.csv (X,Y,class,period,...): the regime map, each cell
            coloured by its class.
  run       bearing simulate --out R.csv --summary R.json (t_s,u_m,v_m,...): (a) Y(t),
            (b) the orbit with the clearance circle, (c) the spectrum of Y with its
            lines labelled (f_vc, 2f_vc, f_vc-3f_r, ...), (d) the Poincaré section.
            Needs the summary (speed, f_vc, the section period).
  envelope  bearing envelope --out E.csv --summary E.json (freq_hz,envelope_amplitude_...):
            the envelope spectrum, its lines named as harmonics and sidebands of BPFO,
            BPFI, BSF, FTF, the band and the diagnosis. Needs the summary.
Any other file is refused (exit 2) with what was expected. Same fonts, colours and
layout as `bearing figures`.

Examples:
  bearing sweep speed --from 0 --to 6000 --step 50 --out out/sweep.csv
  bearing plot out/sweep.csv --out out/sweep.svg
  bearing simulate --set speed_rpm=1200 --out out/run.csv --summary out/run.json
  bearing plot out/run.csv --out out/run.png      # a PNG, from the name (or --png)")]
pub struct PlotArgs {
    /// The file to draw: a CSV of `sweep`, `map`, `simulate` or `envelope`, or the
    /// JSON summary or record beside one (a regular file or pipe of at most 512 MiB).
    pub file: PathBuf,
    /// The figure; default: FILE's name with .svg (or .png). A name ending in .png
    /// writes a PNG.
    #[arg(long, value_name = "FIG")]
    pub out: Option<PathBuf>,
    /// Write a PNG (rasterised with the embedded font) instead of an SVG.
    #[arg(long)]
    pub png: bool,
    /// Pixels per SVG pixel of the PNG (the SVG is 900-1300 px wide).
    #[arg(long, default_value_t = 1.0, value_name = "X")]
    pub scale: f32,
    /// A sweep's class table, when not S-table.csv beside S.csv.
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
    /// A run's or an envelope's JSON summary, when not R.json beside R.csv.
    #[arg(long, value_name = "FILE")]
    pub summary: Option<PathBuf>,
    /// Upper end of a spectrum's frequency axis, Hz (default: 4.6 f_vc for a run,
    /// 2.7 times the highest impact rate for an envelope).
    #[arg(long, value_name = "HZ")]
    pub f_max_hz: Option<f64>,
}

impl From<PlotError> for super::Failure {
    fn from(e: PlotError) -> Self {
        let remedy = match &e {
            PlotError::Missing {
                remedy: Remedy::DrawTheData,
                ..
            } => "; plot the CSV itself (with --summary or --table naming this file)".to_string(),
            PlotError::Missing {
                remedy: Remedy::WriteOrNameTheSummary,
                kind,
                ..
            } => format!(
                "; write it with `bearing {} --summary` or name it with --summary",
                if *kind == Kind::Run {
                    "simulate"
                } else {
                    "envelope"
                }
            ),
            PlotError::Missing {
                remedy: Remedy::DrawTheSamples,
                ..
            } => "; plot the samples file (`bearing sweep --out`) and name this one with --table"
                .to_string(),
            _ => String::new(),
        };
        BadInput(format!("{e}{remedy}")).into()
    }
}

/// A note of [`user::locate`], with the flag that would change it.
fn note_text(n: &Note) -> String {
    match n {
        Note::NoClassTable { looked } => {
            format!(
                "no class table ({looked} not found; --table names it): the diagram is not shaded"
            )
        }
        Note::NoProvenance => n.to_string(),
    }
}

fn is_png(p: &Path) -> bool {
    p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"))
}

pub fn plot_cmd(a: PlotArgs) -> Result<()> {
    if !(a.scale.is_finite() && a.scale > 0.0 && a.scale <= 8.0) {
        return Err(BadInput(format!("--scale = {}: must be in (0, 8]", a.scale)).into());
    }
    if let Some(f) = a.f_max_hz {
        super::positive("f-max-hz", f, "Hz")?;
    }
    let png = a.png || a.out.as_deref().is_some_and(is_png);
    if a.png
        && a.out
            .as_deref()
            .is_some_and(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")))
    {
        return Err(BadInput("--png with --out FIG.svg: name the PNG FIG.png".into()).into());
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| a.file.with_extension(if png { "png" } else { "svg" }));
    let located = user::locate(
        &a.file,
        &Companions {
            table: a.table.clone(),
            summary: a.summary.clone(),
        },
    )?;
    // Every file read is an input the figure may not overwrite.
    let mut plan = OutputPlan::new();
    for p in located.inputs() {
        plan.input("FILE", p);
    }
    let id = plan.output("--out", &out);
    let outputs = plan.prepare(Contention::Wait(io::tell_on_stderr))?;
    let drawn = user::draw(
        &located,
        &DrawOptions {
            f_max_hz: a.f_max_hz,
        },
    )
    .map_err(|e| match e {
        FigureError::Plot(p) => p.into(),
        e => super::Failure::from(e).doing("drawing failed"),
    })?;
    let bytes = if png {
        bearing_paper::figures::rasterize_png(&drawn.svg, a.scale)?
    } else {
        drawn.svg.into_bytes()
    };
    outputs.commit(&[(id, &bytes)])?;
    let read: Vec<String> = located
        .inputs()
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    for n in &located.notes {
        eprintln!("note: {}", note_text(n));
    }
    eprintln!(
        "{}: {}; from {}; wrote {}",
        located.kind,
        drawn.what,
        read.join(", "),
        out.display()
    );
    Ok(())
}
