//! Typed edits: the one path from a control, a `--set`, `dpLab.set`, a file or a link to the core.
//!
//! An [`Edit`] is one dotted key with a value of its own type (`Edit::WaveOmega(0.3)`,
//! `Edit::CorrectorMode(ModeSetting::Off)`). The GUI builds edits directly; text is parsed into an
//! edit once, at the edges ([`Edit::parse`] for `--set` and the browser API, [`Edit::from_toml`]
//! for the leaves of a scenario file). [`Edit::apply_to`] writes it into a configuration without
//! judging it: validation runs once, after every edit of a batch, in
//! [`ScenarioConfig::validate`], so that the result of several edits never depends on their
//! order. [`super::Simulation::edit`] applies edits to a running simulation.
//!
//! Two keys are conveniences over a schedule: `wave.omega` (a constant sea, the schedule becomes
//! `[[0, ω]]`) and `setpoint` (hold one set-point `[x m, y m, ψ deg]`, the set-point schedule
//! becomes one row).

use super::error::{ConfigError, Field, clip};
use super::scenario::{ModeSetting, PsiA, RetunePolicy, ScenarioConfig, SeaSpectrum, ThrusterModel};
use super::schedule::Schedule;
use super::thrusters::{Allocation, FailureRow};

pub use super::key::Key;

macro_rules! define_edits {
    ($( $(#[$doc:meta])* $variant:ident($ty:ty) = $key:literal, $($field:ident).+, $hint:literal; )*) => {
        /// One typed change of a scenario: a dotted key and its value (units as in the
        /// configuration: SI, angles in degrees).
        #[derive(Debug, Clone, PartialEq)]
        pub enum Edit {
            $( $(#[$doc])* $variant($ty), )*
            /// `wave.omega`: a constant sea of this frequency \[rad/s\] (the schedule becomes one row).
            WaveOmega(f64),
            /// `setpoint`: hold this set-point `[x m, y m, ψ deg]` (the schedule becomes one row).
            Setpoint([f64; 3]),
        }

        impl Edit {
            /// Its key.
            pub fn key(&self) -> Key {
                match self {
                    $( Edit::$variant(_) => Key::$variant, )*
                    Edit::WaveOmega(_) => Key::WaveOmega,
                    Edit::Setpoint(_) => Key::Setpoint,
                }
            }

            /// Writes the value into `c`, unjudged (validate afterwards).
            pub fn apply_to(&self, c: &mut ScenarioConfig) {
                match self {
                    $( Edit::$variant(v) => c.$($field).+ = v.clone(), )*
                    Edit::WaveOmega(w) => c.wave.schedule = Schedule::constant(*w),
                    Edit::Setpoint(p) => c.setpoints = Schedule::constant(*p),
                }
            }

            /// The edit of `key` from a TOML value (a file's leaf, or parsed text).
            fn from_value(key: Key, v: toml::Value) -> Result<Edit, String> {
                // Not inlined: one copy per value type instead of one per key (the page's size).
                #[inline(never)]
                fn conv<T: serde::de::DeserializeOwned>(v: toml::Value) -> Result<T, String> {
                    v.try_into::<T>().map_err(|e| e.message().to_string())
                }
                Ok(match key {
                    $( Key::$variant => Edit::$variant(conv(v)?), )*
                    Key::WaveOmega => Edit::WaveOmega(conv(v)?),
                    Key::Setpoint => Edit::Setpoint(conv(v)?),
                })
            }

            /// The value as TOML.
            fn value(&self) -> Option<toml::Value> {
                match self {
                    $( Edit::$variant(v) => toml::Value::try_from(v).ok(), )*
                    Edit::WaveOmega(w) => toml::Value::try_from(w).ok(),
                    Edit::Setpoint(p) => toml::Value::try_from(p).ok(),
                }
            }

            /// The value of `key` in `c` as TOML (the `wave.omega` and `setpoint` of t = 0).
            fn read(c: &ScenarioConfig, key: Key) -> Option<toml::Value> {
                match key {
                    $( Key::$variant => toml::Value::try_from(&c.$($field).+).ok(), )*
                    Key::WaveOmega => toml::Value::try_from(c.omega_at(0.0)).ok(),
                    Key::Setpoint => toml::Value::try_from(c.setpoint_at(0.0)).ok(),
                }
            }
        }
    };
}

crate::key::config_key_table!(define_edits);

/// Longest text accepted for one value (a schedule of 1000 rows fits).
pub const MAX_VALUE_LEN: usize = 64 * 1024;

impl Key {
    /// The key of a dotted name; an unknown one suggests the nearest key ([`Key::nearest`]).
    pub fn parse(name: &str) -> Result<Key, ConfigError> {
        let name = name.trim();
        Key::ALL
            .iter()
            .copied()
            .find(|k| k.name() == name)
            .ok_or_else(|| ConfigError::UnknownKey { key: clip(name, 60), suggestion: Key::nearest(name) })
    }
}

impl Edit {
    /// Parses `value` as the type of `key`. Numbers, `true`/`false`, bare words for the choices,
    /// lists with or without brackets (`1,2,3` or `[1, 2, 3]`), rows as TOML (`[[0, 0.455]]`).
    pub fn parse(key: &str, value: &str) -> Result<Edit, ConfigError> {
        let key = Key::parse(key)?;
        let bad = |reason: String| ConfigError::BadValue { key, value: clip(value.trim(), 60), reason };
        if value.len() > MAX_VALUE_LEN {
            return Err(bad(format!("longer than {MAX_VALUE_LEN} bytes")));
        }
        if value.chars().any(|c| c.is_control() && c != '\t') {
            // A pasted second line would otherwise be read as TOML and dropped without a word.
            return Err(bad(
                "holds a line break or another control character: give the value on one line".into()
            ));
        }
        let v = lenient_value(value.trim()).ok_or_else(|| bad(format!("expected {}", key.hint())))?;
        // One thruster number is a list of one (`--set thrusters.failed=5`).
        let v = match (key, v) {
            (Key::ThrusterFailed, v @ toml::Value::Integer(_)) => toml::Value::Array(vec![v]),
            (_, v) => v,
        };
        Edit::from_value(key, v).map_err(|e| bad(format!("expected {} ({})", key.hint(), clip(&e, 80))))
    }

    /// The edit of one leaf of a scenario file (`key` dotted).
    pub fn from_toml(key: &str, value: toml::Value) -> Result<Edit, ConfigError> {
        let key = Key::parse(key)?;
        let shown = clip(&value.to_string(), 60);
        Edit::from_value(key, value).map_err(|e| ConfigError::BadValue {
            key,
            value: shown,
            reason: format!("expected {} ({})", key.hint(), clip(&e, 80)),
        })
    }

    /// The value as the short text that [`Edit::parse`] reads back (`wave_filter`,
    /// `2.7,1.75,1.5`, `0.455`): what `--set`, links and lesson files write.
    pub fn value_text(&self) -> String {
        self.value().map_or_else(String::new, |v| text::compact(&v, true))
    }
}

/// The value of `key` in `c` as TOML text (`wave.omega` and `setpoint`: those of t = 0).
pub fn get(c: &ScenarioConfig, key: Key) -> String {
    Edit::read(c, key).map_or_else(String::new, |v| v.to_string())
}

/// A value as the TOML text [`Edit::parse`] reads back.
pub fn get_value<T: serde::Serialize>(v: T) -> String {
    toml::Value::try_from(v).map_or_else(|_| String::new(), |v| v.to_string())
}

/// Applies edits in order and validates once at the end: the outcome does not depend on the order
/// of edits to different keys. On error `c` is unchanged.
pub fn apply_all(c: &ScenarioConfig, edits: &[Edit]) -> Result<ScenarioConfig, ConfigError> {
    // Two keys write the same field: in one batch their order would decide, so refuse the pair.
    for (a, b) in [(Key::WaveOmega, Key::WaveSchedule), (Key::Setpoint, Key::Setpoints)] {
        if edits.iter().any(|e| e.key() == a) && edits.iter().any(|e| e.key() == b) {
            return Err(ConfigError::invalid(
                a.name(),
                format!("cannot be given together with {} (both set the same schedule): give one", b.name()),
                "both",
            ));
        }
    }
    let mut next = c.clone();
    for e in edits {
        e.apply_to(&mut next);
    }
    next.validate().map_err(|e| named_as_given(e, edits))?;
    Ok(next)
}

/// A refusal of the field behind a convenience key (`wave.schedule` behind `wave.omega`) names
/// the key the user gave; so does a refusal of the thruster layout as a whole (its rank, judged
/// on `thrusters.direction`) when only the positions `thrusters.x`/`thrusters.y` were given.
fn named_as_given(e: ConfigError, edits: &[Edit]) -> ConfigError {
    let given = |k: Key| edits.iter().any(|e| e.key() == k);
    match e {
        ConfigError::Invalid { mut field, rule, value } => {
            let alias = [
                (Key::WaveSchedule, Key::WaveOmega),
                (Key::Setpoints, Key::Setpoint),
                (Key::ThrusterDirection, Key::ThrusterX),
                (Key::ThrusterDirection, Key::ThrusterY),
            ]
            .into_iter()
            .find(|&(under, alias)| field.key == Some(under) && !given(under) && given(alias));
            if let Some((_, alias)) = alias {
                field = field.index.map_or_else(|| Field::from(alias), |i| Field::indexed(alias, i));
            }
            ConfigError::Invalid { field, rule, value }
        }
        other => other,
    }
}

/// Refuses a key given twice in one layer (two `--set` of it): the last would silently win. Share
/// links refuse the same.
pub fn check_distinct(edits: &[Edit]) -> Result<(), ConfigError> {
    for (i, e) in edits.iter().enumerate() {
        if edits[..i].iter().any(|d| d.key() == e.key()) {
            return Err(ConfigError::Repeated { key: e.key() });
        }
    }
    Ok(())
}

/// A TOML value from user text: an integer, a number (also `.5`, `nan`, `inf`, which validation
/// then names), TOML (`true`, `[[0, 1]]`, `"x"`), a list without brackets, or else a bare word.
fn lenient_value(text: &str) -> Option<toml::Value> {
    if text.is_empty() {
        return None;
    }
    if let Ok(i) = text.parse::<i64>() {
        return Some(toml::Value::Integer(i));
    }
    if let Ok(x) = text.parse::<f64>() {
        return Some(toml::Value::Float(x));
    }
    // Exactly one value: `0.3\nx = 1` is a table of two keys, not the value 0.3.
    let parse = |t: &str| {
        let mut m = toml::from_str::<toml::Table>(&format!("v = {t}")).ok()?;
        if m.len() == 1 { m.remove("v") } else { None }
    };
    if let Some(v) = parse(text) {
        return Some(v);
    }
    if !text.starts_with('[') && text.contains(',') {
        let items: Option<Vec<toml::Value>> = text.split(',').map(|p| lenient_value(p.trim())).collect();
        return items.map(toml::Value::Array);
    }
    let word = text.chars().all(|c| c.is_alphanumeric() || "_-. ".contains(c));
    word.then(|| toml::Value::String(text.to_string()))
}

impl ScenarioConfig {
    /// Every key that [`ScenarioConfig::with_set`] accepts, sorted.
    pub fn keys() -> Vec<String> {
        Key::names().into_iter().map(String::from).collect()
    }

    /// This configuration with one dotted key set from text, validated.
    pub fn with_set(&self, key: &str, value: &str) -> Result<Self, ConfigError> {
        apply_all(self, &[Edit::parse(key, value)?])
    }

    /// The value of one dotted key, as TOML text (`wave.omega`, `setpoint`: at t = 0; a running
    /// simulation answers for its own time, [`super::Simulation::get`]).
    pub fn get(&self, key: &str) -> Result<String, ConfigError> {
        Key::parse(key).map(|k| get(self, k))
    }
}

// --- share links: the value of a key as data, for `dp_lab::link` ---------------------

/// The value of `key` in `c` as a TOML value (`wave.omega`, `setpoint`: those of t = 0); `None`
/// only for a value TOML cannot hold (a seed above 2⁶³). Share links compare and write these.
pub fn value_of(c: &ScenarioConfig, key: Key) -> Option<toml::Value> {
    Edit::read(c, key)
}

pub mod text;

#[cfg(test)]
mod tests;
