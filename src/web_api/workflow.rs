//! The teacher's workflow through `window.dpLab`: share links, exports, imports, and what the
//! app's last frame laid out. An export is a request that the session holds and the app carries
//! out at its next frame (a PNG needs the frame's screenshot); the API builds no GUI type.

use wasm_bindgen::prelude::*;

use super::DpLab;
use super::args::{done, short, text_arg, tidy};
use crate::export::ExportKind;

#[wasm_bindgen]
impl DpLab {
    /// The share link of the current scenario: the page's address and `#fragment` (only the keys
    /// that differ from the preset, and the speed when it is not 1×); with `true`, also `t=`.
    pub fn link(&self, with_time: JsValue) -> String {
        let with_time = with_time.as_bool().unwrap_or(false);
        let out = self.with(|s| s.link(with_time));
        match out {
            Ok(fragment) => {
                let base = web_sys::window()
                    .and_then(|w| w.location().href().ok())
                    .map(|h| crate::link::address_of(&h).to_string())
                    .unwrap_or_default();
                format!("{base}#{fragment}")
            }
            Err(e) => e,
        }
    }

    /// Opens a share link (a whole URL, `#fragment` or a bare fragment) in the running page;
    /// returns "" or the notice naming each bad key (the link is then open without them).
    pub fn open(&self, text: JsValue) -> String {
        let text = match text_arg(&text, "open", "link") {
            Ok(t) => t,
            Err(e) => return e,
        };
        let out = self.with(|s| s.open_link(&text));
        tidy(out.unwrap_or_else(|e| e), &[&text])
    }

    /// Asks the app to export as its Share menu does (`csv` the plotted window, `csv_all`, `toml`,
    /// `png`): the browser downloads the file at the next frame. Returns "" or the error.
    pub fn export(&self, kind: JsValue) -> String {
        let name = match text_arg(&kind, "export", "kind") {
            Ok(k) => k,
            Err(e) => return e,
        };
        let Some(kind) = ExportKind::parse(&name) else {
            return format!(
                "error: export: kind must be one of {}, got {:?}",
                ExportKind::NAMES.join(", "),
                short(&name)
            );
        };
        done(self.with(|s| s.request_export(kind)), &[])
    }

    /// What the app's last frame laid out, as JSON: `{layout: "wide" | "landscape" | "portrait",
    /// window, run_button: [x, y, w, h], plots: [x, y, w, h]}` in CSS px (the tablet checks).
    #[cfg(feature = "gui")]
    pub fn layout(&self) -> String {
        crate::frame_report::published::report_json()
    }

    /// The text the app's last frame painted, as JSON: `{frame, pixels_per_point, rows: [{text,
    /// rect: [x, y, w, h] in points, colors: [[r, g, b, a]] premultiplied, size}]}` (the contrast
    /// check). The first call starts the reports: it answers `{"frame": 0, …}`, and from the next
    /// frame on every frame reports its text.
    #[cfg(feature = "gui")]
    pub fn texts(&self) -> String {
        crate::frame_report::published::want_texts();
        crate::frame_report::published::texts_json()
    }

    /// The app's frame times over its last 2 s of frames, as the native `DP_LAB_FRAME_STATS=1`
    /// prints them: `"frame stats: t_sim=… fps=… ui_ms_mean=… cpu_ms_mean=… …"` (the fields are
    /// documented in `frame_report::stats`); "" before the first 2 s.
    #[cfg(feature = "gui")]
    #[wasm_bindgen(js_name = frameStats)]
    pub fn frame_stats(&self) -> String {
        crate::frame_report::published::stats_line()
    }

    /// The static capability rose of the thrusters now, as the Capability panel draws it, as
    /// JSON: `{allocation, theta_deg, intact_n, worst_n, now_n, summary: {bow_intact_n,
    /// all_round_intact_n, bow_worst_failure_n, all_round_worst_failure_n}, dynamic}` (every
    /// 10°, N); `dynamic` the dynamic rose's state ([`crate::session::Session::rose_report`]) or null.
    pub fn capability(&self) -> String {
        use crate::sim::capability::{DIRECTIONS, StaticRose, directions, rose_now};
        let rose = self.with(|s| {
            let dynamic = s.rose_report();
            let sim = s.sim();
            let th = &sim.model().thrusters;
            let theta = directions(DIRECTIONS);
            let roses = StaticRose::new(th, th.allocation, &theta);
            let now = rose_now(th, &sim.thruster_states(), &theta);
            serde_json::json!({
                "allocation": th.allocation.name(),
                "theta_deg": theta,
                "intact_n": roses.intact_n,
                "worst_n": roses.worst_n,
                "now_n": now,
                "summary": roses.summary(),
                "dynamic": dynamic,
            })
            .to_string()
        });
        rose.unwrap_or_else(|e| format!("error: capability: {e}"))
    }

    /// Imports a TOML scenario (as exported, or partial over paper1) and restarts on it; returns
    /// "" or the error naming the key and line.
    pub fn import_toml(&self, text: JsValue) -> String {
        let text = match text_arg(&text, "import_toml", "text") {
            Ok(t) => t,
            Err(e) => return e,
        };
        done(self.with(|s| s.import_toml(&text)), &[])
    }
}
