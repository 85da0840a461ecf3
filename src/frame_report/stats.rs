//! Frame-time statistics: natively on stderr (`DP_LAB_FRAME_STATS=1`), in the page always, read
//! by `dpLab.frameStats()` (the last line; `web/trace.mjs` prints it beside the browser's trace).
//!
//! One line per [`FrameStats::EVERY_S`] of wall time, whatever the frame rate (a slow machine
//! under software GL draws a few frames a second, so a line every N frames could take a minute),
//! plus one line in the frame in which the history ring becomes full. The line is `key=value`
//! fields after `frame stats:`, so that a script can wait for a state (`full=1`, `t_sim`):
//!
//! ```text
//! frame stats: t_sim=812.3 samples=65536 full=1 frames=14 fps=7.0 ui_ms_mean=13.02 ui_ms_max=15.40 frame_ms_mean=142.86 advance_ms_mean=2.10 plots_ms_mean=4.20 cpu_ms_mean=40.11 steps_per_frame=500.0 speed=inf
//! ```
//!
//! - `t_sim`: simulated time \[s\]; `samples`: samples in the history; `full`: the ring is full.
//! - `frames`, `fps`: frames drawn in this window and their rate over its wall time.
//! - `ui_ms_mean`, `ui_ms_max`: the app's `ui()` (the frame logic and the panels' UI).
//! - `frame_ms_mean`: the wall time from one frame to the next (`ui()` plus egui's tessellation,
//!   the GL painting and the buffer swap).
//! - `advance_ms_mean`: the simulation's steps inside `ui()`; `plots_ms_mean`: the middle of the
//!   window inside `ui()` (the time plots with their decimation and simplification, or the
//!   frequency response with its spectra); `cpu_ms_mean`: eframe's
//!   `cpu_usage` (`ui()` plus tessellation and painting, without the swap). In the page the
//!   painting is WebGL calls queued for the GPU process: what it costs there is in the trace.

use crate::session::Session;

// What the platforms do differently, with the same names: `stats/native.rs` (`Instant`, the
// line on stderr) and `stats/web.rs` (wasm32: `performance.now()`, the line kept for
// `dpLab.frameStats()` only).
#[cfg(not(target_arch = "wasm32"))]
#[path = "stats/native.rs"]
mod platform;
#[cfg(target_arch = "wasm32")]
#[path = "stats/web.rs"]
mod platform;

/// Seconds on a monotonic clock: `Instant` natively (from the first call), `performance.now()`
/// in the page (`Instant::now` panics on wasm32-unknown-unknown).
pub fn clock_s() -> f64 {
    platform::clock_s()
}

/// Frame-time statistics over the current wall-time window.
#[derive(Debug)]
pub struct FrameStats {
    /// [`clock_s`] at the window's start \[s\].
    window_start: f64,
    frames: u32,
    ui_s: f64,
    ui_max_s: f64,
    advance_s: f64,
    plots_s: f64,
    cpu_s: f64,
    cpu_frames: u32,
    steps: usize,
    /// The history was full at the last frame: a line is printed when it becomes full.
    was_full: bool,
}

impl Default for FrameStats {
    fn default() -> Self {
        Self::starting_at(clock_s())
    }
}

impl FrameStats {
    /// The wall time between two lines \[s\].
    pub const EVERY_S: f64 = 2.0;

    fn starting_at(window_start: f64) -> Self {
        Self {
            window_start,
            frames: 0,
            ui_s: 0.0,
            ui_max_s: 0.0,
            advance_s: 0.0,
            plots_s: 0.0,
            cpu_s: 0.0,
            cpu_frames: 0,
            steps: 0,
            was_full: false,
        }
    }

    /// Adds the time of the middle of the window (plots or frequency response) to this frame's.
    pub fn add_plots(&mut self, s: f64) {
        self.plots_s += s;
    }

    /// Records one frame: its `ui()` time, the part of it spent advancing the simulation, eframe's
    /// CPU time of the previous frame and the steps taken. Prints a line when the window is over
    /// or the history has just become full.
    pub fn record(&mut self, ui_s: f64, advance_s: f64, cpu: Option<f32>, steps: usize, session: &Session) {
        self.frames += 1;
        self.ui_s += ui_s;
        self.ui_max_s = self.ui_max_s.max(ui_s);
        self.advance_s += advance_s;
        if let Some(c) = cpu {
            self.cpu_s += f64::from(c);
            self.cpu_frames += 1;
        }
        self.steps += steps;
        let history = session.sim().history();
        let full = history.len() >= history.capacity();
        let now = clock_s();
        let became_full = full && !self.was_full;
        self.was_full = full;
        if became_full || now - self.window_start >= Self::EVERY_S {
            let line = self.line(now, session);
            platform::publish(&line);
            super::published::publish_stats_line(line);
            *self = Self { was_full: full, ..Self::starting_at(now) };
        }
    }

    /// The line for the window ending at `now` (a [`clock_s`] time).
    fn line(&self, now: f64, session: &Session) -> String {
        let wall_s = (now - self.window_start).max(1e-9);
        let n = f64::from(self.frames.max(1));
        let history = session.sim().history();
        format!(
            "frame stats: t_sim={:.1} samples={} full={} frames={} fps={:.1} ui_ms_mean={:.2} ui_ms_max={:.2} \
             frame_ms_mean={:.2} advance_ms_mean={:.2} plots_ms_mean={:.2} cpu_ms_mean={:.2} steps_per_frame={:.1} \
             speed={}",
            session.sim().time(),
            history.len(),
            u8::from(self.was_full),
            self.frames,
            f64::from(self.frames) / wall_s,
            1e3 * self.ui_s / n,
            1e3 * self.ui_max_s,
            1e3 * wall_s / n,
            1e3 * self.advance_s / n,
            1e3 * self.plots_s / n,
            1e3 * self.cpu_s / f64::from(self.cpu_frames.max(1)),
            self.steps as f64 / n,
            session.speed()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_has_the_documented_fields_in_order() {
        let session = Session::preset("paper1").expect("paper1 is a valid preset");
        let start = clock_s();
        let mut stats = FrameStats::starting_at(start);
        stats.frames = 4;
        stats.ui_s = 0.004;
        stats.ui_max_s = 0.002;
        let line = stats.line(start + 2.0, &session);
        let keys: Vec<&str> = line
            .trim_start_matches("frame stats: ")
            .split(' ')
            .map(|kv| kv.split('=').next().unwrap_or_default())
            .collect();
        assert_eq!(
            keys,
            [
                "t_sim",
                "samples",
                "full",
                "frames",
                "fps",
                "ui_ms_mean",
                "ui_ms_max",
                "frame_ms_mean",
                "advance_ms_mean",
                "plots_ms_mean",
                "cpu_ms_mean",
                "steps_per_frame",
                "speed"
            ]
        );
        assert!(
            line.contains(" frames=4 fps=2.0 ui_ms_mean=1.00 ui_ms_max=2.00 frame_ms_mean=500.00 "),
            "{line}"
        );
        assert!(line.contains(" full=0 "), "{line}");
    }
}
