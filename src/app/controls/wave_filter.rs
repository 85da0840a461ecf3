//! The wave filter of Fossen & Strand (1999), the corrector's `Wave filter` mode: the integral
//! gain Ki of its PID, and the wave and bias models of its observer (λ, T_b, K3). Their bounds are
//! the core's ([`bounds`]), shown in the hover texts and on the λ slider's track.

use egui::{RichText, Ui};

use super::{EditGate, keyed_number, keyed_triplet, number, row, slider};
use crate::sim::scenario::validate::bounds::{BIAS_TIME_S, K3_MAX, KI_MAX, WAVE_LAMBDA};
use crate::sim::{Edit, Key, Simulation};

pub(super) fn wave_filter_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate) {
    ui.label(
        RichText::new(
            "Used in the Wave filter mode: the observer keeps a wave model ξ and a bias b̂, and PID acts \
             on the low-frequency estimate (Fossen & Strand 1999).",
        )
        .weak()
        .small(),
    );
    let observer = sim.config().observer.clone();
    let ki = sim.config().controller.ki;
    egui::Grid::new("wave_filter_grid").num_columns(2).spacing([8.0, 6.0]).show(ui, |ui| {
        let tip = format!(
            "Integral gains diag Ki of the PID on the estimate: τ = −Kd ν̂ − Rᵀ Kp (η̂ − η*) − Rᵀ b̂ − Ki z, \
             with z' = Rᵀ (y − η*) the integral of the measured position error [N/(m·s) in surge and \
             sway, N·m/(rad·s) in yaw], each in [0, {KI_MAX:e}]. 0 = PD on the estimate: under a \
             constant load the leaky bias b̂ then leaves a steady offset."
        );
        row(ui, edits, Key::ControllerKi, "Integral Ki", &tip, |ui, edits| {
            let fields = [
                ("Ki surge", " N/(m·s)", 10.0),
                ("Ki sway", " N/(m·s)", 10.0),
                ("Ki yaw", " N·m/(rad·s)", 1000.0),
            ];
            keyed_triplet(ui, sim, edits, Key::ControllerKi, ki, fields, &tip, 1.0, Edit::ControllerKi);
        });
        let (lo, hi) = WAVE_LAMBDA;
        let tip = format!(
            "Relative damping λ of the wave model ξ' = A_w ξ + K_ξ ỹ_w, A_w = [[0, I], [−ω_o² I, \
             −2λω_o I]], in [{lo}, {hi}]: a small λ is a sharp resonance at ω_o, the wave filter's \
             frequency (ω̂ through the re-tuning); a larger one filters a wider band around it."
        );
        row(ui, edits, Key::ObserverLambda, "Wave damping λ", &tip, |ui, edits| {
            let draw = |ui: &mut Ui, v: &mut f64| {
                slider(ui, v, lo..=hi, |s| s.max_decimals(3).step_by(0.01), "", "Wave filter damping λ", &tip)
            };
            keyed_number(ui, sim, edits, Key::ObserverLambda, observer.lambda, draw, Edit::ObserverLambda);
        });
        let (lo, hi) = BIAS_TIME_S;
        let tip = format!(
            "Time constant T_b of the bias model b̂' = −b̂ / T_b + K3 ỹ_w [s], in [{lo}, {hi:e}]: a \
             leaky integrator of the slowly varying load. A longer T_b holds a constant load more \
             exactly; the rest of it is what Ki removes."
        );
        row(ui, edits, Key::ObserverBiasTime, "Bias time T_b", &tip, |ui, edits| {
            let draw =
                |ui: &mut Ui, v: &mut f64| number(ui, v, 10.0, " s", "Wave filter bias time T_b", &tip);
            let current = observer.bias_time_s;
            keyed_number(ui, sim, edits, Key::ObserverBiasTime, current, draw, Edit::ObserverBiasTime);
        });
        let tip = format!(
            "Bias gains diag K3 of b̂' = −b̂ / T_b + K3 ỹ_w, ỹ_w the measurement less the estimate and \
             its wave part [N/(m·s) in surge and sway, N·m/(rad·s) in yaw], each in [0, {K3_MAX:e}]; \
             0 = no bias estimation. By default 0.1·K1 (Fossen's MSS toolbox)."
        );
        row(ui, edits, Key::ObserverK3, "Bias gain K3", &tip, |ui, edits| {
            let fields = [
                ("K3 surge", " N/(m·s)", 1e-4),
                ("K3 sway", " N/(m·s)", 1e-4),
                ("K3 yaw", " N·m/(rad·s)", 1e-5),
            ];
            keyed_triplet(ui, sim, edits, Key::ObserverK3, observer.k3, fields, &tip, 1.0, Edit::ObserverK3);
        });
    });
}
