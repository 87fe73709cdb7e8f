//! The dashboard drawn into ratatui's `TestBackend`: the panels, their labels and
//! the parameter ranges must be on screen at 80×24 and at a larger size, and a
//! small terminal gets a note instead of a garbled layout. The run shown is a real
//! one (`worker::analyse_run` at the paper's 280 rpm), so these also guard that the
//! analysis fills every panel.

use crate::util::{self, press};
use bearing_core::config::Params;
use bearing_core::dynamics::classify::Regime;
use bearing_tui::app::{App, Mode};
use bearing_tui::view::analyse_run;
use bearing_tui::worker::{dashboard_spec, Report, StripValue, Workers};
use crossterm::event::KeyCode;

fn app_with_run() -> App {
    let (workers, _runs, _strips) = Workers::detached();
    let mut app = App::new(Params::paper(), None, workers);
    let view =
        analyse_run(app.params(), &dashboard_spec(app.params())).expect("the paper's run succeeds");
    app.on_report(Report::Run {
        generation: app.run_generation(),
        result: Ok(Box::new(view)),
    });
    for i in 0..10 {
        app.on_report(Report::StripPoint {
            generation: app.strip().generation(),
            index: i,
            result: Ok(StripValue {
                y_um: vec![-5.0, -5.1],
                regime: Regime::Periodic { period: 7 },
                handover: [0.0; 4],
            }),
        });
    }
    app
}

/// The dashboard at `w` x `h`, every row followed by a newline.
fn screen(app: &App, w: u16, h: u16) -> String {
    util::screen(app, w, h)
        .into_iter()
        .map(|row| row + "\n")
        .collect()
}

const PANELS: &[&str] = &[
    "bearing tui",
    "Parameters",
    "Orbit",
    "Time history",
    "Spectrum",
    "Poincaré",
    "Speed bifurcation",
    "Peaks",
];

const ROWS: &[&str] = &[
    "speed", "gap", "eccentr.", "mass", "damping", "load", "model", "improved", "rpm", "µm", "kg",
    "N s/m",
];

#[test]
fn all_panels_and_labels_at_80x24() {
    let s = screen(&app_with_run(), 80, 24);
    for want in PANELS.iter().chain(ROWS) {
        assert!(s.contains(want), "`{want}` missing at 80×24:\n{s}");
    }
    // The selected row's range, the status line and a labelled spectral line.
    assert!(s.contains("0–1e5 rpm"), "{s}");
    assert!(s.contains("peak 16.3 Hz"), "{s}");
    assert!(s.contains("f_vc"), "{s}");
    assert!(s.contains("10/120"), "strip progress shown:\n{s}");
    // Braille dots are plotted.
    assert!(
        s.chars().any(|c| ('\u{2801}'..='\u{28FF}').contains(&c)),
        "{s}"
    );
}

#[test]
fn wide_screen_shows_every_range() {
    let s = screen(&app_with_run(), 140, 40);
    for want in PANELS.iter().chain(ROWS) {
        assert!(s.contains(want), "`{want}` missing at 140×40:\n{s}");
    }
    for range in [
        "0–1e5 rpm",
        "0–1000 µm",
        "0–1e4 µm",
        "0.001–1e4 kg",
        "0–1e6 N s/m",
        "0–1e6 N",
        "traditional | improved",
    ] {
        assert!(s.contains(range), "`{range}` missing:\n{s}");
    }
}

#[test]
fn selection_moves_the_range_line() {
    let mut app = app_with_run();
    press(&mut app, KeyCode::Down);
    let s = screen(&app, 80, 24);
    assert!(s.contains("0–1000 µm"), "{s}");
}

#[test]
fn short_terminal_drops_the_strip_and_tiny_one_gets_a_note() {
    let s = screen(&app_with_run(), 70, 18);
    assert!(
        s.contains("Orbit") && !s.contains("Speed bifurcation"),
        "{s}"
    );
    let s = screen(&app_with_run(), 40, 10);
    assert!(
        s.contains("terminal too small") && s.contains("40×10"),
        "{s}"
    );
}

#[test]
fn help_overlay_lists_the_keys() {
    let mut app = app_with_run();
    press(&mut app, KeyCode::Char('?'));
    assert_eq!(app.mode(), &Mode::Help);
    let s = screen(&app, 80, 24);
    for want in [
        "Keys",
        "select parameter",
        "toggle model",
        "save parameters",
        "quit",
    ] {
        assert!(s.contains(want), "`{want}` missing:\n{s}");
    }
}

#[test]
fn refused_value_shows_the_allowed_range() {
    let mut app = app_with_run();
    press(&mut app, KeyCode::Enter);
    for _ in 0..3 {
        press(&mut app, KeyCode::Backspace);
    }
    for c in "-5".chars() {
        press(&mut app, KeyCode::Char(c));
    }
    press(&mut app, KeyCode::Enter);
    let s = screen(&app, 80, 24);
    assert!(
        s.contains("out of range") && s.contains("100000 rpm"),
        "{s}"
    );
    assert_eq!(app.params().operating.speed_rpm, 280.0);
}
