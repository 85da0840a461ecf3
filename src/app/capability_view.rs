//! The capability rose (teaching only, after DNV-ST-0111): per body-frame direction θ of a force
//! with zero moment, the largest one DP holds ([`crate::sim::capability`]).
//!
//! - **Static** (level 1 in spirit): the force the thrusters balance, intact, after the worst
//!   single failure, and with the thrusters failed now. Computed again only when the thrusters
//!   change (36 directions × 8 layouts, some 30 µs).
//! - **Dynamic**: the largest constant load the closed loop of this scenario (its sea, corrector
//!   and estimator, `limited` thrusters, the scenario's failures) holds within the footprint, found
//!   by bisection. Hundreds of thousands of steps a direction: computed on request by the
//!   session ([`crate::session::DynamicRose`]): in the page on its pool of Web Workers, the
//!   CLI's 36 directions, each drawn as it completes; natively and where workers cannot start
//!   every 30°, a few hundred steps a frame; with progress, and cancelled when the scenario
//!   changes.
//!
//! The load `d0` acts in the body frame (spec (1)), so its arrow is drawn on the same axes.

use egui::{RichText, Ui};
use egui_plot::{HoverPosition, Line, LineStyle, Plot, PlotPoints, Points, Polygon};

use super::plots::{GOLD, GREEN, GREY, ORANGE, SKY_BLUE};
use super::{Lab, View};
use crate::session::{FRAME_DIRECTIONS, WORKER_DIRECTIONS};
use crate::sim::ScenarioConfig;
use crate::sim::capability::{DIRECTIONS, StaticRose, Summary, directions, rose_now};
use crate::sim::thrusters::{ThrusterState, ThrustersConfig};

/// Directions of the app's dynamic rose in its frames: every 30° (on the page's workers, every
/// 10° as `dp-sim capability --dynamic`; one direction is some 300 000 steps).
pub const DYNAMIC_DIRECTIONS: usize = FRAME_DIRECTIONS;
/// Steps of the dynamic search per frame (about 2.5 ms natively, 3 ms in the page, where the
/// core runs at a third of native), so that a frame's `ui()` stays within 4 ms.
pub const STEPS_PER_FRAME: u64 = super::platform::ROSE_STEPS_PER_FRAME;

/// The static roses of one set of thrusters.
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
    /// Why the last dynamic rose could not start (shown until the next try).
    refused: Option<String>,
}

impl CapabilityView {
    /// The static roses for the thrusters now, computed again only if they changed.
    fn roses(&mut self, lab: &Lab<'_>) -> &Roses {
        let sim = lab.session.sim();
        let states = sim.thruster_states();
        let config = &sim.config().thrusters;
        let cached = self.cached.take().filter(|r| &r.of.0 == config && r.of.1 == states);
        self.cached.insert(cached.unwrap_or_else(|| {
            let th = &sim.model().thrusters;
            let theta = directions(DIRECTIONS);
            let roses = StaticRose::new(th, th.allocation, &theta);
            let now = rose_now(th, &states, &theta);
            let summary = roses.summary();
            Roses { of: (config.clone(), states), intact: roses.intact_n, worst: roses.worst_n, now, summary }
        }))
    }

    /// The dynamic rose's button, progress and legend line.
    fn dynamic_ui(&mut self, ui: &mut Ui, session: &mut crate::session::Session) {
        ui.horizontal_wrapped(|ui| {
            let tip = "The largest constant load the closed loop holds within the footprint \
                       (capability.footprint_m, footprint_deg): on station at the start, the load built up \
                       over capability.ramp_s and judged from then to the end of a run of capability.run_s, \
                       with this sea, corrector and estimator, limited thrusters and the scenario's failures: \
                       a bisection of whole runs per direction, every 10° on the page's Web Workers as \
                       dp-sim capability --dynamic, every 30° where it runs in the frames.";
            match session.rose() {
                Some(rose) if rose.running() => {
                    let p = rose.progress();
                    let on = match (rose.on_workers(), rose.workers()) {
                        (false, _) => "in the frames".to_string(),
                        (true, 0) => "on the page's workers".to_string(),
                        (true, n) => format!("on {n} workers"),
                    };
                    ui.add(egui::ProgressBar::new(p.fraction as f32).desired_width(160.0).text(format!(
                        "{}/{} directions ({:.0} %) {on}",
                        p.directions_done,
                        p.directions,
                        100.0 * p.fraction
                    )))
                    .on_hover_text(tip);
                    if ui.button("Cancel").on_hover_text("Stop computing the dynamic rose.").clicked() {
                        session.cancel_rose();
                    }
                }
                done => {
                    let label =
                        if done.is_some() { "Recompute dynamic rose" } else { "Compute dynamic rose" };
                    if ui.button(label).on_hover_text(tip).clicked() {
                        let n = if crate::compute_pool::available() { WORKER_DIRECTIONS } else { FRAME_DIRECTIONS };
                        self.refused = session.start_rose(n).err();
                    }
                }
            }
        });
        if let Some(why) = &self.refused {
            ui.label(RichText::new(why).color(super::controls::error_red(ui.visuals())).small());
        }
    }
}

impl View for CapabilityView {
    fn title(&self) -> &'static str {
        "Capability: what DP holds, per direction"
    }

    /// The dynamic rose goes on while the view is not shown (a closed header, another tab).
    /// On the workers it only polls their state, so the frames it asks for can be slow.
    fn every_frame(&mut self, ctx: &egui::Context, lab: &mut Lab<'_>) {
        if lab.session.step_rose(STEPS_PER_FRAME) {
            match lab.session.rose().map(|r| r.on_workers()) {
                Some(true) => ctx.request_repaint_after(std::time::Duration::from_millis(100)),
                _ => ctx.request_repaint(),
            }
        }
    }

    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        let d0 = lab.session.sim().config().load.d0;
        let any_failed = lab.session.sim().thruster_states().iter().any(|s| *s != ThrusterState::Working);
        let dynamic = lab.session.rose().map(|r| r.results_n());
        let roses = self.roses(lab);
        let s = roses.summary;
        ui.label(
            RichText::new(
                "Thrust capability, teaching only (no wind, current or drift model): per body-frame direction of \
                 a force with zero moment, the largest DP holds [kN]. Bow up, starboard right.",
            )
            .small()
            .weak(),
        );
        ui.label(
            RichText::new(format!(
                "intact: {:.0} kN within ±30° of the bow, {:.0} kN all round; worst single failure: {:.0} / {:.0} kN",
                s.bow_intact_n / 1e3,
                s.all_round_intact_n / 1e3,
                s.bow_worst_failure_n / 1e3,
                s.all_round_worst_failure_n / 1e3
            ))
            .small(),
        );
        let (intact, worst, now) = (polar(&roses.intact), polar(&roses.worst), polar(&roses.now));
        let radius_kn = roses.intact.iter().fold(0.0_f64, |m, v| m.max(*v)) / 1e3;
        let table = (roses.intact.clone(), roses.worst.clone());
        let curves = Curves { intact, worst, now: any_failed.then_some(now), dynamic, d0, radius_kn };
        rose_plot(ui, &curves);
        legend_ui(ui, &curves);
        self.dynamic_ui(ui, lab.session);
        if let Some(dynamic) = &curves.dynamic {
            why_lower_ui(ui, lab.session.sim().config());
            values_table_ui(ui, &table.0, &table.1, dynamic);
        }
    }
}

/// What the rose plot draws.
struct Curves {
    intact: Vec<[f64; 2]>,
    worst: Vec<[f64; 2]>,
    now: Option<Vec<[f64; 2]>>,
    /// The dynamic rose's directions so far \[N\].
    dynamic: Option<Vec<Option<f64>>>,
    d0: [f64; 3],
    radius_kn: f64,
}

/// Height of the rose \[points\].
pub const ROSE_H: f32 = 240.0;

/// The rose; its legend is a row of its own below it ([`legend_ui`]), off the curves.
fn rose_plot(ui: &mut Ui, c: &Curves) {
    super::plots::fixed_view(Plot::new("capability_rose"))
        .height(ROSE_H)
        .data_aspect(1.0)
        .show_axes([true, true])
        .label_formatter(|hover| {
            let (name, p) = match hover {
                HoverPosition::NearDataPoint { plot_name, position, .. } => (*plot_name, position),
                HoverPosition::Elsewhere { position } => ("", position),
            };
            // Bow up, starboard right: θ from the bow towards starboard.
            let theta = p.x.atan2(p.y).to_degrees().rem_euclid(360.0);
            let head = if name.is_empty() { String::new() } else { format!("{name}\n") };
            Some(format!("{head}θ = {theta:.0}° from the bow\n{:.0} kN", p.x.hypot(p.y)))
        })
        .show(ui, |p| {
            let hull = outline(c.radius_kn * 0.12);
            p.polygon(
                Polygon::new(VESSEL, PlotPoints::from(hull))
                    .fill_color(GREY.gamma_multiply(0.3))
                    .stroke((1.0, GREY)),
            );
            // No bands (egui_plot merges a run of points within a pixel into one and fills across
            // to the next): cut by a scrolled-off edge, an arc of the rose became a wedge.
            let line = |name: &str, points: &[[f64; 2]]| Line::new(name, points.to_vec()).allow_band(false);
            p.line(line(INTACT, &c.intact).color(SKY_BLUE).width(1.8));
            p.line(line(WORST, &c.worst).color(ORANGE).style(LineStyle::dashed_loose()));
            if let Some(now) = &c.now {
                p.line(line(NOW, now).color(GOLD).width(2.2));
            }
            if let Some(dynamic) = &c.dynamic {
                let held = held_points(dynamic);
                let mut closed = held.clone();
                if dynamic.iter().all(Option::is_some)
                    && let Some(first) = held.first()
                {
                    closed.push(*first);
                }
                p.line(line(DYNAMIC, &closed).color(GREEN).width(2.0));
                p.points(
                    Points::new("dynamic, per direction", PlotPoints::from(held)).color(GREEN).radius(3.0),
                );
            }
            let load = c.d0[0].hypot(c.d0[1]);
            if load > 0.0 {
                let tip = at(c.d0[1].atan2(c.d0[0]).to_degrees(), load);
                p.line(line(LOAD, &[[0.0, 0.0], tip]).color(super::controls::ERROR_RED).width(2.5));
            }
        });
}

const VESSEL: &str = "vessel";
const INTACT: &str = "intact";
const WORST: &str = "worst single failure";
const NOW: &str = "with the failures now";
const DYNAMIC: &str = "dynamic (closed loop in this sea)";
const LOAD: &str = "load d0 now";

/// The dynamic rose's finished directions on the rose's axes.
fn held_points(dynamic: &[Option<f64>]) -> Vec<[f64; 2]> {
    let theta = directions(dynamic.len());
    theta.iter().zip(dynamic).filter_map(|(t, v)| v.map(|v| at(*t, v))).collect()
}

/// The rose's legend, in a row below it: on the rose it covered a sector of the curves.
fn legend_ui(ui: &mut Ui, c: &Curves) {
    use super::plots::legend_item_ui;
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 6.0;
        legend_item_ui(ui, INTACT, SKY_BLUE, false);
        legend_item_ui(ui, WORST, ORANGE, true);
        if c.now.is_some() {
            legend_item_ui(ui, NOW, GOLD, false);
        }
        if c.dynamic.is_some() {
            legend_item_ui(ui, DYNAMIC, GREEN, false);
        }
        let load = c.d0[0].hypot(c.d0[1]);
        if load > 0.0 {
            legend_item_ui(ui, &format!("{LOAD} ({:.0} kN)", load / 1e3), super::controls::ERROR_RED, false);
        }
        legend_item_ui(ui, "vessel (bow up)", GREY, false);
    });
}

/// Why the dynamic rose is below the static one, in one line, with what to try.
fn why_lower_ui(ui: &mut Ui, config: &ScenarioConfig) {
    let washout = if config.estimator.washout_rad_s > 0.0 {
        format!(
            "the washout (estimator.washout_rad_s = {} rad/s) keeps the load out of ω̂",
            config.estimator.washout_rad_s
        )
    } else {
        "turn on the estimator's washout (estimator.washout_rad_s, e.g. 0.05 rad/s) to keep it out"
            .to_string()
    };
    ui.label(RichText::new(format!(
        "Why below the static rose: it counts what the closed loop holds in waves. A constant load biases ω̂ low \
         (the estimator's load bias), the corrector is tuned off the sea and wave thrust eats the thrusters' \
         margin; {washout}."
    ))
    .small())
    .on_hover_text(
        "The static rose is the thrust the thrusters can balance; the dynamic one the largest constant load \
         the whole loop (observer, PD, corrector, estimator, limited thrusters) holds within the footprint in \
         this sea, by bisection of whole runs.",
    );
}

/// The values ahead, abeam (starboard) and astern \[kN\]: static (intact, worst single failure)
/// and dynamic, `—` while a direction is being searched.
fn values_table_ui(ui: &mut Ui, intact: &[f64], worst: &[f64], dynamic: &[Option<f64>]) {
    let kn = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| format!("{:.0}", v / 1e3));
    egui::Grid::new("capability_values").striped(true).show(ui, |ui| {
        for head in ["[kN]", "ahead 0°", "abeam 90°", "astern 180°"] {
            ui.label(RichText::new(head).small().strong());
        }
        ui.end_row();
        let angles = [0.0, 90.0, 180.0];
        let rows = [
            ("static intact", angles.map(|t| value_at(intact, t))),
            ("static worst failure", angles.map(|t| value_at(worst, t))),
            ("dynamic", angles.map(|t| value_at(dynamic, t).flatten())),
        ];
        for (name, values) in rows {
            ui.label(RichText::new(name).small());
            for (theta, v) in angles.iter().zip(values) {
                ui.label(RichText::new(kn(v)).small()).on_hover_text(format!("{name} at θ = {theta}° [kN]"));
            }
            ui.end_row();
        }
    });
}

/// The value of a rose of equally spaced directions from 0° at `theta_deg`, if it has that one.
fn value_at<T: Copy>(values: &[T], theta_deg: f64) -> Option<T> {
    let k = theta_deg / 360.0 * values.len() as f64;
    (k.fract() == 0.0).then(|| values.get(k as usize).copied()).flatten()
}

/// The point of a force `value_n` \[N\] in direction θ \[deg\] on the rose's axes \[kN\]: bow (x,
/// ahead) up, starboard (y) to the right.
fn at(theta_deg: f64, value_n: f64) -> [f64; 2] {
    let (s, c) = theta_deg.to_radians().sin_cos();
    [value_n / 1e3 * s, value_n / 1e3 * c]
}

/// A rose of [`DIRECTIONS`] values as a closed curve.
fn polar(values_n: &[f64]) -> Vec<[f64; 2]> {
    let theta = directions(values_n.len());
    theta
        .iter()
        .chain(theta.first())
        .zip(values_n.iter().chain(values_n.first()))
        .map(|(t, v)| at(*t, *v))
        .collect()
}

/// A hull outline of half-length `half_kn` on the rose's axes: bow up.
fn outline(half_kn: f64) -> Vec<[f64; 2]> {
    let beam = 0.22 * half_kn;
    [(1.0, 0.0), (0.55, 1.0), (-1.0, 1.0), (-1.0, -1.0), (0.55, -1.0)]
        .iter()
        .map(|(x, y)| [y * beam, x * half_kn])
        .collect()
}
