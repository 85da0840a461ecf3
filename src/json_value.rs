//! JSON text as a TOML value: how the app reads back what it saved as JSON (its UI state, and
//! scenarios saved by earlier versions) into the serde types that the TOML reader fills.
//!
//! In the page the browser's own `JSON.parse` reads the text, so the page carries no JSON
//! parser (serde_json's reader, its exact float parsing and a deserialiser per saved type were
//! some 7 KB of the page's gzip size); natively serde_json reads it. Both give the same value by
//! the same rules:
//! - a whole number within ±2⁵³ is an integer (so that counts and indices read back as such; a
//!   float field takes an integer too), any other number a float;
//! - a `null` member of an object is left out (TOML has no null: the field's default holds); a
//!   `null` anywhere else is an error, as is nesting deeper than [`MAX_DEPTH`].

// The reader of each platform, with the same names: `json_value/native.rs` (serde_json) and
// `json_value/web.rs` (wasm32: the browser's `JSON.parse`).
#[cfg(not(target_arch = "wasm32"))]
#[path = "json_value/native.rs"]
mod platform;
#[cfg(target_arch = "wasm32")]
#[path = "json_value/web.rs"]
mod platform;

/// The deepest nesting read (the saved state is 3 levels deep).
pub const MAX_DEPTH: usize = 32;

/// Largest integer a JSON number is read as exactly (2⁵³).
const EXACT_INTEGER: f64 = 9_007_199_254_740_992.0;

fn number(n: f64) -> toml::Value {
    if n.fract() == 0.0 && n.abs() <= EXACT_INTEGER {
        toml::Value::Integer(n as i64)
    } else {
        toml::Value::Float(n)
    }
}

/// `text`, JSON, as a TOML value; an error says why not.
pub fn parse(text: &str) -> Result<toml::Value, String> {
    platform::read(text)
}

/// `text`, JSON, into `T` (through [`parse`]).
pub fn from_str<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    parse(text)?.try_into::<T>().map_err(|e| e.message().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_nulls_and_nesting_read_by_the_rules() {
        let v =
            parse(r#"{"a": 3, "b": 2.5, "c": null, "d": [true, "x", 1e300], "e": {"f": -0}}"#).expect("JSON");
        let t = v.as_table().expect("a table");
        assert_eq!(t.get("a"), Some(&toml::Value::Integer(3)));
        assert_eq!(t.get("b"), Some(&toml::Value::Float(2.5)));
        assert!(t.get("c").is_none(), "a null member is left out");
        assert_eq!(t["d"].as_array().map(Vec::len), Some(3));
        assert_eq!(t["d"][2], toml::Value::Float(1e300), "beyond 2⁵³: a float");
        assert!(parse("[null]").is_err() && parse("{").is_err() && parse("null").is_err());
        let deep = format!("{}{}", "[".repeat(MAX_DEPTH + 2), "]".repeat(MAX_DEPTH + 2));
        assert!(parse(&deep).is_err(), "too deep");
    }

    #[test]
    fn a_float_field_takes_an_integer() {
        #[derive(serde::Deserialize)]
        struct S {
            x: f64,
            n: usize,
        }
        let s: S = from_str(r#"{"x": 2, "n": 7}"#).expect("typed");
        assert_eq!((s.x, s.n), (2.0, 7));
    }
}
