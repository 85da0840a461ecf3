//! Text a class can read from the back of the room: every text colour of both themes at least
//! 4.5:1 against the panels (WCAG 2.1 AA for normal text). egui's default weak text is its text
//! colour at 60 % alpha, about 2.2–3.3:1 on its dark panels, and DP Lab writes its hints, notes and
//! tick labels weak and small.

use egui::{Color32, Theme};

/// WCAG AA's contrast for normal text.
pub const AA: f64 = 4.5;

/// How much of its colour a disabled widget keeps (egui's `Visuals::disabled_alpha`, 0.5 by
/// default): at 0.5 a disabled number box's text was #959595 on #EFEFEF, 2.6:1, and it still
/// shows a value the class reads (the notch frequency while another corrector runs). At 0.8 the
/// text reads at AA and the box is still plainly paler than an enabled one.
pub const DISABLED_ALPHA: f32 = 0.8;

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
            s.visuals.disabled_alpha = DISABLED_ALPHA;
            if theme == Theme::Light {
                // egui's #00537D on the selection's #90D1FF is 5.0:1, but a selected choice that a
                // lesson locks is drawn at DISABLED_ALPHA: 3.8:1. A deeper blue reads at AA both ways.
                s.visuals.selection.stroke.color = Color32::from_rgb(0x00, 0x40, 0x66);
            }
        });
    }
}

/// Highlighted text (the guide's plain sentence, the notch's annotation on the Bode plot): the
/// plots' gold on the dark theme (12:1 on its panels), a dark amber of the same hue on the light
/// one, where the gold is 1.3:1 on the panels and 1.2:1 on a plot's white.
pub fn highlight(visuals: &egui::Visuals) -> Color32 {
    if visuals.dark_mode { Color32::from_rgb(0xf0, 0xe4, 0x42) } else { Color32::from_rgb(0x7a, 0x5c, 0x00) }
}

/// `colour` with its hue, darkened on a light background (lightened on a dark one) just enough to
/// read at [`AA`] on each of `backgrounds`: the plots' series colours name what they label (the
/// map's set-point, "red = saturated"), and several are 2–4:1 on the light theme's white.
pub fn readable(colour: Color32, backgrounds: &[Color32]) -> Color32 {
    let light = backgrounds.iter().all(|&bg| ratio(Color32::BLACK, bg) >= ratio(Color32::WHITE, bg));
    let toward: u8 = if light { 0 } else { 255 };
    let mix = |c: u8, t: f32| (f32::from(c) + (f32::from(toward) - f32::from(c)) * t).round() as u8;
    (0..=40)
        .map(|k| {
            let t = k as f32 / 40.0;
            Color32::from_rgb(mix(colour.r(), t), mix(colour.g(), t), mix(colour.b(), t))
        })
        .find(|c| backgrounds.iter().all(|&bg| ratio(*c, bg) >= AA))
        .unwrap_or(Color32::from_gray(toward))
}

/// `fill` as it shows over `under`: egui's faint background is an additive tint (premultiplied
/// alpha), not an opaque colour.
pub fn over(fill: Color32, under: Color32) -> Color32 {
    let a = u16::from(255 - fill.a());
    let mix = |f: u8, u: u8| (u16::from(f) + u16::from(u) * a / 255).min(255) as u8;
    Color32::from_rgb(mix(fill.r(), under.r()), mix(fill.g(), under.g()), mix(fill.b(), under.b()))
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

    #[test]
    fn a_readable_colour_keeps_its_hue_and_meets_aa_on_light_and_dark_backgrounds() {
        let green = Color32::from_rgb(0x00, 0x9e, 0x73);
        for bgs in
            [[Color32::WHITE, Color32::from_gray(248)], [Color32::from_gray(10), Color32::from_gray(27)]]
        {
            let c = readable(green, &bgs);
            for bg in bgs {
                assert!(ratio(c, bg) >= AA, "{c:?} on {bg:?}: {:.2}", ratio(c, bg));
            }
            assert!(c.g() > c.r() && c.g() > c.b(), "{c:?} is still green");
        }
        // A colour that already reads is kept.
        assert_eq!(readable(Color32::from_gray(40), &[Color32::WHITE]), Color32::from_gray(40));
    }

    #[test]
    fn a_disabled_box_text_meets_aa_on_its_faded_fill_in_the_light_theme() {
        let ctx = egui::Context::default();
        install(&ctx);
        let v = &ctx.style_of(Theme::Light).visuals;
        let fill = over(v.disable(v.widgets.inactive.weak_bg_fill), v.panel_fill);
        let text = over(v.disable(v.widgets.inactive.fg_stroke.color), fill);
        let r = ratio(text, fill);
        assert!(r >= AA, "{text:?} on {fill:?}: {r:.2}:1");
    }

    #[test]
    fn selected_text_meets_aa_enabled_and_disabled_in_both_themes() {
        let ctx = egui::Context::default();
        install(&ctx);
        for theme in [Theme::Dark, Theme::Light] {
            let v = &ctx.style_of(theme).visuals;
            let (fill, text) = (v.selection.bg_fill, v.selection.stroke.color);
            let faded = over(v.disable(fill), v.panel_fill);
            for (what, fg, bg) in [("enabled", text, fill), ("disabled", over(v.disable(text), faded), faded)]
            {
                let r = ratio(fg, bg);
                assert!(r >= AA, "{theme:?}: {what} selected text {fg:?} on {bg:?} is {r:.2}:1");
            }
        }
    }

    #[test]
    fn highlighted_text_meets_aa_on_the_panels_the_guide_and_the_plots_of_both_themes() {
        let ctx = egui::Context::default();
        install(&ctx);
        for theme in [Theme::Dark, Theme::Light] {
            let v = &ctx.style_of(theme).visuals;
            // The guide's strip is the faint tint over the panels; a plot's background is the
            // extreme one.
            let guide = over(v.faint_bg_color, v.panel_fill);
            for bg in [v.panel_fill, guide, v.extreme_bg_color, v.window_fill] {
                let r = ratio(highlight(v), bg);
                assert!(r >= AA, "{theme:?}: highlight on {bg:?} is {r:.2}:1");
            }
        }
        // The tint is what the browser measured behind the guide: #FDFDFD on the light panels.
        let light = &ctx.style_of(Theme::Light).visuals;
        assert_eq!(over(light.faint_bg_color, light.panel_fill), Color32::from_gray(253));
    }
}
