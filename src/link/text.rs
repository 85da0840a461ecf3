//! The text of a link's values: the shortest form that reads back exactly, and percent-encoding.

use std::fmt::Write as _;

use crate::sim::ConfigError;

/// A number as the core reads it back exactly: the exports' one formatter (`0.455`, `1e-12`).
pub(super) use crate::sim::edit::text::{compact, exact_number as number_text};

/// Percent-encodes everything but the unreserved characters and `,` `:` (which fragments allow
/// and lists use), so that `&`, `=`, `#`, `+`, brackets, quotes and spaces survive any mail or
/// chat program.
pub(super) fn encode(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~,:".contains(&b) {
            out.push(char::from(b));
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

/// Percent-decodes; `+` stays `+` (a hand-written `1e+5`). A bad escape or text that is not UTF-8
/// is an error in words.
pub(super) fn decode(text: &str) -> Result<String, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
            match hex.and_then(|h| u8::from_str_radix(h, 16).ok()) {
                Some(b) => out.push(b),
                None => {
                    return Err("a % that is not followed by two hex digits (URL-encode it as %25)".into());
                }
            }
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "the URL-encoded text is not UTF-8".into())
}

pub(super) fn decode_lossy(text: &str) -> String {
    decode(text).unwrap_or_else(|_| text.to_string())
}

/// `max`/`inf`/`infinity` or a number in [0, [`MAX_SPEED`](crate::run_limits::MAX_SPEED)].
pub(super) fn parse_speed(text: &str) -> Option<f64> {
    let t = text.trim();
    if ["max", "inf", "infinity"].iter().any(|w| t.eq_ignore_ascii_case(w)) {
        return Some(f64::INFINITY);
    }
    t.parse::<f64>().ok().filter(|s| crate::run_limits::speed_accepted(*s))
}

/// A core error as a link notice wants it: the unknown-key message without the list of every key.
pub(super) fn short_message(e: &ConfigError) -> String {
    match e {
        ConfigError::UnknownKey { key, suggestion } => match suggestion {
            Some(k) => format!("{key}: not a key of the scenario; did you mean `{k}`?"),
            None => format!("{key}: not a key of the scenario (`dp-sim keys` lists them)"),
        },
        other => other.to_string(),
    }
}
