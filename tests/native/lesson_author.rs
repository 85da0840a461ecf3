//! Authoring a lesson in the app ("New lesson from here", docs/LESSONS.md): the teacher picks a
//! number question with its unit, right answer (a measure of the run) and tolerance, writes a
//! check and sees beside it what the present run measures, records the step and exports the
//! lesson file; the file reads back to that lesson, and `dp-sim lesson check`'s checking passes
//! on it, while a false claim the teacher writes fails it, named.

use dp_lab::app::DpLabApp;
use dp_lab::lesson::check::parse_measure;
use dp_lab::lesson::run::check_lesson;
use dp_lab::lesson::{Answer, Check, Lesson, Question, Value};
use dp_lab::session::Session;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

use crate::common::harness::{harness_on, steps};

/// Types `text` into the field `label` of the authoring window, as a teacher does: into view,
/// a click to focus it, the keys.
fn type_into(h: &mut Harness<'_, DpLabApp>, label: &str, text: &str) {
    h.get_by_label(label).scroll_to_me();
    steps(h, 3);
    h.get_by_label(label).click();
    steps(h, 1);
    h.get_by_label(label).type_text(text);
    steps(h, 2);
}

/// Clicks the button `label` once it is in view.
fn press(h: &mut Harness<'_, DpLabApp>, label: &str) {
    h.get_by_label(label).scroll_to_me();
    steps(h, 3);
    h.get_by_label(label).click();
    steps(h, 2);
}

/// Exports the draft through the window's button into `dir`: the saved file's text.
fn export(h: &mut Harness<'_, DpLabApp>, dir: &std::path::Path) -> String {
    let path = dir.join("dp-lab-lesson.toml");
    let _ = std::fs::remove_file(&path);
    press(h, "Export lesson");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

const TRUE_CHECK: &str = "mean(w_true) over [200, 300) within 1 % of 0.455 rad/s";
const FALSE_CHECK: &str = "mean(w_true) over [200, 300) above 1 rad/s";

#[test]
fn a_teacher_authors_a_number_question_and_checks_that_export_read_back_and_are_checked() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut s = Session::preset("paper1").expect("preset");
    s.steps(6000);
    s.set_speed(0.0).expect("paused");
    assert_eq!(s.sim().time(), 300.0);
    let mut h = harness_on(s);
    h.state_mut().share_mut().folder = dir.path().to_string_lossy().into_owned();
    h.state_mut().author_mut().open = true;
    steps(&mut h, 3);
    type_into(&mut h, "Lesson title", "Reading ω");
    type_into(&mut h, "First sentence", "Watch the ω plot.");
    type_into(&mut h, "Why", "The estimator follows the sea's ω (37).");
    type_into(&mut h, "Question", "What is the sea's ω?");
    press(&mut h, "question a number");
    type_into(&mut h, "Unit", "rad/s");
    type_into(&mut h, "Right answer", "mean(w_true) over [250, 300)");
    assert!(
        h.query_by_label_contains("this run gives 0.455 rad/s now").is_some(),
        "the answer as the run gives it"
    );
    type_into(&mut h, "Tolerance", "2 %");
    type_into(&mut h, "Pause at (s)", "320");
    type_into(&mut h, "New check", TRUE_CHECK);
    // Beside the check as it is written: what the run measures, and that it holds.
    assert!(
        h.query_by_label_contains("holds on this run: measured 0.455 rad/s").is_some(),
        "the measured value beside the check"
    );
    press(&mut h, "Add check");
    press(&mut h, "Record this set-up as a step");
    let msg = h.state_mut().author_mut().message.clone();
    assert!(msg.as_ref().is_some_and(|(m, e)| !e && m.contains("Step 1 recorded")), "{msg:?}");

    let text = export(&mut h, dir.path());
    let lesson = Lesson::parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(lesson.title, "Reading ω");
    let step = &lesson.steps[0];
    assert_eq!((step.start_s, step.pause_s), (Some(300.0), Some(320.0)));
    let want = Question::Number {
        text: "What is the sea's ω?".into(),
        unit: "rad/s",
        answer: Answer::Measured(parse_measure("mean(w_true) over [250, 300)").expect("a measure")),
        tolerance: Value::new("2", Some("%")).expect("a value"),
    };
    assert_eq!(step.question, Some(want), "the number question as written\n{text}");
    assert_eq!(step.checks, [Check::parse(TRUE_CHECK).expect("reads")], "{text}");
    assert_eq!(Lesson::parse(&lesson.to_toml()).ok().as_ref(), Some(&lesson), "and writes back the same");
    let reports = check_lesson(&lesson, |_| {}).expect("checkable");
    assert!(reports.iter().all(|r| r.passed()), "lesson check passes: {reports:?}");

    // A false claim: the window says so as it is written, and the lesson check fails on it.
    type_into(&mut h, "New check", FALSE_CHECK);
    assert!(h.query_by_label_contains("does not hold on this run").is_some(), "the author sees it fail");
    press(&mut h, "Add check");
    press(&mut h, "Undo step");
    press(&mut h, "Record this set-up as a step");
    let text = export(&mut h, dir.path());
    let lesson = Lesson::parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(lesson.steps.len(), 1, "the step recorded again");
    let reports = check_lesson(&lesson, |_| {}).expect("checkable");
    let failed: Vec<&str> =
        reports[0].checks.iter().filter(|c| !c.verdict.pass).map(|c| c.text.as_str()).collect();
    assert_eq!(failed, [Check::parse(FALSE_CHECK).expect("reads").to_string()], "only the false claim fails");
    assert!(!reports[0].passed());
}
