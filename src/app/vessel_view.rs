//! A top-down map of the vessel in the NED frame of the paper's (1)–(2): north (x) up, east (y)
//! right, heading ψ clockwise from north. The hull is drawn to scale (Northern Clipper, L = 76.2 m,
//! beam ≈ 18 m) at η = (x, y, ψ), with the set-point η*, the recent track, arrows for the surge and
//! sway thrust τ_X, τ_Y (body frame, turned onto the map by R(ψ)) and an arc for the yaw moment τ_N.
//! A click on the map moves the set-point's x, y there and keeps ψ*; a click on a thruster fails
//! it (off) or restores it, as its name in the Thrusters panel does. The six thrusters sit at
//! their positions with an arrow for each force, coloured by the percent of its maximum. The
//! painting is [`super::map_paint`], one function per layer.

use egui::{Rect, RichText, Sense, Ui, Vec2, vec2};

use super::map_paint::{self, MapFrame, SETPOINT, SURGE, SWAY, Transform, YAW};
pub use super::readouts_view::ReadoutsView;
use super::thrust_colours::load_colour;
use super::{Lab, View};
use crate::sim::simulation::setpoint_at;
use crate::sim::thrusters::ThrusterState;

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
            .on_hover_text("Click to move the set-point x*, y* here (ψ* is kept); click a thruster to fail or restore it.")
            .accessible_name("Vessel map");
        let rect = Rect::from_center_size(response.rect.center(), Vec2::splat(side));
        let tf = Transform::new(rect, frame);
        let visuals = ui.visuals();
        painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
        map_paint::grid(&painter, &tf, visuals);
        map_paint::track(&painter, &tf, sim.history(), sim.time());
        map_paint::setpoint(&painter, &tf, &sp);
        map_paint::hull(&painter, &tf, &eta);
        if let Some(last) = sim.last_sample() {
            let failed = sim.thruster_states().map(|s| s != ThrusterState::Working);
            map_paint::thrusters(&painter, &tf, &eta, &sim.model().thrusters, last, &failed);
            map_paint::thrust(&painter, &tf, &eta, &last.tau, side);
        }
        map_paint::scale(&painter, &tf, visuals, side);

        let th = &sim.model().thrusters;
        let centres: Vec<[f32; 2]> = (0..th.x_m.len())
            .map(|i| map_paint::thruster_centre(&tf, &eta, th, i))
            .map(|p| [p.x, p.y])
            .collect();
        super::layout_report::record(ui.ctx(), |r| {
            r.map = super::layout_report::xywh(rect);
            r.map_thrusters = centres;
        });
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
            && rect.contains(p)
        {
            if let Some(i) = map_paint::thruster_at(&tf, &eta, &lab.session.sim().model().thrusters, p) {
                // A lesson's lock on the failures holds here too; the click moves no set-point.
                if lab.edits.failures_lock().0 == super::controls::Lock::Free {
                    super::thrusters_view::toggle(lab.session.sim_mut(), i);
                }
                legend_ui(ui);
                return;
            }
            let [x, y] = tf.ned(p);
            let (x, y) = ((x * 10.0).round() / 10.0, (y * 10.0).round() / 10.0);
            let [_, _, psi_deg] = super::controls::active_setpoint(lab.session.sim());
            lab.edits.set_setpoint(lab.session.sim_mut(), x, y, psi_deg);
        }
        legend_ui(ui);
    }
}

/// The colours of the map's arrows and marks.
fn legend_ui(ui: &mut Ui) {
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
        let red = super::contrast::readable(super::thrust_colours::SATURATED, &[ui.visuals().panel_fill]);
        ui.label(RichText::new("red").color(red).small());
        ui.label(RichText::new("= saturated").small());
    })
    .response
    .on_hover_text("The six thrusters of the supply vessel: four tunnels push across the hull, two main propellers along it.");
}
