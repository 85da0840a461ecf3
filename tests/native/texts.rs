//! The text report (`dpLab.texts()`, which the browser suite's contrast check measures on
//! screenshots): every row the frame painted, where it is on the screen and in which colour, and
//! only what the screen shows (a row under an open menu is not reported).

use dp_lab::app::layout_report::last_report;
use dp_lab::frame_report::published::{last_texts, want_texts as want};
use dp_lab::frame_report::texts::TextRow;
use dp_lab::session::Session;
use egui_kittest::kittest::Queryable as _;

use crate::common::harness::{harness_sized, steps};

fn rect(r: &TextRow) -> egui::Rect {
    egui::Rect::from_min_size(egui::pos2(r.rect[0], r.rect[1]), egui::vec2(r.rect[2], r.rect[3]))
}

fn inside(r: &TextRow, [x, y, w, h]: [f32; 4]) -> bool {
    egui::Rect::from_min_size(egui::pos2(x, y), egui::vec2(w, h)).expand(1.0).contains_rect(rect(r))
}

#[test]
fn the_text_report_places_each_row_and_leaves_out_what_a_menu_covers() {
    let mut s = Session::preset("paper1").expect("preset");
    s.set_speed(0.0).expect("paused");
    let mut h = harness_sized(s, [1280.0, 800.0]);
    want();
    steps(&mut h, 3);
    let before = last_texts();
    assert!(
        before.frame > 0 && (before.pixels_per_point - 1.0).abs() < 1e-6,
        "{:?}",
        before.pixels_per_point
    );
    let r = last_report();
    let title = before.rows.iter().find(|t| t.text == "DP Lab").expect("the title is reported");
    assert!(inside(title, r.toolbar.expect("the toolbar")), "{title:?} in the toolbar {:?}", r.toolbar);
    assert!(
        before.rows.iter().any(|t| inside(t, r.run_button) && !t.colors.is_empty()),
        "the Run button's label inside the button {:?}",
        r.run_button
    );
    assert!(before.rows.iter().all(|t| t.colors.iter().all(|c| c[3] > 0)), "no invisible colour is reported");

    h.get_by_label("View").click();
    steps(&mut h, 3);
    let after = last_texts();
    assert!(after.frame > before.frame);
    // The menu's rows: the new ones below the toolbar (the View button is drawn open above).
    let bar = r.toolbar.expect("the toolbar");
    let menu: Vec<&TextRow> =
        after.rows.iter().filter(|t| !before.rows.contains(t) && t.rect[1] >= bar[1] + bar[3]).collect();
    assert!(menu.iter().any(|t| t.text.starts_with("Presentation mode")), "the menu's rows are reported");
    let menu_box = menu.iter().map(|t| rect(t)).reduce(|a, b| a.union(b)).expect("menu rows");
    let covered: Vec<&TextRow> =
        before.rows.iter().filter(|t| rect(t).intersects(menu_box.shrink(2.0))).collect();
    assert!(!covered.is_empty(), "rows under the menu's place {menu_box:?} before it opened");
    for t in covered {
        assert!(!after.rows.contains(t), "{t:?} is reported under the open menu {menu_box:?}");
    }
}
