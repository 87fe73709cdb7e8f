//! A `TestBackend` snapshot of the whole 80×24 screen for a synthetic run (a circular
//! orbit, a sine history, three spectral lines, a period-1 VC section (7 points,
//! the forcing-period one marked) and a made-up
//! strip), so that the layout, the labels and the number formats are guarded
//! independently of the physics: a change to the analysis must not move it, a
//! change to the dashboard's look must update it on purpose.
//!
//! To update: `UPDATE_SNAPSHOT=1 cargo test --release --test it tui_snapshot -- --nocapture`
//! prints the new screen; paste it over `EXPECTED`.

use bearing_core::config::Params;
use bearing_core::dynamics::classify::Regime;
use bearing_core::solver::Stats;
use bearing_tui::app::App;
use bearing_tui::view::{Channel, PeakView, RunView};
use bearing_tui::worker::{Report, StripValue, Workers};
use std::f64::consts::PI;
use std::time::Duration;

fn synthetic_run() -> RunView {
    let (f_r, f_vc) = (280.0 / 60.0, 3.5 * 280.0 / 60.0);
    let n = 400;
    let orbit_um = (0..n)
        .map(|k| {
            let a = 2.0 * PI * f64::from(k) / f64::from(n);
            (1.5 * a.cos(), -5.5 + 0.3 * a.sin())
        })
        .collect();
    let y_history_um = (0..n)
        .map(|k| {
            let t = 1.0 + f64::from(k) / 5000.0;
            (t, -5.5 + 0.1 * (2.0 * PI * f_vc * t).sin())
        })
        .collect();
    let spectrum_um = (0..=73)
        .map(|k| {
            let f = f64::from(k);
            let line = |c: f64, a: f64| if (f - c).abs() < 0.5 { a } else { 0.0 };
            (
                f,
                0.002 + line(16.0, 0.1) + line(33.0, 0.03) + line(49.0, 0.017),
            )
        })
        .collect();
    let peak = |f, a, l: &str| PeakView {
        freq_hz: f,
        amplitude_um: a,
        label: Some(l.to_string()),
        short: None,
    };
    let mut channels: [Channel; 6] = Default::default();
    channels[1] = Channel {
        history: y_history_um,
        spectrum: spectrum_um,
        peaks: vec![
            peak(16.3, 0.1, "f_vc"),
            peak(32.7, 0.03, "2f_vc"),
            peak(49.0, 0.017, "3f_vc"),
        ],
        ..Channel::default()
    };
    RunView {
        speed_rpm: 280.0,
        orbit_um,
        clearance_um: 5.0,
        channels,
        section_name: "vc",
        forcing_every: Some(7),
        bn: 3.5,
        section_um: (0..7)
            .map(|k| {
                let a = 2.0 * PI * f64::from(k) / 7.0;
                (1.2 * a.cos(), -5.5 + 0.2 * a.sin())
            })
            .collect(),
        regime: Some(Regime::Periodic { period: 1 }),
        lyapunov: -161.6,
        dominant_hz: Some(16.3),
        f_r,
        f_vc,
        stats: Stats {
            accepted_steps: 37439,
            rejected_steps: 2415,
            rhs_evals: 240000,
            wall: Duration::ZERO,
        },
        compute: Duration::from_millis(23),
        ..RunView::default()
    }
}

fn screen() -> String {
    let (workers, _runs, _strips) = Workers::detached();
    let mut app = App::new(Params::paper(), None, workers);
    app.on_report(Report::Run {
        generation: app.run_generation(),
        result: Ok(Box::new(synthetic_run())),
    });
    for i in 0..60 {
        let rpm = 50.0 * (i + 1) as f64;
        let (y_um, regime) = if rpm < 1400.0 {
            (vec![-5.5 - rpm * 1e-4], Regime::Periodic { period: 1 })
        } else {
            let spread = (rpm - 1400.0) * 2e-4;
            (vec![-5.5 - spread, -5.5 + spread], Regime::Torus)
        };
        app.on_report(Report::StripPoint {
            generation: app.strip().generation(),
            index: i,
            result: Ok(StripValue {
                y_um,
                regime,
                handover: [0.0; 4],
            }),
        });
    }
    // The measured latencies are the one thing that varies between runs.
    app.clear_timing();
    crate::util::screen(&app, 80, 24)
        .iter()
        .map(|row| format!("{}\n", row.trim_end()))
        .collect()
}

const EXPECTED: &str = r#" bearing tui  improved · 280 rpm · f_r 4.67 Hz · f_vc 16.33 Hz  ● live
┌ Parameters 1/10 ↕ ─────┐┌ Orbit v(u) µm ───────┐┌ Time history Y(t) µm ──────┐
│▸speed         280 rpm  ││       ⢀⡤⠔⠒⠒⠢⢤⡀       ││ ⢠⡀             ⢀⡤⠖⠒⢤⡀      │
│ gap            10 µm   ││      ⣰⠋      ⠙⣆      ││  ⠱⡄           ⢠⠎    ⠙⣄     │
│ eccentr.       10 µm   ││      ⡇        ⢸      ││   ⠘⣆         ⣰⠃      ⠘⢦    │
│ mass          0.6 kg   ││      ⣇        ⣸      ││    ⠈⢦       ⡴⠁        ⠈⢧⡀  │
│ damping       250 N s/m││      ⠈⠣⣄    ⣠⠜⠁      ││     ⠈⢳⡀   ⢀⡞⠁           ⠳⣄ │
│ load        5.886 N    ││○ clearance 5 µm      ││Y -5.61…-5.39 µm            │
│ model          improved│└ u -11…11 v -6…6 µm ──┘└ t 0.996…1.084 s ───────────┘
│ 0–1e5 rpm              │┌ Spectrum of Y ───────────────┐┌ Poincaré (VC) ─────┐
└────────────────────────┘│    f_vc                      ││       ⠂       ⡀    │
┌ Peaks Hz · µm ─────────┐│      ⢸                       ││ ⠄                  │
│  16.3 f_vc        0.100││      ⢸    2f_vc              ││                  ● │
│  32.7 2f_vc       0.030││      ⢸      ⢠    3f_vc       ││● forcing period    │
│  49.0 3f_vc       0.017││⣀⣀⣀⣀⣀⣀⣸⣀⣀⣀⣀⣀⣀⣸⣀⣀⣀⣀⣀⣀⣇⣀⣀⣀⣀⣀⣀⣀⣀⣀││v -5.71…-5.29 µm    │
└────────────────────────┘└ 0…73 Hz peak 0.102 µm ───────┘└ u -1.2…1.3 7 pts ──┘
┌ Speed bifurcation 60/120 · Y at VC section µm ───────────────────────────────┐
│   ⢸⡇                         ⢀⣀⢀⡠⠄⠤⠄⠒⠂⠂                                      │
│   ⢸⡇             ⢀⢀⣀⠠⠤⠠⠔⠂⠒⠂⠉⠉                                                │
│⠈⠈⠉⢸⡇⠁⠑⠂⠒⠒⠐⠒⠠⠤⠄⠤⠄⠤⠉⠈⠉⠐⠒⠐⠢⠄⠤⠄⣀⣀                                                │
│■ chaotic Y -5.85…-5.15 µm [ ] move, g go                                     │
└ 0…6000 rpm cursor 300 rpm speed 280 rpm ■ periodic ■ quasi-periodic ─────────┘
period-1 │ VC: 7 pts/forcing period │ λ1 -161.6/s │ peak 16.3 Hz
↑↓ row ←→ set ⏎ type m model v var d dB n env b band []g strip ␣ pause s x ? q
"#;

#[test]
fn dashboard_at_80x24_matches_snapshot() {
    let got = screen();
    if std::env::var_os("UPDATE_SNAPSHOT").is_some() {
        println!("{got}");
        return;
    }
    assert_eq!(
        got, EXPECTED,
        "the dashboard changed; if on purpose, update:\n{got}"
    );
}
