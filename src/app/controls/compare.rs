//! Compare: a second run of the same sea with another corrector mode ([`crate::compare`]), drawn
//! dashed and pale on the plots, with a table of both runs under the readouts.

use egui::{RichText, Ui};

use super::corrector::MODE_CHOICES;
use super::{Lock, error_red, keyed, lockable};
use crate::session::Session;
use crate::sim::scenario::ModeSetting;
use crate::sim::{Edit, Key};

/// The Compare controls: the mode the second run uses, and Stop (in the control panel, and in
/// the Compare tab of the compact layouts, which have no control panel beside it). Its edit is
/// a `corrector.mode` for the second run, so a lesson that locks or hides `corrector.mode` locks
/// or hides it too: the comparison the step set up stays.
pub(crate) fn compare_ui(ui: &mut Ui, session: &mut Session, lock: Lock) {
    if lock == Lock::Hidden {
        return;
    }
    ui.label(
        RichText::new(
            "A second run of the same sea (same seed, set-points and edits) with another corrector, from \
             t = 0 up to now, then in step with this one: dashed and pale on the plots.",
        )
        .weak()
        .small(),
    );
    let current = session.sim().config().corrector.mode;
    let compared = session.compare().and_then(|c| match c.difference() {
        Edit::CorrectorMode(m) => Some(*m),
        _ => None,
    });
    let mut error = None;
    lockable(ui, lock, Key::CorrectorMode, |ui| {
        ui.horizontal_wrapped(|ui| {
            keyed(ui, Key::CorrectorMode, "Compare");
            ui.label("with:");
            for (setting, label, tip) in MODE_CHOICES {
                if setting == current || setting == ModeSetting::Switch {
                    continue;
                }
                let on = compared == Some(setting);
                let r = ui
                    .selectable_label(on, label)
                    .on_hover_text(format!("Compare with: {tip}"))
                    .accessible_name(format!("compare with {label}"));
                if r.clicked() {
                    if on {
                        session.stop_compare();
                    } else if let Err(e) = session.start_compare(Edit::CorrectorMode(setting)) {
                        error = Some(e.to_string());
                    }
                }
            }
            if session.compare().is_some()
                && ui
                    .button("Stop")
                    .on_hover_text("Stop the compared run.")
                    .accessible_name("stop compare")
                    .clicked()
            {
                session.stop_compare();
            }
        })
    });
    if let Some(c) = session.compare()
        && let Some(job) = c.catching_up()
    {
        crate::app::pending::catching_up_ui(ui, job, &c.label(), c.sim().config().dt);
    }
    if let Some(e) = error {
        ui.label(RichText::new(e).color(error_red(ui.visuals())).small());
    }
}
