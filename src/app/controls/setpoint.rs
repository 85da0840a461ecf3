//! The set-point η* of the PD law (7).

use egui::{RichText, Ui};

use super::{EditGate, active_setpoint, keyed, lockable, number, term};
use crate::sim::{Key, Simulation};

pub(super) fn setpoint_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate) {
    ui.label(RichText::new("η* of the PD law (7). Click the vessel map to move x, y there.").weak().small());
    let current = active_setpoint(sim);
    let key = Key::Setpoint;
    let mut v = edits.shown(key, current);
    let tips = [
        "North position x* of the set-point [m] (NED: x points north).",
        "East position y* of the set-point [m] (NED: y points east).",
        "Heading ψ* of the set-point [deg], clockwise from north. The tuning linearises the loop at ψ* \
         (spec §6), so a new heading re-tunes the corrector.",
    ];
    let mut changed = false;
    lockable(ui, edits.lock(key), key, |ui| {
        keyed(ui, key, "Set-point");
        egui::Grid::new("setpoint_grid").num_columns(2).spacing([8.0, 6.0]).show(ui, |ui| {
            let fields = [
                ("x* (north)", "Set-point x", " m"),
                ("y* (east)", "Set-point y", " m"),
                ("ψ* (heading)", "Set-point ψ", "°"),
            ];
            for (i, (label, name, suffix)) in fields.into_iter().enumerate() {
                term(ui, label, tips[i]);
                changed |= number(ui, &mut v[i], 0.5, suffix, name, tips[i]).changed();
                ui.end_row();
            }
        });
    });
    if changed {
        edits.set_setpoint(sim, v[0], v[1], v[2]);
    }
    if let Some((t, [x, y, psi])) = sim.config().setpoints.next_after(sim.time()) {
        ui.label(
            RichText::new(format!(
                "scheduled: ({x}, {y}) m, {psi}° at t = {t} s; editing replaces the schedule"
            ))
            .small()
            .weak(),
        );
    }
    edits.error_ui(ui, key);
}
