//! The capability rose (static, teaching only, after DNV-ST-0111 level 1): per body-frame
//! direction of a force with zero moment, the largest one the thrusters balance, intact, after
//! the worst single failure, and with the thrusters failed now ([`crate::sim::capability`]). It is
//! computed again only when the thrusters change (36 directions × 8 layouts, some 30 µs).
//! The dynamic rose, what the closed loop holds in the sea, is `dp-sim capability --dynamic`.

use egui::{RichText, Ui};
use egui_plot::{Line, LineStyle, Plot, PlotPoints};

use super::plots::{BLUE, GOLD, ORANGE};
use super::{Lab, View};
use crate::sim::capability::{StaticRose, Summary, directions, rose, with_off};
use crate::sim::thrusters::{ThrusterState, ThrustersConfig};

/// Directions of the rose: every 10°.
const DIRECTIONS: usize = 36;

/// The roses of one set of thrusters.
#[derive(Debug)]
struct Roses {
    /// The thrusters' configuration and states they are of.
    of: (ThrustersConfig, [ThrusterState; 6]),
    /// Intact, after the worst single failure, with the failures now \[N\].
    intact: Vec<f64>,
    worst: Vec<f64>,
    now: Vec<f64>,
    summary: Summary,
}

/// The capability view of the right-hand column.
#[derive(Debug, Default)]
pub struct CapabilityView {
    cached: Option<Roses>,
}

impl View for CapabilityView {
    fn title(&self) -> &'static str {
        "Capability rose (static)"
    }

    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        let sim = lab.session.sim();
        let states = sim.thruster_states();
        let config = &sim.config().thrusters;
        let stale = self.cached.as_ref().is_none_or(|r| &r.of.0 != config || r.of.1 != states);
        if stale {
            let th = &sim.model().thrusters;
            let theta = directions(DIRECTIONS);
            let roses = StaticRose::new(th, th.allocation, &theta);
            let off: [bool; 6] = std::array::from_fn(|i| states[i] != ThrusterState::Working);
            let now = rose(&with_off(th, &off), th.allocation, &theta);
            let summary = roses.summary();
            self.cached = Some(Roses {
                of: (config.clone(), states),
                intact: roses.intact_n,
                worst: roses.worst_n,
                now,
                summary,
            });
        }
        let Some(Roses { intact, worst, now, summary, .. }) = &self.cached else { return };
        ui.label(
            RichText::new(
                "Thrust capability, teaching only (no wind, current or drift model): per direction of a force \
                 with zero moment, the largest the thrusters balance [kN].",
            )
            .small()
            .weak(),
        );
        ui.label(RichText::new(format!(
            "intact: {:.0} kN within ±30° of the bow, {:.0} kN all round; worst single failure: {:.0} / {:.0} kN",
            summary.bow_intact_n / 1e3,
            summary.all_round_intact_n / 1e3,
            summary.bow_worst_failure_n / 1e3,
            summary.all_round_worst_failure_n / 1e3
        ))
        .small());
        let closed = |f: &[f64]| -> PlotPoints<'static> {
            let theta = directions(DIRECTIONS);
            // Bow up: x (north, the bow) is up and y (starboard) to the right.
            theta
                .iter()
                .chain(theta.first())
                .zip(f.iter().chain(f.first()))
                .map(|(t, v)| {
                    let (s, c) = t.to_radians().sin_cos();
                    [v / 1e3 * s, v / 1e3 * c]
                })
                .collect()
        };
        let any_failed = states.iter().any(|s| *s != ThrusterState::Working);
        super::plots::fixed_view(Plot::new("capability_rose"))
            .height(230.0)
            .data_aspect(1.0)
            .show_axes([true, true])
            .legend(egui_plot::Legend::default().position(egui_plot::Corner::LeftBottom))
            .show(ui, |p| {
                p.line(Line::new("intact", closed(intact)).color(BLUE).width(1.8));
                p.line(
                    Line::new("worst single failure", closed(worst))
                        .color(ORANGE)
                        .style(LineStyle::dashed_loose()),
                );
                if any_failed {
                    p.line(Line::new("with the failures now", closed(now)).color(GOLD).width(2.2));
                }
            });
        ui.label(
            RichText::new("Bow up, starboard right. The dynamic rose (what the closed loop holds in the sea): dp-sim capability --dynamic.")
                .small()
                .weak(),
        );
    }
}
