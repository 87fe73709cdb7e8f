//! What a new user expects of the dashboard (issue 13 items 8-13, issue 12 item 5),
//! each drawn into ratatui's `TestBackend` or driven through the key map, so that
//! each check fails if the feature goes: the Poincaré panel's ranges and forcing
//! points, typing that replaces the pre-filled value, labels that never collide or
//! run off the panel, a fresh f_r while paused, save and export (absolute paths,
//! overwrite prompt, missing directories, four CSVs with the parameters), the dB
//! and frequency-range keys, the equal-aspect orbit with its clearance circle, the
//! strip's legend and range, the plotted variable, Shift-Tab in the help, and the
//! envelope-spectrum panel.

use crate::util::{press, screen, Scratch};
use bearing_core::config::Params;
use bearing_core::dynamics::classify::Regime;
use bearing_tui::app::{App, Mode};
use bearing_tui::view::{analyse_run, Channel, PeakView, RunView};
use bearing_tui::worker::{dashboard_spec, Report, StripValue, Workers};
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use std::path::Path;
use std::sync::OnceLock;

/// The paper's run at 280 rpm, computed once for all tests here.
fn paper_run() -> RunView {
    static RUN: OnceLock<RunView> = OnceLock::new();
    RUN.get_or_init(|| {
        let p = Params::paper();
        analyse_run(&p, &dashboard_spec(&p)).expect("the paper's run succeeds")
    })
    .clone()
}

fn app_with(run: RunView) -> App {
    let (workers, _runs, _strips) = Workers::detached();
    let mut app = App::new(Params::paper(), None, workers);
    app.on_report(Report::Run {
        generation: app.run_generation(),
        result: Ok(Box::new(run)),
    });
    for i in 0..40 {
        let regime = match i % 3 {
            0 => Regime::Periodic { period: 1 },
            1 => Regime::Torus,
            _ => Regime::Chaotic,
        };
        app.on_report(Report::StripPoint {
            generation: app.strip().generation(),
            index: i,
            result: Ok(StripValue {
                y_um: vec![-5.0 - 0.01 * i as f64],
                regime,
                handover: [0.0; 4],
            }),
        });
    }
    app.clear_timing();
    app
}

fn text(lines: &[String]) -> String {
    lines.join("\n")
}

fn type_text(app: &mut App, s: &str) {
    for c in s.chars() {
        press(app, KeyCode::Char(c));
    }
}

fn select(app: &mut App, key: &str) {
    for _ in 0..20 {
        if app.field().key == key {
            return;
        }
        press(app, KeyCode::Down);
    }
    panic!("no field {key}");
}

/// The columns and rows of the panel whose top border starts with `title`.
fn panel(lines: &[String], title: &str) -> (usize, usize, usize, usize) {
    for (y, l) in lines.iter().enumerate() {
        let chars: Vec<char> = l.chars().collect();
        let t: Vec<char> = title.chars().collect();
        for x in 0..chars.len().saturating_sub(t.len()) {
            if chars[x] == '┌' && chars[x + 1..x + 1 + t.len()] == t[..] {
                let right = (x + 1..chars.len()).find(|&i| chars[i] == '┐').unwrap();
                let bottom = (y + 1..lines.len())
                    .find(|&j| lines[j].chars().nth(x) == Some('└'))
                    .unwrap();
                return (x, right, y, bottom);
            }
        }
    }
    panic!("no panel `{title}`:\n{}", text(lines));
}

fn region(lines: &[String], (x0, x1, y0, y1): (usize, usize, usize, usize)) -> String {
    lines[y0..=y1]
        .iter()
        .map(|l| l.chars().skip(x0).take(x1 - x0 + 1).collect::<String>())
        .collect::<Vec<_>>()
        .join("\n")
}

// ---- item 8: the Poincaré panel -------------------------------------------------

#[test]
fn poincare_panel_shows_its_ranges_its_section_and_the_forcing_points() {
    let app = app_with(paper_run());
    for (w, h) in [(80, 24), (120, 40)] {
        let lines = screen(&app, w, h);
        let p = region(&lines, panel(&lines, " Poincaré"));
        assert!(p.contains("VC"), "which section:\n{p}");
        assert!(p.contains("u ") && p.contains("v "), "ranges:\n{p}");
        // Bn = 3.5: every 7th VC point is one forcing period on; the paper's
        // period-1 response puts them all on one spot, drawn as ●.
        assert!(p.contains('●'), "forcing-period points:\n{p}");
        let s = text(&lines);
        assert!(s.contains("7 pts/forcing period"), "{s}");
    }
}

// ---- item 9: entry ------------------------------------------------------------------

#[test]
fn typing_replaces_the_prefilled_value() {
    let mut app = app_with(paper_run());
    select(&mut app, "mass_kg");
    press(&mut app, KeyCode::Enter);
    type_text(&mut app, "0.7");
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.params().rotor.mass_kg, 0.7, "not 0.60.7");
    // ← keeps the value for editing: then typing appends.
    press(&mut app, KeyCode::Enter);
    press(&mut app, KeyCode::Left);
    type_text(&mut app, "5");
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.params().rotor.mass_kg, 0.75);
}

#[test]
fn a_non_number_gets_a_plain_message_with_the_range() {
    let mut app = app_with(paper_run());
    press(&mut app, KeyCode::Enter);
    type_text(&mut app, "fast");
    press(&mut app, KeyCode::Enter);
    let s = text(&screen(&app, 80, 24));
    assert!(s.contains("not a number"), "{s}");
    assert!(s.contains("100000"), "the range:\n{s}");
    assert!(
        !s.to_lowercase().contains("toml"),
        "no parser message:\n{s}"
    );
    // A huge number is written short, never as 309 digits.
    press(&mut app, KeyCode::Char('u'));
    app.on_key(KeyEvent::new(KeyCode::Char('u'), KeyModifiers::CONTROL));
    type_text(&mut app, "1e308");
    press(&mut app, KeyCode::Enter);
    let s = text(&screen(&app, 80, 24));
    assert!(s.contains("1e308"), "{s}");
    let longest_digits = s
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap();
    assert!(longest_digits < 12, "{s}");
}

// ---- item 10: labels and cut-offs ----------------------------------------------------

/// A run whose spectrum has lines so close that their labels would collide.
fn crowded_run() -> RunView {
    let mut run = paper_run();
    let f_vc = run.f_vc;
    let peak = |f: f64, a: f64, l: &str| PeakView {
        freq_hz: f,
        amplitude_um: a,
        label: Some(l.to_string()),
        short: None,
    };
    let y = &mut run.channels[1];
    y.peaks = vec![
        peak(f_vc, 1.0, "f_vc"),
        peak(f_vc + 0.3, 0.9, "f_r"),
        peak(2.0 * f_vc, 0.5, "2f_vc"),
        peak(2.0 * f_vc + 0.5, 0.45, "3f_vc"),
        // At the right edge of the axis (4.5 f_vc): the label must stay inside.
        peak(4.45 * f_vc, 0.4, "4f_vc−2f_r"),
        // Beyond the axis: must not be listed.
        peak(20.0 * f_vc, 0.3, "20f_vc"),
    ];
    y.spectrum = (0..2000).map(|k| (f64::from(k) * 0.25, 0.01)).collect();
    for p in &y.peaks {
        let k = (p.freq_hz / 0.25).round() as usize;
        y.spectrum[k].1 = p.amplitude_um;
    }
    run
}

#[test]
fn spectrum_labels_never_collide_or_leave_the_panel() {
    let app = app_with(crowded_run());
    for (w, h) in [(60, 16), (80, 24), (120, 40), (200, 60)] {
        let lines = screen(&app, w, h);
        let (x0, x1, y0, y1) = panel(&lines, " Spectrum");
        let inside = region(&lines, (x0 + 1, x1 - 1, y0 + 1, y1 - 1));
        let labels = ["f_vc", "f_r", "2f_vc", "3f_vc", "4f_vc−2f_r"];
        // Every word in the panel is a whole label: nothing glued or cut (the rows
        // holding the axis pieces that did not fit on the border aside).
        let plot: String = inside
            .lines()
            .filter(|l| !l.contains("Hz") && !l.contains("µm"))
            .collect::<Vec<_>>()
            .join("\n");
        for word in
            plot.split(|c: char| c.is_whitespace() || ('\u{2800}'..='\u{28FF}').contains(&c))
        {
            if word.is_empty() {
                continue;
            }
            assert!(labels.contains(&word), "`{word}` at {w}×{h}:\n{inside}");
        }
        assert!(
            inside.contains("f_vc"),
            "the strongest is named at {w}×{h}:\n{inside}"
        );
    }
}

#[test]
fn the_peak_list_holds_only_lines_on_the_axis() {
    let app = app_with(crowded_run());
    let lines = screen(&app, 120, 40);
    let peaks = region(&lines, panel(&lines, " Peaks"));
    assert!(peaks.contains("f_vc"), "{peaks}");
    assert!(!peaks.contains("20f_vc"), "beyond the axis:\n{peaks}");
}

#[test]
fn footers_status_and_messages_are_whole_at_80_and_120_columns() {
    let mut app = app_with(paper_run());
    let lines = screen(&app, 80, 24);
    let orbit = region(&lines, panel(&lines, " Orbit"));
    let history = region(&lines, panel(&lines, " Time history"));
    // Every range piece ends with its unit (`µm`, `s`) or is followed by one: a cut
    // one would end at the border instead.
    for (name, p) in [("orbit", &orbit), ("history", &history)] {
        for l in p.lines() {
            assert!(!l.contains("…┘") && !l.contains("…│"), "{name} cut:\n{p}");
        }
    }
    assert!(
        history.contains("t ") && history.contains(" s"),
        "{history}"
    );
    assert!(history.contains("Y "), "{history}");
    // 120 columns: the status keeps key→plot.
    let mut timed = app_with(paper_run());
    timed.on_report(Report::Run {
        generation: timed.run_generation(),
        result: Ok(Box::new(paper_run())),
    });
    press(&mut timed, KeyCode::Right);
    timed.on_report(Report::Run {
        generation: timed.run_generation(),
        result: Ok(Box::new(paper_run())),
    });
    let s120 = text(&screen(&timed, 120, 40));
    assert!(s120.contains("key→plot"), "{s120}");
    // A save message names its absolute path whole, even at 80 columns.
    let dir = Scratch::new("tui", "msg");
    let path = dir.join("a-rather-long-file-name-for-the-parameters.toml");
    app.save_to(&path).unwrap();
    let s = text(&screen(&app, 80, 24));
    let joined: String = s
        .lines()
        .rev()
        .take(3)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    assert!(joined.contains("parameters.toml"), "{s}");
    let _ = s;
}

// ---- item 11: paused ---------------------------------------------------------------

#[test]
fn while_paused_the_header_shows_the_f_r_of_the_speed_set() {
    let mut app = app_with(paper_run());
    press(&mut app, KeyCode::Char(' '));
    for _ in 0..3 {
        app.on_key(KeyEvent::new(KeyCode::Right, KeyModifiers::SHIFT));
    }
    assert_eq!(app.params().operating.speed_rpm, 580.0);
    let s = text(&screen(&app, 80, 24));
    // 580 rpm: f_r = 9.67 Hz, f_vc = 3.5 f_r = 33.83 Hz; the run on screen is 280's.
    assert!(
        s.contains("f_r 9.67 Hz") && s.contains("f_vc 33.83 Hz"),
        "{s}"
    );
}

// ---- item 12: save and export ------------------------------------------------------

fn prompt_path(app: &mut App, key: char, path: &Path) {
    press(app, KeyCode::Char(key));
    type_text(app, &path.display().to_string());
    press(app, KeyCode::Enter);
}

#[test]
fn save_names_the_absolute_path_and_asks_before_overwriting() {
    let mut app = app_with(paper_run());
    let dir = Scratch::new("tui", "overwrite");
    let path = dir.join("p.toml");
    std::fs::write(&path, "old").unwrap();
    prompt_path(&mut app, 's', &path);
    assert!(matches!(app.mode(), Mode::Confirm(_)), "{:?}", app.mode());
    let s = text(&screen(&app, 80, 24));
    assert!(s.contains("Overwrite") && s.contains("p.toml"), "{s}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old", "not yet");
    // Any key but y goes back to the prompt, the file untouched ...
    press(&mut app, KeyCode::Char('n'));
    assert!(matches!(app.mode(), Mode::Input(_)));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    // ... y overwrites, and the message names the absolute path.
    press(&mut app, KeyCode::Enter);
    press(&mut app, KeyCode::Char('y'));
    assert_eq!(app.mode(), &Mode::Normal);
    assert_eq!(Params::load(&path).unwrap(), *app.params());
    // A relative name is completed against the working directory.
    let mut app2 = app_with(paper_run());
    let cwd = std::env::current_dir().unwrap();
    let rel = format!("bd-tui-rel-{}.toml", std::process::id());
    prompt_path(&mut app2, 's', Path::new(&rel));
    let s = text(&screen(&app2, 200, 60));
    let abs = cwd.join(&rel);
    assert!(s.contains(&abs.display().to_string()), "{s}");
    std::fs::remove_file(abs).unwrap();
}

#[test]
fn a_missing_directory_is_refused_not_made() {
    let mut app = app_with(paper_run());
    let dir = Scratch::new("tui", "missing");
    let path = dir.join("no/such/dir/run.csv");
    prompt_path(&mut app, 'x', &path);
    let Mode::Input(input) = app.mode() else {
        panic!("the prompt stays open: {:?}", app.mode())
    };
    let e = input.error.clone().unwrap();
    assert!(e.contains("does not exist"), "{e}");
    assert!(!dir.join("no").exists());
}

#[test]
fn export_writes_run_spectrum_poincare_and_strip_with_the_parameters() {
    let mut app = app_with(paper_run());
    let dir = Scratch::new("tui", "export");
    let path = dir.join("run.csv");
    prompt_path(&mut app, 'x', &path);
    assert_eq!(app.mode(), &Mode::Normal);
    let run = std::fs::read_to_string(&path).unwrap();
    assert!(run.starts_with("t_s,u_m,v_m,du_m_per_s,dv_m_per_s,ddu_m_per_s2,ddv_m_per_s2\n"));
    for (name, columns, rows) in [
        (
            "run-spectrum.csv",
            "f_hz,u_m,v_m,du_m_per_s,dv_m_per_s,ddu_m_per_s2,ddv_m_per_s2",
            100,
        ),
        ("run-poincare.csv", "k,u_m,v_m,forcing_point", 64),
        ("run-strip.csv", "speed_rpm,regime,v_m", 40),
    ] {
        let csv = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(csv.contains("# speed_rpm = 280\n"), "{name}:\n{csv}");
        assert!(csv.contains("# gap_um = 10\n"), "{name}");
        assert!(csv.contains("# model = improved\n"), "{name}");
        let data: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
        assert_eq!(data[0], columns, "{name}");
        assert!(data.len() > rows, "{name}: {} rows", data.len());
        let width = columns.split(',').count();
        assert!(
            data[1..].iter().all(|l| l.split(',').count() == width),
            "{name}"
        );
    }
    // 64 VC points, one in 7 a forcing-period point.
    let poincare = std::fs::read_to_string(dir.join("run-poincare.csv")).unwrap();
    let marked = poincare.lines().filter(|l| l.ends_with(",1")).count();
    assert_eq!(marked, 10, "{poincare}");
    let msg = text(&screen(&app, 200, 60));
    assert!(msg.contains(&dir.display().to_string()), "{msg}");
    // Again: all four exist, so it asks.
    prompt_path(&mut app, 'x', &path);
    let Mode::Confirm(c) = app.mode() else {
        panic!("{:?}", app.mode())
    };
    assert_eq!(c.existing.len(), 4);
}

// ---- item 13: what users expect ------------------------------------------------------

#[test]
fn d_toggles_decibels_and_plus_minus_change_the_frequency_range() {
    let mut app = app_with(paper_run());
    let s = text(&screen(&app, 120, 40));
    assert!(s.contains("0…73.5 Hz"), "4.5 f_vc:\n{s}");
    press(&mut app, KeyCode::Char('d'));
    let s = text(&screen(&app, 120, 40));
    assert!(s.contains("dB re 1 µm"), "{s}");
    press(&mut app, KeyCode::Char('+'));
    let s = text(&screen(&app, 120, 40));
    assert!(s.contains("0…147 Hz"), "{s}");
    press(&mut app, KeyCode::Char('-'));
    press(&mut app, KeyCode::Char('-'));
    let s = text(&screen(&app, 120, 40));
    assert!(s.contains("0…36.75 Hz"), "{s}");
}

#[test]
fn the_orbit_shows_the_clearance_circle() {
    let app = app_with(paper_run());
    let lines = screen(&app, 120, 40);
    let orbit = region(&lines, panel(&lines, " Orbit"));
    assert!(orbit.contains("clearance 5 µm"), "{orbit}");
}

#[test]
fn the_strip_has_a_legend_and_follows_the_speed_range() {
    let mut app = app_with(paper_run());
    let s = text(&screen(&app, 120, 40));
    for want in ["periodic", "quasi-periodic", "chaotic", "0…6000 rpm"] {
        assert!(s.contains(want), "`{want}`:\n{s}");
    }
    press(&mut app, KeyCode::Enter);
    type_text(&mut app, "20000");
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.strip().max_rpm(), 24000.0);
    let s = text(&screen(&app, 120, 40));
    assert!(
        s.contains("0…24000 rpm") && s.contains("speed 20000 rpm"),
        "{s}"
    );
    assert_eq!(app.strip().done(), 0, "a new range is a new strip");
}

#[test]
fn v_chooses_the_plotted_variable() {
    let mut app = app_with(paper_run());
    let s = text(&screen(&app, 120, 40));
    assert!(
        s.contains("Time history Y(t) µm") && s.contains("Spectrum of Y"),
        "{s}"
    );
    press(&mut app, KeyCode::Char('v'));
    let s = text(&screen(&app, 120, 40));
    assert!(
        s.contains("Time history X'(t) mm/s") && s.contains("Spectrum of X'"),
        "{s}"
    );
    // On through Y', then the accelerations (m/s², the model's own), then back to X.
    press(&mut app, KeyCode::Char('v'));
    press(&mut app, KeyCode::Char('v'));
    let s = text(&screen(&app, 120, 40));
    assert!(
        s.contains("Time history X''(t) m/s²") && s.contains("Spectrum of X''"),
        "{s}"
    );
    press(&mut app, KeyCode::Char('v'));
    let s = text(&screen(&app, 120, 40));
    assert!(s.contains("Time history Y''(t) m/s²"), "{s}");
    press(&mut app, KeyCode::Char('v'));
    let s = text(&screen(&app, 120, 40));
    assert!(s.contains("Time history X(t) µm"), "{s}");
}

#[test]
fn the_help_lists_shift_tab_and_the_new_keys() {
    let mut app = app_with(paper_run());
    press(&mut app, KeyCode::Char('?'));
    let s = text(&screen(&app, 80, 24));
    for want in ["Shift-Tab", "dB", "envelope", "variable"] {
        assert!(s.contains(want), "`{want}`:\n{s}");
    }
    // Every key's line whole, at 80×24.
    for (key, what) in bearing_tui::app::KEYS {
        assert!(s.contains(what), "`{key}`: `{what}` cut:\n{s}");
    }
    press(&mut app, KeyCode::Esc);
    // Shift-Tab does what the help says: from the first field back to the last.
    press(&mut app, KeyCode::BackTab);
    let last = bearing_tui::fields::PANEL.last().unwrap().0;
    assert_eq!(app.field().key, last);
}

// ---- issue 12 item 5: the envelope spectrum ------------------------------------------

#[test]
fn the_defect_rows_scroll_into_view_at_80x24_and_the_peak_list_stays() {
    let mut app = app_with(paper_run());
    let first = text(&screen(&app, 80, 24));
    assert!(
        first.contains("Parameters 1/10") && first.contains("Peaks"),
        "{first}"
    );
    assert!(!first.contains("slip"), "{first}");
    // Up from the first row selects the last: the defect slip, scrolled into view.
    press(&mut app, KeyCode::Up);
    let last = text(&screen(&app, 80, 24));
    assert!(last.contains("slip") && last.contains("defect"), "{last}");
    assert!(last.contains("Peaks"), "{last}");
    // A tall terminal shows every row without scrolling.
    let tall = text(&screen(&app, 120, 40));
    assert!(tall.contains("slip") && tall.contains("speed"), "{tall}");
    assert!(!tall.contains("1/10"), "{tall}");
}

#[test]
fn n_replaces_the_spectrum_by_the_envelope_spectrum() {
    let mut app = app_with(paper_run());
    press(&mut app, KeyCode::Char('n'));
    let lines = screen(&app, 120, 40);
    let p = region(&lines, envelope_panel(&lines));
    let run = paper_run();
    match &run.channel(app.variable()).envelope {
        Ok(env) => {
            assert!(!env.spectrum.is_empty());
            assert!(p.contains("band"), "{p}");
        }
        Err(e) => assert!(p.contains("no envelope"), "{e}:\n{p}"),
    }
    let s = text(&lines);
    assert!(s.contains("Envelope peaks"), "{s}");
    press(&mut app, KeyCode::Char('n'));
    let s = text(&screen(&app, 120, 40));
    assert!(s.contains("Spectrum of Y"), "{s}");
}

#[test]
fn an_unknown_channel_default_has_no_envelope() {
    assert!(Channel::default().envelope.is_err());
}

// ---- issue 21 item 7: the dashboard's envelope ----------------------------------------

/// An outer-race spall, 20 µm deep, at 1800 rpm (f_r 30 Hz, BPFO 105 Hz): the
/// dashboard's run, computed once.
fn outer_params() -> Params {
    Params::paper()
        .with_overrides(&["speed_rpm=1800", "defect_kind=outer", "defect_depth_um=20"])
        .unwrap()
}

fn outer_run() -> RunView {
    static RUN: OnceLock<RunView> = OnceLock::new();
    RUN.get_or_init(|| {
        let p = outer_params();
        analyse_run(&p, &dashboard_spec(&p)).expect("the defect run succeeds")
    })
    .clone()
}

/// The dashboard at `params` with `run` on screen, and the queue of the runs it asks
/// for after that.
fn app_at(
    params: Params,
    run: RunView,
) -> (App, std::sync::mpsc::Receiver<bearing_tui::worker::RunJob>) {
    let (workers, runs, _strips) = Workers::detached();
    let mut app = App::new(params, None, workers);
    app.on_report(Report::Run {
        generation: app.run_generation(),
        result: Ok(Box::new(run)),
    });
    while runs.try_recv().is_ok() {}
    app.clear_timing();
    (app, runs)
}

#[test]
fn with_a_defect_the_envelope_is_of_the_vertical_acceleration() {
    use bearing_tui::view::Variable;
    let (mut app, _runs) = app_at(outer_params(), outer_run());
    // What bearing simulate demodulates: v'', in m/s², with no key pressed.
    assert_eq!(app.variable(), Variable::Ay);
    press(&mut app, KeyCode::Char('n'));
    for (w, h) in [(80, 24), (120, 40)] {
        let lines = screen(&app, w, h);
        let (x0, x1, y0, _) = envelope_panel(&lines);
        let title = region(&lines, (x0, x1, y0, y0));
        assert!(title.contains(" of Y'' "), "{w}×{h}:\n{}", text(&lines));
        // The peak list's title, shortened where the panel is narrow, keeps its unit.
        assert!(
            text(&lines).contains("Peaks Hz · m/s² ─")
                || text(&lines).contains("peaks Hz · m/s² ─"),
            "{w}×{h}:\n{}",
            text(&lines)
        );
    }
    // The panel's lines are those of the model's v'' (not of Y).
    let run = outer_run();
    let y2 = run.channel(Variable::Ay).envelope.as_ref().unwrap();
    let y = run.channel(Variable::Y).envelope.as_ref().unwrap();
    assert_ne!(y2.spectrum, y.spectrum);
    let lines = screen(&app, 120, 40);
    let peaks = region(&lines, panel(&lines, " Envelope peaks"));
    let strongest = format!("{:.1}", y2.peaks[0].freq_hz);
    assert!(peaks.contains(&strongest), "{peaks}");
    // `v` still chooses, displacement and velocity included, and the choice stays.
    press(&mut app, KeyCode::Char('v'));
    assert_eq!(app.variable(), Variable::X);
    press(&mut app, KeyCode::Char('v'));
    let s = text(&screen(&app, 120, 40));
    assert!(s.contains(" of Y · auto: kurtogram "), "{s}");
    assert!(s.contains("Envelope peaks Hz · µm"), "{s}");
    // A healthy dashboard starts on Y; setting a defect from the panel turns the
    // plots to Y'' (until a variable is chosen), clearing it turns them back.
    let (mut healthy, _) = app_at(Params::paper(), paper_run());
    assert_eq!(healthy.variable(), Variable::Y);
    select(&mut healthy, "defect_kind");
    press(&mut healthy, KeyCode::Right);
    assert_eq!(healthy.params().defect.defect_kind.name(), "outer");
    assert_eq!(healthy.variable(), Variable::Ay);
    press(&mut healthy, KeyCode::Left);
    assert_eq!(healthy.variable(), Variable::Y);
}

/// The envelope spectrum's panel (its title shortens with the width).
fn envelope_panel(lines: &[String]) -> (usize, usize, usize, usize) {
    let s = text(lines);
    let title = if s.contains("┌ Envelope spectrum") {
        " Envelope spectrum"
    } else {
        " Envelope of"
    };
    panel(lines, title)
}

#[test]
fn b_sets_the_band_and_the_panel_shows_the_kurtograms_choice() {
    use bearing_core::signal::envelope::{self, BandChoice, EnvelopeOptions};
    let (mut app, runs) = app_at(outer_params(), outer_run());
    // The kurtogram's own choice for this v'', computed here from the model.
    let run = outer_run();
    let model = bearing_core::model::RotorBearing::from_params(&outer_params());
    let v2 = bearing_campaign::defect_report::vertical_acceleration(&model, &run.steady);
    let options = EnvelopeOptions {
        band: BandChoice::Kurtogram,
        ..EnvelopeOptions::default()
    };
    let freqs = model.characteristic_frequencies();
    let a = envelope::analyse_with(&v2, run.steady.sample_rate(), &freqs, &options).unwrap();
    let best = a.kurtogram.as_ref().unwrap().best;
    let note = format!(
        "band {:.0}–{:.0} Hz SK {:.2}",
        best.band.lo_hz, best.band.hi_hz, best.kurtosis
    );
    // `b` shows the envelope and moves to the kurtogram: its band and kurtosis on
    // screen, at 80×24 as at 200×60.
    press(&mut app, KeyCode::Char('b'));
    assert_eq!(app.plot_options().band, BandChoice::Kurtogram);
    assert!(app.plot_options().envelope);
    for (w, h) in [(80, 24), (200, 60)] {
        let lines = screen(&app, w, h);
        let p = region(&lines, envelope_panel(&lines));
        assert!(p.contains(&note), "`{note}` at {w}×{h}:\n{p}");
        assert!(p.contains("kurtogram"), "{w}×{h}:\n{p}");
    }
    // Then the resonance rule, then auto again; each a new envelope of the samples
    // on screen, not a new run.
    press(&mut app, KeyCode::Char('b'));
    assert_eq!(app.plot_options().band, BandChoice::Resonance);
    let lines = screen(&app, 120, 40);
    let (x0, x1, y0, _) = envelope_panel(&lines);
    assert!(region(&lines, (x0, x1, y0, y0)).contains("resonance"));
    let res = app
        .run_view()
        .unwrap()
        .channel(app.variable())
        .envelope
        .clone();
    assert_eq!(res.unwrap().band_method, "resonance");
    press(&mut app, KeyCode::Char('b'));
    assert_eq!(app.plot_options().band, BandChoice::Auto);
    assert!(runs.try_recv().is_err(), "a band is not a rerun");
    // `B` types one, as `bearing envelope --band` takes it.
    press(&mut app, KeyCode::Char('B'));
    type_text(&mut app, "1000:1500");
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.mode(), &Mode::Normal);
    let lines = screen(&app, 120, 40);
    let p = region(&lines, envelope_panel(&lines));
    assert!(p.contains("band 1000–1500 Hz SK"), "{p}");
    assert!(p.lines().next().unwrap().contains("given"), "{p}");
    // A band that is none is refused in the prompt, with what is allowed.
    press(&mut app, KeyCode::Char('B'));
    type_text(&mut app, "1500:1000");
    press(&mut app, KeyCode::Enter);
    let Mode::Input(input) = app.mode() else {
        panic!("the prompt stays open: {:?}", app.mode())
    };
    let e = input.error.clone().unwrap();
    assert!(e.contains("1500:1000") && e.contains("LO:HI"), "{e}");
    let s = text(&screen(&app, 80, 24));
    assert!(s.contains("1500:1000"), "{s}");
    press(&mut app, KeyCode::Esc);
    // The next run is asked for in the band set, with the variable on screen.
    press(&mut app, KeyCode::Right);
    let job = runs.try_iter().last().unwrap();
    assert_eq!(job.envelope.0, bearing_tui::view::Variable::Ay);
    assert!(
        matches!(job.envelope.1, BandChoice::Given(b) if b.lo_hz == 1000.0 && b.hi_hz == 1500.0)
    );
    // The help lists both keys.
    press(&mut app, KeyCode::Char('?'));
    let s = text(&screen(&app, 80, 24));
    assert!(s.contains("envelope band") && s.contains("LO:HI"), "{s}");
}

/// The paper's run with an envelope spectrum of Y whose lines crowd: strong lines a
/// few columns apart with long names, at the left edge and in the middle.
fn crowded_envelope_run(labelled: bool) -> RunView {
    use bearing_tui::view::EnvelopeView;
    let mut run = paper_run();
    let df = 0.5;
    let mut spectrum: Vec<(f64, f64)> = (0..=240).map(|k| (f64::from(k) * df, 0.02)).collect();
    let lines = [
        (16.5, 1.0, "BPFO = f_vc", "BPFO"),
        (18.0, 0.95, "BPFI − f_r", "BPFI−f_r"),
        (4.5, 0.9, "f_r", "f_r"),
        (33.0, 0.8, "2 BPFO = 2 f_vc", "2BPFO"),
        (35.0, 0.75, "2 BPFI − 2 f_r", "2BPFI−2f_r"),
        (49.5, 0.6, "3 BPFO = 3 f_vc", "3BPFO"),
        (66.0, 0.5, "4 BPFO = 4 f_vc", "4BPFO"),
        (82.5, 0.45, "5 BPFO = 5 f_vc", "5BPFO"),
        (99.0, 0.4, "6 BPFO = 6 f_vc", "6BPFO"),
        (110.0, 0.3, "5 BPFI + 2 f_r", "5BPFI+2f_r"),
    ];
    for &(f, a, _, _) in &lines {
        spectrum[(f / df).round() as usize].1 = a;
    }
    let peaks = lines
        .iter()
        .map(|&(f, a, full, short)| PeakView {
            freq_hz: f,
            amplitude_um: a,
            label: labelled.then(|| full.to_string()),
            short: labelled.then(|| short.to_string()),
        })
        .collect();
    run.channels[1].envelope = Ok(EnvelopeView {
        band_hz: (2083.3, 2500.0),
        band_method: "kurtogram",
        band_kurtosis: 3.21,
        spectrum,
        peaks,
        diagnosis: Some("points to outer 16.5 Hz".into()),
    });
    run
}

#[test]
fn envelope_labels_sit_over_their_lines_and_never_cover_the_plot_or_each_other() {
    let shorts = [
        "BPFO",
        "BPFI−f_r",
        "f_r",
        "2BPFO",
        "2BPFI−2f_r",
        "3BPFO",
        "4BPFO",
        "5BPFO",
        "6BPFO",
        "5BPFI+2f_r",
    ];
    let freqs = [16.5, 18.0, 4.5, 33.0, 35.0, 49.5, 66.0, 82.5, 99.0, 110.0];
    let mut with = app_with(crowded_envelope_run(true));
    let mut without = app_with(crowded_envelope_run(false));
    press(&mut with, KeyCode::Char('n'));
    press(&mut without, KeyCode::Char('n'));
    for (w, h, at_least) in [(80, 24, 2), (200, 60, 6)] {
        let lines = screen(&with, w, h);
        let bare = screen(&without, w, h);
        let (x0, x1, y0, y1) = envelope_panel(&lines);
        let inside = region(&lines, (x0 + 1, x1 - 1, y0 + 1, y1 - 1));
        let plain = region(&bare, (x0 + 1, x1 - 1, y0 + 1, y1 - 1));
        // Nothing the plot draws is covered by a label.
        for (row, (l, b)) in inside.lines().zip(plain.lines()).enumerate() {
            for (col, (cl, cb)) in l.chars().zip(b.chars()).enumerate() {
                if cb != ' ' {
                    assert_eq!(cl, cb, "({col}, {row}) covered at {w}×{h}:\n{inside}");
                }
            }
        }
        // Every word added is one whole label, over its own line's column, at most
        // once.
        let f_max = 120.0;
        let width = x1 - x0 - 1;
        let column = |f: f64| {
            let dots = 2.0 * width as f64 - 1.0;
            ((f / f_max * dots).round() as usize) / 2
        };
        let mut seen = vec![];
        for (l, b) in inside.lines().zip(plain.lines()) {
            if b.contains("Hz") || b.contains("µm") {
                continue; // a row of axis pieces
            }
            let chars: Vec<char> = l.chars().collect();
            let mut col = 0;
            while col < chars.len() {
                if chars[col] == ' ' || ('\u{2800}'..='\u{28FF}').contains(&chars[col]) {
                    col += 1;
                    continue;
                }
                let end = (col..chars.len())
                    .find(|&i| chars[i] == ' ' || ('\u{2800}'..='\u{28FF}').contains(&chars[i]))
                    .unwrap_or(chars.len());
                let word: String = chars[col..end].iter().collect();
                let i = shorts
                    .iter()
                    .position(|s| *s == word)
                    .unwrap_or_else(|| panic!("`{word}` at {w}×{h}:\n{inside}"));
                assert!(
                    (col..end).contains(&column(freqs[i])),
                    "`{word}` not over its line (column {}) at {w}×{h}:\n{inside}",
                    column(freqs[i])
                );
                assert!(!seen.contains(&word), "`{word}` twice:\n{inside}");
                seen.push(word);
                col = end;
            }
        }
        assert!(
            seen.contains(&"BPFO".to_string()),
            "the strongest named at {w}×{h}:\n{inside}"
        );
        assert!(
            seen.len() >= at_least,
            "{} labels at {w}×{h}:\n{inside}",
            seen.len()
        );
        // The peak list names every line, the short name where the long one does
        // not fit.
        let list = region(&lines, panel(&lines, " Envelope peaks"));
        assert!(list.contains("points to outer 16.5 Hz"), "{list}");
        assert!(list.contains("BPFO"), "{list}");
    }
}

#[test]
fn every_defect_kind_is_on_screen_at_every_size() {
    let kinds = bearing_tui::fields::fields()
        .iter()
        .find(|f| f.key == "defect_kind")
        .and_then(|f| f.options)
        .unwrap();
    assert!(kinds.contains(&"ball"), "{kinds:?}");
    let mut app = app_with(paper_run());
    select(&mut app, "defect_kind");
    for (w, h) in [(80, 24), (120, 40), (200, 60)] {
        let lines = screen(&app, w, h);
        let p = region(&lines, panel(&lines, " Parameters"));
        for kind in kinds {
            assert!(p.contains(kind), "`{kind}` hidden at {w}×{h}:\n{p}");
        }
    }
}

#[test]
fn the_exported_spectra_include_the_accelerations_in_si() {
    use bearing_tui::view::Variable;
    let (mut app, _) = app_at(outer_params(), outer_run());
    let dir = Scratch::new("tui", "export-acc");
    let path = dir.join("run.csv");
    prompt_path(&mut app, 'x', &path);
    let csv = std::fs::read_to_string(dir.join("run-spectrum.csv")).unwrap();
    let mut data = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = data.next().unwrap().split(',').collect();
    assert_eq!(header[5..], ["ddu_m_per_s2", "ddv_m_per_s2"]);
    // The column is the Y'' channel's spectrum (m/s², shown in m/s²).
    let run = outer_run();
    let y2 = &run.channel(Variable::Ay).spectrum;
    for (row, (f, a)) in data.zip(y2).take(200) {
        let cells: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(cells[0], *f);
        assert!(
            (cells[6] - a).abs() <= 1e-12 * a.abs().max(1e-300) * 10.0,
            "{row}"
        );
    }
}

#[test]
fn the_worker_makes_the_shown_envelope_and_the_dashboard_the_others_when_shown() {
    use bearing_core::dynamics::Outcome;
    use bearing_core::signal::envelope::BandChoice;
    use bearing_tui::view::{analyse_run_until, Variable};
    let p = outer_params();
    let Outcome::Completed(run) = analyse_run_until(
        &p,
        &dashboard_spec(&p),
        (Variable::Ay, BandChoice::Auto),
        &|| true,
    )
    .unwrap() else {
        panic!("not interrupted")
    };
    // One envelope analysis per run, not six.
    for v in Variable::ALL {
        assert_eq!(
            run.channel(v).envelope_band.is_some(),
            v == Variable::Ay,
            "{v:?}"
        );
    }
    let (mut app, runs) = app_at(p, run);
    press(&mut app, KeyCode::Char('n'));
    press(&mut app, KeyCode::Char('v'));
    assert_eq!(app.variable(), Variable::X);
    let s = text(&screen(&app, 120, 40));
    assert!(s.contains(" of X · auto: "), "{s}");
    assert!(!s.contains("no envelope spectrum"), "{s}");
    let all = outer_run();
    let x = &all.channel(Variable::X).envelope;
    assert_eq!(&app.run_view().unwrap().channel(Variable::X).envelope, x);
    assert!(runs.try_recv().is_err(), "made from the samples, not rerun");
}
