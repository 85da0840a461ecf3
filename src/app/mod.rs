//! The egui/eframe app of DP Lab (feature `gui`): a thin UI over a [`Session`], in the shape of
//! eframe's template: [`DpLabApp`] holds the state and implements [`eframe::App`]; the frame's
//! logic and its panels live apart.
//!
//! - [`frame`]: one frame. The logic first (the wall time since the last frame, `stable_dt`,
//!   becomes whole fixed steps at the session's speed, [`Session::advance`]; the keyboard
//!   shortcuts; the share work; the layout), then the panels' UI. It repaints continuously only
//!   while running.
//! - [`toolbar`]: the toolbar (run, speed, scenario, share), the status lines and the help line.
//! - [`recovery`]: a panic inside a frame becomes a banner with a restart.
//! - [`notices`]: the one channel of messages for the user.
//! - [`controls`]: the control panel; widgets emit changes to the core and show its refusals.
//! - [`plots`]: the stacked time plots on one time axis, decimated by [`decimate`].
//! - [`vessel_view`]: the top-down map (painted by [`map_paint`]) and the readouts.
//! - [`response_view`]: the frequency response G(jω) from the wave to the thrust and the measured
//!   spectra, in a resizable panel below the time plots (View ▸ Frequency response).
//! - [`state`]: the persisted UI state (no physics) and the validated restore of the scenario.
//! - [`thrusters_view`]: the thruster panel (bars, wear and energy counters, ideal/limited).
//! - `platform`: what a frame does differently in the page and in the window (one file each).
//! - [`share`]: share links, exports and imports; [`layout`]: the tablet layouts, and
//!   [`layout_report`] what the last frame laid out.
//!
//! Views implement [`View`]; the right-hand column is a list of them, so that a new one (a Bode plot
//! of the corrector F(jω), thruster meters) is one more entry in [`DpLabApp::side_views`].
//!
//! The speed lives in the session alone ([`Session::speed`], [`Session::run_speed`]): the toolbar
//! reads and sets it there, the browser API too, and the saved state takes it from there.
//!
//! The session is shared ([`SharedSession`]) with the browser API `window.dpLab` on the web; the
//! app borrows it only inside a frame.

pub mod author;
pub mod capability_view;
pub mod compare_view;
pub mod contrast;
pub mod controls;
pub mod decimate;
pub mod experiments;
pub mod fonts;
pub mod frame;
pub mod frame_stats;
pub mod guide;
pub mod layout;
pub mod layout_report;
pub mod lesson_strip;
pub mod map_paint;
pub mod notices;
pub mod pending;
#[cfg_attr(not(target_arch = "wasm32"), path = "platform/native.rs")]
#[cfg_attr(target_arch = "wasm32", path = "platform/web.rs")]
mod platform;
pub mod plot_axis;
pub mod plots;
pub mod readouts_view;
pub mod recovery;
pub mod response_view;
pub mod share;
pub mod state;
pub mod text_report;
pub mod thrust_colours;
pub mod thrusters_view;
pub mod toasts;
pub mod toolbar;
pub mod vessel_view;

use std::cell::RefCell;
use std::rc::Rc;

use egui::Ui;

use crate::session::Session;
pub use crate::session::SharedSession;
pub use controls::EditGate;
pub use notices::{NoticeKind, Notices};
pub use recovery::arm_test_panic;
pub use state::{TimeWindow, UiState};

/// The longest wall time a frame may be worth \[s\]: after a stall (a hidden window, a debugger)
/// the simulation resumes instead of jumping ahead. A whole second, so that a machine drawing
/// one frame a second (software WebGL on a busy laptop) still runs 1× in real time; 0.5 s made
/// it fall behind (13.3 simulated s in 18 s, measured in the page).
pub const MAX_WALL_DT_S: f64 = 1.0;

/// What every part of a frame works on (the views, the controls, the toolbar and its toasts, the
/// share work): built once for the frame's logic and once for its panels.
pub struct Lab<'a> {
    /// The running session (read it, or send changes to its simulation).
    pub session: &'a mut Session,
    /// The persisted UI state.
    pub ui: &'a mut UiState,
    /// The way edits reach the core: a lesson's locks, the refused edits by control.
    pub edits: &'a mut EditGate,
    /// The messages for the user.
    pub notices: &'a mut Notices,
}

/// A part of the window that shows (and possibly edits) the session.
pub trait View {
    /// The title shown above it.
    fn title(&self) -> &'static str;
    /// Its tab in the compact layouts' drawer: the title up to a colon or a parenthesis, so that
    /// a phone's tabs take two rows, not three (the full title is the tab's hover text).
    fn tab_title(&self) -> &'static str {
        layout::short_title(self.title())
    }
    /// Draws it for one frame.
    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>);
    /// Its work of a frame whether it is shown or not (a closed header, another tab of the
    /// drawer, the side column hidden): called for every side view before the panels.
    fn every_frame(&mut self, _ctx: &egui::Context, _lab: &mut Lab<'_>) {}
}

/// The DP Lab app.
pub struct DpLabApp {
    session: SharedSession,
    ui_state: UiState,
    edits: EditGate,
    notices: Notices,
    plots: plots::PlotsView,
    response: response_view::ResponseView,
    /// The right-hand column, top to bottom.
    pub side_views: Vec<Box<dyn View>>,
    /// An internal error (a panic) stopped a frame: what it said. The app then shows only a
    /// banner with a restart.
    fault: Option<String>,
    /// Frame times: natively on request, in the page always (`dpLab.frameStats()`).
    stats: Option<frame_stats::FrameStats>,
    /// Share link, exports and imports.
    share: share::Share,
    /// The layout of the last frame, and the drawer's tab in the compact ones.
    layout: Option<layout::Layout>,
    drawer_tab: usize,
    /// What Reset all replaced, while "Undo reset" is offered.
    undo_reset: Option<toasts::UndoReset>,
    /// The zoom factor last set on egui's context (the session's presentation zoom).
    applied_zoom: f32,
    /// The frames are drawn at a PNG export's zoom (its picture is drawn, not the panels).
    picture_zoom: bool,
    /// The lesson being run, if any.
    lesson: Option<lesson_strip::LessonStrip>,
    /// Every answer given to a lesson's question, as the CSV kept in the app's storage.
    answers_csv: String,
    /// "New lesson from here".
    author: author::Author,
}

impl DpLabApp {
    /// The app, restoring the saved UI state, speed and scenario (validated; `paper1` if it does
    /// not validate or nothing was saved).
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let (ui, scenario) = match cc.storage {
            Some(s) => (state::load(s, state::UI_STATE_KEY), state::load_scenario(s)),
            None => (None, None),
        };
        let (ui_state, session, notice) = state::restore(ui, scenario);
        fonts::install(&cc.egui_ctx);
        contrast::install(&cc.egui_ctx);
        let mut app = Self::build(Rc::new(RefCell::new(session)), ui_state);
        if let Some(notice) = notice {
            app.notices.post(NoticeKind::Startup, notice, true);
        }
        if let Some(s) = cc.storage {
            app.answers_csv = s.get_string(lesson_strip::ANSWERS_KEY).unwrap_or_default();
        }
        // The teacher's workflow: a link in the page's address beats the saved settings.
        if let Some(link) = share::start_link() {
            app.open_link(&link);
        }
        if let Some(link) = share::start_lesson_link() {
            app.open_lesson_link(&link);
        }
        app
    }

    /// The app over an existing session (tests, embedding), keeping its speed; nothing is
    /// restored.
    pub fn from_session(cc: &eframe::CreationContext<'_>, session: SharedSession) -> Self {
        fonts::install(&cc.egui_ctx);
        contrast::install(&cc.egui_ctx);
        Self::build(session, UiState::default())
    }

    fn build(session: SharedSession, ui_state: UiState) -> Self {
        // What a restart after an internal error starts from, until a frame has ended.
        if let Ok(s) = session.try_borrow() {
            crate::frame_report::frame_mark::remember(&s);
        }
        Self {
            fault: None,
            session,
            ui_state,
            edits: EditGate::default(),
            notices: Notices::default(),
            plots: plots::PlotsView::default(),
            response: response_view::ResponseView::default(),
            side_views: vec![
                Box::new(vessel_view::VesselView::default()),
                Box::new(vessel_view::ReadoutsView),
                Box::new(compare_view::CompareView::default()),
                Box::new(thrusters_view::ThrustersView::default()),
                Box::new(capability_view::CapabilityView::default()),
                Box::new(experiments::TryThisView),
            ],
            stats: platform::FRAME_STATS_ALWAYS.then(frame_stats::FrameStats::default),
            share: share::Share::default(),
            layout: None,
            drawer_tab: 0,
            undo_reset: None,
            applied_zoom: 1.0,
            picture_zoom: false,
            lesson: None,
            answers_csv: String::new(),
            author: author::Author::default(),
        }
    }

    /// Opens a share link ([`Session::open_link`]): its scenario, time and speed, or its preset
    /// with a notice naming the bad key. Returns the notice (empty for a good link).
    pub fn open_link(&mut self, text: &str) -> String {
        let Ok(mut s) = self.session.try_borrow_mut() else {
            return "the session is busy".into();
        };
        let notice = s.open_link(text);
        self.edits.clear();
        self.notices.follow(&s);
        notice
    }

    /// Starts a lesson as its buttons and imports do: the session as it is now is kept for
    /// "Leave the lesson", step 1 is set up paused. On error nothing changes.
    pub fn start_lesson(&mut self, lesson: crate::lesson::Lesson) -> Result<(), String> {
        let session = self.session.clone();
        let Ok(mut s) = session.try_borrow_mut() else {
            return Err("the session is busy".into());
        };
        self.begin_lesson(lesson, &mut s);
        if self.lesson.is_some() { Ok(()) } else { Err("the lesson was not started".into()) }
    }

    /// Opens a lesson link (`#lesson=…`, [`crate::lesson::pack`]): its lesson started, or a
    /// notice saying why not (a damaged link, an invalid lesson with its line).
    pub fn open_lesson_link(&mut self, link: &str) {
        let read = crate::lesson::pack::text_of_link(link)
            .unwrap_or_else(|| Err("not a lesson link".into()))
            .and_then(|text| crate::lesson::Lesson::parse(&text).map_err(|e| e.to_string()));
        match read {
            Ok(lesson) => {
                if let Err(e) = self.start_lesson(lesson) {
                    self.notices.post(
                        NoticeKind::Startup,
                        format!("The lesson link was not opened: {e}"),
                        true,
                    );
                }
            }
            Err(e) => {
                self.notices.post(NoticeKind::Startup, format!("The lesson link was not opened: {e}"), true)
            }
        }
    }

    /// The authoring window's state ("New lesson from here").
    pub fn author_mut(&mut self) -> &mut author::Author {
        &mut self.author
    }

    /// The running lesson, if any.
    pub fn lesson(&self) -> Option<&lesson_strip::LessonStrip> {
        self.lesson.as_ref()
    }

    /// The running lesson, to answer or step it as its strip does (tests).
    pub fn lesson_mut(&mut self) -> Option<&mut lesson_strip::LessonStrip> {
        self.lesson.as_mut()
    }

    /// Opens a guided experiment as its buttons do ([`guide::open`]): its link, paused, its guide
    /// shown. Returns the link's notice (empty when it opened).
    pub fn open_experiment(&mut self, e: &'static crate::experiments::Experiment) -> String {
        let Ok(mut s) = self.session.try_borrow_mut() else {
            return "the session is busy".into();
        };
        guide::open(&mut s, &mut self.edits, &mut self.ui_state, e)
    }

    /// Exports as the Share menu does (the plotted window starts at `window_from`, `None` for the
    /// whole history); the outcome is the export notice.
    pub fn export(&mut self, ctx: &egui::Context, kind: share::ExportKind, window_from: Option<f64>) {
        match self.session.try_borrow() {
            Ok(s) => self.share.export(ctx, &s, &mut self.notices, kind, window_from),
            Err(_) => self.notices.post(NoticeKind::Export, "Export failed: the session is busy", true),
        }
    }

    /// Share link, exports and imports.
    pub fn share(&self) -> &share::Share {
        &self.share
    }

    /// Share link, exports and imports, to drive them (tests).
    pub fn share_mut(&mut self) -> &mut share::Share {
        &mut self.share
    }

    /// The messages shown to the user.
    pub fn notices(&self) -> &Notices {
        &self.notices
    }

    /// The shared session.
    pub fn session(&self) -> &SharedSession {
        &self.session
    }

    /// The UI state.
    pub fn ui_state(&self) -> &UiState {
        &self.ui_state
    }

    /// The UI state, to change it.
    pub fn ui_state_mut(&mut self) -> &mut UiState {
        &mut self.ui_state
    }

    /// The time plots (what they drew last).
    pub fn plots_view(&self) -> &plots::PlotsView {
        &self.plots
    }

    /// The frequency-response view (what it drew last).
    pub fn response_view(&self) -> &response_view::ResponseView {
        &self.response
    }

    /// The edit gate: the refused edits and a lesson's locks.
    pub fn edits(&self) -> &EditGate {
        &self.edits
    }

    /// Prints frame-time statistics to stderr every 2 s of wall time and when the history becomes
    /// full (native; `DP_LAB_FRAME_STATS=1`; the format is in [`frame_stats`]; the page keeps
    /// them always).
    pub fn enable_frame_stats(&mut self) {
        self.stats = Some(frame_stats::FrameStats::default());
    }
}

impl eframe::App for DpLabApp {
    /// The panels' colour: the panels are drawn without a fill of their own (`layout::unfilled`).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        platform::frame_begins(ui.ctx());
        if self.fault.is_some() {
            self.fault_ui(ui);
            return;
        }
        self.guarded_frame(ui, frame);
        platform::frame_ended();
    }

    /// Every 5 s instead of eframe's 30 s: on the web eframe 0.37 saves only on this timer (not
    /// when the tab closes), so a teacher's last half minute of settings was lost; a save is one
    /// scenario and the UI state as JSON text, a few kilobytes.
    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(5)
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if let Ok(s) = self.session.try_borrow() {
            state::store(storage, state::UI_STATE_KEY, &state::SavedUi::of(&self.ui_state, &s));
            state::store_scenario(storage, s.sim().config());
            storage.set_string(lesson_strip::ANSWERS_KEY, self.answers_csv.clone());
        }
    }
}
