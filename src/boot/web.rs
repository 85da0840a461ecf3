//! The page: eframe's `WebRunner` on `#the_canvas_id`, `window.dpLab`, and the recovery from an
//! internal error (see `dp_lab::web_api`).
//!
//! A panic on wasm32 never returns, so after one `std::panic::set_hook` (which eframe's
//! `WebRunner::new()` calls) aborts. The runners are therefore all made at start-up, before
//! anything can panic: [`RUNNER_POOL`] of them, each one's panic hook taken back and handed to
//! `web_api::install_panic_hook`, which calls only the active runner's. A restart after a panic in
//! a `dpLab` call reuses the (intact) runner; after a panic in a frame the runner is dead (its
//! state stays borrowed, so even `destroy()` would panic) and the next fresh one starts, on a fresh
//! canvas. The dead one unsubscribes its events by itself (eframe does so after a panic); its app
//! (and the stuck session it holds) is not freed.

use std::cell::RefCell;
use std::rc::Rc;

use dp_lab::web_api::{self, FaultOrigin, SharedSession};
use eframe::wasm_bindgen::JsCast as _;

/// The canvas id, as in index.html.
const CANVAS_ID: &str = "the_canvas_id";
/// Runners made at start-up: the first, and one for each restart after a panic in a frame.
const RUNNER_POOL: usize = 16;

thread_local! {
    static RUNNERS: RefCell<Runners> = const { RefCell::new(Runners { pool: Vec::new(), active: 0 }) };
}

struct Runners {
    pool: Vec<eframe::WebRunner>,
    active: usize,
}

/// What `main` returns in the page: nothing (the runners go on after it, in the browser's
/// event loop).
pub type Exit = ();

/// Makes the runners, installs the panic hook and starts the first runner on the canvas.
pub fn main() -> Exit {
    mark("dp-lab-main");
    // Redirect `log` messages to the browser console.
    eframe::WebLogger::init(log::LevelFilter::Info).ok();

    let mut pool = Vec::with_capacity(RUNNER_POOL);
    let mut hooks = Vec::with_capacity(RUNNER_POOL);
    for _ in 0..RUNNER_POOL {
        pool.push(eframe::WebRunner::new());
        hooks.push(std::panic::take_hook());
    }
    web_api::install_panic_hook(hooks);
    web_api::set_active_runner(0);
    let first = pool[0].clone();
    RUNNERS.with(|r| r.borrow_mut().pool = pool);
    web_api::set_restarter(Rc::new(restart));

    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        log::error!("DP Lab: no document to start in");
        return;
    };
    let canvas = match document.get_element_by_id(CANVAS_ID) {
        Some(element) => match element.dyn_into::<web_sys::HtmlCanvasElement>() {
            Ok(canvas) => canvas,
            Err(_) => return start_failed("#the_canvas_id is not a canvas"),
        },
        None => return start_failed("no element #the_canvas_id in the page"),
    };
    start(first, canvas, None);
}

/// Starts the app on `runner`: on `session` (a restart), or restored from storage (the first
/// start, which also installs `window.dpLab`).
fn start(runner: eframe::WebRunner, canvas: web_sys::HtmlCanvasElement, session: Option<SharedSession>) {
    let first = session.is_none();
    prepare_context(&canvas);
    wasm_bindgen_futures::spawn_local(async move {
        let start_result = runner
            .start(
                canvas,
                // No dithering: it adds noise to every pixel's colour against banding in
                // gradients, and the app draws flat colours. Without a GPU that is a cost per
                // pixel: 2.5 ms a screen's worth of fills in SwiftShader (`web/trace.mjs`).
                eframe::WebOptions { dithering: false, ..Default::default() },
                Box::new(move |cc| {
                    mark("dp-lab-context");
                    let app = match session {
                        Some(session) => dp_lab::app::DpLabApp::from_session(cc, session),
                        None => {
                            let app = dp_lab::app::DpLabApp::new(cc);
                            // `window.dpLab` acts on the very session the app runs.
                            if let Err(e) = web_api::DpLab::install_on_window(app.session().clone()) {
                                log::error!("cannot install window.dpLab: {e:?}");
                            }
                            app
                        }
                    };
                    mark("dp-lab-app");
                    Ok(Box::new(app))
                }),
            )
            .await;
        match (start_result, first) {
            // The spinner stays until the first painted frame (`frame_ended` in `src/app/platform/web.rs`).
            (Ok(()), true) => log::info!("DP Lab started"),
            (Ok(()), false) => log::info!("DP Lab restarted"),
            (Err(e), true) => start_failed(&format!("{e:?}")),
            (Err(e), false) => {
                web_api::record_fault(format!("the restart failed: {e:?}"), FaultOrigin::Other);
            }
        }
    });
}

/// `performance.mark(name)`: the start-up's milestones, read by the browser suite
/// (`load-and-run.spec.mjs`) beside the wasm's fetch (Resource Timing) and `dp-lab-first-frame`:
/// `dp-lab-main` when the module is fetched, compiled and instantiated and `main` runs,
/// `dp-lab-context` when eframe has its WebGL painter, `dp-lab-app` when the app is made.
fn mark(name: &str) {
    if let Some(p) = web_sys::window().and_then(|w| w.performance()) {
        let _ = p.mark(name);
    }
}

/// Makes the canvas's WebGL context before eframe asks for it, with the attributes egui needs.
/// eframe asks without attributes, so WebGL's defaults would apply: 4× multisampling and a
/// depth buffer. egui uses neither (it anti-aliases its shapes by feathering their edges and
/// draws in order), but on a machine without a GPU the browser rasterises every sample on the
/// CPU: in headless Chromium with SwiftShader at 1280×800 the page drew 5.3 frames/s with
/// them and 13.3 without (`web/trace.mjs`). A canvas has one context: eframe's later
/// `getContext` returns this one. WebGL 1 is prepared only where WebGL 2 is missing, so that
/// eframe's own fallback finds it.
fn prepare_context(canvas: &web_sys::HtmlCanvasElement) {
    let attributes = web_sys::WebGlContextAttributes::new();
    attributes.set_antialias(false);
    attributes.set_depth(false);
    attributes.set_stencil(false);
    let made = |kind| canvas.get_context_with_context_options(kind, &attributes).ok().flatten().is_some();
    if !made("webgl2") && !made("webgl") {
        log::warn!("DP Lab: no WebGL context with the preferred attributes; eframe asks for its own");
    }
}

/// `dpLab.restart()`: a fresh app on `session`, on the same runner if it is intact, else on
/// the next fresh one; always on a fresh canvas.
fn restart(session: SharedSession, fault: Option<FaultOrigin>) -> Result<(), String> {
    let runner = RUNNERS.with(|r| {
        let mut r = r.borrow_mut();
        if !matches!(fault, None | Some(FaultOrigin::Api)) {
            if r.active + 1 >= r.pool.len() {
                return Err(format!("no fresh runner is left after {} restarts; reload the page", r.active));
            }
            r.active += 1;
        }
        web_api::set_active_runner(r.active);
        Ok(r.pool[r.active].clone())
    })?;
    let canvas = fresh_canvas()?;
    start(runner, canvas, Some(session));
    Ok(())
}

/// Replaces `#the_canvas_id` by a copy of it: a fresh WebGL context, no old listeners.
fn fresh_canvas() -> Result<web_sys::HtmlCanvasElement, String> {
    let old = document()
        .and_then(|d| d.get_element_by_id(CANVAS_ID))
        .ok_or_else(|| format!("no element #{CANVAS_ID} in the page"))?;
    let new = old
        .clone_node()
        .map_err(|e| format!("cannot copy the canvas: {e:?}"))?
        .dyn_into::<web_sys::HtmlCanvasElement>()
        .map_err(|_| format!("#{CANVAS_ID} is not a canvas"))?;
    old.replace_with_with_node_1(&new).map_err(|e| format!("cannot replace the canvas: {e:?}"))?;
    Ok(new)
}

fn document() -> Option<web_sys::Document> {
    web_sys::window().and_then(|w| w.document())
}

/// Says on the page (in place of the loading message) that the app could not start.
fn start_failed(message: &str) {
    log::error!("DP Lab failed to start: {message}");
    if let Some(loading) = document().and_then(|d| d.get_element_by_id("loading_text")) {
        loading.set_inner_html(&format!(
            "<p>DP Lab could not start: {}.</p><p>It needs WebGL2; the developer console has the details.</p>",
            html_escape(message)
        ));
    }
}

/// Text made safe to put into `innerHTML`.
fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
