//! The egui/eframe app of DP Lab (feature `gui`): a thin UI over a [`Session`].
//!
//! - [`DpLabApp`] ([`mod.rs`](self)): the frame loop. Each frame turns the wall time since the last
//!   one (`stable_dt`) into whole fixed steps at the chosen speed ([`Session::advance`]), handles
//!   the keyboard shortcuts and lays out the panels. It repaints continuously only while running.
//! - [`controls`]: the control panel; widgets emit changes to the core and show its refusals.
//! - [`plots`]: the stacked time plots on one time axis, decimated by [`decimate`].
//! - [`vessel_view`]: the top-down map and the readouts.
//! - [`response_view`]: the frequency response G(jω) from the wave to the thrust and the measured
//!   spectra, in a resizable panel below the time plots (View ▸ Frequency response).
//! - [`state`]: the persisted UI state (no physics) and the validated restore of the scenario.
//! - [`thrusters_view`]: the thruster panel (bars, wear and energy counters, ideal/limited).
//!
//! Views implement [`View`]; the right-hand column is a list of them, so that a new one (a Bode plot
//! of the corrector F(jω), thruster meters) is one more entry in [`DpLabApp::side_views`].
//!
//! The session is shared (`Rc<RefCell<_>>`) with the browser API `window.dpLab` on the web; the app
//! borrows it only inside a frame.

pub mod controls;
pub mod decimate;
pub mod experiments;
pub mod fonts;
#[cfg(not(target_arch = "wasm32"))]
pub mod frame_stats;
pub mod layout;
pub mod plots;
pub mod response_view;
pub mod share;
pub mod state;
pub mod thrusters_view;
pub mod vessel_view;

use std::cell::RefCell;
use std::rc::Rc;

use egui::{Key, Modifiers, RichText, Ui};

use crate::session::{MAX_STEPS_PER_FRAME, SPEEDS, Session};
use crate::sim::{ConfigError, ScenarioConfig};
pub use controls::Edits;
pub use state::{TimeWindow, UiState};

/// A session shared by the app and (on the web) the browser API; the same type as
/// `web_api::SharedSession`.
pub type SharedSession = Rc<RefCell<Session>>;

/// The longest wall time a frame may be worth \[s\]: after a stall (a hidden window, a debugger)
/// the simulation resumes instead of jumping ahead.
pub const MAX_WALL_DT_S: f64 = 0.5;

/// What a view gets to work with for one frame.
pub struct Lab<'a> {
    /// The running session (read it, or send changes to its simulation).
    pub session: &'a mut Session,
    /// The persisted UI state.
    pub ui: &'a mut UiState,
    /// Edits the core refused, by control.
    pub edits: &'a mut Edits,
}

/// A part of the window that shows (and possibly edits) the session.
pub trait View {
    /// The title shown above it.
    fn title(&self) -> &'static str;
    /// Draws it for one frame.
    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>);
}

/// The DP Lab app.
pub struct DpLabApp {
    session: SharedSession,
    ui_state: UiState,
    edits: Edits,
    plots: plots::PlotsView,
    response: response_view::ResponseView,
    /// The right-hand column, top to bottom.
    pub side_views: Vec<Box<dyn View>>,
    notice: Option<String>,
    /// An internal error (a panic) stopped a frame: what it said. The app then shows only a
    /// banner with a restart.
    fault: Option<String>,
    /// The configuration of the last frame that ended well: what a restart after an internal error
    /// starts from.
    last_valid: ScenarioConfig,
    #[cfg(not(target_arch = "wasm32"))]
    stats: Option<frame_stats::FrameStats>,
    /// Share link, exports and imports (issue 11).
    share: share::Share,
    /// The layout of the last frame, and the drawer's tab in the compact ones (issue 11).
    layout: Option<layout::Layout>,
    drawer_tab: usize,
}

thread_local! {
    /// Test hook: make the next frame panic while it holds the session.
    static PANIC_NEXT_FRAME: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Makes the next frame of the app panic on purpose while it holds the session (tests of the
/// recovery path only).
#[doc(hidden)]
pub fn arm_test_panic() {
    PANIC_NEXT_FRAME.with(|p| p.set(true));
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
    /// The app, restoring the saved UI state and scenario (validated; `paper1` if it does not
    /// validate or nothing was saved).
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let (ui, scenario) = match cc.storage {
            Some(s) => (state::load(s, state::UI_STATE_KEY), state::load_scenario(s)),
            None => (None, None),
        };
        let (ui_state, session, notice) = state::restore(ui, scenario);
        fonts::install(&cc.egui_ctx);
        let mut app = Self::build(Rc::new(RefCell::new(session)), ui_state);
        app.apply_speed();
        app.notice = notice;
        // The teacher's workflow (issue 11): a link in the page's address beats the saved settings.
        if let Some(link) = share::start_link() {
            app.open_link(&link);
        }
        app
    }

    /// The app over an existing session (tests, embedding), keeping its speed; nothing is
    /// restored.
    pub fn from_session(cc: &eframe::CreationContext<'_>, session: SharedSession) -> Self {
        fonts::install(&cc.egui_ctx);
        let mut ui_state = UiState::default();
        if let Ok(s) = session.try_borrow() {
            ui_state.sync_from(&s);
        }
        Self::build(session, ui_state)
    }

    fn build(session: SharedSession, ui_state: UiState) -> Self {
        let last_valid = session
            .try_borrow()
            .map(|s| s.sim().config().clone())
            .unwrap_or_else(|_| ScenarioConfig::paper1());
        Self {
            fault: None,
            last_valid,
            session,
            ui_state,
            edits: Edits::default(),
            plots: plots::PlotsView::default(),
            response: response_view::ResponseView::default(),
            side_views: vec![
                Box::new(vessel_view::VesselView::default()),
                Box::new(vessel_view::ReadoutsView),
                Box::new(thrusters_view::ThrustersView::default()),
                Box::new(experiments::TryThisView::default()),
            ],
            notice: None,
            #[cfg(not(target_arch = "wasm32"))]
            stats: None,
            share: share::Share::default(),
            layout: None,
            drawer_tab: 0,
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
        self.ui_state.sync_from(&s);
        notice
    }

    /// Share link, exports and imports.
    pub fn share(&self) -> &share::Share {
        &self.share
    }

    /// Share link, exports and imports, to drive them (tests).
    pub fn share_mut(&mut self) -> &mut share::Share {
        &mut self.share
    }

    /// The shared session.
    pub fn session(&self) -> &SharedSession {
        &self.session
    }

    /// The UI state.
    pub fn ui_state(&self) -> &UiState {
        &self.ui_state
    }

    /// The UI state, to change it (the session's speed follows at the next [`Self::apply_speed`]).
    pub fn ui_state_mut(&mut self) -> &mut UiState {
        &mut self.ui_state
    }

    /// The frequency-response view (what it drew last).
    pub fn response_view(&self) -> &response_view::ResponseView {
        &self.response
    }

    /// Edits the core refused.
    pub fn edits(&self) -> &Edits {
        &self.edits
    }

    /// Sets the session's speed from the UI state (paused or the running speed).
    pub fn apply_speed(&mut self) {
        let speed = if self.ui_state.paused { 0.0 } else { self.ui_state.run_speed() };
        if let Ok(mut s) = self.session.try_borrow_mut() {
            // Speeds of `SPEEDS` are valid by construction.
            let _ = s.set_speed(speed);
        }
    }

    /// Prints frame-time statistics to stderr every 2 s of wall time and when the history becomes
    /// full (native; `DP_LAB_FRAME_STATS=1`; the format is in [`frame_stats`]).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn enable_frame_stats(&mut self) {
        self.stats = Some(frame_stats::FrameStats::default());
    }
}

/// `performance.mark("dp-lab-first-frame")` once per page, at the end of the first frame's `ui()`
/// (eframe paints it right after, in the same animation frame): `web/e2e.mjs` reads its time since
/// navigation as `first_frame_s`.
#[cfg(target_arch = "wasm32")]
fn mark_first_frame() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if let Some(p) = web_sys::window().and_then(|w| w.performance()) {
            let _ = p.mark("dp-lab-first-frame");
        }
    });
}

/// Reset all (PhET's reset-all): `paper1`, 1×, default UI state, no refused edits, no notice.
/// The saved state follows at the next save, and on the web the address bar at the next frame.
fn reset_to_defaults(
    session: &mut Session,
    ui_state: &mut UiState,
    edits: &mut Edits,
) -> Result<(), ConfigError> {
    session.load_preset(state::DEFAULT_PRESET)?;
    *ui_state = UiState::default();
    edits.clear();
    session.set_notice("");
    session.set_speed(ui_state.run_speed())
}

/// Keyboard shortcuts: space pause/run, s single step, r restart, c cycle the corrector mode. They
/// are left to a text field that has the focus, and consumed so that a focused button does not
/// also take the space as a click.
fn shortcuts_ui(ui: &Ui, session: &mut Session, ui_state: &mut UiState) {
    if ui.ctx().text_edit_focused() {
        return;
    }
    let [space, step, restart, cycle] =
        ui.input_mut(|i| [Key::Space, Key::S, Key::R, Key::C].map(|k| i.consume_key(Modifiers::NONE, k)));
    if space {
        toggle_run(session, ui_state);
    }
    if step {
        single_step(session);
    }
    if restart {
        session.reset();
    }
    if cycle {
        let next = session.mode().next();
        if let Err(e) = session.sim_mut().set_mode(next) {
            log::warn!("cannot switch the corrector to {}: {e}", next.name());
        }
    }
}

fn toggle_run(session: &mut Session, ui_state: &UiState) {
    let speed = if session.speed() > 0.0 { 0.0 } else { ui_state.run_speed() };
    let _ = session.set_speed(speed);
}

fn single_step(session: &mut Session) {
    let _ = session.set_speed(0.0);
    session.steps(1);
}

fn toolbar_ui(
    ui: &mut Ui,
    session: &mut Session,
    ui_state: &mut UiState,
    edits: &mut Edits,
    share: &mut share::Share,
) {
    ui.horizontal_wrapped(|ui| {
        ui.heading(RichText::new("DP Lab").strong())
            .on_hover_text("Dynamic positioning under sea waves — Vedyakova (2020).");
        ui.menu_button("View", |ui| {
            let p = &mut ui_state.panels;
            ui.checkbox(&mut p.controls, "Control panel");
            ui.checkbox(&mut p.side, "Vessel map and readouts");
            ui.checkbox(&mut p.markers, "Event markers on the plots");
            ui.checkbox(&mut p.frequency_plot, "Frequency plot");
            ui.checkbox(&mut p.response, "Frequency response");
        })
        .response
        .on_hover_text("Show or hide parts of the window.");
        ui.separator();
        let running = session.running();
        let diverged = session.sim().error().is_some();
        let (text, name, tip) = if running {
            ("‖ Pause", "Pause", "Pause the simulation (space).")
        } else {
            ("▶ Run", "Run", "Run the simulation at the chosen speed (space).")
        };
        let run = ui
            .add_enabled(!diverged, egui::Button::new(text).min_size(egui::vec2(72.0, 0.0)))
            .on_hover_text(tip)
            .accessible_name(name);
        layout::report(|r| r.run_button = layout::xywh(run.rect));
        if run.clicked() {
            toggle_run(session, ui_state);
        }
        if ui
            .add_enabled(!diverged, egui::Button::new("▶| Step"))
            .on_hover_text("Pause and advance by one step dt (s).")
            .accessible_name("Step")
            .clicked()
        {
            single_step(session);
        }
        if ui.button("↺ Restart").on_hover_text("Restart the current scenario at t = 0 (r).").accessible_name("Restart").clicked()
        {
            session.reset();
        }
        ui.separator();
        ui.label("Speed:").on_hover_text("Simulated seconds per wall-clock second, whatever the frame rate.");
        for (i, &speed) in SPEEDS.iter().enumerate() {
            let label = match speed {
                0.0 => "paused".to_string(),
                s if s.is_infinite() => "max".to_string(),
                s => format!("{s}×"),
            };
            let selected = session.speed() == speed;
            let tip = match speed {
                0.0 => "Paused.".to_string(),
                s if s.is_infinite() => {
                    format!("As fast as the frame budget allows ({MAX_STEPS_PER_FRAME} steps a frame).")
                }
                s => format!("{s} simulated seconds per second."),
            };
            if ui
                .selectable_label(selected, &label)
                .on_hover_text(tip)
                .accessible_name(format!("speed {label}"))
                .clicked()
                && !diverged
            {
                if speed > 0.0 {
                    ui_state.speed_index = i;
                }
                let _ = session.set_speed(speed);
            }
        }
        ui.separator();
        ui.label(RichText::new(format!("t = {:.1} s", session.sim().time())).monospace())
            .on_hover_text("Simulated time.");
        // Issue 11: a paused run says so where a class can see it.
        if !running && !diverged {
            ui.label(
                RichText::new("‖ PAUSED")
                    .strong()
                    .color(egui::Color32::BLACK)
                    .background_color(egui::Color32::from_rgb(0xff, 0xd0, 0x40)),
            )
            .on_hover_text("The simulation is paused: press Run (space) to go on.");
        }
        ui.separator();
        ui.label("Scenario:");
        for (name, tip) in [
            ("paper1", "The paper's first experiment: ω = 0.455 rad/s, no noise, astatic → dynamical at 200 s, new set-point at 500 s."),
            ("paper2", "The paper's second experiment: ω = 0.455 → 0.3 rad/s at 300 s (phase jump), 20 % noise, sway force 5·10⁶ N."),
            ("jonswap", "paper1 in an irregular JONSWAP sea peaking at 0.455 rad/s (γ = 3.3, 100 components): a notch removes one frequency, not a band."),
        ] {
            let current = session.sim().config().name == name;
            if ui.selectable_label(current, name).on_hover_text(format!("{tip} Loads it and restarts.")).clicked() {
                match session.load_preset(name) {
                    Ok(()) => edits.clear(),
                    Err(e) => log::error!("cannot load {name}: {e}"),
                }
            }
        }
        if ui
            .button("↺ Reset all")
            .on_hover_text(
                "Back to paper1 at 1×, with the default plot window and panels; forgets every edit, refused edits \
                 and the saved settings.",
            )
            .accessible_name("Reset all")
            .clicked()
            && let Err(e) = reset_to_defaults(session, ui_state, edits)
        {
            log::error!("cannot reset to defaults: {e}");
        }
        // Issue 11: share link, exports and imports.
        ui.separator();
        let from = window_from(session, ui_state);
        share.toolbar_ui(ui, session, from);
    });
}

/// The start of the plots' time window (`None`: the whole history), for the CSV export.
fn window_from(session: &Session, ui_state: &UiState) -> Option<f64> {
    ui_state.window.seconds()?;
    let h = session.sim().history();
    let first = h.get(0).map_or(0.0, |s| s.t);
    Some(ui_state.window.x_range(first, session.sim().time()).0)
}

fn status_ui(ui: &mut Ui, session: &mut Session, notice: &mut Option<String>) {
    let mut reset = false;
    if let Some(e) = session.sim().error() {
        ui.horizontal_wrapped(|ui| {
            ui.label(
                RichText::new(format!("The simulation diverged and was paused: {e}"))
                    .color(controls::ERROR_RED)
                    .strong(),
            );
            reset = ui
                .button("Restart")
                .on_hover_text("Restart the scenario at t = 0 with its current settings.")
                .accessible_name("Restart after divergence")
                .clicked();
        });
    }
    if reset {
        session.reset();
    }
    if let Some(n) = notice.clone() {
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new(n).color(controls::ERROR_RED));
            if ui.small_button("dismiss").clicked() {
                *notice = None;
            }
        });
    }
    // Issue 11: why a share link was not used.
    if !session.notice().is_empty() {
        let n = session.notice().to_string();
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new(fonts::on_screen(&n)).color(controls::ERROR_RED))
                .accessible_name("link notice");
            if ui.small_button("dismiss").accessible_name("dismiss link notice").clicked() {
                session.set_notice("");
            }
        });
    }
}

impl DpLabApp {
    /// The internal error that stopped the app, if any.
    pub fn fault(&self) -> Option<&str> {
        self.fault.as_deref()
    }

    /// After an internal error: a fresh session on the last configuration that a frame ended
    /// with, paused at the chosen speed.
    pub fn restart_after_fault(&mut self) {
        let fresh = Session::new(self.last_valid.clone()).or_else(|_| Session::preset(state::DEFAULT_PRESET));
        match fresh {
            Ok(mut fresh) => {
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
                self.ui_state.paused = true;
                self.edits.clear();
                self.fault = None;
            }
            Err(e) => self.fault = Some(format!("cannot restart: {e}")),
        }
    }

    fn fault_ui(&mut self, ui: &mut Ui) {
        let mut restart = false;
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading(RichText::new("DP Lab stopped on an internal error").color(controls::ERROR_RED));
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

    fn frame_ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        #[cfg(not(target_arch = "wasm32"))]
        let started = self.stats.is_some().then(std::time::Instant::now);

        let shared = Rc::clone(&self.session);
        let Ok(mut session) = shared.try_borrow_mut() else {
            // Someone else holds the session (cannot happen between frames); try again next frame.
            ui.ctx().request_repaint();
            return;
        };
        let session = &mut *session;
        if PANIC_NEXT_FRAME.with(|p| p.replace(false)) {
            panic!("test panic inside a frame (app::arm_test_panic)");
        }
        // DP Lab web (web_api): marks the frame as running; `__test_panic('frame')` panics here.
        #[cfg(target_arch = "wasm32")]
        let _frame = crate::web_api::frame_begin();
        self.ui_state.sync_from(session);
        shortcuts_ui(ui, session, &mut self.ui_state);
        let wall_dt = f64::from(ui.input(|i| i.stable_dt)).min(MAX_WALL_DT_S);
        #[cfg(not(target_arch = "wasm32"))]
        let advance_started = started.map(|_| std::time::Instant::now());
        let steps = session.advance(wall_dt, MAX_STEPS_PER_FRAME);
        #[cfg(not(target_arch = "wasm32"))]
        let advance_s = advance_started.map_or(0.0, |t| t.elapsed().as_secs_f64());

        // Issue 11: dropped files, background reads, screenshots, the address bar.
        let from = window_from(session, &self.ui_state);
        self.share.frame(ui.ctx(), session, &mut self.edits, from);
        self.share.windows_ui(ui.ctx(), session, &mut self.edits);
        egui::Panel::top("toolbar").show(ui, |ui| {
            toolbar_ui(ui, session, &mut self.ui_state, &mut self.edits, &mut self.share);
            status_ui(ui, session, &mut self.notice);
            self.share.message_ui(ui);
        });
        egui::Panel::bottom("help").show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                ui.label(
                    RichText::new(
                        "Keys: space pause/run · s step · r restart · c next corrector mode.   Hover any control for \
                         what it does in the paper's terms.",
                    )
                    .small()
                    .weak(),
                );
                if !self.edits.is_empty() {
                    ui.label(
                        RichText::new(format!("{} edit(s) refused, see the red messages", self.edits.len()))
                            .small()
                            .color(controls::ERROR_RED),
                    );
                }
            });
        });
        // Issue 11: tablets and narrow windows get one drawer with tabs instead of two side panels,
        // and touch-sized targets.
        let window = ui.ctx().content_rect().size();
        let layout = layout::Layout::of(window);
        if self.layout != Some(layout) {
            layout::set_touch_style(ui.ctx(), layout != layout::Layout::Wide);
            self.layout = Some(layout);
        }
        let wide = layout == layout::Layout::Wide;
        layout::report(|r| {
            r.layout = layout.name();
            r.window = window.into();
        });
        if wide && self.ui_state.panels.controls {
            egui::Panel::left("controls").resizable(true).default_size(300.0).min_size(260.0).show(
                ui,
                |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| {
                        controls::controls_ui(ui, session, &mut self.edits);
                    });
                },
            );
        }
        let show_side = self.ui_state.panels.side;
        let mut lab = Lab { session, ui: &mut self.ui_state, edits: &mut self.edits };
        let views = &mut self.side_views;
        if !wide && (show_side || lab.ui.panels.controls) {
            layout::drawer_ui(ui, layout, &mut self.drawer_tab, views, &mut self.response, &mut lab);
        } else if wide && show_side {
            egui::Panel::right("side").resizable(true).default_size(310.0).min_size(260.0).show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    for view in views.iter_mut() {
                        egui::CollapsingHeader::new(view.title()).default_open(true).show(ui, |ui| {
                            view.ui(ui, &mut lab);
                        });
                    }
                });
            });
        }
        // In the compact layouts the frequency response is the drawer's last tab instead.
        if wide && lab.ui.panels.response {
            let response = &mut self.response;
            egui::Panel::bottom("response").resizable(true).default_size(330.0).min_size(200.0).show(
                ui,
                |ui| {
                    response.ui(ui, &mut lab);
                },
            );
        }
        let share = &mut self.share;
        egui::CentralPanel::default().show(ui, |ui| {
            // Issue 11: the PNG export is cut to this rectangle, captioned while it waits.
            share.plots_rect = Some(ui.max_rect());
            layout::report(|r| r.plots = layout::xywh(ui.max_rect()));
            if let Some(caption) = share.png_pending() {
                ui.label(RichText::new(caption).small().strong());
            }
            self.plots.ui(ui, &mut lab);
        });

        if lab.session.running() {
            ui.ctx().request_repaint();
        } else if cfg!(target_arch = "wasm32") {
            // The browser API may change the session between frames; look at it a few times a second.
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(250));
        }

        #[cfg(not(target_arch = "wasm32"))]
        if let (Some(stats), Some(t0)) = (self.stats.as_mut(), started) {
            stats.record(t0.elapsed().as_secs_f64(), advance_s, frame.info().cpu_usage, steps, lab.session);
        }
        let _ = (frame, steps);
        let config = lab.session.sim().config();
        if config != &self.last_valid {
            self.last_valid = config.clone();
        }
        // DP Lab web (web_api): the last valid settings, for a restart after an internal error.
        #[cfg(target_arch = "wasm32")]
        crate::web_api::remember(lab.session);
    }
}

impl eframe::App for DpLabApp {
    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        if self.fault.is_some() {
            self.fault_ui(ui);
            return;
        }
        // Natively a panic unwinds to here (its message is on stderr through the default hook);
        // the app then shows what happened and offers a restart instead of closing. On the web a
        // panic aborts the module: `web_api` handles that case.
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.frame_ui(ui, frame)));
        if let Err(payload) = result {
            let msg = panic_text(payload.as_ref());
            log::error!("internal error: {msg}");
            self.fault = Some(msg);
            ui.ctx().request_repaint();
        }
        #[cfg(target_arch = "wasm32")]
        mark_first_frame();
    }

    /// Every 5 s instead of eframe's 30 s: on the web eframe 0.37 saves only on this timer (not
    /// when the tab closes), so a teacher's last half minute of settings was lost; a save is one
    /// scenario and the UI state as JSON text, a few kilobytes.
    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(5)
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        state::store(storage, state::UI_STATE_KEY, &self.ui_state);
        if let Ok(s) = self.session.try_borrow() {
            state::store_scenario(storage, s.sim().config());
        }
    }
}
