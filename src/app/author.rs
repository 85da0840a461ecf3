//! "New lesson from here": a window where a teacher records the set-up on screen as a lesson
//! step, writes its texts and question, picks the controls it locks, and exports the lesson file
//! or runs it. The draft is plain data ([`crate::lesson::author::Draft`]); this is its view.

use egui::{RichText, Ui};

use super::fonts::on_screen;
use crate::lesson::PLOT_IDS;
use crate::lesson::author::{Draft, QuestionKind, StepTexts};
use crate::lesson::units::shown;
use crate::session::Session;
use crate::sim::Key;

/// The authoring window's state.
#[derive(Debug, Default)]
pub struct Author {
    /// Shown.
    pub open: bool,
    /// The lesson written so far.
    pub draft: Draft,
    /// The next step's texts.
    pub texts: StepTexts,
    /// The keys to lock, as typed (`wave.omega, corrector.mode`).
    pub locked: String,
    /// A choice question's choices, one a line, as typed.
    pub choices: String,
    /// Where the step pauses \[s\], as typed (empty: it runs on).
    pub pause: String,
    /// The check being written, before "Add check".
    pub check: String,
    /// The outcome of the last button.
    pub message: Option<(String, bool)>,
}

/// What the window asks the app for.
pub enum AuthorAsk {
    /// Save the lesson's file.
    Export(String),
    /// Run the lesson.
    Run(crate::lesson::Lesson),
}

impl Author {
    /// Records the session's set-up as the next step.
    pub fn record(&mut self, session: &Session) {
        let keys: Result<Vec<Key>, String> = self
            .locked
            .split([',', ' '])
            .filter(|k| !k.is_empty())
            .map(|k| Key::parse(k).map_err(|e| e.to_string()))
            .collect();
        let pause = match self.pause.trim() {
            "" => Ok(None),
            p => {
                p.parse::<f64>().map(Some).map_err(|_| format!("Pause at: `{p}` is not a number of seconds"))
            }
        };
        let outcome = keys.and_then(|locked| pause.map(|p| (locked, p))).and_then(|(locked, pause)| {
            self.texts.locked = locked;
            self.texts.pause_s = pause;
            self.texts.choices = self.choices.lines().map(str::to_string).collect();
            let t = session.sim().time();
            let start = (t * 1000.0).round() / 1000.0;
            self.draft
                .add_step(&session.lesson_link(), start, session.run_speed(), &self.texts)
                .map_err(|e| e.to_string())
        });
        self.message = Some(match outcome {
            Ok(()) => {
                (format!("Step {} recorded at t = {:.1} s.", self.draft.len(), session.sim().time()), false)
            }
            Err(e) => (format!("Not recorded: {e}"), true),
        });
    }

    /// The window, if open.
    pub fn window_ui(&mut self, ctx: &egui::Context, session: &Session) -> Option<AuthorAsk> {
        let mut open = self.open;
        let mut ask = None;
        egui::Window::new("New lesson from here").open(&mut open).default_width(380.0).show(ctx, |ui| {
            ask = self.form_ui(ui, session);
        });
        self.open = open && self.open;
        ask
    }

    fn form_ui(&mut self, ui: &mut Ui, session: &Session) -> Option<AuthorAsk> {
        ui.label(
            RichText::new(
                "Set up a run (controls, time, speed), write what to watch, then record it as a step. Each \
                 step opens paused at the time it was recorded.",
            )
            .weak()
            .small(),
        );
        // The buttons stay in view under the fields, however many checks the step has.
        let tall = (ui.ctx().content_rect().height() * 0.55).max(200.0);
        egui::ScrollArea::vertical().max_height(tall).auto_shrink([false, true]).show(ui, |ui| {
            field(ui, "Lesson title", &mut self.draft.title, "The lesson's title, one line.", false);
            field(
                ui,
                "Step title",
                &mut self.texts.title,
                "A short title of this step (may be empty).",
                false,
            );
            field(ui, "First sentence", &mut self.texts.first, "Which plot to watch, and when.", false);
            field(ui, "Why", &mut self.texts.why, "What to watch and why, in the paper's terms.", true);
            field(ui, "Question", &mut self.texts.question, "The step's question; empty for none.", true);
            self.question_ui(ui, session);
            let tip = "Where the run pauses for the question [s]; the checks measure up to here. Empty: the \
                       run goes on.";
            field(ui, "Pause at (s)", &mut self.pause, tip, false);
            self.checks_ui(ui, session);
            let tip = "Dotted keys, comma separated (dp-sim keys): wave.omega, corrector.mode";
            field(ui, "Locked controls", &mut self.locked, tip, false);
            if !PLOT_IDS.contains(&self.texts.plot.as_str()) {
                self.texts.plot = PLOT_IDS[0].to_string();
            }
            egui::ComboBox::from_label("Plot to watch").selected_text(self.texts.plot.clone()).show_ui(
                ui,
                |ui| {
                    for p in PLOT_IDS {
                        ui.selectable_value(&mut self.texts.plot, p.to_string(), p);
                    }
                },
            );
        });
        let ask = self.buttons_ui(ui, session);
        ui.label(RichText::new(format!("{} step(s) recorded.", self.draft.len())).small());
        if let Some((m, error)) = &self.message {
            let color =
                if *error { super::controls::error_red(ui.visuals()) } else { ui.visuals().text_color() };
            ui.label(RichText::new(on_screen(m)).color(color).small());
        }
        ask
    }

    fn buttons_ui(&mut self, ui: &mut Ui, session: &Session) -> Option<AuthorAsk> {
        let mut ask = None;
        ui.horizontal_wrapped(|ui| {
            let tip =
                format!("Records the run as it is now (t = {:.1} s) as the next step.", session.sim().time());
            if ui.button("Record this set-up as a step").on_hover_text(tip).clicked() {
                self.record(session);
            }
            let some = !self.draft.is_empty();
            if ui
                .add_enabled(some, egui::Button::new("Undo step"))
                .on_hover_text("Forgets the last step.")
                .clicked()
            {
                self.draft.undo();
            }
            let export = ui.add_enabled(some, egui::Button::new("Export lesson"));
            if export
                .on_hover_text("Saves the lesson file (TOML): check it with dp-sim lesson check.")
                .clicked()
            {
                ask = Some(AuthorAsk::Export(self.draft.toml()));
            }
            let run = ui.add_enabled(some, egui::Button::new("Run it"));
            if run.on_hover_text("Runs the lesson as a student sees it.").clicked() {
                match self.draft.lesson() {
                    Ok(l) => ask = Some(AuthorAsk::Run(l)),
                    Err(e) => self.message = Some((e.to_string(), true)),
                }
            }
        });
        ask
    }
}

/// A labelled text field (one line, or a few when `multi`), named by its label for screen readers.
fn field(ui: &mut Ui, label: &str, text: &mut String, tip: &str, multi: bool) {
    let named = ui.label(label).id;
    let edit = if multi {
        egui::TextEdit::multiline(text).desired_rows(2)
    } else {
        egui::TextEdit::singleline(text)
    };
    ui.add(edit.desired_width(f32::INFINITY)).labelled_by(named).on_hover_text(tip).accessible_name(label);
}

impl Author {
    /// The question's kind and what that kind needs: a choice's choices and the right one, a
    /// number's unit, right answer (with what the run gives now when it is a measure) and
    /// tolerance, a free text's model answer.
    fn question_ui(&mut self, ui: &mut Ui, session: &Session) {
        ui.horizontal_wrapped(|ui| {
            ui.label("Kind:");
            for (kind, label, tip) in [
                (QuestionKind::Text, "free text", "Not graded: the student's text is kept with the answers."),
                (QuestionKind::Choice, "multiple choice", "The student picks one of the choices; graded."),
                (
                    QuestionKind::Number,
                    "a number",
                    "The student reads a number off the run, in its unit; graded within the tolerance.",
                ),
            ] {
                ui.radio_value(&mut self.texts.kind, kind, label)
                    .on_hover_text(tip)
                    .accessible_name(format!("question {label}"));
            }
        });
        match self.texts.kind {
            QuestionKind::Text => {
                let tip = "What a good answer says, shown after answering (may be empty).";
                field(ui, "Model answer", &mut self.texts.model_answer, tip, true);
            }
            QuestionKind::Choice => {
                field(ui, "Choices (one a line)", &mut self.choices, "2 to 10 choices, one a line.", true);
                let lines: Vec<&str> =
                    self.choices.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
                let chosen = lines.get(self.texts.right).copied().unwrap_or("(pick one)");
                egui::ComboBox::from_label("Right choice")
                    .selected_text(on_screen(chosen).into_owned())
                    .show_ui(ui, |ui| {
                        for (i, line) in lines.iter().enumerate() {
                            ui.selectable_value(&mut self.texts.right, i, on_screen(line).into_owned());
                        }
                    });
            }
            QuestionKind::Number => {
                let tip =
                    "The unit the student answers in (docs/LESSONS.md, Units): rad/s, kN, MN, m, deg, s, %…";
                field(ui, "Unit", &mut self.texts.unit, tip, false);
                let tip = "A value with its unit (0.3 rad/s), or a measure of the run (mean(omega_hat) over \
                           [440, 460)): the student's answer is graded against it.";
                field(ui, "Right answer", &mut self.texts.answer, tip, false);
                if let Some((line, bad)) = answer_line(session, &self.texts.answer) {
                    note(ui, &line, bad);
                }
                let tip =
                    "How far off an answer may be: 5 % (of the answer) or a value in its unit (0.01 rad/s).";
                field(ui, "Tolerance", &mut self.texts.tolerance, tip, false);
            }
        }
    }

    /// The step's checks, each with what this run measures now, and a field to write the next.
    fn checks_ui(&mut self, ui: &mut Ui, session: &Session) {
        ui.label("Checks");
        ui.label(
            RichText::new(
                "Claims about the run the step sets up, which dp-sim lesson check proves: MEASURE(SIGNAL) \
                 over [FROM, TO) below X, above X, between A and B, or within T of X (docs/LESSONS.md). \
                 Beside each, what this run measures now.",
            )
            .weak()
            .small(),
        );
        let mut remove = None;
        for (i, c) in self.texts.checks.iter().enumerate() {
            ui.horizontal_wrapped(|ui| {
                ui.label(RichText::new(on_screen(c)).small().monospace());
                if ui
                    .small_button("remove")
                    .on_hover_text("Takes this check out of the step.")
                    .accessible_name(format!("remove check {}", i + 1))
                    .clicked()
                {
                    remove = Some(i);
                }
            });
            let (line, bad) = verdict_line(session, c);
            note(ui, &line, bad);
        }
        if let Some(i) = remove {
            self.texts.checks.remove(i);
        }
        let tip = "A claim about the run, e.g. wave_band(tau_X_N) over [400, 500) below 1 kN";
        field(ui, "New check", &mut self.check, tip, false);
        let typed = self.check.trim().to_string();
        let reads = crate::lesson::check::Check::parse(&typed).is_ok();
        if !typed.is_empty() {
            let (line, bad) = verdict_line(session, &typed);
            note(ui, &line, bad);
        }
        if ui
            .add_enabled(reads, egui::Button::new("Add check"))
            .on_hover_text("Adds the check to this step.")
            .on_disabled_hover_text("Write a check that reads first (what is wrong is shown above).")
            .clicked()
        {
            self.texts.checks.push(typed);
            self.check.clear();
        }
    }
}

/// A small line under a field, red when it says something is wrong.
fn note(ui: &mut Ui, line: &str, bad: bool) {
    let color = if bad { super::controls::error_red(ui.visuals()) } else { ui.visuals().text_color() };
    ui.label(RichText::new(on_screen(line)).small().color(color));
}

/// What this run says of a check now: whether it holds, with the measured value and what it is
/// compared with (as `dp-sim lesson check` prints them), or why it cannot say; `true` when the
/// check does not read or does not hold.
pub fn verdict_line(session: &Session, text: &str) -> (String, bool) {
    match session.check_now(text.trim()) {
        Err(e) => (format!("not a check: {e}"), true),
        Ok((v, _)) if !v.why.is_empty() => (format!("not measured now: {}", v.why), false),
        Ok((v, dim)) => {
            let m = v.measured.map_or_else(|| "?".to_string(), |m| shown(m, dim));
            let r = v.reference.map_or_else(String::new, |r| format!(", against {}", shown(r, dim)));
            if v.pass {
                (format!("holds on this run: measured {m}{r}"), false)
            } else {
                (format!("does not hold on this run: measured {m}{r}"), true)
            }
        }
    }
}

/// What this run gives now for a number question's answer written as a measure (`None` for a
/// value, or an empty field).
fn answer_line(session: &Session, text: &str) -> Option<(String, bool)> {
    let text = text.trim();
    if text.is_empty() || !text.contains('(') {
        return None;
    }
    Some(match session.measure_now(text) {
        Ok((v, dim)) => (format!("this run gives {} now", shown(v, dim)), false),
        Err(e) => (format!("not measured now: {e}"), true),
    })
}
