//! The drawing of the frequency-response view: the header, the Bode plot (magnitude and phase)
//! of the three correctors, the measured spectra, and the markers of ω, ω̂ and the tuned ω, on
//! one log-ω axis (egui_plot has no log axis: x is log10 ω with a decade grid and a 10^x
//! formatter).

use std::f64::consts::PI;

use egui::{Color32, Id, RichText, Ui};
use egui_plot::{GridInput, GridMark, HoverPosition, Line, LineStyle, Plot, PlotPoint, Text, VLine};

use super::{Bode, Curve, Markers, OMEGA_FROM_RAD_S, OMEGA_TO_RAD_S, SEGMENT_S, Spectra};
use crate::app::plot_axis::{ticks_125, unfaded, y_axis};
use crate::app::plots::{GOLD, GREEN, GREY, ORANGE, PURPLE, SKY_BLUE};
use crate::sim::CorrectorMode;

/// What is active, and what G(jω) means.
pub(super) fn header_ui(ui: &mut Ui, mode: CorrectorMode, tuned: f64) {
    ui.horizontal_wrapped(|ui| {
        let active = match mode {
            CorrectorMode::Fixed => format!("fixed notch at {tuned:.3} rad/s"),
            CorrectorMode::Dynamical => format!("dynamical, tuned at {tuned:.3} rad/s"),
            m => m.name().to_string(),
        };
        ui.label(RichText::new(format!("bold: {active} (active)")).strong()).on_hover_text(
            "The bold curves are the corrector that drives the thrusters now; the faint ones are the \
             other two, for comparison. Switch the mode in the control panel to swap them.",
        );
        ui.label(
            RichText::new(
                "G(jω): thrust τ per unit wave η_w in the measurement. A zero at ω0 means no thrust at the \
                 wave frequency.",
            )
            .small(),
        )
        .on_hover_text(
            "G = (P1 + P2 F) T_obs (spec §6): T_obs takes the wave into the innovation ỹ, P(s) is the \
             PD loop (20), F(s) the corrector (8). The dynamical corrector is tuned so that \
             F(jω0) = F*(ω0) = −P2⁻¹P1 (23): then τ(jω0) = 0, the ship is not driven at the wave \
             frequency and the thrusters do not chase the waves. F(0) = K_Δ (14) keeps the astatic \
             corrector's low-frequency behaviour, which cancels constant loads (current, wind) \
             without an integrator. The astatic corrector F ≡ K_Δ has no zero: its thrust follows \
             the wave.",
        );
    });
}

/// One vertical marker: its frequency, hover text, colour and legend name.
struct MarkerLine {
    rad_s: f64,
    text: String,
    color: Color32,
    name: &'static str,
}

/// The markers of the true ω, the estimate ω̂ and the tuned ω.
pub(super) struct MarkerLines([MarkerLine; 3]);

impl MarkerLines {
    pub(super) fn of(m: &Markers) -> Self {
        Self([
            MarkerLine {
                rad_s: m.true_rad_s,
                text: format!("true wave ω = {:.4} rad/s (the sea)", m.true_rad_s),
                color: GREY,
                name: "ω true",
            },
            MarkerLine {
                rad_s: m.hat_rad_s,
                text: format!(
                    "ω̂ = {:.4} rad/s: the online estimate (37)–(51) the tuning follows",
                    m.hat_rad_s
                ),
                color: PURPLE,
                name: "ω̂ estimate",
            },
            MarkerLine {
                rad_s: m.tuned_rad_s,
                text: format!(
                    "ω tuned = {:.4} rad/s: where the dynamical corrector's zero is",
                    m.tuned_rad_s
                ),
                color: GOLD,
                name: "ω tuned",
            },
        ])
    }

    /// The vertical lines (the legend row above the plots names them).
    fn vlines(&self) -> impl Iterator<Item = VLine> + '_ {
        self.0.iter().filter(|m| m.rad_s > 0.0 && m.rad_s.is_finite()).map(move |m| {
            let style = if m.name == "ω tuned" { LineStyle::dashed_dense() } else { LineStyle::Solid };
            VLine::new(m.name, m.rad_s.log10()).color(m.color).width(1.2).style(style)
        })
    }

    /// The hover text of a marker within 5 points of the pointer, as a tooltip.
    fn hover(&self, plot: egui_plot::PlotResponse<()>) {
        let Some(pos) = plot.response.hover_pos() else { return };
        let near = self
            .0
            .iter()
            .find(|m| (plot.transform.position_from_point_x(m.rad_s.log10()) - pos.x).abs() < 5.0);
        if let Some(m) = near {
            plot.response.on_hover_text_at_pointer(m.text.as_str());
        }
    }
}

/// The three channels: colour and a dash of their own, so that they are told apart without colour.
const CHANNELS: [(&str, Color32, Dash); 3] =
    [("surge x", SKY_BLUE, Dash::Solid), ("sway y", ORANGE, Dash::Dashed), ("yaw ψ", GREEN, Dash::Dotted)];

#[derive(Debug, Clone, Copy)]
enum Dash {
    Solid,
    Dashed,
    Dotted,
}

impl Dash {
    fn style(self) -> LineStyle {
        match self {
            Dash::Solid => LineStyle::Solid,
            Dash::Dashed => LineStyle::dashed_loose(),
            Dash::Dotted => LineStyle::dotted_loose(),
        }
    }
}

/// The smallest height of each of the four plots \[points\]: the Bode plot must be readable.
pub(super) const MIN_PLOT_H: f32 = 150.0;

/// One legend row above the four plots, outside the data: the channels (colour and dash), bold
/// against faint, and the three markers.
pub(super) fn legend_ui(ui: &mut Ui, lines: &MarkerLines) {
    ui.horizontal_wrapped(|ui| {
        for (name, color, dash) in CHANNELS {
            swatch_ui(ui, color, dash, 2.0);
            ui.label(RichText::new(name).small());
        }
        ui.separator();
        swatch_ui(ui, GREY, Dash::Solid, 2.4);
        ui.label(RichText::new("active corrector").small());
        swatch_ui(ui, GREY.gamma_multiply(0.35), Dash::Solid, 1.0);
        ui.label(RichText::new("the other two").small());
        ui.separator();
        for m in &lines.0 {
            swatch_ui(ui, m.color, Dash::Dashed, 1.5);
            ui.label(RichText::new(m.name).small());
        }
    });
}

fn swatch_ui(ui: &mut Ui, color: Color32, dash: Dash, width: f32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(22.0, 10.0), egui::Sense::hover());
    let y = rect.center().y;
    let stroke = egui::Stroke::new(width, color);
    let pieces: &[(f32, f32)] = match dash {
        Dash::Solid => &[(0.0, 22.0)],
        Dash::Dashed => &[(0.0, 6.0), (8.0, 14.0), (16.0, 22.0)],
        Dash::Dotted => &[(0.0, 2.0), (5.0, 7.0), (10.0, 12.0), (15.0, 17.0), (20.0, 22.0)],
    };
    for (a, b) in pieces {
        ui.painter().line_segment([egui::pos2(rect.left() + a, y), egui::pos2(rect.left() + b, y)], stroke);
    }
}

/// One plot on the shared log-ω axis; `last` shows the ω axis with its name. y has labelled
/// 1-2-5 ticks over the data's range (`data`: its smallest and largest value).
fn plot<'a>(
    id: &'static str,
    y_label: &'static str,
    height: f32,
    unit: &'static str,
    last: bool,
    data: (f64, f64),
) -> (Plot<'a>, (f64, f64)) {
    let group = Id::unique("dp_lab_omega_axis");
    let y = y_axis(data.0, data.1, 10.0, height);
    let mut plot = Plot::new(id)
        .height(height)
        .link_axis(group, [true, false])
        .link_cursor(group, [true, false])
        .custom_y_axes(vec![
            egui_plot::AxisHints::new_y().label(y_label).min_thickness(44.0).label_spacing(unfaded(11.0)),
        ])
        .y_grid_spacer(move |input| ticks_125(input.bounds, y.step))
        .x_grid_spacer(decade_grid)
        .show_axes([last, true]);
    if last {
        plot = plot.custom_x_axes(vec![
            egui_plot::AxisHints::new_x()
                .label("ω [rad/s]")
                .formatter(omega_tick)
                .label_spacing(unfaded(24.0)),
        ]);
    } else {
        plot = plot.x_axis_formatter(omega_tick);
    }
    let plot = crate::app::plots::fixed_view(plot).label_formatter(move |hover| {
        let (name, p) = match hover {
            HoverPosition::NearDataPoint { plot_name, position, .. } => (*plot_name, *position),
            HoverPosition::Elsewhere { position } => ("", *position),
        };
        Some(format!("{name}\nω = {:.4} rad/s\n{:.1} {unit}", 10f64.powf(p.x), p.y))
    });
    (plot, (y.lo, y.hi))
}

/// The smallest and largest finite y of some curves.
fn extent<'a>(curves: impl Iterator<Item = &'a [PlotPoint]>) -> (f64, f64) {
    curves
        .flatten()
        .map(|p| p.y)
        .filter(|y| y.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)))
}

fn x_range() -> std::ops::RangeInclusive<f64> {
    OMEGA_FROM_RAD_S.log10()..=OMEGA_TO_RAD_S.log10()
}

/// The Bode plot: |G_ii| in dB above, ∠G_ii below, the active mode's curves bold and named; the
/// notch is annotated where it is (at the tuned ω, which follows ω̂).
pub(super) fn bode_ui(
    ui: &mut Ui,
    curves: [(Curve, &Bode); 3],
    bold: Curve,
    lines: &MarkerLines,
    height: f32,
) {
    // The notch's depth goes to −∞ dB: the range is the curves' above 120 dB below their peak.
    let (lo, hi) = extent(curves.iter().flat_map(|(_, b)| b.db.iter().map(|v| &v[..])));
    let data = (lo.max(hi - 120.0), hi);
    let (magnitude, (_, y_hi)) = plot("response_magnitude", "|G| [dB]", height, "dB", false, data);
    let tuned = lines.0[2].rad_s;
    let highlight = crate::app::contrast::highlight(ui.visuals());
    let r = magnitude.show(ui, |p| {
        p.set_plot_bounds_x(x_range());
        p.set_plot_bounds_y(data.0..=y_hi);
        p.set_auto_bounds([false, false]);
        for (c, b) in curves {
            for (i, (name, color, dash)) in CHANNELS.iter().enumerate() {
                let label = format!("G{0}{0} {name}, {1}", i + 1, c.label());
                p.line(styled(Line::new(label, &b.db[i][..]), *color, *dash, c == bold));
            }
        }
        lines.vlines().for_each(|v| p.vline(v));
        if bold == Curve::Notch && tuned.is_finite() && tuned > 0.0 {
            let at = PlotPoint::new(tuned.log10(), data.0 + 0.12 * (y_hi - data.0));
            // Written towards the wider side of the notch, in two short lines, so that it stays
            // inside the plot wherever ω̂ takes the notch (it was cut at the plot's right edge).
            let x = x_range();
            let (anchor, text) = if (at.x - x.start()) / (x.end() - x.start()) < 0.5 {
                (egui::Align2::LEFT_CENTER, format!(" notch at {tuned:.3} rad/s\n (follows ω̂)"))
            } else {
                (egui::Align2::RIGHT_CENTER, format!("notch at {tuned:.3} rad/s \n(follows ω̂) "))
            };
            p.text(Text::new("notch", at, RichText::new(text).small()).anchor(anchor).color(highlight));
        }
    });
    lines.hover(r);
    let data = extent(curves.iter().flat_map(|(_, b)| b.phase.iter().map(|v| &v[..])));
    let (phase, (y_lo, y_hi)) = plot("response_phase", "∠G [deg]", height, "deg", true, data);
    let r = phase.show(ui, |p| {
        p.set_plot_bounds_x(x_range());
        p.set_plot_bounds_y(y_lo..=y_hi);
        p.set_auto_bounds([false, false]);
        for (c, b) in curves {
            for (i, (name, color, dash)) in CHANNELS.iter().enumerate() {
                let label = format!("∠G{0}{0} {name}, {1}", i + 1, c.label());
                p.line(styled(Line::new(label, &b.phase[i][..]), *color, *dash, c == bold));
            }
        }
        lines.vlines().for_each(|v| p.vline(v));
    });
    lines.hover(r);
}

/// The measured PSDs of η_w (above) and τ (below).
pub(super) fn spectra_ui(ui: &mut Ui, sp: &Spectra, lines: &MarkerLines, height: f32) {
    for (id, y_label, unit, series, last) in [
        ("psd_eta_w", "η_w PSD [dB]", "dB re 1 m²·s/rad", &sp.eta_w, false),
        ("psd_tau", "τ PSD [dB]", "dB re 1 N²·s/rad", &sp.tau, true),
    ] {
        let data = extent(series.iter().map(|v| &v[..]));
        let (plot, (y_lo, y_hi)) = plot(id, y_label, height, unit, last, data);
        let prefix = if last { "τ" } else { "η_w" };
        let r = plot.show(ui, |p| {
            p.set_plot_bounds_x(x_range());
            p.set_plot_bounds_y(y_lo..=y_hi);
            p.set_auto_bounds([false, false]);
            for (i, (name, color, dash)) in CHANNELS.iter().enumerate() {
                p.line(
                    Line::new(format!("{prefix} {name}"), &series[i][..])
                        .allow_band(false)
                        .color(*color)
                        .style(dash.style())
                        .width(1.4),
                );
            }
            lines.vlines().for_each(|v| p.vline(v));
        });
        lines.hover(r);
    }
}

/// How the spectra were made (or what they wait for).
pub(super) fn psd_note_ui(ui: &mut Ui, sp: &Spectra) {
    let segment_s = sp.welch.as_ref().map_or(SEGMENT_S, |w| w.segment_len() as f64 * w.dt_s());
    // Which samples: only those since the newest event, so that one loop's spectrum is shown.
    let since = sp.since_s.map_or(String::new(), |t| format!(" since the newest event at t = {t:.0} s"));
    let psd_note = if sp.segments == 0 {
        format!("PSD: collecting — needs {segment_s:.0} s of history{since}")
    } else {
        format!(
            "PSD: Welch, Hann, last {:.0} s{since} ({} segments of {segment_s:.0} s, Δω = {:.3} rad/s); η_w: m²·s/rad (ψ: rad²·s/rad), τ: N²·s/rad (N: (N·m)²·s/rad)",
            sp.record_s,
            sp.segments,
            2.0 * PI / SEGMENT_S
        )
    };
    ui.label(RichText::new(psd_note).small().weak()).on_hover_text(
        "One-sided power spectral density of the logged η_w (the wave in the measurement) and τ (the \
         thrust), from the samples since the newest event (a mode switch, a new sea or set-point, an \
         edit) only: one loop's spectrum. Under the dynamical corrector the wave's peak is in η_w but \
         not in τ.",
    );
}

/// Decade lines (thick) and the 2…9 multiples (thin) on a log10 ω axis.
fn decade_grid(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let mut marks = Vec::new();
    if !(lo.is_finite() && hi.is_finite()) || hi - lo > 12.0 {
        return marks;
    }
    for d in (lo.floor() as i32)..=(hi.ceil() as i32) {
        for k in 1..10 {
            let x = f64::from(d) + f64::from(k).log10();
            if (lo..=hi).contains(&x) {
                marks.push(GridMark { value: x, step_size: if k == 1 { 1.0 } else { 0.1 } });
            }
        }
    }
    marks
}

/// The 10^x formatter: a tick at x = log10 ω reads as ω (decades, 2× and 5×; the others unlabelled).
fn omega_tick(mark: GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let w = 10f64.powf(mark.value);
    let mantissa = w / 10f64.powf(mark.value.floor());
    if [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-6) {
        format!("{}", round_sig(w))
    } else {
        String::new()
    }
}

fn round_sig(w: f64) -> f64 {
    let scale = 10f64.powf(w.log10().floor() - 3.0);
    (w / scale).round() * scale
}

/// Bold (the active mode) or faint (the others), in the channel's dash.
fn styled<'a>(line: Line<'a>, color: Color32, dash: Dash, bold: bool) -> Line<'a> {
    // No bands: egui_plot would fill from a merged pixel's extent across to the next point.
    let line = line.style(dash.style()).allow_band(false);
    if bold { line.color(color).width(2.4) } else { line.color(color.gamma_multiply(0.35)).width(1.0) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_decade_grid_has_thick_decades_and_labels_read_as_omega() {
        let marks =
            decade_grid(GridInput { bounds: (0.049f64.log10(), 2.01f64.log10()), base_step_size: 0.01 });
        let decades: Vec<f64> = marks.iter().filter(|m| m.step_size == 1.0).map(|m| m.value).collect();
        assert_eq!(decades, vec![-1.0, 0.0]);
        let labels: Vec<String> =
            marks.iter().map(|m| omega_tick(*m, &(0.0..=1.0))).filter(|s| !s.is_empty()).collect();
        assert_eq!(labels, vec!["0.05", "0.1", "0.2", "0.5", "1", "2"]);
    }
}
