//! Signal processing on sampled records: spectra with their lines named after the
//! model's frequencies ([`spectrum`]), the envelope analysis of a localized defect
//! ([`envelope`]) and the 0-1 test for chaos ([`zero_one`]). Nothing here runs the
//! model.

pub mod csv_series;
pub mod envelope;
pub mod kurtogram;
pub mod mat;
pub mod spectrum;
pub mod wav;
pub mod zero_one;
