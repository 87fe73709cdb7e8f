//! The reports of the analysis, in the formats the command line writes and the
//! figures embed: a run's time series as CSV, its spectral lines and summary as
//! JSON and text ([`super::steady::SteadyRun`]), and a sweep's Poincaré samples and
//! per-value table as CSV with its provenance as JSON
//! ([`super::sweep::SweepResult`], as methods). Units are SI unless a column's
//! name says otherwise.

use super::classify::Regime;
use super::run::TimeSeries;
use super::spectrum::Peak;
use super::steady::{SteadyRun, SteadySpec};
use super::sweep::{PointResult, SweepResult, SweepSpec};
use crate::config::Params;
use crate::model::RotorBearing;
use std::fmt::Write as _;

/// CSV of a time series: `t_s,u_m,v_m,du_m_per_s,dv_m_per_s`.
pub fn time_series_csv(ts: &TimeSeries) -> String {
    let mut s = String::with_capacity(ts.t.len() * 80);
    s.push_str("t_s,u_m,v_m,du_m_per_s,dv_m_per_s\n");
    for (t, y) in ts.t.iter().zip(&ts.states) {
        let _ = writeln!(s, "{t:.9},{:e},{:e},{:e},{:e}", y[0], y[1], y[2], y[3]);
    }
    s
}

/// CSV of a time series with the rotor's accelerations from the equations of
/// motion of `model`: `t_s,u_m,v_m,du_m_per_s,dv_m_per_s,ddu_m_per_s2,ddv_m_per_s2`
/// (`bearing simulate --out`; accelerometers are what engineers have).
pub fn time_series_with_acceleration_csv(ts: &TimeSeries, model: &RotorBearing) -> String {
    let mut s = String::with_capacity(ts.t.len() * 110);
    s.push_str("t_s,u_m,v_m,du_m_per_s,dv_m_per_s,ddu_m_per_s2,ddv_m_per_s2\n");
    for (&t, y) in ts.t.iter().zip(&ts.states) {
        let a = model.acceleration(t, y);
        let _ = writeln!(
            s,
            "{t:.9},{:e},{:e},{:e},{:e},{:e},{:e}",
            y[0], y[1], y[2], y[3], a[0], a[1]
        );
    }
    s
}

/// Spectral lines as JSON, SI: `[{"freq_hz", "amplitude_m", "label"}, ...]`.
pub fn peaks_json(peaks: &[Peak]) -> serde_json::Value {
    peaks
        .iter()
        .map(|p| {
            serde_json::json!({
                "freq_hz": p.freq_hz,
                "amplitude_m": p.amplitude,
                "label": p.label.map(|l| l.ascii()),
            })
        })
        .collect()
}

/// The JSON summary of `bearing simulate`.
pub fn summary_json(params: &Params, spec: &SteadySpec, run: &SteadyRun) -> serde_json::Value {
    serde_json::json!({
        // C_b as used: given, or computed from [bearing.material] (eqs. 10-12)
        "hertz_constant_n_per_m1_5": RotorBearing::from_params(params).bearing.c_b,
        "f_r_hz": run.f_r,
        "f_vc_hz": run.f_vc,
        "bn": if run.f_r > 0.0 { run.f_vc / run.f_r } else { f64::NAN },
        "peaks": peaks_json(&run.peaks),
        "spectrum_resolution_hz": run.spectrum.df,
        "y_min_m": run.obs.y_min,
        "y_max_m": run.obs.y_max,
        "regime": run.obs.regime.to_string(),
        "k01": run.obs.k01,
        "lyapunov_per_s": run.obs.lyapunov,
        "section_period_s": run.obs.section_period_s,
        "solver": run.stats,
        "run": spec,
        "params": params,
    })
}

/// Two lines for a terminal.
pub fn summary_text(run: &SteadyRun) -> String {
    let dom = run
        .dominant()
        .map(|p| {
            format!(
                "{:.2} Hz{}",
                p.freq_hz,
                p.label.map(|l| format!(" ({l})")).unwrap_or_default()
            )
        })
        .unwrap_or_else(|| "none".into());
    format!(
        "f_r = {:.3} Hz, f_vc = {:.3} Hz, dominant {dom}, Y in [{:.4}, {:.4}] µm, {} (K = {:.2}, λ = {:.3} 1/s)\nsolver: {}",
        run.f_r,
        run.f_vc,
        run.obs.y_min * 1e6,
        run.obs.y_max * 1e6,
        run.obs.regime,
        run.obs.k01,
        run.obs.lyapunov,
        run.stats
    )
}

impl SweepResult {
    /// Poincaré samples: parameter (its unit), direction, sample index, Y (m).
    pub fn samples_csv(&self) -> String {
        samples_header(&self.spec) + &samples_rows(&self.points)
    }

    /// One row per value and direction.
    pub fn table_csv(&self) -> String {
        table_header(&self.spec) + &table_rows(&self.points)
    }

    /// Parameters, spec, solver settings and statistics, version, revision, timing.
    /// Everything but `wall_s`, `threads` and the statistics' `wall` is
    /// deterministic: [`sweep_identity`] and the summed statistics.
    pub fn provenance_json(&self) -> serde_json::Value {
        let mut v = sweep_identity(&self.params, &self.spec);
        v["solver"]["statistics"] = serde_json::json!(self.stats);
        v["points"] = serde_json::json!(self.points.len());
        v["threads"] = serde_json::json!(self.threads);
        v["wall_s"] = serde_json::json!(self.wall.as_secs_f64());
        v
    }
}

/// The header of [`SweepResult::samples_csv`]: the swept key with its unit
/// (`speed_rpm`) first.
pub fn samples_header(spec: &SweepSpec) -> String {
    format!("{},direction,sample,y_m\n", spec.parameter.key())
}

/// The rows of [`SweepResult::samples_csv`] for `points`.
pub fn samples_rows(points: &[PointResult]) -> String {
    let mut s = String::new();
    for p in points {
        for (k, y) in p.obs.section_y().enumerate() {
            let _ = writeln!(s, "{},{},{},{:e}", p.value, p.direction.name(), k, y);
        }
    }
    s
}

/// The header of [`SweepResult::table_csv`].
pub fn table_header(spec: &SweepSpec) -> String {
    format!(
        "{},direction,class,period,k01,lyapunov_per_s,y_min_m,y_max_m\n",
        spec.parameter.key()
    )
}

/// The rows of [`SweepResult::table_csv`] for `points`.
pub fn table_rows(points: &[PointResult]) -> String {
    let mut s = String::new();
    for p in points {
        let period = match p.obs.regime {
            Regime::Periodic { period } => period.to_string(),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{:.4},{:.4e},{:e},{:e}",
            p.value,
            p.direction.name(),
            p.obs.regime.short_name(),
            period,
            p.obs.k01,
            p.obs.lyapunov,
            p.obs.y_min,
            p.obs.y_max
        );
    }
    s
}

/// What determines a sweep's result: program, version, revision, parameters, spec
/// and solver settings (the provenance without the statistics and timing).
pub fn sweep_identity(params: &Params, spec: &SweepSpec) -> serde_json::Value {
    serde_json::json!({
        "program": "bearing-dynamics",
        "version": env!("CARGO_PKG_VERSION"),
        "git_revision": crate::provenance::git_revision(),
        "params": params,
        "sweep": spec,
        "section_note": "Y sampled at t_k = t_0 + k T, t_0 a whole number of forcing periods after the transient",
        "solver": {
            "method": "Dormand-Prince 5(4), PI step control, dense output",
            "rel_tol": params.solver.rel_tol,
            "abs_tol_nm": params.solver.abs_tol_nm,
        },
    })
}
