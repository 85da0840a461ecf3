#!/usr/bin/env python3
"""Makes the app's fonts: egui 0.37's bundled Ubuntu-Light and Hack, subset to what DP Lab can show.

    pip install fonttools==4.69.1 && python3 assets/fonts/subset.py

Reads the originals from the epaint_default_fonts 0.37.0 crate in ~/.cargo/registry (or from the
folder given as the first argument; the project no longer depends on that crate, so fetch it
once, e.g. with `cargo fetch` in a scratch package that depends on `epaint_default_fonts =
"=0.37.0"`) and writes assets/fonts/{Ubuntu-Light,Hack-Regular}-subset.ttf. Kept: in Ubuntu Light, the Unicode
blocks below (the Latin, Greek, punctuation, super/subscripts, arrows, mathematical, technical and
geometric symbols the app's text, numbers and units are made of, and which a user may type or
import), plus every non-ASCII character of a string or char literal in src/ and
crates/dp-lab-core/src (so that a new label's symbol is not forgotten; tests/native/fonts.rs checks
that each is drawn) and what egui's own widgets draw (EGUI); in Hack, ASCII and, of those literal
and egui characters, what Ubuntu Light lacks (Hack's arrows, operators and shapes beyond them were
41 KB of the fonts' 120 KB and 23 KB of the page's gzip size). With the OpenType features
a shaper applies by itself, without the TrueType hinting programs (egui still hints, with skrifa's
autohinter).

The Ubuntu Font Licence 1.0 (UFL.txt, §(c)) asks a Modified Version that is not Substantially
Changed to keep its name with "derivative X" appended: the subset's names read "Ubuntu Light
derivative DP Lab". Hack (MIT, with the Bitstream Vera licence for its Vera-derived glyphs,
Hack-Regular.txt) keeps its name, which has neither "Bitstream" nor "Vera".
"""
import glob
import os
import re
import sys

from fontTools import subset

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BLOCKS = [
    (0x0020, 0x007E),  # Basic Latin
    (0x00A0, 0x00FF),  # Latin-1 Supplement
    (0x0370, 0x03FF),  # Greek and Coptic
    (0x2000, 0x206F),  # General Punctuation
    (0x2070, 0x209F),  # Superscripts and Subscripts
    (0xFFFD, 0xFFFD),  # Replacement character
]
# Not kept whole (only what a literal of the app or egui draws, below): Latin Extended-A and
# Additional,
# currency, letterlike symbols, arrows, mathematical operators, miscellaneous technical, geometric
# shapes. They were 25 KB of the subset and 14 KB of the page's gzip size, and a symbol of them
# that only a user types draws as the .notdef box.
# What egui 0.37's widgets and texts draw themselves: elided text, the degree sign and τ of angle
# drag values, the minus of negative numbers, the thin space, the resize cursor's ↕ and the Shift
# key's ⇧. (Its other key symbols, ⌃⌘⌥ ⏴⏵⏶⏷, come from egui's emoji-icon font, which the app does
# not ship; neither original font has them.)
EGUI = "…°τ×−\u2009↕⇧"
# The folders whose literals the app draws: the app, and the core (signal names, units, errors).
SOURCES = ["src", os.path.join("crates", "dp-lab-core", "src")]


def source_chars():
    """Every non-ASCII character in a string or char literal of SOURCES (comments skipped)."""
    found = set()
    literal = re.compile(r'"(?:[^"\\]|\\.)*"|\'(?:[^\'\\\n]|\\.)\'', re.S)
    paths = [glob.glob(os.path.join(ROOT, d, "**", "*.rs"), recursive=True) for d in SOURCES]
    for path in sorted(p for ps in paths for p in ps):
        with open(path, encoding="utf-8") as f:
            code = "\n".join(re.sub(r"^\s*//.*$", "", line) for line in f.read().split("\n"))
        for m in literal.finditer(code):
            found.update(ord(c) for c in m.group(0) if ord(c) > 0x7F)
    return found


def derivative(font):
    """Appends "derivative DP Lab" to the family, full, unique and PostScript names (UFL §(c))."""
    for rec in font["name"].names:
        if rec.nameID in (1, 3, 4, 16):
            rec.string = rec.toUnicode() + " derivative DP Lab"
        elif rec.nameID == 6:
            rec.string = rec.toUnicode() + "-derivative-DPLab"


def add_combining_circumflex(font):
    """Gives Ubuntu Light the combining circumflex U+0302 (ω̂, the estimate's hat), which neither
    original font has: the outline of its spacing circumflex ˆ (U+02C6) as a glyph of zero advance,
    moved left to sit centred over a lowercase letter as wide as ω. The font has GPOS (kerning) but
    no mark positioning, so the shaper places a mark by its own outline and advance only; the
    glyph is also classed a mark in GDEF, where the font has glyph classes."""
    from fontTools.pens.recordingPen import DecomposingRecordingPen
    from fontTools.pens.transformPen import TransformPen
    from fontTools.pens.ttGlyphPen import TTGlyphPen
    cmap = font.getBestCmap()
    glyphs = font.getGlyphSet()
    spacing, omega = cmap[0x02C6], cmap[0x03C9]
    glyf = font["glyf"]
    bounds = glyf[spacing]
    bounds.recalcBounds(glyf)
    omega_advance = font["hmtx"][omega][0]
    dx = -omega_advance / 2 - (bounds.xMin + bounds.xMax) / 2
    recording = DecomposingRecordingPen(glyphs)
    glyphs[spacing].draw(recording)
    pen = TTGlyphPen(None)
    recording.replay(TransformPen(pen, (1, 0, 0, 1, round(dx), 0)))
    name = "uni0302"
    glyph = pen.glyph()
    glyf[name] = glyph
    glyph.recalcBounds(glyf)
    font["hmtx"][name] = (0, glyph.xMin)
    font.setGlyphOrder(font.getGlyphOrder() + [name])
    for table in font["cmap"].tables:
        if table.isUnicode():
            table.cmap[0x0302] = name
    gdef = font["GDEF"].table if "GDEF" in font else None
    if gdef is not None and gdef.GlyphClassDef is not None:
        gdef.GlyphClassDef.classDefs[name] = 3


def main():
    crates = sys.argv[1:] or glob.glob(
        os.path.expanduser("~/.cargo/registry/src/*/epaint_default_fonts-0.37.0/fonts"))
    if not crates:
        sys.exit("epaint_default_fonts-0.37.0 is not in ~/.cargo/registry: give its fonts/ folder")
    drawn = source_chars() | {ord(c) for c in EGUI}
    blocks = {u for lo, hi in BLOCKS for u in range(lo, hi + 1)} | drawn
    ubuntu = None
    for name in ["Ubuntu-Light", "Hack-Regular"]:
        options = subset.Options()
        # fontTools' default list of OpenType features: those a shaper applies by itself
        # (kern, liga, locl, mark, ...), which are all egui asks harfrust for (no user features).
        # The rest (case, ordn, pnum, sinf, subs, sups, tnum) and the alternate glyphs only they
        # reach were 16 % of Ubuntu Light's subset, and never drawn.
        options.notdef_outline = True
        options.name_IDs = ["*"]
        options.name_languages = ["*"]
        # No TrueType hinting (glyph programs, fpgm, prep, cvt, hdmx, VDMX: 55 % of Ubuntu
        # Light's subset): without them skrifa's autohinter grid-fits the outlines instead of the
        # font's own programs (egui hints by default, HintingOptions' Engine::AutoFallback).
        options.hinting = False
        font = subset.load_font(os.path.join(crates[0], name + ".ttf"), options)
        if name == "Ubuntu-Light":
            add_combining_circumflex(font)
        sub = subset.Subsetter(options)
        if name == "Ubuntu-Light":
            sub.populate(unicodes=blocks)
        else:
            # Hack draws the app's monospace text, which is ASCII (the time, the thrusters'
            # table, the fault report; a non-ASCII character in it comes from Ubuntu Light, the
            # monospace fallback), and what the app and egui draw that Ubuntu Light lacks
            # (ỹ, arrows, ▶, ■, ‖). The rest of its symbols (arrows, operators, shapes a user
            # might type) would be 41 KB: they draw as the .notdef box instead.
            sub.populate(unicodes=set(range(0x20, 0x7F)) | (drawn - ubuntu))
        sub.subset(font)
        if name == "Ubuntu-Light":
            derivative(font)
            ubuntu = set(font.getBestCmap())
        out = os.path.join(HERE, name + "-subset.ttf")
        subset.save_font(font, out, options)
        print(f"{out}: {len(font.getBestCmap())} characters, {os.path.getsize(out)} bytes")


if __name__ == "__main__":
    main()
