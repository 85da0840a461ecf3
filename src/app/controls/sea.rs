//! The sea state: wave frequency ω, amplitudes A, noise, and what a change of ω does (57), (59).

use std::f64::consts::TAU;

use egui::{RichText, Slider, SliderClamping, Ui};

use super::{Edits, frequency_slider, keyed_bool, keyed_number, keyed_triplet, radio_pair, term};
use crate::sim::{Edit, Key, Simulation};

pub(super) fn sea_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut Edits) {
    ui.label(RichText::new("The wave η_w = A sin(ωt) (57) added to the measured position.").weak().small());
    egui::Grid::new("sea_grid").num_columns(2).spacing([8.0, 6.0]).show(ui, |ui| {
        let tip = "Wave frequency ω of the sinusoidal sea disturbance (57). The dynamical corrector \
                   must be tuned to it; the estimator (37)–(51) tracks it online as ω^. Editing \
                   replaces the frequency schedule: from now on the sea has this single ω.";
        term(ui, "Frequency ω", tip);
        ui.vertical(|ui| {
            let w = keyed_number(
                ui,
                sim,
                edits,
                Key::WaveOmega,
                sim.config().omega_at(sim.time()),
                |ui, v| frequency_slider(ui, v, "Wave frequency ω", tip),
                Edit::WaveOmega,
            );
            let period = if w > 0.0 { format!("period 2π/ω = {:.1} s", TAU / w) } else { "—".into() };
            ui.label(RichText::new(period).small());
            if let Some((t, w)) = sim.config().wave.schedule.next_after(sim.time()) {
                ui.label(RichText::new(format!("scheduled: ω → {w} rad/s at t = {t} s")).small().weak());
            }
            edits.error_ui(ui, Key::WaveOmega);
        });
        ui.end_row();

        let tip = "Wave amplitudes A of (57) in the measurement: x and y [m], heading ψ [deg]. The \
                   presets use the force-equivalent amplitudes A_i = F_i/(ω0² M_ii) of forces \
                   3·10⁶ N, 3·10⁶ N, 2·10⁷ N·m.";
        term(ui, "Amplitude A", tip);
        ui.vertical(|ui| {
            keyed_triplet(
                ui,
                sim,
                edits,
                Key::WaveAmplitude,
                sim.config().wave.amplitude,
                [
                    ("Wave amplitude x", " m", 0.02),
                    ("Wave amplitude y", " m", 0.02),
                    ("Wave amplitude ψ", "°", 0.01),
                ],
                tip,
                1.0,
                Edit::WaveAmplitude,
            );
            edits.error_ui(ui, Key::WaveAmplitude);
        });
        ui.end_row();

        let tip = "Measurement noise (59): uniform in ±noise·A_i on each axis, held for 0.1 s. The \
                   paper's second experiment uses 20 %. Noise makes ω^ jitter; the band-pass \
                   prefilter of the estimator helps.";
        term(ui, "Noise", tip);
        ui.vertical(|ui| {
            keyed_number(
                ui,
                sim,
                edits,
                Key::WaveNoise,
                sim.config().wave.noise * 100.0,
                |ui, v| {
                    ui.add(
                        Slider::new(v, 0.0..=50.0)
                            .clamping(SliderClamping::Never)
                            .suffix(" % of A")
                            .max_decimals(1),
                    )
                    .on_hover_text(tip)
                    .accessible_name("Noise")
                },
                |v| Edit::WaveNoise(v / 100.0),
            );
            edits.error_ui(ui, Key::WaveNoise);
        });
        ui.end_row();

        let tip = "What happens to the sinusoid when ω changes: continuous phase (a smooth sea), or \
                   the paper's jump to A sin(ω_new t), which kicks the estimator.";
        term(ui, "On a change of ω", tip);
        ui.vertical(|ui| {
            keyed_bool(
                sim,
                edits,
                Key::WavePhaseContinuous,
                sim.config().wave.phase_continuous,
                |b| {
                    radio_pair(
                        ui,
                        b,
                        ("continuous phase", "continuous phase"),
                        ("phase jump (paper)", "phase jump (paper)"),
                        tip,
                    )
                },
                Edit::WavePhaseContinuous,
            );
            edits.error_ui(ui, Key::WavePhaseContinuous);
        });
        ui.end_row();
    });
}
