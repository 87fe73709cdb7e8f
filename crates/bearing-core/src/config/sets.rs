//! Named parameter sets beside the paper's: `paper/sets/<name>.toml`, compiled in.
//!
//! The calibration (`paper/CALIBRATION.md`) found no single set that reproduces
//! every figure group of the paper; the sets that reproduce a group each are
//! committed here, and a figure's entry in `figures/specs.toml` names the set it is
//! drawn with (`params = "NAME"`; without it, the paper's set `paper/params.toml`).
//! Each file is a complete parameter file whose comments say where it came from.
//! Adding a set is one file and one line of [`SETS`].

use super::{ParamError, Params};

/// A named set: its file, and the regime reading its claims were judged with.
#[derive(Debug, Clone, Copy)]
pub struct NamedSet {
    /// The set's name (`NAME` of `paper/sets/NAME.toml`).
    pub name: &'static str,
    /// The text of `paper/sets/NAME.toml`.
    pub text: &'static str,
    /// `strict` or `visual` (the claims' reading `regime`): the reading
    /// under which the calibration found this set.
    pub regime_reading: &'static str,
}

macro_rules! set {
    ($name:literal, $reading:literal) => {
        NamedSet {
            name: $name,
            text: include_str!(concat!("../../../../paper/sets/", $name, ".toml")),
            regime_reading: $reading,
        }
    };
}

/// Every named set.
pub const SETS: &[NamedSet] = &[
    set!("speed-sweep", "visual"),
    set!("vc-spectra", "visual"),
    set!("responses", "strict"),
    set!("gap-sweep", "visual"),
    set!("full-clearance", "strict"),
];

/// The names of the sets, in [`SETS`] order.
pub fn names() -> Vec<&'static str> {
    SETS.iter().map(|s| s.name).collect()
}

/// The set `name` (`paper` is the paper's set), parsed and validated.
/// # Errors
///
/// A name that is no set ([`ParamError::UnknownSet`]).
///
pub fn named(name: &str) -> Result<Params, ParamError> {
    if name == "paper" {
        return Ok(Params::paper());
    }
    let set = SETS
        .iter()
        .find(|s| s.name == name)
        .ok_or_else(|| ParamError::UnknownSet {
            name: name.to_string(),
            known: std::iter::once("paper")
                .chain(names())
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    Params::from_toml_str(set.text, &format!("paper/sets/{name}.toml"))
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
