//! The colours of a thruster's load, shared by the thruster panel, the vessel map and the
//! readouts: green when idle through yellow to orange near the limit, red when saturated or
//! failed. A leaf, so that the views that show a thruster's state need not name each other.

use egui::Color32;

/// The red of a saturated thruster.
pub const SATURATED: Color32 = Color32::from_rgb(0xe0, 0x30, 0x30);

/// [`SATURATED`] for text on the panels of `visuals` (failed and saturated thrusters' names and
/// readouts): the same red, darker or lighter to read at 4.5:1 (#E03030 is 4.3:1 on the light
/// panels).
pub fn saturated_text(visuals: &egui::Visuals) -> Color32 {
    super::contrast::readable(SATURATED, &[visuals.panel_fill, visuals.window_fill])
}

/// The colour of a thruster working at `fraction` of its maximum: green (idle) through yellow to
/// orange (near the limit); red at or beyond it.
pub fn load_colour(fraction: f64, saturated: bool) -> Color32 {
    if saturated || !fraction.is_finite() {
        return SATURATED;
    }
    let f = fraction.clamp(0.0, 1.0) as f32;
    // Green (60, 180, 90) → yellow (230, 200, 40) at 0.5 → orange (240, 130, 30) at 1.
    let lerp = |a: f32, b: f32, t: f32| (a + (b - a) * t).round() as u8;
    if f < 0.5 {
        let t = f / 0.5;
        Color32::from_rgb(lerp(60.0, 230.0, t), lerp(180.0, 200.0, t), lerp(90.0, 40.0, t))
    } else {
        let t = (f - 0.5) / 0.5;
        Color32::from_rgb(lerp(230.0, 240.0, t), lerp(200.0, 130.0, t), lerp(40.0, 30.0, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturated_is_red_and_load_goes_green_to_orange() {
        assert_eq!(load_colour(0.3, true), SATURATED);
        assert_eq!(load_colour(0.0, false), Color32::from_rgb(60, 180, 90));
        assert_eq!(load_colour(1.0, false), Color32::from_rgb(240, 130, 30));
        assert_ne!(load_colour(0.99, false), SATURATED);
    }
}
