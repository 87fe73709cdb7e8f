//! The dashboard's responsiveness, measured (`cargo bench -p bearing-bench --bench tui_latency`): key →
//! state update → frame drawn (into `TestBackend`), and key → the new run's report
//! back from the real worker thread, with the strip worker busy at the same time as
//! it is on a fresh start. The budgets are the issue's: 50 ms to redraw, 200 ms for
//! the new orbit and spectrum; the bench prints each number beside its budget (a
//! benchmark, not a timed test, so a loaded machine cannot fail the suite).

use bearing_core::config::Params;
use bearing_tui::app::App;
use bearing_tui::worker::{Report, Workers};
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::backend::TestBackend;
use ratatui::Terminal;
use std::sync::mpsc;
use std::time::{Duration, Instant};

fn key(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

/// Median and maximum, ms.
fn summary(mut d: Vec<Duration>) -> (f64, f64) {
    d.sort();
    let ms = |x: Duration| x.as_secs_f64() * 1e3;
    (ms(d[d.len() / 2]), ms(*d.last().unwrap()))
}

/// A real worker pair; reports arrive on the returned receiver.
fn live_app(params: Params) -> (App, mpsc::Receiver<Report>) {
    let (tx, rx) = mpsc::channel();
    let workers = Workers::spawn(move |r| tx.send(r).is_ok()).unwrap();
    (App::new(params, None, workers), rx)
}

/// Feed reports into `app` until the run of its current generation is in.
fn wait_for_run(app: &mut App, rx: &mpsc::Receiver<Report>) -> Duration {
    let start = Instant::now();
    loop {
        let r = rx
            .recv_timeout(Duration::from_secs(10))
            .expect("the worker answers");
        app.on_report(r);
        if app.up_to_date() {
            assert!(app.run_error().is_none(), "{:?}", app.run_error());
            return start.elapsed();
        }
    }
}

fn key_to_frame() {
    let (mut app, rx) = live_app(Params::paper());
    wait_for_run(&mut app, &rx);
    for (w, h) in [(80u16, 24u16), (200, 60)] {
        let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
        let mut times = vec![];
        for i in 0..40 {
            let at = Instant::now();
            app.on_key_at(
                key(if i % 2 == 0 {
                    KeyCode::Right
                } else {
                    KeyCode::Left
                }),
                at,
            );
            terminal.draw(|f| f.render_widget(&app, f.area())).unwrap();
            times.push(at.elapsed());
        }
        let (med, max) = summary(times);
        println!(
            "key → state → frame at {w}×{h}: median {med:.2} ms, max {max:.2} ms (budget 50 ms: {})",
            verdict(max, 50.0)
        );
    }
}

fn key_to_new_run() {
    // The paper's three regimes (Fig. 5: periodic, quasi-periodic, chaotic) and its
    // pure-VC case; each measured while the strip worker computes.
    for rpm in ["280", "900", "1980", "4980", "20000"] {
        let (mut app, rx) = live_app(Params::paper().set("speed_rpm", rpm).unwrap());
        wait_for_run(&mut app, &rx);
        let mut times = vec![];
        let mut compute = vec![];
        for i in 0..6 {
            let at = Instant::now();
            app.on_key_at(
                key(if i % 2 == 0 {
                    KeyCode::Right
                } else {
                    KeyCode::Left
                }),
                at,
            );
            wait_for_run(&mut app, &rx);
            times.push(at.elapsed());
            compute.push(app.run_view().unwrap().compute);
        }
        let (med, max) = summary(times);
        let (cmed, _) = summary(compute);
        println!(
            "{rpm} rpm: key → new run on the UI thread: median {med:.1} ms, max {max:.1} ms \
             (analysis {cmed:.1} ms; budget 200 ms: {})",
            verdict(max, 200.0)
        );
    }
}

fn burst_of_keys() {
    // Ten presses in a row: the worker skips the stale jobs, so the last one's run
    // still arrives within the budget of a single run.
    let (mut app, rx) = live_app(Params::paper());
    wait_for_run(&mut app, &rx);
    let at = Instant::now();
    for _ in 0..10 {
        app.on_key_at(key(KeyCode::Right), at);
    }
    let waited = wait_for_run(&mut app, &rx);
    assert_eq!(app.run_view().unwrap().speed_rpm, 380.0);
    println!("10 keys → last run: {:.1} ms", waited.as_secs_f64() * 1e3);
}

fn verdict(max_ms: f64, budget_ms: f64) -> &'static str {
    if max_ms <= budget_ms {
        "met"
    } else {
        "MISSED"
    }
}

fn main() {
    key_to_frame();
    key_to_new_run();
    burst_of_keys();
}
