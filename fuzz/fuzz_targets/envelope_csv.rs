//! Fuzz the CSV reader of `bearing envelope --in` and the analysis it feeds.
//!
//! Input: any bytes as text (invalid UTF-8 replaced), parsed by
//! `csv_series::read_series` with a row cap of 4096 and the default columns. When a
//! series comes out, it is analysed with the paper's bearing at 3000 rpm (the
//! automatic band, then a band from the input's first bytes). Checked:
//! - nothing panics;
//! - an accepted series has finite samples within ±MAX_ABS_SAMPLE, at most 4096 of
//!   them, and a finite positive rate;
//! - an analysis that succeeds has finite spectrum amplitudes, finite scores, and a
//!   diagnosis that names a kind only with a margin of at least its thresholds'
//!   margin_db, at or above its alarm.

#![no_main]

use bearing_core::signal::csv_series::read_series;
use bearing_core::signal::envelope::{analyse, Band, MAX_ABS_SAMPLE};
use bearing_core::model::CharacteristicFrequencies;
use libfuzzer_sys::fuzz_target;

const MAX_ROWS: u64 = 4096;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Ok(s) = read_series(&text, MAX_ROWS, None, None) else {
        return;
    };
    assert!(s.samples.len() as u64 <= MAX_ROWS);
    assert!(s.samples.iter().all(|x| x.abs() <= MAX_ABS_SAMPLE));
    assert!(s.sample_rate_hz.is_finite() && s.sample_rate_hz > 0.0);
    let freqs = CharacteristicFrequencies::new(50.0, 8, 0.125);
    let lo = f64::from(data.first().copied().unwrap_or(0)) * 100.0;
    let band = Band::new(lo, lo + 50.0 + f64::from(data.get(1).copied().unwrap_or(0)) * 100.0).ok();
    for b in [None, band] {
        let Ok(a) = analyse(&s.samples, s.sample_rate_hz, &freqs, b) else {
            continue;
        };
        assert!(a.spectrum.amp.iter().all(|x| x.is_finite()));
        if let Some(d) = &a.diagnosis {
            assert!(d.families.iter().all(|f| !f.score_db().is_nan()));
            if d.points_to().is_some() {
                assert!(d.margin_db >= d.thresholds.margin_db);
                assert!(d.families.iter().any(|f| f.score_db() >= d.alarm_db()));
            }
        }
    }
});
