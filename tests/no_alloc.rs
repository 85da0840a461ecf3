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
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        for _ in 1..20_000 {
            sim.step().expect("step");
        }
        let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
        assert_eq!(during, 0, "{sea:?}: {during} heap allocations in 19 999 steps");
        assert!(sim.history().len() == 4096 && sim.stats().retunes > 19_000);
        assert_eq!(sim.last_sample().map(|s| s.w_true), Some(0.3), "the sea (its peak) moved");
    }
}
