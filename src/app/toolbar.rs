//! The toolbar (run, step, restart, speed, scenario, share), the status line under it (a
//! divergence), the help line at the bottom and the keyboard shortcuts.
//!
//! The toolbar's items keep their places whatever the run does: the paused state is shown inside
//! the run button, the time field has a fixed width, and "edited" has its own fixed-width field,
//! so that a button a teacher aimed at is still there a frame later. Reset all is in the View
//! menu, away from Share and Copy link, and can be undone for [`UNDO_RESET_S`] seconds
//! ([`super::toasts`]).
//!
//! The speed is the session's ([`Session::speed`]); the toolbar only reads and sets it there.

use egui::{Color32, Key, Modifiers, RichText, Ui};

use super::layout_report::{record, xywh};
use super::share::Share;
use super::toasts::{UNDO_RESET_S, UndoReset};
use super::{EditGate, Lab, UiState, controls};
use crate::session::{MAX_STEPS_PER_FRAME, SPEEDS, Session};
use crate::sim::scenario::{PRESETS, PresetInfo};

/// The zoom of the presentation mode: text and controls half as large again.
pub const PRESENTATION_ZOOM: f32 = 1.5;

/// Below this width \[points\] (a phone) the toolbar is one row: run, step, time and a menu
/// with the rest, instead of four wrapped rows that push the plots off the screen.
pub const ONE_ROW_WIDTH: f32 = 760.0;

/// The gap between the toolbar's items \[points\]: half egui's 8, so that every wide window
/// (1100 points and more: 1280 px in presentation mode, at 1.16×) has the whole bar on one row.
const BAR_GAP: f32 = 4.0;

/// The horizontal padding of the toolbar's buttons in the touch layouts \[points\] (the drawer's
/// are 10: with those the bar wrapped to a second row at 1024 points).
const TOUCH_BAR_PAD: f32 = 6.0;

/// The toolbar: on one row in every wide window (a wrapped bar put "jonswap" alone on a second
/// row at 1280 px and pushed the plots down).
pub fn toolbar_ui(ui: &mut Ui, lab: &mut Lab<'_>, share: &mut Share, undo: &mut Option<UndoReset>) {
    if ui.available_width() < ONE_ROW_WIDTH {
        return one_row_ui(ui, lab, share, undo);
    }
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = BAR_GAP;
        // Touch-sized buttons keep their height and take less padding across, so that a landscape
        // tablet (1024 points) has the bar on one row too.
        let pad = &mut ui.spacing_mut().button_padding.x;
        *pad = pad.min(TOUCH_BAR_PAD);
        let gap = |ui: &mut Ui| ui.add(egui::Separator::default().spacing(BAR_GAP));
        ui.heading(RichText::new("DP Lab").strong())
            .on_hover_text("Dynamic positioning under sea waves — Vedyakova (2020).");
        view_menu_ui(ui, lab, share, undo);
        super::guide::menu_ui(ui, lab.session, lab.edits, lab.ui);
        gap(ui);
        let diverged = lab.session.sim().error().is_some();
        run_buttons_ui(ui, lab.session, diverged);
        gap(ui);
        speed_ui(ui, lab.session, diverged);
        gap(ui);
        super::pending::time_ui(ui, lab.session);
        gap(ui);
        scenario_ui(ui, lab);
        gap(ui);
        let from = window_from(lab.session, lab.ui);
        share.toolbar_ui(ui, lab.session, lab.notices, from);
        record(ui.ctx(), |r| r.toolbar = Some(xywh(ui.min_rect())));
    });
}

/// The phone's toolbar: run, step, time, then "≡ More", which opens a panel with the speed, the
/// scenario, the views, the experiments and sharing (a panel of its own, not a pop-up menu: its
/// own menus open inside it).
fn one_row_ui(ui: &mut Ui, lab: &mut Lab<'_>, share: &mut Share, undo: &mut Option<UndoReset>) {
    let id = egui::Id::unique("toolbar_more_open");
    let mut open = ui.data(|d| d.get_temp::<bool>(id)).unwrap_or(false);
    let more = ui
        .horizontal(|ui| {
            let diverged = lab.session.sim().error().is_some();
            run_button_ui(ui, lab.session, diverged);
            ui.label(RichText::new(format!("t = {:.0} s", lab.session.sim().time())).monospace())
                .on_hover_text("Simulated time.");
            let r = ui
                .add(egui::Button::new("≡ More").selected(open))
                .on_hover_text("Speed, scenario, views, experiments and sharing.")
                .accessible_name("More");
            if r.clicked() {
                open = !open;
            }
            r
        })
        .inner;
    if open {
        let diverged = lab.session.sim().error().is_some();
        egui::Area::new(egui::Id::unique("toolbar_more"))
            .fixed_pos(more.rect.left_bottom() + egui::vec2(0.0, 4.0))
            .order(egui::Order::Foreground)
            .fade_in(false)
            .show(ui.ctx(), |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.set_max_width((ui.ctx().content_rect().width() - 16.0).max(200.0));
                    ui.horizontal_wrapped(|ui| step_restart_ui(ui, lab.session, diverged));
                    ui.horizontal_wrapped(|ui| speed_ui(ui, lab.session, diverged));
                    ui.separator();
                    ui.horizontal_wrapped(|ui| scenario_ui(ui, lab));
                    ui.separator();
                    ui.horizontal_wrapped(|ui| {
                        view_menu_ui(ui, lab, share, undo);
                        super::guide::menu_ui(ui, lab.session, lab.edits, lab.ui);
                        let from = window_from(lab.session, lab.ui);
                        share.toolbar_ui(ui, lab.session, lab.notices, from);
                    });
                    if ui.button("Close").accessible_name("Close more").clicked() {
                        open = false;
                    }
                });
            });
    }
    ui.data_mut(|d| d.insert_temp(id, open));
}

fn view_menu_ui(ui: &mut Ui, lab: &mut Lab<'_>, share: &mut Share, undo: &mut Option<UndoReset>) {
    ui.menu_button("View", |ui| {
        let p = &mut lab.ui.panels;
        ui.checkbox(&mut p.controls, "Control panel");
        ui.checkbox(&mut p.side, "Vessel map and readouts");
        ui.checkbox(&mut p.markers, "Event markers on the plots");
        ui.checkbox(&mut p.frequency_plot, "Frequency plot");
        ui.checkbox(&mut p.response, "Frequency response");
        let mut presenting = lab.session.zoom() > 1.0;
        if ui
            .checkbox(&mut presenting, "Presentation mode (text and controls 1.5×)")
            .on_hover_text("Larger text for a projector; a share link carries it (zoom=1.5).")
            .changed()
        {
            // Both factors are in the zoom range.
            let _ = lab.session.set_zoom(if presenting { PRESENTATION_ZOOM } else { 1.0 });
        }
        ui.separator();
        if ui
            .button("↺ Reset all")
            .on_hover_text(format!(
                "Back to paper1 at 1×, with the default plot window and panels; forgets every edit, refused \
                 edits and the saved settings. \"Undo reset\" brings everything back for {UNDO_RESET_S} s."
            ))
            .accessible_name("Reset all")
            .clicked()
        {
            let now = ui.input(|i| i.time);
            if let Err(e) = super::toasts::reset_all(lab, share, undo, now) {
                log::error!("cannot reset to defaults: {e}");
            }
            ui.close();
        }
    })
    .response
    .on_hover_text("Show or hide parts of the window; Reset all.");
}

/// The run button's labels: running, paused, stopped by a divergence. The button is as wide as
/// the widest, so that the buttons after it do not move when the run is paused.
const RUN_LABELS: [&str; 3] = ["‖ Pause", "▶ Run · PAUSED", "▶ Run"];

/// The width of the widest of `texts` in the button font, with a button's padding \[points\].
fn button_w(ui: &Ui, texts: &[&str]) -> f32 {
    let font = egui::TextStyle::Button.resolve(ui.style());
    let w = |t: &str| {
        ui.ctx().fonts_mut(|f| f.layout_no_wrap(t.to_string(), font.clone(), Color32::WHITE).size().x)
    };
    texts.iter().map(|t| w(t)).fold(0.0, f32::max) + 2.0 * ui.spacing().button_padding.x
}

/// Colour of the paused state (the run button's fill), where a class can see it.
const PAUSED_FILL: Color32 = Color32::from_rgb(0xff, 0xd0, 0x40);

/// Run/Pause, Step, Restart.
fn run_buttons_ui(ui: &mut Ui, session: &mut Session, diverged: bool) {
    run_button_ui(ui, session, diverged);
    step_restart_ui(ui, session, diverged);
}

/// Run/Pause: a paused run says so inside the button.
fn run_button_ui(ui: &mut Ui, session: &mut Session, diverged: bool) {
    let paused = !session.running() && !diverged;
    let [pause, paused_run, run] = RUN_LABELS;
    let button = if session.running() {
        egui::Button::new(pause)
    } else if paused {
        egui::Button::new(RichText::new(paused_run).strong().color(Color32::BLACK)).fill(PAUSED_FILL)
    } else {
        egui::Button::new(run)
    };
    let (name, tip) = if session.running() {
        ("Pause", "Pause the simulation (space).")
    } else {
        ("Run", "The simulation is paused: run it at the chosen speed (space).")
    };
    let run = ui
        .add_enabled(!diverged, button.min_size(egui::vec2(button_w(ui, &RUN_LABELS), 0.0)))
        .on_hover_text(tip)
        .accessible_name(name);
    record(ui.ctx(), |r| r.run_button = xywh(run.rect));
    if run.clicked() {
        session.toggle_run();
    }
}

/// Step and Restart.
fn step_restart_ui(ui: &mut Ui, session: &mut Session, diverged: bool) {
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

/// The speed selector: one label per running speed of [`SPEEDS`] (pausing is the run button's),
/// the one Run resumes at selected, paused or not.
fn speed_ui(ui: &mut Ui, session: &mut Session, diverged: bool) {
    for &speed in SPEEDS.iter().filter(|s| **s > 0.0) {
        let (label, tip) = if speed.is_infinite() {
            (
                "max".to_string(),
                format!("Speed: as fast as the frame budget allows ({MAX_STEPS_PER_FRAME} steps a frame)."),
            )
        } else {
            (
                format!("{speed}×"),
                format!("Speed: {speed} simulated seconds per wall-clock second, whatever the frame rate."),
            )
        };
        let selected = session.run_speed() == speed;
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

/// The scenario menu: the running scenario's name, the presets with what each is inside, and
/// whether the running one was edited since it was loaded (in a field of its own width, so that
/// nothing moves when it appears). One button of a fixed width, not a label per preset: three
/// preset names were 190 points of a toolbar that has to fit in 1100, and a menu makes loading
/// one (which restarts the run) a deliberate choice.
fn scenario_ui(ui: &mut Ui, lab: &mut Lab<'_>) {
    let config = lab.session.sim().config();
    let edited = PRESETS.iter().find(|p| p.name == config.name).is_some_and(|p| &(p.build)() != config);
    let name = config.name.clone();
    let font = egui::TextStyle::Button.resolve(ui.style());
    let widest = PRESETS
        .iter()
        .map(|p| {
            ui.ctx()
                .fonts_mut(|f| f.layout_no_wrap(p.name.to_string(), font.clone(), Color32::WHITE).size().x)
        })
        .fold(0.0, f32::max);
    let button = egui::Button::new(egui::RichText::new(&name))
        .min_size(egui::vec2(widest + 2.0 * ui.spacing().button_padding.x, 0.0));
    let (menu, _) = egui::containers::menu::MenuButton::from_button(button).ui(ui, |ui| {
        ui.label(RichText::new("Load a scenario (the run restarts):").small().weak());
        for &PresetInfo { name: preset, description, .. } in PRESETS {
            let r = ui
                .selectable_label(preset == name, preset)
                .on_hover_text(format!("{description} Loads it and restarts."))
                .accessible_name(preset);
            ui.label(RichText::new(description).small().weak());
            if r.clicked() {
                match lab.session.load_preset(preset) {
                    Ok(()) => lab.edits.clear(),
                    Err(e) => log::error!("cannot load {preset}: {e}"),
                }
                ui.close();
            }
        }
    });
    menu.on_hover_text(format!("Scenario: {name}. A menu of the presets; loading one restarts the run."))
        .accessible_name("scenario menu");
    let text = RichText::new(if edited { "edited" } else { "" }).small().italics();
    ui.add_sized([40.0, ui.spacing().interact_size.y], egui::Label::new(text))
        .on_hover_text(
            "The running scenario differs from its preset: the preset's menu item loads it afresh.",
        )
        .accessible_name(if edited { "scenario edited" } else { "scenario as its preset" });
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

/// Under the toolbar: a divergence with its restart (it stops the run, so it may move the panels).
pub fn status_ui(ui: &mut Ui, session: &mut Session) {
    let mut reset = false;
    if let Some(e) = session.sim().error() {
        ui.horizontal_wrapped(|ui| {
            ui.label(
                RichText::new(format!("The simulation diverged and was paused: {e}"))
                    .color(controls::error_red(ui.visuals()))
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
}

/// The help line at the bottom, and how many edits were refused. On a phone the keys alone, in
/// one line (the whole sentence took two lines of a screen that has none to spare).
pub fn help_ui(ui: &mut Ui, edits: &EditGate, layout: super::layout::Layout) {
    let text = if ui.available_width() < ONE_ROW_WIDTH && layout != super::layout::Layout::Wide {
        "Keys: space run · s step · r restart · c mode"
    } else {
        "Keys: space pause/run · s step · r restart · c next corrector mode.   Hover any control for what it \
         does in the paper's terms."
    };
    // Only text here, nothing a finger taps: the rows keep egui's own height, not the touch
    // layouts' TOUCH_TARGET, which made a phone's one line of keys as tall as two (45 pt against
    // the desktop's 25).
    ui.spacing_mut().interact_size.y = egui::style::Spacing::default().interact_size.y;
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new(text).small().weak());
        if !edits.is_empty() {
            ui.label(
                RichText::new(format!("{} edit(s) refused, see the red messages", edits.len()))
                    .small()
                    .color(controls::error_red(ui.visuals())),
            );
        }
    });
}
