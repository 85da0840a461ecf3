//! Writing a lesson without a text editor: the app's "New lesson from here" records the set-up
//! on screen as a step (its share link's keys, the time as `start_s`, the speed), with the texts,
//! question and locked controls the teacher writes; the draft is a lesson file, read back by
//! [`Lesson::parse`] (so it is refused, with its line, exactly as a file would be).

use super::file::{quoted, quoted_list};
use super::{Lesson, LessonError, MAX_STEPS, PLOT_IDS};
use crate::sim::Key;

/// The kind of a step's question, as the teacher picks it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum QuestionKind {
    /// Free text, not graded (`model_answer` optional).
    #[default]
    Text,
    /// Multiple choice: `choices`, the right one `right`.
    Choice,
    /// A number read off the run: `unit`, `answer` (a value or a measure), `tolerance`.
    Number,
}

/// What the teacher writes for one step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepTexts {
    /// A short title (may be empty).
    pub title: String,
    /// One plain sentence: which plot to watch, and when.
    pub first: String,
    /// What to watch and why.
    pub why: String,
    /// The plot to watch (one of [`PLOT_IDS`]).
    pub plot: String,
    /// The question's text (may be empty: none).
    pub question: String,
    /// Its kind.
    pub kind: QuestionKind,
    /// A choice question's choices.
    pub choices: Vec<String>,
    /// The right choice (an index into `choices`).
    pub right: usize,
    /// A number question's unit (docs/LESSONS.md, "Units").
    pub unit: String,
    /// A number question's answer: a value (`0.3 rad/s`) or a measure of the run
    /// (`mean(omega_hat) over [440, 460)`).
    pub answer: String,
    /// A number question's tolerance (`5 %`, or a value in the answer's unit).
    pub tolerance: String,
    /// A free-text question's model answer (may be empty).
    pub model_answer: String,
    /// The step's checks, each in the vocabulary of docs/LESSONS.md ("Checks").
    pub checks: Vec<String>,
    /// Where the run pauses for the question \[s\] (none: it runs on).
    pub pause_s: Option<f64>,
    /// The controls the step locks, by dotted key.
    pub locked: Vec<Key>,
}

impl StepTexts {
    /// The step's `[steps.question]` table (empty without a question text).
    fn question_toml(&self) -> String {
        let text = self.question.trim();
        if text.is_empty() {
            return String::new();
        }
        let mut q = format!("\n[steps.question]\nkind = \"{}\"\ntext = {}\n", self.kind.name(), quoted(text));
        match self.kind {
            QuestionKind::Text if !self.model_answer.trim().is_empty() => {
                q.push_str(&format!("model_answer = {}\n", quoted(self.model_answer.trim())));
            }
            QuestionKind::Text => {}
            QuestionKind::Choice => {
                let choices: Vec<&str> =
                    self.choices.iter().map(|c| c.trim()).filter(|c| !c.is_empty()).collect();
                let right = choices.get(self.right).copied().unwrap_or("");
                q.push_str(&format!("choices = {}\nanswer = {}\n", quoted_list(choices), quoted(right)));
            }
            QuestionKind::Number => q.push_str(&format!(
                "unit = {}\nanswer = {}\ntolerance = {}\n",
                quoted(self.unit.trim()),
                quoted(self.answer.trim()),
                quoted(self.tolerance.trim())
            )),
        }
        q
    }
}

impl QuestionKind {
    /// Its `kind` in the file.
    pub fn name(self) -> &'static str {
        match self {
            QuestionKind::Text => "text",
            QuestionKind::Choice => "choice",
            QuestionKind::Number => "number",
        }
    }
}

/// A lesson being written: its title and the steps recorded so far (each a `[[steps]]` table).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Draft {
    /// The lesson's title.
    pub title: String,
    /// Who it is for.
    pub audience: String,
    steps: Vec<String>,
}

impl Draft {
    /// Steps recorded.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// No step yet.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// Records a step: the set-up `link` (a share link's keys without `t=` and `speed=`), opened
    /// paused at `start_s` to run at `speed`, with the teacher's texts. Refused (and not recorded)
    /// when the lesson with it would not read, naming what is wrong.
    pub fn add_step(
        &mut self,
        link: &str,
        start_s: f64,
        speed: f64,
        t: &StepTexts,
    ) -> Result<(), LessonError> {
        if self.steps.len() >= MAX_STEPS {
            return Err(LessonError {
                line: None,
                message: format!("a lesson has at most {MAX_STEPS} steps"),
            });
        }
        let plot = if PLOT_IDS.contains(&t.plot.as_str()) { t.plot.as_str() } else { PLOT_IDS[0] };
        let mut s = String::from("[[steps]]\n");
        if !t.title.trim().is_empty() {
            s.push_str(&format!("title = {}\n", quoted(t.title.trim())));
        }
        s.push_str(&format!("link = {}\n", quoted(link)));
        if start_s > 0.0 {
            s.push_str(&format!("start_s = {start_s}\n"));
        }
        if speed > 0.0 && speed.is_finite() {
            s.push_str(&format!("speed = {speed}\n"));
        }
        s.push_str(&format!(
            "first = {}\nwhy = {}\nplot = {}\n",
            quoted(&t.first),
            quoted(&t.why),
            quoted(plot)
        ));
        if let Some(p) = t.pause_s {
            s.push_str(&format!("pause_s = {}\n", super::units::number_text(p)));
        }
        if !t.locked.is_empty() {
            s.push_str(&format!("locked = {}\n", quoted_list(t.locked.iter().map(|k| k.name()))));
        }
        let checks: Vec<&str> = t.checks.iter().map(|c| c.trim()).filter(|c| !c.is_empty()).collect();
        if !checks.is_empty() {
            s.push_str(&format!("checks = {}\n", quoted_list(checks)));
        }
        s.push_str(&t.question_toml());
        self.steps.push(s);
        if let Err(e) = self.lesson() {
            self.steps.pop();
            return Err(e);
        }
        Ok(())
    }

    /// Forgets the last step recorded.
    pub fn undo(&mut self) {
        self.steps.pop();
    }

    /// The lesson file.
    pub fn toml(&self) -> String {
        let title = if self.title.trim().is_empty() { "A lesson" } else { self.title.trim() };
        let audience = if self.audience.trim().is_empty() { "Students" } else { self.audience.trim() };
        format!("title = {}\naudience = {}\n\n{}", quoted(title), quoted(audience), self.steps.join("\n"))
    }

    /// The lesson, read back from its file.
    pub fn lesson(&self) -> Result<Lesson, LessonError> {
        Lesson::parse(&self.toml())
    }
}
