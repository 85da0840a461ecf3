//! The lesson file: TOML read into spanned raw tables ([`raw`]: toml's spans give every error its
//! line; a key the format does not have is refused), then into the model, each
//! set-up through the readers of links and scenario files; and the model written back.

use toml::Spanned;

use super::check::Check;
use super::plan::StepLines;
use super::{Controls, Lesson, LessonError, MAX_CHECKS, MAX_FILE_BYTES, MAX_LESSON_TIME_S, MAX_LINE_CHARS};
use super::{MAX_STEP_TIME_S, MAX_STEPS, MAX_TEXT_CHARS, PLOT_IDS, Setup, Step, StepPlan};
use crate::sim::edit::Key;
use crate::sim::error::{clip, num};
use crate::sim::scenario::file::edits_from_toml;
use crate::sim::{Edit, ScenarioConfig};

mod question;
mod raw;

type S<T> = Spanned<T>;

#[derive(Debug)]
pub(super) struct RawLesson {
    title: S<String>,
    audience: S<String>,
    steps: Vec<S<RawStep>>,
}

#[derive(Debug)]
struct RawStep {
    title: Option<S<String>>,
    link: Option<S<String>>,
    preset: Option<S<String>>,
    scenario: Option<S<String>>,
    continues: Option<S<bool>>,
    set: Option<Vec<S<String>>>,
    start_s: Option<S<f64>>,
    speed: Option<S<f64>>,
    pause_s: Option<S<f64>>,
    first: S<String>,
    why: S<String>,
    plot: S<String>,
    shown: Vec<S<String>>,
    locked: Vec<S<String>>,
    hidden: Vec<S<String>>,
    checks: Vec<S<String>>,
    question: Option<S<question::RawQuestion>>,
}

/// Turns spans into lines.
pub(super) struct Lines<'a>(&'a str);

impl Lines<'_> {
    pub(super) fn of<T>(&self, s: &S<T>) -> usize {
        let start = s.span().start.min(self.0.len());
        self.0.as_bytes()[..start].iter().filter(|&&b| b == b'\n').count() + 1
    }

    /// An error of an embedded scenario, at its own line of the lesson file when it names one.
    fn scenario_err(&self, s: &S<String>, e: crate::sim::ConfigError) -> LessonError {
        let base = self.of(s);
        let rest = self.0.get(s.span().start..).unwrap_or("");
        // A multi-line string's first line break is not part of its value.
        let skipped = ["\"\"\"\n", "\"\"\"\r\n", "'''\n", "'''\r\n"].iter().any(|q| rest.starts_with(q));
        match e {
            crate::sim::ConfigError::AtLine { line, error } => LessonError {
                line: Some(base + usize::from(skipped) + line - 1),
                message: format!("scenario: {error}"),
            },
            other => LessonError { line: Some(base), message: format!("scenario: {other}") },
        }
    }

    pub(super) fn err<T>(&self, s: &S<T>, message: impl Into<String>) -> LessonError {
        LessonError { line: Some(self.of(s)), message: message.into() }
    }
}

/// A text of at most `max` characters, without control characters but line breaks and tabs.
pub(super) fn text(l: &Lines<'_>, s: &S<String>, what: &str, max: usize) -> Result<String, LessonError> {
    let t = s.get_ref();
    let chars = t.chars().count();
    if chars > max {
        return Err(l.err(s, format!("{what}: at most {max} characters (got {chars})")));
    }
    // Titles and choices are one line; the texts may hold line breaks.
    let multiline = max > MAX_LINE_CHARS;
    if t.chars().any(|c| c.is_control() && c != '\t' && !(multiline && (c == '\n' || c == '\r'))) {
        return Err(l.err(s, format!("{what}: holds a line break or another control character")));
    }
    Ok(t.trim().to_string())
}

pub(super) fn parse(source: &str) -> Result<Lesson, LessonError> {
    if source.len() > MAX_FILE_BYTES {
        return Err(LessonError {
            line: None,
            message: format!("larger than {MAX_FILE_BYTES} bytes (1 MiB)"),
        });
    }
    let doc = toml::de::DeTable::parse(source).map_err(|e| {
        let line = e.span().map(|s| {
            source.as_bytes()[..s.start.min(source.len())].iter().filter(|&&b| b == b'\n').count() + 1
        });
        LessonError { line, message: clip(e.message(), 200) }
    })?;
    let raw = raw::lesson(raw::At(source), &doc)?;
    let l = Lines(source);
    if raw.steps.is_empty() {
        return Err(l.err(&raw.title, "a lesson needs at least one [[steps]]"));
    }
    if raw.steps.len() > MAX_STEPS {
        return Err(
            l.err(&raw.steps[MAX_STEPS], format!("at most {MAX_STEPS} steps (got {})", raw.steps.len()))
        );
    }
    let title = text(&l, &raw.title, "title", MAX_LINE_CHARS)?;
    let audience = text(&l, &raw.audience, "audience", MAX_LINE_CHARS)?;
    let mut steps = Vec::new();
    let mut lines = Vec::new();
    for (i, s) in raw.steps.iter().enumerate() {
        let (step, line) = step(&l, s)
            .map_err(|e| LessonError { message: format!("step {}: {}", i + 1, e.message), ..e })?;
        steps.push(step);
        lines.push(line);
    }
    let lesson = Lesson { title, audience, steps };
    super::plan::plan_with(&lesson, &lines)?;
    Ok(lesson)
}

fn step(l: &Lines<'_>, s: &S<RawStep>) -> Result<(Step, StepLines), LessonError> {
    let r = s.get_ref();
    let mut lines = StepLines { step: Some(l.of(s)), ..StepLines::default() };
    lines.setup = [
        r.link.as_ref().map(|x| l.of(x)),
        r.scenario.as_ref().map(|x| l.of(x)),
        r.continues.as_ref().map(|x| l.of(x)),
    ]
    .into_iter()
    .flatten()
    .next();
    let setup = setup(l, s, &mut lines)?;
    let number = |v: &Option<S<f64>>, what: &str, max: f64| -> Result<Option<f64>, LessonError> {
        match v {
            Some(x) if !(x.get_ref().is_finite() && (0.0..=max).contains(x.get_ref())) => {
                Err(l.err(x, format!("{what}: must be in [0, {}] (got {})", num(max), num(*x.get_ref()))))
            }
            Some(x) => Ok(Some(*x.get_ref())),
            None => Ok(None),
        }
    };
    lines.start = r.start_s.as_ref().map(|x| l.of(x));
    lines.pause = r.pause_s.as_ref().map(|x| l.of(x));
    let plot = r.plot.get_ref().trim().to_string();
    if !PLOT_IDS.contains(&plot.as_str()) {
        return Err(l.err(
            &r.plot,
            format!("plot: must be one of {} (got {})", PLOT_IDS.join(", "), clip(&plot, 40)),
        ));
    }
    if r.checks.len() > MAX_CHECKS {
        return Err(l.err(&r.checks[MAX_CHECKS], format!("at most {MAX_CHECKS} checks a step")));
    }
    let mut checks = Vec::new();
    for c in &r.checks {
        checks.push(
            Check::parse(c.get_ref())
                .map_err(|e| l.err(c, format!("check `{}`: {e}", clip(c.get_ref(), 80))))?,
        );
        lines.checks.push(l.of(c));
    }
    let question = match &r.question {
        Some(q) => Some(question::read(l, q, &mut lines.answer)?),
        None => None,
    };
    let step = Step {
        title: r.title.as_ref().map(|t| text(l, t, "title", MAX_LINE_CHARS)).transpose()?.unwrap_or_default(),
        setup,
        start_s: number(&r.start_s, "start_s", MAX_STEP_TIME_S)?,
        speed: number(&r.speed, "speed", crate::session::MAX_SPEED)?,
        pause_s: number(&r.pause_s, "pause_s", MAX_LESSON_TIME_S)?,
        first: text(l, &r.first, "first", MAX_TEXT_CHARS)?,
        why: text(l, &r.why, "why", MAX_TEXT_CHARS)?,
        plot,
        controls: controls(l, r)?,
        question,
        checks,
    };
    Ok((step, lines))
}

/// One of `link`, `preset` + `scenario`, `continue` + `set`.
fn setup(l: &Lines<'_>, s: &S<RawStep>, lines: &mut StepLines) -> Result<Setup, LessonError> {
    let r = s.get_ref();
    let continues = r.continues.as_ref().is_some_and(|c| *c.get_ref());
    let given = [r.link.is_some(), r.scenario.is_some(), continues].iter().filter(|&&b| b).count();
    if given != 1 {
        return Err(l.err(s, "give exactly one set-up: link = \"preset=…\", scenario = \"…\" (with preset), or continue = true"));
    }
    if let (Some(set), false) = (r.set.as_ref().and_then(|v| v.first()), continues) {
        return Err(l.err(set, "set: only with continue = true (a link or scenario holds its own keys)"));
    }
    if let (Some(p), None) = (&r.preset, &r.scenario) {
        return Err(l.err(p, "preset: only with scenario = \"…\" (a link names its own preset=)"));
    }
    if let Some(link) = &r.link {
        return link_setup(l, link);
    }
    if let Some(toml) = &r.scenario {
        let preset = r.preset.as_ref().map_or("paper1".to_string(), |p| p.get_ref().trim().to_string());
        let file = edits_from_toml(toml.get_ref()).map_err(|e| l.scenario_err(toml, e))?;
        let config = ScenarioConfig::from_layers(&preset, &file, &[]).map_err(|e| l.scenario_err(toml, e))?;
        return Ok(Setup::Scenario { preset, toml: toml.get_ref().clone(), config });
    }
    let mut edits = Vec::new();
    for kv in r.set.iter().flatten() {
        let Some((k, v)) = kv.get_ref().split_once('=') else {
            return Err(l.err(kv, format!("set: `{}` must be key=value", clip(kv.get_ref(), 40))));
        };
        edits.push(Edit::parse(k.trim(), v).map_err(|e| l.err(kv, format!("set: {e}")))?);
        lines.set.push(l.of(kv));
    }
    Ok(Setup::Continue { edits })
}

fn link_setup(l: &Lines<'_>, link: &S<String>) -> Result<Setup, LessonError> {
    let text = link.get_ref().trim();
    let parsed =
        crate::link::parse(text).map_err(|e| l.err(link, format!("link: {}", e.problems.join("; "))))?;
    if parsed.t_s.is_some() || parsed.speed.is_some() {
        return Err(l.err(link, "link: give its t= and speed= as the step's start_s and speed"));
    }
    Ok(Setup::Link { link: text.to_string(), config: parsed.config, compare: parsed.compare })
}

fn controls(l: &Lines<'_>, r: &RawStep) -> Result<Controls, LessonError> {
    let keys = |list: &[S<String>], what: &str| -> Result<Vec<Key>, LessonError> {
        list.iter().map(|k| Key::parse(k.get_ref()).map_err(|e| l.err(k, format!("{what}: {e}")))).collect()
    };
    let c = Controls {
        shown: keys(&r.shown, "shown")?,
        locked: keys(&r.locked, "locked")?,
        hidden: keys(&r.hidden, "hidden")?,
    };
    let all: Vec<(&S<String>, Key)> = r
        .shown
        .iter()
        .chain(&r.locked)
        .chain(&r.hidden)
        .zip(c.shown.iter().chain(&c.locked).chain(&c.hidden).copied())
        .collect();
    for (i, (s, k)) in all.iter().enumerate() {
        if all[..i].iter().any(|(_, o)| o == k) {
            return Err(l.err(s, format!("{k}: in more than one of shown, locked, hidden (or twice)")));
        }
    }
    Ok(c)
}

/// The plan of a parsed lesson; errors without lines.
pub(super) fn plan(lesson: &Lesson) -> Result<Vec<StepPlan>, LessonError> {
    super::plan::plan_with(lesson, &[])
}

/// A TOML string, quoted and escaped.
pub(super) fn quoted(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// TOML strings, quoted, as an array.
pub(super) fn quoted_list<'a>(items: impl IntoIterator<Item = &'a str>) -> String {
    let items: Vec<String> = items.into_iter().map(quoted).collect();
    format!("[{}]", items.join(", "))
}

/// One `key = value` line.
pub(super) fn line(out: &mut String, key: &str, value: &str) {
    out.push_str(key);
    out.push_str(" = ");
    out.push_str(value);
    out.push('\n');
}

/// The lesson as TOML. Written by hand, in the file's own order (the question's table last in
/// its step): serde's serialiser instantiated for the raw tables and their spans was page code
/// for what these few lines do.
pub(super) fn write(lesson: &Lesson) -> String {
    let mut out = String::new();
    line(&mut out, "title", &quoted(&lesson.title));
    line(&mut out, "audience", &quoted(&lesson.audience));
    for s in &lesson.steps {
        out.push_str("\n[[steps]]\n");
        if !s.title.is_empty() {
            line(&mut out, "title", &quoted(&s.title));
        }
        match &s.setup {
            Setup::Link { link, .. } => line(&mut out, "link", &quoted(link)),
            Setup::Scenario { preset, toml, .. } => {
                line(&mut out, "preset", &quoted(preset));
                line(&mut out, "scenario", &quoted(toml));
            }
            Setup::Continue { edits } => {
                line(&mut out, "continue", "true");
                let set: Vec<String> =
                    edits.iter().map(|e| format!("{}={}", e.key(), e.value_text())).collect();
                if !set.is_empty() {
                    line(&mut out, "set", &quoted_list(set.iter().map(String::as_str)));
                }
            }
        }
        for (key, v) in [("start_s", s.start_s), ("speed", s.speed), ("pause_s", s.pause_s)] {
            if let Some(v) = v {
                // A float as TOML writes it (`300.0`): it reads back as the same f64.
                line(&mut out, key, &toml::Value::Float(v).to_string());
            }
        }
        line(&mut out, "first", &quoted(&s.first));
        line(&mut out, "why", &quoted(&s.why));
        line(&mut out, "plot", &quoted(&s.plot));
        let c = &s.controls;
        for (key, keys) in [("shown", &c.shown), ("locked", &c.locked), ("hidden", &c.hidden)] {
            if !keys.is_empty() {
                line(&mut out, key, &quoted_list(keys.iter().map(|k| k.name())));
            }
        }
        let checks: Vec<String> = s.checks.iter().map(|c| c.to_string()).collect();
        if !checks.is_empty() {
            line(&mut out, "checks", &quoted_list(checks.iter().map(String::as_str)));
        }
        if let Some(q) = &s.question {
            out.push_str(&question::write(q));
        }
    }
    out
}
