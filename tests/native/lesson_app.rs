//! A lesson run in the app (docs/LESSONS.md): a control the step locks does not change by click,
//! drag or keyboard and is greyed with the lock's hover text, a hidden one is not drawn; Back and
//! Next set up each step as `dp-sim lesson check` runs it; the run pauses by itself at the step's
//! pause; a number answer is graded right and wrong against the run's own measure; "Leave the
//! lesson" gives back the run as it was.

use dp_lab::app::DpLabApp;
use dp_lab::app::layout_report::last_report;
use dp_lab::lesson::Lesson;
use dp_lab::session::{Grade, LessonRun, Session};
use dp_lab::sim::scenario::ModeSetting;
use dp_lab::sim::{Edit, Schedule};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

use crate::common::harness::{drop_file, harness_on, harness_sized, steps};

/// Two steps on paper1: the first locks ω and the corrector, hides the washout, pauses at 60 s
/// and asks for ω read off the run; the second goes on with a set-point move and pauses at 100 s.
const LESSON: &str = include_str!("../fixtures/lesson-locks.toml");

fn lesson() -> Lesson {
    Lesson::parse(LESSON).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs the session until it pauses by itself (the step's pause), however many frames that takes.
fn run_to_pause(s: &mut Session) {
    s.toggle_run();
    while s.running() {
        s.advance(1.0, 4000);
    }
}

#[test]
fn next_and_back_set_up_each_step_and_the_run_pauses_at_the_steps_pause() {
    let mut s = Session::preset("paper2").expect("preset");
    s.steps(100);
    let before = (s.sim().config().clone(), s.sim().time());
    let mut run = LessonRun::start(lesson(), &mut s).expect("starts");
    assert_eq!(s.sim().time(), 20.0, "step 1 opens paused at its start");
    assert_eq!((s.speed(), s.run_speed()), (0.0, 100.0), "paused, to run at the step's speed");
    assert_eq!(s.sim().config().corrector.mode, ModeSetting::Astatic);
    run_to_pause(&mut s);
    assert_eq!(s.sim().time(), 60.0, "paused by itself at the step's pause");
    run.next(&mut s).expect("next");
    assert_eq!(run.index(), 1);
    assert_eq!(s.sim().time(), 60.0, "a continue step goes on from the pause");
    assert_eq!(s.sim().config().setpoint_at(60.0), [5.0, 0.0, 0.0], "with its edit made then");
    run_to_pause(&mut s);
    assert_eq!(s.sim().time(), 100.0);
    run.back(&mut s).expect("back");
    assert_eq!((run.index(), s.sim().time()), (0, 20.0), "step 1 set up again");
    assert_ne!(s.sim().config().setpoint_at(60.0), [5.0, 0.0, 0.0], "without step 2's edit");
    // Next from a run not yet at the pause: set up anew, at the pause, with the edit.
    run.next(&mut s).expect("next");
    assert_eq!((s.sim().time(), s.sim().config().setpoint_at(60.0)), (60.0, [5.0, 0.0, 0.0]));
    assert!(run.next(&mut s).is_err(), "no step after the last");
    run.leave(&mut s);
    assert_eq!((s.sim().config(), s.sim().time()), (&before.0, before.1), "the run as it was");
}

#[test]
fn a_number_answer_is_graded_right_and_wrong_against_the_runs_measure() {
    let mut s = Session::preset("paper1").expect("preset");
    let mut run = LessonRun::start(lesson(), &mut s).expect("starts");
    let g = run.check_answer(&s, "0.455", "t0");
    assert!(matches!(&g, Grade::NotJudged(w) if w.contains("t = 50 s")), "before its window: {g:?}");
    run_to_pause(&mut s);
    assert_eq!(run.check_answer(&s, "0.455", "t1"), Grade::Right);
    assert_eq!(run.check_answer(&s, "0.46 rad/s", "t2"), Grade::Right, "within 2 %");
    let g = run.check_answer(&s, "0.3", "t3");
    assert!(matches!(&g, Grade::Wrong(w) if w.contains("0.455")), "{g:?}");
    let g = run.check_answer(&s, "0.455 m", "t4");
    assert!(matches!(g, Grade::NotJudged(_)), "a unit of another quantity: {g:?}");
    assert!(matches!(run.check_answer(&s, "fast", "t5"), Grade::NotJudged(_)));
    let kept: Vec<_> =
        run.answers().iter().map(|a| (a.answer.as_str(), a.grade.right(), a.at.as_str())).collect();
    assert_eq!(
        kept,
        [("0.455", Some(true), "t1"), ("0.46 rad/s", Some(true), "t2"), ("0.3", Some(false), "t3")],
        "the judged answers are kept"
    );
}

fn omega(h: &Harness<'_, DpLabApp>) -> Schedule<f64> {
    h.state().session().borrow().sim().config().wave.schedule.clone()
}

fn mode(h: &Harness<'_, DpLabApp>) -> ModeSetting {
    h.state().session().borrow().sim().config().corrector.mode
}

#[test]
fn a_locked_control_does_not_change_by_click_drag_or_keyboard_and_leaving_restores_the_run() {
    let mut before = Session::preset("paper2").expect("preset");
    before.steps(40);
    let mut h = harness_on(before.clone());
    steps(&mut h, 2);
    h.state_mut().start_lesson(lesson()).expect("starts");
    steps(&mut h, 3);
    let r = last_report();
    assert!(r.lesson_strip.is_some(), "the strip is drawn");
    assert!(r.locked.contains(&"wave.omega") && r.locked.contains(&"corrector.mode"), "{:?}", r.locked);
    assert!(
        !r.controls.iter().any(|(k, _)| *k == "estimator.washout_rad_s"),
        "the hidden control is not drawn"
    );
    assert!(r.controls.iter().any(|(k, _)| *k == "estimator.h"), "the others are");
    let (w0, m0) = (omega(&h), mode(&h));
    assert_eq!(w0, Schedule::constant(0.455));
    // A click on another mode; a drag along the ω slider; the keyboard on it; its value set as a
    // screen reader does.
    h.get_by_label("Off").click();
    steps(&mut h, 2);
    let rail = h.get_by_label("Wave frequency ω").rect();
    h.drag_at(rail.left_center() + egui::vec2(4.0, 0.0));
    steps(&mut h, 1);
    h.hover_at(rail.right_center());
    steps(&mut h, 1);
    h.drop_at(rail.right_center());
    steps(&mut h, 1);
    h.get_by_label("Wave frequency ω").focus();
    steps(&mut h, 1);
    h.key_press(egui::Key::ArrowRight);
    h.key_press(egui::Key::End);
    steps(&mut h, 1);
    h.get_by_label("Wave frequency ω").set_value_accesskit(0.3);
    steps(&mut h, 2);
    assert_eq!((omega(&h), mode(&h)), (w0.clone(), m0), "the locked controls did not change");
    // The edit path itself drops a locked key's edit, whatever widget sends it.
    {
        let app = h.state_mut();
        let s = app.session().clone();
        let mut s = s.borrow_mut();
        let mut edits = dp_lab::app::EditGate::default();
        edits.set_lesson_controls(&[dp_lab::sim::Key::WaveOmega], &[]);
        edits.apply(s.sim_mut(), vec![0.3], Edit::WaveOmega(0.3), false);
        assert_eq!(s.sim().config().wave.schedule, w0);
        // What `dpLab.set` calls: the session itself refuses a locked (or hidden) key, naming why.
        for key in ["wave.omega", "estimator.washout_rad_s"] {
            let e = s.set(key, "0.05").expect_err("a locked key is refused");
            assert!(e.to_string().contains("locks it"), "{key}: {e}");
        }
        assert_eq!(s.sim().config().wave.schedule, w0);
        s.set("estimator.gain", "0.2").expect("a free key is set");
    }
    h.get_by_label("Leave the lesson").click();
    steps(&mut h, 2);
    assert!(h.state().lesson().is_none());
    {
        let s = h.state().session().borrow();
        assert_eq!(s.sim().config(), before.sim().config(), "the configuration as before the lesson");
        assert!(s.sim().time() >= before.sim().time(), "at its time");
    }
    assert!(last_report().locked.is_empty());
    assert!(
        !h.state().session().borrow().is_locked(dp_lab::sim::Key::WaveOmega),
        "the session's locks gone too"
    );
    h.get_by_label("Wave frequency ω").set_value_accesskit(0.3);
    steps(&mut h, 2);
    assert_eq!(omega(&h), Schedule::constant(0.3), "free again after the lesson");
}

#[test]
fn the_strip_steps_and_grades_through_its_buttons_at_every_screen_size() {
    for size in [[1280.0, 800.0], [1920.0, 1080.0], [1024.0, 768.0], [768.0, 1024.0], [390.0, 844.0]] {
        let mut h = harness_sized(Session::preset("paper1").expect("preset"), size);
        steps(&mut h, 2);
        h.state_mut().start_lesson(lesson()).expect("starts");
        steps(&mut h, 3);
        let r = last_report();
        let strip = r.lesson_strip.unwrap_or_else(|| panic!("{size:?}: no strip"));
        let watched = r.watched_plot.unwrap_or_else(|| panic!("{size:?}: the plot to watch is not drawn"));
        assert!(
            strip[0] >= 0.0 && strip[0] + strip[2] <= size[0] + 0.5,
            "{size:?}: the strip {strip:?} fits"
        );
        assert!(watched[3] >= 40.0, "{size:?}: the watched plot shows {watched:?}");
        {
            let app = h.state();
            let s = app.session().clone();
            run_to_pause(&mut s.borrow_mut());
        }
        if h.query_by_label("Your answer").is_none() {
            // Folded in the compact layouts.
            h.get_by_label("Why, the question, share").click();
            steps(&mut h, 2);
        }
        h.get_by_label("Your answer").click();
        steps(&mut h, 1);
        h.get_by_label("Your answer").type_text("0.3");
        steps(&mut h, 1);
        h.get_by_label("Check my answer").click();
        steps(&mut h, 2);
        assert!(h.query_by_label_contains("Not quite").is_some(), "{size:?}: graded wrong");
        h.state_mut().lesson_mut().expect("a lesson").answer = "0.455".into();
        h.get_by_label("Check my answer").click();
        steps(&mut h, 2);
        assert!(h.query_by_label("Right").is_some(), "{size:?}: graded right");
        h.get_by_label("Lesson next").click();
        steps(&mut h, 2);
        assert_eq!(h.state().lesson().map(|l| l.run.index()), Some(1), "{size:?}");
        assert_eq!(h.state().session().borrow().sim().time(), 60.0, "{size:?}: step 2 at the pause");
        h.get_by_label("Lesson back").click();
        steps(&mut h, 2);
        assert_eq!(h.state().session().borrow().sim().time(), 20.0, "{size:?}: step 1 again");
    }
}

#[test]
fn unix_seconds_read_as_their_calendar_date() {
    use dp_lab::app::share::files::iso_of_unix;
    assert_eq!(iso_of_unix(0), "1970-01-01T00:00:00Z");
    assert_eq!(iso_of_unix(1_798_305_000), "2026-12-26T17:10:00Z");
    assert_eq!(iso_of_unix(951_782_400), "2000-02-29T00:00:00Z");
}

fn export_notice(h: &Harness<'_, DpLabApp>) -> (String, bool) {
    h.state()
        .notices()
        .get(dp_lab::app::NoticeKind::Export)
        .map(|(m, e)| (m.to_string(), e))
        .unwrap_or_default()
}

#[test]
fn a_dropped_lesson_file_starts_and_a_hostile_one_is_refused_with_its_line_and_the_app_runs_on() {
    let mut h = harness_on(Session::preset("paper1").expect("preset"));
    steps(&mut h, 2);
    let step = "[[steps]]\nlink = \"preset=paper1\"\nfirst = \"a\"\nwhy = \"b\"\nplot = \"plot_thrust\"\n";
    let head = "title = \"t\"\naudience = \"a\"\n";
    let kp = "controller.kp=%5B%5B2.13e11,0,0%5D,%5B0,9.9e10,0%5D,%5B0,0,4.49e13%5D%5D";
    let hostile = [
        (format!("{head}{}", step.repeat(10_000)), "at most 50 steps"),
        (format!("title = \"t\"\naudience = \"{}\"\n{step}", "x".repeat(3 << 20)), "larger than"),
        (format!("{head}{step}colour = \"red\"\n"), "line 8"),
        (format!("{head}{step}pause_s = 31557600\n"), "pause_s"),
        (format!("{head}{step}checks = [\"mean(no_such_signal) over [0, 10) below 1 m\"]\n"), "not a signal"),
        (
            step.replace("preset=paper1", &format!("preset=paper1&{kp}"))
                .replace("[[steps]]\n", &format!("{head}[[steps]]\nstart_s = 190\n")),
            "diverged",
        ),
    ];
    for (i, (text, needle)) in hostile.iter().enumerate() {
        drop_file(&mut h, &format!("h{i}.toml"), text);
        steps(&mut h, 1);
        // A file too large to read is refused as a scenario would be; a lesson's own error is the
        // session's notice (`dpLab.state().notice`).
        let mut msg = h.state().session().borrow().notice().to_string();
        if msg.is_empty() {
            msg = export_notice(&h).0;
        }
        h.state().session().borrow_mut().set_notice("");
        assert!(msg.contains(&format!("h{i}.toml")) || msg.contains("not started"), "h{i}: {msg}");
        assert!(msg.contains(needle), "h{i}: {needle}: {msg}");
        assert!(h.state().lesson().is_none(), "h{i}: no lesson started");
    }
    // Still running: the session steps, and a good lesson opens the same way.
    h.state().session().borrow_mut().steps(10);
    drop_file(&mut h, "good.toml", LESSON);
    steps(&mut h, 2);
    assert!(h.state().lesson().is_some(), "{:?}", export_notice(&h));
    assert!(export_notice(&h).0.contains("Opened the lesson good.toml"));
}

#[test]
fn a_lesson_link_opens_its_lesson_and_answers_are_kept_as_csv() {
    let fragment = dp_lab::lesson::pack::link_of(LESSON);
    let mut h = harness_on(Session::preset("paper2").expect("preset"));
    steps(&mut h, 2);
    h.state_mut().open_lesson_link(&format!("#{fragment}"));
    steps(&mut h, 2);
    let lesson = h.state().lesson().map(|l| l.run.lesson().clone());
    assert_eq!(lesson, Some(lesson_of_link()), "the link's lesson runs");
    {
        let app = h.state();
        let s = app.session().clone();
        run_to_pause(&mut s.borrow_mut());
    }
    h.state_mut().lesson_mut().expect("a lesson").answer = "0.3, or so".into();
    h.get_by_label("Check my answer").click();
    steps(&mut h, 2);
    // "0.3, or so" is not a number: not judged, so not kept; a number is.
    assert_eq!(h.state().answers_csv(), "", "nothing judged yet");
    h.state_mut().lesson_mut().expect("a lesson").answer = "0.3".into();
    h.get_by_label("Check my answer").click();
    steps(&mut h, 2);
    let csv = h.state().answers_csv().to_string();
    assert_eq!(csv.lines().next(), Some(dp_lab::session::ANSWERS_CSV_HEADER));
    let row = csv.lines().nth(1).unwrap_or_default().to_string();
    assert!(row.starts_with("Locks,1,What is the sea's ω?,0.3,wrong,20"), "{row}");
    // A damaged link: a notice, no lesson, the app as it was.
    let mut h = harness_on(Session::preset("paper2").expect("preset"));
    steps(&mut h, 2);
    h.state_mut().open_lesson_link("#lesson=gA");
    steps(&mut h, 1);
    assert!(h.state().lesson().is_none());
    assert!(
        h.state()
            .notices()
            .get(dp_lab::app::NoticeKind::Startup)
            .is_some_and(|(m, e)| e && m.contains("damaged"))
    );
}

fn lesson_of_link() -> Lesson {
    lesson()
}

#[test]
fn every_built_in_lesson_and_all_their_steps_in_one_fit_a_safe_link() {
    use dp_lab::lesson::pack::{MAX_LINK_CHARS, link_of, text_of_link};
    // The steps of every built-in lesson, each different: a realistic mix of texts and checks.
    let mut steps = String::new();
    let mut n = 0;
    for (_, text) in dp_lab::experiments::LESSON_FILES {
        let link = link_of(text);
        assert!(link.len() <= MAX_LINK_CHARS, "{} characters", link.len());
        let body = &text[text.find("[[steps]]").unwrap_or(0)..];
        // The first step of each is a link (a `continue` must follow a step).
        steps.push_str(body);
        steps.push('\n');
        n += body.matches("[[steps]]").count();
    }
    let text = format!("title = \"All\"\naudience = \"a\"\n\n{steps}");
    let lesson = Lesson::parse(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(lesson.steps.len(), n);
    let link = link_of(&text);
    let per_step = link.len() as f64 / n as f64;
    println!(
        "lesson link: {n} steps, {} bytes of TOML, {} characters of link ({per_step:.0} a step): \
         {:.0} such steps fit in {MAX_LINK_CHARS}",
        text.len(),
        link.len(),
        MAX_LINK_CHARS as f64 / per_step
    );
    assert!(link.len() <= MAX_LINK_CHARS);
    let back = text_of_link(&link).expect("a lesson link").expect("reads");
    assert_eq!(Lesson::parse(&back).ok(), Some(lesson), "the link opens the same lesson");
}

#[test]
fn new_lesson_from_here_records_the_set_up_as_a_step_that_runs_as_it_was() {
    let mut h = harness_on(Session::preset("paper2").expect("preset"));
    steps(&mut h, 2);
    {
        let app = h.state();
        let s = app.session().clone();
        let mut s = s.borrow_mut();
        s.sim_mut().edit(Edit::WaveOmega(0.4)).expect("edit");
        s.start_compare(Edit::CorrectorMode(ModeSetting::Off)).expect("compare");
        s.steps(200);
        s.set_speed(0.0).expect("paused");
    }
    let recorded_at = h.state().session().borrow().sim().time();
    let a = h.state_mut().author_mut();
    a.open = true;
    a.draft.title = "Mine".into();
    a.texts.first = "Watch the thrust plot.".into();
    a.texts.why = "Because, \"quoted\" and\non two lines.".into();
    a.texts.question = "What changed?".into();
    a.locked = "wave.omega, nosuch.key".into();
    steps(&mut h, 2);
    h.get_by_label("Record this set-up as a step").click();
    steps(&mut h, 2);
    assert!(h.state_mut().author_mut().draft.is_empty(), "an unknown key is refused");
    assert!(h.state_mut().author_mut().message.as_ref().is_some_and(|(m, e)| *e && m.contains("nosuch.key")));
    h.state_mut().author_mut().locked = "wave.omega".into();
    h.get_by_label("Record this set-up as a step").click();
    steps(&mut h, 2);
    let lesson = h.state_mut().author_mut().draft.lesson().expect("the draft reads");
    assert_eq!(lesson.steps.len(), 1);
    assert_eq!(lesson.steps[0].controls.locked, [dp_lab::sim::Key::WaveOmega]);
    assert_eq!(lesson.steps[0].why, "Because, \"quoted\" and\non two lines.");
    // Run from elsewhere, the step opens where it was recorded: the same configuration, time and
    // compared run.
    let want = h.state().session().borrow().sim().config().clone();
    let mut s = Session::preset("paper1").expect("preset");
    let _run = LessonRun::start(lesson, &mut s).expect("starts");
    assert_eq!((s.sim().config(), s.sim().time()), (&want, recorded_at));
    assert!(s.compare().is_some_and(|c| c.difference() == &Edit::CorrectorMode(ModeSetting::Off)));
}
