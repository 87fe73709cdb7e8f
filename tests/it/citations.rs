//! Every file the documentation and the comments name must exist in the repository,
//! and nothing may cite a design note that a reader of the repository does not have.
//!
//! The scan looks for repository paths (`docs/DESIGN.md`, `crates/bearing-core/src/model/defect.rs`,
//! `paper/claims.toml`, ...) in the sources, tests, benches and Markdown files. A path
//! with a placeholder (`figNN`, `NAME`, `<name>`, `*`) names a family of files, not one file,
//! and is skipped; so are the outputs a run creates (listed in `GENERATED`).

use std::path::{Path, PathBuf};

/// Top-level directories whose paths are checked.
const ROOTS: [&str; 9] = [
    "src", "crates", "tests", "benches", "docs", "paper", "figures", "scripts", "fuzz",
];

/// Paths that runs create and the repository ignores on purpose.
const GENERATED: [&str; 1] = ["figures/.run-log.json"];

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if name == "target" || name.starts_with('.') || name == "golden" {
            continue;
        }
        if p.is_dir() {
            files(&p, out);
        } else if matches!(
            p.extension().and_then(|x| x.to_str()),
            Some("rs" | "md" | "toml")
        ) {
            out.push(p);
        }
    }
}

/// The repository paths named in `text`: a known top-level directory, then path
/// characters, ending in a file extension.
fn cited(text: &str) -> Vec<String> {
    let bytes = text.as_bytes();
    let is_path = |c: u8| c.is_ascii_alphanumeric() || b"_-./".contains(&c);
    let mut found = Vec::new();
    for root in ROOTS {
        let pat = format!("{root}/");
        let mut from = 0;
        while let Some(i) = text[from..].find(&pat) {
            let start = from + i;
            from = start + pat.len();
            // Part of a longer path (`/work/src/..`, `../shared/..`, `crate_src/`).
            if start > 0 && (is_path(bytes[start - 1]) || bytes[start - 1] == b'$') {
                continue;
            }
            let mut end = start;
            while end < bytes.len() && is_path(bytes[end]) {
                end += 1;
            }
            let path = text[start..end].trim_end_matches(['.', '/']);
            let placeholder = end < bytes.len() && b"<*{N".contains(&bytes[end]);
            let has_ext = Path::new(path).extension().is_some_and(|x| {
                matches!(
                    x.to_str(),
                    Some("rs" | "md" | "toml" | "csv" | "json" | "svg" | "sh" | "png")
                )
            });
            let named_family = ["NN", "NAME"].iter().any(|p| path.contains(p));
            if has_ext && !placeholder && !named_family {
                found.push(path.to_string());
            }
        }
    }
    found
}

#[test]
fn every_cited_file_exists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = Vec::new();
    for dir in ROOTS {
        files(&root.join(dir), &mut all);
    }
    all.push(root.join("README.md"));
    let mut missing = Vec::new();
    for file in &all {
        let text = std::fs::read_to_string(file).unwrap();
        for path in cited(&text) {
            if !GENERATED.contains(&path.as_str()) && !root.join(&path).exists() {
                let shown = file.strip_prefix(root).unwrap().display().to_string();
                missing.push(format!("{shown} cites {path}"));
            }
        }
    }
    assert!(missing.is_empty(), "missing files:\n{}", missing.join("\n"));
}

#[test]
fn nothing_cites_notes_outside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = Vec::new();
    for dir in ROOTS {
        files(&root.join(dir), &mut all);
    }
    all.push(root.join("README.md"));
    let this = root.join("tests/it/citations.rs");
    let mut bad = Vec::new();
    for file in all.iter().filter(|f| **f != this) {
        let text = std::fs::read_to_string(file).unwrap();
        for (n, line) in text.lines().enumerate() {
            let bare_design = line
                .match_indices("DESIGN.md")
                .any(|(i, _)| !line[..i].ends_with("docs/"));
            if bare_design || line.contains("../shared") {
                let shown = file.strip_prefix(root).unwrap().display();
                bad.push(format!("{shown}:{}: {}", n + 1, line.trim()));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "citations a reader cannot follow:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_scanner_finds_paths_and_skips_placeholders() {
    let text =
        "see docs/DESIGN.md §3 and `crates/bearing-core/src/model/defect.rs`; figures/figNN.svg, \
                src/cli/<name>.rs, /work/src/x.rs and ../shared/paper.txt are not ours.";
    assert_eq!(
        cited(text),
        ["crates/bearing-core/src/model/defect.rs", "docs/DESIGN.md"]
    );
}
