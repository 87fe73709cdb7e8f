//! Signal processing on sampled records: spectra with their lines named after the
//! model's frequencies ([`spectrum`]), the envelope analysis of a localized defect
//! ([`envelope`]) and the 0-1 test for chaos ([`zero_one`]). Nothing here runs the
//! model.

pub mod band;
pub mod csv_series;
pub mod envelope;
pub mod kurtogram;
pub mod mat;
pub mod spectrum;
pub mod wav;
pub mod zero_one;

pub use read_error::{Input, ReadError};

mod read_error {
    use std::fmt;

    /// An input of a record reader that its caller chose, and that an error may name
    /// ([`ReadError`]): the caller words it (a command-line flag, a Python keyword).
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Input {
        /// The time column's name.
        TimeColumn,
        /// The signal column's name (or a WAV channel, a MAT variable).
        Column,
        /// The sample rate given instead of a time column, Hz.
        SampleRateHz,
        /// The most samples read.
        MaxSamples,
    }

    impl Input {
        /// Every input, in the order of the variants.
        pub const ALL: [Input; 4] = [
            Input::TimeColumn,
            Input::Column,
            Input::SampleRateHz,
            Input::MaxSamples,
        ];

        /// The field's name: `time_column`, `column`, `sample_rate_hz`, `max_samples`.
        pub fn key(self) -> &'static str {
            match self {
                Input::TimeColumn => "time_column",
                Input::Column => "column",
                Input::SampleRateHz => "sample_rate_hz",
                Input::MaxSamples => "max_samples",
            }
        }

        /// A placeholder for this input inside a [`ReadError`]'s text.
        pub(crate) fn mark(self) -> String {
            format!("\u{1}{}\u{2}", self.key())
        }
    }

    /// Why a record could not be read: a sentence that may name the caller's inputs
    /// ([`Input`]). Displayed, it names them by their keys; [`ReadError::naming`]
    /// words them as the caller does.
    #[derive(Debug, Clone, PartialEq, Eq)]
    pub struct ReadError(String);

    impl ReadError {
        /// The text with each input worded by `word`.
        pub fn naming(&self, word: impl Fn(Input) -> String) -> String {
            Input::ALL
                .iter()
                .fold(self.0.clone(), |s, &i| s.replace(&i.mark(), &word(i)))
        }
    }

    impl fmt::Display for ReadError {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str(&self.naming(|i| i.key().to_string()))
        }
    }

    impl std::error::Error for ReadError {}

    impl From<String> for ReadError {
        fn from(s: String) -> Self {
            ReadError(s)
        }
    }

    impl From<&str> for ReadError {
        fn from(s: &str) -> Self {
            ReadError(s.to_string())
        }
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn inputs_are_named_by_key_or_as_the_caller_words_them() {
            let e = ReadError::from(format!(
                "{} and {}: give one of them",
                Input::TimeColumn.mark(),
                Input::SampleRateHz.mark()
            ));
            assert_eq!(
                e.to_string(),
                "time_column and sample_rate_hz: give one of them"
            );
            let worded = e.naming(|i| format!("<{}>", i.key().to_uppercase()));
            assert_eq!(
                worded,
                "<TIME_COLUMN> and <SAMPLE_RATE_HZ>: give one of them"
            );
        }
    }
}
