//! A top-down map of the vessel in the NED frame of the paper's (1)–(2): north (x) up, east (y)
//! right, heading ψ clockwise from north. The hull is drawn to scale (Northern Clipper, L = 76.2 m,
//! beam ≈ 18 m) at η = (x, y, ψ), with the set-point η*, the recent track, arrows for the surge and
//! sway thrust τ_X, τ_Y (body frame, turned onto the map by R(ψ)) and an arc for the yaw moment τ_N.
//! A click on the map moves the set-point's x, y there and keeps ψ*. The six thrusters sit at
//! their positions with an arrow for each force, coloured by the percent of its maximum (issue 10).
//!
//! Also the readouts beside it ([`ReadoutsView`]): position error, thrust, and the wave-frequency
//! thrust amplitude that the dynamical corrector is meant to remove.

use egui::{Align2, Color32, FontId, Pos2, Rect, RichText, Sense, Shape, Stroke, Ui, Vec2, pos2, vec2};

use super::thrusters_view::load_colour;
use super::{Lab, View};
use crate::session::FIT_PERIODS;
use crate::sim::CorrectorMode;
use crate::sim::WaveThrust;
use crate::sim::simulation::setpoint_at;
use crate::sim::thrusters::N_THRUSTERS;

/// Length between perpendiculars of the Northern Clipper \[m\].
pub const HULL_LENGTH_M: f64 = 76.2;
/// Beam \[m\].
pub const HULL_BEAM_M: f64 = 18.0;
/// Thrust drawn as an arrow of 30 % of the map's width [N]: the paper's wave forces are 3–5 MN.
const THRUST_REF_N: f64 = 5e6;
/// Yaw moment drawn as a quarter turn [N·m]: the paper's wave moment is 2·10⁷ N·m.
const MOMENT_REF_NM: f64 = 2e7;
/// Length of a thruster's force arrow at its maximum thrust \[px\].
const THRUSTER_ARROW_PX: f64 = 24.0;
/// Track drawn behind the ship \[s\].
const TRACK_S: f64 = 300.0;

const HULL_FILL: Color32 = Color32::from_rgb(0x5a, 0x6e, 0x8c);
const HULL_EDGE: Color32 = Color32::from_rgb(0xd0, 0xd8, 0xe8);
// The map uses the plots' colours, so that an axis looks the same in both.
const SETPOINT: Color32 = super::plots::GREEN;
const TRACK: Color32 = Color32::from_rgb(0x8a, 0x9b, 0xb8);
const SURGE: Color32 = super::plots::BLUE;
const SWAY: Color32 = super::plots::ORANGE;
const YAW: Color32 = super::plots::GREEN;

/// The part of the NED plane on the map: a square of half-width `half` \[m\] around `center`
/// (x north, y east). Kept between frames and changed only when the ship or the set-point leaves
/// it, so that the map does not jitter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapFrame {
    /// Centre (x north, y east) \[m\].
    pub center: [f64; 2],
    /// Half the width of the square \[m\].
    pub half: f64,
}

impl MapFrame {
    /// A frame that holds the points with a margin of one hull length, its size and centre rounded
    /// so that small motions do not change it.
    pub fn fit(points: &[[f64; 2]]) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points.iter().filter(|p| p[0].is_finite() && p[1].is_finite()) {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if !lo[0].is_finite() {
            return Self { center: [0.0, 0.0], half: 100.0 };
        }
        let need = ((hi[0] - lo[0]).max(hi[1] - lo[1]) / 2.0 + HULL_LENGTH_M).max(60.0);
        let half = nice_ceil(need * 1.15);
        let snap = half / 4.0;
        let center = std::array::from_fn(|k| ((lo[k] + hi[k]) / 2.0 / snap).round() * snap);
        Self { center, half }
    }

    /// Does the frame still show the points well: inside, with room for the hull, and not lost in a
    /// far too large map?
    pub fn holds(&self, points: &[[f64; 2]]) -> bool {
        let inner = self.half - 0.6 * HULL_LENGTH_M;
        let inside = points
            .iter()
            .all(|p| (p[0] - self.center[0]).abs() <= inner && (p[1] - self.center[1]).abs() <= inner);
        inside && Self::fit(points).half >= self.half / 4.0
    }
}

/// The smallest of 1, 2, 5 × 10ⁿ that is ≥ v.
fn nice_ceil(v: f64) -> f64 {
    let e = 10f64.powf(v.max(1e-9).log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * e).find(|x| *x >= v).unwrap_or(10.0 * e)
}

/// Screen ↔ NED for one frame of the map.
#[derive(Debug, Clone, Copy)]
struct Transform {
    rect: Rect,
    frame: MapFrame,
    px_per_m: f32,
}

impl Transform {
    fn new(rect: Rect, frame: MapFrame) -> Self {
        Self { rect, frame, px_per_m: (rect.width().min(rect.height()) / 2.0) / frame.half as f32 }
    }

    /// Screen position of a point (x north, y east) \[m\].
    fn screen(&self, x: f64, y: f64) -> Pos2 {
        let c = self.rect.center();
        pos2(
            c.x + ((y - self.frame.center[1]) as f32) * self.px_per_m,
            c.y - ((x - self.frame.center[0]) as f32) * self.px_per_m,
        )
    }

    /// The point (x north, y east) \[m\] under a screen position.
    fn ned(&self, p: Pos2) -> [f64; 2] {
        let c = self.rect.center();
        [
            self.frame.center[0] - f64::from((p.y - c.y) / self.px_per_m),
            self.frame.center[1] + f64::from((p.x - c.x) / self.px_per_m),
        ]
    }
}

/// A screen direction of the bearing `b` (clockwise from north) [rad].
fn bearing(b: f64) -> Vec2 {
    vec2(b.sin() as f32, -(b.cos() as f32))
}

/// The map view.
#[derive(Debug, Default)]
pub struct VesselView {
    frame: Option<MapFrame>,
}

impl View for VesselView {
    fn title(&self) -> &'static str {
        "Vessel (top-down, north up)"
    }

    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        let sim = lab.session.sim();
        let eta = sim.state().fixed_rows::<3>(3).into_owned();
        let sp = setpoint_at(sim.config(), sim.time());
        let points = [[eta.x, eta.y], [sp.x, sp.y]];
        let frame = match self.frame {
            Some(f) if f.holds(&points) => f,
            _ => MapFrame::fit(&points),
        };
        self.frame = Some(frame);

        let side = ui.available_width().min(ui.available_height() - 8.0).max(120.0);
        let (response, painter) = ui.allocate_painter(vec2(ui.available_width(), side), Sense::click());
        let response = response
            .on_hover_text("Click to move the set-point x*, y* here (ψ* is kept).")
            .accessible_name("Vessel map");
        let rect = Rect::from_center_size(response.rect.center(), Vec2::splat(side));
        let tf = Transform::new(rect, frame);
        let visuals = ui.visuals();
        painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);

        // Grid every quarter of the half-width, labelled in metres.
        let grid = frame.half / 2.0;
        let grid_stroke = Stroke::new(1.0, visuals.weak_text_color().gamma_multiply(0.35));
        let font = FontId::proportional(10.0);
        for k in -1..=1 {
            let north = frame.center[0] + f64::from(k) * grid;
            let east = frame.center[1] + f64::from(k) * grid;
            let (a, b) = (
                tf.screen(north, frame.center[1] - frame.half),
                tf.screen(north, frame.center[1] + frame.half),
            );
            painter.line_segment([a, b], grid_stroke);
            painter.text(
                a + vec2(3.0, -2.0),
                Align2::LEFT_BOTTOM,
                format!("x {north:.0}"),
                font.clone(),
                visuals.weak_text_color(),
            );
            let (a, b) = (
                tf.screen(frame.center[0] + frame.half, east),
                tf.screen(frame.center[0] - frame.half, east),
            );
            painter.line_segment([a, b], grid_stroke);
            painter.text(
                b + vec2(3.0, -3.0),
                Align2::LEFT_BOTTOM,
                format!("y {east:.0}"),
                font.clone(),
                visuals.weak_text_color(),
            );
        }
        painter.text(
            rect.right_top() + vec2(-8.0, 6.0),
            Align2::RIGHT_TOP,
            "N ↑  (x north, y east, m)",
            FontId::proportional(11.0),
            visuals.text_color(),
        );

        // Recent track of the true position.
        let t_now = sim.time();
        let recent: Vec<Pos2> =
            sim.history().since(t_now - TRACK_S).map(|s| tf.screen(s.eta.x, s.eta.y)).collect();
        let step = (recent.len() / 600).max(1);
        let track: Vec<Pos2> = recent.iter().step_by(step).copied().collect();
        if track.len() >= 2 {
            painter.add(Shape::line(track, Stroke::new(1.2, TRACK.gamma_multiply(0.8))));
        }

        // The set-point: a ring with a tick along ψ*.
        let sp_screen = tf.screen(sp.x, sp.y);
        painter.circle_stroke(sp_screen, 7.0, Stroke::new(2.0, SETPOINT));
        painter.line_segment([sp_screen, sp_screen + bearing(sp.z) * 16.0], Stroke::new(2.0, SETPOINT));
        painter.text(
            sp_screen + vec2(9.0, 9.0),
            Align2::LEFT_TOP,
            "η*",
            FontId::proportional(12.0),
            SETPOINT,
        );

        // The hull: stern corners, shoulders, bow, in the body frame (x forward, y starboard).
        let (l, b) = (HULL_LENGTH_M / 2.0, HULL_BEAM_M / 2.0);
        let body = [(-l, -b), (l - 16.0, -b), (l, 0.0), (l - 16.0, b), (-l, b)];
        let (c, s) = (eta.z.cos(), eta.z.sin());
        let to_map = |xb: f64, yb: f64| tf.screen(eta.x + xb * c - yb * s, eta.y + xb * s + yb * c);
        let hull: Vec<Pos2> = body.iter().map(|&(xb, yb)| to_map(xb, yb)).collect();
        painter.add(Shape::convex_polygon(hull, HULL_FILL, Stroke::new(1.5, HULL_EDGE)));
        // The bridge, forward as on a supply vessel, so that the heading reads at a glance.
        let bridge: Vec<Pos2> =
            [(l - 30.0, -b * 0.7), (l - 20.0, -b * 0.7), (l - 20.0, b * 0.7), (l - 30.0, b * 0.7)]
                .iter()
                .map(|&(xb, yb)| to_map(xb, yb))
                .collect();
        painter.add(Shape::convex_polygon(bridge, HULL_EDGE, Stroke::NONE));

        // The thrusters at their positions: an arrow for each one's force along its direction
        // (full length at its maximum), coloured by the percent of its maximum, red when saturated.
        if let Some(last) = sim.last_sample() {
            let th = &sim.model().thrusters;
            for i in 0..N_THRUSTERS {
                let at = to_map(th.x_m[i], th.y_m[i]);
                let fraction = last.u[i] / th.max_n[i];
                let colour = load_colour(fraction.abs(), th.saturated(&last.u, i));
                let force = bearing(eta.z + th.direction_rad[i])
                    * (fraction.clamp(-1.5, 1.5) * THRUSTER_ARROW_PX) as f32;
                painter.circle_filled(at, 3.5, colour);
                painter.arrow(at, force, Stroke::new(2.0, colour));
            }
        }

        // Thrust: τ_X along the hull, τ_Y across it, both in the body frame.
        if let Some(last) = sim.last_sample() {
            let centre = tf.screen(eta.x, eta.y);
            let px_per_n = f64::from(side) * 0.3 / THRUST_REF_N;
            let surge = bearing(eta.z) * (last.tau.x * px_per_n) as f32;
            let sway = bearing(eta.z + std::f64::consts::FRAC_PI_2) * (last.tau.y * px_per_n) as f32;
            painter.arrow(centre, surge, Stroke::new(3.0, SURGE));
            painter.arrow(centre, sway, Stroke::new(3.0, SWAY));

            // Yaw moment: an arc around the hull, clockwise (as ψ) for a positive τ_N.
            let sweep = (last.tau.z / MOMENT_REF_NM * std::f64::consts::FRAC_PI_2).clamp(-4.7, 4.7);
            let radius = (HULL_LENGTH_M as f32 * 0.62 * tf.px_per_m).max(18.0);
            if sweep.abs() > 0.02 {
                let n = 24;
                let arc: Vec<Pos2> = (0..=n)
                    .map(|i| centre + bearing(eta.z + sweep * f64::from(i) / f64::from(n)) * radius)
                    .collect();
                let end = arc[n as usize];
                let before = arc[n as usize - 1];
                painter.add(Shape::line(arc, Stroke::new(2.5, YAW)));
                let dir = (end - before).normalized() * 8.0;
                let normal = vec2(-dir.y, dir.x) * 0.6;
                painter.add(Shape::convex_polygon(
                    vec![end + dir, end - dir * 0.2 + normal, end - dir * 0.2 - normal],
                    YAW,
                    Stroke::NONE,
                ));
            }
        }

        // Scale bar and legend.
        let bar_m = nice_ceil(frame.half / 3.0) / 2.0;
        let bar_px = bar_m as f32 * tf.px_per_m;
        let origin = rect.left_top() + vec2(10.0, 22.0);
        painter.line_segment([origin, origin + vec2(bar_px, 0.0)], Stroke::new(2.0, visuals.text_color()));
        painter.text(
            origin + vec2(0.0, -4.0),
            Align2::LEFT_BOTTOM,
            format!("{bar_m:.0} m"),
            font.clone(),
            visuals.text_color(),
        );
        painter.text(
            rect.right_bottom() + vec2(-8.0, -8.0),
            Align2::RIGHT_BOTTOM,
            format!("arrows: {:.0} MN = {:.0} px", THRUST_REF_N / 1e6, f64::from(side) * 0.3),
            font,
            visuals.weak_text_color(),
        );

        super::layout::report(|r| r.map = super::layout::xywh(rect));
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
            && rect.contains(p)
        {
            let [x, y] = tf.ned(p);
            let (x, y) = ((x * 10.0).round() / 10.0, (y * 10.0).round() / 10.0);
            let [_, _, psi_deg] = super::controls::active_setpoint(lab.session.sim());
            lab.edits.set_setpoint(lab.session.sim_mut(), x, y, psi_deg);
        }
        ui.horizontal(|ui| {
            ui.label(RichText::new("■").color(SURGE));
            ui.label(RichText::new("τ_X surge").small());
            ui.label(RichText::new("■").color(SWAY));
            ui.label(RichText::new("τ_Y sway").small());
            ui.label(RichText::new("◠").color(YAW));
            ui.label(RichText::new("τ_N yaw").small());
            ui.label(RichText::new("◯").color(SETPOINT));
            ui.label(RichText::new("set-point").small());
        });
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new("●→").color(load_colour(0.2, false)));
            ui.label(RichText::new("thrust u_i (full arrow = its maximum), green → orange = % of max,").small());
            ui.label(RichText::new("red").color(super::thrusters_view::SATURATED).small());
            ui.label(RichText::new("= saturated").small());
        })
        .response
        .on_hover_text("The six thrusters of the supply vessel: four tunnels push across the hull, two main propellers along it.");
    }
}

/// The readouts: errors, thrust, wave-frequency thrust.
#[derive(Debug, Default)]
pub struct ReadoutsView;

/// What to look for in the current mode, in the paper's terms.
fn mode_hint(mode: CorrectorMode) -> &'static str {
    match mode {
        CorrectorMode::Astatic => {
            "Astatic corrector (58): the load is rejected, but the wave passes to the thrusters — \
             τ oscillates at ω and the wave part of τ is large."
        }
        CorrectorMode::Dynamical => {
            "Dynamical corrector: tuned to ω^ by (27)–(33), it cancels the thrust at the wave frequency. \
             Once ω^ has converged to ω the wave part of τ drops to almost nothing."
        }
        CorrectorMode::Off => {
            "No corrector: the PD law alone. The wave reaches the thrusters, and a constant load d0 \
             leaves a steady position error."
        }
        CorrectorMode::Fixed => {
            "Fixed notch: tuned once to ω_f. It works while the sea stays at ω_f; change ω and the \
             wave part of τ comes back."
        }
    }
}

fn kilo(v: f64) -> String {
    format!("{:.0} k", v / 1e3)
}

impl View for ReadoutsView {
    fn title(&self) -> &'static str {
        "Readouts"
    }

    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        let sim = lab.session.sim();
        let Some(last) = sim.last_sample() else {
            ui.label(RichText::new("No step yet.").weak());
            return;
        };
        let err = last.eta - last.eta_star;
        let dist = err.x.hypot(err.y);
        let heading_err = err.z.to_degrees();
        // The fit needs FIT_PERIODS whole wave periods since the start or the newest event (a mode
        // switch, a new set-point or sea, an edit): over a shorter stretch it would report that
        // transient as wave thrust.
        let fit_window_s = FIT_PERIODS * std::f64::consts::TAU / last.w_true;
        let wave = sim.wave_thrust(FIT_PERIODS);
        egui::Grid::new("readouts").num_columns(4).striped(true).spacing([10.0, 3.0]).show(ui, |ui| {
            ui.label("");
            ui.label(RichText::new("X / x").strong());
            ui.label(RichText::new("Y / y").strong());
            ui.label(RichText::new("N / ψ").strong());
            ui.end_row();

            ui.label("error η − η*")
                .on_hover_text("Position error [m] and heading error [deg] of the true η.");
            ui.label(format!("{:+.2} m", err.x));
            ui.label(format!("{:+.2} m", err.y));
            ui.label(format!("{heading_err:+.2}°"));
            ui.end_row();

            ui.label("thrust τ now").on_hover_text("τ = τ_dp + τ_f at this step: X, Y [N], N [N·m].");
            ui.label(format!("{}N", kilo(last.tau.x)));
            ui.label(format!("{}N", kilo(last.tau.y)));
            ui.label(format!("{}N·m", kilo(last.tau.z)));
            ui.end_row();

            ui.label("wave part of τ").on_hover_text(format!(
                "Amplitude of the thrust at the wave frequency, fitted over the last {FIT_PERIODS} wave \
                 periods ({fit_window_s:.0} s) with no event inside them. The astatic corrector passes \
                 the wave to the thrusters; the dynamical one, tuned to ω^ ≈ ω, removes it (the \
                 paper's claim)."
            ));
            match wave {
                Some(WaveThrust::Fitted(a)) => {
                    ui.label(format!("{}N", kilo(a.x)));
                    ui.label(format!("{}N", kilo(a.y)));
                    ui.label(format!("{}N·m", kilo(a.z)));
                }
                Some(WaveThrust::Settling { ready_at_s }) => {
                    ui.label("settling…").on_hover_text(format!(
                        "Something changed less than {FIT_PERIODS} wave periods ago; its transient is not \
                         the wave's response. The fit starts again at t = {ready_at_s:.0} s."
                    ));
                    ui.label("");
                    ui.label("");
                }
                None => {
                    for _ in 0..3 {
                        ui.label("—").on_hover_text("No step yet.");
                    }
                }
            }
            ui.end_row();

            ui.label("wave-band τ (std)").on_hover_text(format!(
                "Standard deviation of the thrust about its mean and trend over the same \
                 {fit_window_s:.0} s: all the thrust variation, whatever its frequency. In the \
                 paper's regular sea it is the wave amplitude above over √2; in an irregular \
                 (JONSWAP) sea it is the honest measure, because a notch at ω^ removes one \
                 frequency, not the whole band."
            ));
            match sim.wave_band(FIT_PERIODS) {
                Some(s) => {
                    ui.label(format!("{}N", kilo(s.x)));
                    ui.label(format!("{}N", kilo(s.y)));
                    ui.label(format!("{}N·m", kilo(s.z)));
                }
                None => {
                    for _ in 0..3 {
                        ui.label("—").on_hover_text("Settling, or no step yet.");
                    }
                }
            }
            ui.end_row();
        });
        egui::Grid::new("readouts_modes").num_columns(2).spacing([10.0, 3.0]).show(ui, |ui| {
            ui.label("distance to η*");
            ui.label(format!("{dist:.2} m"));
            ui.end_row();
            ui.label("corrector").on_hover_text("The corrector mode of the last step.");
            ui.label(last.mode.name());
            ui.end_row();
            ui.label("wave ω / ω^ / tuned").on_hover_text(
                "The true wave frequency, the estimate ω^ and the frequency the corrector is tuned to \
                 [rad/s].",
            );
            ui.label(format!(
                "{:.3} / {:.3} / {:.3} rad/s",
                last.w_true,
                sim.omega_hat(),
                sim.coeffs().omega_rad_s
            ));
            ui.end_row();
        });
        ui.add_space(4.0);
        ui.label(RichText::new(mode_hint(last.mode)).small().weak());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screen_and_ned_are_inverse_and_north_is_up() {
        let tf = Transform::new(
            Rect::from_min_size(pos2(0.0, 0.0), vec2(200.0, 200.0)),
            MapFrame { center: [10.0, 20.0], half: 100.0 },
        );
        let p = tf.screen(10.0, 20.0);
        assert_eq!(p, pos2(100.0, 100.0));
        assert!(tf.screen(60.0, 20.0).y < p.y, "north is up");
        assert!(tf.screen(10.0, 70.0).x > p.x, "east is right");
        let [x, y] = tf.ned(tf.screen(-33.0, 47.5));
        assert!((x + 33.0).abs() < 1e-3 && (y - 47.5).abs() < 1e-3);
    }

    #[test]
    fn the_frame_holds_ship_and_setpoint_and_stays_put_for_small_motions() {
        let f = MapFrame::fit(&[[0.0, 0.0], [10.0, 20.0]]);
        assert!(f.holds(&[[0.0, 0.0], [10.0, 20.0]]));
        assert!(f.holds(&[[2.0, 1.0], [10.0, 20.0]]), "a small motion keeps the frame");
        assert!(!f.holds(&[[500.0, 0.0], [10.0, 20.0]]), "a far set-point needs a new frame");
        let far = MapFrame::fit(&[[0.0, 0.0], [500.0, 0.0]]);
        assert!(far.half >= 250.0);
        assert!(!far.holds(&[[0.0, 0.0], [1.0, 0.0]]), "a frame far too large is dropped");
        assert_eq!(nice_ceil(130.0), 200.0);
        assert_eq!(nice_ceil(100.0), 100.0);
    }
}
