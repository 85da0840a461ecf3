//! The tree's house rules, checked on every file the project tracks:
//!
//! 1. No file speaks of the process that made it: no text or file name names a session, a stop,
//!    an issue, a task or a helper by number (the pattern below); comments keep the technical
//!    reason, history lives in git.
//! 2. No Rust source under `src/` or `crates/` is over [`MAX_FILE_LINES`] lines.
//! 3. No function there is over [`MAX_FN_LINES`] lines.
//!
//! Every offender is reported with `path:line`, all at once. The files are `git ls-files` when git
//! is there (a checkout), else the tree without build outputs (`target/`, `node_modules/`,
//! `dist/`, `.git/`, `web/out/`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The most lines a Rust source file may have.
const MAX_FILE_LINES: usize = 500;
/// The most lines a function may span, from its `fn` line to its closing brace.
const MAX_FN_LINES: usize = 80;

/// The words that name a step of the process when a number follows them.
const PROCESS_WORDS: [&str; 5] = ["session", "stop", "issue", "task", "helper"];

/// Directories that hold build outputs or other tools' state, skipped when walking the tree.
const SKIPPED_DIRS: [&str; 5] = ["target", "node_modules", "dist", ".git", "web/out"];

pub(crate) fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The project's files, relative to the root: tracked by git, or found by walking the tree.
pub(crate) fn project_files() -> Vec<String> {
    let git = Command::new("git").arg("-C").arg(root()).args(["ls-files", "-z"]).output();
    if let Ok(out) = git
        && out.status.success()
        && !out.stdout.is_empty()
    {
        return out
            .stdout
            .split(|&b| b == 0)
            .filter(|p| !p.is_empty())
            .map(|p| String::from_utf8_lossy(p).into_owned())
            .filter(|p| root().join(p).is_file())
            .collect();
    }
    let mut files = Vec::new();
    walk(&root(), "", &mut files);
    files.sort();
    files
}

fn walk(dir: &Path, rel: &str, files: &mut Vec<String>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = if rel.is_empty() { name } else { format!("{rel}/{name}") };
        let Ok(kind) = entry.file_type() else { continue };
        if kind.is_dir() {
            if !SKIPPED_DIRS.contains(&path.as_str())
                && !SKIPPED_DIRS.contains(&entry.file_name().to_string_lossy().as_ref())
            {
                walk(&entry.path(), &path, files);
            }
        } else if kind.is_file() {
            files.push(path);
        }
    }
}

/// Where `text` names a process step: one of [`PROCESS_WORDS`] (any case, a plural `s` allowed),
/// not preceded by a letter or digit, then optional blanks (or, in a file name, `_`, `-`, `.`),
/// an optional `#` and a digit — `(?i)\b(session|stop|issue|task|helper)s?\s*#?\d`. The word
/// alone is not flagged ("the app's session", "a stop-band", `src/session.rs`): only a number
/// makes it a ticket. Returns the byte offset of each match.
fn process_mentions(text: &str, separators: &[u8]) -> Vec<usize> {
    let lower = text.to_ascii_lowercase();
    let bytes = lower.as_bytes();
    let mut found = Vec::new();
    for word in PROCESS_WORDS {
        let mut from = 0;
        while let Some(at) = lower[from..].find(word) {
            let start = from + at;
            from = start + word.len();
            if start > 0
                && (bytes[start - 1].is_ascii_alphanumeric()
                    || bytes[start - 1] == b'_' && separators.is_empty())
            {
                continue;
            }
            let mut i = start + word.len();
            if bytes.get(i) == Some(&b's') {
                i += 1;
            }
            while bytes.get(i).is_some_and(|b| b.is_ascii_whitespace() || separators.contains(b)) {
                i += 1;
            }
            if bytes.get(i) == Some(&b'#') {
                i += 1;
            }
            if bytes.get(i).is_some_and(u8::is_ascii_digit) {
                found.push(start);
            }
        }
    }
    found.sort_unstable();
    found
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset].bytes().filter(|&b| b == b'\n').count() + 1
}

/// The text of a file, or `None` for a binary (not UTF-8) one.
fn read_text(rel: &str) -> Option<String> {
    std::fs::read(root().join(rel)).ok().and_then(|b| String::from_utf8(b).ok())
}

fn is_checked_source(rel: &str) -> bool {
    (rel.starts_with("src/") || rel.starts_with("crates/")) && rel.ends_with(".rs")
}

/// Whether a trimmed line starts a function item: optional `pub` / `pub(...)`, then any of
/// `const`, `async`, `unsafe`, `extern "…"`, then `fn ` (so `fn` in a comment, a string, a
/// closure or a type `fn(f64) -> f64` does not count).
fn starts_fn(trimmed: &str) -> bool {
    let mut s = trimmed;
    if let Some(rest) = s.strip_prefix("pub") {
        if let Some(after) = rest.strip_prefix('(') {
            match after.find(')') {
                Some(close) => s = after[close + 1..].trim_start(),
                None => return false,
            }
        } else if rest.starts_with(' ') {
            s = rest.trim_start();
        }
    }
    loop {
        let before = s;
        for q in ["const ", "async ", "unsafe "] {
            if let Some(rest) = s.strip_prefix(q) {
                s = rest.trim_start();
            }
        }
        if let Some(rest) = s.strip_prefix("extern ") {
            s = rest.trim_start();
            if let Some(abi) = s.strip_prefix('"') {
                s = abi.split_once('"').map_or("", |(_, r)| r).trim_start();
            }
        }
        if s == before {
            break;
        }
    }
    s.starts_with("fn ")
}

/// The braces of Rust code as (byte offset, +1 for `{` / −1 for `}`), skipping comments, string
/// and character literals (raw strings included) so that a `"{"` or a `'}'` is not counted.
fn braces(code: &str) -> Vec<(usize, i32)> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let mut depth = 1;
                i += 2;
                while i < b.len() && depth > 0 {
                    if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
                        depth += 1;
                        i += 1;
                    } else if b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
                        depth -= 1;
                        i += 1;
                    }
                    i += 1;
                }
                continue;
            }
            b'r' if (b.get(i + 1) == Some(&b'"') || b.get(i + 1) == Some(&b'#'))
                && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) =>
            {
                let hashes = b[i + 1..].iter().take_while(|&&c| c == b'#').count();
                if b.get(i + 1 + hashes) == Some(&b'"') {
                    let close: Vec<u8> =
                        std::iter::once(b'"').chain(std::iter::repeat_n(b'#', hashes)).collect();
                    let body = i + 2 + hashes;
                    i = b[body..]
                        .windows(close.len())
                        .position(|w| w == close.as_slice())
                        .map_or(b.len(), |p| body + p + close.len());
                    continue;
                }
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'\'' => {
                // A character literal ('x', '\n', '\u{..}') or a lifetime ('a): only the former is
                // skipped whole.
                if b.get(i + 1) == Some(&b'\\') {
                    i += 3;
                    while i < b.len() && b[i] != b'\'' {
                        i += 1;
                    }
                } else if let Some(len) = code[i + 1..].chars().next().map(char::len_utf8)
                    && b.get(i + 1 + len) == Some(&b'\'')
                {
                    i += 1 + len;
                }
            }
            b'{' => out.push((i, 1)),
            b'}' => out.push((i, -1)),
            _ => {}
        }
        i += 1;
    }
    out
}

/// Whether a signature ends in `;` before its body would open (a `;` inside `[u8; 3]` does not).
fn declares_only(signature: &str) -> bool {
    let mut depth = 0i32;
    for c in signature.chars() {
        match c {
            '[' | '(' => depth += 1,
            ']' | ')' => depth -= 1,
            ';' if depth == 0 => return true,
            _ => {}
        }
    }
    false
}

/// The functions of a Rust file longer than [`MAX_FN_LINES`]: (first line, lines, signature).
/// Heuristic: a function starts on a line for which [`starts_fn`] holds; its body is the first
/// `{` after it (a `;` first means no body: a trait method's declaration) up to the matching `}`
/// counted by [`braces`]. Its length is the number of lines from the `fn` line to that `}`.
fn long_functions(code: &str) -> Vec<(usize, usize, String)> {
    let braces = braces(code);
    let mut long = Vec::new();
    let mut offset = 0;
    for (index, line) in code.split_inclusive('\n').enumerate() {
        let start = offset;
        offset += line.len();
        let trimmed = line.trim_start();
        if !starts_fn(trimmed) {
            continue;
        }
        let Some(open) = braces.iter().position(|&(at, d)| at >= start && d == 1) else { continue };
        if declares_only(&code[start..braces[open].0]) {
            continue;
        }
        let mut depth = 0;
        let close = braces[open..].iter().find(|&&(_, d)| {
            depth += d;
            depth == 0
        });
        let Some(&(end, _)) = close else { continue };
        let lines = line_of(code, end) - index;
        if lines > MAX_FN_LINES {
            long.push((index + 1, lines, trimmed.trim_end().chars().take(80).collect()));
        }
    }
    long
}

#[test]
fn no_file_names_a_session_a_stop_an_issue_a_task_or_a_helper() {
    let mut offenders = Vec::new();
    for rel in project_files() {
        if !process_mentions(&rel, b"_-.").is_empty() {
            offenders.push(format!("{rel}: the file name"));
        }
        let Some(text) = read_text(&rel) else { continue };
        for at in process_mentions(&text, b"") {
            let line = line_of(&text, at);
            let excerpt: String = text[at..].chars().take_while(|&c| c != '\n').take(40).collect();
            offenders.push(format!("{rel}:{line}: \"{excerpt}\""));
        }
    }
    assert!(
        offenders.is_empty(),
        "{} places name a process step (say the technical reason instead):\n{}",
        offenders.len(),
        offenders.join("\n")
    );
}

#[test]
fn no_rust_source_is_over_500_lines() {
    let mut offenders = Vec::new();
    for rel in project_files().into_iter().filter(|r| is_checked_source(r)) {
        let Some(text) = read_text(&rel) else { continue };
        let lines = text.lines().count();
        if lines > MAX_FILE_LINES {
            offenders.push(format!("{rel}:1: {lines} lines"));
        }
    }
    assert!(
        offenders.is_empty(),
        "{} files over {MAX_FILE_LINES} lines (split them along their seams):\n{}",
        offenders.len(),
        offenders.join("\n")
    );
}

#[test]
fn no_function_is_over_80_lines() {
    let mut offenders = Vec::new();
    for rel in project_files().into_iter().filter(|r| is_checked_source(r)) {
        let Some(text) = read_text(&rel) else { continue };
        for (line, lines, signature) in long_functions(&text) {
            offenders.push(format!("{rel}:{line}: {lines} lines: {signature}"));
        }
    }
    assert!(
        offenders.is_empty(),
        "{} functions over {MAX_FN_LINES} lines (name their steps as functions):\n{}",
        offenders.len(),
        offenders.join("\n")
    );
}

/// The checks themselves, on made-up text: they must flag what they claim and nothing else.
mod checks {
    use super::*;

    #[test]
    fn process_words_need_a_number() {
        // The flagged texts are built at run time, so that this file does not flag itself.
        let flagged = |s: &str| !process_mentions(s, b"").is_empty();
        let numbered = |word: &str, between: &str, n: u32| format!("{word}{between}{n}");
        for text in [
            numbered("Issue", " ", 12),
            numbered("the issues", " ", 9),
            numbered("(SESSION", " ", 8),
            numbered("stop", " #", 19),
            numbered("tasks", "\t", 3),
            numbered("helper", "", 2),
        ] {
            assert!(flagged(&text), "{text}");
        }
        for text in
            ["the app's session", "a stop-band", "stop", "reissue 3", "tissue 1", "task list", "helpers"]
        {
            assert!(!flagged(text), "{text}");
        }
        let in_name = |s: &str| !process_mentions(s, b"_-.").is_empty();
        assert!(in_name(&numbered("tests/golden/saved_scenario_session", "", 6)));
        assert!(in_name(&numbered("notes/issue", "-", 12)));
        assert!(!in_name("src/session.rs") && !in_name("src/app/sessions_view.rs"));
    }

    #[test]
    fn a_long_function_is_measured_from_fn_to_its_brace() {
        let body = |n: usize| (0..n).map(|i| format!("    let x{i} = '{{'; // }}\n")).collect::<String>();
        let code = format!(
            "/// fn in a comment {{\npub(crate) const fn short() -> u8 {{\n    1\n}}\n\npub fn long<'a>(s: &'a str) {{\n    let t = \"}}\";\n{}}}\ntrait T {{\n    fn declared(&self);\n}}\n",
            body(80)
        );
        let long = long_functions(&code);
        assert_eq!(long.len(), 1, "{long:?}");
        let (line, lines, signature) = &long[0];
        assert_eq!((*line, *lines), (6, 83), "{signature}");
        assert!(signature.starts_with("pub fn long"));
        assert!(starts_fn("pub(super) async fn f() {") && starts_fn("unsafe extern \"C\" fn g() {"));
        assert!(!starts_fn("let f: fn(f64) -> f64 = g;") && !starts_fn("// fn h() {"));
    }
}
