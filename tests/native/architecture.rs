//! ARCHITECTURE.md is true of the tree: every file or folder it names in backticks is one the
//! project tracks, and every type, function or constant it names (a `CamelCase` or `snake_case`
//! word) is still spelt somewhere in the sources. A rename or a removal that leaves the map
//! behind fails here, naming the word and its line.

use std::collections::BTreeSet;

use crate::house::{project_files, root};

/// Paths the map names that are build outputs, not tracked files.
const OUTPUTS: [&str; 3] = ["dist/", "web/out/", "target/"];

/// The extensions that make a backticked word a file's path.
const FILE_EXTENSIONS: [&str; 10] =
    [".rs", ".md", ".mjs", ".js", ".sh", ".toml", ".py", ".html", ".json", ".tsv"];

/// The extensions of the files whose words a named identifier may be found in.
const SOURCE_EXTENSIONS: [&str; 8] = [".rs", ".mjs", ".js", ".sh", ".toml", ".py", ".html", ".yml"];

fn is_path(token: &str) -> bool {
    token.ends_with('/') || FILE_EXTENSIONS.iter().any(|e| token.ends_with(e))
}

/// A word worth checking: a type-like `CamelCase` word of three letters or more, or a
/// `snake_case` word with an inner underscore (a function, a field, a constant).
fn is_checked_identifier(word: &str) -> bool {
    let first_upper = word.chars().next().is_some_and(|c| c.is_ascii_uppercase());
    let camel = first_upper && word.len() > 2 && word.chars().any(|c| c.is_ascii_lowercase());
    let snake = word.len() > 3 && word.trim_matches('_').contains('_');
    camel || snake
}

fn identifiers(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| w.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_'))
}

/// Whether `path` (a file, a folder ending in `/`, or a glob's folder) is in the tree.
fn names_a_tracked_path(path: &str, files: &[String], folders: &BTreeSet<String>) -> bool {
    let path = path.trim_start_matches("./");
    let path = match path.find('*') {
        Some(star) => &path[..path[..star].rfind('/').map_or(0, |s| s + 1)],
        None => path,
    };
    if path.is_empty() || OUTPUTS.iter().any(|o| path.starts_with(o)) {
        return true;
    }
    let ends = |p: &str| p == path || p.ends_with(&format!("/{path}"));
    files.iter().any(|f| ends(f)) || folders.iter().any(|d| ends(d))
}

#[test]
fn architecture_md_names_only_files_and_words_the_tree_has() {
    let files = project_files();
    let folders: BTreeSet<String> =
        files.iter().flat_map(|f| f.match_indices('/').map(move |(i, _)| f[..=i].to_string())).collect();
    let mut words = BTreeSet::new();
    for f in files.iter().filter(|f| SOURCE_EXTENSIONS.iter().any(|e| f.ends_with(e))) {
        let text = std::fs::read_to_string(root().join(f)).unwrap_or_default();
        words.extend(identifiers(&text).map(str::to_string));
    }
    let map = std::fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md is readable");
    let mut stale = Vec::new();
    for (n, line) in map.lines().enumerate() {
        for token in line.split('`').skip(1).step_by(2) {
            if is_path(token) {
                if !token.contains(' ') && !names_a_tracked_path(token, &files, &folders) {
                    stale.push(format!("ARCHITECTURE.md:{}: no file `{token}`", n + 1));
                }
                continue;
            }
            for word in identifiers(token).filter(|w| is_checked_identifier(w)) {
                if !words.contains(word) {
                    stale.push(format!("ARCHITECTURE.md:{}: `{word}` (in `{token}`) is in no source", n + 1));
                }
            }
        }
    }
    assert!(stale.is_empty(), "ARCHITECTURE.md names what the tree no longer has:\n{}", stale.join("\n"));
}

#[test]
fn the_check_finds_a_renamed_type_and_a_removed_file() {
    let files = vec!["src/app/mod.rs".to_string(), "web/tests/lab.mjs".to_string()];
    let folders: BTreeSet<String> = ["src/", "src/app/", "web/", "web/tests/"].map(String::from).into();
    assert!(names_a_tracked_path("app/mod.rs", &files, &folders));
    assert!(names_a_tracked_path("tests/*.spec.mjs", &files, &folders));
    assert!(names_a_tracked_path("dist/compute/", &files, &folders));
    assert!(!names_a_tracked_path("app/layout_report.rs", &files, &folders));
    assert!(!names_a_tracked_path("src/web_api/", &files, &folders));
    assert!(is_checked_identifier("Edits") && is_checked_identifier("side_width"));
    assert!(!is_checked_identifier("ui") && !is_checked_identifier("T"));
}
