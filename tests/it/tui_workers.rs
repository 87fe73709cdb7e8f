//! The dashboard's workers, functionally: a burst of key presses is answered by the
//! run of the last one (stale jobs are skipped). Its latency is measured in
//! `crates/bearing-bench/benches/tui_latency.rs`.

use bearing_core::config::Params;
use bearing_tui::app::App;
use bearing_tui::worker::{Report, Workers};
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use std::sync::mpsc;
use std::time::{Duration, Instant};

fn live_app(params: Params) -> (App, mpsc::Receiver<Report>) {
    let (tx, rx) = mpsc::channel();
    let workers = Workers::spawn(move |r| tx.send(r).is_ok()).unwrap();
    (App::new(params, None, workers), rx)
}

/// Feed reports into `app` until the run of its current generation is in; count
/// the runs that arrived.
fn wait_for_run(app: &mut App, rx: &mpsc::Receiver<Report>) {
    loop {
        let r = rx
            .recv_timeout(Duration::from_secs(30))
            .expect("the worker answers");
        app.on_report(r);
        if app.up_to_date() {
            assert!(app.run_error().is_none(), "{:?}", app.run_error());
            return;
        }
    }
}

#[test]
fn burst_of_keys_is_answered_by_the_last_run() {
    let (mut app, rx) = live_app(Params::paper());
    wait_for_run(&mut app, &rx);
    let at = Instant::now();
    for _ in 0..10 {
        app.on_key_at(KeyEvent::new(KeyCode::Right, KeyModifiers::NONE), at);
    }
    wait_for_run(&mut app, &rx);
    // ten steps of 10 rpm from the paper's 280 rpm
    assert_eq!(app.run_view().unwrap().speed_rpm, 380.0);
}
