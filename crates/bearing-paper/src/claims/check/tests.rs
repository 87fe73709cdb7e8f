//! Every statistic on synthetic inputs with known answers: spectra made of chosen
//! lines (every line on a bin, so its amplitude is exact), sections and sweeps made of
//! chosen values.

use super::compare::{phase_at, wrap_degrees};
use super::regime::{class_distance, forcing_period, section_residual};
use super::spectral::{line_amplitude, line_grows};
use super::sweep::{census, visual_class};
use super::*;
use crate::claims::{Readings, RegimeReading};
use bearing_core::dynamics::classify::{Regime, Whereabouts, LYAPUNOV_CHAOS_PER_PERIOD};
use bearing_core::dynamics::observe::Observation;
use bearing_core::dynamics::run::TimeSeries;
use bearing_core::dynamics::steady::{SteadyRun, MAX_PEAKS, MIN_RELATIVE_PEAK};
use bearing_core::dynamics::sweep::{Direction, PointResult, SweepResult, SweepSpec};
use bearing_core::signal::spectrum::{amplitude_spectrum, find_peaks};
use std::f64::consts::PI;

const F_R: f64 = 10.0;
const F_VC: f64 = 35.0; // Bn = 3.5: the forcing period is 2 / f_r = 0.2 s
const FS: f64 = 1000.0;

fn line(s: &str) -> Line {
    Line(s.parse().unwrap())
}

/// A point whose steady Y is `sum amp cos(2 pi f t + phase)` over 2 s (10 forcing
/// periods: 0.5 Hz bins, every combination of 10 and 35 Hz on a bin), its spectrum
/// and peaks computed as `steady::analyse` does, and a VC section of Y at
/// `t = k / f_vc`.
fn point(lines: &[(&str, f64, f64)], regime: Regime, lyapunov: f64) -> SteadyRun {
    let n = (2.0 * FS) as usize;
    let freqs: Vec<(f64, f64, f64)> = lines
        .iter()
        .map(|(l, a, ph)| (line(l).0.frequency(F_VC, F_R), *a, *ph))
        .collect();
    let y_at = |t: f64| {
        freqs
            .iter()
            .map(|(f, a, ph)| a * (2.0 * PI * f * t + ph).cos())
            .sum::<f64>()
    };
    let t: Vec<f64> = (0..n).map(|k| k as f64 / FS).collect();
    let states: Vec<[f64; 4]> = t.iter().map(|&t| [0.0, y_at(t), 0.0, 0.0]).collect();
    let y: Vec<f64> = states.iter().map(|s| s[1]).collect();
    let spectrum = amplitude_spectrum(&y, FS);
    let peaks = find_peaks(&spectrum, F_VC, F_R, MAX_PEAKS, MIN_RELATIVE_PEAK);
    let section = (0..70)
        .map(|k| [0.0, y_at(f64::from(k) / F_VC), 0.0, 0.0])
        .collect();
    let (y_min, y_max) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(*v), h.max(*v))
        });
    SteadyRun {
        full: TimeSeries::default(),
        steady: TimeSeries { t, states },
        spectrum,
        peaks,
        f_r: F_R,
        f_vc: F_VC,
        obs: Observation {
            section,
            section_period_s: 1.0 / F_VC,
            t0: 0.0,
            forcing_period_s: 2.0 / F_R,
            regime,
            k01: f64::NAN,
            lyapunov,
            lyapunov_2: f64::NAN,
            lyapunov_error: f64::NAN,
            lattice: None,
            y_min,
            y_max,
            whereabouts: Whereabouts::HELD,
            inconsistency: None,
            stats: Default::default(),
        },
        stats: Default::default(),
    }
}

const P1: Regime = Regime::Periodic { period: 1 };

fn judge_point(check: &Check, p: &SteadyRun) -> Outcome {
    spectral::judge_point(check, p)
}

#[test]
fn line_amplitude_reads_the_injected_line() {
    let p = point(&[("f_vc", 2.0, 0.0), ("f_r", 0.5, 1.0)], P1, -1.0);
    // On a bin the periodic Hann window is exact (spectrum module docs): rounding only.
    assert!((line_amplitude(&p, line("f_vc").0) - 2.0).abs() < 1e-9);
    assert!((line_amplitude(&p, line("f_r").0) - 0.5).abs() < 1e-9);
    assert!(line_amplitude(&p, line("2f_vc").0) < 1e-9);
    // A line above the Nyquist frequency is not in the spectrum: 0, not a panic.
    assert_eq!(line_amplitude(&p, line("20f_vc").0), 0.0);
}

#[test]
fn strongest_and_not_strongest_line() {
    let p = point(&[("f_vc", 1.0, 0.0), ("f_r", 0.25, 0.0)], P1, -1.0);
    let o = judge_point(&Check::StrongestLine { line: line("f_vc") }, &p);
    assert!(o.pass && o.distance == 0.0, "{o:?}");
    let o = judge_point(&Check::StrongestLine { line: line("f_r") }, &p);
    // f_r at a quarter of the strongest: ln 4.
    assert!(!o.pass && (o.distance - 4f64.ln()).abs() < 1e-9, "{o:?}");
    let o = judge_point(&Check::NotStrongestLine { line: line("f_r") }, &p);
    assert!(o.pass && (o.value - 0.25).abs() < 1e-9, "{o:?}");
    let o = judge_point(&Check::NotStrongestLine { line: line("f_vc") }, &p);
    // f_vc four times the strongest other line: ln 4.
    assert!(!o.pass && (o.distance - 4f64.ln()).abs() < 1e-9, "{o:?}");
}

#[test]
fn lines_present_and_absent() {
    let p = point(
        &[("f_vc", 1.0, 0.0), ("2f_vc", 0.1, 0.0), ("f_r", 0.02, 0.0)],
        P1,
        -1.0,
    );
    let present = |lines: &[&str], min: f64| {
        judge_point(
            &Check::LinesPresent {
                lines: lines.iter().map(|l| line(l)).collect(),
                min_relative: min,
            },
            &p,
        )
    };
    assert!(present(&["2f_vc"], 0.05).pass);
    let o = present(&["2f_vc"], 0.2);
    assert!(!o.pass && (o.distance - 2f64.ln()).abs() < 1e-9, "{o:?}");
    // Two lines: the misses add (2f_vc at 0.1 of 0.4: ln 4; f_r at 0.02: ln 20).
    let o = present(&["2f_vc", "f_r"], 0.4);
    assert!(
        (o.distance - (4f64.ln() + 20f64.ln())).abs() < 1e-9,
        "{o:?}"
    );
    assert!(
        (o.value - 0.02).abs() < 1e-9,
        "the weakest line is the value"
    );
    let absent = |max: f64| {
        judge_point(
            &Check::LineAbsent {
                line: line("f_r"),
                max_relative: max,
            },
            &p,
        )
    };
    assert!(absent(0.03).pass);
    let o = absent(0.01);
    assert!(!o.pass && (o.distance - 2f64.ln()).abs() < 1e-9, "{o:?}");
}

#[test]
fn strongest_is_combination() {
    let mixed = point(&[("f_vc-3f_r", 1.0, 0.0), ("f_vc", 0.5, 0.0)], P1, -1.0);
    let o = judge_point(&Check::StrongestIsCombination {}, &mixed);
    assert!(o.pass, "{o:?}");
    let pure = point(&[("f_vc", 1.0, 0.0), ("f_vc+f_r", 0.5, 0.0)], P1, -1.0);
    let o = judge_point(&Check::StrongestIsCombination {}, &pure);
    assert!(!o.pass && (o.distance - 2f64.ln()).abs() < 1e-9, "{o:?}");
    let none = point(&[("f_vc", 1.0, 0.0)], P1, -1.0);
    let o = judge_point(&Check::StrongestIsCombination {}, &none);
    assert!(
        !o.pass && o.distance == MAX_DISTANCE,
        "no combination at all: {o:?}"
    );
}

#[test]
fn line_grows_counts_each_fall() {
    let at = |r: f64| point(&[("f_vc", 1.0, 0.0), ("f_r", r, 0.0)], P1, -1.0);
    let (a, b, c) = (at(0.1), at(0.2), at(0.4));
    assert!(line_grows(line("f_r"), &[&a, &b, &c]).pass);
    let o = line_grows(line("f_r"), &[&b, &a, &c]);
    // One fall, by a factor 2.
    assert!(!o.pass && (o.distance - 2f64.ln()).abs() < 1e-9, "{o:?}");
}

#[test]
fn a_point_without_lines_is_unmeasurable() {
    let mut p = point(&[("f_vc", 1.0, 0.0)], Regime::Equilibrium, -1.0);
    p.peaks.clear();
    let o = judge_point(&Check::StrongestLine { line: line("f_vc") }, &p);
    assert!(!o.pass && o.distance == MAX_DISTANCE && o.value.is_nan());
}

#[test]
fn forcing_period_and_section_residual() {
    let p = point(&[("f_vc", 1.0, 0.0)], P1, -1.0);
    assert!(
        (forcing_period(&p) - 0.2).abs() < 1e-12,
        "Bn = 7/2: 2 shaft periods"
    );
    // A period-2 sequence repeats exactly at k = 2: residual 0.
    let two: Vec<f64> = (0..20)
        .map(|i| if i % 2 == 0 { 1.0 } else { 3.0 })
        .collect();
    assert_eq!(section_residual(&two, 0.1), 0.0);
    // A ramp never repeats; the best k is the shortest spread: k = MAX_PERIOD would
    // need 64 points, so with 20 points k = 10 spreads 10 (one step of 1 per 10).
    let ramp: Vec<f64> = (0..20).map(f64::from).collect();
    assert!((section_residual(&ramp, 2.0) - 5.0).abs() < 1e-12);
    assert!(
        section_residual(&[1.0], 1.0).is_infinite(),
        "too short for a period"
    );
}

#[test]
fn class_distances() {
    // Periodic wanted: ln of the residual beyond 1.
    assert_eq!(
        class_distance(Class::Periodic, Class::Periodic, 9.0, 0.0),
        0.0
    );
    let d = class_distance(Class::Periodic, Class::Chaotic, std::f64::consts::E, 0.5);
    assert!((d - 1.0).abs() < 1e-12);
    // Chaotic wanted: the exponent's shortfall below the threshold.
    let d = class_distance(Class::Chaotic, Class::Periodic, 0.1, -0.4);
    assert!((d - (LYAPUNOV_CHAOS_PER_PERIOD + 0.4)).abs() < 1e-12);
    // A torus wanted from chaos: the excess above the threshold.
    let d = class_distance(Class::Torus, Class::Chaotic, 5.0, 0.3);
    assert!((d - (0.3 - LYAPUNOV_CHAOS_PER_PERIOD)).abs() < 1e-12);
    // ... from a periodic point: ln(1 / residual).
    let d = class_distance(Class::Torus, Class::Periodic, 0.5, -1.0);
    assert!((d - 2f64.ln()).abs() < 1e-12);
    // ... and from the forced response: ln of the exponent over the torus threshold
    // (-1 per period is 10 thresholds: ln 10).
    let d = class_distance(Class::Torus, Class::ForcedTwoFrequency, 5.0, -1.0);
    assert!((d - 10f64.ln()).abs() < 1e-12, "{d}");
    // The forced response wanted from a torus: 1, plus the exponent's excess over
    // the threshold in its units (0.2 per period: 3 units above -0.1).
    let d = class_distance(Class::ForcedTwoFrequency, Class::Torus, 5.0, -0.5);
    assert!((d - 1.0).abs() < 1e-12, "{d}");
    let d = class_distance(Class::ForcedTwoFrequency, Class::Chaotic, 5.0, 0.2);
    assert!((d - 4.0).abs() < 1e-12, "{d}");
}

#[test]
fn class_check_on_a_point() {
    // lambda = -5 1/s over a 0.2 s forcing period: -1 per period.
    let p = point(&[("f_vc", 1.0, 0.0)], P1, -5.0);
    let o = spectral::judge_point(
        &Check::Class {
            classes: vec![Class::Periodic],
        },
        &p,
    );
    assert!(o.pass && (o.value + 1.0).abs() < 1e-12, "{o:?}");
    let o = spectral::judge_point(
        &Check::Class {
            classes: vec![Class::Chaotic, Class::Torus],
        },
        &p,
    );
    // The nearest wanted class counts: the section repeats (residual 0), so
    // quasi-periodic is infinitely far and chaotic 1 + threshold away.
    assert!(!o.pass && (o.distance - (1.0 + LYAPUNOV_CHAOS_PER_PERIOD)).abs() < 1e-12);
}

#[test]
fn phase_and_amplitude_of_two_models() {
    let imp = point(&[("f_vc", 1.1, 0.3)], P1, -1.0);
    let trad = point(&[("f_vc", 1.0, 0.1)], P1, -1.0);
    // Whole periods on a uniform grid: the Fourier coefficient is exact (rounding).
    assert!((phase_at(&imp, F_VC) - 0.3).abs() < 1e-9);
    let cmp = |c: Check| compare::judge_compare(&c, &imp, &trad);
    let o = cmp(Check::PhaseDifference { min_degrees: 5.0 });
    let d = 0.2f64.to_degrees();
    assert!(o.pass && (o.value - d).abs() < 1e-6, "{o:?}");
    let o = cmp(Check::PhaseDifference {
        min_degrees: 2.0 * d,
    });
    assert!(!o.pass && (o.distance - 2f64.ln()).abs() < 1e-6, "{o:?}");
    let o = cmp(Check::AmplitudeDifference { min_relative: 0.05 });
    assert!(o.pass && (o.value - 0.1).abs() < 1e-9, "{o:?}");
    let o = cmp(Check::AmplitudeDifference { min_relative: 0.4 });
    assert!(!o.pass && (o.distance - 4f64.ln()).abs() < 1e-9, "{o:?}");
    let o = cmp(Check::SameDominant {
        tolerance_bins: 1.5,
    });
    assert!(o.pass && o.value.abs() < 1e-9, "{o:?}");
    assert_eq!(wrap_degrees(350.0), -10.0);
    assert_eq!(wrap_degrees(-190.0), 170.0);
}

#[test]
fn different_dominant_lines_are_bins_apart() {
    let imp = point(&[("f_vc", 1.0, 0.0)], P1, -1.0);
    let trad = point(&[("f_vc+f_r", 1.0, 0.0)], P1, -1.0);
    let o = compare::judge_compare(
        &Check::SameDominant {
            tolerance_bins: 1.5,
        },
        &imp,
        &trad,
    );
    // 10 Hz apart on 0.5 Hz bins: 20 bins, (20 - 1.5) / 1.5 tolerances.
    assert!(!o.pass && (o.value - 20.0).abs() < 1e-6, "{o:?}");
    assert!((o.distance - MAX_DISTANCE).abs() < 1e-12, "capped: {o:?}");
}

/// A sweep's point: class, section values and the Y range.
fn value(v: f64, dir: Direction, regime: Regime, section: &[f64], ptp: f64) -> PointResult {
    PointResult {
        value: v,
        direction: dir,
        obs: Observation {
            section: section.iter().map(|y| [0.0, *y, 0.0, 0.0]).collect(),
            section_period_s: 1.0 / F_VC,
            t0: 0.0,
            forcing_period_s: 2.0 / F_R,
            regime,
            k01: f64::NAN,
            lyapunov: 0.0,
            lyapunov_2: f64::NAN,
            lyapunov_error: f64::NAN,
            lattice: None,
            y_min: 0.0,
            y_max: ptp,
            whereabouts: Whereabouts::HELD,
            inconsistency: None,
            stats: Default::default(),
        },
        handover: [0.0; 4],
    }
}

fn sweep(points: Vec<PointResult>) -> SweepResult {
    SweepResult {
        params: bearing_core::config::Params::paper(),
        spec: SweepSpec {
            parameter: bearing_core::dynamics::sweep::SweepParameter::SPEED,
            from: 0.0,
            to: 1.0,
            step: 1.0,
            direction: Direction::Both,
            transient_s: 0.1,
            samples: 16,
            section: bearing_core::dynamics::poincare::SectionPeriod::Vc,
            block_size: 1,
            load_follows_weight: false,
        },
        points,
        stats: Default::default(),
        wall: Default::default(),
        threads: 1,
    }
}

/// Up: 0..=9 (x 100 rpm), periodic below 400, quasi-periodic 400-600, chaotic from
/// 700; down: all periodic. Peak-to-peak 1 for stable values, 3 otherwise.
fn speed_sweep() -> SweepResult {
    let mut pts = vec![];
    for i in 0..10 {
        let v = 100.0 * f64::from(i);
        let (r, sec): (Regime, &[f64]) = match i {
            0..=3 => (P1, &[1.0, 1.0]),
            4..=6 => (Regime::Torus, &[0.0, 2.0]),
            _ => (Regime::Chaotic, &[-1.0, 3.0]),
        };
        let ptp = if i <= 3 { 1.0 } else { 3.0 };
        pts.push(value(v, Direction::Up, r, sec, ptp));
    }
    for i in (0..10).rev() {
        let v = 100.0 * f64::from(i);
        pts.push(value(v, Direction::Down, P1, &[1.0], 1.0));
    }
    sweep(pts)
}

fn judge_sweep(c: Check) -> Outcome {
    sweep::judge_sweep(&c, &speed_sweep(), RegimeReading::Strict)
}

const STABLE: [Class; 2] = [Class::Equilibrium, Class::Periodic];

#[test]
fn boundaries_of_a_sweep() {
    let departure = |target: f64, tolerance: f64| {
        judge_sweep(Check::FirstDeparture {
            direction: Way::Up,
            from_classes: STABLE.to_vec(),
            target,
            tolerance,
        })
    };
    let o = departure(400.0, 50.0);
    assert!(o.pass && o.value == 400.0, "{o:?}");
    // 200 off against 50: (200 - 50) / 50 = 3 tolerances.
    let o = departure(600.0, 50.0);
    assert!(!o.pass && (o.distance - 3.0).abs() < 1e-12, "{o:?}");
    let first_chaos = |target| {
        judge_sweep(Check::FirstClass {
            direction: Way::Up,
            classes: vec![Class::Chaotic],
            target,
            tolerance: 100.0,
        })
    };
    assert!(first_chaos(700.0).pass);
    assert!((first_chaos(1000.0).distance - 2.0).abs() < 1e-12);
    // Down, chaos never comes: the distance runs from the sweep's end (0 rpm).
    let o = judge_sweep(Check::FirstClass {
        direction: Way::Down,
        classes: vec![Class::Chaotic],
        target: 300.0,
        tolerance: 100.0,
    });
    assert!(!o.pass && (o.distance - 3.0).abs() < 1e-12, "{o:?}");
}

#[test]
fn fraction_of_a_band() {
    let frac = |classes: Vec<Class>, min_fraction| {
        judge_sweep(Check::Fraction {
            direction: Way::Up,
            from: 300.0,
            to: 700.0,
            classes,
            min_fraction,
        })
    };
    // 300..=700: P, T, T, T, C: 3 of 5 tori.
    let o = frac(vec![Class::Torus], 0.6);
    assert!(o.pass && (o.value - 0.6).abs() < 1e-12, "{o:?}");
    let o = frac(vec![Class::Torus], 0.8);
    assert!(!o.pass && (o.distance - 0.25).abs() < 1e-12, "{o:?}");
    assert!(o.measured.contains("1 periodic, 3 torus, 1 chaotic"));
    let o = judge_sweep(Check::Fraction {
        direction: Way::Up,
        from: 2000.0,
        to: 3000.0,
        classes: vec![Class::Chaotic],
        min_fraction: 0.5,
    });
    assert!(!o.pass && o.distance == MAX_DISTANCE, "empty band: {o:?}");
}

#[test]
fn hysteresis_counts_differing_values() {
    // Up is unstable from 400 on, down stable everywhere: 6 values differ.
    let o = judge_sweep(Check::Hysteresis { min_values: 6 });
    assert!(o.pass && o.value == 6.0, "{o:?}");
    let o = judge_sweep(Check::Hysteresis { min_values: 12 });
    assert!(!o.pass && (o.distance - 0.5).abs() < 1e-12, "{o:?}");
}

#[test]
fn response_ratio_of_two_bands() {
    let ratio = |min_ratio| {
        judge_sweep(Check::ResponseRatio {
            direction: Way::Up,
            band: [400.0, 900.0],
            reference: [0.0, 300.0],
            min_ratio,
        })
    };
    let o = ratio(2.0);
    assert!(o.pass && (o.value - 3.0).abs() < 1e-12, "{o:?}");
    let o = ratio(6.0);
    assert!(!o.pass && (o.distance - 2f64.ln()).abs() < 1e-12, "{o:?}");
}

#[test]
fn stable_windows_and_fraction() {
    let windows = |min_windows, max_stable_fraction| {
        judge_sweep(Check::StableWindows {
            direction: Way::Up,
            min_windows,
            max_stable_fraction,
        })
    };
    // Up: one stable window (0-300), 40 % stable.
    let o = windows(1, 0.5);
    assert!(o.pass && (o.value - 0.4).abs() < 1e-12, "{o:?}");
    let o = windows(2, 0.5);
    assert!(!o.pass && (o.distance - 0.5).abs() < 1e-12, "{o:?}");
    // 40 % against at most 20 %: 1 over.
    let o = windows(1, 0.2);
    assert!(!o.pass && (o.distance - 1.0).abs() < 1e-12, "{o:?}");
}

#[test]
fn visual_reading_of_a_section() {
    // Diagram range 10: a quasi-periodic value spreading 0.1 (1 %) reads as a line,
    // one spreading 1 (10 %) as a cloud; chaos and rest are what the strict class says.
    let qp = |spread: f64| value(0.0, Direction::Up, Regime::Torus, &[0.0, spread], 1.0);
    assert_eq!(visual_class(&qp(0.1), 10.0), Class::Periodic);
    assert_eq!(visual_class(&qp(1.0), 10.0), Class::QuasiPeriodic);
    let c = value(0.0, Direction::Up, Regime::Chaotic, &[0.0, 0.0], 1.0);
    assert_eq!(visual_class(&c, 10.0), Class::Chaotic);
    assert_eq!(census(&[]), "none");
    assert_eq!(
        census(&[Class::Chaotic, Class::Periodic, Class::Chaotic]),
        "1 periodic, 2 chaotic"
    );
}

#[test]
fn visual_reading_changes_the_fraction_and_says_so() {
    // Quasi-periodic values spreading 2 of a diagram range 4 (-1..3) stay clouds; make
    // them narrow and they read as lines.
    let mut s = speed_sweep();
    for p in s.points.iter_mut() {
        if p.obs.regime == Regime::Torus {
            p.obs.section = vec![[0.0, 1.0, 0.0, 0.0], [0.0, 1.01, 0.0, 0.0]];
        }
    }
    let c = Check::Fraction {
        direction: Way::Up,
        from: 0.0,
        to: 600.0,
        classes: STABLE.to_vec(),
        min_fraction: 1.0,
    };
    let strict = sweep::judge_sweep(&c, &s, RegimeReading::Strict);
    let visual = sweep::judge_sweep(&c, &s, RegimeReading::Visual);
    assert!(!strict.pass && strict.strict.is_none());
    assert!(visual.pass, "{visual:?}");
    assert_eq!(visual.strict.as_deref(), Some("4 periodic, 3 torus"));
    // The dispatch passes the reading through.
    let outputs = [("s".to_string(), RunOutput::Sweep(Box::new(s)))]
        .into_iter()
        .collect();
    let r = Readings {
        regime: RegimeReading::Visual,
    };
    assert!(c.judge("s", &outputs, r).pass);
    assert!(!c.judge("missing", &outputs, r).pass);
}

#[test]
fn validation_names_the_key() {
    let bad = [
        (
            Check::Fraction {
                direction: Way::Up,
                from: 2.0,
                to: 1.0,
                classes: vec![Class::Chaotic],
                min_fraction: 0.5,
            },
            "`from`",
        ),
        (
            Check::Fraction {
                direction: Way::Up,
                from: f64::NAN,
                to: 1.0,
                classes: vec![Class::Chaotic],
                min_fraction: 0.5,
            },
            "`from`",
        ),
        (
            Check::LinesPresent {
                lines: vec![],
                min_relative: 0.1,
            },
            "`lines`",
        ),
        (
            Check::FirstClass {
                direction: Way::Up,
                classes: vec![Class::Chaotic],
                target: 1.0,
                tolerance: 0.0,
            },
            "`tolerance`",
        ),
        (
            Check::ResponseRatio {
                direction: Way::Up,
                band: [1.0, 0.0],
                reference: [0.0, 1.0],
                min_ratio: 1.0,
            },
            "`band[0]`",
        ),
    ];
    for (c, key) in bad {
        let e = c.validate().unwrap_err();
        assert!(e.contains(key), "{e}");
    }
}
