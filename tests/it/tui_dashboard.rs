//! What a new user expects of the dashboard (issue 13 items 8-13, issue 12 item 5),
//! each drawn into ratatui's `TestBackend` or driven through the key map, so that
//! each check fails if the feature goes: the Poincaré panel's ranges and forcing
//! points, typing that replaces the pre-filled value, labels that never collide or
//! run off the panel, a fresh f_r while paused, save and export (absolute paths,
//! overwrite prompt, missing directories, four CSVs with the parameters), the dB
//! and frequency-range keys, the equal-aspect orbit with its clearance circle, the
//! strip's legend and range, the plotted variable, Shift-Tab in the help, and the
//! envelope-spectrum panel.

use bearing_core::config::Params;
use bearing_core::dynamics::classify::Regime;
use bearing_tui::app::{App, Mode};
use bearing_tui::view::{analyse_run, Channel, PeakView, RunView};
use bearing_tui::worker::{dashboard_spec, Report, StripValue, Workers};
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::backend::TestBackend;
use ratatui::Terminal;
use std::path::{Path, PathBuf};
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

fn screen(app: &App, w: u16, h: u16) -> Vec<String> {
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    terminal.draw(|f| f.render_widget(app, f.area())).unwrap();
    let buf = terminal.backend().buffer().clone();
    (0..h)
        .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect())
        .collect()
}

fn text(lines: &[String]) -> String {
    lines.join("\n")
}

fn press(app: &mut App, code: KeyCode) {
    app.on_key(KeyEvent::new(code, KeyModifiers::NONE));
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
    let dir = temp_dir("msg");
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
    std::fs::remove_dir_all(dir).unwrap();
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

fn temp_dir(what: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bd-tui-{what}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn prompt_path(app: &mut App, key: char, path: &Path) {
    press(app, KeyCode::Char(key));
    type_text(app, &path.display().to_string());
    press(app, KeyCode::Enter);
}

#[test]
fn save_names_the_absolute_path_and_asks_before_overwriting() {
    let mut app = app_with(paper_run());
    let dir = temp_dir("overwrite");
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
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_missing_directory_is_refused_not_made() {
    let mut app = app_with(paper_run());
    let dir = temp_dir("missing");
    let path = dir.join("no/such/dir/run.csv");
    prompt_path(&mut app, 'x', &path);
    let Mode::Input(input) = app.mode() else {
        panic!("the prompt stays open: {:?}", app.mode())
    };
    let e = input.error.clone().unwrap();
    assert!(e.contains("does not exist"), "{e}");
    assert!(!dir.join("no").exists());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn export_writes_run_spectrum_poincare_and_strip_with_the_parameters() {
    let mut app = app_with(paper_run());
    let dir = temp_dir("export");
    let path = dir.join("run.csv");
    prompt_path(&mut app, 'x', &path);
    assert_eq!(app.mode(), &Mode::Normal);
    let run = std::fs::read_to_string(&path).unwrap();
    assert!(run.starts_with("t_s,u_m,v_m,du_m_per_s,dv_m_per_s,ddu_m_per_s2,ddv_m_per_s2\n"));
    for (name, columns, rows) in [
        (
            "run-spectrum.csv",
            "f_hz,u_m,v_m,du_m_per_s,dv_m_per_s",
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
    std::fs::remove_dir_all(dir).unwrap();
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
    press(&mut app, KeyCode::Char('v'));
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
    let p = region(&lines, panel(&lines, " Envelope spectrum"));
    let run = paper_run();
    match &run.channel(app.plot_options().variable).envelope {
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
