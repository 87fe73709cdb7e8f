//! WAV records (`bearing envelope --in FILE.wav`), read by the crate `hound`:
//! integer PCM of 8 to 32 bits and 32-bit float, any number of channels. Integer
//! samples are scaled to full scale (`x / 2^(bits - 1)`, so ±1 is full scale),
//! float samples are taken as written; the sample rate is the file's.

use crate::signal::{Input, ReadError};

/// The channels of a WAV file.
#[derive(Debug, Clone, PartialEq)]
pub struct WavRecord {
    /// The sampling rate, Hz.
    pub sample_rate_hz: f64,
    /// `int16`, `int24`, `float32`, ...
    pub format: String,
    /// One vector per channel, in full-scale units.
    pub channels: Vec<Vec<f64>>,
}

/// Read a WAV file's bytes, at most `max_frames` frames (a frame: one sample of
/// every channel).
/// # Errors
///
/// Bytes that are not a WAV file hound can read, or more than `max_frames`
/// frames ([`ReadError`]).
///
pub fn read_wav(bytes: &[u8], max_frames: u64) -> Result<WavRecord, ReadError> {
    let mut r = hound::WavReader::new(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not a readable WAV file: {e}"))?;
    let spec = r.spec();
    let n_ch = usize::from(spec.channels);
    if n_ch == 0 {
        return Err("a WAV file with no channels".into());
    }
    let frames = u64::from(r.duration());
    if frames > max_frames {
        return Err(format!(
            "{frames} frames, more than {} = {max_frames}",
            Input::MaxSamples.mark()
        )
        .into());
    }
    let mut channels = vec![Vec::with_capacity(frames as usize); n_ch];
    let format = match spec.sample_format {
        hound::SampleFormat::Float => {
            if spec.bits_per_sample != 32 {
                return Err(format!(
                    "{}-bit float samples: only 32-bit float is read",
                    spec.bits_per_sample
                )
                .into());
            }
            for (k, s) in r.samples::<f32>().enumerate() {
                let s = s.map_err(|e| format!("sample {k}: {e}"))?;
                channels[k % n_ch].push(f64::from(s));
            }
            "float32".to_string()
        }
        hound::SampleFormat::Int => {
            let scale = 2f64.powi(i32::from(spec.bits_per_sample) - 1);
            for (k, s) in r.samples::<i32>().enumerate() {
                let s = s.map_err(|e| format!("sample {k}: {e}"))?;
                channels[k % n_ch].push(f64::from(s) / scale);
            }
            format!("int{}", spec.bits_per_sample)
        }
    };
    Ok(WavRecord {
        sample_rate_hz: f64::from(spec.sample_rate),
        format,
        channels,
    })
}

/// A WAV file of `x` (interleaved channels, full scale ±1) in `bits`-bit integers or
/// 32-bit float: for tests and examples.
pub fn write_wav(x: &[f64], channels: u16, rate: u32, bits: u16, float: bool) -> Vec<u8> {
    let spec = hound::WavSpec {
        channels,
        sample_rate: rate,
        bits_per_sample: bits,
        sample_format: if float {
            hound::SampleFormat::Float
        } else {
            hound::SampleFormat::Int
        },
    };
    let mut buf = std::io::Cursor::new(vec![]);
    let mut w = hound::WavWriter::new(&mut buf, spec).expect("in memory");
    let full = 2f64.powi(i32::from(bits) - 1);
    for &v in x {
        if float {
            w.write_sample(v as f32).expect("in memory");
        } else {
            w.write_sample((v * full).round().clamp(-full, full - 1.0) as i32)
                .expect("in memory");
        }
    }
    w.finalize().expect("in memory");
    buf.into_inner()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sample_format_reads_to_full_scale() {
        // Integers to within half a step of the format (2^-(bits-1) / 2), float
        // to f32's rounding (6e-8 relative).
        let x = [0.5, -0.25, 0.125, -0.999, 0.0, 0.3];
        for (bits, float) in [
            (8, false),
            (16, false),
            (24, false),
            (32, false),
            (32, true),
        ] {
            let r = read_wav(&write_wav(&x, 2, 12000, bits, float), 100).unwrap();
            assert_eq!(r.sample_rate_hz, 12000.0);
            assert_eq!(r.channels.len(), 2);
            let tol = if float {
                1e-7
            } else {
                0.5 / 2f64.powi(i32::from(bits) - 1) + 1e-12
            };
            let interleaved: Vec<f64> = (0..3)
                .flat_map(|k| [r.channels[0][k], r.channels[1][k]])
                .collect();
            for (a, b) in interleaved.iter().zip(&x) {
                assert!((a - b).abs() <= tol, "{bits} {float}: {a} vs {b}");
            }
            assert!(r.format.ends_with(&bits.to_string()), "{}", r.format);
        }
    }

    #[test]
    fn caps_and_garbage_are_refused() {
        let b = write_wav(&[0.1; 10], 1, 8000, 16, false);
        let e = read_wav(&b, 9).unwrap_err();
        assert!(e.to_string().contains("max_samples = 9"), "{e}");
        assert!(read_wav(&b, 10).is_ok());
        assert!(read_wav(b"t,x\n0,1\n", 10)
            .unwrap_err()
            .to_string()
            .contains("WAV"));
    }
}
