//! The whole loop — draw, wait for events, dispatch — on a `TestBackend`, driven by
//! scripted key presses through the same queue the terminal thread feeds, against
//! the real workers: change the speed, toggle the model, quit.

use bearing_core::config::{ContactModel, Params};
use bearing_tui::app::App;
use bearing_tui::event::{Event, Events};
use bearing_tui::worker::Workers;
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::backend::TestBackend;
use ratatui::Terminal;
use std::thread;
use std::time::{Duration, Instant};

#[test]
fn scripted_session_changes_speed_and_model_then_quits() {
    let events = Events::new();
    let workers = Workers::spawn(events.report_sink()).unwrap();
    let mut app = App::new(Params::paper(), None, workers);
    let tx = events.sender();
    let script = thread::spawn(move || {
        let key = |c| Event::Key(KeyEvent::new(c, KeyModifiers::NONE), Instant::now());
        for code in [KeyCode::Right, KeyCode::Right, KeyCode::Char('m')] {
            tx.send(key(code)).unwrap();
            thread::sleep(Duration::from_millis(20));
        }
        // Leave the worker time to deliver the run of the last change.
        thread::sleep(Duration::from_millis(400));
        tx.send(key(KeyCode::Char('q'))).unwrap();
    });
    let mut terminal = Terminal::new(TestBackend::new(80, 24)).unwrap();
    bearing_tui::event_loop(&mut app, &mut terminal, &events).unwrap();
    script.join().unwrap();

    assert!(app.should_quit());
    assert_eq!(app.params().operating.speed_rpm, 300.0);
    assert_eq!(app.params().operating.model, ContactModel::Traditional);
    // On a loaded machine the last run may still be on its way when `q` arrives:
    // take the queued reports until it is in (the worker must answer, not in time).
    while !app.up_to_date() {
        match events.next(Duration::from_secs(30)) {
            Some(Event::Report(r)) => app.on_report(r),
            Some(_) => {}
            None => panic!("the worker never delivered the last run"),
        }
    }
    let run = app.run_view().unwrap();
    assert_eq!(run.speed_rpm, 300.0);
    // measured (its budget is checked in crates/bearing-bench/benches/tui_latency.rs, not here)
    assert!(app.timing().key_to_draw.is_some());
    let screen: String = terminal
        .backend()
        .buffer()
        .content()
        .iter()
        .map(ratatui::buffer::Cell::symbol)
        .collect();
    assert!(screen.contains("traditional · 300 rpm"), "{screen}");
}
