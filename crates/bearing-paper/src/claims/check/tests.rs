//! Every statistic on synthetic inputs with known answers: spectra made of chosen
//! lines (every line on a bin, so its amplitude is exact), sections and sweeps made of
//! chosen values.

use super::compare::{phase_at, wrap_degrees};
use super::regime::{class_distance, forcing_period, section_residual};
use super::spectral::{line_amplitude, line_grows};
use super::sweep::{census, dots, visual_class};
use super::*;
use crate::claims::runs;
use crate::claims::{Claim, ClaimSet, Outputs};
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
    let labelled: Vec<(Label, f64, f64)> = lines
        .iter()
        .map(|(l, a, ph)| (line(l).0, *a, *ph))
        .collect();
    point_of(&labelled, regime, lyapunov)
}

/// [`point`] with the lines given as labels.
fn point_of(lines: &[(Label, f64, f64)], regime: Regime, lyapunov: f64) -> SteadyRun {
    let n = (2.0 * FS) as usize;
    let freqs: Vec<(f64, f64, f64)> = lines
        .iter()
        .map(|(l, a, ph)| (l.frequency(F_VC, F_R), *a, *ph))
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
    let amp = |min_relative, max_relative| {
        cmp(Check::AmplitudeDifference {
            min_relative,
            max_relative,
        })
    };
    let o = amp(0.05, None);
    assert!(o.pass && (o.value - 0.1).abs() < 1e-9, "{o:?}");
    let o = amp(0.4, None);
    assert!(!o.pass && (o.distance - 4f64.ln()).abs() < 1e-9, "{o:?}");
    // "Somewhat": 10 % against at most 5 %, a factor 2 over.
    let o = amp(0.02, Some(0.05));
    assert!(!o.pass && (o.distance - 2f64.ln()).abs() < 1e-9, "{o:?}");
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

/// Section values filling `lo..=hi` densely (a band on the diagram): 41 points.
fn band(lo: f64, hi: f64) -> Vec<f64> {
    (0..=40)
        .map(|k| lo + (hi - lo) * f64::from(k) / 40.0)
        .collect()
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
        let (r, sec): (Regime, Vec<f64>) = match i {
            0..=3 => (P1, vec![1.0, 1.0]),
            4..=6 => (Regime::Torus, band(0.0, 2.0)),
            _ => (Regime::Chaotic, band(-1.0, 3.0)),
        };
        let ptp = if i <= 3 { 1.0 } else { 3.0 };
        pts.push(value(v, Direction::Up, r, &sec, ptp));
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
            sustain: 0.0,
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
        sustain: 0.0,
    });
    assert!(!o.pass && (o.distance - 3.0).abs() < 1e-12, "{o:?}");
}

#[test]
fn a_sustained_onset_skips_an_isolated_value() {
    // Up: torus 400-600 but chaotic at 500 alone; chaotic from 700 to 900.
    let mut s = speed_sweep();
    s.points[5].obs.regime = Regime::Chaotic;
    let onset = |sustain: f64| {
        sweep::judge_sweep(
            &Check::FirstClass {
                direction: Way::Up,
                classes: vec![Class::Chaotic],
                target: 700.0,
                tolerance: 50.0,
                sustain,
            },
            &s,
            RegimeReading::Strict,
        )
    };
    let first = onset(0.0);
    assert!(!first.pass && first.value == 500.0, "{first:?}");
    let sustained = onset(100.0);
    assert!(sustained.pass && sustained.value == 700.0, "{sustained:?}");
    // Chaos from 700 lasts 200 to the sweep's end, not 300: no such onset.
    let o = onset(300.0);
    assert!(!o.pass && o.measured.contains("none"), "{o:?}");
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
fn jumps_are_sudden_changes_of_a_regular_response() {
    // Up: peak-to-peak 1 to 300, 3 from 400 (the torus), chaos from 700: one jump,
    // 300-400 (factor 3, step 2 of the largest 3); 600-700 ends in chaos and does not
    // count.
    let jumps = |min_jumps, max_jumps, min_ratio| {
        judge_sweep(Check::Jumps {
            direction: Way::Up,
            from: 0.0,
            to: 900.0,
            min_jumps,
            max_jumps,
            min_ratio,
            min_step: 0.1,
        })
    };
    let o = jumps(1, None, 1.5);
    assert!(
        o.pass && o.value == 1.0 && o.measured.contains("300-400"),
        "{o:?}"
    );
    let o = jumps(2, None, 1.5);
    assert!(!o.pass && (o.distance - 0.5).abs() < 1e-12, "{o:?}");
    // A factor 3 is not a jump when 4 is asked.
    assert!(!jumps(1, None, 4.0).pass);
    // Down is flat: none.
    let o = judge_sweep(Check::Jumps {
        direction: Way::Down,
        from: 0.0,
        to: 900.0,
        min_jumps: 1,
        max_jumps: None,
        min_ratio: 1.5,
        min_step: 0.1,
    });
    assert!(!o.pass && o.value == 0.0, "{o:?}");
    // Too many: three alternating jumps against at most one.
    let mut s = speed_sweep();
    for (i, p) in s.points.iter_mut().take(4).enumerate() {
        p.obs.y_max = if i % 2 == 0 { 1.0 } else { 3.0 };
    }
    let o = sweep::judge_sweep(
        &Check::Jumps {
            direction: Way::Up,
            from: 0.0,
            to: 900.0,
            min_jumps: 1,
            max_jumps: Some(1),
            min_ratio: 1.5,
            min_step: 0.1,
        },
        &s,
        RegimeReading::Strict,
    );
    // 0-100, 100-200, 200-300 jump; 300-400 is 3 to 3.
    assert!(
        !o.pass && o.value == 3.0 && (o.distance - 2.0).abs() < 1e-12,
        "{o:?}"
    );
}

#[test]
fn a_local_fluctuation_stands_out_of_its_neighbours() {
    let mut s = speed_sweep();
    // Up 0-300 have sections spreading 0 ([1, 1]); give every one a spread of 1 and
    // 200 a spread of 2.
    for (i, p) in s.points.iter_mut().take(4).enumerate() {
        let spread = if i == 2 { 2.0 } else { 1.0 };
        p.obs.section = vec![[0.0, 0.0, 0.0, 0.0], [0.0, spread, 0.0, 0.0]];
    }
    let fluct = |band: [f64; 2], min_deviation| {
        sweep::judge_sweep(
            &Check::LocalFluctuation {
                direction: Way::Up,
                band,
                reference: [0.0, 300.0],
                min_deviation,
            },
            &s,
            RegimeReading::Strict,
        )
    };
    let o = fluct([150.0, 250.0], 0.5);
    assert!(o.pass && (o.value - 1.0).abs() < 1e-12, "{o:?}");
    // At 100 the column is like its neighbours.
    let o = fluct([50.0, 150.0], 0.5);
    assert!(!o.pass && o.value == 0.0, "{o:?}");
    let o = fluct([1000.0, 1100.0], 0.5);
    assert!(
        !o.pass && o.distance == MAX_DISTANCE,
        "no value in the band: {o:?}"
    );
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
            from: None,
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
    // From 400 on, nothing is stable: no window.
    let o = judge_sweep(Check::StableWindows {
        direction: Way::Up,
        from: Some(400.0),
        min_windows: 1,
        max_stable_fraction: 0.5,
    });
    assert!(!o.pass && o.value == 0.0, "{o:?}");
}

#[test]
fn one_degenerate_stable_value_makes_no_few_windows() {
    // The fig12 failure the audit found: only e = 0 (no unbalance) stable, the rest
    // chaotic. "Stable in a few sections" must fail, with e = 0 left out or not.
    let mut pts = vec![value(0.0, Direction::Up, P1, &[1.0], 1.0)];
    for i in 1..15 {
        pts.push(value(
            4.0 * f64::from(i),
            Direction::Up,
            Regime::Chaotic,
            &band(0.0, 3.0),
            3.0,
        ));
    }
    let s = sweep(pts);
    for from in [None, Some(1.0)] {
        let o = sweep::judge_sweep(
            &Check::StableWindows {
                direction: Way::Up,
                from,
                min_windows: 2,
                max_stable_fraction: 0.5,
            },
            &s,
            RegimeReading::Strict,
        );
        assert!(!o.pass, "{from:?}: {o:?}");
    }
}

#[test]
fn visual_reading_of_a_section() {
    // Diagram range 10 (dots 0.2 wide): a torus spreading 0.1 (1 %) reads as one dot,
    // seven separate dots as periodic, a stroke 1 long (10 %) as a band, and 20 dots as
    // a band; chaos and rest are what the strict class says.
    let qp = |section: &[f64]| value(0.0, Direction::Up, Regime::Torus, section, 1.0);
    assert_eq!(visual_class(&qp(&[0.0, 0.1]), 10.0), Class::Periodic);
    let seven: Vec<f64> = (0..7).map(f64::from).collect();
    assert_eq!(visual_class(&qp(&seven), 10.0), Class::Periodic);
    assert_eq!(
        visual_class(&qp(&band(0.0, 1.0)), 10.0),
        Class::QuasiPeriodic
    );
    let twenty: Vec<f64> = (0..20).map(|k| 0.5 * f64::from(k)).collect();
    assert_eq!(visual_class(&qp(&twenty), 10.0), Class::QuasiPeriodic);
    assert_eq!(dots(vec![3.0, 0.0, 0.1, 3.05], 0.2), Some(2));
    assert_eq!(dots(vec![0.0, 0.15, 0.3], 0.2), None);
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
    // Quasi-periodic values spreading as a band over 2 of a diagram range 4 (-1..3)
    // stay bands; make them narrow and they read as one dot.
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
                sustain: 0.0,
            },
            "`tolerance`",
        ),
        (
            Check::FirstClass {
                direction: Way::Up,
                classes: vec![Class::Chaotic],
                target: 1.0,
                tolerance: 1.0,
                sustain: -1.0,
            },
            "`sustain`",
        ),
        (
            Check::Jumps {
                direction: Way::Up,
                from: 0.0,
                to: 1.0,
                min_jumps: 2,
                max_jumps: Some(1),
                min_ratio: 1.5,
                min_step: 0.1,
            },
            "`max_jumps`",
        ),
        (
            Check::Jumps {
                direction: Way::Up,
                from: 0.0,
                to: 1.0,
                min_jumps: 1,
                max_jumps: None,
                min_ratio: 1.0,
                min_step: 0.1,
            },
            "`min_ratio`",
        ),
        (
            Check::FractionalLine {
                max_denominator: 1,
                min_relative: 0.1,
            },
            "`max_denominator`",
        ),
        (
            Check::StableWindows {
                direction: Way::Up,
                from: None,
                min_windows: 0,
                max_stable_fraction: 0.5,
            },
            "`min_windows`",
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

// ---------------------------------------------------------------------------------
// Negative controls: every claim of `paper/claims.toml`, judged on synthetic runs made
// from its own check (and, for a sweep, on its run's own grid), must hold on one and
// fail on the other, under both regime readings. No claim can pass whatever the
// model does.

/// The regime a synthetic value of class `c` gets.
fn regime_of(c: Class) -> Regime {
    match c {
        Class::Equilibrium => Regime::Equilibrium,
        Class::Periodic => P1,
        Class::ForcedTwoFrequency => Regime::ForcedTwoFrequency,
        Class::Torus | Class::QuasiPeriodic => Regime::Torus,
        Class::Chaotic => Regime::Chaotic,
        Class::Escape => Regime::Escape,
    }
}

/// A class the list does not hold (under either reading).
fn outside(classes: &[Class]) -> Class {
    [Class::Periodic, Class::Torus, Class::Chaotic]
        .into_iter()
        .find(|c| {
            !(classes.contains(c) || c == &Class::Torus && classes.contains(&Class::QuasiPeriodic))
        })
        .expect("no claim lists every class")
}

/// A value whose section reads, in both readings, as the class of `regime`: one dot
/// for a stable response, a band for a torus or chaos.
fn synthetic_value(v: f64, dir: Direction, regime: Regime, ptp: f64) -> PointResult {
    let section = match regime {
        Regime::Torus => band(0.0, 2.0),
        Regime::Chaotic | Regime::Escape => band(-1.0, 3.0),
        _ => vec![1.0],
    };
    value(v, dir, regime, &section, ptp)
}

/// A sweep on `grid` in `ways`, each value's regime and peak-to-peak Y from `at`.
fn synthetic_sweep(grid: &[f64], at: impl Fn(f64) -> (Regime, f64)) -> SweepResult {
    let mut pts = vec![];
    for dir in [Direction::Up, Direction::Down] {
        let mut values = grid.to_vec();
        if dir == Direction::Down {
            values.reverse();
        }
        for v in values {
            let (r, ptp) = at(v);
            pts.push(synthetic_value(v, dir, r, ptp));
        }
    }
    sweep(pts)
}

fn lines_of(label: Label, k: i32) -> Label {
    Label {
        a: k * label.a,
        b: k * label.b,
    }
}

/// A line other than `l` (f_r for f_vc, f_vc otherwise).
fn other_than(l: Label) -> Label {
    if l == line("f_vc").0 {
        line("f_r").0
    } else {
        line("f_vc").0
    }
}

/// Synthetic outputs on which `claim` holds, and on which it fails.
fn controls(set: &ClaimSet, claim: &Claim) -> (Outputs, Vec<Outputs>) {
    let one = |p: SteadyRun| -> Outputs {
        [(claim.run.clone(), RunOutput::Point(Box::new(p)))]
            .into_iter()
            .collect()
    };
    let pt = |lines: &[(Label, f64)]| {
        let l: Vec<(Label, f64, f64)> = lines.iter().map(|(l, a)| (*l, *a, 0.0)).collect();
        point_of(&l, P1, -1.0)
    };
    let f_vc = line("f_vc").0;
    let f_r = line("f_r").0;
    let sub = line("f_vc-3f_r").0; // f_r / 2 with F_VC = 3.5 F_R
    let combo = line("f_vc+f_r").0;
    let many = |runs: &[String], amp: &dyn Fn(usize) -> Vec<(Label, f64)>| -> Outputs {
        runs.iter()
            .enumerate()
            .map(|(k, r)| (r.clone(), RunOutput::Point(Box::new(pt(&amp(k))))))
            .collect()
    };
    let compare = |imp: SteadyRun, trad: SteadyRun| -> Outputs {
        [(
            claim.run.clone(),
            RunOutput::Compare {
                improved: Box::new(imp),
                traditional: Box::new(trad),
            },
        )]
        .into_iter()
        .collect()
    };
    let grid = || -> Vec<f64> {
        match set.run_spec(&claim.run, crate::Profile::Quick).unwrap() {
            runs::RunSpec::Sweep(s) => {
                let n = ((s.to - s.from) / s.step).round() as usize;
                (0..=n).map(|i| s.from + s.step * i as f64).collect()
            }
            other => panic!("{}: a sweep claim on {:?}", claim.id, other.kind()),
        }
    };
    let sw = |s: SweepResult| -> Outputs {
        [(claim.run.clone(), RunOutput::Sweep(Box::new(s)))]
            .into_iter()
            .collect()
    };
    match &claim.check {
        Check::StrongestLine { line } => (
            one(pt(&[(line.0, 1.0), (other_than(line.0), 0.3)])),
            vec![one(pt(&[(line.0, 0.3), (other_than(line.0), 1.0)]))],
        ),
        Check::NotStrongestLine { line } => (
            one(pt(&[(line.0, 0.3), (other_than(line.0), 1.0)])),
            vec![one(pt(&[(line.0, 1.0), (other_than(line.0), 0.3)]))],
        ),
        Check::LinesPresent {
            lines,
            min_relative,
        } => {
            let with = |rel: f64| {
                let mut l = vec![(f_vc, 1.0)];
                l.extend(lines.iter().filter(|x| x.0 != f_vc).map(|x| (x.0, rel)));
                one(pt(&l))
            };
            (
                with((2.0 * min_relative).min(0.9)),
                vec![with(min_relative / 3.0)],
            )
        }
        Check::LineAbsent { line, max_relative } => (
            one(pt(&[
                (other_than(line.0), 1.0),
                (line.0, max_relative / 3.0),
            ])),
            vec![one(pt(&[
                (other_than(line.0), 1.0),
                (line.0, (3.0 * max_relative).min(0.9)),
            ]))],
        ),
        Check::OnlyMultiples { line, min_relative } => (
            one(pt(&[(line.0, 1.0), (lines_of(line.0, 2), 0.3)])),
            vec![one(pt(&[
                (line.0, 1.0),
                (lines_of(line.0, 2), 0.3),
                (other_than(line.0), (3.0 * min_relative).min(0.9)),
            ]))],
        ),
        Check::StrongestBelow { line } => (
            one(pt(&[(line.0, 0.5), (sub, 1.0)])),
            vec![one(pt(&[(line.0, 1.0), (sub, 0.5)]))],
        ),
        Check::FractionalLine { min_relative, .. } => (
            one(pt(&[(f_vc, 1.0), (sub, (2.0 * min_relative).min(0.9))])),
            vec![
                one(pt(&[(f_vc, 1.0), (f_r, 0.5)])),
                one(pt(&[(f_vc, 1.0), (sub, min_relative / 3.0)])),
            ],
        ),
        Check::StrongestIsCombination {} => (
            one(pt(&[(combo, 1.0), (f_vc, 0.5)])),
            vec![one(pt(&[(f_vc, 1.0), (combo, 0.5)]))],
        ),
        Check::Class { classes } => {
            let at = |c: Class| {
                let mut p = pt(&[(f_vc, 1.0)]);
                p.obs.regime = regime_of(c);
                one(p)
            };
            (at(classes[0]), vec![at(outside(classes))])
        }
        Check::LineGrows { line, runs } => (
            many(runs, &|k| {
                vec![(other_than(line.0), 1.0), (line.0, 0.1 * (k + 1) as f64)]
            }),
            vec![many(runs, &|k| {
                vec![
                    (other_than(line.0), 1.0),
                    (line.0, 0.1 * (runs.len() - k) as f64),
                ]
            })],
        ),
        Check::CombinationsGrow { runs } => (
            many(runs, &|k| vec![(f_vc, 1.0), (combo, 0.1 * (k + 1) as f64)]),
            vec![many(runs, &|k| {
                vec![(f_vc, 1.0), (combo, 0.1 * (runs.len() - k) as f64)]
            })],
        ),
        Check::DominanceFalls { line, runs } => (
            many(runs, &|k| {
                vec![(line.0, 1.0), (other_than(line.0), 0.1 * (k + 1) as f64)]
            }),
            vec![many(runs, &|k| {
                vec![
                    (line.0, 1.0),
                    (other_than(line.0), 0.1 * (runs.len() - k) as f64),
                ]
            })],
        ),
        Check::SameDominant { .. } => (
            compare(pt(&[(f_vc, 1.0)]), pt(&[(f_vc, 1.0)])),
            vec![compare(pt(&[(f_vc, 1.0)]), pt(&[(f_r, 1.0)]))],
        ),
        Check::PhaseDifference { min_degrees } => {
            let phased = |deg: f64| point_of(&[(f_vc, 1.0, deg.to_radians())], P1, -1.0);
            (
                compare(phased(2.0 * min_degrees), phased(0.0)),
                vec![compare(phased(min_degrees / 3.0), phased(0.0))],
            )
        }
        Check::AmplitudeDifference {
            min_relative,
            max_relative,
        } => {
            let mut fails = vec![compare(
                pt(&[(f_vc, 1.0 + min_relative / 3.0)]),
                pt(&[(f_vc, 1.0)]),
            )];
            if let Some(max) = max_relative {
                fails.push(compare(pt(&[(f_vc, 1.0 + 3.0 * max)]), pt(&[(f_vc, 1.0)])));
            }
            (
                compare(pt(&[(f_vc, 1.0 + 2.0 * min_relative)]), pt(&[(f_vc, 1.0)])),
                fails,
            )
        }
        Check::FirstDeparture {
            direction,
            from_classes,
            target,
            tolerance,
        } => {
            let g = grid();
            let at_edge = |edge: f64| {
                let (a, b) = (regime_of(from_classes[0]), regime_of(outside(from_classes)));
                let up = *direction == Way::Up;
                synthetic_sweep(&g, move |v| {
                    let before = if up { v < edge } else { v > edge };
                    (if before { a } else { b }, 1.0)
                })
            };
            let off = if *direction == Way::Up { 3.0 } else { -3.0 } * tolerance;
            (sw(at_edge(*target)), vec![sw(at_edge(target + off))])
        }
        Check::FirstClass {
            direction,
            classes,
            target,
            tolerance,
            sustain,
        } => {
            let g = grid();
            let (a, b) = (regime_of(outside(classes)), regime_of(classes[0]));
            let up = *direction == Way::Up;
            let at_edge = |edge: f64| {
                synthetic_sweep(&g, move |v| {
                    let before = if up { v < edge } else { v > edge };
                    (if before { a } else { b }, 1.0)
                })
            };
            let off = if up { 3.0 } else { -3.0 } * (tolerance + sustain);
            let mut fails = vec![sw(at_edge(target + off))];
            if *sustain > 0.0 {
                // Only an isolated value at the target: no sustained onset there.
                let half_step = (g[1] - g[0]) / 2.0;
                let lone = synthetic_sweep(&g, move |v| {
                    let nearest = (v - target).abs() <= half_step;
                    let late = if up {
                        v >= target + off
                    } else {
                        v <= target + off
                    };
                    (if nearest || late { b } else { a }, 1.0)
                });
                fails.push(sw(lone));
            }
            (sw(at_edge(*target)), fails)
        }
        Check::Fraction { classes, .. } => {
            let g = grid();
            let (a, b) = (regime_of(classes[0]), regime_of(outside(classes)));
            (
                sw(synthetic_sweep(&g, move |_| (a, 1.0))),
                vec![sw(synthetic_sweep(&g, move |_| (b, 1.0)))],
            )
        }
        Check::Jumps {
            from,
            to,
            max_jumps,
            min_ratio,
            ..
        } => {
            let g = grid();
            let inside: Vec<f64> = g.iter().copied().filter(|v| v >= from && v <= to).collect();
            let mid = inside[inside.len() / 2];
            let big = 2.0 * min_ratio;
            let mut fails = vec![sw(synthetic_sweep(&g, |_| (P1, 1.0)))];
            if let Some(max) = max_jumps {
                // Alternating responses: a jump at every step, more than allowed.
                let steps: Vec<f64> = inside.iter().take(max + 2).copied().collect();
                fails.push(sw(synthetic_sweep(&g, move |v| {
                    let i = steps.iter().position(|s| *s == v);
                    (
                        P1,
                        if i.is_some_and(|i| i % 2 == 1) {
                            big
                        } else {
                            1.0
                        },
                    )
                })));
            }
            // The same step into chaos is no jump.
            fails.push(sw(synthetic_sweep(&g, move |v| {
                if v >= mid {
                    (Regime::Chaotic, big)
                } else {
                    (P1, 1.0)
                }
            })));
            (
                sw(synthetic_sweep(&g, move |v| {
                    (P1, if v >= mid { big } else { 1.0 })
                })),
                fails,
            )
        }
        Check::LocalFluctuation {
            direction,
            band: b,
            min_deviation,
            ..
        } => {
            let g = grid();
            let dir = direction.direction();
            let with = |bump: f64| {
                let mut s = synthetic_sweep(&g, |_| (P1, 1.0));
                for p in s.points.iter_mut().filter(|p| p.direction == dir) {
                    let spread = if p.value >= b[0] && p.value <= b[1] {
                        1.0 + bump
                    } else {
                        1.0
                    };
                    p.obs.section = vec![[0.0, 0.0, 0.0, 0.0], [0.0, spread, 0.0, 0.0]];
                }
                sw(s)
            };
            (with(2.0 * min_deviation), vec![with(min_deviation / 3.0)])
        }
        Check::ResponseRatio {
            band: b, min_ratio, ..
        } => {
            let g = grid();
            let (lo, hi) = (b[0], b[1]);
            let with = move |r: f64| {
                synthetic_sweep(&g, move |v| (P1, if v >= lo && v <= hi { r } else { 1.0 }))
            };
            (sw(with(2.0 * min_ratio)), vec![sw(with(min_ratio.sqrt()))])
        }
        Check::StableWindows {
            from,
            min_windows,
            max_stable_fraction,
            ..
        } => {
            let g = grid();
            let start = from.unwrap_or(f64::NEG_INFINITY);
            let counted: Vec<f64> = g.iter().copied().filter(|v| *v >= start).collect();
            // `min_windows` single stable values, spread out, the rest chaotic.
            let gap = counted.len() / (*min_windows + 1);
            let stable: Vec<f64> = (1..=*min_windows).map(|k| counted[k * gap]).collect();
            assert!(
                (*min_windows as f64) / (counted.len() as f64) <= *max_stable_fraction,
                "{}: the grid is too coarse for its own control",
                claim.id
            );
            let first = g[0];
            (
                sw(synthetic_sweep(&g, move |v| {
                    (
                        if stable.contains(&v) {
                            P1
                        } else {
                            Regime::Chaotic
                        },
                        1.0,
                    )
                })),
                vec![
                    // The degenerate case: only the sweep's first value stable.
                    sw(synthetic_sweep(&g, move |v| {
                        (if v == first { P1 } else { Regime::Chaotic }, 1.0)
                    })),
                    // Stable everywhere: not "unstable in most".
                    sw(synthetic_sweep(&g, |_| (P1, 1.0))),
                ],
            )
        }
    }
}

#[test]
fn every_claim_holds_on_its_positive_control_and_fails_on_its_negative_controls() {
    let set = ClaimSet::embedded();
    assert!(set.claims.len() >= 35, "{} claims", set.claims.len());
    for claim in &set.claims {
        let (pass, fails) = controls(&set, claim);
        for regime in RegimeReading::ALL {
            let r = Readings { regime };
            let o = claim.check.judge(&claim.run, &pass, r);
            assert!(
                o.pass,
                "{} ({}): its positive control fails: {o:?}",
                claim.id,
                regime.name()
            );
            for (k, fail) in fails.iter().enumerate() {
                let o = claim.check.judge(&claim.run, fail, r);
                assert!(
                    !o.pass && o.distance > 0.0,
                    "{} ({}): negative control {k} holds: {o:?}",
                    claim.id,
                    regime.name()
                );
            }
        }
    }
}

#[test]
fn the_audits_degenerate_passes_now_fail() {
    let set = ClaimSet::embedded();
    let claim = |id: &str| set.claims.iter().find(|c| c.id == id).unwrap().clone();
    let judge = |c: &Claim, out: &Outputs| c.check.judge(&c.run, out, Readings::default());
    // Fig. 10: a strongest combination line at 483-500 Hz (here 3 f_vc + 4 f_r = 145
    // Hz, far above f_vc) is not "in the lower frequency range".
    let high = line("3f_vc+4f_r").0;
    let p = point_of(&[(high, 1.0, 0.0), (line("f_vc").0, 0.5, 0.0)], P1, -1.0);
    let out: Outputs = [("point-2000".to_string(), RunOutput::Point(Box::new(p)))]
        .into_iter()
        .collect();
    assert!(judge(&claim("fig10-combination-peak"), &out).pass);
    assert!(!judge(&claim("fig10-low-frequency-peak"), &out).pass);
    // Fig. 4: the forced two-frequency response all over 1368-2972 rpm is not the
    // paper's quasi-periodic band in the strict reading.
    let c = claim("fig04-quasi-periodic-band");
    let g: Vec<f64> = (0..=60).map(|i| 100.0 * f64::from(i)).collect();
    let s = synthetic_sweep(&g, |_| (Regime::ForcedTwoFrequency, 1.0));
    let out: Outputs = [(c.run.clone(), RunOutput::Sweep(Box::new(s)))]
        .into_iter()
        .collect();
    assert!(!judge(&c, &out).pass);
}
