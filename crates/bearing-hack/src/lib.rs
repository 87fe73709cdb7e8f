//! No code: the dependencies of this package give every build of the workspace the
//! same feature set of each shared crate (see its `Cargo.toml`).
