//! What `bearing plot` draws and why it may refuse a file: the file kinds and
//! [`PlotError`], apart from the reading and drawing of [`super::user`] so that the
//! crate's error type ([`super::error::FigureError`]) can hold them.

use std::fmt;

/// What `bearing plot` draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A bifurcation sweep (`bearing sweep`).
    Sweep,
    /// A regime map (`bearing map`).
    Map,
    /// One operating point (`bearing simulate`).
    Run,
    /// An envelope spectrum (`bearing envelope`).
    Envelope,
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Kind::Sweep => "sweep (bifurcation diagram)",
            Kind::Map => "map (regime map)",
            Kind::Run => "simulate run (time history, orbit, spectrum, Poincaré section)",
            Kind::Envelope => "envelope spectrum",
        })
    }
}

/// What the files `bearing plot` was given could not be drawn: bad input (the
/// command line's exit code 2), whichever variant.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The file is none of the kinds.
    #[error("{file}: {found}; expected {EXPECTED}")]
    Unknown {
        /// The file given.
        file: String,
        /// What its first line or keys are instead, for the message.
        found: String,
    },
    /// A file the kind needs is not there.
    #[error("{file} is a {kind}, drawn with {needs}; looked for {looked} beside it")]
    Missing {
        /// The file given.
        file: String,
        /// The kind it was recognised as.
        kind: Kind,
        /// What draws it, for the message.
        needs: &'static str,
        /// The file looked for.
        looked: String,
        /// What the caller can do about it (the caller words it).
        remedy: Remedy,
    },
    /// A file of the right kind whose content is not as its writer writes it.
    #[error("{file}: {why}")]
    Bad {
        /// The file given.
        file: String,
        /// What is wrong with it.
        why: String,
    },
}

/// What can be done about a file [`PlotError::Missing`] did not find.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Remedy {
    /// Draw the data file itself, naming the given file as its summary or table.
    DrawTheData,
    /// Write the JSON summary with the run, or name where it is.
    WriteOrNameTheSummary,
    /// Draw the sweep's samples file, naming the given file as its class table.
    DrawTheSamples,
}

/// What [`PlotError::Unknown`] says the command draws.
pub const EXPECTED: &str = "one of the files bearing writes: a sweep's samples (header \
    KEY,direction,sample,y_m) or its class table (KEY,direction,class,...), a map \
    (X,Y,class,period,...), a simulated run (t_s,u_m,v_m,du_m_per_s,dv_m_per_s,...), an \
    envelope spectrum (freq_hz,envelope_amplitude_...), or the JSON summary or record \
    written beside one of them";
