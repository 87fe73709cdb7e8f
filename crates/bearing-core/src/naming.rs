//! How an error names the input it is about.
//!
//! The libraries' errors name **fields** (`budget`, `x_from`, `shard`), the names
//! of a spec's fields, whatever the spec was read from: a spec from
//! `figures/specs.toml` has no flags. A program that reads its input from
//! somewhere else renders the same errors with its own words through a
//! [`Naming`]: the `bearing` binary names each field by the flag that sets it
//! (the flag for `budget`, for `x_from`), so that its messages say what to type.
//!
//! An error that names fields has a `render(&self, &dyn Naming) -> String`; its
//! `Display` is `render(&Fields)`.

/// How a message names the fields of the input.
pub trait Naming {
    /// The name of field `field` (`x_from`).
    fn field(&self, field: &str) -> String;

    /// `field` given the value `value`, as one would write it: `from = 50`.
    fn setting(&self, field: &str, value: &str) -> String;

    /// Several settings together: `from = 50, to = 100`.
    fn settings(&self, settings: &[(&str, &str)]) -> String;

    /// A parameter override `KEY=VALUE` (or a key alone), as given: `override
    /// gap_um=20`.
    fn assignment(&self, text: &str) -> String;
}

/// The fields' own names: what the libraries' errors print.
#[derive(Debug, Clone, Copy, Default)]
pub struct Fields;

impl Naming for Fields {
    fn field(&self, field: &str) -> String {
        field.to_string()
    }

    fn setting(&self, field: &str, value: &str) -> String {
        format!("{field} = {value}")
    }

    fn settings(&self, settings: &[(&str, &str)]) -> String {
        settings
            .iter()
            .map(|(f, v)| self.setting(f, v))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn assignment(&self, text: &str) -> String {
        format!("override {text}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_named_as_they_are() {
        assert_eq!(Fields.field("x_from"), "x_from");
        assert_eq!(
            Fields.settings(&[("from", "1"), ("to", "2")]),
            "from = 1, to = 2"
        );
        assert_eq!(Fields.assignment("gap_um=20"), "override gap_um=20");
    }
}
