//! Errors of the core: configuration (a rule that a field breaks), tuning (a singular or
//! ill-conditioned linear system in spec §6–§7) and simulation (divergence).
//!
//! Messages are lowercase and name the field or quantity, so that the CLI, the GUI and the
//! browser API can show them as they are.

use thiserror::Error;

use super::key::Key;

/// The part of a configuration an error is about: a [`Key`] (with the index of a per-channel
/// value, `corrector.alpha[1]`), or a named part that is no key (`corrector` for the initial
/// tuning, `speed`). Typed, so that an error is matched to the file line or the option that set
/// its key without parsing text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field {
    /// The key, if the part is one.
    pub key: Option<Key>,
    /// The index into the key's array of channels, if the error is about one.
    pub index: Option<usize>,
    name: &'static str,
}

impl Field {
    /// One channel `index` of `key`.
    pub fn indexed(key: Key, index: usize) -> Self {
        Field { key: Some(key), index: Some(index), name: key.name() }
    }

    /// The dotted name without the index.
    pub fn name(&self) -> &'static str {
        self.name
    }
}

impl From<Key> for Field {
    fn from(key: Key) -> Self {
        Field { key: Some(key), index: None, name: key.name() }
    }
}

impl From<&'static str> for Field {
    /// A part of the configuration that is no key (`zoom`, `corrector`); a key is given as its
    /// [`Key`], so that a misspelt key cannot compile. A dotted name here is a key spelt as text:
    /// found in the table (a debug build says so if it is not one).
    fn from(name: &'static str) -> Self {
        let key = Key::ALL.iter().copied().find(|k| k.name() == name);
        debug_assert!(key.is_some() || !name.contains('.'), "{name:?} is spelt like a key but is none");
        Field { key, index: None, name }
    }
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.index {
            Some(i) => write!(f, "{}[{i}]", self.name),
            None => f.write_str(self.name),
        }
    }
}

impl PartialEq<str> for Field {
    fn eq(&self, other: &str) -> bool {
        match self.index {
            Some(i) => other.strip_prefix(self.name) == Some(format!("[{i}]").as_str()),
            None => self.name == other,
        }
    }
}

/// A configuration value that breaks a rule, or a key/value that cannot be applied.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// A field holds a value that breaks a rule.
    #[error("{field}: {rule} (got {value})")]
    Invalid {
        /// The key (as in `--set`, for example `estimator.h`) or part.
        field: Field,
        /// The rule that is broken, in words.
        rule: String,
        /// The offending value, printed.
        value: String,
    },
    /// `set` was given a key that the configuration does not have.
    #[error("unknown key `{key}`{}; `dp-sim keys` lists the keys", did_you_mean(*.suggestion))]
    UnknownKey {
        /// The key as given (clipped, control characters escaped).
        key: String,
        /// The nearest key, if one is near.
        suggestion: Option<Key>,
    },
    /// A value that cannot be read as the type of its key.
    #[error("{key}: cannot use `{value}`: {reason}")]
    BadValue {
        /// The key.
        key: Key,
        /// The value as given (clipped, control characters escaped).
        value: String,
        /// What was expected.
        reason: String,
    },
    /// One key given twice in one layer (two `--set` of it, or twice in a link).
    #[error("{key}: given twice; give each key once")]
    Repeated {
        /// The key.
        key: Key,
    },
    /// A preset name that does not exist, and the presets there are (given by the caller, which
    /// knows them).
    #[error("unknown scenario `{0}`; presets: {1}")]
    UnknownPreset(String, String),
    /// A configuration file that is not valid TOML for a scenario.
    #[error("scenario file: {0}")]
    Parse(String),
    /// An error about a key of a scenario file, with the line it is on.
    #[error("line {line}: {error}")]
    AtLine {
        /// 1-based line of the key in the file.
        line: usize,
        /// What is wrong with it (not a `source`: the message holds it once).
        error: Box<ConfigError>,
    },
}

fn did_you_mean(k: Option<Key>) -> String {
    k.map_or_else(String::new, |k| format!("; did you mean `{}`?", k.name()))
}

impl ConfigError {
    /// Shorthand for [`ConfigError::Invalid`]; the value is printed with `{:?}` (shortest
    /// round-trip form, so 1e300 stays short) and clipped.
    pub fn invalid(field: impl Into<Field>, rule: impl Into<String>, value: impl std::fmt::Debug) -> Self {
        ConfigError::Invalid {
            field: field.into(),
            rule: rule.into(),
            value: clip(&format!("{value:?}"), 120),
        }
    }

    /// [`ConfigError::Invalid`] for one number, printed compactly ([`num`]).
    pub fn invalid_num(field: impl Into<Field>, rule: impl Into<String>, value: f64) -> Self {
        ConfigError::Invalid { field: field.into(), rule: rule.into(), value: num(value) }
    }

    /// The key this error is about, if it names one.
    pub fn key(&self) -> Option<Key> {
        match self {
            ConfigError::Invalid { field, .. } => field.key,
            ConfigError::BadValue { key, .. } | ConfigError::Repeated { key } => Some(*key),
            ConfigError::AtLine { error, .. } => error.key(),
            ConfigError::UnknownKey { .. } | ConfigError::UnknownPreset(..) | ConfigError::Parse(_) => None,
        }
    }
}

/// A number for a message: at most 6 significant digits, exponent form outside [1e-4, 1e6)
/// (`10`, `0.05`, `1e300`, `1.23457e-7`): never 300 digits.
pub fn num(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let sci = format!("{x:.5e}");
    let Some((mantissa, exp)) = sci.split_once('e') else { return sci };
    let exp: i32 = exp.parse().unwrap_or(0);
    let trim = |s: String| {
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    };
    if (-4..6).contains(&exp) {
        let decimals = usize::try_from(5 - exp).unwrap_or(0);
        trim(format!("{x:.decimals$}"))
    } else {
        format!("{}e{exp}", trim(mantissa.to_string()))
    }
}

/// Text safe to print, cut to about `max` characters (with `…`), so that a hostile value can
/// neither flood a message nor drive a terminal: control characters (ESC, NUL, line breaks) are
/// escaped as `\u{1b}`, `\0`, `\n`, and a run of more than 20 digits keeps its first 12 and says
/// how many there were.
pub fn clip(text: &str, max: usize) -> String {
    let mut out = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if out.chars().count() >= max {
            out.push('…');
            break;
        }
        if c.is_ascii_digit() {
            let mut run = String::from(c);
            while let Some(d) = chars.next_if(char::is_ascii_digit) {
                run.push(d);
            }
            if run.len() > 20 {
                out.push_str(&format!("{}…({} digits)", &run[..12], run.len()));
            } else {
                out.push_str(&run);
            }
        } else if c.is_control() {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

/// A tuning of the corrector that cannot be computed at the asked frequency (spec §6–§7).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TuningError {
    /// The frequency is not a positive finite number.
    #[error("tuning frequency must be finite and > 0 rad/s, got {0}")]
    BadFrequency(f64),
    /// `jωI − A` of the controller-side loop (18) is singular at this frequency.
    #[error("jωI − A is singular at ω = {omega} rad/s")]
    SingularLoop {
        /// Frequency \[rad/s\].
        omega: f64,
    },
    /// `jωM + D` is singular or ill-conditioned, so the closed form of F* (spec §6) is not
    /// defined.
    #[error("jωM + D is singular or ill-conditioned at ω = {omega} rad/s (condition number {cond:.3e})")]
    SingularImpedance {
        /// Frequency \[rad/s\].
        omega: f64,
        /// 1-norm condition number estimate.
        cond: f64,
    },
    /// `P2(jω)` of (20) is singular or ill-conditioned, so F* = −P2⁻¹P1 (23) is not defined.
    #[error("P2(jω) is singular or ill-conditioned at ω = {omega} rad/s (condition number {cond:.3e})")]
    SingularP2 {
        /// Frequency \[rad/s\].
        omega: f64,
        /// 1-norm condition number estimate.
        cond: f64,
    },
    /// The target F* or the solution is not finite.
    #[error("the tuning at ω = {omega} rad/s is not finite (F* or β, μ overflowed)")]
    NonFinite {
        /// Frequency \[rad/s\].
        omega: f64,
    },
    /// `N_i` of (31) is singular or ill-conditioned.
    #[error(
        "corrector channel {channel}: N is singular or ill-conditioned at ω = {omega} rad/s (condition number {cond:.3e})"
    )]
    SingularN {
        /// Output channel 1..3.
        channel: usize,
        /// Frequency \[rad/s\].
        omega: f64,
        /// Frobenius condition number.
        cond: f64,
    },
}

/// The run cannot go on.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A state or output became NaN or infinite.
    #[error("diverged at t = {t:.3} s (step {step}): {quantity} is not finite")]
    NonFinite {
        /// Simulated time of the step that produced it \[s\].
        t: f64,
        /// Step index.
        step: u64,
        /// Name of the quantity, as in the CSV header (for example `nu_hat_v_mps`).
        quantity: &'static str,
    },
    /// A logged quantity grew beyond any sane magnitude: the loop is unstable (a blow-up is caught
    /// long before it overflows to infinity).
    #[error("diverged at t = {t:.3} s (step {step}): |{quantity}| = {value:.3e} exceeds {bound:.0e}")]
    OutOfBounds {
        /// Simulated time of the step \[s\].
        t: f64,
        /// Step index.
        step: u64,
        /// Name of the quantity, as in the CSV header.
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The bound of the signal table.
        bound: f64,
    },
}

impl SimError {
    /// The quantity that diverged (a CSV column or state name).
    pub fn quantity(&self) -> &'static str {
        match self {
            SimError::NonFinite { quantity, .. } | SimError::OutOfBounds { quantity, .. } => quantity,
        }
    }

    /// The simulated time of the divergence \[s\].
    pub fn time(&self) -> f64 {
        match self {
            SimError::NonFinite { t, .. } | SimError::OutOfBounds { t, .. } => *t,
        }
    }
}
