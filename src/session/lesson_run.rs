//! A lesson run in the app (docs/LESSONS.md): the state machine of the lesson strip, apart from
//! any GUI. [`LessonRun::start`] keeps the session as it was, sets up step 1; `next`/`back` set
//! up each step as `dp-sim lesson check` runs it (a link or scenario from t = 0, run to its
//! `start_s`; a `continue` step from where the previous one paused, with its edits made then);
//! the run pauses by itself at the step's `pause_s`; `check_answer` grades the question (a number
//! against the teacher's value or the run's own measure, within the tolerance); `leave` gives the
//! session back as it was before the lesson.

use super::Session;
use crate::lesson::check::Check;
use crate::lesson::measure::{Meter, Verdict, judge};
use crate::lesson::units::{Dimension, Value, shown};
use crate::lesson::{Answer, Controls, Lesson, Question, Setup, Step, StepPlan};
use crate::sim::Simulation;

/// How an answer was judged.
#[derive(Debug, Clone, PartialEq)]
pub enum Grade {
    /// Right.
    Right,
    /// Wrong; what the right answer is, in words.
    Wrong(String),
    /// A free-text answer: kept, not graded.
    Ungraded,
    /// Not judged (not a number, a unit of another quantity, the run not yet at its window): why.
    NotJudged(String),
}

impl Grade {
    /// Right or wrong, when graded.
    pub fn right(&self) -> Option<bool> {
        match self {
            Grade::Right => Some(true),
            Grade::Wrong(_) => Some(false),
            _ => None,
        }
    }
}

/// One answer the student gave.
#[derive(Debug, Clone, PartialEq)]
pub struct AnswerRecord {
    /// The step, 1-based.
    pub step: usize,
    /// The question's text.
    pub question: String,
    /// The answer as given.
    pub answer: String,
    /// The judgement.
    pub grade: Grade,
    /// When, as the caller told it (the app's wall clock, an ISO 8601 text).
    pub at: String,
}

/// A lesson being run over a session.
#[derive(Debug, Clone)]
pub struct LessonRun {
    lesson: Lesson,
    plans: Vec<StepPlan>,
    /// The present step's index (0-based).
    index: usize,
    /// The session as it was before the lesson, given back by [`LessonRun::leave`].
    before: Box<Session>,
    /// The session's run the present step set up ([`Session::run`]).
    run: u64,
    answers: Vec<AnswerRecord>,
}

impl LessonRun {
    /// Starts `lesson` on `session`: keeps the session as it is, sets up step 1. A lesson
    /// whose steps cannot be planned (it is not valid) is refused and the session is left alone.
    pub fn start(lesson: Lesson, session: &mut Session) -> Result<LessonRun, String> {
        let plans = lesson.plan().ok_or("the lesson's steps cannot be planned")?;
        let mut run = LessonRun {
            lesson,
            plans,
            index: 0,
            before: Box::new(session.clone()),
            run: 0,
            answers: Vec::new(),
        };
        if let Err(e) = run.set_up(session, 0) {
            *session = *run.before;
            return Err(e);
        }
        Ok(run)
    }

    /// The lesson.
    pub fn lesson(&self) -> &Lesson {
        &self.lesson
    }

    /// The present step's index (0-based).
    pub fn index(&self) -> usize {
        self.index
    }

    /// The present step.
    pub fn step(&self) -> &Step {
        &self.lesson.steps[self.index]
    }

    /// The controls the present step shows, locks and hides.
    pub fn controls(&self) -> &Controls {
        &self.step().controls
    }

    /// Every answer given, in order.
    pub fn answers(&self) -> &[AnswerRecord] {
        &self.answers
    }

    /// Whether the session still runs the run this lesson's step set up (a preset, link or
    /// import replaces it).
    pub fn owns(&self, session: &Session) -> bool {
        session.run() == self.run
    }

    /// Goes to the next step, if there is one: a `continue` step goes on from the live run when
    /// it is the lesson's and has not passed the step's start, else the steps are set up anew.
    pub fn next(&mut self, session: &mut Session) -> Result<(), String> {
        let i = self.index + 1;
        if i >= self.lesson.steps.len() {
            return Err("this is the last step".into());
        }
        let plan = &self.plans[i];
        let live = plan.continues
            && self.owns(session)
            && session.sim.error().is_none()
            && session.sim.time() <= plan.from_s + 0.5 * session.sim.config().dt;
        if live {
            run_to(session, plan.from_s)?;
            self.edit(session, i)?;
            self.pause_for(session, i);
            self.index = i;
            Ok(())
        } else {
            self.set_up(session, i)
        }
    }

    /// Goes back one step, set up anew.
    pub fn back(&mut self, session: &mut Session) -> Result<(), String> {
        if self.index == 0 {
            return Err("this is the first step".into());
        }
        self.set_up(session, self.index - 1)
    }

    /// Sets up step `i` afresh: from the last step at or before it that is not a `continue`,
    /// through the `continue` steps' edits, paused at its start.
    fn set_up(&mut self, session: &mut Session, i: usize) -> Result<(), String> {
        let root = (0..=i).rev().find(|&j| !self.plans[j].continues).unwrap_or(0);
        let plan = &self.plans[root];
        let cap = session.sim.history().capacity();
        session.sim = Simulation::with_history(plan.config.clone(), cap).map_err(|e| e.to_string())?;
        session.replay = super::replay::Replay::default();
        session.run += 1;
        session.carry_steps = 0.0;
        session.compare = None;
        session.notice.clear();
        session.speed = 0.0;
        if let Some(d) = &plan.compare {
            session.start_compare(d.clone()).map_err(|e| format!("the compared run: {e}"))?;
        }
        if i == root {
            run_to(session, self.lesson.steps[root].start_s.unwrap_or(0.0))?;
        }
        for j in root + 1..=i {
            run_to(session, self.plans[j].from_s)?;
            self.edit(session, j)?;
        }
        self.run = session.run;
        self.pause_for(session, i);
        self.index = i;
        Ok(())
    }

    /// Makes step `j`'s edits (a `continue` step's `set`).
    fn edit(&self, session: &mut Session, j: usize) -> Result<(), String> {
        if let Setup::Continue { edits } = &self.lesson.steps[j].setup {
            for e in edits {
                session.sim.edit(e.clone()).map_err(|err| format!("set {}: {err}", e.key()))?;
            }
        }
        Ok(())
    }

    /// Paused, to run at the step's speed up to its pause.
    fn pause_for(&self, session: &mut Session, i: usize) {
        let step = &self.lesson.steps[i];
        session.speed = 0.0;
        if let Some(s) = step.speed {
            // The step's speed becomes the one Run starts at.
            session.speed_to(s);
            session.speed = 0.0;
        }
        session.pause_at = step.pause_s.map(|t| (session.run, t));
    }

    /// Judges `answer` to the present step's question and records it (`at`: when, as the caller
    /// reads its clock). A number is read in the question's unit unless it names another of the
    /// same quantity (`0.3`, `0.3 rad/s`, `300 kN` for a question in MN).
    pub fn check_answer(&mut self, session: &Session, answer: &str, at: &str) -> Grade {
        let Some(q) = self.step().question.clone() else {
            return Grade::NotJudged("this step asks no question".into());
        };
        let (text, grade) = match &q {
            Question::Choice { text, choices, answer: right } => {
                let given = answer.trim();
                let grade = match choices.iter().position(|c| c == given) {
                    Some(i) if i == *right => Grade::Right,
                    Some(_) => Grade::Wrong(format!("the answer is: {}", choices[*right])),
                    None => Grade::NotJudged("choose one of the answers".into()),
                };
                (text, grade)
            }
            Question::Text { text, .. } => (text, Grade::Ungraded),
            Question::Number { text, unit, answer: expected, tolerance } => {
                (text, grade_number(session, answer, unit, expected, tolerance))
            }
        };
        if !matches!(grade, Grade::NotJudged(_)) {
            self.answers.push(AnswerRecord {
                step: self.index + 1,
                question: text.clone(),
                answer: answer.trim().to_string(),
                grade: grade.clone(),
                at: at.to_string(),
            });
        }
        grade
    }

    /// Leaves the lesson: the session as it was before it (a new run for the views, at its time,
    /// speed and compared run).
    pub fn leave(self, session: &mut Session) {
        let run = session.run;
        *session = *self.before;
        session.run = run + 1;
        session.pause_at = None;
    }
}

impl Session {
    /// The set-up of this run as a lesson step's `link`: the share link's keys and its compared
    /// run, without the time, speed and zoom (a step gives those as `start_s` and `speed`).
    pub fn lesson_link(&self) -> String {
        crate::link::fragment(self.sim.config(), None, None) + &self.compare_param()
    }
}

/// Steps the session up to `t_s` (a start, a pause: bounded by the lesson's plan), stopping at a
/// divergence.
fn run_to(session: &mut Session, t_s: f64) -> Result<(), String> {
    let dt = session.sim.config().dt;
    let n = ((t_s - session.sim.time()) / dt).round().max(0.0) as usize;
    session.steps(n);
    match session.sim.error() {
        Some(e) => Err(format!("the run diverged: {e}")),
        None => Ok(()),
    }
}

/// A number answer judged against the expected value within the tolerance.
fn grade_number(
    session: &Session,
    answer: &str,
    unit: &'static str,
    expected: &Answer,
    tol: &Value,
) -> Grade {
    let mut words = answer.split_whitespace();
    let number = words.next().unwrap_or("");
    let rest: Vec<&str> = words.collect();
    let given_unit = if rest.is_empty() { unit } else { &rest.join(" ") };
    let given = match Value::new(&number.replace(',', "."), Some(given_unit)) {
        Ok(v) => v,
        Err(e) => return Grade::NotJudged(e),
    };
    let want_dim = Value { number: 0.0, unit }.dimension();
    if let Err(e) = given.expect(want_dim, "the answer") {
        return Grade::NotJudged(e);
    }
    let want = match expected {
        Answer::Value(v) => v.si(),
        Answer::Measured(m) => match measured(session, m) {
            Ok(v) => v,
            Err(e) => return Grade::NotJudged(e),
        },
    };
    let allowed = if tol.unit == "%" { tol.number / 100.0 * want.abs() } else { tol.si() };
    if (given.si() - want).abs() <= allowed {
        Grade::Right
    } else {
        let scale = Value { number: 1.0, unit }.si();
        Grade::Wrong(format!("the answer is {} {unit}, within {tol}", shown_in(want / scale)))
    }
}

/// A number short for the student.
fn shown_in(x: f64) -> String {
    shown(x, Dimension::Plain)
}

impl Session {
    /// A check's verdict on this run as it is now, with its measure's dimension (the authoring
    /// window shows it beside each check as the teacher writes it, as `dp-sim lesson check`
    /// will print it): every window it measures must be over.
    pub fn check_now(&self, text: &str) -> Result<(Verdict, Dimension), String> {
        let check = Check::parse(text)?;
        let values: Vec<Result<f64, String>> = check.measures().iter().map(|m| measured(self, m)).collect();
        Ok((judge(&check, &values), check.measure.dimension()))
    }

    /// A measure of this run now (a number question's answer as a measure), with its dimension.
    pub fn measure_now(&self, text: &str) -> Result<(f64, Dimension), String> {
        let m = crate::lesson::check::parse_measure(text)?;
        Ok((measured(self, &m)?, m.dimension()))
    }
}

/// A measure of the session's run over its window, from the history (the window must be over).
fn measured(session: &Session, m: &crate::lesson::check::Measure) -> Result<f64, String> {
    let sim = match (m.run, session.compare()) {
        (crate::lesson::check::Run::Compare, Some(c)) => c.sim(),
        _ => &session.sim,
    };
    if sim.time() < m.window.to_s {
        return Err(format!("run the step up to t = {} s first, then answer", m.window.to_s));
    }
    let mut meter = Meter::new(*m, &sim.model().thrusters, sim.config().dt);
    let h = sim.history();
    if h.iter().next().is_none_or(|s| s.t > m.window.from_s) {
        return Err("the run's record no longer holds that window: go Back and run the step again".into());
    }
    // Up to the window's end only: the author's window measures every frame while the run goes on.
    h.since(m.window.from_s).take_while(|s| s.t < m.window.to_s).for_each(|s| meter.add(s));
    meter.value()
}

/// The first line of the answers' CSV.
pub const ANSWERS_CSV_HEADER: &str = "lesson,step,question,answer,result,time";

impl AnswerRecord {
    /// The answer as one CSV row (RFC 4180 quoting) of the lesson `title`: lesson, step,
    /// question, answer, `right`/`wrong`/`ungraded`, time.
    pub fn csv_row(&self, title: &str) -> String {
        let result = match self.grade.right() {
            Some(true) => "right",
            Some(false) => "wrong",
            None => "ungraded",
        };
        let step = self.step.to_string();
        [title, &step, &self.question, &self.answer, result, &self.at].map(csv_field).join(",")
    }
}

/// A CSV field: quoted when it holds a comma, a quote or a line break; a leading `=`, `+`, `-`
/// or `@` is written after a `'`, so that a spreadsheet does not read a student's text as a
/// formula.
fn csv_field(s: &str) -> String {
    let s = if s.starts_with(['=', '+', '-', '@']) && s.parse::<f64>().is_err() {
        format!("'{s}")
    } else {
        s.to_string()
    };
    if s.contains([',', '"', '\n', '\r']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s }
}
