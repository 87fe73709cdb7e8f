//! bearing-dynamics: a rotor on a ball bearing with clearance, after "Dynamic
//! analysis of rolling ball bearing-rotor based on a new improved model" (SN Applied
//! Sciences (2022) 4:173).
//!
//! The paper's parameter set at 1200 rpm, one run: its strongest spectral line (the
//! varying-compliance frequency f_vc = 3.5 f_r = 70 Hz) and the kind of response.
//!
//! ```
//! use bearing_dynamics::analysis::steady::{analyse, SteadySpec};
//! use bearing_dynamics::config::Params;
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
//! Layers, each calling only the ones above it:
//! - [`config`]: parameter files and their validation;
//! - [`model`]: the equations of motion (traditional and improved contact);
//! - [`solver`]: Dormand-Prince 5(4) with dense output, RK4;
//! - [`analysis`]: runs, spectra, Poincaré sections, sweeps, regime classification;
//! - `figures` and `tui`: the paper's figures and the dashboard, both on `analysis`;
//! - [`claims`]: the paper's claims as checks, and [`calibrate`]: a search for the
//!   parameter set that reproduces most of them.
//! - [`io`] and [`signal`]: every output written whole or not at all, also when a
//!   signal ends the run.
//!
//! [`error`] says which errors are bad input and which are failures (the exit codes
//! of the `bearing` binary).

pub mod analysis;
pub mod calibrate;
pub mod claims;
pub mod config;
pub mod error;
pub mod figures;
pub mod io;
pub mod model;
pub mod provenance;
pub mod signal;
pub mod solver;
pub mod tui;
