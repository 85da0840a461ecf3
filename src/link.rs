//! Share links: a scenario as the fragment of a URL, so that a teacher can hand a set-up to a
//! class by sending a link.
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
//!   (at most [`LINK_START_COST_MAX`] steps of paper1's cost: [`start_cost`]);
//! - `zoom=` (optional): the presentation zoom of text and widgets, in [0.5, 3] (`zoom=1.5` for a
//!   projector); a link without it keeps the zoom the viewer has.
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
use crate::sim::error::{ConfigError, clip, num};
use crate::sim::scenario::validate::bounds;
use crate::sim::scenario::{PRESETS, preset_info, preset_list};
use crate::sim::{Edit, ScenarioConfig};

/// A link longer than this is refused as a whole \[characters\] (a full scenario with a 1000-row
/// schedule fits).
pub const MAX_LINK_CHARS: usize = 64 * 1024;
/// Links longer than this are hard to send (Falstad's simulator warns at the same length)
/// \[characters\]; the app says so next to "Copy link".
pub const LONG_LINK_CHARS: usize = 2000;
/// The most `key=value` parameters a link may have (every key of the scenario is about 40).
pub const MAX_PARAMS: usize = 200;
/// The most work `t=` may ask for before the page shows, in steps of paper1 (≈ 1 s in the
/// browser, 10 000 s of paper1 at dt = 0.05 s): a link cannot hang the page. See [`start_cost`].
pub const LINK_START_COST_MAX: f64 = bounds::LINK_START_COST_MAX;
/// The most steps `t=` may ask for (a step costs at least one paper1 step).
pub const MAX_START_STEPS: u64 = bounds::LINK_START_COST_MAX as u64;
/// `text` escaped for a link's value (`%XX` for what a fragment cannot hold).
pub fn encode_value(text: &str) -> String {
    encode(text)
}

/// The presentation zooms a link may ask for (`zoom=`): egui's zoom factor of text and widgets.
pub const ZOOM_RANGE: std::ops::RangeInclusive<f32> = 0.5..=3.0;

/// The fastest finite `speed=` (simulated s per wall s): the session's, as `dpLab.speed`.
pub use crate::session::MAX_SPEED;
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
    /// `zoom=`: the presentation zoom of the text and widgets ([`ZOOM_RANGE`]).
    pub zoom: Option<f32>,
    /// `compare=KEY:VALUE`: a compared run with this one difference ([`crate::compare`]).
    pub compare: Option<Edit>,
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
    /// The link without its start-up (`t_s` = `None`) when the start-up alone was refused.
    pub without_start: Option<Box<Link>>,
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
    /// The presentation zoom (a good link's `zoom=`).
    pub zoom: Option<f32>,
    /// The compared run's difference (a good link's `compare=`).
    pub compare: Option<Edit>,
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
/// and every problem reported, each naming its key; then the edits are validated together, and
/// the cost of the start-up `t=` is bounded ([`start_cost`]).
pub fn parse(text: &str) -> Result<Link, LinkError> {
    let parts = split_params(fragment_of(text))?;
    let mut p = Params::default();
    for part in parts {
        p.read(part);
    }
    let preset = p.preset.unwrap_or_else(|| PRESETS[0].name.to_string());
    // The edits that could be read are validated together even when others could not, so that
    // the notice names every bad key at once (the first rule each batch breaks).
    let config = ScenarioConfig::from_layers(&preset, &[], &p.edits);
    if let Err(e) = &config {
        p.problems.push(short_message(e));
    }
    let config = match config {
        Ok(c) if p.problems.is_empty() => c,
        _ => return Err(LinkError { preset, problems: p.problems, without_start: None }),
    };
    let link =
        Link { preset, edits: p.edits, t_s: p.t_s, speed: p.speed, zoom: p.zoom, compare: p.compare, config };
    match link.t_s.map(|t| (t, start_cost(&link.config, t))) {
        Some((t, cost)) if cost > LINK_START_COST_MAX => Err(too_costly(link, t, cost)),
        _ => Ok(link),
    }
}

/// The work of running `c` from 0 to `t` before the page shows, in paper1 steps: the steps times
/// the cost of one ([`ScenarioConfig::step_cost`], which grows with the sea's components). A
/// step count alone would let a JONSWAP sea of 1000 components at a small dt freeze the page.
pub fn start_cost(c: &ScenarioConfig, t_s: f64) -> f64 {
    (t_s / c.dt).round() * c.step_cost()
}

/// The refusal of a start-up that costs too much; the link itself can still open, at t = 0.
fn too_costly(link: Link, t: f64, cost: f64) -> LinkError {
    let max_t = LINK_START_COST_MAX / link.config.step_cost() * link.config.dt;
    let problem = format!(
        "t: must be ≤ {} s for this scenario (got {}): running there costs {} steps of paper1 \
         (dt = {} s, {} per step), more than the {} a link may ask for, so that it cannot hang the page",
        num(max_t.floor()),
        num(t),
        num(cost),
        num(link.config.dt),
        num(link.config.step_cost()),
        num(LINK_START_COST_MAX)
    );
    let preset = link.preset.clone();
    LinkError { preset, problems: vec![problem], without_start: Some(Box::new(Link { t_s: None, ..link })) }
}

/// The parameters of a fragment, or a refusal of all of it (too long, too many).
fn split_params(frag: &str) -> Result<Vec<&str>, LinkError> {
    let fail = |problem: String| LinkError {
        preset: PRESETS[0].name.to_string(),
        problems: vec![problem],
        without_start: None,
    };
    let chars = frag.chars().count();
    if chars > MAX_LINK_CHARS {
        return Err(fail(format!(
            "link: longer than {MAX_LINK_CHARS} characters (got {chars}); nothing of it was used"
        )));
    }
    let parts: Vec<&str> = frag.split('&').filter(|p| !p.is_empty()).collect();
    if parts.len() > MAX_PARAMS {
        return Err(fail(format!(
            "link: more than {MAX_PARAMS} parameters (got {}); nothing of it was used",
            parts.len()
        )));
    }
    Ok(parts)
}

/// What the parameters of a link say, and what is wrong with them.
#[derive(Default)]
struct Params {
    preset: Option<String>,
    t_s: Option<f64>,
    speed: Option<f64>,
    zoom: Option<f32>,
    compare: Option<Edit>,
    edits: Vec<Edit>,
    seen: Vec<String>,
    problems: Vec<String>,
}

impl Params {
    /// Reads one `key=value`, or notes why not.
    fn read(&mut self, part: &str) {
        let Some((raw_key, raw_value)) = part.split_once('=') else {
            self.problems.push(format!("{}: expected key=value", clip(&decode_lossy(part), 40)));
            return;
        };
        let key = match decode(raw_key) {
            Ok(k) => k.trim().to_string(),
            Err(why) => return self.problems.push(format!("{}: {why}", clip(raw_key, 40))),
        };
        let value = match decode(raw_value) {
            Ok(v) => v,
            Err(why) => return self.problems.push(format!("{}: {why}", clip(&key, 40))),
        };
        if self.seen.contains(&key) {
            return self.problems.push(format!("{}: given twice; give each key once", clip(&key, 40)));
        }
        self.seen.push(key.clone());
        let got = || clip(value.trim(), 40);
        match key.as_str() {
            "preset" => match preset_info(value.trim()) {
                Some(p) => self.preset = Some(p.name.to_string()),
                None => {
                    self.problems.push(format!("preset: must be one of {} (got {})", preset_list(), got()))
                }
            },
            "t" => match value.trim().parse::<f64>() {
                Ok(t) if t.is_finite() && t >= 0.0 => self.t_s = Some(t),
                _ => self
                    .problems
                    .push(format!("t: must be a time ≥ 0 s to start paused at, e.g. t=250 (got {})", got())),
            },
            "speed" => match parse_speed(&value) {
                Some(s) => self.speed = Some(s),
                None => self.problems.push(format!(
                    "speed: must be a number in [0, {MAX_SPEED:e}] (0 pauses) or max (got {})",
                    got()
                )),
            },
            "compare" => match value.split_once(':').map(|(k, v)| Edit::parse(k.trim(), v)) {
                Some(Ok(e)) => self.compare = Some(e),
                Some(Err(e)) => self.problems.push(format!("compare: {}", short_message(&e))),
                None => self.problems.push(format!(
                    "compare: must be KEY:VALUE, the compared run's one difference, e.g. \
                     compare=corrector.mode:wave_filter (got {})",
                    got()
                )),
            },
            "zoom" => match value.trim().parse::<f32>() {
                Ok(z) if ZOOM_RANGE.contains(&z) => self.zoom = Some(z),
                _ => self.problems.push(format!(
                    "zoom: must be a factor in [{}, {}] (presentation mode, e.g. zoom=1.5; got {})",
                    ZOOM_RANGE.start(),
                    ZOOM_RANGE.end(),
                    got()
                )),
            },
            _ => match Edit::parse(&key, &value) {
                Ok(e) => self.edits.push(e),
                Err(e) => self.problems.push(short_message(&e)),
            },
        }
    }
}

/// Opens a link: its configuration, or — when any part of it is bad — its preset as it is with a
/// notice naming each bad key and why. A link whose only fault is a start-up `t=` that costs too
/// much opens at t = 0, saying so. Never fails.
pub fn open(text: &str) -> Opened {
    match parse(text) {
        Ok(link) => Opened {
            config: link.config,
            t_s: link.t_s,
            speed: link.speed,
            zoom: link.zoom,
            compare: link.compare,
            notice: String::new(),
        },
        Err(LinkError { without_start: Some(link), problems, .. }) => {
            let notice = format!("The link opened at t = 0 s, without its start-up: {}", problems.join("; "));
            Opened {
                config: link.config,
                t_s: None,
                speed: link.speed,
                zoom: link.zoom,
                compare: link.compare,
                notice,
            }
        }
        Err(e) => {
            let config = ScenarioConfig::preset(&e.preset).unwrap_or_else(|_| ScenarioConfig::paper1());
            let notice = format!("The link was not used; {} opened as it is. {e}", config.name);
            Opened { config, t_s: None, speed: None, zoom: None, compare: None, notice }
        }
    }
}

/// The fragment (without `#`) of a link to `c`: the preset it differs least from, then each key
/// that differs (in the order of [`Key::ALL`]), `t=` and `speed=` when given. [`parse`] of it
/// gives `c` back exactly (floats are written in their shortest round-trip form).
pub fn fragment(c: &ScenarioConfig, t_s: Option<f64>, speed: Option<f64>) -> String {
    let mut best: Option<(&str, Vec<(Key, toml::Value)>)> = None;
    for p in PRESETS {
        let diff = differences(c, &(p.build)());
        if best.as_ref().is_none_or(|(_, d)| diff.len() < d.len()) {
            best = Some((p.name, diff));
        }
    }
    let (preset, diff) = best.unwrap_or((PRESETS[0].name, Vec::new()));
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
        ConfigError::UnknownKey { key, suggestion } => match suggestion {
            Some(k) => format!("{key}: not a key of the scenario; did you mean `{k}`?"),
            None => format!("{key}: not a key of the scenario (`dp-sim keys` lists them)"),
        },
        other => other.to_string(),
    }
}

mod text;
use text::{compact, decode, decode_lossy, encode, number_text};

#[cfg(test)]
mod tests;
