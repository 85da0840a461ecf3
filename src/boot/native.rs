//! The native window's boot: the command line (a share link, or `--scenario`/`--set` checked
//! here so that a mistake stops with its message) and the start-up overrides of the environment
//! (`DP_LAB_*`, see `main.rs`).

/// What `main` returns natively: eframe's result (the window's failure to open).
pub type Exit = eframe::Result;

/// Opens the native window on what the command line asks for (exit 2 on a bad `--scenario` or
/// `--set`), with the environment's overrides.
pub fn main() -> Exit {
    use clap::Parser as _;
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("info")).init();
    let args = Args::parse();
    let link = match start_link(&args) {
        Ok(link) => link,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };

    let native_options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("DP Lab — dynamic positioning under sea waves")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([900.0, 600.0]),
        // No dithering: see `start` in boot/web.rs.
        dithering: false,
        ..Default::default()
    };
    eframe::run_native(
        "DP Lab",
        native_options,
        Box::new(|cc| {
            let mut app = dp_lab::app::DpLabApp::new(cc);
            native_overrides(&mut app);
            if let Some(link) = &link {
                let notice = app.open_link(link);
                if !notice.is_empty() {
                    eprintln!("warning: {notice}");
                }
            }
            Ok(Box::new(app))
        }),
    )
}

/// The command line of `dp-lab` (native).
#[derive(Debug, clap::Parser)]
#[command(
    name = "dp-lab",
    version,
    about = "DP Lab: dynamic positioning under sea waves (Vedyakova 2020), the interactive app",
    after_help = "Exit status 2 for a bad --scenario or --set (nothing opens). A bad LINK opens its preset with a \
                  notice naming the bad key."
)]
pub struct Args {
    /// A share link to open: a whole URL, '#preset=paper2&wave.noise=0.2…' or 'preset=…'.
    #[arg(value_name = "LINK", conflicts_with_all = ["scenario", "sets"])]
    pub link: Option<String>,
    /// Preset to start from (paper1, paper2); the saved scenario otherwise.
    #[arg(long)]
    pub scenario: Option<String>,
    /// Set one dotted key, e.g. --set wave.noise=0.2 (the keys of `dp-sim keys`); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub sets: Vec<String>,
}

/// What the command line opens: a share link's text, checked here when it comes from
/// `--scenario`/`--set` (so that a mistake stops with its message).
pub fn start_link(args: &Args) -> Result<Option<String>, String> {
    if let Some(link) = &args.link {
        return Ok(Some(link.clone()));
    }
    if args.scenario.is_none() && args.sets.is_empty() {
        return Ok(None);
    }
    let preset = args.scenario.as_deref().unwrap_or("paper1");
    let edits = args
        .sets
        .iter()
        .map(|kv| {
            let (k, v) = kv
                .split_once('=')
                .ok_or_else(|| format!("--set {kv}: expected KEY=VALUE, e.g. --set wave.noise=0.2"))?;
            dp_lab::sim::Edit::parse(k.trim(), v).map_err(|e| format!("--set {kv}: {e}"))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let config = dp_lab::sim::ScenarioConfig::from_layers(preset, &[], &edits)
        .map_err(|e| format!("--scenario {preset} with the --set options: {e}"))?;
    Ok(Some(dp_lab::link::fragment(&config, None, None)))
}

/// The start-up overrides of the module docs; an unusable value is logged and ignored.
pub fn native_overrides(app: &mut dp_lab::app::DpLabApp) {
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
        match speed.filter(|s| SPEEDS.contains(s)) {
            Some(s) => {
                if let Ok(mut session) = app.session().try_borrow_mut() {
                    // A speed of `SPEEDS`: valid by construction.
                    let _ = session.set_speed(s);
                }
            }
            None => log::warn!("DP_LAB_SPEED={v}: use one of 0, 0.25, 1, 10, 100, max"),
        }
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
    if let Ok(v) = std::env::var("DP_LAB_VIEW") {
        match v.as_str() {
            "plots" => app.ui_state_mut().panels.response = false,
            "response" => app.ui_state_mut().panels.response = true,
            _ => log::warn!("DP_LAB_VIEW={v}: use plots or response"),
        }
    }
    if std::env::var("DP_LAB_FRAME_STATS").is_ok_and(|v| v == "1") {
        app.enable_frame_stats();
    }
}
