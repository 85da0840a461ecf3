//! The toolbar (run, step, restart, speed, scenario, reset all, share), the status lines under it
//! (a divergence, the notices), the help line at the bottom and the keyboard shortcuts.
//!
//! The speed is the session's ([`Session::speed`]); the toolbar only reads and sets it there.

use egui::{Key, Modifiers, RichText, Ui};

use super::layout_report::{report, xywh};
use super::notices::Notices;
use super::share::Share;
use super::{Edits, UiState, controls, state};
use crate::session::{MAX_STEPS_PER_FRAME, SPEEDS, Session};
use crate::sim::ConfigError;
use crate::sim::scenario::{PRESETS, PresetInfo};

/// What the toolbar works on.
pub struct Bar<'a> {
    /// The running session.
    pub session: &'a mut Session,
    /// The persisted UI state (the View menu, reset all).
    pub ui_state: &'a mut UiState,
    /// Edits the core refused (a preset or reset all forgets them).
    pub edits: &'a mut Edits,
    /// The messages for the user.
    pub notices: &'a mut Notices,
    /// Share link, exports and imports.
    pub share: &'a mut Share,
}

/// The toolbar.
pub fn toolbar_ui(ui: &mut Ui, bar: &mut Bar<'_>) {
    ui.horizontal_wrapped(|ui| {
        ui.heading(RichText::new("DP Lab").strong())
            .on_hover_text("Dynamic positioning under sea waves — Vedyakova (2020).");
        view_menu_ui(ui, bar.ui_state);
        ui.separator();
        let diverged = bar.session.sim().error().is_some();
        run_buttons_ui(ui, bar.session, diverged);
        ui.separator();
        speed_ui(ui, bar.session, diverged);
        ui.separator();
        time_ui(ui, bar.session, diverged);
        ui.separator();
        scenario_ui(ui, bar);
        ui.separator();
        let from = window_from(bar.session, bar.ui_state);
        bar.share.toolbar_ui(ui, bar.session, bar.notices, from);
    });
}

fn view_menu_ui(ui: &mut Ui, ui_state: &mut UiState) {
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
}

/// Run/Pause, Step, Restart.
fn run_buttons_ui(ui: &mut Ui, session: &mut Session, diverged: bool) {
    let (text, name, tip) = if session.running() {
        ("‖ Pause", "Pause", "Pause the simulation (space).")
    } else {
        ("▶ Run", "Run", "Run the simulation at the chosen speed (space).")
    };
    let run = ui
        .add_enabled(!diverged, egui::Button::new(text).min_size(egui::vec2(72.0, 0.0)))
        .on_hover_text(tip)
        .accessible_name(name);
    report(|r| r.run_button = xywh(run.rect));
    if run.clicked() {
        session.toggle_run();
    }
    if ui
        .add_enabled(!diverged, egui::Button::new("▶| Step"))
        .on_hover_text("Pause and advance by one step dt (s).")
        .accessible_name("Step")
        .clicked()
    {
        single_step(session);
    }
    if ui
        .button("↺ Restart")
        .on_hover_text("Restart the current scenario at t = 0 (r).")
        .accessible_name("Restart")
        .clicked()
    {
        session.reset();
    }
}

/// The speed selector: one label per speed of [`SPEEDS`].
fn speed_ui(ui: &mut Ui, session: &mut Session, diverged: bool) {
    ui.label("Speed:").on_hover_text("Simulated seconds per wall-clock second, whatever the frame rate.");
    for &speed in &SPEEDS {
        let (label, tip) = match speed {
            0.0 => ("paused".to_string(), "Paused.".to_string()),
            s if s.is_infinite() => (
                "max".to_string(),
                format!("As fast as the frame budget allows ({MAX_STEPS_PER_FRAME} steps a frame)."),
            ),
            s => (format!("{s}×"), format!("{s} simulated seconds per second.")),
        };
        let selected = session.speed() == speed;
        if ui
            .selectable_label(selected, &label)
            .on_hover_text(tip)
            .accessible_name(format!("speed {label}"))
            .clicked()
            && !diverged
        {
            // Speeds of `SPEEDS` are valid by construction.
            let _ = session.set_speed(speed);
        }
    }
}

/// The simulated time, and a paused run says so where a class can see it.
fn time_ui(ui: &mut Ui, session: &Session, diverged: bool) {
    ui.label(RichText::new(format!("t = {:.1} s", session.sim().time())).monospace())
        .on_hover_text("Simulated time.");
    if !session.running() && !diverged {
        ui.label(
            RichText::new("‖ PAUSED")
                .strong()
                .color(egui::Color32::BLACK)
                .background_color(egui::Color32::from_rgb(0xff, 0xd0, 0x40)),
        )
        .on_hover_text("The simulation is paused: press Run (space) to go on.");
    }
}

/// The presets, and reset all.
fn scenario_ui(ui: &mut Ui, bar: &mut Bar<'_>) {
    ui.label("Scenario:");
    for &PresetInfo { name, description: tip, .. } in PRESETS {
        let current = bar.session.sim().config().name == name;
        if ui.selectable_label(current, name).on_hover_text(format!("{tip} Loads it and restarts.")).clicked()
        {
            match bar.session.load_preset(name) {
                Ok(()) => bar.edits.clear(),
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
        && let Err(e) = reset_to_defaults(bar)
    {
        log::error!("cannot reset to defaults: {e}");
    }
}

/// Reset all (PhET's reset-all): `paper1`, 1×, default UI state, no refused edits, no notice.
/// The saved state follows at the next save, and on the web the address bar at the next frame.
fn reset_to_defaults(bar: &mut Bar<'_>) -> Result<(), ConfigError> {
    bar.session.load_preset(state::DEFAULT_PRESET)?;
    *bar.ui_state = UiState::default();
    bar.edits.clear();
    bar.session.set_notice("");
    bar.notices.clear();
    bar.session.set_speed(1.0)
}

/// Pauses and advances by one step.
fn single_step(session: &mut Session) {
    let _ = session.set_speed(0.0);
    session.steps(1);
}

/// The start of the plots' time window (`None`: the whole history), for the CSV export.
pub fn window_from(session: &Session, ui_state: &UiState) -> Option<f64> {
    ui_state.window.seconds()?;
    let h = session.sim().history();
    let first = h.get(0).map_or(0.0, |s| s.t);
    Some(ui_state.window.x_range(first, session.sim().time()).0)
}

/// Keyboard shortcuts: space pause/run, s single step, r restart, c cycle the corrector mode. They
/// are left to a text field that has the focus, and consumed so that a focused button does not
/// also take the space as a click.
pub fn shortcuts_ui(ui: &Ui, session: &mut Session) {
    if ui.ctx().text_edit_focused() {
        return;
    }
    let [space, step, restart, cycle] =
        ui.input_mut(|i| [Key::Space, Key::S, Key::R, Key::C].map(|k| i.consume_key(Modifiers::NONE, k)));
    if space {
        session.toggle_run();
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

/// Under the toolbar: a divergence with its restart, then the notices.
pub fn status_ui(ui: &mut Ui, session: &mut Session, notices: &mut Notices) {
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
    notices.follow(session);
    notices.ui(ui, session);
}

/// The help line at the bottom, and how many edits were refused.
pub fn help_ui(ui: &mut Ui, edits: &Edits) {
    ui.horizontal_wrapped(|ui| {
        ui.label(
            RichText::new(
                "Keys: space pause/run · s step · r restart · c next corrector mode.   Hover any control for \
                 what it does in the paper's terms.",
            )
            .small()
            .weak(),
        );
        if !edits.is_empty() {
            ui.label(
                RichText::new(format!("{} edit(s) refused, see the red messages", edits.len()))
                    .small()
                    .color(controls::ERROR_RED),
            );
        }
    });
}
