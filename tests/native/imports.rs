//! No import cycle between files: in each crate of the workspace (the core, `crates/dp-lab-core`,
//! and the app, `src/`), the files and the `crate::`, `super::` and `self::` paths between them
//! form a graph without cycles, so that every file can be read after the files it uses.
//!
//! A file names another when a `use` or an inline path resolves to a module of that file (the
//! longest prefix of the path that is a module file). Two kinds of naming are structure, not use,
//! and are left out: the crate root's (it declares every module), and a module's `pub use` of its
//! own submodules (a re-export). Comments, strings and `#[cfg(test)]` modules are not read: a test
//! may use what it tests. A path relative to the module (`child::f`, as a parent names the
//! children it declares, a `#[path]` platform module among them) is structure too and is not
//! read: a module is read with its children, so a child's `super::` is a use and its parent's
//! `child::` is not.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The crates checked: their source root, relative to the workspace.
const CRATES: [&str; 2] = ["crates/dp-lab-core/src", "src"];

/// Entry points of other crates inside `src/` (the binaries and the GUI binary's boot), not modules of the library.
const NOT_MODULES: [&str; 3] = ["main.rs", "bin", "boot"];

type Module = Vec<String>;

/// A reference from one file to another, where it is written.
#[derive(Debug, Clone)]
struct Edge {
    to: PathBuf,
    line: usize,
}

fn sources(dir: &Path, rel: &str, out: &mut Vec<String>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<_> = entries.flatten().collect();
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = e.file_name().to_string_lossy().into_owned();
        let path = if rel.is_empty() { name.clone() } else { format!("{rel}/{name}") };
        if rel.is_empty() && NOT_MODULES.contains(&name.as_str()) {
            continue;
        }
        match e.file_type() {
            Ok(k) if k.is_dir() => sources(&e.path(), &path, out),
            Ok(_) if name.ends_with(".rs") => out.push(path),
            _ => {}
        }
    }
}

/// The module a file is: `lib.rs` the root, `a/mod.rs` and `a.rs` the module `a`.
fn module_of(rel: &str) -> Module {
    let stem = rel.trim_end_matches(".rs");
    let mut m: Module = stem.split('/').map(str::to_owned).collect();
    if m.last().is_some_and(|s| s == "mod" || s == "lib") {
        m.pop();
    }
    m
}

/// The code without comments, string and char literals (each replaced by spaces, newlines kept,
/// so that offsets keep their lines).
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to.min(b.len())] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    let mut i = 0;
    while i < b.len() {
        let rest = &b[i..];
        let end = if rest.starts_with(b"//") {
            i + rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len())
        } else if rest.starts_with(b"/*") {
            let mut depth = 0;
            let mut j = i;
            while j + 1 < b.len() {
                if &b[j..j + 2] == b"/*" {
                    depth += 1;
                    j += 2;
                } else if &b[j..j + 2] == b"*/" {
                    depth -= 1;
                    j += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    j += 1;
                }
            }
            j
        } else if rest.starts_with(b"r#") || rest.starts_with(b"r\"") {
            let hashes = rest[1..].iter().take_while(|&&c| c == b'#').count();
            let close: Vec<u8> = std::iter::once(b'"').chain(std::iter::repeat_n(b'#', hashes)).collect();
            let open = i + 1 + hashes + 1;
            let after = b[open.min(b.len())..].windows(close.len()).position(|w| w == close.as_slice());
            after.map_or(b.len(), |p| open + p + close.len())
        } else if rest[0] == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            j + 1
        } else if rest[0] == b'\'' && rest.len() > 2 && (rest[2] == b'\'' || rest[1] == b'\\') {
            // A char literal ('x', '\n', '\u{..}'); a lifetime ('a) has no closing quote next.
            i + 1 + rest[1..].iter().position(|&c| c == b'\'').map_or(rest.len() - 1, |p| p + 1)
        } else {
            i += 1;
            continue;
        };
        blank(&mut out, i, end);
        i = end.max(i + 1);
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The code with every `#[cfg(test)]` item blanked (its braces matched in the comment-free code).
fn without_tests(code: &str) -> String {
    let mut out = code.as_bytes().to_vec();
    let mut from = 0;
    while let Some(p) = code[from..].find("#[cfg(test)]") {
        let start = from + p;
        let Some(open) = code[start..].find(['{', ';']).map(|o| start + o) else { break };
        let mut end = open + 1;
        if code.as_bytes()[open] == b'{' {
            let mut depth = 0i32;
            for (k, c) in code[open..].bytes().enumerate() {
                depth += i32::from(c == b'{') - i32::from(c == b'}');
                if depth == 0 {
                    end = open + k + 1;
                    break;
                }
            }
        }
        for c in &mut out[start..end] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
        from = end;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Expands a use tree (`a::{b, c::{d, self}}`) into its paths.
fn expand(tree: &str) -> Vec<String> {
    let mut tree = tree.split_whitespace().collect::<Vec<_>>().join(" ");
    for sep in ["::", "{", "}", ","] {
        tree = tree.replace(&format!(" {sep}"), sep).replace(&format!("{sep} "), sep);
    }
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        let path = tree.split(" as ").next().unwrap_or_default();
        return vec![path.trim().trim_end_matches("::").to_owned()];
    };
    let prefix = &tree[..open];
    let inner = &tree[open + 1..tree.len().saturating_sub(1)];
    let (mut parts, mut depth, mut last) = (Vec::new(), 0, 0);
    for (k, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[last..k]);
                last = k + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[last..]);
    parts
        .into_iter()
        .filter(|p| !p.is_empty())
        .flat_map(|p| {
            expand(p).into_iter().map(move |s| {
                if s == "self" { prefix.trim_end_matches("::").to_owned() } else { format!("{prefix}{s}") }
            })
        })
        .collect()
}

/// The module a path means from `here` (`crate::`, `super::`, `self::`), or `None` for another crate's.
fn resolve(path: &str, here: &Module) -> Option<Module> {
    let mut segs = path.split("::").filter(|s| !s.is_empty()).peekable();
    let mut m: Module = match segs.peek().copied() {
        Some("crate") => {
            segs.next();
            Vec::new()
        }
        Some("super" | "self") => here.clone(),
        _ => return None,
    };
    for s in segs {
        match s {
            "super" => {
                m.pop()?;
            }
            "self" => {}
            "*" => break,
            s => m.push(s.to_owned()),
        }
    }
    Some(m)
}

/// The file a module path lands in: its longest prefix that is a module file.
fn file_of<'a>(m: &Module, files: &'a BTreeMap<Module, PathBuf>) -> Option<&'a PathBuf> {
    (0..=m.len()).rev().find_map(|n| files.get(&m[..n].to_vec()))
}

fn line_at(code: &str, offset: usize) -> usize {
    code[..offset].bytes().filter(|&c| c == b'\n').count() + 1
}

/// Every file's references to the other files of its crate.
fn graph(krate: &str) -> BTreeMap<PathBuf, Vec<Edge>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(krate);
    let mut rels = Vec::new();
    sources(&root, "", &mut rels);
    let files: BTreeMap<Module, PathBuf> =
        rels.iter().map(|r| (module_of(r), PathBuf::from(krate).join(r))).collect();
    let lib = PathBuf::from(krate).join("lib.rs");
    let mut edges = BTreeMap::new();
    for rel in &rels {
        let here = module_of(rel);
        let from = PathBuf::from(krate).join(rel);
        let Ok(text) = std::fs::read_to_string(root.join(rel)) else { continue };
        let code = without_tests(&code_only(&text));
        let mut out: Vec<Edge> = Vec::new();
        let mut add = |path: &str, offset: usize, reexport: bool| {
            let Some(m) = resolve(path, &here) else { return };
            let Some(to) = file_of(&m, &files) else { return };
            let own_submodule = m.len() > here.len() && m.starts_with(&here);
            if *to != from && *to != lib && from != lib && !(reexport && own_submodule) {
                out.push(Edge { to: to.clone(), line: line_at(&code, offset) });
            }
        };
        // `use` trees, whole.
        let mut uses = Vec::new();
        let mut from_at = 0;
        while let Some(p) = code[from_at..].find("use ") {
            let at = from_at + p;
            let before = code[..at].trim_end();
            let word_start = at == 0
                || !code.as_bytes()[at - 1].is_ascii_alphanumeric() && code.as_bytes()[at - 1] != b'_';
            let end = code[at..].find(';').map_or(code.len(), |e| at + e);
            if word_start {
                let reexport = before.ends_with("pub") || before.ends_with(')') && before.contains("pub(");
                for path in expand(&code[at + 4..end]) {
                    add(&path, at, reexport);
                }
                uses.push(at..end);
            }
            from_at = end.max(at + 4);
        }
        // Inline paths outside the `use` trees.
        let bytes = code.as_bytes();
        for key in ["crate::", "super::", "self::"] {
            let mut k = 0;
            while let Some(p) = code[k..].find(key) {
                let at = k + p;
                k = at + key.len();
                let boundary = at == 0
                    || !(bytes[at - 1].is_ascii_alphanumeric()
                        || bytes[at - 1] == b'_'
                        || bytes[at - 1] == b':');
                if !boundary || uses.iter().any(|r| r.contains(&at)) {
                    continue;
                }
                let len = code[at..]
                    .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':'))
                    .unwrap_or(code.len() - at);
                add(&code[at..at + len], at, false);
            }
        }
        edges.insert(from, out);
    }
    edges
}

/// The strongly connected components of more than one file (Tarjan's algorithm).
fn cycles(g: &BTreeMap<PathBuf, Vec<Edge>>) -> Vec<BTreeSet<PathBuf>> {
    struct Walk<'a> {
        g: &'a BTreeMap<PathBuf, Vec<Edge>>,
        index: BTreeMap<&'a PathBuf, usize>,
        low: BTreeMap<&'a PathBuf, usize>,
        stack: Vec<&'a PathBuf>,
        on: BTreeSet<&'a PathBuf>,
        out: Vec<BTreeSet<PathBuf>>,
    }
    fn visit<'a>(w: &mut Walk<'a>, v: &'a PathBuf) {
        let n = w.index.len();
        w.index.insert(v, n);
        w.low.insert(v, n);
        w.stack.push(v);
        w.on.insert(v);
        let g = w.g;
        for e in g.get(v).into_iter().flatten() {
            let Some((to, _)) = g.get_key_value(&e.to) else { continue };
            if !w.index.contains_key(to) {
                visit(w, to);
                let l = w.low[to].min(w.low[v]);
                w.low.insert(v, l);
            } else if w.on.contains(to) {
                let l = w.index[to].min(w.low[v]);
                w.low.insert(v, l);
            }
        }
        if w.low[v] == w.index[v] {
            let mut scc = BTreeSet::new();
            while let Some(u) = w.stack.pop() {
                w.on.remove(u);
                scc.insert(u.clone());
                if u == v {
                    break;
                }
            }
            if scc.len() > 1 {
                w.out.push(scc);
            }
        }
    }
    let mut w = Walk {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in g.keys() {
        if !w.index.contains_key(v) {
            visit(&mut w, v);
        }
    }
    w.out
}

/// A cycle's files and, for each, where it names the others in the cycle.
fn describe(g: &BTreeMap<PathBuf, Vec<Edge>>, scc: &BTreeSet<PathBuf>) -> String {
    let mut s = String::new();
    for f in scc {
        let named: Vec<String> = g[f]
            .iter()
            .filter(|e| scc.contains(&e.to))
            .map(|e| format!("{}:{} → {}", f.display(), e.line, e.to.display()))
            .collect();
        let mut seen = BTreeSet::new();
        for n in named {
            let key = n.split(" → ").nth(1).unwrap_or_default().to_owned();
            if seen.insert(key) {
                s.push_str(&format!("\n    {n}"));
            }
        }
    }
    s
}

#[test]
fn the_use_trees_expand_and_resolve_as_rustc_reads_them() {
    assert_eq!(expand("super::{a, b::{c, self}}"), ["super::a", "super::b::c", "super::b"]);
    assert_eq!(expand("crate::x::Y as Z"), ["crate::x::Y"]);
    let here: Module = vec!["thrusters".into(), "optimal".into()];
    assert_eq!(
        resolve("super::layout::N", &here),
        Some(vec!["thrusters".into(), "layout".into(), "N".into()])
    );
    assert_eq!(resolve("crate::edit::Key", &here), Some(vec!["edit".into(), "Key".into()]));
    assert_eq!(resolve("nalgebra::Matrix3", &here), None);
    let code = code_only("let s = \"use crate::a;\"; // use super::b\nuse super::c; let c = '\\'';");
    assert!(!code.contains("crate::a") && !code.contains("super::b") && code.contains("super::c"), "{code}");
}

#[test]
fn no_import_cycle_between_the_files_of_a_crate() {
    let mut found = Vec::new();
    for krate in CRATES {
        let g = graph(krate);
        assert!(g.len() > 10, "{krate}: only {} files read", g.len());
        for scc in cycles(&g) {
            found.push(format!("  {} files:{}", scc.len(), describe(&g, &scc)));
        }
    }
    assert!(found.is_empty(), "import cycles between files:\n{}", found.join("\n"));
}
