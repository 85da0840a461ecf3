//! Every control a lesson can lock greys when its step locks its key, with the lock's hover
//! text, and is not drawn when the step hides it (docs/LESSONS.md, "In the app"): read through
//! the accessibility tree, as a screen reader sees the panel, for every key that has a control
//! in the app's panels (the control panel, the thruster panel, Compare), in two set-ups that
//! between them enable every control (the paper's switch schedule; the fixed notch with limited
//! thrusters on an irregular sea).

use std::collections::{BTreeMap, BTreeSet};

use dp_lab::app::DpLabApp;
use dp_lab::app::layout_report::last_report;
use dp_lab::lesson::Lesson;
use egui_kittest::Harness;
use egui_kittest::kittest::{By, NodeT as _, Queryable};

use crate::common::harness::{harness_on, steps};

/// The two set-ups: between them every keyed control is drawn and enabled.
const LINKS: [&str; 2] =
    ["preset=paper1", "preset=paper1&corrector.mode=fixed&thrusters.model=limited&wave.spectrum=jonswap"];

/// A one-step lesson on `link`, opened paused at 10 s (so the thruster bars have a sample), whose
/// step has `list` (`locked` or `hidden`) = `keys`.
fn lesson(link: &str, list: &str, keys: &[&str]) -> Lesson {
    let keys: Vec<String> = keys.iter().map(|k| format!("\"{k}\"")).collect();
    let text = format!(
        "title = \"Locks\"\naudience = \"a\"\n\n[[steps]]\nlink = \"{link}\"\nstart_s = 10\n\
         first = \"Watch.\"\nwhy = \"Because.\"\nplot = \"plot_thrust\"\n{list} = [{}]\n",
        keys.join(", ")
    );
    Lesson::parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Starts `lesson` and draws until its strip is on screen and the panels are laid out.
fn start(h: &mut Harness<'_, DpLabApp>, lesson: Lesson) {
    h.state_mut().start_lesson(lesson).expect("starts");
    steps(h, 3);
    assert!(last_report().lesson_strip.is_some(), "the strip is drawn");
}

/// The input widgets (buttons, sliders, fields, radio buttons…) by accessible name, counted;
/// only the enabled ones when `enabled`.
fn inputs(h: &Harness<'_, DpLabApp>, enabled: bool) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    let by = By::new()
        .predicate(move |n| egui::accessibility::is_input(n.role()) && !(enabled && n.is_disabled()));
    for n in h.query_all(by) {
        if let Some(label) = n.accesskit_node().label() {
            *out.entry(label.to_string()).or_insert(0) += 1;
        }
    }
    out
}

/// The names of the widgets enabled in `before` and not (or fewer of them) in `after`.
fn greyed(before: &BTreeMap<String, usize>, after: &BTreeMap<String, usize>) -> Vec<String> {
    before.iter().filter(|(k, n)| after.get(*k).copied().unwrap_or(0) < **n).map(|(k, _)| k.clone()).collect()
}

/// Rests the pointer on the widget `name` until a hover text shows (at most 40 frames): whether
/// it is the lock's.
fn shows_lock_tip(h: &mut Harness<'_, DpLabApp>, name: &str) -> bool {
    let by = || By::new().label(name).predicate(|n| egui::accessibility::is_input(n.role()));
    let Some(node) = h.query_all(by()).next() else {
        return false;
    };
    // Into view first: a panel below the fold is drawn, but not under the pointer.
    node.scroll_to_me();
    steps(h, 4);
    let Some(at) = h.query_all(by()).next().map(|n| n.rect().center()) else {
        return false;
    };
    // Once: a tooltip waits for the pointer to rest, and every move restarts that wait.
    h.hover_at(at);
    for _ in 0..40 {
        h.step();
        if h.query_by_label_contains("The lesson locks this control").is_some() {
            return true;
        }
    }
    false
}

#[test]
fn every_control_with_a_lockable_key_greys_when_locked_and_goes_when_hidden() {
    let mut h = harness_on(dp_lab::session::Session::preset("paper1").expect("preset"));
    let mut proved: BTreeSet<&'static str> = BTreeSet::new();
    let mut drawn: BTreeSet<&'static str> = BTreeSet::new();
    for link in LINKS {
        start(&mut h, lesson(link, "locked", &[]));
        if h.query_all_by_label("Integral Ki").next().is_none() {
            // The wave filter's gains are folded away at first.
            h.get_by_label("Wave filter settings").click();
            steps(&mut h, 2);
        }
        let base = inputs(&h, true);
        let keys: BTreeSet<&'static str> = last_report().controls.iter().map(|(k, _)| *k).collect();
        assert!(keys.len() >= 20, "{link}: the panels' keyed controls: {keys:?}");
        for &key in &keys {
            drawn.insert(key);
            start(&mut h, lesson(link, "locked", &[key]));
            let greyed = greyed(&base, &inputs(&h, true));
            assert!(last_report().locked.contains(&key), "{link}: {key} reported locked");
            if let Some(first) = greyed.first() {
                assert!(
                    shows_lock_tip(&mut h, first),
                    "{link}: {key}: {first} greyed without the lock's tip"
                );
                proved.insert(key);
            }
            // The widgets it greys belong to the key: hidden, none of them is drawn.
            start(&mut h, lesson(link, "hidden", &[key]));
            let all = inputs(&h, false);
            let left: Vec<&String> = greyed.iter().filter(|g| all.get(*g) >= base.get(*g)).collect();
            assert!(left.is_empty(), "{link}: {key} hidden, still drawn: {left:?}");
            assert!(
                !last_report().controls.iter().any(|(k, _)| *k == key),
                "{link}: {key} hidden, its control reported drawn"
            );
            if key == "corrector.mode" {
                assert!(
                    greyed.iter().any(|g| g.starts_with("compare with")),
                    "Compare greys with it: {greyed:?}"
                );
            }
            if key == "thrusters.failures" {
                assert!(greyed.iter().any(|g| g == "u1 bow tunnel fail or restore"), "{greyed:?}");
            }
        }
    }
    let unproved: Vec<_> = drawn.difference(&proved).collect();
    assert!(unproved.is_empty(), "locked, these keys grey no control in either set-up: {unproved:?}");
    for key in ["thrusters.model", "thrusters.allocation", "thrusters.failed", "thrusters.time_constant"] {
        assert!(drawn.contains(key), "the thruster panel's {key} is among those checked");
    }
}

/// The slider `name`'s rail centre and the value it shows (its accessibility value).
fn slider_at(h: &Harness<'_, DpLabApp>, name: &str) -> (egui::Pos2, Option<f64>) {
    let n = h.get_by_role_and_label(egui::accesskit::Role::Slider, name);
    (n.rect().center(), n.accesskit_node().numeric_value())
}

/// The sea's ω and noise as configured.
fn omega_and_noise(h: &Harness<'_, DpLabApp>) -> (dp_lab::sim::Schedule<f64>, f64) {
    let s = h.state().session().borrow();
    (s.sim().config().wave.schedule.clone(), s.sim().config().wave.noise)
}

#[test]
fn on_a_tablet_a_finger_drag_on_a_locked_slider_leaves_its_value_and_a_free_one_moves() {
    use crate::common::harness::{finger_drag, harness_sized};
    let mut h = harness_sized(dp_lab::session::Session::preset("paper1").expect("preset"), [768.0, 1024.0]);
    steps(&mut h, 2);
    start(&mut h, lesson("preset=paper1", "locked", &["wave.omega"]));
    h.get_by_label("tab Controls").click();
    steps(&mut h, 2);
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "Wave frequency ω").scroll_to_me();
    steps(&mut h, 4);
    let before = omega_and_noise(&h);
    let (at, shown) = slider_at(&h, "Wave frequency ω");
    finger_drag(&mut h, at, egui::vec2(60.0, 0.0));
    assert_eq!(omega_and_noise(&h), before, "a finger drag on the locked ω slider changed the run");
    assert_eq!(slider_at(&h, "Wave frequency ω").1, shown, "nor does the slider show another value");
    // The same drag on a slider the step leaves free moves it: the drag itself reaches sliders.
    let (at, _) = slider_at(&h, "Noise");
    finger_drag(&mut h, at, egui::vec2(60.0, 0.0));
    let after = omega_and_noise(&h);
    assert_eq!(after.0, before.0, "ω as set up");
    assert_ne!(after.1, before.1, "the free noise slider moved under the same drag");
    // Out of the lesson the ω slider moves again under a finger.
    h.get_by_label("Leave the lesson").click();
    steps(&mut h, 2);
    h.get_by_label("tab Controls").click();
    steps(&mut h, 2);
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "Wave frequency ω").scroll_to_me();
    steps(&mut h, 4);
    let (at, _) = slider_at(&h, "Wave frequency ω");
    let free = omega_and_noise(&h).0;
    finger_drag(&mut h, at, egui::vec2(60.0, 0.0));
    assert_ne!(omega_and_noise(&h).0, free, "free after the lesson, ω follows the finger");
}
