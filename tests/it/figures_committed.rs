//! The committed figures are the code's, and the main job leaves the repository
//! clean: `bearing figures` (paper profile) run now writes exactly the bytes of every
//! committed `figures/<id>.svg`, `.csv` and `.json`, and nothing else but its
//! git-ignored run log. Fails when a change to the model, the analysis or a
//! generator was committed without regenerating the figures (`cargo run --release
//! -- figures`), or when something volatile (a wall time, a thread count, the git
//! revision) finds its way into a committed record. About 12 s of the suite on 2
//! quiet cores.

use bearing_paper::figures::{self, Options, Profile, RUN_LOG, VOLATILE_KEYS};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every object key anywhere in `v`.
fn keys(v: &serde_json::Value, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                out.push(k.clone());
                keys(x, out);
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| keys(x, out)),
        _ => {}
    }
}

fn compare(committed: &Path, fresh: &Path, id: &str) -> Vec<String> {
    let mut stale = Vec::new();
    for ext in ["svg", "csv", "json"] {
        let name = format!("{id}.{ext}");
        match (
            std::fs::read(committed.join(&name)),
            std::fs::read(fresh.join(&name)),
        ) {
            (Ok(a), Ok(b)) if a == b => {}
            (Ok(_), Ok(_)) => stale.push(format!("{name} differs")),
            (Err(_), _) => stale.push(format!("{name} is not committed")),
            (_, Err(e)) => stale.push(format!("{name} was not written: {e}")),
        }
    }
    stale
}

#[test]
fn regenerating_the_committed_figures_changes_no_byte() {
    let fresh = root()
        .join("target/figures-test")
        .join(format!("committed-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&fresh);
    let opts = Options {
        profile: Profile::Paper,
        only: Vec::new(),
        out: fresh.clone(),
    };
    figures::run(&opts).expect("every figure renders");
    let committed = root().join("figures");
    let mut stale: Vec<String> = figures::figures()
        .iter()
        .flat_map(|f| compare(&committed, &fresh, f.id))
        .collect();
    // Nothing else is written but the run log, and the log is git-ignored there.
    let expected = |n: &str| {
        n == RUN_LOG
            || figures::figures().iter().any(|f| {
                ["svg", "csv", "json"]
                    .iter()
                    .any(|e| n == format!("{}.{e}", f.id))
            })
    };
    for e in std::fs::read_dir(&fresh).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        if !expected(&n) {
            stale.push(format!("{n} was written but is not a figure's file"));
        }
    }
    let ignore = std::fs::read_to_string(committed.join(".gitignore")).unwrap_or_default();
    if !ignore.lines().any(|l| l.trim() == RUN_LOG) {
        stale.push(format!("figures/.gitignore does not ignore {RUN_LOG}"));
    }
    assert!(
        stale.is_empty(),
        "the committed figures are stale or the run would dirty the repository; \
         regenerate with `cargo run --release -- figures`:\n{}",
        stale.join("\n")
    );
    std::fs::remove_dir_all(&fresh).unwrap();
}

#[test]
fn committed_records_hold_nothing_volatile() {
    // Byte equality above catches a volatile value only when it happens to differ;
    // this names the key.
    for f in figures::figures() {
        let path = root().join("figures").join(format!("{}.json", f.id));
        let text = std::fs::read_to_string(&path).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        let mut all = Vec::new();
        keys(&v, &mut all);
        let bad: Vec<&String> = all
            .iter()
            .filter(|k| VOLATILE_KEYS.contains(&k.as_str()))
            .collect();
        assert!(bad.is_empty(), "{}: volatile keys {bad:?}", path.display());
        assert_eq!(v["program"]["version"], env!("CARGO_PKG_VERSION"));
    }
}
