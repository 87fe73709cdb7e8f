//! bearing-dynamics: a rotor on a ball bearing with clearance, after "Dynamic
//! analysis of rolling ball bearing-rotor based on a new improved model" (SN Applied
//! Sciences (2022) 4:173).
//!
//! Layers, each calling only the ones above it:
//! - [`config`]: parameter files and their validation;
//! - [`model`]: the equations of motion (traditional and improved contact);
//! - [`solver`]: Dormand-Prince 5(4) with dense output, RK4;
//! - [`analysis`]: runs, spectra, Poincaré sections, sweeps, regime classification;
//! - `figures` and `tui`: the paper's figures and the dashboard, both on `analysis`;
//! - [`claims`]: the paper's claims as checks, and [`calibrate`]: a search for the
//!   parameter set that reproduces most of them.

pub mod analysis;
pub mod calibrate;
pub mod claims;
pub mod config;
pub mod figures;
pub mod io;
pub mod model;
pub mod provenance;
pub mod solver;
pub mod tui;
