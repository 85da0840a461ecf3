//! The toolbar (run, step, restart, speed, scenario, share), the status line under it (a
//! divergence), the help line at the bottom and the keyboard shortcuts.
//!
//! The toolbar's items keep their places whatever the run does: the paused state is shown inside
//! the run button, the time field has a fixed width, and "edited" has its own fixed-width field,
//! so that a button a teacher aimed at is still there a frame later. Reset all is in the View
//! menu, away from Share and Copy link, and can be undone for [`UNDO_RESET_S`] seconds.
//!
//! The speed is the session's ([`Session::speed`]); the toolbar only reads and sets it there.

use egui::{Color32, Key, Modifiers, RichText, Ui};

use super::layout_report::{record, xywh};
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
    /// What Reset all replaced, while it can still be undone.
    pub undo: &'a mut Option<UndoReset>,
}

/// The zoom of the presentation mode: text and controls half as large again.
pub const PRESENTATION_ZOOM: f32 = 1.5;

/// How long "Undo reset" is offered after Reset all \[s of wall time\].
pub const UNDO_RESET_S: f64 = 10.0;

/// Everything Reset all replaced: the whole session (its run, history and events included), the
/// UI state and the refused edits, so that an undo loses nothing.
pub struct UndoReset {
    session: Box<Session>,
    ui_state: UiState,
    edits: Edits,
    /// Wall time (egui's `input.time`) until which the undo is offered \[s\].
    until_s: f64,
}

/// Below this width \[points\] (a phone) the toolbar is one row: run, step, time and a menu
/// with the rest, instead of four wrapped rows that push the plots off the screen.
pub const ONE_ROW_WIDTH: f32 = 760.0;

/// The gap between the toolbar's items \[points\]: half egui's 8, so that every wide window
/// (1100 points and more: 1280 px in presentation mode, at 1.16×) has the whole bar on one row.
const BAR_GAP: f32 = 4.0;

/// The toolbar: on one row in every wide window (a wrapped bar put "jonswap" alone on a second
/// row at 1280 px and pushed the plots down).
pub fn toolbar_ui(ui: &mut Ui, bar: &mut Bar<'_>) {
    if ui.available_width() < ONE_ROW_WIDTH {
        return one_row_ui(ui, bar);
    }
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = BAR_GAP;
        let gap = |ui: &mut Ui| ui.add(egui::Separator::default().spacing(BAR_GAP));
        ui.heading(RichText::new("DP Lab").strong())
            .on_hover_text("Dynamic positioning under sea waves — Vedyakova (2020).");
        view_menu_ui(ui, bar);
        super::guide::menu_ui(ui, bar.session, bar.edits, bar.ui_state);
        gap(ui);
        let diverged = bar.session.sim().error().is_some();
        run_buttons_ui(ui, bar.session, diverged);
        gap(ui);
        speed_ui(ui, bar.session, diverged);
        gap(ui);
        time_ui(ui, bar.session);
        gap(ui);
        scenario_ui(ui, bar);
        gap(ui);
        let from = window_from(bar.session, bar.ui_state);
        bar.share.toolbar_ui(ui, bar.session, bar.notices, from);
        record(ui.ctx(), |r| r.toolbar = Some(xywh(ui.min_rect())));
    });
}

/// The phone's toolbar: run, step, time, then "≡ More", which opens a panel with the speed, the
/// scenario, the views, the experiments and sharing (a panel of its own, not a pop-up menu: its
/// own menus open inside it).
fn one_row_ui(ui: &mut Ui, bar: &mut Bar<'_>) {
    let id = egui::Id::unique("toolbar_more_open");
    let mut open = ui.data(|d| d.get_temp::<bool>(id)).unwrap_or(false);
    let more = ui
        .horizontal(|ui| {
            let diverged = bar.session.sim().error().is_some();
            run_button_ui(ui, bar.session, diverged);
            ui.label(RichText::new(format!("t = {:.0} s", bar.session.sim().time())).monospace())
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
        let diverged = bar.session.sim().error().is_some();
        egui::Area::new(egui::Id::unique("toolbar_more"))
            .fixed_pos(more.rect.left_bottom() + egui::vec2(0.0, 4.0))
            .order(egui::Order::Foreground)
            .fade_in(false)
            .show(ui.ctx(), |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.set_max_width((ui.ctx().content_rect().width() - 16.0).max(200.0));
                    ui.horizontal_wrapped(|ui| step_restart_ui(ui, bar.session, diverged));
                    ui.horizontal_wrapped(|ui| speed_ui(ui, bar.session, diverged));
                    ui.separator();
                    ui.horizontal_wrapped(|ui| scenario_ui(ui, bar));
                    ui.separator();
                    ui.horizontal_wrapped(|ui| {
                        view_menu_ui(ui, bar);
                        super::guide::menu_ui(ui, bar.session, bar.edits, bar.ui_state);
                        let from = window_from(bar.session, bar.ui_state);
                        bar.share.toolbar_ui(ui, bar.session, bar.notices, from);
                    });
                    if ui.button("Close").accessible_name("Close more").clicked() {
                        open = false;
                    }
                });
            });
    }
    ui.data_mut(|d| d.insert_temp(id, open));
}

fn view_menu_ui(ui: &mut Ui, bar: &mut Bar<'_>) {
    ui.menu_button("View", |ui| {
        let p = &mut bar.ui_state.panels;
        ui.checkbox(&mut p.controls, "Control panel");
        ui.checkbox(&mut p.side, "Vessel map and readouts");
        ui.checkbox(&mut p.markers, "Event markers on the plots");
        ui.checkbox(&mut p.frequency_plot, "Frequency plot");
        ui.checkbox(&mut p.response, "Frequency response");
        let mut presenting = bar.session.zoom() > 1.0;
        if ui
            .checkbox(&mut presenting, "Presentation mode (text and controls 1.5×)")
            .on_hover_text("Larger text for a projector; a share link carries it (zoom=1.5).")
            .changed()
        {
            // Both factors are in the zoom range.
            let _ = bar.session.set_zoom(if presenting { PRESENTATION_ZOOM } else { 1.0 });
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
            if let Err(e) = reset_to_defaults(bar, now) {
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

/// The simulated time, in a field of fixed width (monospace, padded to eight digits: up to
/// 10⁶ s, eleven days of simulated time) so that t = 10 s and t = 1000 s move nothing.
fn time_ui(ui: &mut Ui, session: &Session) {
    // One piece that never wraps: a wrapped "t =" on one row and its value on the next moved it.
    ui.add(egui::Label::new(RichText::new(time_text(session.sim().time())).monospace()).extend())
        .on_hover_text("Simulated time.")
        .accessible_name("simulated time");
}

/// The time field's text: always the same number of characters below 10⁶ s.
pub fn time_text(t_s: f64) -> String {
    format!("t = {t_s:>8.1} s")
}

/// The scenario menu: the running scenario's name, the presets with what each is inside, and
/// whether the running one was edited since it was loaded (in a field of its own width, so that
/// nothing moves when it appears). One button of a fixed width, not a label per preset: three
/// preset names were 190 points of a toolbar that has to fit in 1100, and a menu makes loading
/// one (which restarts the run) a deliberate choice.
fn scenario_ui(ui: &mut Ui, bar: &mut Bar<'_>) {
    let config = bar.session.sim().config();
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
                match bar.session.load_preset(preset) {
                    Ok(()) => bar.edits.clear(),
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

/// Reset all (PhET's reset-all): `paper1`, 1×, default UI state, no refused edits, no notice.
/// What it replaced is kept for "Undo reset"; on the web the address bar gets a new history entry,
/// so that Back brings the old link back too.
fn reset_to_defaults(bar: &mut Bar<'_>, now_s: f64) -> Result<(), ConfigError> {
    let before = bar.session.clone();
    bar.session.load_preset(state::DEFAULT_PRESET)?;
    *bar.undo = Some(UndoReset {
        session: Box::new(before),
        ui_state: std::mem::take(bar.ui_state),
        edits: std::mem::take(bar.edits),
        until_s: now_s + UNDO_RESET_S,
    });
    bar.session.set_notice("");
    bar.notices.clear();
    bar.share.new_history_entry();
    bar.session.set_speed(1.0)
}

/// The toasts: the notices, then "Undo reset" while it is offered. They are drawn over `home`, the
/// side column or the drawer, at its foot and as wide as it, rather than over the plots (a class
/// watches the plots; "Link copied" covered the ω plot) or above them (a message must not push
/// every panel down); without a side panel, over the foot of the window. Information goes after
/// [`super::notices::INFO_NOTICE_S`] on screen, failures when dismissed.
pub fn toasts_ui(ctx: &egui::Context, bar: &mut Bar<'_>, home: Option<egui::Rect>) {
    let now = ctx.input(|i| i.time);
    if bar.undo.as_ref().is_some_and(|u| now > u.until_s) {
        *bar.undo = None;
    }
    bar.notices.follow(bar.session);
    bar.notices.follow_compute(bar.session);
    if let Some(left_s) = bar.notices.expire(now) {
        ctx.request_repaint_after(std::time::Duration::from_secs_f64(left_s.max(0.0)));
    }
    if bar.notices.is_empty() && bar.undo.is_none() {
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
            bar.notices.ui(ui, bar.session);
            if let Some(undo) = bar.undo.as_ref() {
                let left = (undo.until_s - now).ceil().max(0.0);
                ui.horizontal_wrapped(|ui| {
                    ui.label(format!("Everything was reset to paper1 ({left:.0} s to undo)."));
                    undo_clicked = ui.button("Undo reset").accessible_name("Undo reset").clicked();
                });
            }
        });
    });
    record(ctx, |r| r.toasts = Some(xywh(shown.response.rect)));
    if bar.undo.is_some() {
        // Offered for a limited time: repaint so that it goes away on time, paused or not.
        ctx.request_repaint_after(std::time::Duration::from_millis(500));
    }
    if undo_clicked && let Some(u) = bar.undo.take() {
        *bar.session = *u.session;
        *bar.ui_state = u.ui_state;
        *bar.edits = u.edits;
        bar.share.new_history_entry();
    }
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
pub fn help_ui(ui: &mut Ui, edits: &Edits, layout: super::layout::Layout) {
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
