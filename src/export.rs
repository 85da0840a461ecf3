//! What the app exports for a lab report, as text: the history shown as the CSV of
//! spec §15 (the very rows `dp-sim run --csv` writes), the scenario as TOML that
//! `dp-sim run --config` runs, a caption for a figure, and file names. No IO here: the native
//! app writes these to files, the page hands them to the browser as downloads.

use crate::sim::ScenarioConfig;
use crate::sim::error::num;
use crate::sim::history::History;
use crate::sim::scenario::ModeSetting;
use crate::sim::signals::{SIGNALS, csv_header, write_csv_row};

/// Bytes of one CSV row, about (a `-1.234567890123457e+05,` per column): for the size shown
/// before an export.
pub const CSV_ROW_BYTES: usize = SIGNALS.len() * 23;

/// What to export (the app's Share menu; `dpLab.export` names them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportKind {
    /// The CSV of the samples in the plots' time window.
    CsvWindow,
    /// The CSV of the whole history ring.
    CsvAll,
    /// The scenario as TOML.
    Toml,
    /// A PNG of the plots, with a caption.
    Png,
}

impl ExportKind {
    /// The names of `dpLab.export`, in the order of the Share menu.
    pub const NAMES: [&'static str; 4] = ["csv", "csv_all", "toml", "png"];

    /// The kind of a name of `dpLab.export` (`csv`, `csv_all`, `toml`, `png`).
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "csv" => Some(Self::CsvWindow),
            "csv_all" => Some(Self::CsvAll),
            "toml" => Some(Self::Toml),
            "png" => Some(Self::Png),
            _ => None,
        }
    }
}

pub use crate::sim::edit::text::exact_number;

/// The CSV of spec §15 (header and one row per sample, oldest first) of the samples with
/// `t ≥ from_s` (all of them for `None`).
pub fn history_csv(history: &History, from_s: Option<f64>) -> String {
    let rows = match from_s {
        Some(t) => history.since(t).count(),
        None => history.len(),
    };
    let mut out = String::with_capacity((rows + 1) * CSV_ROW_BYTES);
    out.push_str(&csv_header());
    out.push('\n');
    let samples: Box<dyn Iterator<Item = _>> = match from_s {
        Some(t) => Box::new(history.since(t)),
        None => Box::new(history.iter()),
    };
    for s in samples {
        write_csv_row(s, &mut out);
    }
    out
}

/// The bytes a CSV of `rows` rows like `sample`'s takes (header excluded): the row's own length,
/// not a bound, so that the size shown before an export is the size written.
pub fn csv_bytes(sample: Option<&crate::sim::Sample>, rows: usize) -> usize {
    let Some(s) = sample else { return 0 };
    let mut row = String::with_capacity(CSV_ROW_BYTES);
    write_csv_row(s, &mut row);
    rows * row.len()
}

/// The configuration to export after a run to `t_now_s`: its `t_end` at least that far (the CLI
/// then runs as far as the app did), within the headless runs' bound.
pub fn config_to_export(c: &ScenarioConfig, t_now_s: f64) -> ScenarioConfig {
    let mut out = c.clone();
    if t_now_s > out.t_end && t_now_s.is_finite() {
        let steps = (t_now_s / c.dt).ceil();
        out.t_end = (steps * c.dt).min(crate::sim::scenario::validate::bounds::T_END_MAX_S);
    }
    out
}

/// The scenario as a TOML file that `dp-sim run --config FILE` runs, with a comment saying so and
/// the share link it came from.
pub fn scenario_toml(c: &ScenarioConfig, link: &str) -> String {
    format!(
        "# DP Lab scenario \"{}\", exported from the app.\n\
         # Run it headless: dp-sim run --config THIS_FILE --csv out.csv --summary out.json\n\
         # (same seed and settings: the CLI's rows equal the app's history from t = 0).\n\
         # Share link: {}\n\n{}",
        c.name.replace(['\n', '\r'], " "),
        link.replace(['\n', '\r'], " "),
        c.to_toml()
    )
}

/// The one-line caption of a figure: scenario, time, the settings a reader needs, the link.
pub fn caption(c: &ScenarioConfig, t_s: f64, link: &str) -> String {
    format!(
        "DP Lab (Vedyakova 2020) — {} at t = {} s; ω = {} rad/s, noise {} %, corrector {}; {}",
        c.name,
        num(t_s),
        num(c.omega_at(t_s)),
        num(100.0 * c.wave.noise),
        corrector_words(c),
        link
    )
}

/// The corrector setting as the user names it: the `corrector.mode` value of files and links
/// (`wave_filter`), the paper's switch spelled out.
fn corrector_words(c: &ScenarioConfig) -> String {
    match c.corrector.mode {
        ModeSetting::Switch => format!("astatic → dynamical at {} s", num(c.corrector.switch_time)),
        mode => mode.name().to_string(),
    }
}

/// A file name `dp-lab-<scenario>-t<time>s.<ext>` made of safe characters only.
pub fn file_name(c: &ScenarioConfig, t_s: f64, what: &str, ext: &str) -> String {
    let name: String = c
        .name
        .chars()
        .map(|ch| if ch.is_ascii_alphanumeric() || ch == '-' || ch == '_' { ch } else { '_' })
        .take(40)
        .collect();
    let t = format!("{:.0}", t_s.max(0.0));
    let what = if what.is_empty() { String::new() } else { format!("-{what}") };
    format!("dp-lab-{name}-t{t}s{what}.{ext}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Simulation;

    #[test]
    fn the_size_shown_before_an_export_is_within_three_percent_of_the_file() {
        let mut sim = Simulation::with_history(ScenarioConfig::paper1(), 5000).expect("sim");
        for _ in 0..5000 {
            sim.step().expect("step");
        }
        let text = history_csv(sim.history(), None);
        let header = csv_header().len() + 1;
        let estimate = csv_bytes(sim.history().latest(), sim.history().len());
        let actual = text.len() - header;
        let off = (estimate as f64 / actual as f64 - 1.0).abs();
        assert!(off < 0.03, "estimated {estimate} B, written {actual} B");
    }

    #[test]
    fn the_csv_is_the_history_from_a_time_on() {
        let mut sim = Simulation::with_history(ScenarioConfig::paper1(), 1000).expect("sim");
        for _ in 0..100 {
            sim.step().expect("step");
        }
        let all = history_csv(sim.history(), None);
        assert_eq!(all.lines().count(), 101);
        assert_eq!(all.lines().next(), Some(csv_header().as_str()));
        let tail = history_csv(sim.history(), Some(4.0));
        assert_eq!(tail.lines().count(), 1 + 20, "t = 4.00 … 4.95 s");
        assert!(all.ends_with(tail.split_once('\n').map_or("", |(_, rows)| rows)));
    }

    #[test]
    fn the_toml_reads_back_as_the_scenario_and_names_are_safe() {
        let mut c = ScenarioConfig::paper2();
        c.name = "Lab 3: wrong/notch".into();
        c.wave.noise = 0.3;
        let text = scenario_toml(&c, "#preset=paper2&wave.noise=0.3");
        let longer = config_to_export(&c, 1139.01);
        assert_eq!(longer.t_end, 1139.05, "the app's run length, whole steps");
        assert_eq!(config_to_export(&c, 10.0).t_end, c.t_end, "never shorter than the scenario");
        assert_eq!(ScenarioConfig::from_toml(&text).expect("parses"), c);
        assert_eq!(file_name(&c, 249.6, "plots", "png"), "dp-lab-Lab_3__wrong_notch-t250s-plots.png");
    }

    #[test]
    fn a_caption_names_the_corrector_as_files_and_links_do() {
        let paper1 = caption(&ScenarioConfig::paper1(), 250.0, "#preset=paper1");
        assert!(paper1.contains("corrector astatic → dynamical at 200 s;"), "{paper1}");
        let c = ScenarioConfig::paper1().with_set("corrector.mode", "wave_filter").expect("a mode");
        let filter = caption(&c, 10.0, "#");
        assert!(filter.contains("corrector wave_filter;") && !filter.contains("WaveFilter"), "{filter}");
    }
}
