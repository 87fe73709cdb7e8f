//! Named parameter sets beside the paper's: `paper/sets/NAME.toml`, compiled in.
//!
//! The calibration (`paper/CALIBRATION.md`) found no single set that reproduces
//! every figure group of the paper; the sets that reproduce a group each are
//! committed here, and a figure's entry in `figures/specs.toml` names the set it is
//! drawn with (`params = "NAME"`; without it, the paper's set `paper/params.toml`).
//! Each file is a complete parameter file whose comments say where it came from.
//! Adding a set is one file and one line of [`SETS`].

use super::{ParamError, Params};

/// `(name, file text)` of every named set.
pub const SETS: &[(&str, &str)] = &[];

/// The names of the sets, in [`SETS`] order.
pub fn names() -> Vec<&'static str> {
    SETS.iter().map(|(n, _)| *n).collect()
}

/// The set `name` (`paper` is the paper's set), parsed and validated.
pub fn named(name: &str) -> Result<Params, ParamError> {
    if name == "paper" {
        return Ok(Params::paper());
    }
    let (_, text) =
        SETS.iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| ParamError::UnknownSet {
                name: name.to_string(),
                known: std::iter::once("paper")
                    .chain(names())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
    Params::from_toml_str(text, &format!("paper/sets/{name}.toml"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_set_is_a_valid_parameter_file_and_unknown_names_are_refused() {
        for name in names() {
            named(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        assert_eq!(named("paper").unwrap(), Params::paper());
        let err = named("nosuch").unwrap_err().to_string();
        assert!(err.contains("nosuch") && err.contains("paper"), "{err}");
    }
}
