//! The engine's modules form no cycle: at every level of `src/` (the crate's parts, the files
//! of a part, the files of a sub-folder), the modules side by side depend on each other in one
//! direction only, so that each part of the model can be read, tested and replaced on its own
//! (docs/architecture.md). A folder's front (`lib.rs`, `mod.rs`) declares and re-exports its
//! children and is not one of them; test code (`#[cfg(test)]` to the end of a file, `tests.rs`)
//! is not counted.
//!
//! The dependencies are read from the source text: every `use` tree and every path that starts
//! with `crate`, `super` or `self`, resolved to the deepest module it names, re-exports of a
//! front followed to where the item is defined.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// A module path, e.g. `["dynamics", "passage"]`; the crate root is empty.
type ModPath = Vec<String>;

struct Source {
    /// The module the file defines.
    module: ModPath,
    /// The file, relative to `src/`.
    file: String,
    /// Code tokens, comments, string contents and test code removed.
    tokens: Vec<String>,
}

/// The source files under `dir` as (path relative to `dir`, contents).
fn read_tree(dir: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p
                    .strip_prefix(dir)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.push((rel, std::fs::read_to_string(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// The module a file defines (`a/b.rs` and `a/b/mod.rs` define `a::b`); None for test files.
fn module_of(file: &str) -> Option<ModPath> {
    let parts: Vec<&str> = file.trim_end_matches(".rs").split('/').collect();
    let (last, dirs) = parts.split_last().unwrap();
    if *last == "tests" {
        return None;
    }
    let mut m: ModPath = dirs.iter().map(|s| s.to_string()).collect();
    if *last != "mod" && !(dirs.is_empty() && *last == "lib") {
        m.push(last.to_string());
    }
    Some(m)
}

/// The code without comments, string and character literals, and without the test code from
/// the first line that starts with `#[cfg(test)]` to the end.
fn code_of(src: &str) -> String {
    let src = match src.lines().position(|l| l.starts_with("#[cfg(test)]")) {
        Some(n) => src.lines().take(n).collect::<Vec<_>>().join("\n"),
        None => src.to_string(),
    };
    let c: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(c.len());
    let mut i = 0;
    while i < c.len() {
        match c[i] {
            '/' if c.get(i + 1) == Some(&'/') => {
                while i < c.len() && c[i] != '\n' {
                    i += 1;
                }
            }
            '/' if c.get(i + 1) == Some(&'*') => {
                let mut depth = 0;
                while i < c.len() {
                    if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                        depth += 1;
                        i += 2;
                    } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
            }
            'r' if (c.get(i + 1) == Some(&'"') || c.get(i + 1) == Some(&'#'))
                && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_')) =>
            {
                // raw string r"..." or r#"..."#
                let mut j = i + 1;
                let mut hashes = 0;
                while c.get(j) == Some(&'#') {
                    hashes += 1;
                    j += 1;
                }
                if c.get(j) != Some(&'"') {
                    out.push(c[i]);
                    i += 1;
                    continue;
                }
                j += 1;
                loop {
                    if j >= c.len() {
                        break;
                    }
                    if c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')) {
                        j += 1 + hashes;
                        break;
                    }
                    j += 1;
                }
                out.push_str("\"\"");
                i = j;
            }
            '"' => {
                i += 1;
                while i < c.len() && c[i] != '"' {
                    if c[i] == '\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i += 1;
                out.push_str("\"\"");
            }
            '\'' => {
                // a character literal ('x', '\n', '\u{..}') or a lifetime ('a)
                if c.get(i + 1) == Some(&'\\') {
                    let mut j = i + 2;
                    while j < c.len() && c[j] != '\'' {
                        j += 1;
                    }
                    i = j + 1;
                } else if c.get(i + 2) == Some(&'\'') {
                    i += 3;
                } else {
                    out.push('\'');
                    i += 1;
                }
            }
            ch => {
                out.push(ch);
                i += 1;
            }
        }
    }
    out
}

/// Identifiers, `::` and the punctuation of use trees, as tokens.
fn tokens_of(code: &str) -> Vec<String> {
    let c: Vec<char> = code.chars().collect();
    let mut t = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if c[i].is_alphabetic() || c[i] == '_' {
            let s = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            t.push(c[s..i].iter().collect());
        } else if c[i] == ':' && c.get(i + 1) == Some(&':') {
            t.push("::".into());
            i += 2;
        } else if "{},;*".contains(c[i]) {
            t.push(c[i].to_string());
            i += 1;
        } else if c[i].is_whitespace() {
            i += 1;
        } else {
            t.push(c[i].to_string());
            i += 1;
        }
    }
    t
}

/// The paths of a use tree starting at token `i` (after `use`), each with the name it binds
/// (the last segment or its `as` alias); returns them and the index after the closing `;`.
fn use_tree(
    t: &[String],
    mut i: usize,
    prefix: &[String],
    out: &mut Vec<(ModPath, String)>,
) -> usize {
    let mut path = prefix.to_vec();
    loop {
        match t.get(i).map(String::as_str) {
            Some("{") => {
                i += 1;
                loop {
                    i = use_tree(t, i, &path, out);
                    match t.get(i).map(String::as_str) {
                        Some(",") => {
                            i += 1;
                            if t.get(i).map(String::as_str) == Some("}") {
                                return i + 1;
                            }
                        }
                        Some("}") => return i + 1,
                        _ => return i,
                    }
                }
            }
            Some("*") => {
                out.push((path, "*".into()));
                return i + 1;
            }
            Some("::") => i += 1,
            Some(s) if s.chars().all(|ch| ch.is_alphanumeric() || ch == '_') => {
                path.push(s.to_string());
                i += 1;
                if t.get(i).map(String::as_str) == Some("as") {
                    let alias = t.get(i + 1).cloned().unwrap_or_default();
                    out.push((path, alias));
                    return i + 2;
                }
                if t.get(i).map(String::as_str) != Some("::") {
                    let name = path.last().cloned().unwrap_or_default();
                    out.push((path, name));
                    return i;
                }
            }
            _ => return i,
        }
    }
}

/// Every path a file names: its use trees (with the names they bind, for re-exports) and the
/// paths in its code that start with `crate`, `super` or `self`.
fn paths_of(t: &[String]) -> (Vec<(ModPath, String)>, Vec<ModPath>) {
    let mut uses = Vec::new();
    let mut paths = Vec::new();
    let mut i = 0;
    while i < t.len() {
        if t[i] == "use" {
            i = use_tree(t, i + 1, &[], &mut uses);
            continue;
        }
        if (t[i] == "crate" || t[i] == "super" || t[i] == "self")
            && t.get(i + 1).map(String::as_str) == Some("::")
            && (i == 0 || t[i - 1] != "::")
        {
            let mut p = vec![t[i].clone()];
            let mut j = i + 1;
            while t.get(j).map(String::as_str) == Some("::")
                && t.get(j + 1)
                    .is_some_and(|s| s.chars().all(|ch| ch.is_alphanumeric() || ch == '_'))
            {
                p.push(t[j + 1].clone());
                j += 2;
            }
            paths.push(p);
            i = j;
            continue;
        }
        i += 1;
    }
    (uses, paths)
}

struct Crate {
    sources: Vec<Source>,
    modules: BTreeSet<ModPath>,
    /// Per front module, the names it re-exports and the paths they come from (resolved).
    reexports: BTreeMap<ModPath, BTreeMap<String, ModPath>>,
}

impl Crate {
    fn new(files: &[(String, String)]) -> Crate {
        let mut sources = Vec::new();
        for (file, text) in files {
            if let Some(module) = module_of(file) {
                sources.push(Source {
                    module,
                    file: file.clone(),
                    tokens: tokens_of(&code_of(text)),
                });
            }
        }
        let modules: BTreeSet<ModPath> = sources.iter().map(|s| s.module.clone()).collect();
        let mut c = Crate {
            sources,
            modules,
            reexports: BTreeMap::new(),
        };
        let mut re = BTreeMap::new();
        for s in &c.sources {
            let (uses, _) = paths_of(&s.tokens);
            let mut names = BTreeMap::new();
            for (p, name) in uses {
                if let Some(abs) = c.absolute(&s.module, &p) {
                    names.insert(name, abs);
                }
            }
            re.insert(s.module.clone(), names);
        }
        c.reexports = re;
        c
    }

    /// The absolute path of `p` as written in module `m`; None for another crate's path.
    fn absolute(&self, m: &ModPath, p: &[String]) -> Option<ModPath> {
        let mut base: ModPath;
        let mut rest = p;
        match p.first().map(String::as_str) {
            Some("crate") => {
                base = Vec::new();
                rest = &p[1..];
            }
            Some("self") => {
                base = m.clone();
                rest = &p[1..];
            }
            Some("super") => {
                base = m.clone();
                while rest.first().map(String::as_str) == Some("super") {
                    base.pop()?;
                    rest = &rest[1..];
                }
            }
            Some(first) => {
                let mut child = m.clone();
                child.push(first.to_string());
                if !self.modules.contains(&child) {
                    return None; // std, faer, ... or an item of this module
                }
                base = m.clone();
            }
            None => return None,
        }
        base.extend(rest.iter().cloned());
        Some(base)
    }

    /// The module that defines what `abs` names: its deepest module prefix, through the
    /// re-exports of a front.
    fn target(&self, abs: &ModPath, depth: usize) -> ModPath {
        let mut k = abs.len();
        while k > 0 && !self.modules.contains(&abs[..k]) {
            k -= 1;
        }
        let m = abs[..k].to_vec();
        if depth < 8 && k < abs.len() {
            if let Some(src) = self.reexports.get(&m).and_then(|r| r.get(&abs[k])) {
                let mut via = src.clone();
                via.extend(abs[k + 1..].iter().cloned());
                if &via != abs {
                    return self.target(&via, depth + 1);
                }
            }
        }
        m
    }

    /// Per folder (module path of its front), the edges between its children: (from, to) →
    /// the files and paths that make it.
    fn levels(&self) -> BTreeMap<ModPath, BTreeMap<(String, String), Vec<String>>> {
        let mut levels: BTreeMap<ModPath, BTreeMap<(String, String), Vec<String>>> =
            BTreeMap::new();
        for s in &self.sources {
            let (uses, paths) = paths_of(&s.tokens);
            let all = uses.into_iter().map(|(p, _)| p).chain(paths);
            for p in all {
                let Some(abs) = self.absolute(&s.module, &p) else {
                    continue;
                };
                let t = self.target(&abs, 0);
                let f = &s.module;
                let k = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
                if k == f.len() || k == t.len() {
                    continue; // a front and its own children, or a module and its ancestors
                }
                levels
                    .entry(f[..k].to_vec())
                    .or_default()
                    .entry((f[k].clone(), t[k].clone()))
                    .or_default()
                    .push(format!("{} names {}", s.file, p.join("::")));
            }
        }
        levels
    }
}

/// The cycles of each level, in words; empty when there is none.
fn cycles(files: &[(String, String)]) -> Vec<String> {
    let c = Crate::new(files);
    let mut found = Vec::new();
    for (level, edges) in c.levels() {
        let mut next: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
        for (a, b) in edges.keys() {
            next.entry(a).or_default().push(b);
        }
        // depth-first search; a grey node met again closes a cycle
        let mut colour: BTreeMap<&str, u8> = BTreeMap::new();
        let mut stack: Vec<&str> = Vec::new();
        fn visit<'a>(
            n: &'a str,
            next: &BTreeMap<&'a str, Vec<&'a str>>,
            colour: &mut BTreeMap<&'a str, u8>,
            stack: &mut Vec<&'a str>,
            out: &mut Vec<Vec<&'a str>>,
        ) {
            colour.insert(n, 1);
            stack.push(n);
            for &m in next.get(n).map(Vec::as_slice).unwrap_or(&[]) {
                match colour.get(m).copied().unwrap_or(0) {
                    0 => visit(m, next, colour, stack, out),
                    1 => {
                        let at = stack.iter().position(|&x| x == m).unwrap();
                        let mut cyc = stack[at..].to_vec();
                        cyc.push(m);
                        out.push(cyc);
                    }
                    _ => {}
                }
            }
            stack.pop();
            colour.insert(n, 2);
        }
        let mut out = Vec::new();
        let nodes: Vec<&str> = next.keys().copied().collect();
        for n in nodes {
            if colour.get(n).copied().unwrap_or(0) == 0 {
                visit(n, &next, &mut colour, &mut stack, &mut out);
            }
        }
        for cyc in out {
            let mut why = Vec::new();
            for w in cyc.windows(2) {
                let ev = &edges[&(w[0].to_string(), w[1].to_string())];
                why.push(format!("{} -> {} ({})", w[0], w[1], ev[0]));
            }
            let at = if level.is_empty() {
                "crate".to_string()
            } else {
                format!("crate::{}", level.join("::"))
            };
            found.push(format!("in {at}: {}", why.join("; ")));
        }
    }
    found
}

fn engine_sources() -> Vec<(String, String)> {
    read_tree(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"))
}

#[test]
fn the_engine_has_no_module_cycle() {
    let found = cycles(&engine_sources());
    assert!(found.is_empty(), "module cycles:\n{}", found.join("\n"));
}

#[test]
fn the_reader_sees_the_dependencies_the_engine_has() {
    // the check above would pass on a reader that finds nothing: it must find the parts'
    // known dependencies, through `use` trees, inline paths and re-exports
    let c = Crate::new(&engine_sources());
    let top = &c.levels()[&Vec::<String>::new()];
    for (a, b) in [
        ("dynamics", "track"),
        ("dynamics", "vehicle"),
        ("dynamics", "creep"),
        ("wear", "dynamics"),
        ("geometry", "rolling_contact"),
        ("track", "scenario"),
        ("creep", "rolling_contact"),
    ] {
        assert!(
            top.contains_key(&(a.to_string(), b.to_string())),
            "{a} -> {b} not seen"
        );
    }
}

#[test]
fn a_cycle_is_found_and_named() {
    let files = vec![
        (
            "lib.rs".to_string(),
            "pub mod a;\npub mod b;\npub use b::Thing;\n".to_string(),
        ),
        (
            "a/mod.rs".to_string(),
            "//! crate::b::nothing in a comment\npub mod x;\npub mod y;\n".to_string(),
        ),
        (
            "a/x.rs".to_string(),
            "use super::y::Y;\npub struct X;\n".to_string(),
        ),
        (
            "a/y.rs".to_string(),
            "pub struct Y(crate::a::x::X);\n#[cfg(test)]\nmod tests { use crate::b::B; }\n"
                .to_string(),
        ),
        (
            "b.rs".to_string(),
            "use crate::{a::{x::X}};\npub struct Thing; fn f() -> X { todo!() }\n".to_string(),
        ),
        ("c.rs".to_string(), "fn g(_: crate::Thing) {}\n".to_string()),
    ];
    let found = cycles(&files);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].starts_with("in crate::a: x -> y"), "{found:?}");
    // c depends on b through the root's re-export; b on a: no cycle at the top
    let c = Crate::new(&files);
    let top = &c.levels()[&Vec::<String>::new()];
    assert!(top.contains_key(&("c".to_string(), "b".to_string())));
    assert!(top.contains_key(&("b".to_string(), "a".to_string())));
    assert!(
        !top.contains_key(&("a".to_string(), "b".to_string())),
        "comments and test code are not code"
    );
}
