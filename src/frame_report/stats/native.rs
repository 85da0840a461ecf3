//! The frame statistics natively: `Instant` for the clock, each line printed on stderr (what
//! scripts/window-check.sh and `DP_LAB_FRAME_STATS=1` read).

/// Seconds since the first call, on `Instant`'s monotonic clock.
pub fn clock_s() -> f64 {
    static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
    START.get_or_init(std::time::Instant::now).elapsed().as_secs_f64()
}

/// Prints a finished line on stderr.
pub fn publish(line: &str) {
    eprintln!("{line}");
}
