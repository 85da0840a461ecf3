//! The guide of a guided experiment, where a class looks: a strip at the top of the middle of the
//! window with one plain sentence (which plot, which moment), Start, the why, a question and the
//! next experiment; the plot to watch is framed in the stack ([`crate::app::plots`]).
//!
//! An experiment opens paused at its moment (its link's time), so that the switch it is about does
//! not come while the student still reads; Start runs it at the link's speed.

use egui::{RichText, Ui};

use super::fonts::on_screen;
use super::{EditGate, UiState};
use crate::experiments::{Experiment, experiment, experiments};
use crate::session::Session;

/// Opens `e`: its link, paused (Start or Run goes on at the link's speed), its guide shown.
pub fn open(
    session: &mut Session,
    edits: &mut EditGate,
    ui_state: &mut UiState,
    e: &'static Experiment,
) -> String {
    let notice = session.open_link(&e.link);
    edits.clear();
    if notice.is_empty() {
        // Zero is a speed; the link's speed stays the run speed.
        let _ = session.set_speed(0.0);
        ui_state.experiment = Some(e.id);
        ui_state.guide_run = session.run();
        // The plot to watch is a time plot: the wide layout's centre shows them, not the
        // frequency response that may have been in front.
        ui_state.panels.response = false;
    }
    notice
}

/// The experiments menu of the toolbar: every experiment one click from the first screen.
pub fn menu_ui(ui: &mut Ui, session: &mut Session, edits: &mut EditGate, ui_state: &mut UiState) {
    ui.menu_button("Experiments", |ui| {
        for e in experiments() {
            if ui
                .button(on_screen(&e.title))
                .on_hover_text(on_screen(&e.first))
                .accessible_name(format!("Try: {}", e.title))
                .clicked()
            {
                open(session, edits, ui_state, e);
                ui.close();
            }
        }
        ui.separator();
        if ui
            .button("New lesson from here…")
            .on_hover_text(
                "Write a lesson without a text editor: record the set-up on screen as a step, with what to \
                 watch, a question and the controls it locks; export the lesson file or run it.",
            )
            .clicked()
        {
            ui_state.author_open = true;
            ui.close();
        }
    })
    .response
    .on_hover_text("Guided experiments: each sets up a run, paused at its moment, with what to watch.");
}

/// The guide strip, if an experiment is open. `compact` (the tablet and phone layouts): the
/// sentence and one row of short buttons, the why and the question folded, so that the plot it
/// names keeps the room to be seen under it.
pub fn guide_ui(
    ui: &mut Ui,
    session: &mut Session,
    edits: &mut EditGate,
    ui_state: &mut UiState,
    compact: bool,
) {
    if ui_state.guide_run != session.run() {
        // Another preset, link or import replaced the experiment's run: its Start would run
        // that set-up, not the experiment's.
        ui_state.experiment = None;
    }
    let Some(e) = ui_state.experiment.and_then(experiment) else { return };
    let mut close = false;
    let mut next = None;
    egui::Frame::group(ui.style()).fill(ui.visuals().faint_bg_color).show(ui, |ui| {
        let color = super::contrast::highlight(ui.visuals());
        ui.horizontal_wrapped(|ui| {
            if !compact {
                ui.label(RichText::new(on_screen(&e.title)).strong());
            }
            ui.label(RichText::new(on_screen(&e.first)).strong().color(color))
                .on_hover_text(on_screen(&e.title));
        });
        ui.horizontal_wrapped(|ui| {
            // Always there (disabled while running), so that the buttons after it keep their places.
            let label = if compact {
                "▶ Start".to_string()
            } else {
                format!("▶ Start at {}×", session.run_speed())
            };
            let start = ui.add_enabled(!session.running(), egui::Button::new(RichText::new(label).strong()));
            if start.accessible_name("Start experiment").clicked() {
                session.toggle_run();
            }
            let all = experiments();
            let i = all.iter().position(|x| x.id == e.id).unwrap_or(0);
            if let Some(after) = all.get((i + 1) % all.len().max(1))
                && ui
                    .button(if compact { "Next ›" } else { "Next experiment ›" })
                    .on_hover_text(on_screen(&after.title))
                    .accessible_name("Next experiment")
                    .clicked()
            {
                next = Some(after);
            }
            close = ui
                .button(if compact { "Close" } else { "Close guide" })
                .accessible_name("Close guide")
                .clicked();
        });
        let question = RichText::new(format!("Question: {}", on_screen(&e.question))).italics();
        let title = if compact { "Why, and a question" } else { "Why (in the paper's terms)" };
        egui::CollapsingHeader::new(title).id_salt(("guide_why", e.id, compact)).show(ui, |ui| {
            ui.label(on_screen(&e.watch));
            if compact {
                ui.label(question.clone());
            }
        });
        if !compact {
            ui.label(question);
        }
    });
    if let Some(after) = next {
        open(session, edits, ui_state, after);
    } else if close {
        ui_state.experiment = None;
    }
}
