//! The app's subset fonts (src/app/fonts.rs, assets/fonts/) draw every character the app can
//! show: each non-ASCII character of a string or char literal in src/ and crates/dp-lab-core/src
//! (comments skipped), as the screen shows it (`fonts::on_screen`), and what egui's own widgets
//! draw. A character missing from both fonts would be a box ("tofu") on screen; egui_kittest's
//! GUI tests also panic on one, but only for the text they happen to draw.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use dp_lab::app::fonts;
use egui::FontId;
use egui::epaint::text::{Fonts, TextOptions};

/// Non-ASCII characters of the string and char literals of a Rust file, with a line they are on.
fn literal_chars(text: &str, found: &mut BTreeMap<char, String>, file: &str) {
    let chars: Vec<char> = text.chars().collect();
    let (mut i, mut line) = (0, 1);
    let mut note = |c: char, line: usize| {
        if !c.is_ascii() {
            found.entry(c).or_insert_with(|| format!("{file}:{line}"));
        }
    };
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        match c {
            '\n' => line += 1,
            '/' if next == Some('/') => {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
                continue;
            }
            '/' if next == Some('*') => {
                while i + 1 < chars.len() && !(chars[i] == '*' && chars[i + 1] == '/') {
                    line += usize::from(chars[i] == '\n');
                    i += 1;
                }
                i += 2;
                continue;
            }
            'r' if next == Some('"') || next == Some('#') => {
                // A raw string r"…" or r#"…"# (or an identifier ending in r: then no quote follows).
                let mut j = i + 1;
                let mut hashes = 0;
                while chars.get(j) == Some(&'#') {
                    hashes += 1;
                    j += 1;
                }
                if chars.get(j) == Some(&'"') && (i == 0 || !chars[i - 1].is_alphanumeric()) {
                    j += 1;
                    let close: Vec<char> =
                        std::iter::once('"').chain(std::iter::repeat_n('#', hashes)).collect();
                    while j < chars.len() && !chars[j..].starts_with(&close) {
                        line += usize::from(chars[j] == '\n');
                        note(chars[j], line);
                        j += 1;
                    }
                    i = j + close.len();
                    continue;
                }
            }
            '"' => {
                i += 1;
                while i < chars.len() && chars[i] != '"' {
                    if chars[i] == '\\' {
                        i += 1;
                    }
                    line += usize::from(chars.get(i) == Some(&'\n'));
                    if let Some(&c) = chars.get(i) {
                        note(c, line);
                    }
                    i += 1;
                }
            }
            // A char literal ('→'; not '\n'); a lifetime ('a) has no closing quote two chars on.
            '\'' if next != Some('\\') && chars.get(i + 2) == Some(&'\'') => {
                if let Some(c) = next {
                    note(c, line);
                }
                i += 3;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("read src/") {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn the_fonts_draw_every_character_of_the_apps_text() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    rust_files(&root.join("src"), &mut files);
    rust_files(&root.join("crates/dp-lab-core/src"), &mut files);
    let mut found = BTreeMap::new();
    for f in &files {
        let text = std::fs::read_to_string(f).expect("read");
        let name = f.strip_prefix(root).unwrap_or(f).display().to_string();
        literal_chars(&text, &mut found, &name);
    }
    assert!(
        found.contains_key(&'ω') && found.contains_key(&'≤'),
        "the scan finds the app's symbols: {found:?}"
    );
    // What egui's widgets and texts draw themselves (assets/fonts/subset.py's EGUI): elided text,
    // drag values' minus, degree sign and τ, the thin space, the resize cursor, the Shift key.
    for c in ['…', '−', '×', '°', 'τ', '\u{2009}', '↕', '⇧'] {
        found.entry(c).or_insert_with(|| "egui".into());
    }

    let mut fonts = Fonts::new(TextOptions::default(), fonts::definitions());
    let mut missing = Vec::new();
    for (c, at) in &found {
        if c.is_control() {
            continue;
        }
        for shown in fonts::on_screen(&c.to_string()).chars() {
            for font in [FontId::proportional(14.0), FontId::monospace(14.0)] {
                if !fonts.has_glyph(&font, shown) {
                    missing.push(format!("{c:?} (U+{:04X}, {at}) in {:?}", shown as u32, font.family));
                }
            }
        }
    }
    assert!(missing.is_empty(), "no glyph for:\n{}", missing.join("\n"));
}

#[test]
fn the_replaced_characters_are_really_missing_and_the_rest_are_kept() {
    let mut fonts = Fonts::new(TextOptions::default(), fonts::definitions());
    let prop = FontId::proportional(14.0);
    for (c, _) in fonts::REPLACED {
        assert!(!fonts.has_glyph(&prop, c), "{c:?} is in the fonts now: drop it from REPLACED");
    }
    // The blocks the subset keeps (assets/fonts/subset.py): Latin, Greek, arrows, operators.
    for c in ['A', 'é', 'ŷ', 'Ω', 'ψ', 'ỹ', '—', '⁻', '→', '↺', '∫', '≤', '■', '▶'] {
        assert!(fonts.has_glyph(&prop, c), "{c:?} is missing");
    }
}

#[test]
fn the_hat_of_omega_is_a_mark_drawn_over_it() {
    let mut fonts = Fonts::new(TextOptions::default(), fonts::definitions());
    let prop = FontId::proportional(14.0);
    assert!(fonts.has_glyph(&prop, '\u{0302}'), "Ubuntu Light has the combining circumflex");
    let mut view = fonts.with_pixels_per_point(1.0);
    let mut galley = |text: &str| view.layout_no_wrap(text.to_owned(), prop.clone(), egui::Color32::WHITE);
    let (plain, hatted) = (galley("ω = 1"), galley("ω\u{0302} = 1"));
    // No advance of its own: the text is as wide as without it, and the hat lies over the ω.
    assert!((hatted.size().x - plain.size().x).abs() < 0.5, "{} vs {}", hatted.size().x, plain.size().x);
    let glyphs = &hatted.rows[0].glyphs;
    // One glyph more than without the hat (egui names a mark glyph by its cluster's first
    // character, the ω).
    assert_eq!(glyphs.len(), plain.rows[0].glyphs.len() + 1);
    // Where each glyph's picture is drawn: its position plus its bitmap's offset and size.
    let ink = |g: &egui::epaint::text::Glyph| {
        let left = g.pos.x + g.uv_rect.offset.x;
        (left, left + g.uv_rect.size.x)
    };
    let ((o0, o1), (h0, h1)) = (ink(&glyphs[0]), ink(&glyphs[1]));
    let (omega_mid, hat_mid) = ((o0 + o1) / 2.0, (h0 + h1) / 2.0);
    assert!(h1 > h0, "the hat has ink");
    assert!((hat_mid - omega_mid).abs() < 0.2 * (o1 - o0), "centred over the ω: {h0}..{h1} over {o0}..{o1}");
}
