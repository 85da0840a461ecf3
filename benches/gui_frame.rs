//! Criterion benchmark of one GUI frame (the target: `ui()` ≤ 4 ms at 100×): the app in an
//! egui_kittest harness at 1280×800, paper1 running at 100× with a full history (65 536 samples,
//! the ring's capacity), the whole-run window and every view open (time plots, ω̂ plot, vessel
//! map, thrusters, Try this, the frequency response with its spectra). A frame is one
//! `Harness::step`: the app's `update` (what `DP_LAB_FRAME_STATS` calls `ui()`) plus egui's own
//! layout of the frame, without rendering. The harness' frame time is 1/22 s, the frame rate of
//! the software-rendered window under Xvfb, so a frame advances the run by about 90 steps as
//! there. Run: `cargo bench --bench gui_frame`.
#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use std::cell::RefCell;
use std::rc::Rc;

use criterion::{Criterion, criterion_group, criterion_main};
use dp_lab::app::state::{PanelToggles, TimeWindow};
use dp_lab::app::{DpLabApp, SharedSession};
use dp_lab::session::Session;
use egui_kittest::Harness;

const FRAME_S: f32 = 1.0 / 22.0;

fn harness(window: TimeWindow, compare: bool) -> Harness<'static, DpLabApp> {
    let mut session = Session::preset("paper1").expect("the preset");
    if compare {
        session
            .start_compare(dp_lab::sim::Edit::CorrectorMode(dp_lab::sim::scenario::ModeSetting::WaveFilter))
            .expect("a valid difference");
    }
    // Fill the history ring: paper1 is 20 000 steps, so go on past t_end as the app does.
    let cap = session.sim().history().capacity();
    session.steps(cap + 100);
    let shared: SharedSession = Rc::new(RefCell::new(session));
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .with_step_dt(FRAME_S)
        .build_eframe(move |cc| DpLabApp::from_session(cc, shared));
    {
        let app = h.state_mut();
        let ui = app.ui_state_mut();
        ui.window = window;
        ui.panels =
            PanelToggles { controls: true, side: true, markers: true, frequency_plot: true, response: false };
        app.session().borrow_mut().set_speed(100.0).expect("100× is a speed");
    }
    // A few frames so that every cache (Bode curves, decimation, fonts) is warm.
    for _ in 0..10 {
        h.step();
    }
    h
}

fn frame(c: &mut Criterion) {
    let mut group = c.benchmark_group("gui frame at 100x, full history, every view open");
    group.sample_size(30);
    for (name, window, compare) in [
        ("whole-run window", TimeWindow::All, false),
        ("300 s window", TimeWindow::S300, false),
        ("whole-run window, Compare on (wave filter)", TimeWindow::All, true),
    ] {
        let mut h = harness(window, compare);
        group.bench_function(name, |b| b.iter(|| h.step()));
    }
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
