//! The command line's words for the libraries' fields. The libraries' errors name
//! the fields of a spec (`budget`, `x_from`, `shard`); here each field becomes the
//! flag that sets it (`--budget`, `--x-from`, `--shard`), so that a message says
//! what to type. A spec from `figures/specs.toml` is rendered by the libraries
//! themselves and names its fields.

use bearing_campaign::limits::LimitError;
use bearing_campaign::map::MapError;
use bearing_campaign::shard::{Shard, ShardError};
use bearing_core::config::ParamError;
use bearing_core::dynamics::sweep::{SpecError, SweepError};
use bearing_core::naming::Naming;
use bearing_paper::calibrate::{space::SpaceError, CalibrateError};
use bearing_paper::claims::ClaimsError;
use std::error::Error;

/// Fields whose flag is not the field's name with `-` for `_`.
const FLAG_OF_FIELD: &[(&str, &str)] = &[];

/// The flag that sets `field`: `--x-from` for `x_from`.
pub fn flag(field: &str) -> String {
    match FLAG_OF_FIELD.iter().find(|(f, _)| *f == field) {
        Some((_, flag)) => (*flag).to_string(),
        None => format!("--{}", field.replace('_', "-")),
    }
}

/// The command line's naming: fields are flags, overrides `--set`.
#[derive(Debug, Clone, Copy)]
pub struct Flags;

impl Naming for Flags {
    fn field(&self, field: &str) -> String {
        flag(field)
    }

    fn setting(&self, field: &str, value: &str) -> String {
        format!("{} {value}", flag(field))
    }

    /// Flags stand side by side, as typed: `--x-from 50 --x-to 100`.
    fn between_settings(&self) -> &'static str {
        " "
    }

    fn assignment(&self, text: &str) -> String {
        format!("--set {text}")
    }
}

/// The message of one error (not its sources) in the command line's words: the
/// library's errors that name fields, rendered through [`Flags`]; any other by its
/// `Display`.
pub fn message(e: &(dyn Error + 'static)) -> String {
    macro_rules! rendered {
        ($($t:ty),*) => {
            $(if let Some(e) = e.downcast_ref::<$t>() {
                return e.render(&Flags);
            })*
        };
    }
    rendered!(
        ParamError,
        SpecError,
        SweepError,
        MapError,
        ShardError,
        LimitError,
        ClaimsError,
        SpaceError,
        CalibrateError
    );
    e.to_string()
}

/// The error and its causes on one line, `: ` between them (as anyhow's `{:#}`),
/// each in the command line's words.
pub fn chain(e: &(dyn Error + 'static)) -> String {
    let mut text = message(e);
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&message(s));
        source = s.source();
    }
    text
}

/// `--shard I/N`, its errors naming the flag.
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    text.parse::<Shard>().map_err(|e| e.render(&Flags))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_become_flags() {
        assert_eq!(flag("x_from"), "--x-from");
        assert_eq!(flag("sample_rate_hz"), "--sample-rate-hz");
        assert_eq!(
            Flags.settings(&[("from", "1"), ("direction", "down")]),
            "--from 1 --direction down"
        );
        let e = CalibrateError::Budget;
        assert_eq!(e.to_string(), "budget = 0: need at least one evaluation");
        assert_eq!(message(&e), "--budget = 0: need at least one evaluation");
    }
}
