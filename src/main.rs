//! DP Lab, the GUI: boots the eframe app natively or in the browser. Nothing else lives here; the
//! app is [`dp_lab::app::DpLabApp`].
//!
//! Natively it opens what the command line asks for, the same as a share link:
//!
//! ```text
//! dp-lab --scenario paper2 --set wave.noise=0.2 --set corrector.mode=fixed
//! dp-lab 'https://…/#preset=paper2&wave.omega=0.3&t=250'      (or just '#preset=…', 'preset=…')
//! ```
//!
//! A bad `--scenario`/`--set` stops with a message naming the key (exit 2); a bad link opens its
//! preset with a notice in the window (as in the browser), also printed on stderr.
//!
//! Native only, for measurements and demos: `DP_LAB_SPEED` (`0`, `0.25`, `1`, `10`, `100`, `max`),
//! `DP_LAB_WINDOW` (`30`, `100`, `300`, `all`), `DP_LAB_PRESET` (`paper1`, `paper2`, `jonswap`) and
//! `DP_LAB_VIEW` (`plots`, `response`: the middle of the window) override the saved state at start-up, and `DP_LAB_FRAME_STATS=1` prints frame times to stderr every 2 s
//! of wall time and when the history becomes full (the line's format: `dp_lab::frame_report::stats`).

#![cfg_attr(not(debug_assertions), windows_subsystem = "windows")] // no console window on Windows

// One boot per platform, with the same names (`main`, `Exit`): `boot/native.rs` (the command
// line, the environment's overrides, eframe's native window) and `boot/web.rs` (the page's
// runners and `window.dpLab`).
#[cfg(not(target_arch = "wasm32"))]
#[path = "boot/native.rs"]
mod boot;
#[cfg(target_arch = "wasm32")]
#[path = "boot/web.rs"]
mod boot;

fn main() -> boot::Exit {
    boot::main()
}
