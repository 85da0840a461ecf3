//! The painting of the vessel map, one painter function per layer (the grid, the track, the
//! set-point, the hull, the thrusters, the thrust arrows, the scale), and the geometry they share:
//! the part of the NED plane shown ([`MapFrame`]) and the screen ↔ NED transform ([`Transform`]).
//! North (x) is up, east (y) right, headings clockwise from north, as in the paper's (1)–(2).

use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Shape, Stroke, Vec2, Visuals, pos2, vec2};

use super::thrust_colours::load_colour;
use crate::sim::Sample;
use crate::sim::history::History;
use crate::sim::thrusters::{N_THRUSTERS, Thrusters};
use nalgebra::Vector3;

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
/// The set-point's colour.
pub const SETPOINT: Color32 = super::plots::GREEN;
const TRACK: Color32 = Color32::from_rgb(0x8a, 0x9b, 0xb8);
/// The surge thrust's colour.
pub const SURGE: Color32 = super::plots::SKY_BLUE;
/// The sway thrust's colour.
pub const SWAY: Color32 = super::plots::ORANGE;
/// The yaw moment's colour.
pub const YAW: Color32 = super::plots::GREEN;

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
pub struct Transform {
    rect: Rect,
    frame: MapFrame,
    px_per_m: f32,
}

impl Transform {
    /// The map of `frame` drawn in the square `rect`.
    pub fn new(rect: Rect, frame: MapFrame) -> Self {
        Self { rect, frame, px_per_m: (rect.width().min(rect.height()) / 2.0) / frame.half as f32 }
    }

    /// Screen position of a point (x north, y east) \[m\].
    pub fn screen(&self, x: f64, y: f64) -> Pos2 {
        let c = self.rect.center();
        pos2(
            c.x + ((y - self.frame.center[1]) as f32) * self.px_per_m,
            c.y - ((x - self.frame.center[0]) as f32) * self.px_per_m,
        )
    }

    /// The point (x north, y east) \[m\] under a screen position.
    pub fn ned(&self, p: Pos2) -> [f64; 2] {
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

/// The grid every quarter of the half-width, labelled in metres, and the north label.
pub fn grid(painter: &Painter, tf: &Transform, visuals: &Visuals) {
    let frame = tf.frame;
    let grid = frame.half / 2.0;
    let grid_stroke = Stroke::new(1.0, visuals.weak_text_color().gamma_multiply(0.35));
    let font = FontId::proportional(10.0);
    for k in -1..=1 {
        let north = frame.center[0] + f64::from(k) * grid;
        let east = frame.center[1] + f64::from(k) * grid;
        let (a, b) =
            (tf.screen(north, frame.center[1] - frame.half), tf.screen(north, frame.center[1] + frame.half));
        painter.line_segment([a, b], grid_stroke);
        let weak = visuals.weak_text_color();
        painter.text(a + vec2(3.0, -2.0), Align2::LEFT_BOTTOM, format!("x {north:.0}"), font.clone(), weak);
        let (a, b) =
            (tf.screen(frame.center[0] + frame.half, east), tf.screen(frame.center[0] - frame.half, east));
        painter.line_segment([a, b], grid_stroke);
        painter.text(b + vec2(3.0, -3.0), Align2::LEFT_BOTTOM, format!("y {east:.0}"), font.clone(), weak);
    }
    painter.text(
        tf.rect.right_top() + vec2(-8.0, 6.0),
        Align2::RIGHT_TOP,
        "N ↑  (x north, y east, m)",
        FontId::proportional(11.0),
        visuals.text_color(),
    );
}

/// The recent track of the true position (the last `TRACK_S` = 300 s, at most about 600 points).
pub fn track(painter: &Painter, tf: &Transform, history: &History, t_now: f64) {
    let recent: Vec<Pos2> = history.since(t_now - TRACK_S).map(|s| tf.screen(s.eta.x, s.eta.y)).collect();
    let step = (recent.len() / 600).max(1);
    // A point within half a pixel of the last one drawn adds triangles and nothing to see: a
    // vessel that holds her position draws a few points, not 600 (software WebGL pays per
    // triangle). The newest point is always drawn: the track ends at the hull.
    let min_step = 0.5 / painter.ctx().pixels_per_point();
    let mut track: Vec<Pos2> = Vec::with_capacity(recent.len().min(600) + 1);
    for &p in recent.iter().step_by(step) {
        if track.last().is_none_or(|q: &Pos2| q.distance(p) >= min_step) {
            track.push(p);
        }
    }
    if let Some(&newest) = recent.last()
        && track.last() != Some(&newest)
    {
        track.push(newest);
    }
    if track.len() >= 2 {
        painter.add(Shape::line(track, Stroke::new(1.2, TRACK.gamma_multiply(0.8))));
    }
}

/// The set-point η* = (x, y, ψ): a ring with a tick along ψ*.
pub fn setpoint(painter: &Painter, tf: &Transform, sp: &Vector3<f64>) {
    let at = tf.screen(sp.x, sp.y);
    painter.circle_stroke(at, 7.0, Stroke::new(2.0, SETPOINT));
    painter.line_segment([at, at + bearing(sp.z) * 16.0], Stroke::new(2.0, SETPOINT));
    let v = &painter.ctx().global_style().visuals;
    let label = super::contrast::readable(SETPOINT, &[v.extreme_bg_color, v.panel_fill]);
    painter.text(at + vec2(9.0, 9.0), Align2::LEFT_TOP, "η*", FontId::proportional(12.0), label);
}

/// A point of the body frame (x forward, y starboard) \[m\] on the screen, for the ship at η.
fn body_to_screen(tf: &Transform, eta: &Vector3<f64>, xb: f64, yb: f64) -> Pos2 {
    let (c, s) = (eta.z.cos(), eta.z.sin());
    tf.screen(eta.x + xb * c - yb * s, eta.y + xb * s + yb * c)
}

/// The hull to scale at η: stern corners, shoulders, bow, and the bridge forward as on a supply
/// vessel, so that the heading reads at a glance.
pub fn hull(painter: &Painter, tf: &Transform, eta: &Vector3<f64>) {
    let (l, b) = (HULL_LENGTH_M / 2.0, HULL_BEAM_M / 2.0);
    let to_map = |(xb, yb): (f64, f64)| body_to_screen(tf, eta, xb, yb);
    let body = [(-l, -b), (l - 16.0, -b), (l, 0.0), (l - 16.0, b), (-l, b)];
    painter.add(Shape::convex_polygon(body.map(to_map).to_vec(), HULL_FILL, Stroke::new(1.5, HULL_EDGE)));
    let bridge = [(l - 30.0, -b * 0.7), (l - 20.0, -b * 0.7), (l - 20.0, b * 0.7), (l - 30.0, b * 0.7)];
    painter.add(Shape::convex_polygon(bridge.map(to_map).to_vec(), HULL_EDGE, Stroke::NONE));
}

/// The thrusters at their positions: an arrow for each one's force along its direction (full
/// length at its maximum), coloured by the percent of its maximum, red when saturated.
/// A failed thruster is a red cross.
pub fn thrusters(
    painter: &Painter,
    tf: &Transform,
    eta: &Vector3<f64>,
    th: &Thrusters,
    last: &Sample,
    failed: &[bool; N_THRUSTERS],
) {
    for (i, &off) in failed.iter().enumerate() {
        let at = body_to_screen(tf, eta, th.x_m[i], th.y_m[i]);
        if off {
            let stroke = Stroke::new(2.5, super::thrust_colours::SATURATED);
            painter.line_segment([at - vec2(5.0, 5.0), at + vec2(5.0, 5.0)], stroke);
            painter.line_segment([at - vec2(5.0, -5.0), at + vec2(5.0, -5.0)], stroke);
            continue;
        }
        let fraction = last.u[i] / th.max_n[i];
        let colour = load_colour(fraction.abs(), th.saturated(&last.u, i));
        let force =
            bearing(eta.z + th.direction_rad[i]) * (fraction.clamp(-1.5, 1.5) * THRUSTER_ARROW_PX) as f32;
        painter.circle_filled(at, 3.5, colour);
        painter.arrow(at, force, Stroke::new(2.0, colour));
    }
}

/// Where a click on the map lands on a thruster: the nearest one within [`THRUSTER_HIT_PX`].
pub fn thruster_at(tf: &Transform, eta: &Vector3<f64>, th: &Thrusters, p: Pos2) -> Option<usize> {
    (0..N_THRUSTERS)
        .map(|i| (i, thruster_centre(tf, eta, th, i).distance(p)))
        .filter(|(_, d)| *d <= THRUSTER_HIT_PX)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// Thruster `i` on the screen, for the ship at η.
pub fn thruster_centre(tf: &Transform, eta: &Vector3<f64>, th: &Thrusters, i: usize) -> Pos2 {
    body_to_screen(tf, eta, th.x_m[i], th.y_m[i])
}

/// How near a thruster a click on the map fails or restores it \[px\] (a finger's width).
pub const THRUSTER_HIT_PX: f32 = 12.0;

/// The thrust: τ_X along the hull and τ_Y across it (body frame), 30 % of the map's width `side`
/// for `THRUST_REF_N`; the yaw moment τ_N as an arc around the hull, clockwise (as ψ) when
/// positive.
pub fn thrust(painter: &Painter, tf: &Transform, eta: &Vector3<f64>, tau: &Vector3<f64>, side: f32) {
    let centre = tf.screen(eta.x, eta.y);
    let px_per_n = f64::from(side) * 0.3 / THRUST_REF_N;
    let surge = bearing(eta.z) * (tau.x * px_per_n) as f32;
    let sway = bearing(eta.z + std::f64::consts::FRAC_PI_2) * (tau.y * px_per_n) as f32;
    painter.arrow(centre, surge, Stroke::new(3.0, SURGE));
    painter.arrow(centre, sway, Stroke::new(3.0, SWAY));
    let sweep = (tau.z / MOMENT_REF_NM * std::f64::consts::FRAC_PI_2).clamp(-4.7, 4.7);
    if sweep.abs() <= 0.02 {
        return;
    }
    let radius = (HULL_LENGTH_M as f32 * 0.62 * tf.px_per_m).max(18.0);
    let n = 24;
    let arc: Vec<Pos2> =
        (0..=n).map(|i| centre + bearing(eta.z + sweep * f64::from(i) / f64::from(n)) * radius).collect();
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

/// The scale bar and the arrows' scale.
pub fn scale(painter: &Painter, tf: &Transform, visuals: &Visuals, side: f32) {
    let font = FontId::proportional(10.0);
    let bar_m = nice_ceil(tf.frame.half / 3.0) / 2.0;
    let bar_px = bar_m as f32 * tf.px_per_m;
    let origin = tf.rect.left_top() + vec2(10.0, 22.0);
    painter.line_segment([origin, origin + vec2(bar_px, 0.0)], Stroke::new(2.0, visuals.text_color()));
    painter.text(
        origin + vec2(0.0, -4.0),
        Align2::LEFT_BOTTOM,
        format!("{bar_m:.0} m"),
        font.clone(),
        visuals.text_color(),
    );
    // Above the row of the east grid labels along the bottom edge ("y 50" sat under it).
    painter.text(
        tf.rect.right_bottom() + vec2(-8.0, -20.0),
        Align2::RIGHT_BOTTOM,
        format!("arrows: {:.0} MN = {:.0} px", THRUST_REF_N / 1e6, f64::from(side) * 0.3),
        font,
        visuals.weak_text_color(),
    );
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
