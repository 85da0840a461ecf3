//! The frame statistics in the page: `performance.now()` for the clock (`Instant::now` panics on
//! wasm32-unknown-unknown); a line is only kept, for `dpLab.frameStats()` (the page has no stderr).

/// Seconds since the page's time origin, from `performance.now()` (0 without a `performance`).
pub fn clock_s() -> f64 {
    web_sys::window().and_then(|w| w.performance()).map_or(0.0, |p| p.now() / 1e3)
}

/// Nothing more to do with a finished line in the page: `published` keeps it as the last line.
pub fn publish(_line: &str) {}
