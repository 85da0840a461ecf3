//! A simulation step does not touch the heap (the history ring and event queue are pre-sized).
#![cfg(not(target_arch = "wasm32"))]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use dp_lab::sim::{ScenarioConfig, Simulation};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator; only counts.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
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

#[test]
fn steps_do_not_allocate_in_any_phase_of_paper2() {
    // paper2 has every phase: astatic, switch, set-point change, ω change, noise, re-tuning.
    let mut sim = Simulation::with_history(ScenarioConfig::paper2(), 4096).expect("sim");
    sim.step().expect("first step");
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 1..20_000 {
        sim.step().expect("step");
    }
    let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(during, 0, "{during} heap allocations in 19 999 steps");
    assert!(sim.history().len() == 4096 && sim.stats().retunes > 19_000);

    // The same with the limited thrusters and their lag (in this test, not a second one: the
    // counter is global and tests run in parallel).
    let mut c = ScenarioConfig::paper2();
    c.thrusters.model = dp_lab::sim::thrusters::ThrusterModel::Limited;
    c.thrusters.time_constant = 2.0;
    let mut sim = Simulation::with_history(c, 4096).expect("sim");
    sim.step().expect("first step");
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 1..20_000 {
        sim.step().expect("step");
    }
    let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(during, 0, "limited with lag: {during} heap allocations in 19 999 steps");
}
