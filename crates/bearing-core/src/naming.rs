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

    /// Several settings together, each a [`Self::setting`], joined by
    /// [`Self::between_settings`]: `from = 50, to = 100`.
    fn settings(&self, settings: &[(&str, &str)]) -> String {
        settings
            .iter()
            .map(|(f, v)| self.setting(f, v))
            .collect::<Vec<_>>()
            .join(self.between_settings())
    }

    /// What stands between two settings of [`Self::settings`]: `, `.
    fn between_settings(&self) -> &'static str {
        ", "
    }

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

    fn assignment(&self, text: &str) -> String {
        format!("override {text}")
    }
}

/// A name that is none of a named enum's ([`named_enum!`](crate::named_enum)): `what` is the kind of
/// thing named (`model`), `allowed` the names it may be.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{what} `{given}` is not known: allowed are {}", listed(allowed))]
pub struct UnknownName {
    /// What the name names (`model`, `profile`).
    pub what: &'static str,
    /// The name given.
    pub given: String,
    /// The names allowed.
    pub allowed: &'static [&'static str],
}

/// `` `a` ``, `` `a` and `b` ``, `` `a`, `b` and `c` ``.
fn listed(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.split_last() {
        None => "none".to_string(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

/// For a field-less enum, from one table of its names: `NAMES` (in the table's
/// order), `name()`, `Display` (the name) and `FromStr` (the name back, or an
/// [`UnknownName`] saying what is allowed). `$what` is what the names name, for
/// the error.
///
/// ```
/// #[derive(Debug, Clone, Copy, PartialEq)]
/// enum Fruit { Apple, Pear }
/// bearing_core::named_enum!(Fruit, "fruit", { Apple => "apple", Pear => "pear" });
/// assert_eq!("pear".parse::<Fruit>(), Ok(Fruit::Pear));
/// assert_eq!(Fruit::Apple.to_string(), "apple");
/// let e = "fig".parse::<Fruit>().unwrap_err();
/// assert_eq!(e.to_string(), "fruit `fig` is not known: allowed are `apple` and `pear`");
/// ```
#[macro_export]
macro_rules! named_enum {
    ($ty:ident, $what:literal, { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl $ty {
            /// The names, in the order messages list them.
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            /// The name a parameter file, an option or a report gives it.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }

        impl ::std::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::std::str::FromStr for $ty {
            type Err = $crate::naming::UnknownName;
            fn from_str(s: &str) -> ::std::result::Result<Self, Self::Err> {
                match s {
                    $($name => Ok($ty::$variant),)+
                    _ => Err($crate::naming::UnknownName {
                        what: $what,
                        given: s.to_string(),
                        allowed: Self::NAMES,
                    }),
                }
            }
        }
    };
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

    #[test]
    fn unknown_names_list_what_is_allowed() {
        let e = |allowed| UnknownName {
            what: "kind",
            given: "x".into(),
            allowed,
        };
        assert_eq!(
            e(&["a"]).to_string(),
            "kind `x` is not known: allowed are `a`"
        );
        assert_eq!(
            e(&["a", "b", "c"]).to_string(),
            "kind `x` is not known: allowed are `a`, `b` and `c`"
        );
    }
}
