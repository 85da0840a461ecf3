//! The constant load d0 of (1): what the astatic and dynamical correctors must reject.

use egui::{RichText, Ui};

use super::{EditGate, keyed, keyed_triplet, lockable, term};
use crate::sim::{Edit, Key, Simulation};

pub(super) fn load_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate) {
    ui.label(
        RichText::new("A slowly varying load d (1): current, wind. The astatic and dynamical correctors remove its offset.")
            .weak()
            .small(),
    );
    let tip = "Constant load d0 of (1) on the hull, in the body frame: surge X, sway Y [kN] and yaw \
               moment N [kN·m]. With the corrector off it leaves a steady position error.";
    let lock = edits.lock(Key::LoadD0);
    lockable(ui, lock, Key::LoadD0, |ui| {
        ui.horizontal(|ui| term(ui, "d0", tip));
        keyed(ui, Key::LoadD0, "d0");
        keyed_triplet(
            ui,
            sim,
            edits,
            Key::LoadD0,
            sim.config().load.d0,
            [("Load X", " kN", 5.0), ("Load Y", " kN", 5.0), ("Load N", " kN·m", 50.0)],
            tip,
            1000.0,
            Edit::LoadD0,
        );
    });
    edits.error_ui(ui, Key::LoadD0);
}
