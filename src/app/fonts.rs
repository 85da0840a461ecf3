//! The app's fonts, the same natively and on the web: egui 0.37's bundled Ubuntu-Light
//! (proportional) and Hack (monospace), subset to the characters DP Lab can show
//! (`assets/fonts/subset.py`: in Ubuntu Light, Latin-1, Greek, punctuation, super/subscripts and
//! every non-ASCII character of the source's literals; in Hack, ASCII and what of the source's and egui's characters Ubuntu Light
//! lacks), without their TrueType hinting programs: egui grid-fits the glyphs with skrifa's
//! autohinter instead. egui's `default_fonts` feature is off, so the full fonts (671 KB) are not
//! in the binary; the subsets are 68 KB.
//! Each family falls back to the other, as egui's defaults do for monospace: Hack has symbols
//! that Ubuntu lacks (ỹ, arrows, ▶, ■, ‖).

use std::borrow::Cow;
use std::sync::Arc;

use egui::{FontData, FontDefinitions, FontFamily};

/// Ubuntu Light, subset (Ubuntu Font Licence 1.0: `assets/fonts/UFL.txt`).
pub const UBUNTU_LIGHT: &[u8] = include_bytes!("../../assets/fonts/Ubuntu-Light-subset.ttf");
/// Hack Regular, subset (MIT and Bitstream Vera licences: `assets/fonts/Hack-Regular.txt`).
pub const HACK_REGULAR: &[u8] = include_bytes!("../../assets/fonts/Hack-Regular-subset.ttf");

/// The font definitions: proportional text in Ubuntu Light then Hack, monospace in Hack then
/// Ubuntu Light (the names are egui's, so code that names a font finds it).
pub fn definitions() -> FontDefinitions {
    let mut fonts = FontDefinitions::empty();
    fonts.font_data.insert("Ubuntu-Light".to_owned(), Arc::new(FontData::from_static(UBUNTU_LIGHT)));
    fonts.font_data.insert("Hack".to_owned(), Arc::new(FontData::from_static(HACK_REGULAR)));
    fonts.families.insert(FontFamily::Proportional, vec!["Ubuntu-Light".to_owned(), "Hack".to_owned()]);
    fonts.families.insert(FontFamily::Monospace, vec!["Hack".to_owned(), "Ubuntu-Light".to_owned()]);
    fonts
}

/// Installs [`definitions`] in `ctx` (from the next pass on).
pub fn install(ctx: &egui::Context) {
    ctx.set_fonts(definitions());
}

/// Characters of the core's and the experiments' text (shared with the CLI, whose terminal draws
/// them) that no font of the app has, and what the screen shows instead: the superscript T of Tᵀ.
/// (The combining circumflex of ω̂ is drawn: `assets/fonts/subset.py` gives Ubuntu Light one.)
pub const REPLACED: [(char, &str); 1] = [('\u{1D40}', "^T")];

/// `text` as the app draws it: the characters of [`REPLACED`] replaced (no box for them).
pub fn on_screen(text: &str) -> Cow<'_, str> {
    if !text.chars().any(|c| REPLACED.iter().any(|(r, _)| *r == c)) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        match REPLACED.iter().find(|(r, _)| *r == c) {
            Some((_, with)) => out.push_str(with),
            None => out.push(c),
        }
    }
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_screen_spells_the_missing_marks_out() {
        assert!(matches!(on_screen("ω\u{0302} follows ω"), Cow::Borrowed(_)), "ω̂ is drawn as it is");
        assert_eq!(on_screen("cond(T W⁻¹ T\u{1D40})"), "cond(T W⁻¹ T^T)");
    }
}
