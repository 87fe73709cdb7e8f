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
//! use bearing_paper::figures::spec::SPECS_TOML;
//! assert!(SPECS_TOML.contains("fig04"));
//! ```

pub mod calibrate;
pub mod claims;
pub mod figures;
