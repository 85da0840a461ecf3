//! The "Copy link" button, the Share menu (links, exports, import) and the native import window.

use egui::{RichText, Ui};

use super::{ExportKind, NoticeKind, Notices, Share, say, share_url};
use crate::app::Lab;
use crate::export;
use crate::link;
use crate::session::Session;

/// The toolbar's Copy link button (its label and accessible name).
const COPY_LINK: &str = "Copy link";
/// The toolbar's Share menu.
const SHARE: &str = "Share…";

impl Share {
    /// The "Copy link" button and the "Share" menu (in the toolbar). Where the row has no room
    /// for both (a landscape tablet's touch-sized buttons, 1024 points), the Share menu alone,
    /// whose first entry is Copy link: as a tablet's share button, one row instead of two.
    pub fn toolbar_ui(
        &mut self,
        ui: &mut Ui,
        session: &Session,
        notices: &mut Notices,
        window_from: Option<f64>,
    ) {
        let font = egui::TextStyle::Button.resolve(ui.style());
        let text_w = |t: &str| {
            ui.ctx()
                .fonts_mut(|f| f.layout_no_wrap(t.to_string(), font.clone(), egui::Color32::WHITE).size().x)
        };
        let pad = 2.0 * ui.spacing().button_padding.x;
        let both = text_w(COPY_LINK) + text_w(SHARE) + 2.0 * pad + ui.spacing().item_spacing.x;
        let room = ui.available_size_before_wrap().x;
        let tip = if room >= both {
            if ui
                .button(COPY_LINK)
                .on_hover_text(
                    "Copies a link to this set-up (scenario, edits and speed) to the clipboard: send it to a class; \
                     it opens the same set-up in the browser, or natively with dp-lab 'LINK'.",
                )
                .accessible_name(COPY_LINK)
                .clicked()
            {
                copy_link(ui.ctx(), session, notices, false);
            }
            "Share this set-up by link; export data, the scenario and a figure; import a scenario."
        } else {
            "Copy a link to this set-up (it opens the same set-up in the browser); export data, the scenario \
             and a figure; import a scenario."
        };
        ui.menu_button(SHARE, |ui| self.menu_ui(ui, session, notices, window_from))
            .response
            .on_hover_text(tip);
    }

    fn menu_ui(&mut self, ui: &mut Ui, session: &Session, notices: &mut Notices, window_from: Option<f64>) {
        if ui.button(COPY_LINK).on_hover_text("A link to this set-up, from t = 0.").clicked() {
            copy_link(ui.ctx(), session, notices, false);
        }
        // A link carries a configuration, not a history: edits made during the run are in it as
        // if made at t = 0, so the recipient's run up to t is another one. Said where it is chosen.
        let timed_edits = session
            .sim()
            .events()
            .filter(|e| e.t > 0.0 && matches!(e.kind, crate::sim::events::EventKind::Edited(_)))
            .count();
        let tip = if timed_edits == 0 {
            "A link that opens paused at the present time (the simulation is run there first).".to_string()
        } else {
            format!(
                "A link that opens paused at the present time. The {timed_edits} edit(s) made during this run \
                 are in the link as if made at t = 0: the recipient's run before t differs from yours."
            )
        };
        if ui.button(format!("Copy link at t = {:.0} s", session.sim().time())).on_hover_text(tip).clicked() {
            copy_link(ui.ctx(), session, notices, true);
        }
        if timed_edits > 0 {
            ui.label(
                egui::RichText::new(format!(
                    "{timed_edits} edit(s) during the run: the link replays them from t = 0."
                ))
                .small()
                .color(crate::app::controls::error_red(ui.visuals())),
            )
            .on_hover_text("A link holds the configuration, not the history of edits.");
        }
        ui.separator();
        if let Some(kind) = export_buttons(ui, session, window_from) {
            self.export(ui.ctx(), session, notices, kind, window_from);
        }
        ui.separator();
        if ui
            .button("Import scenario or lesson (TOML)…")
            .on_hover_text(
                "Opens a TOML scenario (as exported, or as dp-sim config prints it; a partial file is laid over \
                 paper1) or a lesson file (docs/LESSONS.md), validated; errors name the key and line. You can \
                 also drop the file on the window.",
            )
            .clicked()
        {
            self.platform.open_import(&mut self.import_window, ui.ctx(), notices);
        }
        if super::platform::EXPORTS_TO_A_FOLDER {
            ui.separator();
            ui.horizontal(|ui| {
                ui.label("Export folder:");
                ui.add(egui::TextEdit::singleline(&mut self.folder).desired_width(160.0))
                    .on_hover_text(
                        "Exports are written into this folder (relative to where dp-lab was started).",
                    )
                    .accessible_name("Export folder");
            });
        }
    }

    /// The import window (native: a path field; the web uses the browser's file picker).
    /// Returns a lesson file it opened, for the app to start.
    pub fn windows_ui(&mut self, ctx: &egui::Context, lab: &mut Lab<'_>) -> Option<crate::lesson::Lesson> {
        let mut path = self.import_window.take()?;
        let mut opened = None;
        let mut open = true;
        let mut import = false;
        egui::Window::new("Import a scenario (TOML)").open(&mut open).collapsible(false).show(ctx, |ui| {
            ui.label("Path of a TOML scenario file (as exported, or as dp-sim config prints it):");
            let r = ui
                .add(egui::TextEdit::singleline(&mut path).desired_width(320.0))
                .accessible_name("Import path");
            import = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            import |= ui.button("Import").clicked();
            ui.label(RichText::new("Or drop the file on the window.").weak().small());
        });
        if import {
            opened = super::platform::import_path(lab, &path);
            open = lab.notices.get(NoticeKind::Export).is_some_and(|(_, error)| error);
        }
        if open {
            self.import_window = Some(path);
        }
        opened
    }
}

/// The four export buttons, with the size of each CSV; the kind clicked.
fn export_buttons(ui: &mut Ui, session: &Session, window_from: Option<f64>) -> Option<ExportKind> {
    let h = session.sim().history();
    let rows_window = window_from.map_or(h.len(), |t| h.since(t).count());
    let size = |rows: usize| format!("{:.1} MB", export::csv_bytes(h.latest(), rows) as f64 / 1e6);
    let tip_csv = "The columns of spec §15 (SI units, angles in rad), one row per step: the rows dp-sim run --csv \
                   writes for the same scenario and seed.";
    let buttons = [
        (
            ExportKind::CsvWindow,
            format!("Export CSV of the plotted window ({rows_window} rows, ~{})", size(rows_window)),
            tip_csv,
        ),
        (
            ExportKind::CsvAll,
            format!("Export CSV of the whole history ({} rows, ~{})", h.len(), size(h.len())),
            tip_csv,
        ),
        (
            ExportKind::Toml,
            "Export scenario as TOML".to_string(),
            "The whole configuration in use: dp-sim run --config FILE runs it headless.",
        ),
        (
            ExportKind::Png,
            "Export PNG of the plots".to_string(),
            "A picture of the plots as shown, with a caption naming the scenario, time and link.",
        ),
    ];
    let mut clicked = None;
    for (kind, text, tip) in buttons {
        if ui.button(text).on_hover_text(tip).clicked() {
            clicked = Some(kind);
        }
    }
    clicked
}

fn copy_link(ctx: &egui::Context, session: &Session, notices: &mut Notices, with_time: bool) {
    let url = share_url(&session.link(with_time));
    let n = url.chars().count();
    ctx.copy_text(url);
    if n > link::LONG_LINK_CHARS {
        say(
            notices,
            format!(
                "Link copied, but it is long ({n} characters, over {}): some mail and chat programs cut such \
                 links; export the scenario as TOML instead.",
                link::LONG_LINK_CHARS
            ),
            true,
        );
    } else {
        say(notices, format!("Link copied ({n} characters)."), false);
    }
}
