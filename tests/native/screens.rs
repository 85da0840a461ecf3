//! The app on the five screens of a classroom (1280×800, a 1920×1080 projector, a tablet either
//! way, a phone): the plot a guide names is on the screen, text reads against what it is drawn
//! on, messages go without covering the plots, and the panels keep their widths.

use dp_lab::app::contrast::{AA, over, ratio};
use dp_lab::app::layout_report::{LayoutReport, last_report};
use dp_lab::app::plots::MIN_PLOT_H;
use dp_lab::app::{DpLabApp, NoticeKind};
use dp_lab::experiments::{Experiment, experiment};
use dp_lab::session::Session;
use egui::epaint::{ClippedShape, Shape, TextShape};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

use crate::common::harness::{FRAME_DT, harness_sized, steps, still};

/// The five screen sizes \[points\].
const SCREENS: [[f32; 2]; 5] =
    [[1280.0, 800.0], [1920.0, 1080.0], [1024.0, 768.0], [768.0, 1024.0], [390.0, 844.0]];

fn app(size: [f32; 2]) -> Harness<'static, DpLabApp> {
    harness_sized(Session::preset("paper1").expect("preset"), size)
}

fn exp(id: &str) -> &'static Experiment {
    experiment(id).unwrap_or_else(|| panic!("no experiment {id}"))
}

/// Frames until the layout stops moving (the plots' area and the watched plot the same in two
/// frames in a row), at most 100.
fn settle(h: &mut Harness<'_, DpLabApp>) -> LayoutReport {
    let key = |r: &LayoutReport| (r.layout, r.plots, r.watched_plot, r.side);
    let mut before = key(&last_report());
    for _ in 0..100 {
        h.step();
        let now = last_report();
        if key(&now) == before {
            return now;
        }
        before = key(&now);
    }
    panic!("the layout did not settle: {:?}", last_report());
}

fn overlap(a: [f32; 4], b: [f32; 4]) -> bool {
    a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] && b[1] < a[1] + a[3]
}

#[test]
fn the_plot_a_guide_names_is_on_the_screen_at_every_size() {
    for size in SCREENS {
        // The first plot, one in the middle, the last (with the time axis).
        for id in ["switch", "load-off", "sea-change"] {
            let mut h = app(size);
            steps(&mut h, 2);
            assert_eq!(h.state_mut().open_experiment(exp(id)), "");
            let r = settle(&mut h);
            let [x, y, w, hh] = r.watched_plot.unwrap_or_else(|| panic!("{size:?} {id}: not drawn: {r:?}"));
            assert!(
                x >= 0.0 && y >= 0.0 && x + w <= size[0] + 0.5 && y + hh <= size[1] + 0.5,
                "{size:?} {id}: {:?} off the screen",
                r.watched_plot
            );
            // All of a plot of the smallest readable height, and most of the width.
            assert!(hh >= MIN_PLOT_H - 1.0, "{size:?} {id}: {hh} pt of the plot seen: {r:?}");
            assert!(w >= 0.6 * r.plots[2], "{size:?} {id}: {w} pt wide of {}", r.plots[2]);
        }
    }
}

#[test]
fn opening_an_experiment_brings_the_time_plots_to_the_front() {
    let mut h = app([1280.0, 800.0]);
    h.state_mut().ui_state_mut().panels.response = true;
    steps(&mut h, 3);
    assert!(last_report().watched_plot.is_none());
    assert_eq!(h.state_mut().open_experiment(exp("sea-change")), "");
    let r = settle(&mut h);
    assert!(!h.state().ui_state().panels.response, "the frequency response stayed in front");
    assert!(r.watched_plot.is_some(), "the ω plot is drawn");
}

#[test]
fn a_guide_closes_when_another_preset_link_or_import_replaces_its_run() {
    let mut h = app([1280.0, 800.0]);
    steps(&mut h, 2);
    let open = |h: &mut Harness<'_, DpLabApp>| {
        assert_eq!(h.state_mut().open_experiment(exp("switch")), "");
        steps(h, 2);
        assert!(h.query_by_label("Close guide").is_some(), "the guide is open");
    };
    open(&mut h);
    // What the experiment asks for (an edit, a restart) keeps it.
    h.state().session().borrow_mut().set("wave.omega", "0.4").expect("a valid edit");
    h.get_by_label("Restart").click();
    steps(&mut h, 2);
    assert_eq!(h.state().ui_state().experiment, Some("switch"), "an edit or a restart closed it");
    h.get_by_label("scenario menu").click();
    still(&mut h, "paper2");
    h.get_by_label("paper2").click();
    steps(&mut h, 2);
    assert_eq!(h.state().ui_state().experiment, None, "a preset replaced the run");
    assert!(h.query_by_label("Close guide").is_none());
    open(&mut h);
    h.state_mut().open_link("preset=jonswap&t=20");
    steps(&mut h, 2);
    assert_eq!(h.state().ui_state().experiment, None, "a link replaced the run");
    open(&mut h);
    // The browser API's import (the same call as a dropped file's).
    let toml = dp_lab::export::scenario_toml(&dp_lab::sim::ScenarioConfig::paper2(), "#");
    h.state().session().borrow_mut().import_toml(&toml).expect("a valid scenario");
    steps(&mut h, 2);
    assert_eq!(h.state().ui_state().experiment, None, "an import replaced the run");
}

#[test]
fn presentation_mode_keeps_the_wide_layout_on_a_1280_projector() {
    for (size, zoom) in [([1280.0, 800.0], 1.16), ([1920.0, 1080.0], 1.5), ([1024.0, 768.0], 1.5)] {
        let mut h = app(size);
        steps(&mut h, 1);
        h.state().session().borrow_mut().set_zoom(1.5).expect("in range");
        // A zoom takes effect in the pass after the one that sets it.
        steps(&mut h, 4);
        let r = settle(&mut h);
        assert_eq!(h.ctx.zoom_factor(), zoom, "{size:?}");
        assert_eq!(h.state().session().borrow().zoom(), 1.5, "{size:?}: the link keeps the asked zoom");
        let expected = if size[0] >= 1100.0 { "wide" } else { "landscape" };
        assert_eq!(r.layout, expected, "{size:?}: {r:?}");
        if expected == "wide" {
            assert!(r.side.is_some(), "{size:?}: the right column");
        }
    }
}

#[test]
fn the_right_column_keeps_its_width_through_compare_and_reset_all() {
    let mut h = app([1280.0, 800.0]);
    steps(&mut h, 4);
    let start = settle(&mut h);
    let side = start.side.expect("the right column");
    h.get_by_label("compare with Wave filter").click();
    steps(&mut h, 12);
    let comparing = settle(&mut h);
    assert!(h.query_by_label_contains("compared (thin, pale)").is_some(), "the table is drawn");
    let during = comparing.side.expect("the right column");
    assert!((during[2] - side[2]).abs() < 1.0, "the column grew from {side:?} to {during:?}");
    h.get_by_label("View").click();
    steps(&mut h, 3);
    h.get_by_label("Reset all").click();
    steps(&mut h, 6);
    let after = settle(&mut h);
    assert_eq!(after.plots[2], start.plots[2], "the plots' width after Reset all");
}

/// Every shape of the last frame, `Shape::Vec`s opened, with its clip rectangle, in paint order.
fn shapes(h: &Harness<'_, DpLabApp>) -> Vec<(egui::Rect, Shape)> {
    fn open(clip: egui::Rect, shape: &Shape, out: &mut Vec<(egui::Rect, Shape)>) {
        match shape {
            Shape::Vec(v) => v.iter().for_each(|s| open(clip, s, out)),
            s => out.push((clip, s.clone())),
        }
    }
    let mut out = Vec::new();
    for ClippedShape { clip_rect, shape, .. } in &h.output().shapes {
        open(*clip_rect, shape, &mut out);
    }
    out
}

/// The first text drawn whose text contains `needle`: its index in paint order, clip and shape.
fn text(h: &Harness<'_, DpLabApp>, needle: &str) -> Option<(usize, egui::Rect, TextShape)> {
    shapes(h).into_iter().enumerate().find_map(|(i, (clip, s))| match s {
        Shape::Text(t) if t.galley.job.text.contains(needle) => Some((i, clip, t)),
        _ => None,
    })
}

/// The colours of a text shape's sections (what it paints its glyphs with): as epaint's
/// tessellator resolves them, a section left uncoloured (`Color32::PLACEHOLDER`, as egui_plot's
/// `Text` lays out its `RichText`) takes the shape's fallback colour.
fn colors(t: &TextShape) -> Vec<egui::Color32> {
    let resolved = |c: egui::Color32| if c == egui::Color32::PLACEHOLDER { t.fallback_color } else { c };
    let painted =
        |s: &egui::text::LayoutSection| t.override_text_color.unwrap_or_else(|| resolved(s.format.color));
    t.galley.job.sections.iter().map(painted).collect()
}

#[test]
fn the_guide_sentence_and_the_notch_note_read_at_aa_in_both_themes_and_are_not_cut() {
    for theme in [egui::Theme::Light, egui::Theme::Dark] {
        let mut h = app([1280.0, 800.0]);
        h.ctx.set_theme(theme);
        steps(&mut h, 2);
        let e = exp("switch");
        assert_eq!(h.state_mut().open_experiment(e), "");
        settle(&mut h);
        let v = h.ctx.style_of(theme).visuals.clone();
        let (_, _, guide) = text(&h, "Watch the thrust plot").expect("the guide's sentence is drawn");
        let strip = over(v.faint_bg_color, v.panel_fill);
        for c in colors(&guide) {
            let r = ratio(c, strip);
            assert!(r >= AA, "{theme:?}: the guide's sentence {c:?} on {strip:?} is {r:.2}:1");
        }
        // The notch's note on the Bode plot, over the plot's background, inside the plot.
        h.state().session().borrow_mut().set("corrector.mode", "dynamical").expect("a mode");
        h.state_mut().ui_state_mut().panels.response = true;
        steps(&mut h, 4);
        let (_, clip, note) = text(&h, "(follows").expect("the notch is annotated");
        for c in colors(&note) {
            let r = ratio(c, v.extreme_bg_color);
            assert!(r >= AA, "{theme:?}: the notch's note {c:?} on {:?} is {r:.2}:1", v.extreme_bg_color);
        }
        let drawn = note.visual_bounding_rect();
        assert!(clip.contains_rect(drawn), "{theme:?}: the note {drawn:?} is cut by the plot {clip:?}");
    }
}

#[test]
fn the_drawer_handle_is_painted_under_the_menus() {
    let mut h = app([1024.0, 768.0]);
    steps(&mut h, 3);
    h.get_by_label("View").click();
    steps(&mut h, 3);
    let [x, y, w, hh] = last_report().drawer_handle.expect("a handle");
    let grip = egui::Rect::from_min_size(egui::pos2(x, y), egui::vec2(w, hh));
    let all = shapes(&h);
    let handle = all
        .iter()
        .position(|(_, s)| {
            matches!(s, Shape::Rect(r) if (r.rect.min - grip.min).length() < 0.01 && (r.rect.size() - grip.size()).length() < 0.01)
        })
        .expect("the handle is painted");
    let (menu, ..) = text(&h, "Presentation mode").expect("the View menu is open");
    assert!(handle < menu, "the handle ({handle}) is painted after the menu ({menu})");
}

#[test]
fn the_phone_footer_is_no_taller_than_the_desktop_one() {
    let mut h = app([1280.0, 800.0]);
    steps(&mut h, 3);
    let wide_help = last_report().help;
    let mut phone = app([390.0, 844.0]);
    steps(&mut phone, 3);
    let help = last_report().help;
    assert!(help[3] <= wide_help[3] + 0.5, "the phone's footer is {help:?}, the desktop's {wide_help:?}");
}

#[test]
fn the_time_axis_is_whole_at_1280_with_a_guide_open() {
    let mut h = app([1280.0, 800.0]);
    steps(&mut h, 2);
    assert_eq!(h.state_mut().open_experiment(exp("switch")), "");
    settle(&mut h);
    let (_, clip, label) = text(&h, "time t [s]").expect("the time axis' label is drawn");
    let drawn = label.visual_bounding_rect();
    assert!(clip.contains_rect(drawn), "the label {drawn:?} is cut by {clip:?}");
    assert!(drawn.bottom() <= last_report().help[1], "the label {drawn:?} is under the footer");
}

#[test]
fn an_information_toast_goes_after_a_few_seconds_a_failure_stays_and_neither_covers_the_plots() {
    for size in [[1280.0, 800.0], [390.0, 844.0]] {
        let mut h = app(size);
        steps(&mut h, 2);
        if size[0] < 760.0 {
            // The phone's toolbar keeps Copy link under More.
            h.get_by_label("More").click();
            // The panel is placed once its size is known: wait for it to stay put.
            still(&mut h, "Copy link");
        }
        h.get_by_label("Copy link").click();
        if size[0] < 760.0 {
            steps(&mut h, 1);
            h.get_by_label("Close more").click();
        }
        h.state().session().borrow_mut().set_notice("The link was not used: a test failure");
        steps(&mut h, 3);
        assert!(h.state().notices().get(NoticeKind::Export).is_some(), "{size:?}: the export's message");
        let r = last_report();
        let toasts = r.toasts.expect("the toasts are shown");
        assert!(!overlap(toasts, r.plots), "{size:?}: the toasts {toasts:?} cover the plots {:?}", r.plots);
        // Waited for as a state (the message gone), with the harness's wall time since the click.
        let mut waited_s = f64::from(FRAME_DT) * if size[0] < 760.0 { 4.0 } else { 3.0 };
        while h.state().notices().get(NoticeKind::Export).is_some() && waited_s < 60.0 {
            h.step();
            waited_s += f64::from(FRAME_DT);
        }
        assert!(
            h.state().notices().get(NoticeKind::Export).is_none(),
            "{size:?}: still there after {waited_s} s"
        );
        assert!(waited_s >= dp_lab::app::notices::INFO_NOTICE_S - 1.0, "{size:?}: gone after {waited_s} s");
        assert!(h.query_by_label_contains("a test failure").is_some(), "{size:?}: the failure stays");
    }
}

/// The toolbar's widgets by accessible name, from the first to the last.
const TOOLBAR: [&str; 11] = [
    "DP Lab",
    "View",
    "Experiments",
    "Run",
    "Step",
    "Restart",
    "speed max",
    "simulated time",
    "scenario menu",
    "Copy link",
    "Share…",
];

#[test]
fn every_toolbar_item_is_on_one_row_at_1280_and_1920() {
    for size in [[1280.0, 800.0], [1920.0, 1080.0]] {
        for zoom in [1.0, dp_lab::app::toolbar::PRESENTATION_ZOOM] {
            toolbar_on_one_row(size, zoom, &TOOLBAR);
        }
    }
}

/// A landscape tablet (1024×768, touch-sized buttons): the whole toolbar on one row too, sharing
/// included (Copy link and Share… wrapped to a second row that pushed the drawer and the plots
/// down): the Share menu alone, Copy link its first entry.
#[test]
fn every_toolbar_item_is_on_one_row_on_a_1024_tablet() {
    let items: Vec<&str> = TOOLBAR.into_iter().filter(|n| *n != "Copy link").collect();
    let mut h = toolbar_on_one_row([1024.0, 768.0], 1.0, &items);
    h.get_by_label("Share…").click();
    still(&mut h, "Copy link");
    h.get_by_label("Copy link").click();
    steps(&mut h, 1);
    let (msg, error) = h.state().notices().get(NoticeKind::Export).expect("the link's message");
    assert!(!error && msg.starts_with("Link copied"), "{msg}");
}

/// Every item of `items` (of [`TOOLBAR`]) on one row, in its order, in a window of `size` at `zoom`.
fn toolbar_on_one_row(size: [f32; 2], zoom: f32, items: &[&'static str]) -> Harness<'static, DpLabApp> {
    let mut h = app(size);
    h.state().session().borrow_mut().set_zoom(zoom).expect("a zoom");
    h.state().session().borrow_mut().set_speed(0.0).expect("paused: the longest run label");
    settle(&mut h);
    steps(&mut h, 2);
    // The time field reads its text (a label's accessible name is its text).
    let t = dp_lab::app::pending::time_text(h.state().session().borrow().sim().time());
    let name = |n: &'static str| if n == "simulated time" { t.as_str() } else { n };
    let rects: Vec<(&str, egui::Rect)> = items.iter().map(|n| (*n, h.get_by_label(name(n)).rect())).collect();
    let top = rects.iter().map(|(_, r)| r.top()).fold(f32::MIN, f32::max);
    let bottom = rects.iter().map(|(_, r)| r.bottom()).fold(f32::MAX, f32::min);
    assert!(top < bottom, "{size:?} at zoom {zoom}: the toolbar wraps: {rects:?}");
    // In their order, left to right, and inside the window.
    assert!(rects.windows(2).all(|w| w[0].1.left() < w[1].1.left()), "{size:?} at zoom {zoom}: {rects:?}");
    let width = h.ctx.content_rect().width();
    assert!(
        rects.iter().all(|(_, r)| r.right() <= width),
        "{size:?} at zoom {zoom}: {rects:?} within {width}"
    );
    // And the bar is one row: as tall as its tallest item.
    let bar = last_report().toolbar.expect("the wide toolbar");
    let tallest = rects.iter().map(|(_, r)| r.height()).fold(0.0, f32::max);
    assert!(bar[3] <= tallest + 0.5, "{size:?} at zoom {zoom}: the bar {bar:?}, its items {tallest} tall");
    drop(t);
    h
}

/// The texts drawn in the right-hand column (left edge beyond `from_x`) that contain `needle`,
/// each with the right edge of its glyphs and of its clip.
fn side_texts(h: &Harness<'_, DpLabApp>, from_x: f32, needle: &str) -> Vec<(String, f32, f32)> {
    shapes(h)
        .into_iter()
        .filter_map(|(clip, s)| match s {
            Shape::Text(t) if t.pos.x >= from_x && t.galley.job.text.contains(needle) => {
                Some((t.galley.job.text.clone(), t.pos.x + t.galley.rect.max.x, clip.max.x))
            }
            _ => None,
        })
        .collect()
}

#[test]
fn on_a_1920_screen_the_right_column_shows_its_readouts_and_thruster_rows_whole() {
    let mut h = app([1920.0, 1080.0]);
    steps(&mut h, 2);
    // 80 s of paper1's astatic start: thrusts of meganewtons, the widest numbers the rows show.
    h.state().session().borrow_mut().steps(1600);
    steps(&mut h, 4);
    let side = settle(&mut h).side.expect("the right column");
    for needle in ["N / ψ", "kN·m", " %"] {
        let found = side_texts(&h, side[0], needle);
        assert!(!found.is_empty(), "{needle:?} is drawn in the right column {side:?}");
        for (text, right, clip) in found {
            assert!(
                right <= clip + 0.5,
                "{text:?} ends at {right:.0}, beyond what the column shows ({clip:.0})"
            );
        }
    }
}

#[test]
fn the_map_s_arrow_scale_does_not_cover_its_grid_labels() {
    let mut h = app([1920.0, 1080.0]);
    steps(&mut h, 4);
    let rect_of = |t: &TextShape| t.galley.rect.translate(t.pos.to_vec2());
    let texts: Vec<(String, egui::Rect)> = shapes(&h)
        .into_iter()
        .filter_map(|(_, s)| match s {
            Shape::Text(t) => Some((t.galley.job.text.clone(), rect_of(&t))),
            _ => None,
        })
        .collect();
    let (_, arrows) =
        texts.iter().find(|(t, _)| t.starts_with("arrows:")).expect("the arrows' scale is drawn");
    let grid: Vec<_> = texts.iter().filter(|(t, _)| t.starts_with("y ") || t.starts_with("x ")).collect();
    assert!(grid.len() >= 6, "the map's grid labels are drawn: {grid:?}");
    for (label, r) in grid {
        assert!(!r.intersects(*arrows), "{label:?} at {r:?} is under the arrows' scale at {arrows:?}");
    }
}
