//! Errors of the core: configuration (a rule that a field breaks), tuning (a singular or
//! ill-conditioned linear system in spec §6–§7) and simulation (divergence).
//!
//! Messages are lowercase and name the field or quantity, so that the CLI, the GUI and the
//! browser API can show them as they are.

use thiserror::Error;

/// A configuration value that breaks a rule, or a key/value that cannot be applied.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// A field holds a value that breaks a rule.
    #[error("{field}: {rule} (got {value})")]
    Invalid {
        /// Dotted name of the field, as in `--set` (for example `estimator.h`).
        field: String,
        /// The rule that is broken, in words.
        rule: String,
        /// The offending value, printed.
        value: String,
    },
    /// `set` was given a key that the configuration does not have.
    #[error("unknown key `{key}`; allowed keys: {allowed}")]
    UnknownKey {
        /// The key as given.
        key: String,
        /// Every key that `set` accepts, comma-separated.
        allowed: String,
    },
    /// A value that cannot be read as the type of its key.
    #[error("{key}: cannot use `{value}`: {reason}")]
    BadValue {
        /// The key as given.
        key: String,
        /// The value as given.
        value: String,
        /// What was expected.
        reason: String,
    },
    /// A preset name that does not exist.
    #[error("unknown scenario `{0}`; presets: paper1, paper2")]
    UnknownPreset(String),
    /// A configuration file that is not valid TOML for a scenario.
    #[error("scenario file: {0}")]
    Parse(String),
    /// An error about a key of a scenario file, with the line it is on.
    #[error("line {line}: {source}")]
    AtLine {
        /// 1-based line of the key in the file.
        line: usize,
        /// What is wrong with it.
        source: Box<ConfigError>,
    },
}

impl ConfigError {
    /// Shorthand for [`ConfigError::Invalid`]; the value is printed with `{:?}` (shortest
    /// round-trip form, so 1e300 stays short) and clipped.
    pub fn invalid(field: impl Into<String>, rule: impl Into<String>, value: impl std::fmt::Debug) -> Self {
        ConfigError::Invalid {
            field: field.into(),
            rule: rule.into(),
            value: clip(&format!("{value:?}"), 120),
        }
    }

    /// [`ConfigError::Invalid`] for one number, printed compactly ([`num`]).
    pub fn invalid_num(field: impl Into<String>, rule: impl Into<String>, value: f64) -> Self {
        ConfigError::Invalid { field: field.into(), rule: rule.into(), value: num(value) }
    }

    /// The dotted key this error is about, if it names one.
    pub fn key(&self) -> Option<&str> {
        match self {
            ConfigError::Invalid { field, .. } => Some(field),
            ConfigError::UnknownKey { key, .. } | ConfigError::BadValue { key, .. } => Some(key),
            ConfigError::AtLine { source, .. } => source.key(),
            ConfigError::UnknownPreset(_) | ConfigError::Parse(_) => None,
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

/// Text cut to at most `max` characters (with `…`), so that a hostile value cannot flood a message.
pub fn clip(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        text.to_string()
    } else {
        let mut s: String = text.chars().take(max).collect();
        s.push('…');
        s
    }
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
