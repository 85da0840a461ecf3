//! Live time plots on one shared time axis: thrust τ (paper Fig. 2 and 4), position and heading
//! with their set-points (Fig. 1 and 3), and the frequency estimate ω̂ against the true and the
//! tuned ω (Fig. 5). Vertical markers show events: a mode switch, a change of ω, a new set-point,
//! a configuration change.
//!
//! What is drawn is decimated to the plot's pixel width ([`Decimator`]), so that the whole-run
//! window stays smooth at 100× on a long run, and then [`simplify`]d: a point that would not move
//! the line by a third of a pixel is not drawn.

use egui::{Color32, Id, RichText, Ui};
use egui_plot::{HoverPosition, Line, LineStyle, Plot, VLine};

mod legend;
mod markers;
mod watch;

pub(crate) use legend::legend_item_ui;
pub use markers::{Marker, markers};

use super::decimate::{BLOCK, Blocks, Decimator, simplify};
use super::plot_axis::{Y_LABEL_SPACING, YAxis, si_tick, ticks_125, unfaded, y_axis};
use super::state::TimeWindow;
use super::{Lab, View};
use crate::sim::signals::{SIGNALS, signal_index};

/// The plotted signals: an entry of the core's signal table and the factor to the plot's unit
/// (radians are shown in degrees). The constants below index this list.
const PLOTTED: [(usize, f64); N_SIGNALS] = [
    (signal_index("tau_X_N"), 1.0),
    (signal_index("tau_Y_N"), 1.0),
    (signal_index("tau_N_Nm"), 1.0),
    (signal_index("eta_x_m"), 1.0),
    (signal_index("eta_y_m"), 1.0),
    (signal_index("eta_star_x_m"), 1.0),
    (signal_index("eta_star_y_m"), 1.0),
    (signal_index("eta_psi_rad"), DEG_PER_RAD),
    (signal_index("eta_star_psi_rad"), DEG_PER_RAD),
    (signal_index("omega_hat"), 1.0),
    (signal_index("w_true"), 1.0),
    (signal_index("w_tuned"), 1.0),
];
const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
const N_SIGNALS: usize = 12;
const TAU_X: usize = 0;
const TAU_Y: usize = 1;
const TAU_N: usize = 2;
const X: usize = 3;
const Y: usize = 4;
const X_STAR: usize = 5;
const Y_STAR: usize = 6;
const PSI: usize = 7;
const PSI_STAR: usize = 8;
const OMEGA_HAT: usize = 9;
const OMEGA: usize = 10;
const OMEGA_TUNED: usize = 11;

fn signals(s: &crate::sim::Sample) -> [f64; N_SIGNALS] {
    PLOTTED.map(|(i, scale)| (SIGNALS[i].read)(s) * scale)
}

/// Colours of the signals, from the Okabe–Ito palette (distinguishable with the common colour
/// vision deficiencies, where sway's orange and yaw's green of the usual palettes merge):
/// x-like sky blue, y-like orange, heading bluish green, estimates reddish purple, tuned yellow;
/// the ω-change markers blue (Okabe–Ito names).
pub(super) const SKY_BLUE: Color32 = Color32::from_rgb(0x56, 0xb4, 0xe9);
pub(super) const ORANGE: Color32 = Color32::from_rgb(0xe6, 0x9f, 0x00);
pub(super) const GREEN: Color32 = Color32::from_rgb(0x00, 0x9e, 0x73);
pub(super) const PURPLE: Color32 = Color32::from_rgb(0xcc, 0x79, 0xa7);
pub(super) const GREY: Color32 = Color32::from_rgb(0xa8, 0xa8, 0xa8);
const RED: Color32 = Color32::from_rgb(0xd5, 0x5e, 0x00);
const BLUE: Color32 = Color32::from_rgb(0x00, 0x72, 0xb2);
pub(super) const GOLD: Color32 = Color32::from_rgb(0xf0, 0xe4, 0x42);

/// One line of a plot.
struct Series {
    name: &'static str,
    signal: usize,
    color: Color32,
    dashed: bool,
}

/// One plot of the stack.
struct PlotSpec {
    id: &'static str,
    /// In the paper's symbols, and short: the last plot's area is shortened by the time axis,
    /// and a longer label ("frequency [rad/s]") ran into the one above it.
    y_label: &'static str,
    unit: &'static str,
    /// The smallest y span shown: a settled run must not zoom into rounding noise.
    min_span: f64,
    series: &'static [Series],
}

const fn line(name: &'static str, signal: usize, color: Color32) -> Series {
    Series { name, signal, color, dashed: false }
}

const fn target(name: &'static str, signal: usize, color: Color32) -> Series {
    Series { name, signal, color, dashed: true }
}

const PLOTS: [PlotSpec; 5] = [
    PlotSpec {
        id: "plot_thrust",
        y_label: "τ_X, τ_Y [N]",
        unit: "N",
        min_span: 2e5,
        series: &[line("τ_X surge", TAU_X, SKY_BLUE), line("τ_Y sway", TAU_Y, ORANGE)],
    },
    PlotSpec {
        id: "plot_moment",
        y_label: "τ_N [N·m]",
        unit: "N·m",
        min_span: 2e6,
        series: &[line("τ_N yaw", TAU_N, GREEN)],
    },
    PlotSpec {
        id: "plot_position",
        y_label: "x, y [m]",
        unit: "m",
        min_span: 2.0,
        series: &[
            line("x north", X, SKY_BLUE),
            line("y east", Y, ORANGE),
            target("x* set-point", X_STAR, SKY_BLUE),
            target("y* set-point", Y_STAR, ORANGE),
        ],
    },
    PlotSpec {
        id: "plot_heading",
        y_label: "ψ [deg]",
        unit: "deg",
        min_span: 2.0,
        series: &[line("ψ heading", PSI, GREEN), target("ψ* set-point", PSI_STAR, GREEN)],
    },
    PlotSpec {
        id: "plot_frequency",
        y_label: "ω [rad/s]",
        unit: "rad/s",
        min_span: 0.2,
        series: &[
            // Tuned first and dashed: with re-tuning at every step it lies under ω̂. The true ω's
            // name follows the sea (`legend_name`).
            target("ω tuned", OMEGA_TUNED, GOLD),
            target("ω true", OMEGA, GREY),
            line("ω̂ estimate", OMEGA_HAT, PURPLE),
        ],
    },
];

/// The smallest height of a time plot \[points\]: below it the stack scrolls.
pub const MIN_PLOT_H: f32 = 90.0;

/// Room for the time axis under the last plot \[points\] (31–33.75 measured; the ω plot had 64 of 90).
const TIME_AXIS_H: f32 = 34.0;

/// Room for the y axis' tick labels, the same on every plot so that their time axes line up.
const Y_AXIS_WIDTH: f32 = 58.0;

/// How far \[px\] a drawn line may pass from a point it leaves out ([`simplify`]): a fifth of the
/// 1.6 px line, below what a screen shows.
const LINE_TOLERANCE_PX: f64 = 0.3;

/// The stack of time plots.
#[derive(Debug, Default)]
pub struct PlotsView {
    /// The plotted signals of the history in blocks, for windows with many samples per pixel.
    blocks: Blocks<N_SIGNALS>,
    /// The same for the compared run ([`crate::compare`]).
    compare_blocks: Blocks<N_SIGNALS>,
    /// The lines the last frame handed to egui_plot.
    drawn: Vec<DrawnLine>,
}

/// A line of a time plot as the last frame handed it to egui_plot: what the screen shows of it.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawnLine {
    /// The plot's id (`plot_thrust`, …).
    pub plot: &'static str,
    /// The legend name of the line.
    pub name: &'static str,
    /// The compared run's line ([`crate::compare`]), not this run's.
    pub compared: bool,
    /// The signal's name in the core's table ([`SIGNALS`]).
    pub signal: &'static str,
    /// The factor from the signal's unit to the plot's (radians are drawn in degrees).
    pub scale: f64,
    /// The time axis `[lo, hi]` \[s\].
    pub range: (f64, f64),
    /// The pixel columns the axis was decimated to.
    pub columns: usize,
    /// The vertices `[t s, value]`: decimated, then simplified.
    pub points: Vec<[f64; 2]>,
}

impl View for PlotsView {
    fn title(&self) -> &'static str {
        "Time plots"
    }

    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        window_row_ui(ui, lab);
        self.stack_ui(ui, lab);
    }
}

impl PlotsView {
    /// The lines of the last frame that drew the plots, plot by plot (kept while another view,
    /// the frequency response, takes their place).
    pub fn drawn(&self) -> &[DrawnLine] {
        &self.drawn
    }

    /// The plots as a PNG export pictures them: the stack without the window chooser.
    pub fn picture_ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        self.stack_ui(ui, lab);
    }

    /// The legend row and the stack, each plot at least [`MIN_PLOT_H`] (scrolled below that).
    fn stack_ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        let sim = lab.session.sim();
        let history = sim.history();
        let t_first = history.get(0).map_or(0.0, |s| s.t);
        let t_now = history.latest().map_or(sim.time(), |s| s.t);
        let (lo, hi) = lab.ui.window.x_range(t_first, t_now);
        let data = decimated(&mut self.blocks, ui, sim, (lo, hi), 1.0);
        let compare = lab.session.compare();
        // The compared run, pale behind this one, at one column every two pixels: half the
        // vertices to draw, and its envelope still shows every wave.
        let compared = compare.map(|c| decimated(&mut self.compare_blocks, ui, c.sim(), (lo, hi), 2.0));
        let compared_label = compare.map(crate::compare::Compare::label);
        let markers = if lab.ui.panels.markers { markers(sim.events(), lo, hi) } else { Vec::new() };
        if history.is_empty() {
            ui.label(RichText::new("No samples yet: press Run (space) or Step (s).").weak());
        }

        let shown: Vec<&PlotSpec> =
            PLOTS.iter().filter(|p| lab.ui.panels.frequency_plot || p.id != "plot_frequency").collect();
        let irregular = sim.config().wave.spectrum != crate::sim::scenario::SeaSpectrum::Regular;
        legend::legend_row_ui(ui, &shown, &markers, irregular, compared_label.as_deref());
        let spacing = ui.spacing().item_spacing.y;
        let n = shown.len() as f32;
        let fit = (ui.available_height() - spacing * (n - 1.0) - TIME_AXIS_H) / n;
        // Too little room (a phone): plots of a readable height that scroll, rather than squeezed.
        let height = fit.max(MIN_PLOT_H);
        let axis = Axis { lo, hi, height, group: Id::unique("dp_lab_time_axis") };
        // The time axis is drawn in the last plot's height: room for it keeps its data as tall.
        let last_axis = Axis { height: height + TIME_AXIS_H, ..axis };
        let watched = lab
            .ui
            .experiment
            .and_then(crate::experiments::experiment)
            .map(|e| e.plot.as_str())
            .or(lab.ui.lesson_plot.as_deref());
        let size = ui.available_size().round();
        let mut drawn = Vec::new();
        let mut stack = |ui: &mut Ui| {
            for (i, spec) in shown.iter().enumerate() {
                let (last, axis) = if i + 1 == shown.len() { (true, &last_axis) } else { (false, &axis) };
                let (rect, lines) = plot_ui(ui, spec, (&data, compared.as_ref()), &markers, axis, last);
                drawn.extend(lines);
                if watched == Some(spec.id) {
                    // The open experiment's plot: framed, so that a class finds it at a glance.
                    ui.painter().rect_stroke(
                        rect,
                        3.0,
                        egui::Stroke::new(2.5, GOLD),
                        egui::StrokeKind::Outside,
                    );
                    let seen = rect.intersect(ui.clip_rect()).intersect(ui.ctx().content_rect());
                    crate::app::layout_report::record(ui.ctx(), |r| {
                        r.watched_plot = Some(crate::app::layout_report::xywh(seen));
                    });
                    let now = (spec.id, lab.ui.guide_run, [size.x as i32, size.y as i32]);
                    watch::scroll_to(ui, rect, seen, now);
                }
            }
        };
        // With a guide open the stack scrolls whatever its fit, so that the plot it names can be
        // brought whole into view (the last one overflowed the panel by its time axis).
        if fit < MIN_PLOT_H || watched.is_some() {
            egui::ScrollArea::vertical().id_salt("plots_scroll").show(ui, stack);
        } else {
            stack(ui);
        }
        self.drawn = drawn;
    }
}

/// The plotted signals decimated: per signal, points `[t, value]`, and the pixel columns.
struct Decimated {
    lines: [Vec<[f64; 2]>; N_SIGNALS],
    columns: usize,
}

impl std::ops::Index<usize> for Decimated {
    type Output = Vec<[f64; 2]>;

    fn index(&self, signal: usize) -> &Self::Output {
        &self.lines[signal]
    }
}

/// The plotted signals of `sim` in `[lo, hi]`, decimated to the plot's pixel width: from `blocks`
/// of extremes when a column holds many samples, else from the samples.
fn decimated(
    blocks: &mut Blocks<N_SIGNALS>,
    ui: &Ui,
    sim: &crate::sim::Simulation,
    (lo, hi): (f64, f64),
    px_per_column: f32,
) -> Decimated {
    {
        let history = sim.history();
        let ppp = ui.ctx().pixels_per_point() / px_per_column;
        // Bounded both ways: a degenerate layout must neither draw nothing nor allocate without end.
        let columns = ((ui.available_width() - Y_AXIS_WIDTH) * ppp).clamp(16.0, 8192.0) as usize;
        let mut decimator = Decimator::<N_SIGNALS>::new(lo, hi, columns);
        let samples_per_column = (hi - lo) / sim.config().dt / columns as f64;
        if samples_per_column >= (4 * BLOCK) as f64 {
            blocks.update(history, signals);
            blocks.feed(lo, &mut decimator);
        } else {
            for s in history.since(lo) {
                decimator.push(s.t, signals(s));
            }
        }
        Decimated { lines: decimator.finish(), columns }
    }
}

/// The window selector and the toggles above the plots.
fn window_row_ui(ui: &mut Ui, lab: &mut Lab<'_>) {
    // Wrapped: with the control panel and the side column open the row is wider than the plots.
    ui.horizontal_wrapped(|ui| {
        ui.label("Window:").on_hover_text("How much of the run the plots show; y follows the data.");
        for w in TimeWindow::ALL {
            ui.selectable_value(&mut lab.ui.window, w, w.label())
                .on_hover_text(match w.seconds() {
                    Some(s) => format!("The last {s} s"),
                    None => "Everything kept in the history (up to 54 min at dt = 0.05 s)".into(),
                })
                .accessible_name(format!("window {}", w.label()));
        }
        ui.separator();
        ui.checkbox(&mut lab.ui.panels.markers, "event markers")
            .on_hover_text("Vertical lines at mode switches, changes of ω, set-points and edits.");
        ui.checkbox(&mut lab.ui.panels.frequency_plot, "ω̂ plot")
            .on_hover_text("Show the frequency estimate plot.")
            .accessible_name("frequency plot");
    });
}

/// The time axis the plots share.
struct Axis {
    lo: f64,
    hi: f64,
    /// Height of each plot \[points\].
    height: f32,
    group: Id,
}

/// The grid's colour at its strongest: the text colour at a quarter. egui_plot draws the lines
/// of the widest spacing (every 100 s of a long window) at full strength, and a full-height line
/// of the text colour read as an event marker (markers are dotted and coloured).
pub fn grid_color(visuals: &egui::Visuals) -> Color32 {
    visuals.text_color().gamma_multiply(GRID_STRENGTH)
}

/// The strongest grid line's share of the text colour.
pub const GRID_STRENGTH: f32 = 0.25;

/// A plot whose view the app sets: no drag, zoom, scroll, boxed zoom or double-click reset (the
/// time plots follow the run, the response plots their fixed ω decades).
pub fn fixed_view(plot: Plot<'_>) -> Plot<'_> {
    // Hover only: a plot that took drags (egui_plot's default sense) kept a finger's swipe from
    // scrolling the stack on a phone.
    plot.sense(egui::Sense::hover())
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
}

/// One plot of the stack; `last` shows the time axis. Returns where it was drawn and its lines.
fn plot_ui(
    ui: &mut Ui,
    spec: &PlotSpec,
    (data, compared): (&Decimated, Option<&Decimated>),
    markers: &[Marker],
    axis: &Axis,
    last: bool,
) -> (egui::Rect, Vec<DrawnLine>) {
    let unit = spec.unit;
    let y = y_of(spec, (data, compared), axis.height);
    let y_axis = egui_plot::AxisHints::new_y()
        .label(spec.y_label)
        .formatter(si_tick)
        .min_thickness(Y_AXIS_WIDTH)
        .label_spacing(unfaded(Y_LABEL_SPACING));
    let mut plot = Plot::new(spec.id)
        .height(axis.height)
        .link_axis(axis.group, [true, false])
        .link_cursor(axis.group, [true, false])
        .custom_y_axes(vec![y_axis])
        .y_grid_spacer(move |input| ticks_125(input.bounds, y.step))
        .grid_color(grid_color(ui.visuals()))
        .show_axes([last, true]);
    // The time axis follows the run; dragging or zooming would be undone next frame.
    plot = fixed_view(plot).label_formatter(move |hover| {
        Some(match hover {
            HoverPosition::NearDataPoint { plot_name, position, .. } => {
                format!("{plot_name}\nt = {:.1} s\n{:.4e} {unit}", position.x, position.y)
            }
            HoverPosition::Elsewhere { position } => format!("t = {:.1} s", position.x),
        })
    });
    if last {
        // Labels every ≥ 30 px (egui_plot's default wants 60): a narrow plot of a whole run
        // would otherwise label only t = 0.
        plot = plot.custom_x_axes(vec![
            egui_plot::AxisHints::new_x().label("time t [s]").label_spacing(unfaded(30.0)),
        ]);
    }
    let (lo, hi) = (axis.lo, axis.hi);
    let ppp = f64::from(ui.ctx().pixels_per_point());
    let px_per = [
        f64::from(ui.available_width() - Y_AXIS_WIDTH) * ppp / (hi - lo),
        f64::from(axis.height) * ppp / (y.hi - y.lo),
    ];
    let lines = lines_of(spec, (data, compared), (lo, hi), px_per);
    let shown = plot.show(ui, |p| {
        p.set_plot_bounds_x(lo..=hi);
        p.set_plot_bounds_y(y.lo..=y.hi);
        p.set_auto_bounds([false, false]);
        for (drawn, s) in lines.iter().zip(spec.series.iter().chain(spec.series.iter().filter(|s| !s.dashed)))
        {
            // No bands: egui_plot would merge the points of a pixel into a band and fill it across
            // to the next band, which after a simplified stretch lies seconds later (a wedge).
            let name = if drawn.compared { format!("{} (compared)", s.name) } else { s.name.into() };
            let l = Line::new(name, drawn.points.clone()).allow_band(false);
            p.line(match (drawn.compared, s.dashed) {
                // The compared run: the same colours, thin and pale (solid: a dash pattern cost
                // 0.5 ms a frame); its set-points are this run's.
                (true, _) => l.color(s.color.gamma_multiply(0.55)).width(1.0),
                (false, true) => l.color(s.color).style(LineStyle::dashed_dense()).width(1.2),
                (false, false) => l.color(s.color).width(1.6),
            });
        }
        for m in markers {
            p.vline(
                VLine::new(m.group, m.t)
                    .color(m.color.gamma_multiply(0.7))
                    .width(1.0)
                    .style(LineStyle::dotted_dense()),
            );
        }
    });
    (shown.response.rect, lines)
}

/// The y axis of a plot: it follows the data, never spans less than `min_span`, and keeps 10 %
/// free at each edge.
fn y_of(spec: &PlotSpec, (data, compared): (&Decimated, Option<&Decimated>), height: f32) -> YAxis {
    let (data_lo, data_hi) = spec
        .series
        .iter()
        .flat_map(|s| {
            data[s.signal].iter().chain(compared.into_iter().flat_map(|c| &c[s.signal])).map(|p| p[1])
        })
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
    y_axis(data_lo, data_hi, spec.min_span, height)
}

/// The lines of one plot as they are handed to egui_plot: this run's series in order, then the
/// compared run's solid ones; each decimated, then [`simplify`]d at the plot's scale `px_per`.
fn lines_of(
    spec: &PlotSpec,
    (data, compared): (&Decimated, Option<&Decimated>),
    range: (f64, f64),
    px_per: [f64; 2],
) -> Vec<DrawnLine> {
    let line = |s: &Series, d: &Decimated, compared: bool| DrawnLine {
        plot: spec.id,
        name: s.name,
        compared,
        signal: SIGNALS[PLOTTED[s.signal].0].name,
        scale: PLOTTED[s.signal].1,
        range,
        columns: d.columns,
        points: simplify(&d[s.signal], px_per, LINE_TOLERANCE_PX),
    };
    let mut lines: Vec<DrawnLine> = spec.series.iter().map(|s| line(s, data, false)).collect();
    if let Some(c) = compared {
        lines.extend(spec.series.iter().filter(|s| !s.dashed).map(|s| line(s, c, true)));
    }
    lines
}
