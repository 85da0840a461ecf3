//! Numbers on a touch screen: edited by a tap, never by a swipe.
//!
//! A drag value turns any gesture that starts on it into an edit: on a tablet a vertical swipe
//! meant to scroll the panel changed the wave amplitude from 2.7 to 5.9 m, on a phone the load
//! from 0 to 3 300 kN. In the touch layouts a number is a button (it senses taps only, so a swipe
//! scrolls the panel under it); a tap opens an editor with − and + steppers and OK.

use egui::{Response, Ui};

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
    let inner = ui.horizontal(|ui| {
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
