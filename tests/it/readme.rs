//! The README's claims, checked where they can be (issue 22): the figure counts it
//! and `figures/README.md` state against the registry, a section in the index for
//! every figure, every file they link (`citations.rs` checks the paths written as
//! code), the parameter file's defaults, the glossary's
//! class codes against the classifier's, fig05's classes against its committed
//! record, and every example command of the README run at a small size.
//!
//! Each check is a function over the text, with a unit test of its own showing a
//! case it must fail (a stale count, a missing file, ...), and a test applying it
//! to the real documents.
//!
//! The smoke test runs each ```sh block of README.md in bash, in a scratch folder
//! under `target/` that holds a link to `paper/` (the examples read
//! `paper/sets/`), with this build's `bearing` first on the PATH and `cargo run
//! --release --` read as `bearing`. Commands that cannot run here are skipped, each
//! for a reason ([`SKIPS`]: the main job and the tests have tests of their own, the
//! dashboard needs a terminal, Slurm a cluster); the others run shrunk ([`shrink`]:
//! short runs, three-value sweeps of 16 samples a value, a 3 x 4 map, one claim). The blocks must exit 0,
//! print nothing on standard output (the README's rule for reports) and write
//! nothing outside `out/`, and every file named by `--out` or `--summary` must be
//! there afterwards.

use bearing_paper::figures;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

// ---- counts ----------------------------------------------------------------

/// Every number stated before "figures" or "beyond it" (`25 figures`, `12 beyond
/// it`), with the word, in text order. Markup (`**25 figures**`) is ignored.
fn stated_counts(text: &str) -> Vec<(usize, &'static str)> {
    let words: Vec<&str> = text
        .split(|c: char| c.is_whitespace() || c == '*' || c == '(' || c == ',')
        .filter(|w| !w.is_empty())
        .collect();
    let mut out = vec![];
    for (k, w) in words.iter().enumerate() {
        let Ok(n) = w.parse::<usize>() else {
            continue;
        };
        let next = |j: usize| words.get(k + j).copied().unwrap_or("");
        if next(1).trim_end_matches(['.', ';', ':', ')']) == "figures" {
            out.push((n, "figures"));
        } else if next(1) == "beyond" && next(2).starts_with("it") {
            out.push((n, "beyond it"));
        }
    }
    out
}

/// The counts of `text` that differ from the registry's: all figures, and those
/// beyond the paper.
fn wrong_counts(text: &str, all: usize, beyond: usize) -> Vec<String> {
    stated_counts(text)
        .into_iter()
        .filter(|&(n, w)| n != if w == "figures" { all } else { beyond })
        .map(|(n, w)| format!("{n} {w}"))
        .collect()
}

fn registry_counts() -> (usize, usize) {
    let all = figures::figures();
    let beyond = all
        .iter()
        .filter(|f| f.paper.starts_with("beyond the paper"))
        .count();
    (all.len(), beyond)
}

#[test]
fn a_stale_figure_count_is_found() {
    let text = "It gives 11.4 s for all **19 figures**, and 6 beyond it; 25 figures.";
    assert_eq!(
        stated_counts(text),
        vec![(19, "figures"), (6, "beyond it"), (25, "figures")]
    );
    assert_eq!(
        wrong_counts(text, 25, 12),
        vec!["19 figures", "6 beyond it"]
    );
    assert!(wrong_counts("25 figures, 12 beyond it", 25, 12).is_empty());
}

#[test]
fn the_figure_counts_the_readmes_state_are_the_registry_s() {
    let (all, beyond) = registry_counts();
    for doc in ["README.md", "figures/README.md"] {
        let text = read(doc);
        assert!(
            !stated_counts(&text).is_empty() || doc == "README.md",
            "{doc} states no count"
        );
        let wrong = wrong_counts(&text, all, beyond);
        assert!(
            wrong.is_empty(),
            "{doc} states {wrong:?}; the figure list has {all} figures, {beyond} beyond the paper"
        );
    }
}

// ---- the index's sections --------------------------------------------------

/// The ids without a `### id:` section in `index`.
fn missing_sections<'a>(index: &str, ids: &[&'a str]) -> Vec<&'a str> {
    ids.iter()
        .copied()
        .filter(|id| !index.lines().any(|l| l.starts_with(&format!("### {id}:"))))
        .collect()
}

#[test]
fn a_figure_without_a_section_is_found() {
    let index = "### fig01: one\n### fig03: three\n";
    assert_eq!(
        missing_sections(index, &["fig01", "fig02", "fig03"]),
        vec!["fig02"]
    );
}

#[test]
fn the_figure_index_has_a_section_for_every_figure() {
    let ids: Vec<&str> = figures::figures().iter().map(|f| f.id).collect();
    let missing = missing_sections(&read("figures/README.md"), &ids);
    assert!(
        missing.is_empty(),
        "figures/README.md has no section for {missing:?}"
    );
}

// ---- files named -----------------------------------------------------------

/// The targets of the relative links of `text` (`](path)`, from `dir`, anchors
/// dropped) that do not exist; a `*` matches any run of characters within a name.
/// (Paths written as code, `paper/params.toml`, are checked in every document by
/// `citations.rs`; a link is relative to its document, which that scan does not
/// read.)
fn missing_links(text: &str, dir: &Path) -> Vec<String> {
    text.split("](")
        .skip(1)
        .filter_map(|part| part.split(')').next())
        .filter_map(|t| t.split('#').next())
        .filter(|t| !t.is_empty() && !t.contains("://"))
        .map(|t| dir.join(t))
        .filter(|p| !exists_glob(p))
        .map(|p| p.display().to_string())
        .collect()
}

/// Whether `p` exists; a `*` in its last component matches any run of characters.
fn exists_glob(p: &Path) -> bool {
    let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let Some((head, tail)) = name.split_once('*') else {
        return p.exists();
    };
    let dir = p.parent().unwrap_or(Path::new("."));
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries.flatten().any(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            n.starts_with(head)
                && n.ends_with(tail.trim_start_matches('*'))
                && n.len() >= name.len() - 1
        })
    })
}

#[test]
fn a_linked_file_that_is_missing_is_found() {
    let r = root();
    // Built at run time, so that the scan of citations.rs does not take these
    // deliberately missing names for citations.
    let gone = format!("{}/GONE.md", "docs");
    let none = format!("{}/none-*.png", "tests/golden");
    let text = format!(
        "See [the params](paper/params.toml), [plots](tests/golden/plot-*.png), \
         [none]({none}), [a site](https://example.org/x.md) and [gone]({gone}#x)."
    );
    let missing = missing_links(&text, &r);
    let names: Vec<&str> = missing
        .iter()
        .map(|m| m.rsplit('/').next().unwrap())
        .collect();
    assert_eq!(names, vec!["none-*.png", "GONE.md"], "{missing:?}");
    // Relative to the document: from figures/, `fig01.svg` is there, `README.md` too.
    assert!(missing_links("[a](fig01.svg) [b](../README.md)", &r.join("figures")).is_empty());
    assert_eq!(missing_links("[a](fig01.svg)", &r).len(), 1);
}

#[test]
fn every_file_the_readmes_link_exists() {
    let r = root();
    for (doc, dir) in [
        ("README.md", r.clone()),
        ("figures/README.md", r.join("figures")),
    ] {
        let missing = missing_links(&read(doc), &dir);
        assert!(
            missing.is_empty(),
            "{doc} links files that do not exist: {missing:?}"
        );
    }
}

// ---- the parameter file ------------------------------------------------------

/// The README's ```toml block.
fn toml_example(readme: &str) -> String {
    let start = readme.find("```toml\n").expect("a TOML example") + "```toml\n".len();
    let len = readme[start..].find("```").expect("its end");
    readme[start..start + len].to_string()
}

#[test]
fn the_parameter_example_loads_and_its_defaults_are_the_defaults() {
    use bearing_core::config::Params;
    let example = toml_example(&read("README.md"));
    let base = Params::from_toml_str(&example, "README").expect("the README's example loads");
    let lines: Vec<&str> = example.lines().collect();
    let mut section = "";
    let mut defaults = 0;
    for (i, line) in lines.iter().enumerate() {
        let without = |l: &[&str]| {
            let mut v: Vec<&str> = l.to_vec();
            v.remove(i);
            v.join("\n")
        };
        if line.starts_with('[') {
            section = line.split(']').next().unwrap_or("");
            continue;
        }
        let key = line.split('=').next().unwrap_or("").trim();
        if !line.starts_with('#') && line.contains(" = ") {
            // Outside [defect] every key shown is required; inside, none is.
            let loads = Params::from_toml_str(&without(&lines), "README").is_ok();
            assert_eq!(
                loads,
                section == "[defect",
                "{section}] {key}: the README says it is {}",
                if section == "[defect" {
                    "optional"
                } else {
                    "required"
                }
            );
        } else if let Some(rest) = line.strip_prefix("# ") {
            // `# key = value   # default; ...`: shown at its default.
            if rest.contains("# default") {
                let mut v = lines.clone();
                v[i] = rest;
                let with = Params::from_toml_str(&v.join("\n"), "README")
                    .unwrap_or_else(|e| panic!("{rest}: {e}"));
                assert_eq!(with, base, "{rest} is not the default");
                defaults += 1;
            }
        }
    }
    assert_eq!(defaults, 4, "the four readings are shown at their defaults");
}

// ---- glossary, fig05 -------------------------------------------------------------

/// The class codes that `glossary` does not name as `` `CODE` ``.
fn unnamed_codes<'a>(glossary: &str, codes: &[&'a str]) -> Vec<&'a str> {
    codes
        .iter()
        .copied()
        .filter(|c| !glossary.contains(&format!("`{c}`")))
        .collect()
}

fn section<'a>(text: &'a str, heading: &str) -> &'a str {
    let start = text.find(heading).unwrap_or_else(|| panic!("no {heading}"));
    let rest = &text[start + heading.len()..];
    let end = rest.find("\n## ").unwrap_or(rest.len());
    &rest[..end]
}

#[test]
fn the_glossary_names_every_class_the_classifier_emits() {
    use bearing_core::dynamics::classify::CLASS_CODES;
    let codes: Vec<&str> = CLASS_CODES.iter().map(|c| c.0).collect();
    assert_eq!(unnamed_codes("`E` and `C`", &["E", "C", "F2"]), vec!["F2"]);
    let readme = read("README.md");
    let glossary = section(&readme, "## Glossary\n");
    assert!(
        unnamed_codes(glossary, &codes).is_empty(),
        "{:?}",
        unnamed_codes(glossary, &codes)
    );
    // Each term heads an entry: `- **VC, f_vc**: ...`.
    let heads: Vec<&str> = glossary
        .lines()
        .filter_map(|l| l.strip_prefix("- **"))
        .filter_map(|l| l.split("**").next())
        .collect();
    for term in [
        "VC",
        "f_vc",
        "Bn",
        "Poincaré values",
        "K",
        "λ",
        "Forcing period",
        "Classes",
    ] {
        assert!(
            heads
                .iter()
                .any(|h| h.split([',', ' ', '(']).any(|w| w == term) || h.starts_with(term)),
            "the glossary has no entry for {term}: {heads:?}"
        );
    }
}

#[test]
fn fig05_s_classes_in_the_index_are_its_record_s() {
    let record: serde_json::Value = serde_json::from_str(&read("figures/fig05.json")).unwrap();
    let index = read("figures/README.md");
    let text = section(&index, "### fig05:")
        .split("\n### ")
        .next()
        .unwrap()
        .replace('\n', " ");
    let runs = record["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    for r in runs {
        let speed = r["speed_rpm"].as_f64().unwrap();
        let said = format!("{speed} rpm {}", r["regime"].as_str().unwrap());
        assert!(
            text.contains(&said),
            "figures/README.md's fig05 does not say {said:?}"
        );
    }
}

// ---- the examples, run -----------------------------------------------------------

/// README commands not run here, and why.
const SKIPS: &[(&str, &str)] = &[
    (
        "bearing figures",
        "the main job: tests/it/figures_committed.rs runs it",
    ),
    ("cargo test", "the tests themselves"),
    (
        "bearing tui",
        "needs a terminal: tests/it/tui_e2e.rs drives it in tmux",
    ),
    (
        "sh out/camp/submit.sh",
        "needs Slurm: scripts/slurm_e2e.sh, in .ci/run",
    ),
    ("squeue", "needs Slurm"),
];

/// The claim the shrunk `claims` and `calibrate` evaluate: one run, a tenth of a
/// second.
const ONE_CLAIM: &str = "fig03-same-dominant";

/// The value after `flag` in `line`.
fn value_of(line: &str, flag: &str) -> Option<f64> {
    let mut w = line.split_whitespace();
    w.find(|t| *t == flag)?;
    w.next()?.trim_matches('"').parse().ok()
}

/// `line` with the value after `flag` replaced by `value`.
fn set_value(line: &str, flag: &str, value: &str) -> String {
    let words: Vec<&str> = line.split(' ').collect();
    let mut out = vec![];
    let mut k = 0;
    while k < words.len() {
        out.push(words[k].to_string());
        if words[k] == flag && k + 1 < words.len() {
            let quote = if words[k + 1].ends_with('"') {
                "\""
            } else {
                ""
            };
            out.push(format!("{value}{quote}"));
            k += 1;
        }
        k += 1;
    }
    out.join(" ")
}

/// `line` with `extra` inserted after the first occurrence of `after`.
fn insert_after(line: &str, after: &str, extra: &str) -> String {
    match line.find(after) {
        Some(i) => format!(
            "{}{extra}{}",
            &line[..i + after.len()],
            &line[i + after.len()..]
        ),
        None => line.to_string(),
    }
}

/// A README command at a small size (see the module docs); the same line when
/// nothing in it is large.
fn shrink(line: &str) -> String {
    let mut l = line.replace("cargo run --release -- ", "bearing ");
    let short = " --transient-s 0.05 --samples 16";
    if l.contains("bearing simulate") && !l.contains("--duration-s") {
        l.push_str(" --transient-s 0.05 --duration-s 0.1");
    }
    if l.contains("bearing sweep ") {
        if let (Some(a), Some(b)) = (value_of(&l, "--from"), value_of(&l, "--to")) {
            l = set_value(&l, "--step", &format!("{}", (b - a) / 2.0));
        }
        let param = l
            .split_whitespace()
            .skip_while(|w| *w != "sweep")
            .nth(1)
            .unwrap_or("");
        l = insert_after(&l, &format!("sweep {param}"), short);
    }
    if l.contains("map ") && !l.starts_with("bearing campaign") {
        for (axis, parts) in [("x", 2.0), ("y", 3.0)] {
            let (from, to) = (format!("--{axis}-from"), format!("--{axis}-to"));
            if let (Some(a), Some(b)) = (value_of(&l, &from), value_of(&l, &to)) {
                l = set_value(
                    &l,
                    &format!("--{axis}-step"),
                    &format!("{}", (b - a) / parts),
                );
            }
        }
        if let Some(i) = l.find("map speed ") {
            let keys: String = l[i..].split(' ').take(3).collect::<Vec<_>>().join(" ");
            l = insert_after(&l, &keys, short);
        }
    }
    if l.contains("bearing claims") {
        l = l.replace("--profile paper", "--profile quick");
        l.push_str(&format!(" --only {ONE_CLAIM}"));
    }
    if l.contains("bearing calibrate") {
        l = set_value(&l, "--budget", "2");
        l.push_str(&format!(" --only {ONE_CLAIM}"));
    }
    l
}

#[test]
fn examples_shrink_to_a_small_size() {
    assert_eq!(
        shrink("bearing sweep speed --from 0 --to 6000 --step 50 --out out/s.csv"),
        "bearing sweep speed --transient-s 0.05 --samples 16 --from 0 --to 6000 --step 3000 --out out/s.csv"
    );
    assert_eq!(
        shrink("map=\"map speed gap --x-from 0 --x-to 6000 --x-step 25 --y-from 0 --y-to 60 --y-step 0.5 --out out/m.csv\""),
        "map=\"map speed gap --transient-s 0.05 --samples 16 --x-from 0 --x-to 6000 --x-step 3000 --y-from 0 --y-to 60 --y-step 20 --out out/m.csv\""
    );
    assert_eq!(
        shrink("cargo run --release -- claims --profile paper"),
        "bearing claims --profile quick --only fig03-same-dominant"
    );
    assert!(shrink("bearing calibrate --budget 200 --out x").contains("--budget 2 "));
    assert_eq!(shrink("bearing merge a b"), "bearing merge a b");
}

/// The logical lines of every ```sh block (continuations joined, comments and
/// blank lines dropped).
fn sh_blocks(readme: &str) -> Vec<Vec<String>> {
    let mut blocks = vec![];
    for part in readme.split("```sh\n").skip(1) {
        let body = part.split("```").next().unwrap_or("");
        let mut lines = vec![];
        let mut cur = String::new();
        for raw in body.lines() {
            let code = match raw.find(" #") {
                Some(i) if !raw[..i].contains('"') => &raw[..i],
                _ => raw,
            };
            let code = code.trim_end();
            if code.trim_start().starts_with('#') || code.trim().is_empty() {
                continue;
            }
            if let Some(head) = code.strip_suffix('\\') {
                cur.push_str(head.trim_end());
                cur.push(' ');
                continue;
            }
            cur.push_str(code.trim_start());
            lines.push(std::mem::take(&mut cur));
        }
        blocks.push(lines);
    }
    blocks
}

/// The files a command line says it writes (`--out`, `--summary`).
fn named_outputs(line: &str) -> Vec<String> {
    let w: Vec<&str> = line.split_whitespace().collect();
    w.windows(2)
        .filter(|p| p[0] == "--out" || p[0] == "--summary")
        .map(|p| p[1].trim_matches('"').to_string())
        .filter(|p| !p.contains('$'))
        .collect()
}

/// Run the ```sh blocks of `readme` as the module docs say, in a scratch folder
/// named `name`; `Ok` with the commands run and skipped, `Err` saying what broke
/// the README's promises.
fn run_examples(readme: &str, name: &str) -> Result<(usize, Vec<String>), String> {
    let dir = root()
        .join("target/readme-test")
        .join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::os::unix::fs::symlink(root().join("paper"), dir.join("paper")).unwrap();
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_bearing"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let (mut ran, mut skipped, mut outputs) = (0, vec![], vec![]);
    for block in sh_blocks(readme) {
        let mut script = vec!["set -e".to_string()];
        for line in block {
            let l = shrink(&line);
            if let Some((_, why)) = SKIPS.iter().find(|(s, _)| l.starts_with(s)) {
                skipped.push(format!("{l}: {why}"));
                continue;
            }
            outputs.extend(named_outputs(&l));
            script.push(l);
            ran += 1;
        }
        let o = Command::new("bash")
            .args(["-c", &script.join("\n")])
            .current_dir(&dir)
            .env("PATH", &path)
            .output()
            .expect("bash");
        let (out, err) = (
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr),
        );
        let script = script.join("\n");
        if !o.status.success() {
            return Err(format!("a README example failed:\n{script}\n{err}"));
        }
        if !out.is_empty() {
            return Err(format!(
                "README examples printed on standard output (reports go to stderr):\n{out}\n{script}"
            ));
        }
    }
    for o in &outputs {
        if !dir.join(o).exists() {
            return Err(format!("{o} was not written"));
        }
    }
    let stray: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "out" && n != "paper")
        .collect();
    if !stray.is_empty() {
        return Err(format!("the examples wrote outside out/: {stray:?}"));
    }
    std::fs::remove_dir_all(&dir).unwrap();
    Ok((ran, skipped))
}

#[test]
fn a_broken_example_an_output_on_stdout_or_a_stray_file_fails() {
    let block = |cmds: &str| format!("text\n\n```sh\nmkdir -p out\n{cmds}\n```\n");
    let e = run_examples(&block("bearing simulate --set gap_um=-1"), "broken").unwrap_err();
    assert!(e.contains("gap_um"), "{e}");
    let e = run_examples(&block("bearing params"), "stdout").unwrap_err();
    assert!(e.contains("standard output"), "{e}");
    let e = run_examples(&block("bearing simulate --out run.csv"), "stray").unwrap_err();
    assert!(e.contains("outside out/"), "{e}");
    let e = run_examples(&block("true --out out/never.csv"), "unwritten").unwrap_err();
    assert!(e.contains("never.csv"), "{e}");
    let (ran, skipped) = run_examples(&block("bearing tui # the dashboard"), "skip").unwrap();
    assert_eq!((ran, skipped.len()), (1, 1));
}

#[test]
fn every_readme_example_runs_at_a_small_size() {
    let (ran, skipped) =
        run_examples(&read("README.md"), "readme").unwrap_or_else(|e| panic!("{e}"));
    eprintln!("ran {ran} README commands; skipped {skipped:#?}");
    assert!(ran >= 15, "only {ran} commands ran; skipped: {skipped:#?}");
}
