//! `bearing simulate`: one operating point, its time series, spectrum, regime, the
//! bearing's defect frequencies and the envelope analysis of the acceleration.

use super::*;
use bearing_campaign::{defect_report, report};
use bearing_core::dynamics::steady;

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Time dropped before recording, s (starts at the static rest position). The
    /// CSV starts at the first whole forcing period T_F at or after it (T_F: the
    /// common period of the shaft and VC forcing, 2 shaft turns for the paper's
    /// bearing; at 280 rpm 0.5 s becomes 0.857 s); the summary's `csv_window` records
    /// the actual start and end.
    #[arg(long, default_value_t = 0.5, value_name = "S")]
    pub transient_s: f64,
    /// Length of the recorded steady state, s: rounded down to whole forcing periods
    /// (at least one). The run also covers 100 VC periods for the Poincaré section.
    #[arg(long, default_value_t = 1.0, value_name = "S")]
    pub duration_s: f64,
    /// Sampling rate of the CSV and the spectrum, Hz [default: 5000, raised to
    /// 2.5 x 2 f_vc when that is higher]. A given rate below 2.5 x 2 f_vc
    /// (f_vc: the varying-compliance frequency) is refused: the lines the summary
    /// labels would fold onto false frequencies.
    #[arg(long, value_name = "HZ")]
    pub sample_rate_hz: Option<f64>,
    /// Most solver steps the run may need, estimated before it starts from its rotor
    /// time (default 1e7, about a minute of one core).
    #[arg(long, value_name = "N")]
    pub max_steps: Option<f64>,
    /// CSV time series: t, u, v, u', v' and the accelerations u'', v'' in SI units.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// JSON summary: f_r, f_vc, spectral peaks, min/max Y, regime, solver statistics,
    /// the defect frequencies FTF, BPFO, BPFI, BSF and the envelope analysis of v''.
    #[arg(long, value_name = "FILE")]
    pub summary: Option<PathBuf>,
    #[command(flatten)]
    pub diagnosis: envelope::DiagnosisArgs,
}

pub fn simulate(a: SimulateArgs) -> Result<()> {
    let params = a.params.resolve()?;
    let band = a.diagnosis.choice()?;
    let thresholds = a.diagnosis.thresholds()?;
    let model = bearing_core::model::RotorBearing::from_params(&params);
    let (spec, raised) = limits::steady_spec(
        &model,
        a.transient_s,
        a.duration_s,
        a.sample_rate_hz,
        a.max_steps,
    )?;
    let (outputs, ids) = prepare_outputs(
        &a.params,
        &[
            ("--out", a.out.as_deref()),
            ("--summary", a.summary.as_deref()),
        ],
    )?;
    let progress = Progress::bar(1000, "simulating", "‰ of the rotor time");
    let run = steady::analyse_with_progress(&params, &spec, &|f| {
        progress.set((f * 1000.0) as u64);
        true
    })
    .map_err(|e| Failure::context(e, "simulation failed"))?
    .completed()
    .expect("the progress bar never stops the run");
    progress.finish();
    if let Some(note) = raised {
        eprintln!("note: {note}");
    }
    let csv = ids[0].map(|_| report::time_series_with_acceleration_csv(&run.steady, &model));
    let twin_acc = defect_report::healthy_twin_acceleration(&params, &spec)
        .map_err(|e| Failure::context(e, "the healthy twin's simulation failed"))?;
    let defects =
        defect_report::SimulateReport::of(&model, &run, twin_acc.as_deref(), band, thresholds);
    let summary = ids[1]
        .map(|_| {
            let mut j = report::summary_json(&params, &spec, &run);
            defects.add_to(&mut j);
            serde_json::to_string_pretty(&j)
        })
        .transpose()?
        .map(|t| t + "\n");
    let contents: Vec<(OutputId, &[u8])> = [(ids[0], &csv), (ids[1], &summary)]
        .into_iter()
        .filter_map(|(id, t)| Some((id?, t.as_deref()?.as_bytes())))
        .collect();
    outputs.commit(&contents)?;
    eprintln!("{}", report::summary_text(&run));
    eprintln!("{}", defects.text(envelope::PRINTED_LINES));
    Ok(())
}
