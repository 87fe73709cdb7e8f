//! Reading back what our commands write: the sweep's samples and table, a run's
//! CSV, an envelope spectrum, the parameter set of a record, and the Poincaré
//! section of a sampled run. Messages name the line and the column.

use bearing_core::config::Params;
use bearing_core::dynamics::classify::Regime;
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{Direction, SweepParameter};
use bearing_core::signal::envelope::{EnvelopeLabel, Family};
use serde_json::Value;

/// The sweepable parameter whose key (`speed_rpm`) heads a table's first column.
pub fn sweep_parameter(key: &str) -> Option<SweepParameter> {
    SweepParameter::all().find(|p| p.key() == key)
}

/// The data rows of a CSV (after its header), with their line numbers.
fn rows(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines()
        .enumerate()
        .skip(1)
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.is_empty())
        .map(|(i, l)| (i, l.split(',').collect()))
}

fn num(f: &[&str], k: usize, line: usize) -> Result<f64, String> {
    f.get(k)
        .and_then(|s| s.parse::<f64>().ok())
        .ok_or_else(|| format!("line {line}, column {}: not a number", k + 1))
}

fn direction(f: &[&str], line: usize) -> Result<Direction, String> {
    match f.get(1) {
        Some(&"up") => Ok(Direction::Up),
        Some(&"down") => Ok(Direction::Down),
        other => Err(format!(
            "line {line}, column 2: direction {other:?}, not up or down"
        )),
    }
}

fn first_key(text: &str) -> Result<SweepParameter, String> {
    let key = text
        .lines()
        .next()
        .unwrap_or("")
        .split(',')
        .next()
        .unwrap_or("");
    sweep_parameter(key).ok_or_else(|| format!("`{key}` is not a sweepable key"))
}

/// A sweep's section samples: `(value, direction, Y in m)`.
pub type Samples = Vec<(f64, Direction, f64)>;
/// A sweep's classes: `(value, direction, class)`.
pub(crate) type Verdicts = Vec<(f64, Direction, Regime)>;

/// `bearing sweep --out`: `(value, direction, Y in m)` of every sample.
pub fn sweep_samples(text: &str) -> Result<(SweepParameter, Samples), String> {
    let p = first_key(text)?;
    let mut out = vec![];
    for (line, f) in rows(text) {
        if f.len() != 4 {
            return Err(format!("line {line}: {} columns, not 4", f.len()));
        }
        out.push((num(&f, 0, line)?, direction(&f, line)?, num(&f, 3, line)?));
    }
    if out.is_empty() {
        return Err("no samples".into());
    }
    Ok((p, out))
}

/// `bearing sweep --table`: `(value, direction, class)` of every value.
pub fn sweep_table(text: &str) -> Result<(SweepParameter, Verdicts), String> {
    let p = first_key(text)?;
    let mut out = vec![];
    for (line, f) in rows(text) {
        let code = f.get(2).copied().unwrap_or("");
        let regime = Regime::from_short_name(code)
            .ok_or_else(|| format!("line {line}, column 3: class `{code}` is not a class code"))?;
        out.push((num(&f, 0, line)?, direction(&f, line)?, regime));
    }
    Ok((p, out))
}

/// A record's section period (`"vc"`, `"shaft"`, `"forcing"`).
pub(crate) fn section_of(v: &Value) -> Result<SectionPeriod, String> {
    serde_json::from_value(v.clone()).map_err(|e| format!("section {v}: {e}"))
}

/// A record's parameter set. A sweep's record leaves the swept key out (it changes
/// at every value): the keys it has are laid over the paper's set, whose value of
/// the swept key is then a stand-in, used for nothing that depends on it.
pub(crate) fn params_of(v: &Value) -> Result<Params, String> {
    fn overlay(base: &mut Value, top: &Value) {
        match (base, top) {
            (Value::Object(b), Value::Object(t)) => {
                for (k, tv) in t {
                    match b.get_mut(k) {
                        Some(bv) if bv.is_object() => overlay(bv, tv),
                        _ => {
                            b.insert(k.clone(), tv.clone());
                        }
                    }
                }
            }
            (b, t) => *b = t.clone(),
        }
    }
    if !v.is_object() {
        return Err("no parameter set at `params`".into());
    }
    let mut base = serde_json::to_value(Params::paper()).map_err(|e| e.to_string())?;
    overlay(&mut base, v);
    serde_json::from_value(base).map_err(|e| format!("its `params`: {e}"))
}

/// A run's CSV: time, X, Y, their velocities and, when written, the vertical
/// acceleration.
#[derive(Debug, Clone, Default)]
pub(crate) struct RunSeries {
    pub t: Vec<f64>,
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub dv: Vec<f64>,
    pub ddv: Option<Vec<f64>>,
}

/// `bearing simulate --out`: `t_s,u_m,v_m,du_m_per_s,dv_m_per_s[,ddu..,ddv..]`,
/// uniformly sampled.
pub(crate) fn run_csv(text: &str) -> Result<RunSeries, String> {
    let header: Vec<&str> = text.lines().next().unwrap_or("").split(',').collect();
    let ddv_col = header.iter().position(|c| c.trim_end() == "ddv_m_per_s2");
    let mut s = RunSeries {
        ddv: ddv_col.map(|_| vec![]),
        ..RunSeries::default()
    };
    for (line, f) in rows(text) {
        if f.len() != header.len() {
            return Err(format!(
                "line {line}: {} columns, the header has {}",
                f.len(),
                header.len()
            ));
        }
        s.t.push(num(&f, 0, line)?);
        s.u.push(num(&f, 1, line)?);
        s.v.push(num(&f, 2, line)?);
        s.dv.push(num(&f, 4, line)?);
        if let (Some(k), Some(d)) = (ddv_col, s.ddv.as_mut()) {
            d.push(num(&f, k, line)?);
        }
    }
    let n = s.t.len();
    if n < 4 {
        return Err(format!("{n} samples: too few to draw"));
    }
    let dt = (s.t[n - 1] - s.t[0]) / (n - 1) as f64;
    // Times are printed to 1 ns: uniform means every step within 1 % of the mean
    // (as `bearing envelope` requires of a time column).
    let uneven =
        s.t.windows(2)
            .position(|w| ((w[1] - w[0]) - dt).abs() > 0.01 * dt);
    if dt.is_nan() || dt <= 0.0 || uneven.is_some() {
        return Err(format!(
            "the time column is not uniformly sampled (line {})",
            uneven.map_or(2, |i| i + 3)
        ));
    }
    Ok(s)
}

/// The cubic Hermite interpolant of samples `y` with slopes `m` (per unit of time)
/// on the uniform grid `t0 + i dt`, at `tau`; `None` outside the grid. Its error is
/// `O(dt^4)`: a tenth of a per mille of the amplitude with 14 samples a period
/// (`(2 pi / 14)^4 / 384`), where linear interpolation would be off by 2.5 %.
pub fn hermite(y: &[f64], m: &[f64], t0: f64, dt: f64, tau: f64) -> Option<f64> {
    // The grid's ends, to within the rounding of `tau - t0` (1e-9 of a step).
    let last = (y.len() - 1) as f64;
    let x = (tau - t0) / dt;
    if x.is_nan() || x < -1e-9 || x > last + 1e-9 {
        return None;
    }
    let x = x.clamp(0.0, last);
    let i = (x.floor() as usize).min(y.len() - 2);
    let s = x - i as f64;
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    Some(h00 * y[i] + h10 * dt * m[i] + h01 * y[i + 1] + h11 * dt * m[i + 1])
}

/// The Poincaré section of a sampled run: `(Y, dY/dt)` at `t_0 + k T` over the
/// record (`t_0` its first sample, a whole number of forcing periods after the
/// transient, as the run's own section), interpolated by [`hermite`] (dY/dt
/// linearly when the CSV has no acceleration).
pub fn section(s: &RunSeries, period_s: f64) -> Vec<(f64, f64)> {
    let n = s.t.len();
    let (t0, dt) = (s.t[0], (s.t[n - 1] - s.t[0]) / (n - 1) as f64);
    if !(period_s.is_finite() && period_s > 0.0) {
        return vec![];
    }
    let mut out = vec![];
    for k in 0.. {
        let tau = t0 + f64::from(k) * period_s;
        if tau > s.t[n - 1] + 1e-9 * dt {
            break;
        }
        let tau = tau.min(s.t[n - 1]);
        let y = hermite(&s.v, &s.dv, t0, dt, tau);
        let dy = match &s.ddv {
            Some(a) => hermite(&s.dv, a, t0, dt, tau),
            None => {
                let x = ((tau - t0) / dt).clamp(0.0, (n - 1) as f64);
                let i = (x.floor() as usize).min(n - 2);
                let f = x - i as f64;
                Some(s.dv[i] * (1.0 - f) + s.dv[i + 1] * f)
            }
        };
        if let (Some(y), Some(dy)) = (y, dy) {
            out.push((y, dy));
        }
    }
    out
}

/// `bearing envelope --out`: the column it analysed, and the spectrum.
pub fn envelope_csv(text: &str) -> Result<(String, Vec<f64>, Vec<f64>), String> {
    let header = text.lines().next().unwrap_or("").trim_end_matches('\r');
    let column = header
        .split(',')
        .nth(1)
        .and_then(|c| c.strip_prefix("envelope_amplitude_"))
        .ok_or("not an envelope spectrum header")?
        .to_string();
    let (mut freq, mut amp) = (vec![], vec![]);
    for (line, f) in rows(text) {
        freq.push(num(&f, 0, line)?);
        amp.push(num(&f, 1, line)?);
    }
    if freq.len() < 2 {
        return Err(format!("{} bins: too few to draw", freq.len()));
    }
    Ok((column, freq, amp))
}

/// Harmonics and sideband orders searched when reading a line's name back.
const MAX_NAME_ORDER: u32 = 12;

/// An envelope line's name as the JSON has it (`EnvelopeLabel::ascii`: `BPFI-f_r`,
/// `2BSF+FTF`) in the figures' spelling (`BPFI − f_r`, `2 BSF + FTF`, fig22's): the
/// label whose ASCII form it is, written as the figures write it; a name of no
/// label (a newer writer's) is kept as it is.
pub(crate) fn envelope_label_markup(ascii: &str) -> String {
    let orders = || 1..=MAX_NAME_ORDER;
    for family in Family::ALL {
        for harmonic in orders() {
            let mut candidates = vec![None];
            for m in [Family::Shaft, Family::Ftf] {
                for o in orders() {
                    let o = o as i32;
                    candidates.push(Some((m, o)));
                    candidates.push(Some((m, -o)));
                }
            }
            for sideband in candidates {
                let l = EnvelopeLabel {
                    family,
                    harmonic,
                    sideband,
                };
                if l.ascii() == ascii {
                    return l.to_string();
                }
            }
        }
    }
    ascii.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn hermite_interpolation_is_fourth_order_on_a_sine() {
        // 14 samples a period: the module docs' bound (2 pi / 14)^4 / 384 = 1.1e-4.
        let (dt, w) = (1.0 / 14.0, TAU);
        let t: Vec<f64> = (0..60).map(|i| f64::from(i) * dt).collect();
        let y: Vec<f64> = t.iter().map(|t| (w * t).sin()).collect();
        let m: Vec<f64> = t.iter().map(|t| w * (w * t).cos()).collect();
        let mut worst: f64 = 0.0;
        for k in 0..500 {
            let tau = 0.3 + f64::from(k) * 0.007;
            let e = (hermite(&y, &m, 0.0, dt, tau).unwrap() - (w * tau).sin()).abs();
            worst = worst.max(e);
        }
        assert!(worst < 1.2e-4, "{worst}");
        assert!(worst > 1e-6, "not exact: {worst}");
        assert_eq!(hermite(&y, &m, 0.0, dt, -0.01), None);
        assert_eq!(hermite(&y, &m, 0.0, dt, 59.0 * dt), Some(y[59]));
    }

    #[test]
    fn the_section_of_a_sampled_sine_is_one_point_repeated() {
        // Period 0.1 s sampled at 1 kHz; a section every period: every point the
        // same (Y, dY/dt) as at t = 0.
        let dt = 1e-3;
        let t: Vec<f64> = (0..1001).map(|i| f64::from(i) * dt).collect();
        let v: Vec<f64> = t.iter().map(|t| (TAU * 10.0 * t).cos()).collect();
        let dv: Vec<f64> = t
            .iter()
            .map(|t| -TAU * 10.0 * (TAU * 10.0 * t).sin())
            .collect();
        let ddv: Vec<f64> = v.iter().map(|v| -(TAU * 10.0).powi(2) * v).collect();
        let s = RunSeries {
            u: v.clone(),
            v,
            dv,
            ddv: Some(ddv),
            t,
        };
        let pts = section(&s, 0.1);
        assert_eq!(pts.len(), 11);
        for p in &pts {
            assert!((p.0 - 1.0).abs() < 1e-9 && p.1.abs() < 1e-6, "{p:?}");
        }
    }

    #[test]
    fn envelope_names_read_back_as_the_figures_write_them() {
        for (ascii, shown) in [
            ("BPFI-f_r", "BPFI \u{2212} f_r"),
            ("2BSF+FTF", "2 BSF + FTF"),
            ("BPFO=f_vc", "BPFO = f_vc"),
            ("3BPFO=3f_vc", "3 BPFO = 3 f_vc"),
            ("something new", "something new"),
        ] {
            assert_eq!(envelope_label_markup(ascii), shown);
        }
    }

    #[test]
    fn a_sweep_record_without_its_swept_key_gives_the_geometry() {
        let mut v = serde_json::to_value(Params::paper().set("balls", "9").unwrap()).unwrap();
        v["operating"].as_object_mut().unwrap().remove("speed_rpm");
        let p = params_of(&v).unwrap();
        assert_eq!(p.bearing.balls, 9);
        assert!(params_of(&Value::Null).is_err());
    }

    #[test]
    fn bad_rows_are_named_by_line_and_column() {
        let e = sweep_samples("speed_rpm,direction,sample,y_m\n0,up,0,x\n").unwrap_err();
        assert!(e.contains("line 2, column 4"), "{e}");
        let e = sweep_table("speed_rpm,direction,class,period\n0,sideways,E,\n").unwrap_err();
        assert!(e.contains("line 2, column 2"), "{e}");
        let e = sweep_table("speed_rpm,direction,class,period\n0,up,Q,\n").unwrap_err();
        assert!(e.contains("`Q`"), "{e}");
    }
}
