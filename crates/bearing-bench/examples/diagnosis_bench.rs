//! The diagnosis benchmark (issue 21): simulate a grid of healthy and spalled
//! bearings, diagnose every run automatically as `bearing simulate` does (default
//! kurtogram band, the healthy twin as baseline, default thresholds), with
//! measurement noise added at stated SNRs, and count the verdicts.
//!
//! The grid: kinds none, outer, inner, ball; depths 1, 5, 20 µm (a ball over a
//! spall stops carrying load once the drop exceeds its deflection, about 1 µm here,
//! so the 5 and 20 µm records are the same bit for bit, and 1 µm is no barely
//! visible spall: `--depths-um` probes below); the paper's bearing (8 balls, 6.35
//! on 50.8 mm) at 600, 1200 and 1800 rpm and a 6205 (9 balls, 7.94 on 39.04 mm) at
//! 900, 1797 and 2700 rpm; slip 0 and 1.5 %; white Gaussian noise on the
//! acceleration at SNR = inf, 20 and 10 dB (RMS of the noiseless signal over the
//! noise's), independent on the record and on its baseline. Races: 2° spalls (the
//! outer one at 270°, in the load zone); balls: 10°. Healthy runs: every operating
//! point with 6 noise seeds at each SNR (at SNR = inf the run is its own baseline,
//! as `simulate` does). Records of 1 s at 12 kHz after 0.5 s, the paper's other
//! parameters.
//!
//! `--holdout` runs a second grid that the diagnosis rules were not designed on:
//! the paper's bearing at 900 and 1500 rpm, the 6205 at 1200 and 2200 rpm; per kind
//! a narrow shallow spall (2 µm, slip 1 %: races 1.5° with the outer one at 250°,
//! the inner one at 120°; ball 6° at 90°) and a wide deep one (10 µm, slip 2 %:
//! races 3°, the outer one at 290°; ball 15°); SNR inf, 15 and 10 dB with other
//! noise seeds; 4 healthy seeds.
//!
//! `--snr-db=5,0` replaces the grid's SNRs, `--depths-um=0.05,0.1` its depths (two
//! with `--holdout`): stress tests; the committed CSV is the main grid's.
//!
//! "no defect found" counts as correct only on a healthy run; "undecided" is never
//! correct. Run from the repository's root:
//!
//! ```text
//! cargo run --release -p bearing-bench --example diagnosis_bench -- figures/data/fig27-bench.csv
//! cargo run --release -p bearing-bench --example diagnosis_bench -- --holdout
//! ```
//!
//! It writes the per-run CSV that fig27 draws (each family's growth over the
//! baseline, its added line power and its level over the background) and prints
//! the confusion matrix and the accuracy.

use bearing_campaign::defect_report::vertical_acceleration;
use bearing_core::config::{DefectKind, Params};
use bearing_core::dynamics::steady::{self, SteadySpec};
use bearing_core::model::RotorBearing;
use bearing_core::signal::envelope::{analyse_with, BandChoice, EnvelopeOptions};
use rayon::prelude::*;
use std::fmt::Write as _;

/// A spall of the grid: (depth um, slip %, width deg, position deg).
type Spall = (f64, f64, f64, f64);

/// One grid of the benchmark (module docs).
struct Grid {
    points: Vec<(&'static str, f64)>,
    /// Per kind, given the depths.
    spalls: fn(DefectKind, &[f64]) -> Vec<Spall>,
    depths_um: Vec<f64>,
    snrs_db: Vec<f64>,
    healthy_seeds: u64,
    seed_offset: u64,
}

fn main_grid() -> Grid {
    Grid {
        points: vec![
            ("paper", 600.0),
            ("paper", 1200.0),
            ("paper", 1800.0),
            ("6205", 900.0),
            ("6205", 1797.0),
            ("6205", 2700.0),
        ],
        spalls: |kind, depths| {
            let (width, position) = match kind {
                DefectKind::Ball => (10.0, 0.0),
                DefectKind::Outer => (2.0, 270.0),
                _ => (2.0, 0.0),
            };
            let mut v = vec![];
            for &depth in depths {
                for slip in [0.0, 1.5] {
                    v.push((depth, slip, width, position));
                }
            }
            v
        },
        depths_um: vec![1.0, 5.0, 20.0],
        snrs_db: vec![f64::INFINITY, 20.0, 10.0],
        healthy_seeds: 6,
        seed_offset: 0,
    }
}

fn holdout_grid() -> Grid {
    Grid {
        points: vec![
            ("paper", 900.0),
            ("paper", 1500.0),
            ("6205", 1200.0),
            ("6205", 2200.0),
        ],
        spalls: |kind, d| match kind {
            DefectKind::Outer => vec![(d[0], 1.0, 1.5, 250.0), (d[1], 2.0, 3.0, 290.0)],
            DefectKind::Inner => vec![(d[0], 1.0, 1.5, 120.0), (d[1], 2.0, 3.0, 0.0)],
            _ => vec![(d[0], 1.0, 6.0, 90.0), (d[1], 2.0, 15.0, 0.0)],
        },
        depths_um: vec![2.0, 10.0],
        snrs_db: vec![f64::INFINITY, 15.0, 10.0],
        healthy_seeds: 4,
        seed_offset: 7_000_000,
    }
}

/// A seeded standard normal sequence (splitmix64 and Box-Muller).
fn gaussian(seed: u64, n: usize) -> Vec<f64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x1234_5678;
    let mut u = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| (-2.0 * u().ln()).sqrt() * (2.0 * std::f64::consts::PI * u()).cos())
        .collect()
}

/// `x` with white noise at `snr_db` (inf: unchanged).
fn noisy(x: &[f64], snr_db: f64, seed: u64) -> Vec<f64> {
    if snr_db.is_infinite() {
        return x.to_vec();
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let rms = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    let sigma = rms / 10f64.powf(snr_db / 20.0);
    x.iter()
        .zip(gaussian(seed, x.len()))
        .map(|(v, g)| v + sigma * g)
        .collect()
}

struct Point {
    bearing: &'static str,
    speed_rpm: f64,
    sets: Vec<String>,
}

fn acceleration(p: &Params, spec: &SteadySpec) -> Vec<f64> {
    let run = steady::analyse(p, spec).expect("the grid's runs complete");
    vertical_acceleration(&RotorBearing::from_params(p), &run.steady)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let holdout = args.iter().any(|a| a == "--holdout");
    let out = args.iter().find(|a| !a.starts_with("--"));
    let mut grid = if holdout { holdout_grid() } else { main_grid() };
    if let Some(list) = args.iter().find_map(|a| a.strip_prefix("--depths-um=")) {
        let depths: Vec<f64> = list.split(',').filter_map(|v| v.parse().ok()).collect();
        if depths.len() != list.split(',').count()
            || depths.iter().any(|d| !(*d > 0.0 && *d <= 100.0))
            || (holdout && depths.len() != 2)
        {
            eprintln!(
                "--depths-um = `{list}`: allowed depths in (0, 100] µm, two of them with --holdout"
            );
            std::process::exit(2)
        }
        grid.depths_um = depths;
    }
    if let Some(list) = args.iter().find_map(|a| a.strip_prefix("--snr-db=")) {
        grid.snrs_db = list
            .split(',')
            .map(|v| match v.parse::<f64>() {
                Ok(x) if x > -40.0 => x,
                _ => {
                    eprintln!("--snr-db = `{v}`: allowed numbers above -40 dB, or inf");
                    std::process::exit(2)
                }
            })
            .collect();
    }
    let spec = SteadySpec {
        transient_s: 0.5,
        duration_s: 1.0,
        sample_rate_hz: 12_000.0,
        ..SteadySpec::default()
    };
    let geometry = |b: &str| -> Vec<String> {
        match b {
            "6205" => vec![
                "balls=9".into(),
                "ball_diameter_mm=7.94".into(),
                "pitch_diameter_mm=39.04".into(),
            ],
            _ => vec![],
        }
    };
    let points: Vec<Point> = grid
        .points
        .iter()
        .map(|&(bearing, speed)| {
            let mut sets = geometry(bearing);
            sets.push(format!("speed_rpm={speed}"));
            Point {
                bearing,
                speed_rpm: speed,
                sets,
            }
        })
        .collect();
    let t0 = std::time::Instant::now();
    // The healthy accelerations, one per operating point.
    let healthy: Vec<Vec<f64>> = points
        .par_iter()
        .map(|pt| acceleration(&Params::paper().with_overrides(&pt.sets).unwrap(), &spec))
        .collect();
    // (point, kind, depth, slip, width, position)
    let mut cases = vec![];
    for (i, _) in points.iter().enumerate() {
        for kind in [DefectKind::Outer, DefectKind::Inner, DefectKind::Ball] {
            for (depth, slip, width, position) in (grid.spalls)(kind, &grid.depths_um) {
                cases.push((i, kind, depth, slip, width, position));
            }
        }
    }
    let faulty: Vec<Vec<f64>> = cases
        .par_iter()
        .map(|&(i, kind, depth, slip, width, position)| {
            let mut sets = points[i].sets.clone();
            sets.extend([
                format!("defect_kind={}", kind.name()),
                format!("defect_depth_um={depth}"),
                format!("defect_width_deg={width}"),
                format!("defect_position_deg={position}"),
                format!("defect_slip_percent={slip}"),
            ]);
            acceleration(&Params::paper().with_overrides(&sets).unwrap(), &spec)
        })
        .collect();
    let sim_s = t0.elapsed().as_secs_f64();
    // Every diagnosis: (point, kind, depth, slip, snr, seed, record, baseline).
    struct Row {
        point: usize,
        kind: DefectKind,
        depth: f64,
        slip: f64,
        width: f64,
        position: f64,
        snr: f64,
        seed: u64,
    }
    let mut rows = vec![];
    for (i, _) in points.iter().enumerate() {
        for &snr in &grid.snrs_db {
            let seeds = if snr.is_infinite() {
                1
            } else {
                grid.healthy_seeds
            };
            for seed in 0..seeds {
                rows.push((
                    Row {
                        point: i,
                        kind: DefectKind::None,
                        depth: 0.0,
                        slip: 0.0,
                        width: 0.0,
                        position: 0.0,
                        snr,
                        seed,
                    },
                    None,
                ));
            }
        }
    }
    for (c, &(i, kind, depth, slip, width, position)) in cases.iter().enumerate() {
        for &snr in &grid.snrs_db {
            rows.push((
                Row {
                    point: i,
                    kind,
                    depth,
                    slip,
                    width,
                    position,
                    snr,
                    seed: 0,
                },
                Some(c),
            ));
        }
    }
    let t1 = std::time::Instant::now();
    let results: Vec<String> = rows
        .par_iter()
        .map(|(r, c)| {
            let pt = &points[r.point];
            let p = Params::paper().with_overrides(&pt.sets).unwrap();
            let freqs = RotorBearing::from_params(&p).characteristic_frequencies();
            let seed = grid.seed_offset
                + 1000 * r.point as u64
                + 10 * r.seed
                + c.map_or(0, |c| 100_000 + c as u64);
            let clean = c.map_or(&healthy[r.point], |c| &faulty[c]);
            let x = noisy(clean, r.snr, 2 * seed + 1);
            let base = noisy(&healthy[r.point], r.snr, 2 * seed + 2);
            let options = EnvelopeOptions {
                band: BandChoice::Kurtogram,
                baseline: Some(&base),
                ..EnvelopeOptions::default()
            };
            let a = analyse_with(&x, spec.sample_rate_hz, &freqs, &options).expect("analysable");
            let d = a.diagnosis.as_ref();
            let called = d
                .and_then(bearing_core::signal::envelope::Diagnosis::called)
                .map_or("undecided", |k| k.name());
            let families: String = d
                .map(|d| {
                    d.families
                        .iter()
                        .map(|f| {
                            format!(
                                ",{:.2},{:.2},{:.2}",
                                f.over_baseline_db.unwrap_or(f64::NAN),
                                f.added_power_db,
                                f.over_background_db
                            )
                        })
                        .collect()
                })
                .unwrap_or_else(|| ",NaN,NaN,NaN".repeat(3));
            format!(
                "{},{},{},{},{},{},{},{},{},{},{},{:.1},{:.1},{:.3},{:.2}{families}",
                pt.bearing,
                pt.speed_rpm,
                r.kind.name(),
                r.depth,
                r.slip,
                r.width,
                r.position,
                if r.snr.is_infinite() {
                    "inf".to_string()
                } else {
                    format!("{}", r.snr)
                },
                r.seed,
                called,
                u8::from(called == r.kind.name()),
                a.band.lo_hz,
                a.band.hi_hz,
                a.band_kurtosis,
                d.map_or(f64::NAN, |d| d.margin_db),
            )
        })
        .collect();
    let diag_s = t1.elapsed().as_secs_f64();
    let mut csv = String::from(
        "bearing,speed_rpm,kind,depth_um,slip_percent,width_deg,position_deg,snr_db,noise_seed,called,correct,band_lo_hz,band_hi_hz,band_kurtosis,margin_db,outer_over_baseline_db,outer_added_power_db,outer_over_background_db,inner_over_baseline_db,inner_added_power_db,inner_over_background_db,ball_over_baseline_db,ball_added_power_db,ball_over_background_db\n",
    );
    for r in &results {
        csv += r;
        csv.push('\n');
    }
    // The confusion matrix: true kind x called (none, outer, inner, ball, undecided).
    let names = ["none", "outer", "inner", "ball", "undecided"];
    let mut m = [[0usize; 5]; 4];
    for r in &results {
        let f: Vec<&str> = r.split(',').collect();
        let t = names.iter().position(|n| *n == f[2]).unwrap();
        let c = names.iter().position(|n| *n == f[9]).unwrap();
        m[t][c] += 1;
    }
    let total: usize = m.iter().flatten().sum();
    let correct: usize = (0..4).map(|k| m[k][k]).sum();
    let mut report = format!(
        "{}{} runs ({} simulations in {sim_s:.1} s, diagnoses in {diag_s:.1} s): accuracy {:.1} % ({correct} of {total})\ntrue \\ called: {}\n",
        if holdout { "held-out grid: " } else { "" },
        total,
        healthy.len() + faulty.len(),
        100.0 * correct as f64 / total as f64,
        names.join(", ")
    );
    for (k, row) in m.iter().enumerate() {
        let _ = writeln!(report, "{:6} {:?}", names[k], row);
    }
    eprint!("{report}");
    if let Some(path) = out {
        std::fs::write(path, csv).expect("writes the CSV");
        eprintln!("wrote {path}");
    }
}
