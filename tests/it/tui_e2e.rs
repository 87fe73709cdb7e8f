//! The dashboard end to end in a real terminal: `scripts/tui_e2e.sh` drives
//! `bearing tui` in tmux at 80x24 (start, change speed, toggle model, a refused
//! value, a defect set from the panel with every kind on screen, the envelope of
//! Y'' in the kurtogram's, the resonance rule's and a typed band (a refused one
//! too), save, quit, reload the saved file with --params, Ctrl-C; then SIGTERM,
//! SIGHUP and SIGINT sent by kill; then under `timeout`, in the terminal's
//! background) and checks the terminal is restored each time:
//! alternate screen left, cursor shown, not raw, a typed line read by the shell.
//! Needs tmux; `.ci/run` installs it, so CI always
//! runs this. Without tmux the test says so and does nothing.

use std::process::Command;

#[test]
fn dashboard_end_to_end_in_tmux() {
    let has_tmux = Command::new("tmux")
        .arg("-V")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !has_tmux {
        eprintln!(
            "tmux is not installed: the end-to-end dashboard run is skipped (CI installs tmux)"
        );
        if std::env::var_os("CI").is_some() {
            panic!("CI must run the dashboard end to end: install tmux (see .ci/run)");
        }
        return;
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/tui_e2e.sh");
    let out = Command::new("bash")
        .arg(script)
        .env("BEARING", format!("{} tui", env!("CARGO_BIN_EXE_bearing")))
        .output()
        .expect("run scripts/tui_e2e.sh");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{text}");
    assert!(text.contains("PASS: tui end-to-end"), "{text}");
}

/// Without a terminal the dashboard refuses before it writes anything: exit 2, a
/// message on stderr, and not one byte (no escape sequence) on stdout.
#[test]
fn without_a_terminal_the_dashboard_refuses_and_writes_nothing() {
    let out = crate::util::bearing_command()
        .arg("tui")
        .stdin(std::process::Stdio::null())
        .output()
        .expect("run bearing tui");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("bearing tui needs an interactive terminal (stdin and stdout)"),
        "{err}"
    );
    assert!(out.stdout.is_empty(), "wrote {:?} to stdout", out.stdout);
}
