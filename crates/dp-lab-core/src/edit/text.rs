//! A value as the short text that [`super::Edit::parse`] reads back exactly: the one writer of
//! `--set` values, links, Compare's difference, lesson files and the plots' change markers.

/// A number as the core reads it back exactly: integers without a fraction (`10`), others in
/// Rust's shortest round-trip form (`0.05`, `1e308`, `5e-324`).
pub fn exact_number(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 { format!("{}", x as i64) } else { format!("{x:?}") }
}

/// A TOML value as short text that [`Edit::parse`] reads back: bare words, numbers in their
/// shortest form, a top-level list of scalars without brackets (`2.7,1.75,1.5`).
pub fn compact(v: &toml::Value, top: bool) -> String {
    use toml::Value as V;
    match v {
        V::Integer(i) => i.to_string(),
        V::Float(x) if x.is_nan() => "nan".into(),
        V::Float(x) if x.is_infinite() => if *x > 0.0 { "inf" } else { "-inf" }.into(),
        V::Float(x) => exact_number(*x),
        V::Boolean(b) => b.to_string(),
        V::String(s) => {
            let bare = !s.is_empty()
                && s.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
                && s.parse::<f64>().is_err()
                && !matches!(s.as_str(), "true" | "false" | "nan" | "inf");
            if top && bare { s.clone() } else { V::String(s.clone()).to_string() }
        }
        V::Array(items) => {
            let scalars = items.iter().all(|i| matches!(i, V::Integer(_) | V::Float(_) | V::Boolean(_)));
            let inner: Vec<String> = items.iter().map(|i| compact(i, false)).collect();
            if top && scalars && items.len() >= 2 {
                inner.join(",")
            } else {
                format!("[{}]", inner.join(","))
            }
        }
        V::Table(t) => {
            let inner: Vec<String> =
                t.iter().map(|(k, v)| format!("{}={}", V::String(k.clone()), compact(v, false))).collect();
            format!("{{{}}}", inner.join(","))
        }
        V::Datetime(d) => d.to_string(),
    }
}
