//! The lesson file's tables read by hand from toml's spanned document ([`DeTable`], which
//! `toml::from_str` parses first too): every key known to its table, every value of its type,
//! each kept with its span so that every error names its line. serde's derive did the same
//! through toml's deserialiser, instantiated for each table and each spanned field: about 40 KB
//! of the page's code (scripts/wasm-attribution.py) for these three small tables.

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeString, DeTable, DeValue};

use super::question::RawQuestion;
use super::{RawLesson, RawStep, S};
use crate::lesson::LessonError;
use crate::sim::error::clip;

/// A value of the document with its span.
pub(super) type Item<'i> = Spanned<DeValue<'i>>;

/// The source, to turn spans into lines.
#[derive(Clone, Copy)]
pub(super) struct At<'a>(pub(super) &'a str);

impl At<'_> {
    /// An error at `span`'s line.
    pub(super) fn err(self, span: Range<usize>, message: String) -> LessonError {
        let start = span.start.min(self.0.len());
        let line = self.0.as_bytes()[..start].iter().filter(|&&b| b == b'\n').count() + 1;
        LessonError { line: Some(line), message }
    }
}

/// The entries of one table, taken by key; what is left over is a key the format does not have.
pub(super) struct Fields<'t, 'i> {
    at: At<'t>,
    span: Range<usize>,
    left: Vec<(&'t Spanned<DeString<'i>>, &'t Item<'i>)>,
}

impl<'t, 'i> Fields<'t, 'i> {
    /// The entries of `item`, which must be a table (`what` names it in the error).
    pub(super) fn of(at: At<'t>, item: &'t Item<'i>, what: &str) -> Result<Self, LessonError> {
        match item.get_ref() {
            DeValue::Table(t) => Ok(Self::new(at, t, item.span())),
            other => Err(at.err(item.span(), format!("{what}: expected a table, got {}", other.type_str()))),
        }
    }

    /// The entries of `table`, spanning `span`.
    pub(super) fn new(at: At<'t>, table: &'t DeTable<'i>, span: Range<usize>) -> Self {
        Self { at, span, left: table.iter().collect() }
    }

    /// The value of `key`, if given.
    pub(super) fn take(&mut self, key: &str) -> Option<&'t Item<'i>> {
        let i = self.left.iter().position(|(k, _)| k.get_ref().as_ref() == key)?;
        Some(self.left.swap_remove(i).1)
    }

    /// The value of `key`, which must be given.
    fn need(&mut self, key: &str) -> Result<&'t Item<'i>, LessonError> {
        self.take(key).ok_or_else(|| self.at.err(self.span.clone(), format!("missing field `{key}`")))
    }

    /// A string `key`, which must be given.
    pub(super) fn string(&mut self, key: &str) -> Result<S<String>, LessonError> {
        let v = self.need(key)?;
        string(self.at, key, v)
    }

    /// A string `key`, if given.
    pub(super) fn opt_string(&mut self, key: &str) -> Result<Option<S<String>>, LessonError> {
        self.take(key).map(|v| string(self.at, key, v)).transpose()
    }

    /// An array of strings `key`, if given.
    pub(super) fn opt_strings(&mut self, key: &str) -> Result<Option<Vec<S<String>>>, LessonError> {
        let at = self.at;
        self.take(key).map(|v| strings(at, key, v)).transpose()
    }

    /// A number `key` (an integer or a float), if given.
    fn opt_number(&mut self, key: &str) -> Result<Option<S<f64>>, LessonError> {
        let at = self.at;
        self.take(key).map(|v| number(at, key, v)).transpose()
    }

    /// Refuses a key left over, the first in the file, naming the keys the table has.
    pub(super) fn done(self, known: &[&str]) -> Result<(), LessonError> {
        match self.left.iter().min_by_key(|(k, _)| k.span().start) {
            Some((k, _)) => {
                let known: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
                let message = format!(
                    "unknown field `{}`, expected one of {}",
                    clip(k.get_ref(), 40),
                    known.join(", ")
                );
                Err(self.at.err(k.span(), message))
            }
            None => Ok(()),
        }
    }
}

/// A string value.
fn string(at: At<'_>, key: &str, v: &Item<'_>) -> Result<S<String>, LessonError> {
    match v.get_ref() {
        DeValue::String(s) => Ok(Spanned::new(v.span(), s.to_string())),
        other => Err(at.err(v.span(), format!("{key}: expected a string, got {}", other.type_str()))),
    }
}

/// An array of strings.
fn strings(at: At<'_>, key: &str, v: &Item<'_>) -> Result<Vec<S<String>>, LessonError> {
    match v.get_ref() {
        DeValue::Array(a) => a.iter().map(|x| string(at, key, x)).collect(),
        other => {
            Err(at.err(v.span(), format!("{key}: expected an array of strings, got {}", other.type_str())))
        }
    }
}

/// A number: an integer or a float, as f64.
fn number(at: At<'_>, key: &str, v: &Item<'_>) -> Result<S<f64>, LessonError> {
    let x = match v.get_ref() {
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix()).ok().map(|i| i as f64),
        DeValue::Float(f) => f.as_str().parse::<f64>().ok(),
        other => return Err(at.err(v.span(), format!("{key}: expected a number, got {}", other.type_str()))),
    };
    x.map(|x| Spanned::new(v.span(), x)).ok_or_else(|| at.err(v.span(), format!("{key}: not a number")))
}

const LESSON_KEYS: [&str; 3] = ["title", "audience", "steps"];

const STEP_KEYS: [&str; 17] = [
    "title", "link", "preset", "scenario", "continue", "set", "start_s", "speed", "pause_s", "first", "why",
    "plot", "shown", "locked", "hidden", "checks", "question",
];

/// The lesson's tables.
pub(super) fn lesson(at: At<'_>, doc: &Spanned<DeTable<'_>>) -> Result<RawLesson, LessonError> {
    let mut f = Fields::new(at, doc.get_ref(), doc.span());
    let title = f.string("title")?;
    let audience = f.string("audience")?;
    let steps = match f.take("steps") {
        Some(v) => match v.get_ref() {
            DeValue::Array(a) => a.iter().map(|s| step(at, s)).collect::<Result<Vec<_>, _>>()?,
            other => {
                return Err(at.err(v.span(), format!("steps: expected [[steps]], got {}", other.type_str())));
            }
        },
        None => Vec::new(),
    };
    f.done(&LESSON_KEYS)?;
    Ok(RawLesson { title, audience, steps })
}

/// One `[[steps]]` table.
fn step(at: At<'_>, item: &Item<'_>) -> Result<S<RawStep>, LessonError> {
    let mut f = Fields::of(at, item, "steps")?;
    let list = |f: &mut Fields<'_, '_>, key: &str| f.opt_strings(key).map(Option::unwrap_or_default);
    let continues = match f.take("continue") {
        Some(v) => match v.get_ref() {
            DeValue::Boolean(b) => Some(Spanned::new(v.span(), *b)),
            other => {
                return Err(
                    at.err(v.span(), format!("continue: expected true or false, got {}", other.type_str()))
                );
            }
        },
        None => None,
    };
    let r = RawStep {
        title: f.opt_string("title")?,
        link: f.opt_string("link")?,
        preset: f.opt_string("preset")?,
        scenario: f.opt_string("scenario")?,
        continues,
        set: f.opt_strings("set")?,
        start_s: f.opt_number("start_s")?,
        speed: f.opt_number("speed")?,
        pause_s: f.opt_number("pause_s")?,
        first: f.string("first")?,
        why: f.string("why")?,
        plot: f.string("plot")?,
        shown: list(&mut f, "shown")?,
        locked: list(&mut f, "locked")?,
        hidden: list(&mut f, "hidden")?,
        checks: list(&mut f, "checks")?,
        question: f.take("question").map(|q| question(at, q)).transpose()?,
    };
    f.done(&STEP_KEYS)?;
    Ok(Spanned::new(item.span(), r))
}

const QUESTION_KEYS: [&str; 7] = ["kind", "text", "choices", "answer", "unit", "tolerance", "model_answer"];

/// The `[steps.question]` table as the file writes it.
fn question(at: At<'_>, item: &Item<'_>) -> Result<S<RawQuestion>, LessonError> {
    let mut f = Fields::of(at, item, "question")?;
    let q = RawQuestion {
        kind: f.string("kind")?,
        text: f.string("text")?,
        choices: f.opt_strings("choices")?,
        answer: f.opt_string("answer")?,
        unit: f.opt_string("unit")?,
        tolerance: f.opt_string("tolerance")?,
        model_answer: f.opt_string("model_answer")?,
    };
    f.done(&QUESTION_KEYS)?;
    Ok(Spanned::new(item.span(), q))
}
