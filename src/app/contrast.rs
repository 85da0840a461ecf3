//! Text a class can read from the back of the room: every text colour of both themes at least
//! 4.5:1 against the panels (WCAG 2.1 AA for normal text). egui's default weak text is its text
//! colour at 60 % alpha, about 2.2–3.3:1 on its dark panels, and DP Lab writes its hints, notes and
//! tick labels weak and small.

use egui::{Color32, Theme};

/// WCAG AA's contrast for normal text.
pub const AA: f64 = 4.5;

/// Sets the text colours of both themes (from the next pass on).
pub fn install(ctx: &egui::Context) {
    for theme in [Theme::Dark, Theme::Light] {
        ctx.style_mut_of(theme, |s| {
            let (text, weak) = match theme {
                Theme::Dark => (Color32::from_gray(200), Color32::from_gray(160)),
                Theme::Light => (Color32::from_gray(40), Color32::from_gray(85)),
            };
            s.visuals.widgets.noninteractive.fg_stroke.color = text;
            s.visuals.weak_text_color = Some(weak);
        });
    }
}

/// The WCAG contrast ratio of two opaque colours (relative luminance, sRGB).
pub fn ratio(a: Color32, b: Color32) -> f64 {
    let lum = |c: Color32| {
        let lin = |v: u8| {
            let v = f64::from(v) / 255.0;
            if v <= 0.040_45 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
        };
        0.2126 * lin(c.r()) + 0.7152 * lin(c.g()) + 0.0722 * lin(c.b())
    };
    let (la, lb) = (lum(a), lum(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_text_colour_of_both_themes_meets_aa_on_every_panel() {
        let ctx = egui::Context::default();
        install(&ctx);
        for theme in [Theme::Dark, Theme::Light] {
            let v = &ctx.style_of(theme).visuals;
            // The opaque fills (egui's faint background is a translucent tint over them).
            let fills = [v.panel_fill, v.window_fill, v.extreme_bg_color, v.faint_bg_color];
            for bg in fills.into_iter().filter(|c| c.a() == 255) {
                for (what, fg) in [("text", v.text_color()), ("weak", v.weak_text_color())] {
                    let r = ratio(fg, bg);
                    assert!(r >= AA, "{theme:?}: {what} {fg:?} on {bg:?} is {r:.2}:1");
                }
            }
        }
        assert!((ratio(Color32::BLACK, Color32::WHITE) - 21.0).abs() < 1e-9);
    }
}
