//! The figure specs: `figures/specs.toml`, compiled in. One table per figure id; the
//! keys at the table's top level hold for both profiles, and its `quick` and `paper`
//! sub-tables add to or override them. A generator reads its merged table into its
//! own typed spec struct (`deny_unknown_fields`, so a misspelt key is an error).

use super::{FigureError, Profile, Result};
use serde::de::DeserializeOwned;

/// The specs as committed, compiled in so the binary runs from any directory.
pub const SPECS_TOML: &str = include_str!("../../../../figures/specs.toml");

/// Parsed `figures/specs.toml`.
#[derive(Debug, Clone)]
pub struct Specs {
    table: toml::Table,
}

impl Specs {
    pub fn embedded() -> Result<Specs> {
        Specs::parse(SPECS_TOML)
    }

    pub fn parse(text: &str) -> Result<Specs> {
        let table: toml::Table = toml::from_str(text).map_err(FigureError::SpecsToml)?;
        Ok(Specs { table })
    }

    /// The merged table of figure `id` under `profile`.
    pub fn merged(&self, id: &str, profile: Profile) -> Result<toml::Table> {
        let entry = self
            .table
            .get(id)
            .and_then(|v| v.as_table())
            .ok_or_else(|| FigureError::NoSpecTable { id: id.to_string() })?;
        let mut out = toml::Table::new();
        for (k, v) in entry {
            if k != "quick" && k != "paper" {
                out.insert(k.clone(), v.clone());
            }
        }
        if let Some(over) = entry.get(profile.name()) {
            let over = over
                .as_table()
                .ok_or_else(|| FigureError::ProfileNotTable {
                    id: id.to_string(),
                    profile: profile.name(),
                })?;
            for (k, v) in over {
                out.insert(k.clone(), v.clone());
            }
        }
        Ok(out)
    }
}

/// Read a merged table into a typed spec.
pub fn typed<T: DeserializeOwned>(id: &str, profile: Profile, table: &toml::Table) -> Result<T> {
    table
        .clone()
        .try_into()
        .map_err(|source| FigureError::SpecFields {
            id: id.to_string(),
            profile: profile.name(),
            source: Box::new(source),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_table_overrides_the_shared_keys() {
        let s =
            Specs::parse("[figX]\nspeed_rpm = 900.0\nsamples = 10\n[figX.paper]\nsamples = 200\n")
                .unwrap();
        let q = s.merged("figX", Profile::Quick).unwrap();
        let p = s.merged("figX", Profile::Paper).unwrap();
        assert_eq!(q["samples"].as_integer(), Some(10));
        assert_eq!(p["samples"].as_integer(), Some(200));
        assert_eq!(p["speed_rpm"].as_float(), Some(900.0));
        assert!(s.merged("figY", Profile::Quick).is_err());
    }
}
