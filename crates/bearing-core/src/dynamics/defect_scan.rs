//! Acceleration records of a bearing with or without a defect, their raw and
//! envelope spectra ([`crate::signal::envelope`]), and the envelope's defect line against
//! the shaft speed: what the defect figures draw. Beyond the paper.
//!
//! A record starts at the static rest position at t = 0, drops `transient_s`, and
//! samples the vertical acceleration v'' (the equations of motion at the sampled
//! states, [`crate::model::RotorBearing::acceleration`]) at `sample_rate_hz` for
//! `revolutions` shaft revolutions: a whole number of revolutions puts f_r and,
//! for the bearing's rational diameter ratios, the defect frequencies on bins.
//!
//! The defect line of a record is the envelope amplitude at the impact rate of a
//! defect kind, `f_d` = BPFO (outer), BPFI (inner) or 2 BSF (ball), read as the
//! largest bin within [`LABEL_TOL_BINS`] bins of `f_d` (the tolerance the labeller
//! and [`crate::signal::envelope::diagnose`] use). A speed scan runs its points in parallel
//! (rayon) and returns them in speed order; each point is one independent,
//! deterministic run, so the result does not depend on the thread count.

use crate::config::Params;
use crate::dynamics::run::Simulation;
use crate::dynamics::AnalysisError;
use crate::model::{CharacteristicFrequencies, DefectKind};
use crate::signal::envelope::{self, EnvelopeAnalysis, EnvelopeError};
use crate::signal::spectrum::{amplitude_spectrum, Spectrum, LABEL_TOL_BINS};
use crate::solver::Stats;

/// How to record one run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RecordSpec {
    /// Time dropped from the static rest position, s.
    pub transient_s: f64,
    /// Length of the record in shaft revolutions.
    pub revolutions: f64,
    /// The uniform sampling rate of the record, Hz.
    pub sample_rate_hz: f64,
}

/// One record and what the analysis makes of it.
#[derive(Debug, Clone)]
pub struct AccelerationRecord {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Vertical acceleration v'', m/s^2.
    pub acc: Vec<f64>,
    /// The sampling rate, Hz.
    pub sample_rate_hz: f64,
    /// The bearing's characteristic frequencies at the run's speed.
    pub freqs: CharacteristicFrequencies,
    /// Amplitude spectrum of v'' (m/s^2).
    pub raw: Spectrum,
    /// Envelope analysis of v'' in the automatic band.
    pub envelope: Result<EnvelopeAnalysis, EnvelopeError>,
    /// The run's cost.
    pub stats: Stats,
}

/// Record and analyse one run of `params` (its `[defect]` included).
/// # Errors
///
/// A shaft that does not turn ([`AnalysisError::BadArgument`]), or a run that
/// fails ([`AnalysisError`]).
///
pub fn record(params: &Params, spec: &RecordSpec) -> Result<AccelerationRecord, AnalysisError> {
    let mut sim = Simulation::new(params);
    let freqs = sim.model.characteristic_frequencies();
    if freqs.f_r.is_nan() || freqs.f_r <= 0.0 {
        return Err(AnalysisError::BadArgument {
            what: "defect record",
            name: "speed_rpm",
            value: params.operating.speed_rpm,
            allowed: "a turning shaft (speed_rpm > 0): the record is counted in revolutions",
        });
    }
    let fs = spec.sample_rate_hz;
    let n = (spec.revolutions / freqs.f_r * fs).round() as usize;
    let times: Vec<f64> = (0..n).map(|k| spec.transient_s + k as f64 / fs).collect();
    let mut acc = Vec::with_capacity(n);
    let model = sim.model.clone();
    sim.sample_at(times.iter().copied(), |t, y| {
        acc.push(model.acceleration(t, y)[1]);
    })?;
    let raw = amplitude_spectrum(&acc, fs);
    let envelope = envelope::analyse(&acc, fs, &freqs, None);
    Ok(AccelerationRecord {
        t: times,
        acc,
        sample_rate_hz: fs,
        freqs,
        raw,
        envelope,
        stats: sim.stats(),
    })
}

/// The impact rate of a defect kind, Hz (`None` for no defect).
pub(crate) fn impact_rate(kind: DefectKind, f: &CharacteristicFrequencies) -> Option<f64> {
    match kind {
        DefectKind::None => None,
        DefectKind::Outer => Some(f.bpfo),
        DefectKind::Inner => Some(f.bpfi),
        DefectKind::Ball => Some(f.ball_defect()),
    }
}

/// The largest amplitude of `spec` within [`LABEL_TOL_BINS`] bins of `f_hz` (0
/// outside the spectrum).
pub fn line_amplitude(spec: &Spectrum, f_hz: f64) -> f64 {
    let tol = LABEL_TOL_BINS * spec.df;
    let lo = spec.freq.partition_point(|&g| g < f_hz - tol);
    let hi = spec.freq.partition_point(|&g| g <= f_hz + tol);
    spec.amp[lo..hi].iter().copied().fold(0.0, f64::max)
}

/// One speed of a scan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LinePoint {
    /// The shaft speed, rpm.
    pub speed_rpm: f64,
    /// The impact rate of the scanned kind at this speed, Hz.
    pub impact_rate_hz: f64,
    /// Envelope amplitude there, m/s^2 (NaN when the record has no envelope).
    pub amplitude: f64,
    /// The defect the envelope points to against the healthy twin at the same
    /// speed, if any (none for a tie or no defect found).
    pub points_to: Option<DefectKind>,
    /// The right-hand-side evaluations of the speed's record run.
    pub rhs_evals: u64,
}

/// The envelope line at the impact rate of `kind` against speed: `params` at each
/// of `speeds_rpm` (its own `[defect]`, which may be none: the healthy baseline at
/// the same frequency).
/// # Errors
///
/// The first speed whose run fails ([`record`]).
///
pub fn line_vs_speed(
    params: &Params,
    kind: DefectKind,
    speeds_rpm: &[f64],
    spec: &RecordSpec,
) -> Result<Vec<LinePoint>, AnalysisError> {
    use rayon::prelude::*;
    speeds_rpm
        .par_iter()
        .map(|&speed| {
            let mut p = params.clone();
            p.operating.speed_rpm = speed;
            let r = record(&p, spec)?;
            let f_d = impact_rate(kind, &r.freqs).unwrap_or(r.freqs.bpfo);
            // The verdict against the healthy twin at the same speed, as `bearing
            // simulate` gives it (a healthy record is its own baseline).
            let twin = if p.defect.defect_kind == DefectKind::None {
                None
            } else {
                let mut h = p.clone();
                h.defect.defect_kind = DefectKind::None;
                Some(record(&h, spec)?.acc)
            };
            let options = envelope::EnvelopeOptions {
                baseline: Some(twin.as_deref().unwrap_or(&r.acc)),
                ..envelope::EnvelopeOptions::default()
            };
            let judged = envelope::analyse_with(&r.acc, r.sample_rate_hz, &r.freqs, &options);
            let (amplitude, points_to) = match &judged {
                Ok(a) => (
                    line_amplitude(&a.spectrum, f_d),
                    a.diagnosis
                        .as_ref()
                        .and_then(crate::signal::envelope::Diagnosis::points_to),
                ),
                Err(_) => (f64::NAN, None),
            };
            Ok(LinePoint {
                speed_rpm: speed,
                impact_rate_hz: f_d,
                amplitude,
                points_to,
                rhs_evals: r.stats.rhs_evals,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_read_within_its_tolerance() {
        // Bins at 0, 1, 2, ... Hz; 1.5 bins either side of 10.2 Hz: 9, 10, 11.
        let spec = Spectrum {
            freq: (0..20).map(f64::from).collect(),
            amp: (0..20)
                .map(|k| if k == 8 { 5.0 } else { f64::from(k % 3) })
                .collect(),
            df: 1.0,
        };
        assert_eq!(line_amplitude(&spec, 10.2), 2.0);
        assert_eq!(line_amplitude(&spec, 8.0), 5.0);
        assert_eq!(line_amplitude(&spec, 100.0), 0.0);
    }

    #[test]
    fn records_are_whole_revolutions_of_the_acceleration() {
        let p = Params::paper().with_overrides(&["speed_rpm=3000"]).unwrap();
        let spec = RecordSpec {
            transient_s: 0.01,
            revolutions: 2.0,
            sample_rate_hz: 10_000.0,
        };
        let r = record(&p, &spec).unwrap();
        // 2 revolutions at 50 Hz, 10 kHz: 400 samples, from the transient on.
        assert_eq!(r.acc.len(), 400);
        assert_eq!(r.t[0], 0.01);
        assert_eq!(
            impact_rate(DefectKind::Ball, &r.freqs),
            Some(2.0 * r.freqs.bsf)
        );
        assert_eq!(impact_rate(DefectKind::None, &r.freqs), None);
        let still = Params::paper().with_overrides(&["speed_rpm=0"]).unwrap();
        assert!(record(&still, &spec).is_err());
    }
}
