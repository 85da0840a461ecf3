//! The toasts at the foot of the side column (the notices, "Undo reset") and Reset all, whose
//! undo they offer for [`UNDO_RESET_S`] seconds.

use super::layout_report::{record, xywh};
use super::share::Share;
use super::{EditGate, Lab, UiState, state};
use crate::session::Session;
use crate::sim::ConfigError;

/// How long "Undo reset" is offered after Reset all \[s of wall time\].
pub const UNDO_RESET_S: f64 = 10.0;

/// Everything Reset all replaced: the whole session (its run, history and events included), the
/// UI state and the refused edits, so that an undo loses nothing.
pub struct UndoReset {
    session: Box<Session>,
    ui_state: UiState,
    edits: EditGate,
    /// Wall time (egui's `input.time`) until which the undo is offered \[s\].
    until_s: f64,
}

/// Reset all (PhET's reset-all): `paper1`, 1×, default UI state, no refused edits, no notice.
/// What it replaced is kept for "Undo reset"; on the web the address bar gets a new history entry,
/// so that Back brings the old link back too.
pub fn reset_all(
    lab: &mut Lab<'_>,
    share: &mut Share,
    undo: &mut Option<UndoReset>,
    now_s: f64,
) -> Result<(), ConfigError> {
    let before = lab.session.clone();
    lab.session.load_preset(state::DEFAULT_PRESET)?;
    *undo = Some(UndoReset {
        session: Box::new(before),
        ui_state: std::mem::take(lab.ui),
        edits: std::mem::take(lab.edits),
        until_s: now_s + UNDO_RESET_S,
    });
    lab.session.set_notice("");
    lab.notices.clear();
    share.new_history_entry();
    lab.session.set_speed(1.0)
}

/// The toasts: the notices, then "Undo reset" while it is offered. They are drawn over `home`, the
/// side column or the drawer, at its foot and as wide as it, rather than over the plots (a class
/// watches the plots; "Link copied" covered the ω plot) or above them (a message must not push
/// every panel down); without a side panel, over the foot of the window. Information goes after
/// [`super::notices::INFO_NOTICE_S`] on screen, failures when dismissed.
pub fn toasts_ui(
    ctx: &egui::Context,
    lab: &mut Lab<'_>,
    share: &mut Share,
    undo: &mut Option<UndoReset>,
    home: Option<egui::Rect>,
) {
    let now = ctx.input(|i| i.time);
    if undo.as_ref().is_some_and(|u| now > u.until_s) {
        *undo = None;
    }
    lab.notices.follow(lab.session);
    lab.notices.follow_compute(lab.session);
    if let Some(left_s) = lab.notices.expire(now) {
        ctx.request_repaint_after(std::time::Duration::from_secs_f64(left_s.max(0.0)));
    }
    if lab.notices.is_empty() && undo.is_none() {
        record(ctx, |r| r.toasts = None);
        return;
    }
    let mut undo_clicked = false;
    let area = egui::Area::new(egui::Id::unique("toasts"))
        .order(egui::Order::Foreground)
        // At once: a message that fades in is missed by a class watching the plots.
        .fade_in(false);
    let (area, width) = match home {
        Some(home) => (
            area.pivot(egui::Align2::LEFT_BOTTOM).fixed_pos(home.left_bottom() + egui::vec2(4.0, -4.0)),
            (home.width() - 8.0).max(120.0),
        ),
        None => (
            area.anchor(egui::Align2::CENTER_BOTTOM, egui::vec2(0.0, 0.0)),
            (ctx.content_rect().width() - 40.0).clamp(200.0, 720.0),
        ),
    };
    let shown = area.show(ctx, |ui| {
        // The frame's margins inside the width.
        ui.set_max_width(width - 14.0);
        egui::Frame::popup(ui.style()).show(ui, |ui| {
            lab.notices.ui(ui, lab.session);
            if let Some(undo) = undo.as_ref() {
                let left = (undo.until_s - now).ceil().max(0.0);
                ui.horizontal_wrapped(|ui| {
                    ui.label(format!("Everything was reset to paper1 ({left:.0} s to undo)."));
                    undo_clicked = ui.button("Undo reset").accessible_name("Undo reset").clicked();
                });
            }
        });
    });
    record(ctx, |r| r.toasts = Some(xywh(shown.response.rect)));
    if undo.is_some() {
        // Offered for a limited time: repaint so that it goes away on time, paused or not.
        ctx.request_repaint_after(std::time::Duration::from_millis(500));
    }
    if undo_clicked && let Some(u) = undo.take() {
        *lab.session = *u.session;
        *lab.ui = u.ui_state;
        *lab.edits = u.edits;
        share.new_history_entry();
    }
}
