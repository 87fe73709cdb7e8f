//! The reports of a bearing's defect frequencies and of an envelope analysis
//! ([`super::envelope`]), in the formats `bearing simulate` and `bearing envelope`
//! write: text for a terminal, JSON for the summary (units in the key names), CSV
//! for the envelope spectrum. Beyond the paper.
//!
//! The frequencies are those of [`bearing_core::model::kinematics`]: FTF, BPFO, BPFI and
//! BSF for contact angle 0. The outer ring is fixed in this model, so BPFO is the
//! paper's varying-compliance frequency `f_vc` and every report says so where it
//! gives BPFO.

use bearing_core::dynamics::run::TimeSeries;
use bearing_core::dynamics::steady::SteadyRun;
use bearing_core::model::{CharacteristicFrequencies, RotorBearing};
use bearing_core::signal::envelope::{analyse, EnvelopeAnalysis, EnvelopeError, EnvelopePeak};
use std::fmt::Write as _;

/// What `bearing simulate` (and the Python package's `simulate`) adds about
/// defects: the characteristic frequencies and the envelope analysis of the
/// vertical acceleration over the steady window, automatic band.
#[derive(Debug, Clone)]
pub struct SimulateReport {
    /// FTF, BPFO, BPFI, BSF of the run's bearing and speed.
    pub freqs: CharacteristicFrequencies,
    /// The envelope analysis of v'', or why there is none (a record too short).
    pub envelope: Result<EnvelopeAnalysis, EnvelopeError>,
}

impl SimulateReport {
    /// The report of `run`, made with `model`.
    pub fn of(model: &RotorBearing, run: &SteadyRun) -> SimulateReport {
        let freqs = model.characteristic_frequencies();
        let acc = vertical_acceleration(model, &run.steady);
        let envelope = analyse(&acc, run.steady.sample_rate(), &freqs, None);
        SimulateReport { freqs, envelope }
    }

    /// Into the JSON summary: `characteristic_frequencies`, `envelope_ddv`.
    pub fn add_to(&self, summary: &mut serde_json::Value) {
        summary["characteristic_frequencies"] = frequencies_json(&self.freqs);
        summary["envelope_ddv"] = envelope_json(&self.envelope, "m_per_s2");
    }

    /// For a terminal: the frequencies, then the envelope's strongest `lines`.
    pub fn text(&self, lines: usize) -> String {
        format!(
            "{}\nvertical acceleration v'': {}",
            frequencies_text(&self.freqs),
            envelope_text(&self.envelope, "m/s^2", lines)
        )
    }
}

/// The vertical acceleration v'' at every sample of `ts`, m/s^2: the equations of
/// motion evaluated at the sampled states (the accelerometer on top of the housing,
/// in the direction of the load).
pub fn vertical_acceleration(model: &RotorBearing, ts: &TimeSeries) -> Vec<f64> {
    ts.t.iter()
        .zip(&ts.states)
        .map(|(&t, y)| model.acceleration(t, y)[1])
        .collect()
}

/// `FTF = 14.44 Hz, BPFO = 115.5 Hz (= f_vc), BPFI = ..., BSF = ...` with four
/// significant decimals, one line.
pub fn frequencies_text(f: &CharacteristicFrequencies) -> String {
    format!(
        "FTF = {:.4} Hz, BPFO = {:.4} Hz (= f_vc: the outer ring is fixed), BPFI = {:.4} Hz, \
         BSF = {:.4} Hz (ball defect line 2 BSF = {:.4} Hz)",
        f.ftf,
        f.bpfo,
        f.bpfi,
        f.bsf,
        f.ball_defect()
    )
}

/// The frequencies as JSON, Hz, units in the key names.
pub fn frequencies_json(f: &CharacteristicFrequencies) -> serde_json::Value {
    serde_json::json!({
        "f_r_hz": f.f_r,
        "ftf_hz": f.ftf,
        "bpfo_hz": f.bpfo,
        "bpfi_hz": f.bpfi,
        "bsf_hz": f.bsf,
        "ball_defect_2bsf_hz": f.ball_defect(),
        "bpfo_is_f_vc": true,
        "contact_angle_deg": 0.0,
    })
}

fn peak_json(p: &EnvelopePeak, unit: &str) -> serde_json::Value {
    let mut v = serde_json::json!({
        "freq_hz": p.freq_hz,
        "labels": p.labels.iter().map(bearing_core::signal::envelope::EnvelopeLabel::ascii).collect::<Vec<_>>(),
    });
    v[format!("amplitude_{unit}")] = p.amplitude.into();
    v
}

/// An envelope analysis as JSON: the band, the labelled peaks (amplitudes in
/// `unit`, e.g. `m_per_s2`), the diagnosis; or why there is none.
pub fn envelope_json(a: &Result<EnvelopeAnalysis, EnvelopeError>, unit: &str) -> serde_json::Value {
    let a = match a {
        Ok(a) => a,
        Err(e) => return serde_json::json!({ "error": e.to_string() }),
    };
    let diagnosis = a.diagnosis.as_ref().map(|d| {
        serde_json::json!({
            "points_to": if d.decided() { d.kind.name() } else { "undecided" },
            "highest": d.kind.name(),
            "runner_up": d.runner_up.name(),
            "decisive_margin": bearing_core::signal::envelope::DECISIVE_MARGIN,
            "impact_rate_hz": d.impact_rate_hz,
            "margin": if d.margin.is_finite() { Some(d.margin) } else { None },
            "scores": d.scores.iter().map(|(k, s)| (k.name().to_string(), serde_json::json!(s)))
                .collect::<serde_json::Map<_, _>>(),
        })
    });
    serde_json::json!({
        "band_lo_hz": a.band.lo_hz,
        "band_hi_hz": a.band.hi_hz,
        "resolution_hz": a.spectrum.df,
        "peaks": a.peaks.iter().map(|p| peak_json(p, unit)).collect::<Vec<_>>(),
        "diagnosis": diagnosis,
    })
}

/// An envelope analysis for a terminal: the band, the strongest lines with their
/// names (at most `lines`), and the defect the spectrum points to.
pub fn envelope_text(
    a: &Result<EnvelopeAnalysis, EnvelopeError>,
    unit: &str,
    lines: usize,
) -> String {
    let a = match a {
        Ok(a) => a,
        Err(e) => return format!("envelope: none ({e})"),
    };
    let mut s = format!(
        "envelope of {:.0}-{:.0} Hz (resolution {:.3} Hz), strongest lines:",
        a.band.lo_hz, a.band.hi_hz, a.spectrum.df
    );
    for p in a.peaks.iter().take(lines) {
        let _ = write!(
            s,
            "\n  {:10.3} Hz  {:.3e} {unit}  {}",
            p.freq_hz,
            p.amplitude,
            p.names()
        );
    }
    s.push('\n');
    match &a.diagnosis {
        Some(d) if !d.decided() => {
            let _ = write!(
                s,
                "the envelope decides nothing: {} ({:.2}x the runner-up, below the {:.2}x \
                 a verdict needs)",
                d.verdict(),
                d.margin,
                bearing_core::signal::envelope::DECISIVE_MARGIN
            );
        }
        Some(d) => {
            let margin = if d.margin.is_finite() {
                format!("{:.2}x the runner-up", d.margin)
            } else {
                "no runner-up".to_string()
            };
            let _ = write!(
                s,
                "the envelope points to: {} defect (impact rate {:.3} Hz, {margin}); \
                 a healthy bearing's VC vibration is at BPFO too: compare the level with a \
                 healthy run",
                d.kind.name(),
                d.impact_rate_hz
            );
        }
        None => s.push_str(
            "the envelope points to no defect (no line at an impact rate, or the band holds \
             no signal)",
        ),
    }
    s
}

/// The envelope spectrum as CSV: `freq_hz,envelope_amplitude_<unit>`.
pub fn envelope_spectrum_csv(a: &EnvelopeAnalysis, unit: &str) -> String {
    let mut s = format!("freq_hz,envelope_amplitude_{unit}\n");
    for (f, x) in a.spectrum.freq.iter().zip(&a.spectrum.amp) {
        let _ = writeln!(s, "{f:.6},{x:e}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use bearing_core::config::Params;
    use bearing_core::signal::envelope::{analyse, Band};
    use std::f64::consts::PI;

    #[test]
    fn frequencies_say_bpfo_is_the_vc_frequency() {
        let m = RotorBearing::from_params(&Params::paper());
        let f = m.characteristic_frequencies();
        let t = frequencies_text(&f);
        assert!(t.contains("BPFO") && t.contains("= f_vc"), "{t}");
        let j = frequencies_json(&f);
        assert_eq!(j["bpfo_hz"].as_f64(), Some(f.bpfo));
        assert_eq!(j["bsf_hz"].as_f64(), Some(f.bsf));
        assert_eq!(j["ball_defect_2bsf_hz"].as_f64(), Some(2.0 * f.bsf));
    }

    #[test]
    fn an_amplitude_modulated_tone_is_reported_at_its_modulation() {
        // A 2 kHz carrier modulated at BPFI: the envelope has its one line at BPFI,
        // named so, and the diagnosis says inner. Whole periods in the record (1 s),
        // so every frequency lies on a bin and the amplitude is exact to the Hann
        // window's amplitude correction: m/2 within 2 %.
        let m = RotorBearing::from_params(&Params::paper());
        let f = m.characteristic_frequencies();
        let fs = 20_000.0;
        let fm = f.bpfi.round(); // on a 1 Hz bin
        let f = CharacteristicFrequencies { bpfi: fm, ..f };
        let x: Vec<f64> = (0..20_000)
            .map(|k| {
                let t = f64::from(k) / fs;
                (1.0 + 0.5 * (2.0 * PI * fm * t).cos()) * (2.0 * PI * 2000.0 * t).cos()
            })
            .collect();
        let a = analyse(&x, fs, &f, Some(Band::new(1500.0, 2500.0).unwrap()));
        let text = envelope_text(&a, "m_per_s2", 3);
        assert!(
            text.contains("BPFI") && text.contains("inner defect"),
            "{text}"
        );
        let j = envelope_json(&a, "m_per_s2");
        let p0 = &j["peaks"][0];
        assert!((p0["freq_hz"].as_f64().unwrap() - fm).abs() < 1e-6, "{p0}");
        let amp = p0["amplitude_m_per_s2"].as_f64().unwrap();
        assert!((amp / 0.5 - 1.0).abs() < 0.02, "{amp}");
        assert_eq!(j["diagnosis"]["points_to"], "inner");
        let csv = envelope_spectrum_csv(a.as_ref().unwrap(), "m_per_s2");
        assert!(csv.starts_with("freq_hz,envelope_amplitude_m_per_s2\n0.000000,"));
        let bad = analyse(&x[..4], fs, &f, None);
        assert!(envelope_json(&bad, "m")["error"].is_string());
    }
}
