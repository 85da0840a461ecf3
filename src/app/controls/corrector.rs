//! The corrector: its mode (astatic (58), dynamical, off, fixed notch, or the paper's switch) and
//! the notch frequency.

use egui::{RichText, Ui};

use super::{EditGate, error_red, frequency_slider, keyed, keyed_number, lockable, number, row};
use crate::sim::scenario::ModeSetting;
use crate::sim::{Edit, Key, Simulation};

pub(super) fn corrector_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate) {
    ui.label(RichText::new("τ = τ_dp + τ_f: the corrector F(s) (7)–(8) adds τ_f = F(s) ỹ.").weak().small());
    let current = sim.config().corrector.mode;
    let mut chosen = current;
    let lock = edits.lock(Key::CorrectorMode);
    lockable(ui, lock, Key::CorrectorMode, |ui| {
        keyed(ui, Key::CorrectorMode, "Corrector");
        ui.horizontal_wrapped(|ui| {
            for (setting, label, tip) in MODE_CHOICES {
                ui.selectable_value(&mut chosen, setting, label).on_hover_text(tip).accessible_name(label);
            }
        });
    });
    if chosen != current {
        edits.apply(sim, vec![], Edit::CorrectorMode(chosen), false);
    }
    edits.error_ui(ui, Key::CorrectorMode);
    let active = sim.mode();
    ui.label(RichText::new(format!("active now: {}", active.name())).small());

    egui::Grid::new("corrector_grid").num_columns(2).spacing([8.0, 6.0]).show(ui, |ui| {
        // Always there, disabled outside its mode: rows that come and go move the panel under the
        // pointer.
        let tip = "Time of the paper's switch from the astatic to the dynamical corrector [s]. Used in the \
                   'Paper schedule' mode.";
        row(ui, edits, Key::SwitchTime, "Switch at", tip, |ui, edits| {
            ui.add_enabled_ui(current == ModeSetting::Switch, |ui| {
                let switch = sim.config().corrector.switch_time;
                let draw = |ui: &mut Ui, v: &mut f64| number(ui, v, 1.0, " s", "Switch time", tip);
                keyed_number(ui, sim, edits, Key::SwitchTime, switch, draw, Edit::SwitchTime);
            });
        });
        let tip = "Frequency of the fixed notch: the dynamical corrector is tuned once, by (27)–(33), \
                   to this ω instead of following ω̂. Used in the 'Fixed notch' mode.";
        row(ui, edits, Key::FixedOmega, "Notch ω_f", tip, |ui, edits| {
            ui.add_enabled_ui(current == ModeSetting::Fixed, |ui| {
                let fixed = sim.config().corrector.fixed_omega;
                let draw = |ui: &mut Ui, v: &mut f64| frequency_slider(ui, v, "Fixed notch frequency", tip);
                keyed_number(ui, sim, edits, Key::FixedOmega, fixed, draw, Edit::FixedOmega);
            });
        });
    });
    if let Some(e) = &sim.stats().last_tuning_error {
        ui.label(
            RichText::new(format!("tuning failed, last good tuning kept: {e}"))
                .color(error_red(ui.visuals()))
                .small(),
        );
    }
}

/// The mode selector's choices: the four modes of the core and the paper's switch schedule.
pub(super) const MODE_CHOICES: [(ModeSetting, &str, &str); 6] = [
    (
        ModeSetting::Switch,
        "Paper schedule",
        "Astatic corrector until the switch time, dynamical afterwards: the run of the paper's §5.",
    ),
    (
        ModeSetting::Astatic,
        "Astatic",
        "Astatic corrector (58): τ_f = K_Δ ỹ with K_Δ = F(0) (14). Rejects the constant load d0 \
         (no steady offset) but passes the wave: the thrusters follow the wave-frequency motion.",
    ),
    (
        ModeSetting::Dynamical,
        "Dynamical",
        "Dynamical corrector (7)–(8), re-tuned from the online estimate ω̂ (37)–(51) by (27)–(33): \
         rejects the constant load and cancels the wave-frequency thrust at ω̂.",
    ),
    (
        ModeSetting::Off,
        "Off",
        "No corrector (τ_f = 0): plain PD law (7) on the observer estimates. A constant load leaves a \
         steady position error.",
    ),
    (
        ModeSetting::Fixed,
        "Fixed notch",
        "The dynamical corrector tuned once to the fixed frequency below (a notch that does not \
         follow the sea): compare with the adaptive one after a change of ω.",
    ),
    (
        ModeSetting::WaveFilter,
        "Wave filter",
        "The industrial answer the paper started from (Fossen & Strand 1999): the observer keeps a \
         model of the wave (six states ξ) and a bias b^, and PID acts on the low-frequency estimate \
         only. No corrector: the wave is filtered out of the estimate instead of cancelled in τ.",
    ),
];

/// The accessible names (and labels) of the mode selector's choices.
pub fn mode_label(mode: ModeSetting) -> &'static str {
    MODE_CHOICES.iter().find(|c| c.0 == mode).map_or("?", |c| c.1)
}
