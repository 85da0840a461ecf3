//! The control panel, one file per group: `sea` (wave), `load` (constant load), `corrector`
//! (mode and notch), `wave_filter` (its gains), `setpoint`, `estimator` and `scenario`.
//!
//! Every widget only *emits* a typed [`Edit`] to the core ([`Simulation::edit`]; a slider being
//! dragged continues its previous edit, so a drag is one event on the plots), and every change
//! takes effect at the next step, while running. Nothing here computes physics or formats text for
//! the core.
//!
//! The value a widget shows is read from the current configuration each frame, so that changes from
//! elsewhere (a preset, the browser API, a shortcut) show up at once. The exception is an edit that
//! the core refused ([`EditGate`]): the widget keeps the user's value, the core's message is shown under
//! it in red, and the simulation keeps its last valid setting. A refused edit is tried again after
//! every accepted change, so that fixing the *other* side of a rule (lowering ω̄ after a too long
//! delay h, say) lets it through.

pub(crate) mod compare;
mod corrector;
mod estimator;
mod load;
mod scenario;
mod sea;
mod setpoint;
pub mod touch;
mod wave_filter;

use std::collections::{BTreeMap, BTreeSet};

use std::ops::RangeInclusive;

use egui::{Color32, DragValue, Response, RichText, Sense, Slider, SliderClamping, Ui};

use crate::session::Session;
use crate::sim::{Edit, Key, Simulation};

pub use corrector::mode_label;
pub(crate) use touch::{Swipe, swipe};

/// An edit the core refused: what the user entered, and why it was refused.
struct Pending {
    shown: Vec<f64>,
    error: String,
    edit: Edit,
}

/// The one way a control's edit reaches the core ([`EditGate::apply`]): a lesson's step drops the
/// edits of the controls it locks or hides, and an edit the core refused is kept under its control
/// (its key) with the core's message and retried after each accepted change.
#[derive(Default)]
pub struct EditGate {
    pending: BTreeMap<Key, Pending>,
    locked: BTreeSet<Key>,
    hidden: BTreeSet<Key>,
}

/// What a lesson's step lets a control do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lock {
    /// Shown and changeable.
    Free,
    /// Shown greyed; no change by click, drag, keyboard or the map.
    Locked,
    /// Not shown.
    Hidden,
}

/// The hover text of a control a lesson locks.
pub const LOCKED_TIP: &str =
    "The lesson locks this control at the value its step set up. Leave the lesson to change it.";

impl std::fmt::Debug for EditGate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_map().entries(self.pending.iter().map(|(k, p)| (k.name(), &p.error))).finish()
    }
}

impl EditGate {
    /// Forgets every refused edit (after a preset or a reset to defaults).
    pub fn clear(&mut self) {
        self.pending.clear();
    }

    /// Sets the controls a lesson's step locks and hides (both empty outside a lesson).
    pub fn set_lesson_controls(&mut self, locked: &[Key], hidden: &[Key]) {
        self.locked = locked.iter().copied().collect();
        self.hidden = hidden.iter().copied().collect();
        self.pending.retain(|k, _| !self.locked.contains(k) && !self.hidden.contains(k));
    }

    /// What the lesson lets the control of `key` do.
    pub fn lock(&self, key: Key) -> Lock {
        if self.hidden.contains(&key) {
            Lock::Hidden
        } else if self.locked.contains(&key) {
            Lock::Locked
        } else {
            Lock::Free
        }
    }

    /// What a lesson's step lets the failure clicks (the thruster bars' names, the map) do: the
    /// stricter of its `thrusters.failures` and `thrusters.failed`, the two keys a failure
    /// changes, with the key that decided it.
    pub fn failures_lock(&self) -> (Lock, Key) {
        let keys = [Key::ThrusterFailures, Key::ThrusterFailed];
        [Lock::Hidden, Lock::Locked]
            .into_iter()
            .find_map(|lock| keys.into_iter().find(|&k| self.lock(k) == lock).map(|k| (lock, k)))
            .unwrap_or((Lock::Free, Key::ThrusterFailures))
    }

    /// The core's message for a control's refused edit.
    pub fn error(&self, key: Key) -> Option<&str> {
        self.pending.get(&key).map(|p| p.error.as_str())
    }

    /// Number of refused edits.
    pub fn len(&self) -> usize {
        self.pending.len()
    }

    /// No refused edit.
    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    /// The values a control shows: the refused edit if there is one, else the current ones.
    fn shown<const N: usize>(&self, key: Key, current: [f64; N]) -> [f64; N] {
        self.pending.get(&key).and_then(|p| p.shown.as_slice().try_into().ok()).unwrap_or(current)
    }

    /// Applies an edit (continuing the previous one of its key while a slider is dragged);
    /// records it as refused on error, and retries the other refused edits on success.
    pub fn apply(&mut self, sim: &mut Simulation, shown: Vec<f64>, edit: Edit, continuing: bool) {
        let key = edit.key();
        if self.lock(key) != Lock::Free {
            // Whatever sent it (a click, a drag, a key, the map), a lesson's locked control stays.
            return;
        }
        let result = if continuing { sim.edit_continuing(edit.clone()) } else { sim.edit(edit.clone()) };
        match result {
            Ok(()) => {
                self.pending.remove(&key);
                self.retry_pending(sim);
            }
            Err(e) => {
                log::info!("refused {}: {e}", key.name());
                self.pending.insert(key, Pending { shown, error: e.to_string(), edit });
            }
        }
    }

    /// Moves the set-point (x, y \[m\], ψ \[deg\]) as the set-point fields would (the vessel map's
    /// click).
    pub fn set_setpoint(&mut self, sim: &mut Simulation, x_m: f64, y_m: f64, psi_deg: f64) {
        let v = [x_m, y_m, psi_deg];
        self.apply(sim, v.to_vec(), Edit::Setpoint(v), false);
    }

    fn retry_pending(&mut self, sim: &mut Simulation) {
        // One accepted edit can unblock another, so go round until nothing more gets through.
        loop {
            let accepted: Vec<Key> = self
                .pending
                .iter()
                .filter(|(_, p)| sim.edit(p.edit.clone()).is_ok())
                .map(|(k, _)| *k)
                .collect();
            if accepted.is_empty() {
                return;
            }
            for k in accepted {
                self.pending.remove(&k);
            }
        }
    }

    /// Shows the refused edit's message (red) with a button to go back to the current value.
    fn error_ui(&mut self, ui: &mut Ui, key: Key) {
        if let Some(err) = self.error(key) {
            let err = super::fonts::on_screen(err).into_owned();
            // Wrap to a fixed width: inside a grid the cell would otherwise grow the whole panel.
            ui.scope(|ui| {
                ui.set_max_width(ERROR_WIDTH);
                ui.add(egui::Label::new(RichText::new(err).color(error_red(ui.visuals())).small()).wrap());
                if ui
                    .small_button("revert")
                    .on_hover_text("Forget this edit and show the value in use again.")
                    .accessible_name(format!("revert {}", key.name()))
                    .clicked()
                {
                    self.pending.remove(&key);
                }
            });
        }
    }
}

/// Width at which the core's messages wrap under a control \[points\].
const ERROR_WIDTH: f32 = 190.0;

/// The red of error messages, before [`error_red`] makes it readable.
pub const ERROR_RED: Color32 = Color32::from_rgb(0xe0, 0x40, 0x40);

/// The colour of error messages in `visuals`: [`ERROR_RED`] at AA on its panels and windows
/// (#E04040 itself is 4.0:1 on the light panels and 4.1:1 on the dark ones).
pub fn error_red(visuals: &egui::Visuals) -> Color32 {
    crate::app::contrast::readable(ERROR_RED, &[visuals.panel_fill, visuals.window_fill])
}

/// The set-point row active now as the configuration holds it (x, y \[m\], ψ \[deg\]): the
/// degrees exactly as typed, not through radians and back.
pub fn active_setpoint(sim: &Simulation) -> [f64; 3] {
    sim.config().setpoint_at(sim.time())
}

/// The control panel.
pub fn controls_ui(ui: &mut Ui, session: &mut Session, edits: &mut EditGate) {
    let sim = session.sim_mut();
    egui::CollapsingHeader::new("Sea state").default_open(true).show(ui, |ui| sea::sea_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Constant load")
        .default_open(true)
        .show(ui, |ui| load::load_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Corrector")
        .default_open(true)
        .show(ui, |ui| corrector::corrector_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Wave filter settings")
        .default_open(false)
        .show(ui, |ui| wave_filter::wave_filter_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Compare")
        .default_open(true)
        .show(ui, |ui| compare::compare_ui(ui, session, edits.lock(Key::CorrectorMode)));
    let sim = session.sim_mut();
    egui::CollapsingHeader::new("Set-point")
        .default_open(true)
        .show(ui, |ui| setpoint::setpoint_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Frequency estimator")
        .default_open(true)
        .show(ui, |ui| estimator::estimator_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Scenario").default_open(false).show(ui, |ui| scenario::scenario_ui(ui, sim));
}

/// Whether the layout is a touch one (touch-sized targets): there a swipe scrolls and a tap edits.
fn touch_layout(ui: &Ui) -> bool {
    ui.spacing().interact_size.y >= touch::TOUCH_TARGET
}

/// Records that a control of `key`, labelled `label` on screen, was drawn this frame (the test
/// that every key a lesson names has a control reads it).
pub fn keyed(ui: &Ui, key: Key, label: &str) {
    super::layout_report::record(ui.ctx(), |rep| rep.controls.push((key.name(), label.to_string())));
}

/// A number field that does not clamp (the core judges the value) and applies on Enter or when the
/// field loses focus, so that half-typed numbers are not sent.
fn number(ui: &mut Ui, value: &mut f64, speed: f64, suffix: &str, name: &str, tip: &str) -> Response {
    // A tip may write a mark no font of the app has (Rᵀ): drawn, it would have no glyph.
    let tip = &*super::fonts::on_screen(tip);
    if touch_layout(ui) {
        let r = touch::touch_number(ui, value, speed, suffix, name, tip);
        super::layout_report::record(ui.ctx(), |rep| {
            rep.numbers.push((name.to_string(), super::layout_report::xywh(r.rect)))
        });
        return r;
    }
    ui.add(DragValue::new(value).speed(speed).suffix(suffix).max_decimals(4).update_while_editing(false))
        .on_hover_text(tip)
        .accessible_name(name)
}

/// A slider over `range` that lets typed values go outside its track (the core judges them);
/// `shape` sets its other options. In the touch layouts a [`touch::touch_slider`]: a vertical
/// swipe on it scrolls the drawer instead of moving it.
fn slider(
    ui: &mut Ui,
    value: &mut f64,
    range: RangeInclusive<f64>,
    shape: impl FnOnce(Slider<'_>) -> Slider<'_>,
    suffix: &str,
    name: &str,
    tip: &str,
) -> Response {
    let tip = &*super::fonts::on_screen(tip);
    if touch_layout(ui) {
        return touch::touch_slider(ui, value, range, shape, suffix, name, tip);
    }
    ui.add(shape(Slider::new(value, range)).clamping(SliderClamping::Never).suffix(suffix))
        .on_hover_text(tip)
        .accessible_name(name)
}

/// A frequency slider [rad/s] that lets typed values go outside its track.
fn frequency_slider(ui: &mut Ui, value: &mut f64, name: &str, tip: &str) -> Response {
    slider(ui, value, 0.05..=1.5, |s| s.max_decimals(3).step_by(0.005), " rad/s", name, tip)
}

/// A label that explains itself on hover.
fn term(ui: &mut Ui, text: &str, tip: &str) {
    ui.label(text).on_hover_text(super::fonts::on_screen(tip));
}

/// One row of a control grid: the term (explained on hover), then the control with, under it,
/// the core's message when the control's edit was refused. `control` gets the refused edits to
/// show and apply its value (`keyed_number`, `keyed_bool`, `keyed_triplet`).
pub fn row(
    ui: &mut Ui,
    edits: &mut EditGate,
    key: Key,
    label: &str,
    tip: &str,
    control: impl FnOnce(&mut Ui, &mut EditGate),
) {
    let lock = edits.lock(key);
    if lock == Lock::Hidden {
        return;
    }
    term(ui, label, tip);
    keyed(ui, key, label);
    lockable(ui, lock, key, |ui| {
        ui.vertical(|ui| {
            control(ui, edits);
            edits.error_ui(ui, key);
        });
    });
    ui.end_row();
}

/// Draws a keyed control as a lesson's step lets it be: greyed under the lock's hover text when
/// locked (with [`EditGate::apply`], which drops a locked key's edit whatever sent it, the one place
/// a lesson locks a control); `None` and nothing drawn when hidden.
pub fn lockable<R>(ui: &mut Ui, lock: Lock, key: Key, body: impl FnOnce(&mut Ui) -> R) -> Option<R> {
    match lock {
        Lock::Hidden => None,
        Lock::Free => Some(body(ui)),
        Lock::Locked => {
            let r = ui.add_enabled_ui(false, body);
            // Of this scope's own id: a key's control drawn several times (a thruster's name in
            // each row) needs a hover area apiece.
            let id = r.response.id.with(("lesson_lock", key.name()));
            ui.interact(r.response.rect, id, Sense::hover()).on_hover_text(LOCKED_TIP);
            super::layout_report::record(ui.ctx(), |rep| rep.locked.push(key.name()));
            Some(r.inner)
        }
    }
}

/// A drag that goes on: the edit continues the previous one of the same key.
fn continuing(r: &Response) -> bool {
    // A touch slider says so itself (in the touch layouts only: the note outlives a resize).
    let touch = r.ctx.global_style().spacing.interact_size.y >= touch::TOUCH_TARGET;
    touch.then(|| touch::continues(r)).flatten().unwrap_or_else(|| r.dragged() && !r.drag_started())
}

/// A number control bound to one key; `make` builds the edit from the shown value.
pub fn keyed_number(
    ui: &mut Ui,
    sim: &mut Simulation,
    edits: &mut EditGate,
    key: Key,
    current: f64,
    draw: impl FnOnce(&mut Ui, &mut f64) -> Response,
    make: fn(f64) -> Edit,
) -> f64 {
    let [mut v] = edits.shown(key, [current]);
    let r = draw(ui, &mut v);
    if r.changed() {
        edits.apply(sim, vec![v], make(v), continuing(&r));
    }
    v
}

/// Two radio buttons for `true` and `false`, each `(label, accessible name)`; whether one was
/// picked.
fn radio_pair(ui: &mut Ui, b: &mut bool, yes: (&str, &str), no: (&str, &str), tip: &str) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        for (value, (label, name)) in [(true, yes), (false, no)] {
            changed |= ui.radio_value(b, value, label).on_hover_text(tip).accessible_name(name).changed();
        }
    });
    changed
}

/// A yes/no control bound to one key.
fn keyed_bool(
    sim: &mut Simulation,
    edits: &mut EditGate,
    key: Key,
    current: bool,
    draw: impl FnOnce(&mut bool) -> bool,
    make: fn(bool) -> Edit,
) {
    let [shown] = edits.shown(key, [f64::from(u8::from(current))]);
    let mut b = shown != 0.0;
    if draw(&mut b) {
        edits.apply(sim, vec![f64::from(u8::from(b))], make(b), false);
    }
}

/// Three number fields (x, y, ψ or X, Y, N) bound to one key; `scale` converts the shown unit to
/// the configuration's (1000 for kN).
#[allow(clippy::too_many_arguments)]
fn keyed_triplet(
    ui: &mut Ui,
    sim: &mut Simulation,
    edits: &mut EditGate,
    key: Key,
    current: [f64; 3],
    fields: [(&str, &str, f64); 3],
    tip: &str,
    scale: f64,
    make: fn([f64; 3]) -> Edit,
) {
    let mut v = edits.shown(key, current.map(|x| x / scale));
    let mut changed = false;
    let mut dragging = false;
    // Wrapped: a field's editor opened in a touch layout is wider than the field, and a row that
    // cannot wrap widens the drawer (for good: a resizable panel keeps its widest content).
    ui.horizontal_wrapped(|ui| {
        for (i, (name, suffix, speed)) in fields.iter().enumerate() {
            let r = number(ui, &mut v[i], *speed, suffix, name, tip);
            changed |= r.changed();
            dragging |= continuing(&r);
        }
    });
    if changed {
        edits.apply(sim, v.to_vec(), make(v.map(|x| x * scale)), dragging);
    }
}
