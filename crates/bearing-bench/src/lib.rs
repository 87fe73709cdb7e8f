//! The benchmarks and development examples of bearing-dynamics.
//!
//! Nothing here is part of the program: `benches/` holds the speed goals
//! (`cargo bench -p bearing-bench --bench NAME`) and `examples/` the development
//! drivers (`cargo run --release -p bearing-bench --example NAME`). They live in a
//! package outside the workspace's default members, so that `cargo test` at the
//! root builds neither them nor their dependencies (criterion, ode_solvers).

use std::path::PathBuf;

/// The `bearing` binary of this workspace's release build, built first if needed
/// (`cargo build --release --bin bearing`), for the benches that time whole
/// processes.
///
/// # Panics
///
/// When the build fails or the binary is not where the build puts it.
pub fn bearing_binary() -> PathBuf {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let status = std::process::Command::new(cargo)
        .args([
            "build",
            "--release",
            "--quiet",
            "--bin",
            "bearing",
            "-p",
            "bearing-dynamics",
        ])
        .current_dir(&root)
        .status()
        .expect("cannot run cargo to build the bearing binary");
    assert!(
        status.success(),
        "cargo build --release --bin bearing failed"
    );
    // A bench runs from target/release/deps/; the binary is in target/release/.
    let exe = std::env::current_exe().expect("the bench's own path");
    let bin = exe
        .parent()
        .and_then(|deps| deps.parent())
        .map(|release| release.join("bearing"))
        .expect("the bench runs from target/<profile>/deps");
    assert!(bin.is_file(), "{} is not built", bin.display());
    bin
}
