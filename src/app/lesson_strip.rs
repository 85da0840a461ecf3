//! The lesson strip: a running lesson ([`LessonRun`], the state machine, apart from egui) at the
//! top of the middle of the window, where the experiment's guide goes: step n of N, Back, Next,
//! the step's sentence, Start, the why, the question with its answer field and "Check my
//! answer", and "Leave the lesson". The step's locked and hidden controls are handed to
//! [`EditGate::set_lesson_controls`], the one place a control is locked.

use egui::{RichText, Ui};

use super::fonts::on_screen;
use super::{EditGate, UiState};
use crate::lesson::{Lesson, Question};
use crate::session::{Grade, LessonRun, Session};
use crate::sim::Key;

/// A lesson being run, with what the student is typing.
#[derive(Debug)]
pub struct LessonStrip {
    /// The lesson's state.
    pub run: LessonRun,
    /// The answer being written (a number with or without its unit, or a text).
    pub answer: String,
    /// The choice picked, for a multiple-choice question.
    pub choice: Option<usize>,
    /// The judgement of the last "Check my answer" of this step.
    pub grade: Option<Grade>,
    /// Answers already written into the app's kept CSV.
    kept: usize,
    /// What a button asked for this frame.
    pub asked: Option<Ask>,
    /// The lesson's link fragment (`lesson=…`), which the page's address bar shows while it runs,
    /// so that a reload opens the lesson again.
    pub link: String,
}

impl LessonStrip {
    /// Starts `lesson` on `session` (kept to be given back on leaving).
    pub fn start(lesson: Lesson, session: &mut Session) -> Result<LessonStrip, String> {
        let link = crate::lesson::pack::link_of(&lesson.to_toml());
        let run = LessonRun::start(lesson, session)?;
        Ok(LessonStrip { run, answer: String::new(), choice: None, grade: None, kept: 0, asked: None, link })
    }

    fn clear_answer(&mut self) {
        self.answer.clear();
        self.choice = None;
        self.grade = None;
    }

    /// Judges the answer written now (the app's "Check my answer").
    pub fn check(&mut self, session: &Session) -> Grade {
        let given = match (&self.run.step().question, self.choice) {
            (Some(Question::Choice { choices, .. }), Some(i)) => choices.get(i).cloned().unwrap_or_default(),
            _ => self.answer.clone(),
        };
        let grade = self.run.check_answer(session, &given, &super::share::now_text());
        self.grade = Some(grade.clone());
        grade
    }
}

/// A strip widget's accessible name, and its rectangle in the layout report (the browser
/// check taps it).
trait Named {
    fn named(self, name: impl Into<String>) -> Self;
}

impl Named for egui::Response {
    fn named(self, name: impl Into<String>) -> Self {
        let name = name.into();
        // The part that takes a tap: a widget under a folding header that is still opening is
        // clipped, and a tap at the centre of its whole rectangle would miss it.
        let visible = self.interact_rect;
        if visible.is_positive() {
            let rect = super::layout_report::xywh(visible);
            super::layout_report::record(&self.ctx, |r| r.lesson_widgets.push((name.clone(), rect)));
        }
        self.accessible_name(name)
    }
}

/// What the strip asks the app to do after drawing.
enum Action {
    Back,
    Next,
    Leave,
}

/// Storage key of the answers' CSV (eframe storage: local storage in the page).
pub const ANSWERS_KEY: &str = "dp_lab_lesson_answers";

/// The most bytes of answers kept: older rows go first.
pub const MAX_ANSWERS_BYTES: usize = 256 * 1024;

impl super::DpLabApp {
    /// Starts `lesson` on the (borrowed) session: the strip, with the guide closed.
    pub(super) fn begin_lesson(&mut self, lesson: Lesson, session: &mut Session) {
        match LessonStrip::start(lesson, session) {
            Ok(strip) => {
                self.edits.clear();
                self.ui_state.experiment = None;
                self.ui_state.panels.response = false;
                self.lesson = Some(strip);
            }
            Err(e) => session.set_notice(format!("The lesson was not started: {e}")),
        }
    }

    /// After the strip: its new answers into the kept CSV, and its requests (the answers'
    /// export, the lesson's link).
    pub(super) fn lesson_after_frame(&mut self, ctx: &egui::Context, session: &mut Session) {
        if std::mem::take(&mut self.ui_state.author_open) {
            self.author.open = true;
        }
        match self.author.window_ui(ctx, session) {
            Some(super::author::AuthorAsk::Export(text)) => {
                let outcome = super::share::files::save(
                    &self.share.folder,
                    "dp-lab-lesson.toml",
                    "application/toml",
                    text.as_bytes(),
                );
                let (m, e) = match outcome {
                    Ok(place) => (format!("Saved {place} (check it with dp-sim lesson check FILE)."), false),
                    Err(e) => (format!("The lesson was not saved: {e}"), true),
                };
                self.notices.post(super::NoticeKind::Export, m, e);
            }
            Some(super::author::AuthorAsk::Run(lesson)) => self.begin_lesson(lesson, session),
            None => {}
        }
        let Some(strip) = self.lesson.as_mut() else { return };
        let title = strip.run.lesson().title.clone();
        for a in &strip.run.answers()[strip.kept..] {
            append_row(&mut self.answers_csv, &a.csv_row(&title));
        }
        strip.kept = strip.run.answers().len();
        let (error, text) = match strip.asked.take() {
            Some(Ask::ExportAnswers) => {
                let name = "dp-lab-answers.csv";
                match super::share::files::save(
                    &self.share.folder,
                    name,
                    "text/csv",
                    self.answers_csv.as_bytes(),
                ) {
                    Ok(place) => (false, format!("Saved {place} (your answers, one row each).")),
                    Err(e) => (true, format!("The answers were not saved: {e}")),
                }
            }
            Some(Ask::CopyLink) => {
                let fragment = crate::lesson::pack::link_of(&strip.run.lesson().to_toml());
                let url = super::share::share_url(&fragment);
                let n = url.chars().count();
                if fragment.len() > crate::lesson::pack::MAX_LINK_CHARS {
                    let max = crate::lesson::pack::MAX_LINK_CHARS;
                    (
                        true,
                        format!(
                            "The lesson's link would be {n} characters, over {max}: share its file instead (Export lesson)."
                        ),
                    )
                } else {
                    ctx.copy_text(url);
                    (false, format!("Lesson link copied ({n} characters)."))
                }
            }
            Some(Ask::ExportLesson) => {
                let text = strip.run.lesson().to_toml();
                match super::share::files::save(
                    &self.share.folder,
                    "dp-lab-lesson.toml",
                    "application/toml",
                    text.as_bytes(),
                ) {
                    Ok(place) => (false, format!("Saved {place} (check it with dp-sim lesson check FILE).")),
                    Err(e) => (true, format!("The lesson was not saved: {e}")),
                }
            }
            None => return,
        };
        self.notices.post(super::NoticeKind::Export, text, error);
    }

    /// The answers kept so far, as the CSV the strip exports (a header line, then a row each).
    pub fn answers_csv(&self) -> &str {
        &self.answers_csv
    }
}

/// Appends a row, dropping the oldest rows past [`MAX_ANSWERS_BYTES`].
fn append_row(csv: &mut String, row: &str) {
    if csv.is_empty() {
        csv.push_str(crate::session::ANSWERS_CSV_HEADER);
        csv.push('\n');
    }
    csv.push_str(row);
    csv.push('\n');
    while csv.len() > MAX_ANSWERS_BYTES {
        let header = crate::session::ANSWERS_CSV_HEADER.len() + 1;
        // A row's end: a line break outside quotes.
        let mut quoted = false;
        let end = csv[header..].char_indices().find(|&(_, c)| {
            quoted ^= c == '"';
            c == '\n' && !quoted
        });
        match end {
            Some((i, _)) => csv.replace_range(header..header + i + 1, ""),
            None => break,
        }
    }
}

/// What the strip's buttons ask the app for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ask {
    /// Save the answers' CSV.
    ExportAnswers,
    /// Copy the lesson's link.
    CopyLink,
    /// Save the lesson's TOML.
    ExportLesson,
}

/// The strip of a running lesson (nothing if none runs). `compact`: the tablet and phone layouts
/// (short buttons, the why folded). Ends the lesson when another set-up replaced its run.
pub fn strip_ui(
    ui: &mut Ui,
    slot: &mut Option<LessonStrip>,
    session: &mut Session,
    edits: &mut EditGate,
    ui_state: &mut UiState,
    compact: bool,
) {
    start_asked(slot, session, edits, ui_state);
    let Some(strip) = slot.as_mut() else { return };
    if !strip.run.owns(session) {
        // A preset, link or import replaced the lesson's run: the lesson is over, its locks too.
        *slot = None;
        set_locks(edits, session, &[], &[]);
        ui_state.lesson_plot = None;
        return;
    }
    let c = strip.run.controls();
    set_locks(edits, session, &c.locked, &c.hidden);
    ui_state.lesson_plot = Some(strip.run.step().plot.clone());
    let mut action = None;
    let frame = egui::Frame::group(ui.style()).fill(ui.visuals().faint_bg_color).show(ui, |ui| {
        action = header_ui(ui, strip, session, compact);
        if compact {
            // A phone or tablet: the why, the question and the share buttons folded under one
            // header, so that the plot to watch keeps its room under the strip.
            let i = strip.run.index();
            egui::CollapsingHeader::new("Why, the question, share")
                .id_salt(("lesson_fold", i))
                .show(ui, |ui| {
                    ui.label(on_screen(&strip.run.step().why));
                    question_ui(ui, strip, session);
                    share_ui(ui, strip);
                })
                .header_response
                .named("Why, the question, share");
        } else {
            egui::CollapsingHeader::new("Why (in the paper's terms)")
                .id_salt(("lesson_why", strip.run.index()))
                .show(ui, |ui| ui.label(on_screen(&strip.run.step().why)));
            question_ui(ui, strip, session);
            egui::CollapsingHeader::new("Share and answers")
                .id_salt("lesson_share")
                .show(ui, |ui| share_ui(ui, strip))
                .header_response
                .named("Share and answers");
        }
    });
    let grade = strip.grade.as_ref().map(|g| match g {
        Grade::Right => "right".to_string(),
        Grade::Wrong(_) => "wrong".to_string(),
        Grade::Ungraded => "ungraded".to_string(),
        Grade::NotJudged(why) => format!("not judged: {why}"),
    });
    let step = [strip.run.index() + 1, strip.run.lesson().steps.len()];
    super::layout_report::record(ui.ctx(), |r| {
        r.lesson_strip = Some(super::layout_report::xywh(frame.response.rect));
        r.lesson_step = Some(step);
        r.lesson_grade = grade;
    });
    let result = match action {
        Some(Action::Back) => strip.run.back(session),
        Some(Action::Next) => strip.run.next(session),
        Some(Action::Leave) => {
            if let Some(s) = slot.take() {
                s.run.leave(session);
            }
            set_locks(edits, session, &[], &[]);
            edits.clear();
            ui_state.lesson_plot = None;
            return;
        }
        None => return,
    };
    strip.clear_answer();
    edits.clear();
    if let Err(e) = result {
        session.set_notice(format!("The lesson's step was not set up: {e}"));
    }
}

/// The controls a step locks and hides: greyed or left out by the controls ([`EditGate`]), and
/// refused by the session whoever sends the edit (`dpLab.set` too).
fn set_locks(edits: &mut EditGate, session: &mut Session, locked: &[Key], hidden: &[Key]) {
    edits.set_lesson_controls(locked, hidden);
    session.set_lesson_locks(locked.iter().chain(hidden).copied());
}

/// Starts the built-in lesson a "Try this" button asked for.
fn start_asked(
    slot: &mut Option<LessonStrip>,
    session: &mut Session,
    edits: &mut EditGate,
    ui_state: &mut UiState,
) {
    if let Some(id) = ui_state.start_lesson.take()
        && let Some(e) = crate::experiments::experiment(id)
    {
        match LessonStrip::start(e.lesson.clone(), session) {
            Ok(s) => {
                *slot = Some(s);
                ui_state.experiment = None;
                edits.clear();
            }
            Err(err) => session.set_notice(format!("The lesson was not started: {err}")),
        }
    }
}

/// Step n of N, Back, Next, Leave; the sentence and Start; the why.
fn header_ui(ui: &mut Ui, strip: &LessonStrip, session: &mut Session, compact: bool) -> Option<Action> {
    let run = &strip.run;
    let (i, n) = (run.index(), run.lesson().steps.len());
    let step = run.step();
    let mut action = None;
    let color = super::contrast::highlight(ui.visuals());
    ui.horizontal_wrapped(|ui| {
        let title = if step.title.is_empty() { &run.lesson().title } else { &step.title };
        ui.label(RichText::new(format!("Step {} of {n}", i + 1)).strong())
            .on_hover_text(on_screen(&run.lesson().title));
        if !compact {
            ui.label(RichText::new(on_screen(title)).strong());
        }
        let back = ui.add_enabled(i > 0, egui::Button::new("Back"));
        if back.on_hover_text("The previous step, set up again.").named("Lesson back").clicked() {
            action = Some(Action::Back);
        }
        let next = ui.add_enabled(i + 1 < n, egui::Button::new("Next ›"));
        if next.on_hover_text("The next step of the lesson.").named("Lesson next").clicked() {
            action = Some(Action::Next);
        }
        let leave = ui.button(if compact { "Leave" } else { "Leave the lesson" });
        if leave
            .on_hover_text(
                "Ends the lesson and gives back the run, controls and speed as they were before it.",
            )
            .named("Leave the lesson")
            .clicked()
        {
            action = Some(Action::Leave);
        }
    });
    ui.horizontal_wrapped(|ui| {
        let label =
            if compact { "▶ Start".to_string() } else { format!("▶ Start at {}×", session.run_speed()) };
        let start = ui.add_enabled(!session.running(), egui::Button::new(RichText::new(label).strong()));
        let tip = match step.pause_s {
            Some(p) => format!("Runs the step; it pauses by itself at t = {p} s for the question."),
            None => "Runs the step.".to_string(),
        };
        if start.on_hover_text(tip).named("Start lesson step").clicked() {
            session.toggle_run();
        }
        ui.label(RichText::new(on_screen(&step.first)).strong().color(color));
    });
    action
}

/// The share buttons: the answers' CSV, the lesson's link and file.
fn share_ui(ui: &mut Ui, strip: &mut LessonStrip) {
    let asks = [
        (
            Ask::ExportAnswers,
            "Export my answers (CSV)",
            "Saves your answers: lesson, step, question, answer, right or wrong, time.",
        ),
        (
            Ask::CopyLink,
            "Copy lesson link",
            "A link that opens this lesson (the whole lesson is in the link).",
        ),
        (
            Ask::ExportLesson,
            "Export lesson (TOML)",
            "Saves the lesson file: edit it, check it with dp-sim lesson check.",
        ),
    ];
    ui.horizontal_wrapped(|ui| {
        for (ask, label, tip) in asks {
            if ui.button(label).on_hover_text(tip).named(label).clicked() {
                strip.asked = Some(ask);
            }
        }
    });
}

/// The question, its answer field, "Check my answer" and the judgement.
fn question_ui(ui: &mut Ui, strip: &mut LessonStrip, session: &Session) {
    let Some(q) = strip.run.step().question.clone() else { return };
    let mut check = false;
    match &q {
        Question::Choice { text, choices, .. } => {
            ui.label(RichText::new(format!("Question: {}", on_screen(text))).italics());
            ui.horizontal_wrapped(|ui| {
                for (k, c) in choices.iter().enumerate() {
                    ui.radio_value(&mut strip.choice, Some(k), on_screen(c))
                        .on_hover_text("Pick one answer, then Check my answer.")
                        .named(format!("answer {}", c));
                }
            });
        }
        Question::Number { text, unit, .. } => {
            ui.label(RichText::new(format!("Question: {}", on_screen(text))).italics());
            ui.horizontal(|ui| {
                let r = ui.add(
                    egui::TextEdit::singleline(&mut strip.answer)
                        .hint_text(format!("a number in {unit}"))
                        .desired_width(120.0),
                );
                check |= r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                r.on_hover_text(format!(
                    "Your answer in {unit} (or give another unit of the same quantity)."
                ))
                .named("Your answer");
                ui.label(on_screen(unit));
            });
        }
        Question::Text { text, .. } => {
            ui.label(RichText::new(format!("Question: {}", on_screen(text))).italics());
            ui.add(egui::TextEdit::multiline(&mut strip.answer).desired_rows(2).hint_text("your answer"))
                .on_hover_text("Your answer, kept with the lesson's answers (not graded).")
                .named("Your answer");
        }
    }
    ui.horizontal_wrapped(|ui| {
        check |= ui
            .button("Check my answer")
            .on_hover_text("Judges a choice or a number against the run; a written answer is kept.")
            .named("Check my answer")
            .clicked();
        if let Some(g) = &strip.grade {
            let (text, color) = match g {
                Grade::Right => {
                    let green = egui::Color32::from_rgb(0x2e, 0x9d, 0x4e);
                    ("Right".to_string(), super::contrast::readable(green, &[ui.visuals().panel_fill]))
                }
                Grade::Wrong(why) => {
                    (format!("Not quite: {}", on_screen(why)), super::controls::error_red(ui.visuals()))
                }
                Grade::Ungraded => ("Kept (not graded)".to_string(), ui.visuals().text_color()),
                Grade::NotJudged(why) => {
                    (on_screen(why).into_owned(), super::controls::error_red(ui.visuals()))
                }
            };
            ui.label(RichText::new(text).color(color).strong())
                .on_hover_text("The judgement of your last answer.");
        }
    });
    if let (Some(Grade::Ungraded), Question::Text { model_answer, .. }) = (&strip.grade, &q)
        && !model_answer.is_empty()
    {
        ui.label(RichText::new(format!("A good answer: {}", on_screen(model_answer))).small());
    }
    if check {
        strip.check(session);
    }
}
