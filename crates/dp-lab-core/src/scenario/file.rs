//! Scenario files: TOML laid over a preset. Each leaf of the file is one typed [`Edit`] (its dotted
//! key is the path of tables, `[wave]` + `noise = 0.1` is `wave.noise`); the file's edits, then the
//! `--set` overrides, are applied and the result validated once. Every error names the dotted key
//! and, for a key of the file, its line.

use std::collections::BTreeMap;

use super::super::edit::{Edit, Key, apply_all, check_distinct, value_of};
use super::super::error::{ConfigError, clip};
use super::ScenarioConfig;

/// Largest scenario file read \[bytes\]: a full scenario is about 2 kB.
pub const MAX_FILE_BYTES: usize = 1 << 20;

/// The edits of a scenario file, each with its 1-based line.
pub fn edits_from_toml(text: &str) -> Result<Vec<(usize, Edit)>, ConfigError> {
    if text.len() > MAX_FILE_BYTES {
        return Err(ConfigError::Parse(format!("larger than {MAX_FILE_BYTES} bytes")));
    }
    let table: toml::Table = toml::from_str(text).map_err(|e| parse_error(text, &e))?;
    let lines = key_lines(text);
    let mut leaves = Vec::new();
    collect_leaves(&table, "", &mut leaves);
    leaves
        .into_iter()
        .map(|(key, value)| {
            let line = lines.get(&key).copied().unwrap_or(0);
            Edit::from_toml(&key, value).map(|e| (line, e)).map_err(|e| at_line(line, e))
        })
        .collect()
}

fn at_line(line: usize, e: ConfigError) -> ConfigError {
    if line == 0 { e } else { ConfigError::AtLine { line, error: Box::new(e) } }
}

/// A TOML syntax error (a duplicated key, a missing bracket) as `line L, column C: what`.
fn parse_error(text: &str, e: &toml::de::Error) -> ConfigError {
    let msg = clip(e.message(), 120);
    match e.span() {
        Some(span) => {
            let (line, col) = line_col(text, span.start);
            let key = dotted_key_at(text, span);
            let about = if key.is_empty() { String::new() } else { format!("{key}: ") };
            ConfigError::Parse(format!("line {line}, column {col}: {about}{msg}"))
        }
        None => ConfigError::Parse(msg),
    }
}

/// The dotted key an error span points at: the `[table]` header above it, then the key of the
/// span's line when the span is its value (an integer that overflows names `seed`, not its
/// digits), or the span's text if it is a bare key (`wave.noise` for a duplicated `noise` under
/// `[wave]`); else empty.
fn dotted_key_at(text: &str, span: std::ops::Range<usize>) -> String {
    let bare = |w: &str| !w.is_empty() && w.chars().all(|c| c.is_alphanumeric() || "_-.".contains(c));
    let line_start = text.get(..span.start).and_then(|b| b.rfind('\n')).map_or(0, |i| i + 1);
    let before = text.get(line_start..span.start).unwrap_or("");
    let word = match before.split_once('=') {
        Some((key, _)) => key.trim(),
        None => text.get(span.clone()).map_or("", str::trim),
    };
    if !bare(word) || word.starts_with(|c: char| c.is_ascii_digit() || c == '-') {
        return String::new();
    }
    let before = text.get(..span.start).unwrap_or("");
    let table = before
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('[') && l.ends_with(']'))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim())
        .filter(|t| bare(t));
    match table {
        Some(t) => format!("{t}.{word}"),
        None => word.to_string(),
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text.as_bytes()[..offset.min(text.len())];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let col = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
    (line, col)
}

/// The line of every leaf key of the document (through toml's spanned parse).
fn key_lines(text: &str) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    if let Ok(doc) = toml::de::DeTable::parse(text) {
        walk_spans(text, doc.get_ref(), "", &mut out);
    }
    out
}

fn walk_spans(text: &str, t: &toml::de::DeTable<'_>, prefix: &str, out: &mut BTreeMap<String, usize>) {
    for (k, v) in t.iter() {
        let name =
            if prefix.is_empty() { k.get_ref().to_string() } else { format!("{prefix}.{}", k.get_ref()) };
        match v.get_ref() {
            toml::de::DeValue::Table(inner) => walk_spans(text, inner, &name, out),
            _ => {
                out.insert(name, line_col(text, k.span().start).0);
            }
        }
    }
}

fn collect_leaves(t: &toml::Table, prefix: &str, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in t {
        let name = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(inner) => collect_leaves(inner, &name, out),
            other => out.push((name, other.clone())),
        }
    }
}

impl ScenarioConfig {
    /// Reads and validates a TOML scenario: `paper1` with the file's keys laid over it (a full
    /// file, as [`ScenarioConfig::to_toml`] writes, replaces every key).
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        Self::paper1().overlay_toml(text)
    }

    /// This scenario with a (possibly partial) TOML file laid over it, validated. Unknown keys are
    /// errors naming the key and line.
    pub fn overlay_toml(&self, text: &str) -> Result<Self, ConfigError> {
        let edits = edits_from_toml(text)?;
        let only: Vec<Edit> = edits.iter().map(|(_, e)| e.clone()).collect();
        apply_all(self, &only).map_err(|e| with_file_line(e, &edits))
    }

    /// A preset, then a file's edits ([`edits_from_toml`], with their lines), then the `--set`
    /// edits, validated once at the end: the one way the CLI and share links build a scenario.
    /// The caller parses each layer once, so that a parse error names its option.
    ///
    /// A `--set` overrides the file: a key of both takes the `--set` value, and a value that
    /// stands for a schedule replaces the file's schedule (`dp-sim config > my.toml`, then
    /// `--config my.toml --set wave.omega=0.3` is a constant sea of 0.3 rad/s). Within the `--set`
    /// layer each key is given once ([`check_distinct`]).
    pub fn from_layers(preset: &str, file: &[(usize, Edit)], sets: &[Edit]) -> Result<Self, ConfigError> {
        let base = Self::preset(preset)?;
        check_distinct(sets)?;
        let file: Vec<(usize, Edit)> =
            file.iter().filter(|(_, e)| !overridden(e.key(), sets)).cloned().collect();
        let edits: Vec<Edit> = file.iter().map(|(_, e)| e.clone()).chain(sets.iter().cloned()).collect();
        apply_all(&base, &edits).map_err(|e| with_file_line(e, &file))
    }

    /// The full TOML of this scenario, for a user to copy and edit: every key of the schema, in
    /// its order, the top-level ones first, then one `[section]` each.
    ///
    /// Written key by key from [`Key::ALL`] (each value through [`value_of`]) rather than by
    /// serde's derived serialiser: the two give the same document (a test compares them), and the
    /// derived one was 22 KB of the page's code. A value TOML cannot hold (a seed above 2⁶³) is
    /// left out, so a file read back falls back to the preset's.
    pub fn to_toml(&self) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let mut section = "";
        let keys = Key::ALL.iter().filter(|k| !matches!(k, Key::WaveOmega | Key::Setpoint));
        let (top, inner): (Vec<&Key>, Vec<&Key>) = keys.partition(|k| !k.name().contains('.'));
        for key in top.into_iter().chain(inner) {
            let Some(value) = value_of(self, *key) else { continue };
            let (table, name) = key.name().split_once('.').unwrap_or(("", key.name()));
            if table != section {
                let _ = write!(out, "\n[{table}]\n");
                section = table;
            }
            let _ = writeln!(out, "{name} = {value}");
        }
        out
    }
}

/// Whether a `--set` of these edits overrides a file's `key`: the same key, or the schedule a
/// single value stands for (and the other way round).
fn overridden(key: Key, sets: &[Edit]) -> bool {
    let same = |k: Key| match k {
        Key::WaveOmega | Key::WaveSchedule => [Key::WaveOmega, Key::WaveSchedule].contains(&key),
        Key::Setpoint | Key::Setpoints => [Key::Setpoint, Key::Setpoints].contains(&key),
        other => other == key,
    };
    sets.iter().any(|e| same(e.key()))
}

/// A validation error about a key that the file set gets the file's line.
fn with_file_line(e: ConfigError, file: &[(usize, Edit)]) -> ConfigError {
    let line = e.key().and_then(|k| file.iter().rev().find(|(_, ed)| ed.key() == k).map(|(l, _)| *l));
    match line {
        Some(l) if l > 0 => at_line(l, e),
        _ => e,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_dotted_key_and_its_line() {
        let msg = ScenarioConfig::paper1().overlay_toml("t_end = \"long\"\n").expect_err("type").to_string();
        assert!(msg.contains("line 1") && msg.contains("t_end"), "{msg}");
        let msg = ScenarioConfig::paper1()
            .overlay_toml("\n[wave]\namplitude = [1, 2]\n")
            .expect_err("len")
            .to_string();
        assert!(msg.contains("line 3") && msg.contains("wave.amplitude"), "{msg}");
        let msg = ScenarioConfig::paper1().overlay_toml("dt = 0.1\ndt = 0.2\n").expect_err("dup").to_string();
        assert!(msg.contains("line 2") && msg.contains("dt"), "{msg}");
        let msg =
            ScenarioConfig::paper1().overlay_toml("[estimator]\n\nh = 4.01\n").expect_err("rule").to_string();
        assert!(msg.contains("line 3") && msg.contains("estimator.h"), "{msg}");
    }

    #[test]
    fn to_toml_is_the_document_serde_writes() {
        let loaded = ScenarioConfig::paper1()
            .overlay_toml(
                "[thrusters]\nfailed = [2]\nfailures = [[120, 5, \"stuck\"]]\n\
                 [estimator]\nwashout_rad_s = 0.05\n[corrector]\nfixed_omega = 0.3\n",
            )
            .expect("a valid overlay");
        let mut configs = vec![loaded];
        configs.extend(crate::scenario::PRESETS.iter().map(|p| (p.build)()));
        for c in configs {
            let text = c.to_toml();
            let leaves = |text: &str| {
                let table: toml::Table = toml::from_str(text).expect("TOML");
                let mut out = Vec::new();
                collect_leaves(&table, "", &mut out);
                out.into_iter().collect::<BTreeMap<_, _>>()
            };
            let (ours, serde) = (leaves(&text), leaves(&toml::to_string(&c).expect("serde")));
            // serde's document leaves out what is at its default (`skip_serializing_if`); ours
            // writes every key, and every key serde writes has the same value in both.
            for (key, value) in &serde {
                assert_eq!(ours.get(key), Some(value), "{}: {key}\n{text}", c.name);
            }
            assert_eq!(ours.len(), Key::ALL.len() - 2, "every key but the two conveniences");
            assert_eq!(ScenarioConfig::from_toml(&text).expect("reads back"), c);
        }
    }

    #[test]
    fn the_layers_are_validated_once_so_their_order_does_not_matter() {
        let a = [Edit::EstimatorWHi(0.9), Edit::EstimatorH(3.0)];
        let mut b = a.clone();
        b.reverse();
        let ca = ScenarioConfig::from_layers("paper1", &[], &a).expect("valid together");
        assert_eq!(ScenarioConfig::from_layers("paper1", &[], &b).expect("either order"), ca);
    }
}
