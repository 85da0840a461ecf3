//! The comparison table: this run and the compared one side by side, over the last wave periods
//! ([`crate::compare::measures`]): the wave-band thrust, the low-frequency position error (its
//! mean and its RMS about the mean), the largest error since the last event, thruster wear and
//! power.

use egui::{RichText, Ui};

use super::{Lab, View};
use crate::compare::{LargestSince, RunMeasures, last_event_s, measures_pair};
use crate::session::FIT_PERIODS;
use crate::sim::Key;

/// The comparison table of the right-hand column.
#[derive(Debug, Default)]
pub struct CompareView {
    /// The measures of both runs, the wall time and the simulated time they were made at: they
    /// read up to the whole history (the largest error since the last event), so they are made
    /// again every [`REMEASURE_S`] of wall time, not every frame, and the largest error since the
    /// last event is carried from one measurement to the next ([`LargestSince`]).
    cached: Option<(f64, f64, Option<RunMeasures>, Option<RunMeasures>)>,
    /// The largest errors since the last event of both runs, read incrementally.
    largest: [LargestSince; 2],
}

/// How often the table is measured again \[s of wall time\].
const REMEASURE_S: f64 = 0.5;

impl View for CompareView {
    fn title(&self) -> &'static str {
        "Compare: two answers to one sea"
    }

    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        // The compact layouts show one tab at a time: the Compare tab carries its own controls
        // (the wide layout has them in the control panel beside it, once).
        if super::layout::Layout::of(ui.ctx().content_rect().size()) != super::layout::Layout::Wide {
            super::controls::compare::compare_ui(ui, lab.session, lab.edits.lock(Key::CorrectorMode));
            ui.separator();
        }
        let session = &*lab.session;
        let Some(compare) = session.compare() else {
            ui.label(
                RichText::new(
                    "Off. Control panel → Compare runs the same sea with another corrector beside this one, \
                     e.g. the paper's dynamical corrector against the wave filter.",
                )
                .weak()
                .small(),
            );
            return;
        };
        if let Some(job) = compare.catching_up() {
            super::pending::catching_up_ui(ui, job, &compare.label(), compare.sim().config().dt);
            return;
        }
        let sim = session.sim();
        let period_s = std::f64::consts::TAU / sim.config().omega_at(sim.time());
        let from = sim.time() - FIT_PERIODS * period_s;
        let now_s = ui.input(|i| i.time);
        let fresh = self
            .cached
            .as_ref()
            .is_some_and(|(wall, t, ..)| (0.0..REMEASURE_S).contains(&(now_s - wall)) && *t <= sim.time());
        if !fresh {
            let measured = measures_pair(sim, compare.sim(), from, &mut self.largest);
            self.cached = Some((now_s, sim.time(), measured.0, measured.1));
        }
        let Some((_, _, this, other)) = &self.cached else { return };
        ui.label(
            RichText::new(format!(
                "this run: {} · compared (thin, pale): {} · over the last {FIT_PERIODS} wave periods ({:.0} s); \
                 largest since t = {:.0} s",
                sim.mode().name(),
                compare.label(),
                FIT_PERIODS * period_s,
                last_event_s(sim).max(last_event_s(compare.sim()))
            ))
            .small(),
        );
        egui::Grid::new("compare_table").num_columns(3).striped(true).spacing([10.0, 3.0]).show(ui, |ui| {
            ui.label("");
            ui.label(RichText::new("this run").strong());
            ui.label(RichText::new("compared").strong());
            ui.end_row();
            for (name, tip, cell) in ROWS {
                ui.label(name).on_hover_text(tip);
                ui.label(this.as_ref().map_or("—".into(), cell));
                ui.label(other.as_ref().map_or("—".into(), cell));
                ui.end_row();
            }
        });
    }
}

type Cell = fn(&RunMeasures) -> String;

/// The table's rows: name, hover text, and the cell of one run.
const ROWS: [(&str, &str, Cell); 6] = [
    (
        "wave-band τ X/Y/N",
        "Std of the thrust about its mean and trend [kN, kN, kN·m]: the thrust spent on the waves.",
        |m| {
            m.wave_band_std.map_or("—".into(), |s| {
                format!("{:.0} / {:.0} kN, {:.0} kN·m", s[0] / 1e3, s[1] / 1e3, s[2] / 1e3)
            })
        },
    ),
    (
        "position error RMS",
        "The low-frequency position error: RMS of η − η* about its mean, x / y [m], ψ [deg].",
        |m| format!("{:.2} / {:.2} m, {:.2}°", m.error_rms[0], m.error_rms[1], m.error_rms[2].to_degrees()),
    ),
    ("mean error", "The mean of η − η* (a steady offset), x / y [m], ψ [deg].", |m| {
        format!("{:+.2} / {:+.2} m, {:+.2}°", m.error_mean[0], m.error_mean[1], m.error_mean[2].to_degrees())
    }),
    (
        "largest since last event",
        "The largest |η − η*| since the newest mode switch, change of sea or set-point of either run \
         (both runs over the same window), x / y [m], ψ [deg].",
        |m| {
            let e = m.largest_after_last_event;
            format!("{:.2} / {:.2} m, {:.2}°", e[0], e[1], e[2].to_degrees())
        },
    ),
    ("thruster wear", "Σ |Δu_i| per second over the six thrusters [kN/s].", |m| {
        format!("{:.1} kN/s", m.wear_n_per_s / 1e3)
    }),
    ("thruster power", "The six thrusters' mean power [kW].", |m| format!("{:.0} kW", m.power_kw)),
];
