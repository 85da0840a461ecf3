//! DP Lab, the GUI: boots the eframe app natively or in the browser. Nothing else lives here; the
//! app is [`dp_lab::app::DpLabApp`].
//!
//! Native only, for measurements and demos: `DP_LAB_SPEED` (`0`, `1`, `10`, `100`, `max`),
//! `DP_LAB_WINDOW` (`30`, `100`, `300`, `all`), `DP_LAB_PRESET` (`paper1`, `paper2`) override the
//! saved state at start-up, and `DP_LAB_FRAME_STATS=1` prints frame times to stderr.

#![cfg_attr(not(debug_assertions), windows_subsystem = "windows")] // no console window on Windows

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("info")).init();

    let native_options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("DP Lab — dynamic positioning under sea waves")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([900.0, 600.0]),
        ..Default::default()
    };
    eframe::run_native(
        "DP Lab",
        native_options,
        Box::new(|cc| {
            let mut app = dp_lab::app::DpLabApp::new(cc);
            native_overrides(&mut app);
            Ok(Box::new(app))
        }),
    )
}

/// The start-up overrides of the module docs; an unusable value is logged and ignored.
#[cfg(not(target_arch = "wasm32"))]
fn native_overrides(app: &mut dp_lab::app::DpLabApp) {
    use dp_lab::app::TimeWindow;
    use dp_lab::session::SPEEDS;

    if let Ok(name) = std::env::var("DP_LAB_PRESET") {
        let loaded = app.session().try_borrow_mut().map(|mut s| s.load_preset(&name));
        match loaded {
            Ok(Err(e)) => log::warn!("DP_LAB_PRESET: {e}"),
            Err(e) => log::warn!("DP_LAB_PRESET: {e}"),
            Ok(Ok(())) => {}
        }
    }
    if let Ok(v) = std::env::var("DP_LAB_SPEED") {
        let speed = if v == "max" { Some(f64::INFINITY) } else { v.parse::<f64>().ok() };
        match speed.and_then(|s| SPEEDS.iter().position(|x| *x == s)) {
            Some(0) => app.ui_state_mut().paused = true,
            Some(i) => {
                app.ui_state_mut().paused = false;
                app.ui_state_mut().speed_index = i;
            }
            None => log::warn!("DP_LAB_SPEED={v}: use one of 0, 1, 10, 100, max"),
        }
        app.apply_speed();
    }
    if let Ok(v) = std::env::var("DP_LAB_WINDOW") {
        let w = match v.as_str() {
            "30" => Some(TimeWindow::S30),
            "100" => Some(TimeWindow::S100),
            "300" => Some(TimeWindow::S300),
            "all" => Some(TimeWindow::All),
            _ => None,
        };
        match w {
            Some(w) => app.ui_state_mut().window = w,
            None => log::warn!("DP_LAB_WINDOW={v}: use one of 30, 100, 300, all"),
        }
    }
    if std::env::var("DP_LAB_FRAME_STATS").is_ok_and(|v| v == "1") {
        app.enable_frame_stats();
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {
    use eframe::wasm_bindgen::JsCast as _;

    // Redirect `log` messages to the browser console.
    eframe::WebLogger::init(log::LevelFilter::Info).ok();

    let web_options = eframe::WebOptions::default();

    wasm_bindgen_futures::spawn_local(async {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            log::error!("DP Lab: no document to start in");
            return;
        };
        let fail = |message: &str| {
            log::error!("DP Lab failed to start: {message}");
            if let Some(loading) = document.get_element_by_id("loading_text") {
                loading.set_inner_html(&format!(
                    "<p>DP Lab could not start: {}.</p><p>It needs WebGL2; the developer console has the details.</p>",
                    html_escape(message)
                ));
            }
        };
        let canvas = match document.get_element_by_id("the_canvas_id") {
            Some(element) => match element.dyn_into::<web_sys::HtmlCanvasElement>() {
                Ok(canvas) => canvas,
                Err(_) => return fail("#the_canvas_id is not a canvas"),
            },
            None => return fail("no element #the_canvas_id in the page"),
        };

        let start_result = eframe::WebRunner::new()
            .start(
                canvas,
                web_options,
                Box::new(|cc| {
                    let app = dp_lab::app::DpLabApp::new(cc);
                    // `window.dpLab` acts on the very session the app runs.
                    if let Err(e) = dp_lab::web_api::DpLab::install_on_window(app.session().clone()) {
                        log::error!("cannot install window.dpLab: {e:?}");
                    }
                    Ok(Box::new(app))
                }),
            )
            .await;

        match start_result {
            Ok(()) => {
                if let Some(loading) = document.get_element_by_id("loading_text") {
                    loading.remove();
                }
            }
            Err(e) => fail(&format!("{e:?}")),
        }
    });
}

/// Text made safe to put into `innerHTML`.
#[cfg(target_arch = "wasm32")]
fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
