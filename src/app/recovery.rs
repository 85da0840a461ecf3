//! A panic inside a frame (natively it unwinds to `DpLabApp::guarded_frame`; its message is on
//! stderr through the default hook): the app then shows what happened and offers a restart from
//! the last settings that worked, instead of closing. On the web a panic aborts the module:
//! `web_api` handles that case.

use std::cell::RefCell;
use std::rc::Rc;

use egui::{RichText, Ui};

use super::{DpLabApp, controls, state};
use crate::frame_report::frame_mark;
use crate::session::Session;

/// Makes the next frame of the app panic on purpose while it holds the session (tests of the
/// recovery path only).
#[doc(hidden)]
pub fn arm_test_panic() {
    frame_mark::arm_frame_panic();
}

/// The text of a panic payload.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

impl DpLabApp {
    /// The internal error that stopped the app, if any.
    pub fn fault(&self) -> Option<&str> {
        self.fault.as_deref()
    }

    /// One frame; a panic inside it becomes the fault banner.
    pub(super) fn guarded_frame(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.frame_ui(ui, frame)));
        if let Err(payload) = result {
            let msg = panic_text(payload.as_ref());
            log::error!("internal error: {msg}");
            self.fault = Some(msg);
            ui.ctx().request_repaint();
        }
    }

    /// After an internal error: a fresh session on the last configuration that a frame ended
    /// with, paused at the chosen speed.
    pub fn restart_after_fault(&mut self) {
        let last = frame_mark::last_valid();
        let run_speed = last.as_ref().map_or(1.0, |l| l.run_speed);
        let fresh = match last {
            Some(l) => Session::new(l.config).or_else(|_| Session::preset(state::DEFAULT_PRESET)),
            None => Session::preset(state::DEFAULT_PRESET),
        };
        match fresh {
            Ok(mut fresh) => {
                // The running speed is one of `SPEEDS`, valid by construction.
                let _ = fresh.set_speed(run_speed);
                let _ = fresh.set_speed(0.0);
                // Natively the unwinding released the borrow; if it somehow did not, use a new cell.
                let stuck = match self.session.try_borrow_mut() {
                    Ok(mut s) => {
                        *s = fresh;
                        None
                    }
                    Err(_) => Some(fresh),
                };
                if let Some(fresh) = stuck {
                    self.session = Rc::new(RefCell::new(fresh));
                }
                self.edits.clear();
                self.fault = None;
            }
            Err(e) => self.fault = Some(format!("cannot restart: {e}")),
        }
    }

    pub(super) fn fault_ui(&mut self, ui: &mut Ui) {
        let mut restart = false;
        egui::CentralPanel::default().frame(super::layout::central_frame(ui)).show(ui, |ui| {
            ui.heading(
                RichText::new("DP Lab stopped on an internal error").color(controls::error_red(ui.visuals())),
            );
            ui.label(RichText::new(self.fault.clone().unwrap_or_default()).monospace())
                .accessible_name("internal error message");
            ui.label(
                "This is a bug in DP Lab, not something you did wrong. The message above is also on \
                 the console (stderr). Restarting keeps the last settings that worked.",
            );
            restart = ui
                .button("Restart from the last valid settings")
                .accessible_name("Restart from the last valid settings")
                .clicked();
        });
        if restart {
            self.restart_after_fault();
        }
    }
}
