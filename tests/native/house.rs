//! The tree's house rules, checked on every file the project tracks:
//!
//! 1. No file speaks of the process that made it: no text or file name names a session, a stop,
//!    an issue, a task or a helper by number (the pattern below); comments keep the technical
//!    reason, history lives in git.
//! 2. No Rust source under `src/` or `crates/` is over [`MAX_FILE_LINES`] lines.
//! 3. No function is over 80 lines of code: clippy's `too_many_lines` (rustc's parser counts the
//!    lines of a body that hold code, not its blank or comment lines), turned on for every crate
//!    and target of the workspace in Cargo.toml with its threshold in clippy.toml, and denied by
//!    the builds through `scripts/with-clippy.sh` (check.sh's clippy steps). Checked here: that
//!    both settings are still there.
//!
//! Every offender is reported with `path:line`, all at once. The files are `git ls-files` when git
//! is there (a checkout), else the tree without build outputs (`target/`, `node_modules/`,
//! `dist/`, `.git/`, `web/out/`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The most lines a Rust source file may have.
const MAX_FILE_LINES: usize = 500;
/// The most lines of code a function may have (clippy's `too-many-lines-threshold`).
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

/// The function-length rule is clippy's: `too_many_lines` warned for the whole workspace (every
/// crate's `[lints] workspace = true`; warnings are denied in the clippy builds) at a threshold of
/// [`MAX_FN_LINES`].
#[test]
fn functions_over_80_lines_are_refused_by_clippy() {
    let read = |rel: &str| read_text(rel).unwrap_or_else(|| panic!("{rel} is readable text"));
    let lints = read("Cargo.toml");
    let threshold = read("clippy.toml");
    let table = lints.split("[workspace.lints.clippy]").nth(1).unwrap_or_default();
    let table = table.split("\n[").next().unwrap_or_default();
    assert!(
        table.lines().any(|l| l.split('#').next().unwrap_or_default().trim() == r#"too_many_lines = "warn""#),
        "Cargo.toml's [workspace.lints.clippy] lost `too_many_lines = \"warn\"`"
    );
    let setting = format!("too-many-lines-threshold = {MAX_FN_LINES}");
    assert!(threshold.lines().any(|l| l.trim() == setting), "clippy.toml lost `{setting}`");
    for member in ["crates/dp-lab-core/Cargo.toml", "crates/dp-lab-compute/Cargo.toml"] {
        let text = read(member);
        assert!(
            text.split("[lints]").nth(1).is_some_and(|t| t.trim_start().starts_with("workspace = true")),
            "{member} does not take the workspace's lints"
        );
    }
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
}
