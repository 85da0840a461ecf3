//! Share links: a scenario as the fragment of a URL, so that a teacher can hand a set-up to a
//! class by sending a link (issue 11).
//!
//! ```text
//! https://…/dp-lab/#preset=paper2&wave.omega=0.3&corrector.mode=fixed&corrector.fixed_omega=0.455&t=250&speed=10
//! ```
//!
//! - `preset=` names the preset the link starts from (`paper1` when missing);
//! - every other `key=value` is one dotted key of `--set` (the vocabulary of [`crate::sim::edit`]),
//!   URL-encoded; [`fragment`] writes only the keys that differ from the preset it starts from (the
//!   preset that needs the fewest), `wave.omega`/`setpoint` for a one-row schedule;
//! - `t=` (optional, seconds): the page starts paused at t, having run the simulation there
//!   (at most [`MAX_START_STEPS`] steps);
//! - `speed=` (optional): simulated s per wall s, `0` (paused) … `1e6` or `max`. With `t=` and a
//!   speed > 0, the run goes on from t at that speed.
//!
//! A link is text a stranger wrote. It is read through the same typed edits and validation as
//! every other input ([`Edit::parse`], then [`ScenarioConfig::from_layers`], validated once), and
//! [`open`] never fails: a bad link opens its preset as it is, with a notice that names each bad
//! key and why. Nothing here touches a browser, a file or a clock, so the CLI, the native app and
//! `window.dpLab` share it.

use std::fmt::Write as _;

use crate::sim::edit::{self, Key};
use crate::sim::error::{ConfigError, clip};
use crate::sim::scenario::PRESETS;
use crate::sim::{Edit, ScenarioConfig};

/// A link longer than this is refused as a whole \[characters\] (a full scenario with a 1000-row
/// schedule fits).
pub const MAX_LINK_CHARS: usize = 64 * 1024;
/// Links longer than this are hard to send (Falstad's simulator warns at the same length)
/// \[characters\]; the app says so next to "Copy link".
pub const LONG_LINK_CHARS: usize = 2000;
/// The most `key=value` parameters a link may have (every key of the scenario is about 40).
pub const MAX_PARAMS: usize = 200;
/// The most steps `t=` may ask for before the page shows (≈ 1 s in the browser, 10 000 s at
/// dt = 0.05 s): a link cannot hang the page.
pub const MAX_START_STEPS: u64 = 200_000;
/// The fastest finite `speed=` (simulated s per wall s), as `dpLab.speed`.
pub const MAX_SPEED: f64 = 1e6;
/// Bad parameters named in one notice; the rest are counted.
const MAX_NAMED: usize = 4;

/// A parsed, validated link.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The preset it starts from.
    pub preset: String,
    /// Its edits, in the order given.
    pub edits: Vec<Edit>,
    /// `t=`: start paused at this time \[s\].
    pub t_s: Option<f64>,
    /// `speed=`: simulated s per wall s (∞ = as fast as possible).
    pub speed: Option<f64>,
    /// The configuration: the preset with the edits, validated.
    pub config: ScenarioConfig,
}

/// Why a link was not used: the preset it named (or `paper1`) and every problem, each naming the
/// key.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkError {
    /// The preset to open instead (the link's own, if that part was fine).
    pub preset: String,
    /// One message per bad parameter, `key: why`.
    pub problems: Vec<String>,
}

impl std::fmt::Display for LinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let shown: Vec<&str> = self.problems.iter().take(MAX_NAMED).map(String::as_str).collect();
        write!(f, "{}", shown.join("; "))?;
        if self.problems.len() > MAX_NAMED {
            write!(f, "; and {} more", self.problems.len() - MAX_NAMED)?;
        }
        Ok(())
    }
}

impl std::error::Error for LinkError {}

/// What opening a link gives: always a valid configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Opened {
    /// The link's configuration, or its preset when the link was bad.
    pub config: ScenarioConfig,
    /// Start paused at this time \[s\] (a good link's `t=`).
    pub t_s: Option<f64>,
    /// The speed to run at (a good link's `speed=`).
    pub speed: Option<f64>,
    /// Empty, or why the link was not used (naming each bad key).
    pub notice: String,
}

/// The fragment part of `text`: what follows the first `#` (a whole URL or `#…`), or all of it
/// (a bare `preset=…&…`). A URL without a fragment has none (empty).
pub fn fragment_of(text: &str) -> &str {
    let text = text.trim();
    match text.split_once('#') {
        Some((_, frag)) => frag,
        None if text.contains("://") => "",
        None => text,
    }
}

/// Whether `text` carries a link at all (a non-empty fragment): an empty `#` is no link.
pub fn has_link(text: &str) -> bool {
    !fragment_of(text).trim_matches('&').is_empty()
}

/// Parses and validates a link (a URL, `#fragment` or bare fragment). Every parameter is read
/// and every problem reported, each naming its key; then the edits are validated together.
pub fn parse(text: &str) -> Result<Link, LinkError> {
    let frag = fragment_of(text);
    let fail = |preset: &str, problems: Vec<String>| LinkError { preset: preset.to_string(), problems };
    let chars = frag.chars().count();
    if chars > MAX_LINK_CHARS {
        return Err(fail(
            PRESETS[0],
            vec![format!(
                "link: longer than {MAX_LINK_CHARS} characters (got {chars}); nothing of it was used"
            )],
        ));
    }
    let parts: Vec<&str> = frag.split('&').filter(|p| !p.is_empty()).collect();
    if parts.len() > MAX_PARAMS {
        return Err(fail(
            PRESETS[0],
            vec![format!(
                "link: more than {MAX_PARAMS} parameters (got {}); nothing of it was used",
                parts.len()
            )],
        ));
    }

    let mut problems = Vec::new();
    let mut preset: Option<String> = None;
    let mut t_s: Option<f64> = None;
    let mut speed: Option<f64> = None;
    let mut edits: Vec<Edit> = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    for part in parts {
        let Some((raw_key, raw_value)) = part.split_once('=') else {
            problems.push(format!("{}: expected key=value", clip(&decode_lossy(part), 40)));
            continue;
        };
        let key = match decode(raw_key) {
            Ok(k) => k.trim().to_string(),
            Err(why) => {
                problems.push(format!("{}: {why}", clip(raw_key, 40)));
                continue;
            }
        };
        let value = match decode(raw_value) {
            Ok(v) => v,
            Err(why) => {
                problems.push(format!("{}: {why}", clip(&key, 40)));
                continue;
            }
        };
        if seen.contains(&key) {
            problems.push(format!("{}: given twice; give each key once", clip(&key, 40)));
            continue;
        }
        seen.push(key.clone());
        match key.as_str() {
            "preset" => match PRESETS.iter().find(|p| **p == value.trim()) {
                Some(p) => preset = Some((*p).to_string()),
                None => problems.push(format!(
                    "preset: must be one of {} (got {})",
                    PRESETS.join(", "),
                    clip(value.trim(), 40)
                )),
            },
            "t" => match value.trim().parse::<f64>() {
                Ok(t) if t.is_finite() && t >= 0.0 => t_s = Some(t),
                _ => problems.push(format!(
                    "t: must be a time ≥ 0 s to start paused at, e.g. t=250 (got {})",
                    clip(value.trim(), 40)
                )),
            },
            "speed" => match parse_speed(&value) {
                Some(s) => speed = Some(s),
                None => problems.push(format!(
                    "speed: must be a number in [0, {MAX_SPEED:e}] (0 pauses) or max (got {})",
                    clip(value.trim(), 40)
                )),
            },
            _ => match Edit::parse(&key, &value) {
                Ok(e) => edits.push(e),
                Err(e) => problems.push(short_message(&e)),
            },
        }
    }
    let preset = preset.unwrap_or_else(|| PRESETS[0].to_string());
    // The edits that could be read are validated together even when others could not, so that
    // the notice names every bad key at once (the first rule each batch breaks).
    let config = ScenarioConfig::from_layers(&preset, &[], &edits);
    if let Err(e) = &config {
        problems.push(short_message(e));
    }
    let config = match config {
        Ok(c) if problems.is_empty() => c,
        _ => return Err(fail(&preset, problems)),
    };
    if let Some(t) = t_s {
        let max_t = MAX_START_STEPS as f64 * config.dt;
        if t > max_t {
            return Err(fail(
                &preset,
                vec![format!(
                    "t: must be ≤ {max_t} s ({MAX_START_STEPS} steps of dt = {} s) (got {t})",
                    config.dt
                )],
            ));
        }
    }
    Ok(Link { preset, edits, t_s, speed, config })
}

/// Opens a link: its configuration, or — when any part of it is bad — its preset as it is with a
/// notice naming each bad key and why. Never fails.
pub fn open(text: &str) -> Opened {
    match parse(text) {
        Ok(link) => Opened { config: link.config, t_s: link.t_s, speed: link.speed, notice: String::new() },
        Err(e) => {
            let config = ScenarioConfig::preset(&e.preset).unwrap_or_else(|_| ScenarioConfig::paper1());
            let notice = format!("The link was not used; {} opened as it is. {e}", config.name);
            Opened { config, t_s: None, speed: None, notice }
        }
    }
}

/// The fragment (without `#`) of a link to `c`: the preset it differs least from, then each key
/// that differs (in the order of [`Key::ALL`]), `t=` and `speed=` when given. [`parse`] of it
/// gives `c` back exactly (floats are written in their shortest round-trip form).
pub fn fragment(c: &ScenarioConfig, t_s: Option<f64>, speed: Option<f64>) -> String {
    let mut best: Option<(&str, Vec<(Key, toml::Value)>)> = None;
    for name in PRESETS {
        let Ok(base) = ScenarioConfig::preset(name) else { continue };
        let diff = differences(c, &base);
        if best.as_ref().is_none_or(|(_, d)| diff.len() < d.len()) {
            best = Some((name, diff));
        }
    }
    let (preset, diff) = best.unwrap_or((PRESETS[0], Vec::new()));
    let mut out = format!("preset={preset}");
    for (key, value) in diff {
        let _ = write!(out, "&{}={}", key.name(), encode(&compact(&value, true)));
    }
    if let Some(t) = t_s {
        let _ = write!(out, "&t={}", number_text(t));
    }
    if let Some(s) = speed {
        let text = if s.is_infinite() { "max".to_string() } else { number_text(s) };
        let _ = write!(out, "&speed={text}");
    }
    out
}

/// The keys whose value in `c` differs from `base`, with `c`'s value; a one-row schedule from
/// t = 0 as the short key (`wave.omega=0.3`, `setpoint=10,20,30`).
fn differences(c: &ScenarioConfig, base: &ScenarioConfig) -> Vec<(Key, toml::Value)> {
    let mut out = Vec::new();
    for &key in Key::ALL {
        // The two short keys stand for a schedule; they are written in its place below.
        if matches!(key, Key::WaveOmega | Key::Setpoint) {
            continue;
        }
        let (Some(mine), theirs) = (edit::value_of(c, key), edit::value_of(base, key)) else { continue };
        if theirs.as_ref() == Some(&mine) {
            continue;
        }
        let short = match key {
            Key::WaveSchedule if c.wave.schedule.len() == 1 && c.wave.schedule.rows()[0].0 == 0.0 => {
                edit::value_of(c, Key::WaveOmega).map(|v| (Key::WaveOmega, v))
            }
            Key::Setpoints if c.setpoints.len() == 1 && c.setpoints.rows()[0].0 == 0.0 => {
                edit::value_of(c, Key::Setpoint).map(|v| (Key::Setpoint, v))
            }
            _ => None,
        };
        out.push(short.unwrap_or((key, mine)));
    }
    out
}

/// `max`/`inf`/`infinity` or a number in [0, [`MAX_SPEED`]].
fn parse_speed(text: &str) -> Option<f64> {
    let t = text.trim();
    if ["max", "inf", "infinity"].iter().any(|w| t.eq_ignore_ascii_case(w)) {
        return Some(f64::INFINITY);
    }
    t.parse::<f64>().ok().filter(|s| (0.0..=MAX_SPEED).contains(s))
}

/// A core error as a link notice wants it: the unknown-key message without the list of every key.
fn short_message(e: &ConfigError) -> String {
    match e {
        ConfigError::UnknownKey { key, .. } => {
            format!("{key}: not a key of the scenario (`dp-sim keys` lists them)")
        }
        other => other.to_string(),
    }
}

/// A number as the core reads it back exactly: integers without a fraction, others in Rust's
/// shortest round-trip form (`0.455`, `1e-12`).
fn number_text(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 { format!("{}", x as i64) } else { format!("{x:?}") }
}

/// A TOML value as short text that [`Edit::parse`] reads back: bare words, numbers in their
/// shortest form, a top-level list of scalars without brackets (`2.7,1.75,1.5`).
fn compact(v: &toml::Value, top: bool) -> String {
    use toml::Value as V;
    match v {
        V::Integer(i) => i.to_string(),
        V::Float(x) if x.is_nan() => "nan".into(),
        V::Float(x) if x.is_infinite() => if *x > 0.0 { "inf" } else { "-inf" }.into(),
        V::Float(x) => number_text(*x),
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

/// Percent-encodes everything but the unreserved characters and `,` `:` (which fragments allow
/// and lists use), so that `&`, `=`, `#`, `+`, brackets, quotes and spaces survive any mail or
/// chat program.
fn encode(text: &str) -> String {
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
fn decode(text: &str) -> Result<String, String> {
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

fn decode_lossy(text: &str) -> String {
    decode(text).unwrap_or_else(|_| text.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::{ModeSetting, PsiA, RetunePolicy};
    use crate::sim::schedule::Schedule;

    fn round_trip(c: &ScenarioConfig) -> ScenarioConfig {
        let frag = fragment(c, None, None);
        match parse(&frag) {
            Ok(link) => link.config,
            Err(e) => panic!("{frag}: {e}"),
        }
    }

    #[test]
    fn a_preset_is_one_parameter_and_an_edit_one_more() {
        assert_eq!(fragment(&ScenarioConfig::paper2(), None, None), "preset=paper2");
        let mut c = ScenarioConfig::paper2();
        c.wave.schedule = Schedule::constant(0.3);
        c.corrector.mode = ModeSetting::Fixed;
        assert_eq!(
            fragment(&c, Some(250.0), Some(f64::INFINITY)),
            "preset=paper2&wave.omega=0.3&corrector.mode=fixed&t=250&speed=max"
        );
    }

    #[test]
    fn config_to_link_to_config_is_the_identity() {
        let mut c = ScenarioConfig::paper2();
        c.wave.schedule = Schedule::constant(0.3);
        c.wave.noise = 0.2;
        c.corrector.mode = ModeSetting::Fixed;
        c.corrector.fixed_omega = 0.455;
        c.corrector.retune = RetunePolicy::Threshold;
        c.corrector.psi_a = PsiA::Measured;
        c.estimator.prefilter = true;
        c.estimator.channels = [true, false, true];
        c.load.d0 = [1.5e5, -2e4, 1e-7];
        c.setpoints = Schedule::new(vec![(0.0, [1.0, 2.0, 3.0]), (123.45, [4.0, 5.0, 6.0])]).expect("rows");
        c.name = "Lab 3 & friends = \"fun\" #1".into();
        c.seed = 42;
        assert_eq!(round_trip(&c), c);
        // A full-precision number survives (shortest round-trip form).
        c.estimator.gain = 0.1 + 0.2;
        c.wave.amplitude = [1.0 / 3.0, std::f64::consts::PI, 1e-9];
        assert_eq!(round_trip(&c), c);
        let mut one_row = ScenarioConfig::paper1();
        one_row.setpoints = Schedule::constant([-5.0, 7.5, 350.0]);
        assert!(fragment(&one_row, None, None).contains("&setpoint=-5,7.5,350"));
        assert_eq!(round_trip(&one_row), one_row);
    }

    #[test]
    fn random_edits_of_every_numeric_key_round_trip() {
        // SplitMix64: deterministic, no dependency.
        let mut state = 0x1234_5678_9abc_def0_u64;
        let mut next = move || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            (z ^ (z >> 31)) as f64 / u64::MAX as f64
        };
        for _ in 0..200 {
            let mut c = if next() < 0.5 { ScenarioConfig::paper1() } else { ScenarioConfig::paper2() };
            c.wave.noise = 0.5 * next();
            c.wave.amplitude[1] = 5.0 * next();
            c.load.d0 = [1e6 * (next() - 0.5), 1e6 * (next() - 0.5), 1e7 * (next() - 0.5)];
            c.corrector.fixed_omega = 0.2 + next();
            c.estimator.gain = 0.01 + next();
            c.corrector.switch_time = (1000.0 * next()).round();
            if next() < 0.3 {
                c.wave.schedule = Schedule::constant(0.2 + 0.5 * next());
            }
            assert!(c.validate().is_ok());
            assert_eq!(round_trip(&c), c);
        }
    }

    #[test]
    fn t_and_speed_are_read_and_bounded() {
        let l = parse("#preset=paper1&t=250&speed=10").expect("link");
        assert_eq!((l.t_s, l.speed), (Some(250.0), Some(10.0)));
        assert_eq!(parse("speed=max").expect("max").speed, Some(f64::INFINITY));
        let e = parse("preset=paper1&t=1e9").expect_err("too far").to_string();
        assert!(e.starts_with("t: must be ≤ 10000 s"), "{e}");
        for bad in ["t=-1", "t=nan", "t=inf", "speed=-1", "speed=fast", "speed=1e7"] {
            let e = parse(bad).expect_err(bad).to_string();
            assert!(e.starts_with(bad.split('=').next().unwrap_or("")), "{bad}: {e}");
        }
    }

    #[test]
    fn a_whole_url_or_a_bare_fragment_is_read() {
        let want = parse("preset=paper2&wave.noise=0.1").expect("bare");
        assert_eq!(parse("https://example.org/dp/#preset=paper2&wave.noise=0.1").expect("url"), want);
        assert_eq!(parse("#preset=paper2&&wave.noise=0.1&").expect("hash"), want);
        assert!(!has_link("https://example.org/dp/"));
        assert!(!has_link("#"));
        assert!(has_link("#preset=paper1"));
        assert_eq!(parse("").expect("empty").config, ScenarioConfig::paper1());
    }

    #[test]
    fn a_bad_link_opens_its_preset_with_a_notice_naming_each_bad_key() {
        let o = open("#preset=paper2&wave.omega=99&corrector.mode=fixed");
        assert_eq!(o.config, ScenarioConfig::paper2());
        assert!(o.notice.contains("wave.omega") && o.notice.contains("99"), "{}", o.notice);
        assert_eq!((o.t_s, o.speed), (None, None));

        let o = open("preset=paper2&corrector.mode=sideways&no.such.key=1&estimator.h=4.01&t=5");
        assert_eq!(o.config.name, "paper2");
        for named in ["corrector.mode", "no.such.key", "estimator.h"] {
            assert!(o.notice.contains(named), "{named}: {}", o.notice);
        }
        assert!(o.notice.len() < 600, "short: {}", o.notice);
        // estimator.h = 4.01 parses; the validation names it once the parse problems are fixed.
        let o = open("preset=paper2&estimator.h=4.01");
        assert!(o.notice.contains("estimator.h") && o.notice.contains("multiple of dt"), "{}", o.notice);

        assert!(open("preset=paper3").notice.contains("preset: must be one of paper1, paper2"));
        assert_eq!(open("preset=paper3&wave.noise=0.1").config, ScenarioConfig::paper1());
        assert!(open("preset=paper1&preset=paper2").notice.contains("preset: given twice"));
        assert!(open("wave.omega=0.3&wave.schedule=[[0,0.4]]").notice.contains("wave.omega"));
    }

    #[test]
    fn hostile_links_are_refused_in_a_few_words() {
        let cases = [
            "%".to_string(),
            "wave.noise=%zz".into(),
            "wave.noise=%ff%fe".into(),
            "=1".into(),
            "justtext".into(),
            "dt=1e-9".into(),
            "t_end=1e300".into(),
            "wave.noise=nan".into(),
            "setpoints=".into(),
            format!("name={}", "x".repeat(70_000)),
            format!("wave.noise={}", "9".repeat(10_000)),
            "&".repeat(10_000) + "wave.noise=-1",
            (0..300).map(|i| format!("k{i}=1")).collect::<Vec<_>>().join("&"),
            "seed=99999999999999999999999".into(),
            "wave.amplitude=[1,2]".into(),
            "setpoints=[[0,1,2,3],[0,1,2,3]]".into(),
            "corrector.alpha=[[[0,1],[1,1]],[[0,1],[1,1]],[[0,1],[1,1]]]".into(),
        ];
        for case in &cases {
            let o = open(case);
            assert!(!o.notice.is_empty(), "{}: accepted", clip(case, 60));
            assert!(o.notice.chars().count() < 800, "{}: {}", clip(case, 60), clip(&o.notice, 900));
            assert!(o.config.validate().is_ok());
        }
    }

    #[test]
    fn encoding_keeps_separators_inside_values() {
        assert_eq!(encode("a&b=c #d+[1]"), "a%26b%3Dc%20%23d%2B%5B1%5D");
        assert_eq!(decode("a%26b%3Dc%20%23d%2B%5B1%5D").as_deref(), Ok("a&b=c #d+[1]"));
        assert_eq!(decode("1e+5").as_deref(), Ok("1e+5"));
        assert!(decode("%e2%82").is_err());
        assert_eq!(decode("%CF%88").as_deref(), Ok("ψ"));
    }
}
