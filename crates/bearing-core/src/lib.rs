//! bearing-core: a rotor on a ball bearing with clearance, after "Dynamic analysis
//! of rolling ball bearing-rotor based on a new improved model" (SN Applied Sciences
//! (2022) 4:173): its parameters, its equations of motion, their solver, and the
//! analysis of the motion they give.
//!
//! The paper's parameter set at 1200 rpm, one run: its strongest spectral line (the
//! varying-compliance frequency f_vc = 3.5 f_r = 70 Hz) and the kind of response.
//!
//! ```
//! use bearing_core::dynamics::steady::{analyse, SteadySpec};
//! use bearing_core::config::Params;
//!
//! let params = Params::paper().set("speed_rpm", "1200")?;
//! // 0.2 s dropped, 0.2 s of steady state sampled, 100 VC periods for the section.
//! let spec = SteadySpec { transient_s: 0.2, duration_s: 0.2, ..SteadySpec::default() };
//! let run = analyse(&params, &spec)?;
//! let line = run.dominant().expect("a turning rotor has spectral lines");
//! let name = line.label.map(|l| l.to_string()).unwrap_or_default();
//! println!("{:.1} Hz ({name}), {}", line.freq_hz, run.obs.regime);
//! assert_eq!(name, "f_vc");
//! assert_eq!(run.obs.regime.to_string(), "period-1");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Layers, each using only those listed before it:
//! - [`config`]: parameter files, the parameter table and their validation;
//! - [`solver`]: Dormand-Prince 5(4) with dense output, RK4, and the [`solver::System`]
//!   trait a model implements to be integrated;
//! - [`model`]: the equations of motion (traditional and improved contact, localized
//!   defects), a [`solver::System`];
//! - [`signal`]: signal processing on sampled records (spectra and their labelled
//!   lines, the envelope analysis, the 0-1 test for chaos), which knows no model;
//! - [`dynamics`]: runs of the model and what is measured on them (Poincaré
//!   sections, Lyapunov exponents, the classification of a response, sweeps and
//!   their warm-started chains).
//!
//! This crate returns typed results and typed errors only: what a flag was called,
//! how a process exits and how a result is written are its callers' business
//! (`bearing-campaign`, `bearing-paper` and the `bearing` binary).

#![warn(missing_docs, clippy::missing_errors_doc)]

pub mod config;
pub mod dynamics;
pub mod model;
pub mod naming;
pub mod signal;
pub mod solver;
