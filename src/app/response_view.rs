//! The frequency-response view: *why* the wave vanishes from the thrust (spec §6).
//!
//! Left, the Bode plot of the closed loop from the wave η_w (added to the measurement) to the
//! thrust τ, `G(jω)` of [`crate::sim::frequency_response`], diagonal entries G_11, G_22, G_33, for
//! the astatic corrector (58), the dynamical one tuned at the ω it is tuned to now, and no
//! corrector; the active mode is bold. Right, the measured one-sided PSDs of η_w and of τ from the
//! history ([`crate::sim::psd`], Welch). All four plots share one log-ω axis (egui_plot has no log
//! axis: x is log10 ω with a decade grid and a 10^x formatter). Vertical markers show the true ω,
//! the estimate ω̂ and the tuned ω: as ω̂ converges the notch slides onto the wave.
//!
//! Nothing is recomputed per frame when nothing changed: the curves are cached by what they depend
//! on (the model, the set-point heading, the tuned ω to 1e-4 relative), the PSDs by the newest
//! sample (at most once per simulated second).

use std::f64::consts::PI;

use egui::{Color32, Id, RichText, Ui};
use egui_plot::{
    Corner, GridInput, GridMark, HoverPosition, Legend, Line, LineStyle, Plot, PlotPoint, VLine,
};

use super::plots::{BLUE, GOLD, GREEN, GREY, ORANGE, PURPLE};
use super::{Lab, View};
use crate::sim::closed_loop::ClosedLoop;
use crate::sim::frequency_response::{WaveToThrustResponse, log_spaced, magnitude};
use crate::sim::psd::Welch;
use crate::sim::simulation::setpoint_at;
use crate::sim::{CorrectorMode, Sample};

/// The ω axis \[rad/s\]: the band of the paper's waves (0.3, 0.455) with a decade either side.
pub const OMEGA_FROM_RAD_S: f64 = 0.05;
/// Upper end of the ω axis \[rad/s\].
pub const OMEGA_TO_RAD_S: f64 = 2.0;
/// Log-spaced points per curve (plus a few around the notch).
const POINTS: usize = 240;
/// The tuned ω is part of the cache key to this relative precision: closer re-tunings (ω̂
/// settling in its last digits) would not move the notch by a pixel.
const TUNED_KEY_REL: f64 = 1e-4;
/// Length of one Welch segment \[s\] (Δω = 2π/102.4 s ≈ 0.061 rad/s; at another dt the power of
/// two of samples nearest to it, `psd::segment_for`) and of the whole record, in segments.
const SEGMENT_S: f64 = 102.4;
const RECORD_SEGMENTS: f64 = 4.0;
/// Recompute the PSDs at most once per this much simulated time \[s\]…
const PSD_EVERY_S: f64 = 1.0;
/// …and at most once per this much wall time \[s\]: at 100× a simulated second passes every
/// frame, and six Welch PSDs each frame were a seventh of it (issue 12); four fresh spectra a
/// second still follow the run.
const PSD_EVERY_WALL_S: f64 = 0.25;

/// The three curves of the Bode plot, one per corrector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Curve {
    /// The astatic corrector (58), `τ_f = K_Δ ỹ`.
    Astatic,
    /// The dynamical corrector tuned at the current ω_tuned (also the fixed notch's curve).
    Notch,
    /// No corrector.
    Off,
}

impl Curve {
    const ALL: [Curve; 3] = [Curve::Astatic, Curve::Notch, Curve::Off];

    /// The curve of the mode that drives the thrusters.
    pub fn of(mode: CorrectorMode) -> Self {
        match mode {
            CorrectorMode::Astatic => Curve::Astatic,
            CorrectorMode::Dynamical | CorrectorMode::Fixed => Curve::Notch,
            CorrectorMode::Off => Curve::Off,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Curve::Astatic => "astatic",
            Curve::Notch => "dynamical",
            Curve::Off => "off",
        }
    }
}

/// The frequencies of the markers last drawn \[rad/s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Markers {
    /// ω of the wave now.
    pub true_rad_s: f64,
    /// The estimate ω̂.
    pub hat_rad_s: f64,
    /// The frequency the corrector is tuned to.
    pub tuned_rad_s: f64,
}

/// Magnitude (dB) and phase (deg) of G_ii, x = log10 ω.
#[derive(Debug, Clone, Default)]
struct Bode {
    db: [Vec<PlotPoint>; 3],
    phase: [Vec<PlotPoint>; 3],
}

#[derive(Debug, Clone, PartialEq)]
struct CurveKey {
    model: ClosedLoop,
    psi_star_rad: f64,
}

/// The PSD lines (x = log10 ω, y = dB) of η_w and τ and what they were made from.
#[derive(Debug, Default)]
struct Spectra {
    welch: Option<Welch>,
    /// Time and dt of the newest sample used.
    made_at: Option<(f64, f64)>,
    /// The UI's clock when they were made \[s\].
    made_wall_s: f64,
    samples: Vec<f64>,
    out: Vec<f64>,
    eta_w: [Vec<PlotPoint>; 3],
    tau: [Vec<PlotPoint>; 3],
    segments: usize,
    record_s: f64,
}

/// The frequency-response view.
#[derive(Debug, Default)]
pub struct ResponseView {
    base_key: Option<CurveKey>,
    /// Astatic and off: they do not depend on the tuning.
    base: [Bode; 2],
    notch_key: Option<(CurveKey, f64)>,
    notch: Bode,
    spectra: Spectra,
    recomputations: u64,
    bold: Option<Curve>,
    markers: Option<Markers>,
}

impl ResponseView {
    /// The curve drawn bold in the last frame (the active mode's).
    pub fn bold(&self) -> Option<Curve> {
        self.bold
    }

    /// The markers of the last frame.
    pub fn markers(&self) -> Option<Markers> {
        self.markers
    }

    /// How many times a G curve was computed (the cache is working if this stays put while
    /// nothing changes).
    pub fn recomputations(&self) -> u64 {
        self.recomputations
    }

    fn bode(&self, c: Curve) -> &Bode {
        match c {
            Curve::Astatic => &self.base[0],
            Curve::Notch => &self.notch,
            Curve::Off => &self.base[1],
        }
    }

    /// Brings the cached curves up to date with the model, ψ* and ω_tuned.
    fn update_curves(&mut self, model: &ClosedLoop, psi_star_rad: f64, tuned_rad_s: f64) {
        let key = CurveKey { model: model.clone(), psi_star_rad };
        if self.base_key.as_ref() != Some(&key) {
            let grid: Vec<f64> = log_spaced(OMEGA_FROM_RAD_S, OMEGA_TO_RAD_S, POINTS).collect();
            for (slot, mode) in [(0, CorrectorMode::Astatic), (1, CorrectorMode::Off)] {
                self.base[slot] = compute_bode(model, mode, tuned_rad_s, psi_star_rad, &grid);
            }
            self.recomputations += 2;
            self.base_key = Some(key.clone());
            self.notch_key = None;
        }
        let fresh = match &self.notch_key {
            Some((k, w)) => *k == key && (w - tuned_rad_s).abs() <= TUNED_KEY_REL * tuned_rad_s,
            None => false,
        };
        if !fresh {
            // The notch is a zero on the jω axis: points at and around ω_tuned show its depth.
            let mut grid: Vec<f64> = log_spaced(OMEGA_FROM_RAD_S, OMEGA_TO_RAD_S, POINTS).collect();
            grid.extend(
                [-1e-2, -3e-3, -1e-3, 0.0, 1e-3, 3e-3, 1e-2]
                    .map(|d| tuned_rad_s * (1.0 + d))
                    .into_iter()
                    .filter(|w| (OMEGA_FROM_RAD_S..=OMEGA_TO_RAD_S).contains(w)),
            );
            grid.sort_by(f64::total_cmp);
            self.notch = compute_bode(model, CorrectorMode::Dynamical, tuned_rad_s, psi_star_rad, &grid);
            self.recomputations += 1;
            self.notch_key = Some((key, tuned_rad_s));
        }
    }

    fn update_spectra(&mut self, history: &crate::sim::history::History, dt_s: f64, now_s: f64) {
        let Some(latest) = history.latest() else {
            self.spectra = Spectra::default();
            return;
        };
        let sp = &mut self.spectra;
        if let Some((t, dt)) = sp.made_at
            && dt == dt_s
            && latest.t >= t
            && (latest.t - t < PSD_EVERY_S || (0.0..PSD_EVERY_WALL_S).contains(&(now_s - sp.made_wall_s)))
        {
            return;
        }
        sp.made_wall_s = now_s;
        let segment = crate::sim::psd::segment_for(SEGMENT_S, dt_s, 64, 1 << 14);
        if sp.welch.as_ref().is_none_or(|w| w.segment_len() != segment || w.dt_s() != dt_s) {
            sp.welch = Welch::new(segment, dt_s);
        }
        let Some(welch) = sp.welch.as_mut() else { return };
        sp.made_at = Some((latest.t, dt_s));
        let record = (RECORD_SEGMENTS * segment as f64) as usize;
        let n = history.len().min(record);
        let skip = history.len() - n;
        sp.record_s = n as f64 * dt_s;
        sp.out.resize(welch.bins(), 0.0);
        let channels: [fn(&Sample) -> f64; 6] =
            [|s| s.eta_w.x, |s| s.eta_w.y, |s| s.eta_w.z, |s| s.tau.x, |s| s.tau.y, |s| s.tau.z];
        for (c, read) in channels.iter().enumerate() {
            sp.samples.clear();
            sp.samples.extend(history.iter().skip(skip).map(read));
            sp.segments = welch.psd(&sp.samples, &mut sp.out);
            let line = if c < 3 { &mut sp.eta_w[c] } else { &mut sp.tau[c - 3] };
            line.clear();
            if sp.segments == 0 {
                continue;
            }
            let peak = sp.out.iter().copied().fold(0.0, f64::max);
            // 120 dB below the peak is the floor: a zero channel draws a flat line, not −∞.
            let floor = (peak * 1e-12).max(1e-300);
            line.extend((1..welch.bins()).filter_map(|k| {
                let w = welch.omega_rad_s(k);
                (OMEGA_FROM_RAD_S..=OMEGA_TO_RAD_S)
                    .contains(&w)
                    .then(|| PlotPoint::new(w.log10(), 10.0 * sp.out[k].max(floor).log10()))
            }));
        }
    }
}

fn compute_bode(model: &ClosedLoop, mode: CorrectorMode, tuned: f64, psi: f64, grid: &[f64]) -> Bode {
    let mut b = Bode::default();
    let Ok(r) = WaveToThrustResponse::for_mode(model, mode, tuned, psi) else { return b };
    let mut last_phase = [None::<f64>; 3];
    for &w in grid {
        let Some(g) = r.at(w) else { continue };
        for i in 0..3 {
            let z = g[(i, i)];
            // dB re 1 N/m (1 N·m/rad for yaw); the exact zero of the notch is clamped to 1e-3.
            let db = 20.0 * magnitude(z).max(1e-3).log10();
            b.db[i].push(PlotPoint::new(w.log10(), db));
            // Unwrapped along ω, so that a phase passing ±180° draws no vertical jump.
            let mut p = z.im.atan2(z.re).to_degrees();
            if let Some(prev) = last_phase[i] {
                p += 360.0 * ((prev - p) / 360.0).round();
            }
            last_phase[i] = Some(p);
            b.phase[i].push(PlotPoint::new(w.log10(), p));
        }
    }
    b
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

/// The hover text of a marker within 5 points of the pointer, as a tooltip.
fn show_marker_hover(markers: &[(f64, String)], plot: egui_plot::PlotResponse<()>) {
    let Some(pos) = plot.response.hover_pos() else { return };
    let near =
        markers.iter().find(|(w, _)| (plot.transform.position_from_point_x(w.log10()) - pos.x).abs() < 5.0);
    if let Some((_, text)) = near {
        plot.response.on_hover_text_at_pointer(text.as_str());
    }
}

const CHANNELS: [(&str, Color32); 3] = [("surge x", BLUE), ("sway y", ORANGE), ("yaw ψ", GREEN)];

impl View for ResponseView {
    fn title(&self) -> &'static str {
        "Frequency response"
    }

    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        let sim = lab.session.sim();
        let t = sim.time();
        let psi_star = setpoint_at(sim.config(), t).z;
        let mode = sim.mode();
        let tuned = sim.coeffs().omega_rad_s;
        let markers =
            Markers { true_rad_s: sim.config().omega_at(t), hat_rad_s: sim.omega_hat(), tuned_rad_s: tuned };
        self.update_curves(sim.model(), psi_star, tuned);
        let now_s = ui.input(|i| i.time);
        self.update_spectra(sim.history(), sim.config().dt, now_s);
        let bold = Curve::of(mode);
        self.bold = Some(bold);
        self.markers = Some(markers);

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

        let marker_list = [
            (
                markers.true_rad_s,
                format!("true wave ω = {:.4} rad/s (the sea)", markers.true_rad_s),
                GREY,
                "ω true",
            ),
            (
                markers.hat_rad_s,
                format!(
                    "ω^ = {:.4} rad/s: the online estimate (37)–(51) the tuning follows",
                    markers.hat_rad_s
                ),
                PURPLE,
                "ω^ estimate",
            ),
            (
                markers.tuned_rad_s,
                format!(
                    "ω tuned = {:.4} rad/s: where the dynamical corrector's zero is",
                    markers.tuned_rad_s
                ),
                GOLD,
                "ω tuned",
            ),
        ];
        let hover_list: Vec<(f64, String)> = marker_list.iter().map(|m| (m.0, m.1.clone())).collect();
        let vlines = |legend: bool| -> Vec<VLine> {
            marker_list
                .iter()
                .filter(|m| m.0 > 0.0 && m.0.is_finite())
                .map(|m| {
                    let style = if m.3 == "ω tuned" { LineStyle::dashed_dense() } else { LineStyle::Solid };
                    VLine::new(if legend { m.3 } else { "" }, m.0.log10()).color(m.2).width(1.2).style(style)
                })
                .collect()
        };

        let group = Id::unique("dp_lab_omega_axis");
        let x_range = OMEGA_FROM_RAD_S.log10()..=OMEGA_TO_RAD_S.log10();
        // Short y labels (the legends say what each line is): at the panel's default height a
        // longer one ("PSD η_w [dB]") ran into its neighbour's.
        let plot = |id: &'static str, y_label: &'static str, height: f32, unit: &'static str, last: bool| {
            Plot::new(id)
                .height(height)
                .link_axis(group, [true, false])
                .link_cursor(group, [true, false])
                .y_axis_label(y_label)
                .y_axis_min_width(44.0)
                .x_grid_spacer(decade_grid)
                .x_axis_formatter(omega_tick)
                .show_axes([last, true])
                .allow_drag(false)
                .allow_zoom(false)
                .allow_scroll(false)
                .allow_boxed_zoom(false)
                .allow_double_click_reset(false)
                .legend(
                    Legend::default()
                        .position(Corner::RightBottom)
                        .background_alpha(0.6)
                        .text_style(egui::TextStyle::Small),
                )
                .label_formatter(move |hover| {
                    let (name, p) = match hover {
                        HoverPosition::NearDataPoint { plot_name, position, .. } => (*plot_name, *position),
                        HoverPosition::Elsewhere { position } => ("", *position),
                    };
                    Some(format!("{name}\nω = {:.4} rad/s\n{:.1} {unit}", 10f64.powf(p.x), p.y))
                })
        };

        let height = ((ui.available_height() - 40.0) / 2.0).max(70.0);
        ui.columns(2, |cols| {
            let left = &mut cols[0];
            let bode_curves = Curve::ALL.map(|c| (c, self.bode(c)));
            let r = plot("response_magnitude", "|G| [dB]", height, "dB", false).show(left, |p| {
                p.set_plot_bounds_x(x_range.clone());
                p.set_auto_bounds([false, true]);
                for (c, b) in bode_curves {
                    for (i, (name, color)) in CHANNELS.iter().enumerate() {
                        // Only the active mode's curves are named, so the legend lists three
                        // channels, not eighteen curves over the plot; the faint ones are told
                        // apart by the "bold: …" line above.
                        let label = if c == bold {
                            format!("G{0}{0} {name}, {1}", i + 1, c.label())
                        } else {
                            String::new()
                        };
                        p.line(styled(Line::new(label, &b.db[i][..]), *color, c == bold));
                    }
                }
                for v in vlines(true) {
                    p.vline(v);
                }
            });
            show_marker_hover(&hover_list, r);
            let r = plot("response_phase", "∠G [deg]", height, "deg", true).show(left, |p| {
                p.set_plot_bounds_x(x_range.clone());
                p.set_auto_bounds([false, true]);
                for (c, b) in bode_curves {
                    for (i, (name, color)) in CHANNELS.iter().enumerate() {
                        let label =
                            if c == bold { format!("∠G{0}{0} {name}", i + 1) } else { String::new() };
                        p.line(styled(Line::new(label, &b.phase[i][..]), *color, c == bold));
                    }
                }
                for v in vlines(false) {
                    p.vline(v);
                }
            });
            show_marker_hover(&hover_list, r);

            let right = &mut cols[1];
            let sp = &self.spectra;
            let r = plot("psd_eta_w", "η_w [dB]", height, "dB re 1 m²·s/rad", false).show(right, |p| {
                p.set_plot_bounds_x(x_range.clone());
                p.set_auto_bounds([false, true]);
                for (i, (name, color)) in CHANNELS.iter().enumerate() {
                    p.line(Line::new(format!("η_w {name}"), &sp.eta_w[i][..]).color(*color).width(1.4));
                }
                for v in vlines(false) {
                    p.vline(v);
                }
            });
            show_marker_hover(&hover_list, r);
            let r = plot("psd_tau", "τ [dB]", height, "dB re 1 N²·s/rad", true).show(right, |p| {
                p.set_plot_bounds_x(x_range.clone());
                p.set_auto_bounds([false, true]);
                for (i, (name, color)) in CHANNELS.iter().enumerate() {
                    p.line(Line::new(format!("τ {name}"), &sp.tau[i][..]).color(*color).width(1.4));
                }
                for v in vlines(false) {
                    p.vline(v);
                }
            });
            show_marker_hover(&hover_list, r);
        });
        let sp = &self.spectra;
        let segment_s = sp.welch.as_ref().map_or(SEGMENT_S, |w| w.segment_len() as f64 * w.dt_s());
        let psd_note = if sp.segments == 0 {
            format!("PSD: collecting — needs {segment_s:.0} s of history")
        } else {
            format!(
                "PSD: Welch, Hann, last {:.0} s ({} segments of {segment_s:.0} s, Δω = {:.3} rad/s); η_w: m²·s/rad (ψ: rad²·s/rad), τ: N²·s/rad (N: (N·m)²·s/rad)",
                sp.record_s,
                sp.segments,
                2.0 * PI / SEGMENT_S
            )
        };
        ui.label(RichText::new(psd_note).small().weak()).on_hover_text(
            "One-sided power spectral density of the logged η_w (the wave in the measurement) and τ (the \
             thrust). Under the dynamical corrector the wave's peak is in η_w but not in τ.",
        );
    }
}

/// Bold (the active mode) or faint (the others).
fn styled<'a>(line: Line<'a>, color: Color32, bold: bool) -> Line<'a> {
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

    #[test]
    fn the_active_mode_picks_the_bold_curve() {
        assert_eq!(Curve::of(CorrectorMode::Astatic), Curve::Astatic);
        assert_eq!(Curve::of(CorrectorMode::Dynamical), Curve::Notch);
        assert_eq!(Curve::of(CorrectorMode::Fixed), Curve::Notch);
        assert_eq!(Curve::of(CorrectorMode::Off), Curve::Off);
    }
}
