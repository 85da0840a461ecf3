//! "New lesson from here": a window where a teacher records the set-up on screen as a lesson
//! step, writes its texts and question, picks the controls it locks, and exports the lesson file
//! or runs it. The draft is plain data ([`crate::lesson::author::Draft`]); this is its view.

use egui::{RichText, Ui};

use super::fonts::on_screen;
use crate::lesson::PLOT_IDS;
use crate::lesson::author::{Draft, StepTexts};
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
        let outcome = keys.and_then(|locked| {
            self.texts.locked = locked;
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
        let field = |ui: &mut Ui, label: &str, text: &mut String, tip: &str, multi: bool| {
            ui.label(label);
            let edit = if multi {
                egui::TextEdit::multiline(text).desired_rows(2)
            } else {
                egui::TextEdit::singleline(text)
            };
            ui.add(edit.desired_width(f32::INFINITY)).on_hover_text(tip).accessible_name(label);
        };
        field(ui, "Lesson title", &mut self.draft.title, "The lesson's title, one line.", false);
        field(ui, "Step title", &mut self.texts.title, "A short title of this step (may be empty).", false);
        field(ui, "First sentence", &mut self.texts.first, "Which plot to watch, and when.", false);
        field(ui, "Why", &mut self.texts.why, "What to watch and why, in the paper's terms.", true);
        field(
            ui,
            "Question",
            &mut self.texts.question,
            "A question (free text, not graded); empty for none.",
            true,
        );
        field(
            ui,
            "Locked controls",
            &mut self.locked,
            "Dotted keys, comma separated (dp-sim keys): wave.omega, corrector.mode",
            false,
        );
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
