//! What the student sees of a run being brought to a time in the page's compute workers
//! ([`crate::catch_up`]): Compare's compared run catching up, a link's `t=` being replayed (in
//! the toolbar's time field), each with its progress and a hover text saying why.

use egui::{RichText, Ui};

use crate::catch_up::CatchUp;
use crate::session::Session;

/// The compared run's pending state while the page's workers run it from t = 0 to now.
pub(crate) fn catching_up_ui(ui: &mut Ui, job: &CatchUp, label: &str, dt_s: f64) {
    let target_s = job.target_steps() as f64 * dt_s;
    ui.label(RichText::new(format!("compared run: catching up… {:.0} %", 100.0 * job.fraction())).strong())
        .on_hover_text(format!(
            "The compared run ({label}) is being run from t = 0 to t = {target_s:.0} s in a Web Worker, so the \
             page stays live and this run keeps its speed. Its table and its trace appear when it arrives \
             ({} of {} steps of {dt_s} s done); then it follows this run.",
            job.steps(),
            job.target_steps()
        ));
}

/// The simulated time, in a field of fixed width (monospace, padded to eight digits: up to
/// 10⁶ s, eleven days of simulated time) so that t = 10 s and t = 1000 s move nothing.
pub(crate) fn time_ui(ui: &mut Ui, session: &Session) {
    // One piece that never wraps: a wrapped "t =" on one row and its value on the next moved it.
    if let Some(job) = session.replaying() {
        // The link's replay to its t= in a worker: its progress in the same field.
        let target_s = job.target_steps() as f64 * session.sim().config().dt;
        let text = format!("{:<14}", format!("replay {:>3.0} %", 100.0 * job.fraction()));
        ui.add(egui::Label::new(RichText::new(text).monospace()).extend())
            .on_hover_text(format!(
                "The link's run is being replayed from t = 0 to t = {target_s:.1} s in a Web Worker ({} of {} \
                 steps); it is paused there when it arrives.",
                job.steps(),
                job.target_steps()
            ))
            .accessible_name("simulated time");
        return;
    }
    ui.add(egui::Label::new(RichText::new(time_text(session.sim().time())).monospace()).extend())
        .on_hover_text("Simulated time.")
        .accessible_name("simulated time");
}

/// The time field's text: always the same number of characters below 10⁶ s.
pub fn time_text(t_s: f64) -> String {
    format!("t = {t_s:>8.1} s")
}
