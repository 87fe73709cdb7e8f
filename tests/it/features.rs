//! One build, one feature set: the Python extension's build (`-p bearing-py`, as
//! maturin runs it) resolves every crate it shares with `cargo test` at the root to
//! the same features, so it compiles only pyo3, numpy and the extension itself
//! (crates/bearing-hack holds the union). Fails naming the crate and both feature
//! lists when a dependency change makes the two builds differ again.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// `package version` → its enabled features, for the packages one build selects.
fn features(packages: &[&str]) -> BTreeMap<String, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
        .args([
            "tree",
            "--offline",
            "--locked",
            "-e",
            "features",
            "--prefix",
            "none",
        ])
        .args(["--format", "{p}|{f}"]);
    for p in packages {
        cmd.args(["-p", p]);
    }
    let out = cmd.output().expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.replace(" (*)", "").replace(" (proc-macro)", ""))
        .filter_map(|l| {
            let (p, f) = l.split_once('|')?;
            Some((p.to_string(), f.to_string()))
        })
        .collect()
}

/// The crates whose features differ between two resolutions, as readable lines.
fn differences(a: &BTreeMap<String, String>, b: &BTreeMap<String, String>) -> Vec<String> {
    a.iter()
        .filter_map(|(p, fa)| {
            let fb = b.get(p)?;
            (fa != fb).then(|| format!("{p}: [{fa}] vs [{fb}]"))
        })
        .collect()
}

#[test]
fn the_python_build_shares_every_feature_set_with_the_test_build() {
    let tests = features(&[
        "bearing-dynamics",
        "bearing-core",
        "bearing-campaign",
        "bearing-paper",
    ]);
    let python = features(&["bearing-py"]);
    assert!(
        python.keys().any(|p| p.starts_with("bearing-core ")),
        "the Python build's tree lists bearing-core"
    );
    let differ = differences(&python, &tests);
    assert!(
        differ.is_empty(),
        "the Python build (features left) and `cargo test` (right) resolve shared \
         crates differently, so they compile twice; add the missing features to \
         crates/bearing-hack/Cargo.toml:\n{}",
        differ.join("\n")
    );
}

#[test]
fn differing_features_are_found() {
    let a = BTreeMap::from([("serde v1".to_string(), "std".to_string())]);
    let b = BTreeMap::from([("serde v1".to_string(), "alloc,std".to_string())]);
    assert_eq!(differences(&a, &b), ["serde v1: [std] vs [alloc,std]"]);
    assert!(differences(&a, &a).is_empty());
}
