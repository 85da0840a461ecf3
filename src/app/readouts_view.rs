//! The readouts beside the map: position error, thrust, and the wave-frequency thrust amplitude
//! that the dynamical corrector is meant to remove.

use egui::{RichText, Ui};

use super::{Lab, View};
use crate::hints::Hint;
use crate::session::FIT_PERIODS;
use crate::sim::thrusters::ThrusterState;
use crate::sim::{Simulation, WaveThrust};

/// The readouts: errors, thrust, wave-frequency thrust.
#[derive(Debug, Default)]
pub struct ReadoutsView;

fn kilo(v: f64) -> String {
    // + 0.0: a thrust that rounds to zero reads 0, not −0 (what failed thrusters give is −0.0).
    format!("{:.0} k", (v / 1e3).round() + 0.0)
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
        all_failed_ui(ui, sim);
        let err = last.eta - last.eta_star;
        let dist = err.x.hypot(err.y);
        let heading_err = err.z.to_degrees();
        // The fit needs FIT_PERIODS whole wave periods since the start or the newest event (a mode
        // switch, a new set-point or sea, an edit): over a shorter stretch it would report that
        // transient as wave thrust.
        let fit_window_s = FIT_PERIODS * std::f64::consts::TAU / last.w_true;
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

            // What the vessel receives: with failed or saturated thrusters not the command.
            let achieved = sim.tau_achieved(last);
            ui.label("thrust τ now").on_hover_text(
                "The thrust the vessel receives at this step, T u from the working thrusters: X, Y [N], \
                 N [N·m]. It is the command τ = τ_dp + τ_f unless thrusters are failed or saturated.",
            );
            ui.label(format!("{}N", kilo(achieved.x)));
            ui.label(format!("{}N", kilo(achieved.y)));
            ui.label(format!("{}N·m", kilo(achieved.z)));
            ui.end_row();
            if (achieved - last.tau).norm() > 0.01 * last.tau.norm().max(1.0) {
                ui.label("τ commanded").on_hover_text(
                    "τ = τ_dp + τ_f, what the controller asks for: the thrusters do not give it all.",
                );
                ui.label(format!("{}N", kilo(last.tau.x)));
                ui.label(format!("{}N", kilo(last.tau.y)));
                ui.label(format!("{}N·m", kilo(last.tau.z)));
                ui.end_row();
            }

            wave_rows(ui, sim, fit_window_s);
        });
        egui::Grid::new("readouts_modes").num_columns(2).spacing([10.0, 3.0]).show(ui, |ui| {
            ui.label("distance to η*");
            ui.label(format!("{dist:.2} m"));
            ui.end_row();
            ui.label("corrector").on_hover_text("The corrector mode of the last step.");
            ui.label(last.mode.name());
            ui.end_row();
            ui.label("wave ω / ω̂ / tuned").on_hover_text(
                "The true wave frequency, the estimate ω̂ and the frequency the corrector is tuned to \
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
        // Chosen from the run's state (`hints`): it names what is wrong before what should happen.
        let hint = Hint::of(sim);
        let text = RichText::new(super::fonts::on_screen(&hint.text()).into_owned()).small();
        ui.label(if matches!(hint, Hint::Mode(_)) {
            text.weak()
        } else {
            text.color(super::controls::error_red(ui.visuals()))
        })
        .on_hover_text("What to look at now, from the state of the run.");
    }
}

/// The warning of a run with no thruster working (e.g. `thrusters.failed=1,2,3,4,5,6`): nothing
/// reaches the vessel whatever the controller commands (the readouts show the achieved τ, 0).
pub fn all_failed_ui(ui: &mut Ui, sim: &Simulation) {
    if sim.thruster_states().contains(&ThrusterState::Working) {
        return;
    }
    let stuck = sim.thruster_states().iter().any(|s| matches!(s, ThrusterState::Stuck(_)));
    let text = if stuck {
        "No thruster works: the stuck ones push at a fixed thrust and the controller has nothing to \
         steer with; the vessel drifts with the sea and the load."
    } else {
        "All six thrusters have failed: no thrust reaches the vessel (achieved τ = 0), whatever the \
         controller commands; it drifts with the sea and the load."
    };
    ui.label(
        RichText::new(super::fonts::on_screen(text).into_owned())
            .strong()
            .color(super::thrust_colours::saturated_text(ui.visuals())),
    )
    .on_hover_text("Restore a thruster: click its name in the Thrusters panel, or the thruster on the map.");
}

/// The wave part of τ (the fitted amplitude at the wave frequency) and the wave-band τ (its
/// standard deviation), over the last [`FIT_PERIODS`] wave periods.
fn wave_rows(ui: &mut Ui, sim: &crate::sim::Simulation, fit_window_s: f64) {
    let wave = sim.wave_thrust(FIT_PERIODS);
    ui.label("wave part of τ").on_hover_text(format!(
        "Amplitude of the thrust at the wave frequency, fitted over the last {FIT_PERIODS} wave \
         periods ({fit_window_s:.0} s) with no event inside them. The astatic corrector passes \
         the wave to the thrusters; the dynamical one, tuned to ω̂ ≈ ω, removes it (the \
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
         (JONSWAP) sea it is the honest measure, because a notch at ω̂ removes one \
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
}
