//! The measuring instrument: runs of the model, spectra, Poincaré sections,
//! parameter sweeps and the classification of each response.

pub mod classify;
pub mod compare;
pub mod lyapunov;
pub mod poincare;
pub mod run;
pub mod spectrum;
pub mod steady;
pub mod sweep;
#[cfg(test)]
mod test_systems;
pub mod zero_one;
