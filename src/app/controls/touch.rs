//! Numbers and sliders on a touch screen: a swipe that scrolls the drawer never edits.
//!
//! A drag value turns any gesture that starts on it into an edit: on a tablet a vertical swipe
//! meant to scroll the panel changed the wave amplitude from 2.7 to 5.9 m, on a phone the load
//! from 0 to 3 300 kN. In the touch layouts a number is a button (it senses taps only, so a swipe
//! scrolls the panel under it); a tap opens an editor with − and + steppers and OK.
//!
//! egui's slider takes every drag that starts on its rail: a vertical swipe there set ω from
//! 0.455 to 1.28 rad/s and the noise from 0 to 19.5 %, and the drawer did not scroll. So a
//! gesture's direction is decided once, after egui's click distance ([`swipe`]): a touch slider
//! follows a horizontal one (or a tap on its rail), and lets go of a vertical one, which the
//! drawer scrolls by ([`crate::app::layout`]'s `finger_scrolled`).

use std::ops::RangeInclusive;

use egui::{Response, Slider, SliderClamping, Ui};

use crate::app::layout_report::{record, xywh};

/// The height of buttons, sliders and fields in the compact layouts \[points = CSS px\]: a layout
/// whose interaction size is this tall is a touch one (there a swipe scrolls and a tap edits).
pub const TOUCH_TARGET: f32 = 40.0;

/// The direction of the present (or last) press's gesture, decided once per press.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Swipe {
    /// Not yet moved beyond egui's click distance: still a tap.
    #[default]
    Undecided,
    /// Moved mostly across: a slider's drag.
    Horizontal,
    /// Moved mostly up or down: a scroll of the drawer.
    Vertical,
}

/// The present press's [`Swipe`]: undecided until the pointer has moved `max_click_dist` from
/// where it was pressed, then the larger of the two components, kept until the next press (so
/// that a swipe that turns stays what it began as, and a release still knows what it ended).
pub fn swipe(ctx: &egui::Context) -> Swipe {
    let id = egui::Id::unique("touch_swipe");
    let (pressed, origin, pos) =
        ctx.input(|i| (i.pointer.any_pressed(), i.pointer.press_origin(), i.pointer.interact_pos()));
    let mut s = if pressed { Swipe::Undecided } else { ctx.data(|d| d.get_temp(id)).unwrap_or_default() };
    if s == Swipe::Undecided
        && let (Some(origin), Some(pos)) = (origin, pos)
    {
        let d = pos - origin;
        if d.length() > ctx.options(|o| o.input_options.max_click_dist) {
            s = if d.x.abs() > d.y.abs() { Swipe::Horizontal } else { Swipe::Vertical };
        }
    }
    ctx.data_mut(|d| d.insert_temp(id, s));
    s
}

/// A slider for a touch screen: `shape` gives egui's slider its options (it is drawn without its
/// number box). It moves on a horizontal drag or a tap on its rail; a vertical swipe that starts
/// on it leaves the value alone and is let go, so the drawer scrolls. The value is shown and
/// edited beside it by [`touch_number`] (accessible name `"{name} value"`). Never clamped: the
/// core judges the value, as for the number fields.
pub fn touch_slider(
    ui: &mut Ui,
    value: &mut f64,
    range: RangeInclusive<f64>,
    shape: impl FnOnce(Slider<'_>) -> Slider<'_>,
    suffix: &str,
    name: &str,
    tip: &str,
) -> Response {
    let span = (range.end() - range.start()).abs();
    let value_name = format!("{name} value");
    // The value's editor, once open, is wider than the value: the row then wraps, so that the
    // editor goes under the rail where the row has no room for it (a row that cannot wrap widens
    // the drawer, for good). Closed, the row is laid out as one line, as it always was.
    let editor = ui.scope_id().with(("touch_slider_value", name));
    let editing = ui.data(|d| d.get_temp::<String>(editor)).is_some();
    let row = |ui: &mut Ui| {
        let shown = *value;
        let mut proposed = None;
        let slider = Slider::from_get_set(range, |v| {
            if let Some(v) = v {
                proposed = Some(v);
            }
            shown
        });
        let slider = shape(slider).show_value(false).clamping(SliderClamping::Never);
        let mut r = ui.add(slider).on_hover_text(tip).accessible_name(name);
        record(ui.ctx(), |rep| rep.sliders.push((name.to_string(), xywh(r.rect))));
        let gesture = r.id.with("touch_slider_moved");
        let pointer = r.is_pointer_button_down_on() || r.drag_stopped();
        let accept = match swipe(ui.ctx()) {
            // A key or an assistive technology set it.
            _ if !pointer => true,
            Swipe::Horizontal => true,
            // A tap on the rail, on its release.
            Swipe::Undecided => r.drag_stopped(),
            Swipe::Vertical => {
                if r.dragged() {
                    ui.ctx().stop_dragging();
                }
                false
            }
        };
        if !pointer || r.drag_started() {
            ui.data_mut(|d| d.remove::<bool>(gesture));
        }
        let moved_before = ui.data(|d| d.get_temp::<bool>(gesture)).unwrap_or(false);
        let mut continues = false;
        if let Some(v) = proposed.filter(|v| accept && v.is_finite() && *v != shown) {
            *value = v;
            r.mark_changed();
            continues = pointer && moved_before;
            if pointer {
                ui.data_mut(|d| d.insert_temp(gesture, true));
            }
        }
        let n = number_editor(ui, editor, value, span / 1000.0, suffix, &value_name, tip);
        continues &= !n.changed();
        ui.data_mut(|d| d.insert_temp(r.id.with("touch_slider_continues"), continues));
        r.union(n)
    };
    if editing { ui.horizontal_wrapped(row).inner } else { ui.horizontal(row).inner }
}

/// Whether a change of `r` continues the previous edit of its drag: `Some` for a touch slider's
/// response (its first move of a gesture is a new edit, later ones continue it), `None` for
/// other widgets.
pub fn continues(r: &Response) -> Option<bool> {
    r.ctx.data(|d| d.get_temp::<bool>(r.id.with("touch_slider_continues")))
}

/// The number `value` as a tap-to-edit field; the response is marked changed when a new value
/// was applied (Enter, OK or a stepper).
pub fn touch_number(
    ui: &mut Ui,
    value: &mut f64,
    speed: f64,
    suffix: &str,
    name: &str,
    tip: &str,
) -> Response {
    let id = ui.scope_id().with(("touch_number", name));
    number_editor(ui, id, value, speed, suffix, name, tip)
}

/// [`touch_number`], its editor's text kept under `id` while it is open.
fn number_editor(
    ui: &mut Ui,
    id: egui::Id,
    value: &mut f64,
    speed: f64,
    suffix: &str,
    name: &str,
    tip: &str,
) -> Response {
    let editing: Option<String> = ui.data(|d| d.get_temp(id));
    let Some(mut text) = editing else {
        let r = ui
            .add(egui::Button::new(format!("{}{suffix}", shown(*value))).sense(egui::Sense::click()))
            .on_hover_text(format!("{tip} Tap to edit."))
            .accessible_name(name);
        if r.clicked() {
            ui.data_mut(|d| d.insert_temp(id, shown(*value)));
        }
        return r;
    };
    let step = stepper_step(*value, speed);
    // The value itself while the text is its rounded form (a stepper must not round it first).
    let base = if text.trim() == shown(*value) { Some(*value) } else { text.trim().parse::<f64>().ok() };
    let mut applied = None;
    let mut done = false;
    // Wrapped within the room the row leaves it: the editor never widens the drawer.
    let inner = ui.horizontal_wrapped(|ui| {
        if ui
            .button(" - ")
            .on_hover_text(format!("− {}", shown(step)))
            .accessible_name(format!("{name} minus"))
            .clicked()
        {
            applied = Some(base.unwrap_or(*value) - step);
        }
        let edit = ui
            .add(egui::TextEdit::singleline(&mut text).desired_width(90.0))
            .accessible_name(format!("{name} editor"));
        if ui
            .button(" + ")
            .on_hover_text(format!("+ {}", shown(step)))
            .accessible_name(format!("{name} plus"))
            .clicked()
        {
            applied = Some(base.unwrap_or(*value) + step);
        }
        let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if ui.button("OK").accessible_name(format!("{name} OK")).clicked() || enter {
            // Text that is not a number closes the editor and keeps the value.
            applied = base;
            done = true;
        }
        ui.label(suffix.trim());
    });
    let mut r = inner.response;
    if let Some(v) = applied.filter(|v| v.is_finite() && *v != *value) {
        *value = v;
        text = shown(v);
        r.mark_changed();
    }
    if done {
        ui.data_mut(|d| d.remove::<String>(id));
    } else {
        ui.data_mut(|d| d.insert_temp(id, text));
    }
    r
}

/// How a number is shown: up to four decimals, no trailing zeros.
fn shown(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" { "0".into() } else { s.to_string() }
}

/// A stepper's step: a 1-2-5 value near a hundredth of the number (a field at 0 steps by ten times
/// its drag speed), so that ten taps change it by about a tenth.
fn stepper_step(v: f64, speed: f64) -> f64 {
    let target = if v.abs() > 0.0 { v.abs() / 100.0 } else { 10.0 * speed.max(1e-6) };
    let decade = 10f64.powf(target.log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * decade).find(|s| *s >= target).unwrap_or(10.0 * decade)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_a_hundredth_on_the_1_2_5_ladder_and_numbers_read_back() {
        assert_eq!(stepper_step(2.729, 0.01), 0.05);
        assert_eq!(stepper_step(100_000.0, 100.0), 1000.0);
        assert_eq!(stepper_step(0.0, 100.0), 1000.0);
        assert_eq!(shown(2.729), "2.729");
        assert_eq!(shown(100000.0), "100000");
        assert_eq!(shown(0.0), "0");
    }
}
