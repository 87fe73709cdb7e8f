//! Progress bars for `bearing figures`: one per running figure and a total, on a
//! terminal's stderr only (nothing when piped or under test).

use std::io::IsTerminal;
use std::sync::Mutex;

/// Progress bars on a terminal (stderr), nothing otherwise.
pub struct Bars {
    multi: Option<(indicatif::MultiProgress, indicatif::ProgressBar)>,
    lock: Mutex<()>,
}

impl Bars {
    pub fn new(n: usize) -> Bars {
        let multi = std::io::stderr().is_terminal().then(|| {
            let m = indicatif::MultiProgress::new();
            let total = m.add(indicatif::ProgressBar::new(n as u64));
            total.set_style(
                indicatif::ProgressStyle::with_template(
                    "figures [{bar:30}] {pos}/{len} {elapsed_precise}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            (m, total)
        });
        Bars {
            multi,
            lock: Mutex::new(()),
        }
    }

    pub fn start(&self, id: &str) -> Option<indicatif::ProgressBar> {
        let (m, _) = self.multi.as_ref()?;
        let _g = self.lock.lock().ok();
        let bar = m.add(indicatif::ProgressBar::new(1));
        bar.set_style(
            indicatif::ProgressStyle::with_template("  {msg:6} [{bar:30}] {pos}/{len}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        bar.set_message(id.to_string());
        Some(bar)
    }

    pub fn set(&self, bar: &Option<indicatif::ProgressBar>, done: usize, total: usize) {
        if let Some(b) = bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    }

    pub fn finish(&self, bar: Option<indicatif::ProgressBar>, _id: &str) {
        if let (Some((m, total)), Some(b)) = (&self.multi, bar) {
            let _g = self.lock.lock().ok();
            b.finish_and_clear();
            m.remove(&b);
            total.inc(1);
        }
    }

    pub fn done(&self) {
        if let Some((_, total)) = &self.multi {
            total.finish_and_clear();
        }
    }
}
