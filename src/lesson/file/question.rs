//! A step's question in the file: `kind = "choice" | "number" | "text"` and the keys of its kind.

use super::super::check::parse_measure;
use super::super::units::{Dimension, Value, is_unit};
use super::super::{Answer, LessonError, MAX_CHOICES, MAX_LINE_CHARS, MAX_TEXT_CHARS, Question};
use super::{Lines, S, line, quoted, quoted_list, text};
use crate::sim::error::clip;

#[derive(Debug)]
pub(super) struct RawQuestion {
    pub(super) kind: S<String>,
    pub(super) text: S<String>,
    pub(super) choices: Option<Vec<S<String>>>,
    pub(super) answer: Option<S<String>>,
    pub(super) unit: Option<S<String>>,
    pub(super) tolerance: Option<S<String>>,
    pub(super) model_answer: Option<S<String>>,
}

/// A value as written: a number and an optional unit.
fn value(l: &Lines<'_>, s: &S<String>, what: &str) -> Result<Value, LessonError> {
    let mut words = s.get_ref().split_whitespace();
    let (n, u) = (words.next().unwrap_or(""), words.next());
    if words.next().is_some() {
        return Err(l.err(s, format!("{what}: expected a number and its unit, e.g. 0.3 rad/s")));
    }
    Value::new(n, u).map_err(|e| l.err(s, format!("{what}: {e}")))
}

/// Reads a question; `answer_line` gets the line of a measured answer.
pub(super) fn read(
    l: &Lines<'_>,
    q: &S<RawQuestion>,
    answer_line: &mut Option<usize>,
) -> Result<Question, LessonError> {
    let r = q.get_ref();
    let question = text(l, &r.text, "question.text", MAX_TEXT_CHARS)?;
    let refuse = |field: &Option<S<String>>, name: &str, kind: &str| match field {
        Some(f) => Err(l.err(f, format!("question.{name}: not a key of a {kind} question"))),
        None => Ok(()),
    };
    match r.kind.get_ref().as_str() {
        "choice" => {
            refuse(&r.unit, "unit", "choice")?;
            refuse(&r.tolerance, "tolerance", "choice")?;
            refuse(&r.model_answer, "model_answer", "choice")?;
            let list = r.choices.as_deref().unwrap_or_default();
            if !(2..=MAX_CHOICES).contains(&list.len()) {
                return Err(l.err(
                    q,
                    format!("question.choices: give 2 to {MAX_CHOICES} choices (got {})", list.len()),
                ));
            }
            let choices = list
                .iter()
                .map(|c| text(l, c, "question.choices", MAX_LINE_CHARS))
                .collect::<Result<Vec<_>, _>>()?;
            let answer =
                r.answer.as_ref().ok_or_else(|| l.err(q, "question.answer: give the right choice's text"))?;
            let index = choices.iter().position(|c| c == answer.get_ref().trim()).ok_or_else(|| {
                l.err(
                    answer,
                    format!("question.answer: `{}` is not one of the choices", clip(answer.get_ref(), 60)),
                )
            })?;
            Ok(Question::Choice { text: question, choices, answer: index })
        }
        "number" => number(l, q, question, answer_line),
        "text" => {
            refuse(&r.unit, "unit", "text")?;
            refuse(&r.tolerance, "tolerance", "text")?;
            refuse(&r.answer, "answer", "text (use model_answer)")?;
            if let Some(c) = r.choices.as_ref().and_then(|c| c.first()) {
                return Err(l.err(c, "question.choices: not a key of a text question"));
            }
            let model_answer = r
                .model_answer
                .as_ref()
                .map(|m| text(l, m, "question.model_answer", MAX_TEXT_CHARS))
                .transpose()?
                .unwrap_or_default();
            Ok(Question::Text { text: question, model_answer })
        }
        other => Err(l.err(
            &r.kind,
            format!("question.kind: must be choice, number or text (got {})", clip(other, 30)),
        )),
    }
}

fn number(
    l: &Lines<'_>,
    q: &S<RawQuestion>,
    text: String,
    answer_line: &mut Option<usize>,
) -> Result<Question, LessonError> {
    let r = q.get_ref();
    if let Some(c) = r.choices.as_ref().and_then(|c| c.first()) {
        return Err(l.err(c, "question.choices: not a key of a number question"));
    }
    if let Some(m) = &r.model_answer {
        return Err(l.err(m, "question.model_answer: not a key of a number question"));
    }
    let unit_s = r
        .unit
        .as_ref()
        .ok_or_else(|| l.err(q, "question.unit: a number question gives the unit of its answer"))?;
    let unit = unit_s.get_ref().trim();
    if !is_unit(unit) {
        return Err(l.err(unit_s, format!("question.unit: `{}` is not a unit", clip(unit, 20))));
    }
    let unit_value = Value::new("1", Some(unit)).map_err(|e| l.err(unit_s, e))?;
    let dim = unit_value.dimension();
    let a = r
        .answer
        .as_ref()
        .ok_or_else(|| l.err(q, "question.answer: give a value (0.3 rad/s) or a measure of the run"))?;
    let starts_with_letter = a.get_ref().trim_start().chars().next().is_some_and(char::is_alphabetic);
    let answer = if starts_with_letter {
        let m = parse_measure(a.get_ref()).map_err(|e| l.err(a, format!("question.answer: {e}")))?;
        *answer_line = Some(l.of(a));
        if m.dimension() != dim {
            return Err(
                l.err(a, format!("question.answer: measured in {}, not in {unit}", m.dimension().units()))
            );
        }
        Answer::Measured(m)
    } else {
        let v = value(l, a, "question.answer")?;
        v.expect(dim, "the answer").map_err(|e| l.err(a, format!("question.answer: {e}")))?;
        Answer::Value(v)
    };
    let t = r
        .tolerance
        .as_ref()
        .ok_or_else(|| l.err(q, "question.tolerance: give how far off an answer may be, e.g. 5 %"))?;
    let tolerance = value(l, t, "question.tolerance")?;
    if tolerance.number < 0.0 || (tolerance.unit != "%" && tolerance.dimension() != dim) {
        return Err(l.err(t, format!("question.tolerance: a value ≥ 0 in % or in {}", Dimension::units(dim))));
    }
    Ok(Question::Number { text, unit: unit_value.unit, answer, tolerance })
}

/// The question's `[steps.question]` table, after its step's keys.
pub(super) fn write(q: &Question) -> String {
    let mut out = String::from("\n[steps.question]\n");
    let (kind, text) = match q {
        Question::Choice { text, .. } => ("choice", text),
        Question::Number { text, .. } => ("number", text),
        Question::Text { text, .. } => ("text", text),
    };
    line(&mut out, "kind", &quoted(kind));
    line(&mut out, "text", &quoted(text));
    match q {
        Question::Choice { choices, answer, .. } => {
            line(&mut out, "choices", &quoted_list(choices.iter().map(String::as_str)));
            if let Some(right) = choices.get(*answer) {
                line(&mut out, "answer", &quoted(right));
            }
        }
        Question::Number { unit, answer, tolerance, .. } => {
            line(&mut out, "unit", &quoted(unit));
            let answer = match answer {
                Answer::Value(v) => v.to_string(),
                Answer::Measured(m) => m.to_string(),
            };
            line(&mut out, "answer", &quoted(&answer));
            line(&mut out, "tolerance", &quoted(&tolerance.to_string()));
        }
        Question::Text { model_answer, .. } if !model_answer.is_empty() => {
            line(&mut out, "model_answer", &quoted(model_answer));
        }
        Question::Text { .. } => {}
    }
    out
}
