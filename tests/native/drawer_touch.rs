//! The tablet's drawer under a finger: every slider in it moves on a horizontal drag only; a
//! vertical swipe that starts on one scrolls the drawer and leaves every value as it was.

use dp_lab::app::DpLabApp;
use dp_lab::session::Session;
use egui::accesskit::Role;
use egui::{Event, PointerButton, Pos2, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

use crate::common::harness::{finger_drag, harness_sized, steps};

/// The sliders the control drawer has with the JONSWAP sea and the fixed notch (their
/// accessible names): the test drives every slider it finds, and these must be among them.
const SLIDERS: [&str; 6] = [
    "Wave frequency ω",
    "Peak enhancement γ",
    "Sea components",
    "Noise",
    "Fixed notch frequency",
    "Wave filter damping λ",
];

/// A paused jonswap run at `size` (in the corrector `mode`, if given) with the drawer's Controls
/// tab scrolled to the "Wave filter settings" header (a click is a press at its centre: it has
/// to be in view first).
fn controls_at_the_wave_filter(size: [f32; 2], mode: Option<&str>) -> Harness<'static, DpLabApp> {
    let mut s = Session::preset("jonswap").expect("preset");
    if let Some(mode) = mode {
        s.set("corrector.mode", mode).expect("a mode whose sliders are enabled");
    }
    s.set_speed(0.0).expect("paused");
    let mut h = harness_sized(s, size);
    steps(&mut h, 2);
    h.get_by_label("tab Controls").click();
    steps(&mut h, 2);
    h.get_by_label("Wave filter settings").scroll_to_me();
    steps(&mut h, 4);
    h
}

/// The configuration, and whether the core refused an edit (a refused edit is kept on screen).
fn values(h: &Harness<'_, DpLabApp>) -> (dp_lab::sim::ScenarioConfig, usize) {
    (h.state().session().borrow().sim().config().clone(), h.state().edits().len())
}

/// The centre of the slider `name` (its rail) now.
fn centre(h: &Harness<'_, DpLabApp>, name: &str) -> Pos2 {
    h.get_by_role_and_label(Role::Slider, name).rect().center()
}

#[test]
fn on_a_tablet_a_vertical_swipe_on_any_slider_scrolls_the_drawer_and_a_horizontal_drag_moves_it() {
    for size in [[768.0, 1024.0], [1024.0, 768.0]] {
        let mut h = controls_at_the_wave_filter(size, Some("fixed"));
        h.get_by_label("Wave filter settings").click();
        steps(&mut h, 3);
        let names: Vec<String> =
            h.query_all_by_role(Role::Slider).filter_map(|n| n.accesskit_node().label()).collect();
        for want in SLIDERS {
            assert!(names.iter().any(|n| n == want), "{size:?}: no slider {want} in {names:?}");
        }
        let drawer = dp_lab::app::layout_report::last_report().drawer.expect("the drawer is drawn");
        let middle = drawer[1] + drawer[3] / 2.0;
        for name in &names {
            h.get_by_role_and_label(Role::Slider, name).scroll_to_me();
            steps(&mut h, 4);
            let before = values(&h);
            // Towards the drawer's middle first, so that the second swipe starts on the slider in
            // view and has room to scroll the whole way.
            let toward = if centre(&h, name).y < middle { 1.0 } else { -1.0 };
            for sign in [toward, -toward] {
                let at = centre(&h, name);
                finger_drag(&mut h, at, Vec2::new(0.0, sign * 100.0));
                assert_eq!(values(&h), before, "{size:?}: a vertical swipe on {name} changed a value");
                let moved = sign * (centre(&h, name).y - at.y);
                if sign != toward {
                    // All of the swipe but its first move, before it is decidedly vertical.
                    assert!((75.0..=101.0).contains(&moved), "{size:?}: {name}: scrolled {moved} pt of 100");
                }
            }
            let at = centre(&h, name);
            finger_drag(&mut h, at, Vec2::new(40.0, 0.0));
            assert_ne!(values(&h).0, before.0, "{size:?}: a horizontal drag on {name} changed nothing");
            let y = centre(&h, name).y;
            assert!((y - at.y).abs() < 0.5, "{size:?}: a horizontal drag on {name} scrolled the drawer");
        }
    }
}

/// Each tab of the drawer keeps its own place in the list: the controls scrolled far down do not
/// open the map scrolled as far (it is wholly in the drawer in the very frame its tab opens, where
/// a tap is aimed), and the controls are where they were left on the way back.
#[test]
fn each_drawer_tab_keeps_its_own_scroll_place() {
    for size in [[768.0, 1024.0], [1024.0, 768.0]] {
        let mut h = controls_at_the_wave_filter(size, None);
        let header = h.get_by_label("Wave filter settings").rect();
        let drawer = dp_lab::app::layout_report::last_report().drawer.expect("the drawer is drawn");
        let tab_vessel = h.get_by_label("tab Vessel").rect();
        assert!(
            header.top() > drawer[1] && header.top() > tab_vessel.bottom(),
            "{size:?}: the header {header:?} is in view under the tabs"
        );
        h.get_by_label("tab Vessel").click();
        h.step();
        let r = dp_lab::app::layout_report::last_report();
        let [_, y, w, ht] = r.map;
        let d = r.drawer.expect("the drawer is drawn");
        assert!(
            w > 0.0 && y >= d[1] && y + ht <= d[1] + d[3],
            "{size:?}: the map {:?} in the drawer {d:?}",
            r.map
        );
        steps(&mut h, 2);
        assert_eq!(
            dp_lab::app::layout_report::last_report().map,
            r.map,
            "{size:?}: the map stays where it opened"
        );
        h.get_by_label("tab Controls").click();
        steps(&mut h, 3);
        let back = h.get_by_label("Wave filter settings").rect();
        assert!(
            (back.top() - header.top()).abs() < 1.0,
            "{size:?}: the controls back at {back:?}, left at {header:?}"
        );
    }
}

/// A finger's tap at `at`: press, then release, one frame each, without moving.
fn tap(h: &mut Harness<'_, DpLabApp>, at: Pos2) {
    let press = |pressed| Event::PointerButton {
        pos: at,
        button: PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    h.event(Event::PointerMoved(at));
    h.event(press(true));
    h.step();
    h.event(press(false));
    h.step();
    h.event(Event::PointerGone);
    steps(h, 2);
}

/// The portrait drawer's resizable top edge takes a band a finger can grab (a touch target
/// across); the tabs under it start below that band, so a tap on a tab's upper part selects
/// the tab instead of starting a resize.
#[test]
fn a_tap_on_the_top_quarter_of_a_portrait_drawer_tab_selects_it() {
    for size in [[768.0, 1024.0], [390.0, 844.0]] {
        for (tab, title) in [("tab Vessel", "Vessel (top-down, north up)"), ("tab Controls", "Sea")] {
            let mut s = Session::preset("paper1").expect("preset");
            s.set_speed(0.0).expect("paused");
            let mut h = harness_sized(s, size);
            steps(&mut h, 2);
            if tab == "tab Controls" {
                h.get_by_label("tab Vessel").click();
                steps(&mut h, 2);
            }
            let before = dp_lab::app::layout_report::last_report();
            let r = h.get_by_label(tab).rect();
            tap(&mut h, egui::pos2(r.center().x, r.top() + 0.25 * r.height()));
            let after = dp_lab::app::layout_report::last_report();
            assert!(h.query_by_label(title).is_some(), "{size:?}: {tab} not selected by a tap at its top");
            assert_eq!(after.drawer, before.drawer, "{size:?}: the tap at {tab}'s top resized the drawer");
        }
    }
}

/// The landscape drawer's resizable right edge (a tablet, a phone held sideways) takes a
/// finger's band too (reaching `resize_grab_radius_side` into the drawer, and egui gives it the
/// press first): the list, its scroll bar and every widget end where the band begins. A finger's drag on the scroll bar
/// scrolls the list and leaves the drawer's width as it was; a tap at the right end of the
/// rightmost number field opens its editor.
#[test]
fn in_the_landscape_drawer_the_scroll_bar_scrolls_and_the_right_edge_widgets_take_a_tap() {
    for size in [[1024.0, 768.0], [844.0, 390.0]] {
        let mut s = Session::preset("jonswap").expect("preset");
        s.set_speed(0.0).expect("paused");
        let mut h = harness_sized(s, size);
        steps(&mut h, 4);
        let h = &mut h;
        let r = dp_lab::app::layout_report::last_report();
        assert_eq!(r.layout, "landscape", "{size:?}");
        let edge = r.drawer_handle.map(|g| g[0] + g[2] / 2.0).expect("the drawer's handle is drawn");
        let band = h.ctx.global_style().interaction.resize_grab_radius_side;
        let list = r.drawer.expect("the drawer's list is drawn");
        assert!(
            list[0] + list[2] <= edge - band + 0.5,
            "{size:?}: the list {list:?} reaches into the grab band of the edge at x = {edge} (± {band})"
        );
        for (name, [x, _, w, _]) in r.numbers.iter().chain(&r.sliders).chain(&r.tabs) {
            assert!(
                x + w <= edge - band + 0.5,
                "{size:?}: {name} ends at {} inside the grab band (edge {edge} ± {band})",
                x + w
            );
        }

        // The scroll bar: egui's floating bar is the last 10 points of the list, its handle at the
        // top while the list is not scrolled.
        let header = h.get_by_label("Sea state").rect();
        let bar = egui::pos2(list[0] + list[2] - 4.0, list[1] + 12.0);
        finger_drag(h, bar, Vec2::new(0.0, 60.0));
        let after = dp_lab::app::layout_report::last_report();
        assert_eq!(after.drawer, r.drawer, "{size:?}: a drag on the scroll bar resized the drawer");
        let moved = header.top() - h.get_by_label("Sea state").rect().top();
        assert!(
            moved > 60.0,
            "{size:?}: a 60-pt drag on the scroll bar scrolled the list {moved} pt (the list is longer than its view)"
        );

        // The rightmost number field in view, tapped 2 points inside its right end.
        let [top, bottom] = [list[1], list[1] + list[3]];
        let (name, [x, y, w, ht]) = after
            .numbers
            .iter()
            .filter(|(_, [_, y, _, ht])| *y >= top && y + ht <= bottom)
            .max_by(|a, b| (a.1[0] + a.1[2]).total_cmp(&(b.1[0] + b.1[2])))
            .cloned()
            .expect("a number field in view");
        tap(h, egui::pos2(x + w - 2.0, y + ht / 2.0));
        assert!(
            h.query_by_label(&format!("{name} editor")).is_some(),
            "{size:?}: a tap at the right end of {name} (x = {}, the edge at {edge}) did not open its editor",
            x + w - 2.0
        );
    }
}

/// A number's editor (tap-to-edit, with − and + steppers and OK) opens inside the landscape
/// drawer at 1024×768: the drawer keeps its width and every part of the editor is in it (it wraps
/// instead of widening the panel, which otherwise keeps the wider width for good).
#[test]
fn at_1024_a_number_editor_opens_inside_the_drawer_without_widening_it() {
    let mut s = Session::preset("jonswap").expect("preset");
    s.set_speed(0.0).expect("paused");
    let mut h = harness_sized(s, [1024.0, 768.0]);
    steps(&mut h, 4);
    let before = dp_lab::app::layout_report::last_report();
    assert_eq!(before.layout, "landscape");
    let drawer = before.drawer.expect("the drawer's list is drawn");
    let mut names: Vec<String> = before.numbers.iter().map(|(n, _)| n.clone()).collect();
    names.dedup();
    assert!(names.len() >= 10, "the Controls tab's numbers: {names:?}");
    for name in &names {
        if h.query_all_by_label(name).count() != 1 {
            continue;
        }
        h.get_by_label(name).scroll_to_me();
        steps(&mut h, 3);
        h.get_by_label(name).click();
        steps(&mut h, 3);
        let now = dp_lab::app::layout_report::last_report().drawer.expect("the drawer's list is drawn");
        assert!(
            (now[2] - drawer[2]).abs() < 0.5,
            "opening the editor of {name} widened the drawer's list from {} to {} pt",
            drawer[2],
            now[2]
        );
        for part in ["minus", "editor", "plus", "OK"] {
            let r = h.get_by_label(&format!("{name} {part}")).rect();
            assert!(
                r.right() <= drawer[0] + drawer[2] + 0.5,
                "{name} {part} ends at {} beyond the drawer's list {drawer:?}",
                r.right()
            );
        }
        h.get_by_label(&format!("{name} OK")).click();
        steps(&mut h, 3);
        assert!(h.query_by_label(&format!("{name} OK")).is_none(), "{name}: OK closes the editor");
    }
}

/// On a phone (390×844, the drawer below the plots) a vertical swipe that starts on a number
/// scrolls the drawer by the swipe: the number moves up with the finger.
#[test]
fn on_a_phone_a_vertical_swipe_on_a_number_scrolls_the_drawer() {
    let mut s = Session::preset("paper1").expect("preset");
    s.set_speed(0.0).expect("paused");
    let mut h = harness_sized(s, [390.0, 844.0]);
    steps(&mut h, 4);
    let at = || {
        let r = dp_lab::app::layout_report::last_report();
        r.numbers.iter().find(|(n, _)| n == "Wave amplitude x").map(|(_, b)| *b).expect("the amplitude's x")
    };
    let before = at();
    let drawer = dp_lab::app::layout_report::last_report().drawer.expect("the drawer's list is drawn");
    assert!(
        before[1] + before[3] <= drawer[1] + drawer[3] + 0.5,
        "the number {before:?} is whole in the drawer's list {drawer:?}"
    );
    finger_drag(
        &mut h,
        egui::pos2(before[0] + before[2] / 2.0, before[1] + before[3] / 2.0),
        Vec2::new(0.0, -120.0),
    );
    let moved = before[1] - at()[1];
    assert!((90.0..=121.0).contains(&moved), "a 120-pt swipe scrolled the drawer {moved} pt");
}
