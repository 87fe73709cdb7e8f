//! What made an output: the program, its version and the source revision, for the
//! provenance records beside every CSV and figure.

use std::process::{Command, Stdio};

/// The program's name in every provenance record (the workspace's root package:
/// outputs say what made them, not which of its libraries wrote the record).
pub const PROGRAM: &str = "bearing-dynamics";

/// `git rev-parse HEAD` of the source tree this program was built from (not the
/// working directory it runs in), with `+dirty` when tracked files differ from it;
/// "unknown" outside a git checkout. Read once per process, when first asked: the
/// revision the run started from, not one made dirty by the run's own outputs.
pub fn git_revision() -> String {
    static REVISION: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    REVISION.get_or_init(read_git_revision).clone()
}

fn read_git_revision() -> String {
    let source = env!("CARGO_MANIFEST_DIR");
    let run = |args: &[&str]| {
        Command::new("git")
            .arg("-C")
            .arg(source)
            .args(args)
            .stderr(Stdio::null())
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match run(&["rev-parse", "HEAD"]) {
        Some(rev) if !rev.is_empty() => {
            let dirty = run(&["status", "--porcelain", "--untracked-files=no"])
                .map(|s| !s.is_empty())
                .unwrap_or(false);
            if dirty {
                format!("{rev}+dirty")
            } else {
                rev
            }
        }
        _ => "unknown".to_string(),
    }
}
