//! One queue for everything the dashboard reacts to: key presses and resizes from
//! the terminal (read on their own thread) and the workers' reports. The main loop
//! blocks on this queue, so a key or a finished run is handled the moment it
//! arrives rather than at the next tick of a poll timer.

use super::worker::Report;
use crossterm::event::{self as term, KeyEvent, KeyEventKind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::Arc;
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

#[derive(Debug)]
pub enum Event {
    /// A key press and when the input thread read it (for the latency readout).
    Key(KeyEvent, Instant),
    Resize,
    Report(Report),
    /// The input thread failed (the terminal is gone).
    InputError(String),
}

pub struct Events {
    tx: Sender<Event>,
    rx: Receiver<Event>,
    stop: Arc<AtomicBool>,
    input: Option<JoinHandle<()>>,
}

impl Default for Events {
    fn default() -> Self {
        Self::new()
    }
}

impl Events {
    pub fn new() -> Events {
        let (tx, rx) = mpsc::channel();
        Events {
            tx,
            rx,
            stop: Arc::new(AtomicBool::new(false)),
            input: None,
        }
    }

    /// A sender for the workers' reports.
    pub fn report_sink(&self) -> impl Fn(Report) -> bool + Send + Clone + 'static {
        let tx = self.tx.clone();
        move |r| tx.send(Event::Report(r)).is_ok()
    }

    /// A sender into the queue (tests script key presses with it).
    pub fn sender(&self) -> Sender<Event> {
        self.tx.clone()
    }

    /// Start reading the terminal. The thread polls with a short timeout so that
    /// dropping `Events` ends it promptly.
    pub fn start_input(&mut self) -> std::io::Result<()> {
        let tx = self.tx.clone();
        let stop = Arc::clone(&self.stop);
        let handle = thread::Builder::new()
            .name("bearing-tui-input".into())
            .spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let event = match term::poll(Duration::from_millis(50)) {
                        Ok(false) => continue,
                        Ok(true) => match term::read() {
                            Ok(term::Event::Key(k)) if k.kind == KeyEventKind::Press => {
                                Event::Key(k, Instant::now())
                            }
                            Ok(term::Event::Resize(..)) => Event::Resize,
                            Ok(_) => continue,
                            Err(e) => Event::InputError(e.to_string()),
                        },
                        Err(e) => Event::InputError(e.to_string()),
                    };
                    let fatal = matches!(event, Event::InputError(_));
                    if tx.send(event).is_err() || fatal {
                        return;
                    }
                }
            })?;
        self.input = Some(handle);
        Ok(())
    }

    /// The next event, waiting at most `timeout`.
    pub fn next(&self, timeout: Duration) -> Option<Event> {
        match self.rx.recv_timeout(timeout) {
            Ok(e) => Some(e),
            Err(RecvTimeoutError::Timeout) => None,
            // Unreachable while `self.tx` lives; treat as nothing to do.
            Err(RecvTimeoutError::Disconnected) => None,
        }
    }

    /// An event already queued, without waiting.
    pub fn try_next(&self) -> Option<Event> {
        self.rx.try_recv().ok()
    }
}

impl Drop for Events {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.input.take() {
            let _ = h.join();
        }
    }
}
