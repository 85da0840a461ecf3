//! A run snapshotted at a time and restored steps on as the run that never was, to the last bit.

use super::Simulation;
use crate::edit::Edit;
use crate::sample::Sample;
use crate::scenario::{ModeSetting, ScenarioConfig};
use crate::signals::SIGNALS;
use crate::thrusters::FailureKind;

/// What a test does to a run between two steps (a student's action).
#[derive(Clone, Copy)]
enum Action {
    Mode(ModeSetting),
    FailThruster(u32),
    Noise(f64),
}

/// Every logged signal's bits, and t's.
fn bits(s: &Sample) -> Vec<u64> {
    std::iter::once(s.t.to_bits()).chain(SIGNALS.iter().map(|g| (g.read)(s).to_bits())).collect()
}

/// Steps `sim` to step `to`, doing each action at its step; returns every sample's bits.
fn drive(sim: &mut Simulation, to: u64, actions: &[(u64, Action)]) -> Vec<Vec<u64>> {
    let mut out = Vec::new();
    while sim.step_index() < to {
        let k = sim.step_index();
        for (_, a) in actions.iter().filter(|(at, _)| *at == k) {
            match *a {
                Action::Mode(m) => sim.edit(Edit::CorrectorMode(m)).expect("a mode"),
                Action::FailThruster(n) => sim.fail_thruster(n, FailureKind::Off).expect("a failure"),
                Action::Noise(v) => sim.edit(Edit::WaveNoise(v)).expect("a noise level"),
            }
        }
        out.push(bits(&sim.step().expect("no divergence")));
    }
    out
}

/// A run snapshotted at each of `at` steps and restored onto its configuration then steps on, to
/// `to`, with every sample the run never snapshotted has, bit for bit, and ends in its state.
fn restored_runs_step_on_as_the_run(
    config: &ScenarioConfig,
    capacity: usize,
    at: &[u64],
    to: u64,
    actions: &[(u64, Action)],
) {
    let mut whole = Simulation::with_history(config.clone(), capacity).expect("a run");
    let samples = drive(&mut whole, to, actions);
    for &k in at {
        let mut sim = Simulation::with_history(config.clone(), capacity).expect("a run");
        drive(&mut sim, k, actions);
        let snapshot = sim.snapshot();
        let mut restored =
            Simulation::restore(sim.config().clone(), &snapshot).expect("its own configuration");
        assert!(restored.snapshot() == snapshot, "restored at step {k}: the same state");
        assert_ne!(restored.history().run_id(), sim.history().run_id(), "a new run for the plots' caches");
        let after = drive(&mut restored, to, actions);
        let first_diff = after.iter().zip(&samples[k as usize..]).position(|(a, b)| a != b);
        assert_eq!(first_diff, None, "snapshot at step {k}: the first sample that differs after it");
        assert_eq!(after.len(), samples.len() - k as usize);
        assert!(restored.snapshot() == whole.snapshot(), "snapshot at step {k}: the same run at step {to}");
    }
}

#[test]
fn paper2_restored_mid_run_steps_on_bit_for_bit() {
    // paper2: the noise's generator, the mode switch at 200 s (the event at step 4000), ω's
    // change at 300 s and the set-point's at 500 s pending at most of these times.
    let at = [0, 1, 3999, 4000, 4001, 5000, 6001];
    restored_runs_step_on_as_the_run(&ScenarioConfig::paper2(), super::DEFAULT_HISTORY, &at, 10_400, &[]);
}

#[test]
fn a_wave_filter_run_with_edits_and_a_failure_in_a_wrapped_history_steps_on_bit_for_bit() {
    // An irregular sea (its components rebuilt for the peak they were built for), a live switch to
    // the wave filter at 50 s, a thruster failed at 80 s (a failure row and the allocation without
    // it), a noise edit at 100 s (an edit event, carried as its text), and a history of 1500
    // samples that wraps at 75 s.
    let actions = [
        (1000, Action::Mode(ModeSetting::WaveFilter)),
        (1600, Action::FailThruster(2)),
        (2000, Action::Noise(0.1)),
    ];
    let at = [800, 1000, 1001, 1601, 2400];
    restored_runs_step_on_as_the_run(&ScenarioConfig::jonswap(), 1500, &at, 3200, &actions);
    // The wave filter from t = 0 (its states made at the first step).
    let mut c = ScenarioConfig::paper1();
    c.corrector.mode = ModeSetting::WaveFilter;
    restored_runs_step_on_as_the_run(&c, 4000, &[0, 1, 2500], 4000, &[]);
}

#[test]
fn a_snapshot_is_restored_only_onto_its_configuration() {
    let mut sim = Simulation::new(ScenarioConfig::paper1()).expect("paper1");
    for _ in 0..100 {
        sim.step().expect("step");
    }
    let snapshot = sim.snapshot();
    let e = Simulation::restore(ScenarioConfig::paper2(), &snapshot).expect_err("another scenario");
    assert!(e.to_string().contains("another configuration"), "{e}");
    assert!(e.to_string().contains("name = \"paper1\""), "names the first line that differs: {e}");
    let mut noisy = ScenarioConfig::paper1();
    noisy.wave.noise = 0.25;
    let e = Simulation::restore(noisy, &snapshot).expect_err("one setting differs");
    assert!(e.to_string().contains("noise = 0.25"), "{e}");
    let e =
        Simulation::restore(ScenarioConfig::paper1(), &snapshot[..snapshot.len() - 3]).expect_err("short");
    assert!(e.to_string().contains("truncated"), "{e}");
    let e = Simulation::restore(ScenarioConfig::paper1(), b"{\"t\": 5}").expect_err("not a snapshot");
    assert!(e.to_string().contains("not a DP Lab snapshot"), "{e}");
    let mut long = snapshot.clone();
    long.extend_from_slice(&[0; 8]);
    assert!(Simulation::restore(ScenarioConfig::paper1(), &long).is_err(), "bytes after its end");
}

#[test]
fn a_diverged_run_stays_diverged_when_restored() {
    for quantity in [SIGNALS[4].name, crate::closed_loop::STATE_NAMES[30]] {
        let mut sim = Simulation::new(ScenarioConfig::paper1()).expect("paper1");
        sim.step().expect("step");
        let error =
            crate::error::SimError::OutOfBounds { t: 0.05, step: 1, quantity, value: 3e12, bound: 1e12 };
        sim.error = Some(error.clone());
        let mut restored =
            Simulation::restore(sim.config().clone(), &sim.snapshot()).expect("its configuration");
        assert_eq!(restored.error(), Some(&error));
        assert_eq!(restored.step(), Err(error), "it steps no more");
    }
}
