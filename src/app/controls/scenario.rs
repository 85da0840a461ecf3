//! The scenario in use: name, step, seed, and its TOML.

use egui::{RichText, Ui};

use crate::sim::Simulation;

pub(super) fn scenario_ui(ui: &mut Ui, sim: &mut Simulation) {
    let c = sim.config();
    ui.label(format!("{} — step dt = {} s, noise seed {}", c.name, c.dt, c.seed));
    ui.label(
        RichText::new(
            "Northern Clipper supply vessel (L = 76.2 m), PD and observer gains of the paper's §5.",
        )
        .weak()
        .small(),
    );
    if ui
        .button("Copy scenario as TOML")
        .on_hover_text(
            "Copies the whole configuration in use, to save as a file that `dp-sim run --config FILE` runs.",
        )
        .clicked()
    {
        ui.ctx().copy_text(c.to_toml());
    }
}
