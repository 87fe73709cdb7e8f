//! The reports of the analysis, in the formats the command line writes and the
//! figures embed: a run's time series as CSV, its spectral lines and summary as
//! JSON and text ([`bearing_core::dynamics::steady::SteadyRun`]), and a sweep's Poincaré samples and
//! per-value table as CSV with its provenance as JSON
//! ([`bearing_core::dynamics::sweep::SweepResult`], as methods). Units are SI unless a column's
//! name says otherwise.

use bearing_core::config::Params;
use bearing_core::dynamics::classify::{Inconsistency, Regime};
use bearing_core::dynamics::observe::Observation;
use bearing_core::dynamics::run::TimeSeries;
use bearing_core::dynamics::steady::{SteadyRun, SteadySpec};
use bearing_core::dynamics::sweep::{PointResult, SweepResult, SweepSpec};
use bearing_core::model::RotorBearing;
use bearing_core::signal::spectrum::Peak;
use std::fmt::Write as _;

/// CSV of a time series with the rotor's accelerations from the equations of
/// motion of `model`: `t_s,u_m,v_m,du_m_per_s,dv_m_per_s,ddu_m_per_s2,ddv_m_per_s2`
/// (`bearing simulate`'s output; accelerometers are what engineers have).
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
        // Bn = f_vc / f_r: VC (varying-compliance) cycles per shaft turn
        "bn_vc_cycles_per_shaft_turn": if run.f_r > 0.0 { run.f_vc / run.f_r } else { f64::NAN },
        "peaks": peaks_json(&run.peaks),
        "spectrum_resolution_hz": run.spectrum.df,
        "y_min_m": run.obs.y_min,
        "y_max_m": run.obs.y_max,
        "regime": run.obs.regime.to_string(),
        "whereabouts": run.obs.whereabouts,
        "inconsistency": inconsistency_json(run.obs.inconsistency.as_ref()),
        "k01": run.obs.k01,
        // lambda_1 >= lambda_2 of the (q, q') flow (QR on the variational
        // equations), lambda_1's standard error, and the spectrum's lattice test
        "lyapunov_per_s": run.obs.lyapunov,
        "lyapunov_exponents_per_s": [run.obs.lyapunov, run.obs.lyapunov_2],
        "lyapunov_error_per_s": run.obs.lyapunov_error,
        "lattice": run.obs.lattice,
        "section_period_s": run.obs.section_period_s,
        "csv_window": csv_window_json(run),
        "solver": run.stats,
        "run": spec,
        "params": params,
    })
}

/// The window the CSV covers, as run: the transient rounded up to the next whole
/// forcing period `T_F`, the duration down to whole forcing periods (at least one),
/// so that the spectrum's lines fall on bins ([`bearing_core::dynamics::steady::RunPlan`]).
pub(crate) fn csv_window_json(run: &SteadyRun) -> serde_json::Value {
    let t = &run.steady.t;
    let dt = if t.len() > 1 { t[1] - t[0] } else { f64::NAN };
    let duration = dt * t.len() as f64;
    serde_json::json!({
        "t_first_s": t.first(),
        "t_last_s": t.last(),
        "samples": t.len(),
        "sample_interval_s": dt,
        "duration_s": duration,
        "forcing_period_s": run.obs.forcing_period_s,
        "forcing_periods": (duration / run.obs.forcing_period_s).round(),
    })
}

/// A regime the exponent contradicts, for JSON: its numbers, the code of the
/// table's `flag` column and why, in words; null when they agree.
pub(crate) fn inconsistency_json(i: Option<&Inconsistency>) -> serde_json::Value {
    match i {
        None => serde_json::Value::Null,
        Some(i) => serde_json::json!({
            "code": Inconsistency::CODE,
            "lyapunov_per_forcing_period": i.lyapunov_per_forcing_period,
            "solver_noise_ratio": i.solver_noise_ratio,
            "why": i.to_string(),
        }),
    }
}

/// The regime in words, with what made it an escape: how far the rotor went or
/// how long it flew free.
pub(crate) fn regime_text(obs: &Observation) -> String {
    let (w, forcing_period_s) = (&obs.whereabouts, obs.forcing_period_s);
    if obs.regime != Regime::Escape {
        return obs.regime.to_string();
    }
    if !w.touched && w.contact_free_s >= forcing_period_s {
        format!(
            "{} (no ball in contact for {:.4} s; a forcing period is {:.4} s)",
            obs.regime, w.contact_free_s, forcing_period_s
        )
    } else {
        format!(
            "{} (|q| reached {:.4} µm, beyond the {:.4} µm at which the balls would be \
             deformed by 1 % of their diameter)",
            obs.regime,
            w.displacement_max_m * 1e6,
            w.escape_radius_m * 1e6
        )
    }
}

/// Two lines for a terminal (three when the regime and the exponent disagree).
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
    let mut text = format!(
        "f_r = {:.3} Hz, f_vc = {:.3} Hz, dominant {dom}, Y in [{:.4}, {:.4}] µm, {} (K = {:.2}, λ1 = {:.3} ± {:.3} 1/s, λ2 = {:.3} 1/s)\nsolver: {}",
        run.f_r,
        run.f_vc,
        run.obs.y_min * 1e6,
        run.obs.y_max * 1e6,
        regime_text(&run.obs),
        run.obs.k01,
        run.obs.lyapunov,
        run.obs.lyapunov_error,
        run.obs.lyapunov_2,
        run.stats
    );
    if let Some(i) = &run.obs.inconsistency {
        let _ = write!(text, "\nnote: {} is {i}", run.obs.regime);
    }
    text
}

/// What the columns and class codes of [`SweepResult::table_csv`] mean, for the
/// provenance JSON beside the CSV: the CSV itself stays plain (one header row, no
/// comment lines), so that every CSV reader takes it as it is.
pub(crate) fn table_legend_json() -> serde_json::Value {
    let codes: serde_json::Map<String, serde_json::Value> =
        bearing_core::dynamics::classify::CLASS_CODES
            .iter()
            .map(|(c, what)| (c.to_string(), what.to_string().into()))
            .collect();
    serde_json::json!({
        "columns": {
            "first column": "the swept value, in the unit its name ends with (speed_rpm: rpm)",
            "direction": "up or down: the order in which the warm-started values ran",
            "class": "class code, see class_codes",
            "period": "forcing periods after which the section repeats (Pk classes only), count",
            "k01": "the 0-1 test's K of the section's Y, dimensionless: near 0 regular, near 1 chaotic; NaN below 100 samples",
            "lyapunov_per_s": "largest Lyapunov exponent lambda_1 (QR on the variational equations), 1/s",
            "lyapunov_2_per_s": "second largest Lyapunov exponent lambda_2, 1/s",
            "y_min_m": "lowest Y over the observation, m",
            "y_max_m": "highest Y over the observation, m",
            "q_max_m": "largest displacement |q| = sqrt(X^2 + Y^2) over the observation, m",
            "flag": format!("empty, or {}: the class is periodic or equilibrium, yet the Lyapunov exponent is above 0.1 per forcing period", Inconsistency::CODE),
        },
        "class_codes": codes,
    })
}

/// The written forms of a sweep's result (a trait, since the result is the core's
/// type and its files are this crate's).
pub trait SweepReport {
    /// Poincaré samples: parameter (its unit), direction, sample index, Y (m).
    fn samples_csv(&self) -> String;
    /// One row per value and direction (see [`SweepResult`]'s implementation).
    fn table_csv(&self) -> String;
    /// Parameters, spec, solver settings and statistics, version, revision, timing.
    fn provenance_json(&self) -> serde_json::Value;
}

impl SweepReport for SweepResult {
    /// Poincaré samples: parameter (its unit), direction, sample index, Y (m).
    fn samples_csv(&self) -> String {
        samples_header(&self.spec) + &samples_rows(&self.points)
    }

    /// One row per value and direction: the class code
    /// ([`bearing_core::dynamics::classify::CLASS_CODES`]), the period, the 0-1 test's K, the
    /// exponent, the range of Y, the largest |q|, and `flag`: empty, or
    /// [`Inconsistency::CODE`] when the class and the exponent disagree.
    fn table_csv(&self) -> String {
        table_header(&self.spec) + &table_rows(&self.points)
    }

    /// Parameters, spec, solver settings and statistics, version, revision, timing.
    /// Everything but `wall_s`, `threads` and the statistics' `wall_s` is
    /// deterministic: [`sweep_identity`] and the summed statistics.
    fn provenance_json(&self) -> serde_json::Value {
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
        "{},direction,class,period,k01,lyapunov_per_s,lyapunov_2_per_s,y_min_m,y_max_m,q_max_m,flag\n",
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
        let flag = p.obs.inconsistency.map_or("", |_| Inconsistency::CODE);
        let _ = writeln!(
            s,
            "{},{},{},{},{:.4},{:.4e},{:.4e},{:e},{:e},{:e},{flag}",
            p.value,
            p.direction.name(),
            p.obs.regime.short_name(),
            period,
            p.obs.k01,
            p.obs.lyapunov,
            p.obs.lyapunov_2,
            p.obs.y_min,
            p.obs.y_max,
            p.obs.whereabouts.displacement_max_m,
        );
    }
    s
}

/// The parameters a sweep holds fixed: its set without the swept key (and without
/// `radial_load_n` when the load follows the weight), so that the record does not
/// state a value the sweep never used.
fn fixed_params_json(params: &Params, spec: &SweepSpec) -> serde_json::Value {
    let mut v = serde_json::to_value(params).unwrap_or_default();
    let mut swept = vec![spec.parameter.key()];
    if spec.load_follows_weight {
        swept.push("radial_load_n");
    }
    for section in v.as_object_mut().into_iter().flat_map(|m| m.values_mut()) {
        if let Some(fields) = section.as_object_mut() {
            swept.iter().for_each(|k| drop(fields.remove(*k)));
        }
    }
    v
}

/// What determines a sweep's result: program, version, revision, parameters, spec
/// and solver settings (the provenance without the statistics and timing).
pub fn sweep_identity(params: &Params, spec: &SweepSpec) -> serde_json::Value {
    serde_json::json!({
        "program": "bearing-dynamics",
        "version": env!("CARGO_PKG_VERSION"),
        "git_revision": crate::provenance::git_revision(),
        "params": fixed_params_json(params, spec),
        "sweep": spec,
        "table_legend": table_legend_json(),
        "section_note": "Y sampled at t_k = t_0 + k T, t_0 a whole number of forcing periods after the transient",
        "solver": {
            "method": "Dormand-Prince 5(4), PI step control, dense output",
            "rel_tol": params.solver.rel_tol,
            "abs_tol_nm": params.solver.abs_tol_nm,
        },
    })
}

#[cfg(test)]
mod tests {
    //! What the terminal and the summary say about a response, from observations
    //! made by hand.
    use bearing_core::dynamics::classify::{check, Evidence, Inconsistency, Regime, Whereabouts};

    /// A run's report from an observation by hand: what the terminal and the
    /// summary say about an escape and about a verdict the exponent contradicts.
    fn reported(regime: Regime, w: Whereabouts, i: Option<Inconsistency>) -> String {
        use bearing_core::dynamics::observe::Observation;
        use bearing_core::dynamics::run::TimeSeries;
        use bearing_core::dynamics::steady::{SteadyRun, SteadySpec};
        use bearing_core::signal::spectrum::Spectrum;
        let run = SteadyRun {
            full: TimeSeries::default(),
            steady: TimeSeries {
                t: vec![0.3, 0.4],
                states: vec![[0.0; 4]; 2],
            },
            spectrum: Spectrum {
                freq: vec![],
                amp: vec![],
                df: 1.0,
            },
            peaks: vec![],
            f_r: 20.0,
            f_vc: 70.0,
            obs: Observation {
                section: vec![],
                section_period_s: 1.0 / 70.0,
                t0: 0.3,
                forcing_period_s: 0.1,
                regime,
                k01: 0.0,
                lyapunov: 2.0,
                lyapunov_2: f64::NAN,
                lyapunov_error: f64::NAN,
                lattice: None,
                y_min: -6e-6,
                y_max: -5e-6,
                whereabouts: w,
                inconsistency: i,
                stats: Default::default(),
            },
            stats: Default::default(),
        };
        let params = bearing_core::config::Params::paper();
        let json = crate::report::summary_json(&params, &SteadySpec::default(), &run);
        assert_eq!(json["regime"], regime.to_string());
        match i {
            Some(_) => assert_eq!(json["inconsistency"]["code"], Inconsistency::CODE),
            None => assert!(json["inconsistency"].is_null()),
        }
        crate::report::summary_text(&run)
    }

    #[test]
    fn the_reports_say_why_a_rotor_escaped_and_when_a_verdict_is_in_doubt() {
        let out = Whereabouts {
            displacement_max_m: 1e-3,
            escape_radius_m: 68.5e-6,
            contact_free_s: 0.0,
            touched: true,
        };
        let text = reported(Regime::Escape, out, None);
        assert!(
            text.contains("escape / free flight (|q| reached 1000.0000 µm, beyond the 68.5000 µm"),
            "{text}"
        );
        let free = Whereabouts {
            displacement_max_m: 1e-6,
            contact_free_s: 0.25,
            touched: false,
            ..out
        };
        let text = reported(Regime::Escape, free, None);
        assert!(
            text.contains("no ball in contact for 0.2500 s; a forcing period is 0.1000 s"),
            "{text}"
        );
        // Period-1 with 0.2 per forcing period: printed with the note, not alone.
        // A periodic section (period 1 at T_F = 0.1 s) over a 10 µm range, held.
        let e = Evidence {
            section: vec![-5e-6; 40],
            signal_range: 1e-5,
            k01: 0.0,
            lyapunov: 2.0,
            lyapunov_2: -170.0,
            lyapunov_error: 1.0,
            lattice: None,
            forcing_frequency_hz: 10.0,
            forced: true,
            whereabouts: Whereabouts::HELD,
        };
        let i = check(&e, Regime::Periodic { period: 1 }, (1e-3, 1e-6));
        let text = reported(Regime::Periodic { period: 1 }, Whereabouts::HELD, i);
        let note = text.lines().last().unwrap();
        assert!(
            note.starts_with("note: period-1 is inconsistent: the section repeats"),
            "{text}"
        );
        let text = reported(Regime::Periodic { period: 1 }, Whereabouts::HELD, None);
        assert_eq!(text.lines().count(), 2, "{text}");
    }
}
