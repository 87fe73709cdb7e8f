//! The layering inside each package (issue 19): no two modules import each other,
//! directly or in a loop. Between packages Cargo forbids cycles already; inside
//! one, this test reads the sources.
//!
//! The module tree comes from the files (`a.rs` or `a/mod.rs` for `mod a;`, test
//! modules left out). A path in a module's code (`crate::a::b::Item`, `super::b`,
//! `self::c`, and each branch of a `use` tree's braces) that leads into another
//! module is an edge between the two children of their lowest common ancestor that
//! hold them: between siblings, however deep the files that use them. A module
//! using its parent's items, or a parent its children's, is no edge. Each parent's
//! children must then form no cycle. Code after `#[cfg(test)]` (the test module at
//! a file's end) is not read: tests may reach anywhere.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module: its path from the crate root (`["dynamics", "sweep"]`) and its file.
struct Module {
    path: Vec<String>,
    file: PathBuf,
}

/// The package roots checked: each library and the binary.
const ROOTS: [&str; 6] = [
    "crates/bearing-core/src/lib.rs",
    "crates/bearing-campaign/src/lib.rs",
    "crates/bearing-paper/src/lib.rs",
    "src/main.rs",
    "src/tui/mod.rs",
    "python/src/lib.rs",
];

/// `text` without comments and string literals (so that `crate::x` in a doc
/// comment or a message is no import), cut where a `#[cfg(test)] mod NAME {`
/// begins (the test module, at the end of its file).
fn code(text: &str) -> String {
    let mut cut = text.len();
    let mut from = 0;
    while let Some(k) = text[from..].find("#[cfg(test)]") {
        let at = from + k;
        from = at + 1;
        let after = text[at + "#[cfg(test)]".len()..].trim_start();
        let inline = after
            .strip_prefix("mod ")
            .and_then(|r| ident(r.trim_start()).map(|n| r.trim_start()[n.len()..].trim_start()))
            .is_some_and(|r| r.starts_with('{'));
        if inline {
            cut = at;
            break;
        }
    }
    let text = &text[..cut];
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            i += 2;
            while i + 1 < b.len() && !b[i..].starts_with(b"*/") {
                i += 1;
            }
            i += 2;
        } else if b[i] == b'"' {
            // A raw string r#"…"# is rare here; a plain string ends at an unescaped `"`.
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // A char literal ('"', '\'', '\n'); a lifetime has no closing quote.
            let end = text[i + 1..].find('\'').map_or(b.len(), |k| i + 2 + k);
            i = end.max(i + 3);
            out.push_str("' '");
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// The `mod NAME;` declarations of a file's code (not `mod NAME { … }`, not those
/// under `#[cfg(test)]`).
fn declared(code: &str) -> Vec<String> {
    let mut names = vec![];
    let mut test_only = false;
    for line in code.lines() {
        let l = line.trim();
        if std::mem::replace(&mut test_only, l == "#[cfg(test)]") {
            continue;
        }
        let l = l.strip_prefix("pub(crate) ").unwrap_or(l);
        let l = l.strip_prefix("pub ").unwrap_or(l);
        if let Some(rest) = l.strip_prefix("mod ") {
            if let Some(name) = rest.strip_suffix(';') {
                names.push(name.trim().to_string());
            }
        }
    }
    names
}

/// Every module of the crate rooted at `root`.
fn modules(root: &Path) -> Vec<Module> {
    let mut out = vec![];
    let mut todo = vec![(Vec::<String>::new(), root.to_path_buf())];
    while let Some((path, file)) = todo.pop() {
        let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{file:?}: {e}"));
        let is_dir_owner = path.is_empty() || file.file_name().is_some_and(|n| n == "mod.rs");
        let dir = if is_dir_owner {
            file.parent().unwrap().to_path_buf()
        } else {
            file.with_extension("")
        };
        for name in declared(&code(&text)) {
            let flat = dir.join(format!("{name}.rs"));
            let nested = dir.join(&name).join("mod.rs");
            let child = if flat.exists() { flat } else { nested };
            assert!(
                child.exists(),
                "{file:?} declares mod {name}, no file found"
            );
            let mut p = path.clone();
            p.push(name);
            todo.push((p, child));
        }
        out.push(Module { path, file });
    }
    out
}

/// The identifier at the start of `s`, if any.
fn ident(s: &str) -> Option<&str> {
    let end = s
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    (end > 0).then(|| &s[..end])
}

/// Every path a file's code names from `crate`, `super` or `self`, as segments
/// (`super` and `self` resolved against `module`), each `use` tree's braces
/// expanded.
fn paths(code: &str, module: &[String]) -> Vec<Vec<String>> {
    let mut out = vec![];
    let b = code.as_bytes();
    for start in ["crate::", "super::", "self::"] {
        let mut from = 0;
        while let Some(k) = code[from..].find(start) {
            let at = from + k;
            from = at + start.len();
            // Part of a longer name (`my_crate::`, `$crate::`) is no path of ours.
            if at > 0
                && (b[at - 1].is_ascii_alphanumeric() || b[at - 1] == b'_' || b[at - 1] == b'$')
            {
                continue;
            }
            // `super::` inside `super::super::` is read from the first.
            if at >= 2 && &code[at - 2..at] == "::" {
                continue;
            }
            let mut base: Vec<String> = match start {
                "crate::" => vec![],
                "self::" => module.to_vec(),
                _ => module[..module.len().saturating_sub(1)].to_vec(),
            };
            let mut rest = &code[at + start.len()..];
            while let Some(r) = rest.strip_prefix("super::") {
                base.pop();
                rest = r;
            }
            expand(rest, base, &mut out);
        }
    }
    out
}

/// Read the path `rest` after the segments `base`: segments joined by `::`, ending
/// at anything else, or at a `{…}` group whose branches are read in turn.
fn expand(rest: &str, mut base: Vec<String>, out: &mut Vec<Vec<String>>) {
    let mut rest = rest.trim_start();
    loop {
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 0;
            let mut branch_start = 0;
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        expand(&group[branch_start..i], base.clone(), out);
                        return;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        expand(&group[branch_start..i], base.clone(), out);
                        branch_start = i + 1;
                    }
                    _ => {}
                }
            }
            return;
        }
        let Some(name) = ident(rest) else { break };
        if name == "self" {
            break;
        }
        base.push(name.to_string());
        rest = rest[name.len()..].trim_start();
        match rest.strip_prefix("::") {
            Some(r) => rest = r.trim_start(),
            None => break,
        }
    }
    out.push(base);
}

/// The longest prefix of `path` that is a module of `known`.
fn module_of(path: &[String], known: &BTreeSet<Vec<String>>) -> Vec<String> {
    (0..=path.len())
        .rev()
        .map(|n| path[..n].to_vec())
        .find(|p| known.contains(p))
        .unwrap_or_default()
}

/// The edges between siblings: (parent, from child, to child) -> a file that uses it.
type Edges = BTreeMap<(Vec<String>, String, String), PathBuf>;

fn sibling_edges(mods: &[Module]) -> Edges {
    let known: BTreeSet<Vec<String>> = mods.iter().map(|m| m.path.clone()).collect();
    let mut edges = Edges::new();
    for m in mods {
        let text = std::fs::read_to_string(&m.file).unwrap();
        for p in paths(&code(&text), &m.path) {
            let target = module_of(&p, &known);
            let common = m
                .path
                .iter()
                .zip(&target)
                .take_while(|(a, b)| a == b)
                .count();
            if common < m.path.len() && common < target.len() {
                edges
                    .entry((
                        m.path[..common].to_vec(),
                        m.path[common].clone(),
                        target[common].clone(),
                    ))
                    .or_insert_with(|| m.file.clone());
            }
        }
    }
    edges
}

/// A cycle among the children of each parent, if any: the modules in order.
fn cycles(edges: &Edges) -> Vec<(Vec<String>, Vec<String>)> {
    let mut by_parent: BTreeMap<&Vec<String>, BTreeMap<&String, Vec<&String>>> = BTreeMap::new();
    for (parent, from, to) in edges.keys() {
        by_parent
            .entry(parent)
            .or_default()
            .entry(from)
            .or_default()
            .push(to);
    }
    let mut found = vec![];
    for (parent, graph) in by_parent {
        // Depth-first search with the path on a stack: a grey node reached again closes
        // a cycle.
        let mut state: BTreeMap<&String, u8> = BTreeMap::new();
        fn visit<'a>(
            n: &'a String,
            graph: &BTreeMap<&'a String, Vec<&'a String>>,
            state: &mut BTreeMap<&'a String, u8>,
            stack: &mut Vec<&'a String>,
        ) -> Option<Vec<String>> {
            state.insert(n, 1);
            stack.push(n);
            for &m in graph.get(n).map(Vec::as_slice).unwrap_or(&[]) {
                match state.get(m).copied().unwrap_or(0) {
                    1 => {
                        let i = stack.iter().position(|s| *s == m).unwrap();
                        let mut c: Vec<String> =
                            stack[i..].iter().map(ToString::to_string).collect();
                        c.push(m.clone());
                        return Some(c);
                    }
                    0 => {
                        if let Some(c) = visit(m, graph, state, stack) {
                            return Some(c);
                        }
                    }
                    _ => {}
                }
            }
            stack.pop();
            state.insert(n, 2);
            None
        }
        for &n in graph.keys() {
            if state.get(n).copied().unwrap_or(0) == 0 {
                if let Some(c) = visit(n, &graph, &mut state, &mut vec![]) {
                    found.push((parent.clone(), c));
                    break;
                }
            }
        }
    }
    found
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn no_two_modules_import_each_other_directly_or_in_a_loop() {
    let mut problems = vec![];
    for root in ROOTS {
        let mods = modules(&repo().join(root));
        assert!(mods.len() > 1, "{root}: no modules found");
        let edges = sibling_edges(&mods);
        for (parent, cycle) in cycles(&edges) {
            let hops: Vec<String> = cycle
                .windows(2)
                .map(|w| {
                    let file = &edges[&(parent.clone(), w[0].clone(), w[1].clone())];
                    format!(
                        "{} -> {} (in {})",
                        w[0],
                        w[1],
                        file.strip_prefix(repo()).unwrap_or(file).display()
                    )
                })
                .collect();
            problems.push(format!(
                "{root}, in `{}`: {}",
                if parent.is_empty() {
                    "crate".to_string()
                } else {
                    parent.join("::")
                },
                hops.join(", ")
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "import cycles:\n{}",
        problems.join("\n")
    );
}

#[test]
fn the_reader_finds_the_edges_and_cycles_it_must() {
    // The reader on a crate written for it: `a` uses `b` (through a braced use tree
    // and a deeper file), `b` uses `c`, `c` uses `a` by `super::`, and `d` names
    // `crate::a` only in a comment and a string. The cycle a -> b -> c -> a is found;
    // with `c`'s import gone it is not.
    let dir = std::env::temp_dir().join(format!("bd-layers-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("a")).unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.join(name), text).unwrap();
    write("lib.rs", "mod a;\nmod b;\nmod c;\nmod d;\n");
    write("a/mod.rs", "mod deep;\n");
    write("a/deep.rs", "use crate::{b::{Thing, other}, d};\n");
    write("b.rs", "pub fn f() { crate::c::g(); }\n");
    write(
        "c.rs",
        "use super::a;\n#[cfg(test)]\nmod helpers;\n#[cfg(test)]\nmod tests { use crate::d; }\n",
    );
    write(
        "d.rs",
        "// crate::a::x\nconst S: &str = \"crate::a::y\";\nfn q() { let c = '\"'; crate::b::f(); }\n",
    );
    let mods = modules(&dir.join("lib.rs"));
    let edges = sibling_edges(&mods);
    let names: BTreeSet<(String, String)> = edges
        .keys()
        .map(|(_, f, t)| (f.clone(), t.clone()))
        .collect();
    let want: BTreeSet<(String, String)> =
        [("a", "b"), ("a", "d"), ("b", "c"), ("c", "a"), ("d", "b")]
            .iter()
            .map(|(f, t)| (f.to_string(), t.to_string()))
            .collect();
    assert_eq!(names, want);
    let found = cycles(&edges);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].1, ["a", "b", "c", "a"]);
    write("c.rs", "pub fn g() {}\n");
    assert!(cycles(&sibling_edges(&modules(&dir.join("lib.rs")))).is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}
