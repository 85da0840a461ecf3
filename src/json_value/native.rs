//! The native JSON reader: serde_json, its value walked into TOML.

use super::{EXACT_INTEGER, MAX_DEPTH, number};

/// `text`, JSON, as a TOML value, read by serde_json.
pub fn read(text: &str) -> Result<toml::Value, String> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    from_json(&value, 0)
}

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
