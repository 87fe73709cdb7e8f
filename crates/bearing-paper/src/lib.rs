//! bearing-paper: the paper as something that can be checked.
//!
//! - [`claims`]: the paper's claims (`paper/claims.toml`) as checks, each measured
//!   on runs of the model and judged;
//! - [`calibrate`]: a search for the parameter set that passes most of them;
//! - [`figures`]: every figure of the paper (and ours beyond it) drawn as SVG, with
//!   its CSV and provenance beside it.
//!
//! Built on `bearing-core` (the model and its analysis) and `bearing-campaign`
//! (outputs, shards, reports).
//!
//! ```
//! use bearing_paper::figures::figures;
//! let fig04 = figures().iter().find(|f| f.id == "fig04").expect("fig04 is drawn");
//! assert_eq!(fig04.paper, "Fig. 4");
//! ```

#![warn(missing_docs, clippy::missing_errors_doc)]

pub mod calibrate;
pub mod claims;
pub mod figures;

/// How much work a claims evaluation or a figure gets: `quick` for tests and the
/// calibration search (seconds for the whole set of figures), `paper` for the
/// committed reproduction report and figures (the fidelity the paper's text states).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    /// Little work: for tests and searches.
    Quick,
    /// The paper's fidelity: for what is committed.
    #[default]
    Paper,
}

bearing_core::named_enum!(Profile, "profile", { Quick => "quick", Paper => "paper" });
