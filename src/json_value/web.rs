//! The page's JSON reader: the browser's own `JSON.parse`, its value walked into TOML.

use super::{MAX_DEPTH, number};

/// `text`, JSON, as a TOML value, read by `JSON.parse`.
pub fn read(text: &str) -> Result<toml::Value, String> {
    let value = js_sys::JSON::parse(text).map_err(|_| "not JSON".to_string())?;
    from_js(&value, 0)
}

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
