//! The one channel of messages for the user under the toolbar: why the saved scenario was
//! dropped at start-up, why a share link was not used, and how an export or import went.
//!
//! A link's notice belongs to the session as well ([`Session::notice`]), because the browser API
//! reports it in `dpLab.state()`: this channel follows it, and dismissing it here clears it there.

use egui::{RichText, Ui};

use super::controls::error_red;
use super::fonts;
use crate::session::Session;

/// Where a notice came from: at most one of each kind is shown, and its dismiss button is named
/// after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoticeKind {
    /// The saved state could not be restored at start-up.
    Startup,
    /// A share link was refused (the session's notice).
    Link,
    /// The outcome of an export or import.
    Export,
    /// Long computations run in the frames: the page's Web Workers cannot start (once).
    Compute,
}

impl NoticeKind {
    /// The accessible names of the notice (if other than its text) and of its dismiss button.
    fn names(self) -> (Option<&'static str>, &'static str) {
        match self {
            NoticeKind::Startup => (None, "dismiss"),
            NoticeKind::Link => (Some("link notice"), "dismiss link notice"),
            NoticeKind::Export => (None, "dismiss export message"),
            NoticeKind::Compute => (Some("compute notice"), "dismiss compute notice"),
        }
    }
}

/// How long an informational notice stays \[s of wall time\], counted from the frame that first
/// showed it: "Link copied" covered a corner of the window for minutes. A failure stays until it
/// is dismissed (it has to be read, and may have to be acted on).
pub const INFO_NOTICE_S: f64 = 5.0;

/// A message for the user.
#[derive(Debug, Clone, PartialEq)]
pub struct Notice {
    /// Where it came from.
    pub kind: NoticeKind,
    /// What it says.
    pub text: String,
    /// It reports a failure (drawn in red).
    pub error: bool,
    /// The wall time of the frame that first showed it \[s\] (egui's `input.time`).
    shown_s: Option<f64>,
}

/// The notices shown, oldest first.
#[derive(Debug, Default)]
pub struct Notices {
    list: Vec<Notice>,
}

impl Notices {
    /// Shows `text` as the notice of its kind (replacing the one before), and logs it.
    pub fn post(&mut self, kind: NoticeKind, text: impl Into<String>, error: bool) {
        let text = text.into();
        if error {
            log::warn!("{text}");
        } else {
            log::info!("{text}");
        }
        self.remove(kind);
        self.list.push(Notice { kind, text, error, shown_s: None });
    }

    /// The notice of `kind`: its text and whether it reports a failure.
    pub fn get(&self, kind: NoticeKind) -> Option<(&str, bool)> {
        self.list.iter().find(|n| n.kind == kind).map(|n| (n.text.as_str(), n.error))
    }

    /// Forgets the notice of `kind`.
    pub fn remove(&mut self, kind: NoticeKind) {
        self.list.retain(|n| n.kind != kind);
    }

    /// No notice.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Forgets every notice.
    pub fn clear(&mut self) {
        self.list.clear();
    }

    /// Takes over the session's link notice (set by a link opened by the app or the browser API).
    pub fn follow(&mut self, session: &Session) {
        let text = session.notice();
        if text.is_empty() {
            self.remove(NoticeKind::Link);
        } else if self.get(NoticeKind::Link).map(|(t, _)| t) != Some(text) {
            self.remove(NoticeKind::Link);
            self.list.push(Notice {
                kind: NoticeKind::Link,
                text: text.to_string(),
                error: true,
                shown_s: None,
            });
        }
    }

    /// Takes over the session's notice that long computations run in the frames (given once).
    pub fn follow_compute(&mut self, session: &mut Session) {
        if let Some(text) = session.take_compute_notice() {
            self.post(NoticeKind::Compute, text, false);
        }
    }

    /// Forgets the informational notices shown [`INFO_NOTICE_S`] ago or earlier (a notice not
    /// shown yet starts its time now). Returns how long until the next one goes \[s\], to repaint
    /// then, paused or not.
    pub fn expire(&mut self, now_s: f64) -> Option<f64> {
        for n in self.list.iter_mut().filter(|n| !n.error) {
            if n.shown_s.is_none() {
                n.shown_s = Some(now_s);
            }
        }
        self.list.retain(|n| n.error || n.shown_s.is_some_and(|t| now_s - t < INFO_NOTICE_S));
        self.list
            .iter()
            .filter(|n| !n.error)
            .filter_map(|n| n.shown_s)
            .map(|t| t + INFO_NOTICE_S - now_s)
            .reduce(f64::min)
    }

    /// Draws the notices, each with its dismiss button; dismissing the link notice clears the
    /// session's too.
    pub fn ui(&mut self, ui: &mut Ui, session: &mut Session) {
        let mut dismissed = None;
        for n in &self.list {
            let (name, dismiss) = n.kind.names();
            ui.horizontal_wrapped(|ui| {
                let text = RichText::new(fonts::on_screen(&n.text));
                let label = ui.label(if n.error { text.color(error_red(ui.visuals())) } else { text });
                if let Some(name) = name {
                    label.accessible_name(name);
                }
                if ui.small_button("dismiss").accessible_name(dismiss).clicked() {
                    dismissed = Some(n.kind);
                }
            });
        }
        if let Some(kind) = dismissed {
            self.remove(kind);
            if kind == NoticeKind::Link {
                session.set_notice("");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_notice_per_kind_and_the_link_notice_follows_the_session() {
        let mut notices = Notices::default();
        notices.post(NoticeKind::Export, "first", false);
        notices.post(NoticeKind::Export, "second", true);
        assert_eq!(notices.get(NoticeKind::Export), Some(("second", true)));
        let mut session = Session::preset("paper1").expect("paper1 is a valid preset");
        session.set_notice("The link was not used: wave.omega");
        notices.follow(&session);
        assert_eq!(notices.get(NoticeKind::Link), Some(("The link was not used: wave.omega", true)));
        session.set_notice("");
        notices.follow(&session);
        assert_eq!(notices.get(NoticeKind::Link), None);
        assert_eq!(notices.list.len(), 1);
    }

    #[test]
    fn information_goes_after_its_time_on_screen_and_a_failure_stays() {
        let mut notices = Notices::default();
        notices.post(NoticeKind::Export, "Link copied (80 characters).", false);
        notices.post(NoticeKind::Startup, "The saved scenario was not used", true);
        // First shown at 100 s: its time starts then, not when it was posted.
        assert_eq!(notices.expire(100.0), Some(INFO_NOTICE_S));
        assert!(notices.get(NoticeKind::Export).is_some());
        assert_eq!(notices.expire(100.0 + INFO_NOTICE_S - 1.0), Some(1.0));
        assert_eq!(notices.expire(100.0 + INFO_NOTICE_S), None);
        assert_eq!(notices.get(NoticeKind::Export), None, "the information went");
        assert!(notices.expire(10_000.0).is_none());
        assert_eq!(notices.get(NoticeKind::Startup), Some(("The saved scenario was not used", true)));
        // A new message of the kind starts its own time.
        notices.post(NoticeKind::Export, "Saved x.csv", false);
        assert_eq!(notices.expire(20_000.0), Some(INFO_NOTICE_S));
    }
}
