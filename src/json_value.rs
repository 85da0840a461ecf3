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
    read(text)
}

/// `text`, JSON, into `T` (through [`parse`]).
pub fn from_str<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    parse(text)?.try_into::<T>().map_err(|e| e.message().to_string())
}

#[cfg(target_arch = "wasm32")]
fn read(text: &str) -> Result<toml::Value, String> {
    let value = js_sys::JSON::parse(text).map_err(|_| "not JSON".to_string())?;
    from_js(&value, 0)
}

#[cfg(target_arch = "wasm32")]
fn from_js(v: &wasm_bindgen::JsValue, depth: usize) -> Result<toml::Value, String> {
    use wasm_bindgen::JsCast as _;
    if depth > MAX_DEPTH {
        return Err(format!("nested deeper than {MAX_DEPTH} levels"));
    }
    if let Some(b) = v.as_bool() {
        return Ok(toml::Value::Boolean(b));
    }
    if let Some(n) = v.as_f64() {
        return Ok(number(n));
    }
    if let Some(s) = v.as_string() {
        return Ok(toml::Value::String(s));
    }
    if let Some(items) = v.dyn_ref::<js_sys::Array>() {
        return items
            .iter()
            .map(|i| from_js(&i, depth + 1))
            .collect::<Result<_, _>>()
            .map(toml::Value::Array);
    }
    if v.is_null() || !v.is_object() {
        return Err("null or a value JSON does not have".into());
    }
    let mut table = toml::Table::new();
    for entry in js_sys::Object::entries(v.unchecked_ref()).iter() {
        let pair: js_sys::Array = entry.unchecked_into();
        let (key, value) = (pair.get(0).as_string().unwrap_or_default(), pair.get(1));
        if !value.is_null() {
            table.insert(key, from_js(&value, depth + 1)?);
        }
    }
    Ok(toml::Value::Table(table))
}

#[cfg(not(target_arch = "wasm32"))]
fn read(text: &str) -> Result<toml::Value, String> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    from_json(&value, 0)
}

#[cfg(not(target_arch = "wasm32"))]
fn from_json(v: &serde_json::Value, depth: usize) -> Result<toml::Value, String> {
    use serde_json::Value as J;
    if depth > MAX_DEPTH {
        return Err(format!("nested deeper than {MAX_DEPTH} levels"));
    }
    Ok(match v {
        J::Bool(b) => toml::Value::Boolean(*b),
        J::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) if (i as f64).abs() <= EXACT_INTEGER => toml::Value::Integer(i),
            (_, Some(x)) => number(x),
            _ => return Err(format!("the number {n} is out of range")),
        },
        J::String(s) => toml::Value::String(s.clone()),
        J::Array(items) => {
            toml::Value::Array(items.iter().map(|i| from_json(i, depth + 1)).collect::<Result<_, _>>()?)
        }
        J::Object(members) => {
            let mut table = toml::Table::new();
            for (key, value) in members.iter().filter(|(_, v)| !v.is_null()) {
                table.insert(key.clone(), from_json(value, depth + 1)?);
            }
            toml::Value::Table(table)
        }
        J::Null => return Err("null or a value JSON does not have".into()),
    })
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
