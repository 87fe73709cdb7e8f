//! The one way the command line shows progress: an indicatif bar (or spinner) on a
//! terminal's stderr, nothing when stderr is not a terminal (piped, under test).
//! The libraries only report progress through callbacks and observers; this module
//! draws it: one bar per long command, and for `bearing figures` one per running
//! figure under a total.

use bearing_paper::figures::{self, Observer};
use std::collections::HashMap;
use std::io::IsTerminal;
use std::sync::Mutex;

/// The bars' look, one template and one set of characters for every command.
fn style(template: &str) -> indicatif::ProgressStyle {
    indicatif::ProgressStyle::with_template(template)
        .expect("valid template")
        .progress_chars("=> ")
}

/// A progress indicator on a terminal; nothing when stderr is not one.
pub struct Progress(Option<indicatif::ProgressBar>);

impl Progress {
    /// A bar of `total` units named `unit`, labelled `what`, with its elapsed time
    /// and estimate; the message can be replaced while it runs ([`Progress::say`]).
    pub fn bar(total: u64, what: &str, unit: &str) -> Progress {
        if !std::io::stderr().is_terminal() {
            return Progress(None);
        }
        let bar = indicatif::ProgressBar::new(total);
        bar.set_style(style(&format!(
            "{{msg}} [{{bar:40}}] {{pos}}/{{len}} {unit}, {{elapsed}} elapsed, eta {{eta}}"
        )));
        bar.set_message(what.to_string());
        Progress(Some(bar))
    }

    /// An indeterminate spinner with a message, for work without a count.
    pub fn spinner(what: &str) -> Progress {
        if !std::io::stderr().is_terminal() {
            return Progress(None);
        }
        let bar = indicatif::ProgressBar::new_spinner();
        bar.set_message(what.to_string());
        bar.enable_steady_tick(std::time::Duration::from_millis(120));
        Progress(Some(bar))
    }

    /// Units done so far.
    pub fn set(&self, pos: u64) {
        if let Some(b) = &self.0 {
            b.set_position(pos);
        }
    }

    /// Replace the bar's label (the calibration's best score so far).
    pub fn say(&self, message: String) {
        if let Some(b) = &self.0 {
            b.set_message(message);
        }
    }

    /// Remove the bar from the terminal.
    pub fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}

/// `bearing figures`: a bar per running figure and one for the total, on a terminal.
pub struct FigureBars {
    multi: Option<(indicatif::MultiProgress, indicatif::ProgressBar)>,
    running: Mutex<HashMap<&'static str, indicatif::ProgressBar>>,
}

impl FigureBars {
    /// Bars for the figures `options` selects (the count only; nothing is drawn
    /// until a figure starts).
    pub fn new(options: &figures::Options) -> FigureBars {
        let n = figures::select(&options.only).map_or(0, |f| f.len());
        let multi = std::io::stderr().is_terminal().then(|| {
            let m = indicatif::MultiProgress::new();
            let total = m.add(indicatif::ProgressBar::new(n as u64));
            total.set_style(style("figures [{bar:30}] {pos}/{len} {elapsed_precise}"));
            (m, total)
        });
        FigureBars {
            multi,
            running: Mutex::new(HashMap::new()),
        }
    }
}

impl Observer for FigureBars {
    fn started(&self, id: &'static str) {
        let Some((m, _)) = &self.multi else { return };
        let bar = m.add(indicatif::ProgressBar::new(1));
        bar.set_style(style("  {msg:6} [{bar:30}] {pos}/{len}"));
        bar.set_message(id.to_string());
        if let Ok(mut r) = self.running.lock() {
            r.insert(id, bar);
        }
    }

    fn progress(&self, id: &'static str, done: usize, total: usize) {
        if let Some(b) = self.running.lock().ok().and_then(|r| r.get(id).cloned()) {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    }

    fn finished(&self, id: &'static str) {
        let Some((m, total)) = &self.multi else {
            return;
        };
        if let Some(b) = self.running.lock().ok().and_then(|mut r| r.remove(id)) {
            b.finish_and_clear();
            m.remove(&b);
        }
        total.inc(1);
        if total.position() == total.length().unwrap_or(0) {
            total.finish_and_clear();
        }
    }
}
