//! What the integration tests share: running the binary and a scratch directory.

use std::path::PathBuf;
use std::process::{Command, Output};

/// `bearing ARGS`, run to its end with its output captured.
pub fn bearing(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bearing"))
        .args(args)
        .output()
        .expect("run bearing")
}

/// The standard error of a finished run, as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh, empty directory for one test: `bd-MODULE-PID-NAME` in the temporary
/// directory, cleared of what an earlier run of the same test left.
pub fn scratch(module: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bd-{module}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create the scratch directory");
    dir
}
