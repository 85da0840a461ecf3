//! A simulation step does not touch the heap (the history ring and event queue are pre-sized), nor
//! does an evaluation of the frequency response G(jω) or a Welch PSD with its buffers made. Allocations are counted per thread, so that
//! the test harness' own (it records a finished test while another one runs) do not count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use dp_lab::sim::closed_loop::ClosedLoop;
use dp_lab::sim::frequency_response::WaveToThrustResponse;
use dp_lab::sim::psd::Welch;
use dp_lab::sim::{CorrectorMode, ScenarioConfig, Simulation};

struct Counting;

thread_local! {
    /// Allocations made by this thread (const-initialised, no destructor: usable in the allocator).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: forwards to the system allocator; only counts.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

// One test function: the counter is global, and a second test running in parallel would count
// its allocations into this one's.
#[test]
fn steps_do_not_allocate_in_any_phase_of_paper2_regular_or_irregular() {
    // The irregular case: paper2's schedule (0.455 → 0.3 at 300 s) in a JONSWAP sea, whose
    // components are rebuilt for the new peak in the buffer they already have.
    let irregular = ScenarioConfig::paper2().with_set("wave.spectrum", "jonswap").expect("valid");
    // The limited thrusters with their lag.
    let mut limited = ScenarioConfig::paper2();
    limited.thrusters.model = dp_lab::sim::thrusters::ThrusterModel::Limited;
    limited.thrusters.time_constant = 2.0;
    for c in [ScenarioConfig::paper2(), irregular, limited] {
        let sea = (c.wave.spectrum, c.thrusters.model);
        let mut sim = Simulation::with_history(c, 4096).expect("sim");
        sim.step().expect("first step");
        let before = allocations();
        for _ in 1..20_000 {
            sim.step().expect("step");
        }
        let during = allocations() - before;
        assert_eq!(during, 0, "{sea:?}: {during} heap allocations in 19 999 steps");
        assert!(sim.history().len() == 4096 && sim.stats().retunes > 19_000);
        assert_eq!(sim.last_sample().map(|s| s.w_true), Some(0.3), "the sea (its peak) moved");
    }
}

#[test]
fn the_frequency_response_does_not_allocate_per_frequency() {
    let model = ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("model");
    let g = WaveToThrustResponse::for_mode(&model, CorrectorMode::Dynamical, 0.455, 0.5).expect("G");
    let before = allocations();
    let mut sum = 0.0;
    for k in 0..200 {
        sum += g.at(0.05 + 0.01 * f64::from(k)).map_or(0.0, |m| m[(0, 0)].norm());
    }
    let during = allocations() - before;
    assert_eq!(during, 0, "{during} heap allocations in 200 evaluations of G(jω)");
    assert!(sum > 0.0);
}

#[test]
fn a_welch_psd_does_not_allocate_once_planned() {
    let mut welch = Welch::new(2048, 0.05).expect("welch");
    let x: Vec<f64> = (0..8192).map(|n| (0.02 * f64::from(n)).sin()).collect();
    let mut out = vec![0.0; welch.bins()];
    let before = allocations();
    let segments = welch.psd(&x, &mut out);
    let during = allocations() - before;
    assert_eq!(during, 0, "{during} heap allocations in one PSD");
    assert_eq!(segments, 7);
}

#[test]
fn steps_do_not_allocate_with_the_optimal_allocation_and_failures_coming_and_going() {
    let c = ScenarioConfig::paper1()
        .with_set("thrusters.model", "limited")
        .and_then(|c| c.with_set("thrusters.allocation", "optimal"))
        .and_then(|c| {
            c.with_set("thrusters.failures", r#"[[10, 5, "stuck"], [20, 1, "off"], [30, 5, "restore"]]"#)
        })
        .expect("valid");
    let mut sim = Simulation::with_history(c, 4096).expect("sim");
    sim.step().expect("first step");
    let before = allocations();
    for _ in 1..1000 {
        sim.step().expect("step");
    }
    let during = allocations() - before;
    assert_eq!(during, 0, "{during} heap allocations in 999 steps with three failure events");
    assert_eq!(sim.events().count(), 3);
}
