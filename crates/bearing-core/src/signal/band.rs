//! A pass band: what the envelope analysis ([`super::envelope`]) demodulates and the
//! kurtogram ([`super::kurtogram`]) chooses.

/// A pass band, Hz; [`Band::new`] checks `0 <= lo < hi`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Band {
    /// The lower edge, Hz.
    pub lo_hz: f64,
    /// The upper edge, Hz.
    pub hi_hz: f64,
}

/// Two frequencies that make no band.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("envelope band {lo_hz} - {hi_hz} Hz is not a band: allowed 0 ≤ lo < hi")]
pub struct BadBand {
    /// The lower frequency given, Hz.
    pub lo_hz: f64,
    /// The upper frequency given, Hz.
    pub hi_hz: f64,
}

impl Band {
    /// The band from `lo_hz` to `hi_hz`.
    ///
    /// # Errors
    /// [`BadBand`] unless both are finite and `0 <= lo_hz < hi_hz`.
    pub fn new(lo_hz: f64, hi_hz: f64) -> Result<Band, BadBand> {
        if !(lo_hz.is_finite() && hi_hz.is_finite() && lo_hz >= 0.0 && lo_hz < hi_hz) {
            return Err(BadBand { lo_hz, hi_hz });
        }
        Ok(Band { lo_hz, hi_hz })
    }

    /// `hi_hz - lo_hz`, Hz.
    pub fn width(&self) -> f64 {
        self.hi_hz - self.lo_hz
    }
}
