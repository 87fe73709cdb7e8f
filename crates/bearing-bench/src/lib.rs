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

/// CPU seconds (user + system) of this process, and of its waited-for children,
/// from `/proc/self/stat`; NaN where /proc is missing.
pub fn cpu_s() -> (f64, f64) {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return (f64::NAN, f64::NAN);
    };
    // Fields after the command name (in parentheses, may hold spaces): utime, stime,
    // cutime, cstime are the 12th to 15th, in clock ticks (100 per second on Linux).
    let rest = &stat[stat.rfind(')').map_or(0, |i| i + 1)..];
    let f: Vec<f64> = rest
        .split_whitespace()
        .skip(11)
        .take(4)
        .filter_map(|x| x.parse().ok())
        .collect();
    match f[..] {
        [u, s, cu, cs] => ((u + s) / 100.0, (cu + cs) / 100.0),
        _ => (f64::NAN, f64::NAN),
    }
}
