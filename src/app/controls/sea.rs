//! The sea state: wave frequency ω, amplitudes A, noise, and what a change of ω does (57), (59).

use std::f64::consts::TAU;

use egui::{RichText, Ui};

use super::{EditGate, frequency_slider, keyed_bool, keyed_number, keyed_triplet, radio_pair, row, slider};
use crate::app::layout_report::{record, xywh};
use crate::sim::events::EventKind;
use crate::sim::scenario::SeaSpectrum;
use crate::sim::{Edit, Key, Simulation};

pub(super) fn sea_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate) {
    let irregular = sim.config().wave.spectrum == SeaSpectrum::Jonswap;
    let what = if irregular {
        "An irregular JONSWAP sea η_w = A·s(t), s a sum of sinusoids around the peak ω, added to the \
         measured position."
    } else {
        "The wave η_w = A sin(ωt) (57) added to the measured position."
    };
    ui.label(RichText::new(what).weak().small());
    egui::Grid::new("sea_grid").num_columns(2).spacing([8.0, 6.0]).show(ui, |ui| {
        spectrum_row(ui, sim, edits, irregular);
        if irregular {
            jonswap_rows(ui, sim, edits);
        }
        omega_row(ui, sim, edits, irregular);
        amplitude_and_noise_rows(ui, sim, edits);
        phase_row(ui, sim, edits);
    });
    sea_switch_note_ui(ui, sim);
}

/// After a switch of the sea type during a run, for [`SWITCH_NOTE_PERIODS`] wave periods: why the
/// thrust jumps (the new sea enters the measurement at once, a step the loop answers).
fn sea_switch_note_ui(ui: &mut Ui, sim: &Simulation) {
    let t = sim.time();
    let period_s = TAU / sim.config().omega_at(t);
    let switched = sim
        .events()
        .filter(|e| matches!(&e.kind, EventKind::Edited(Edit::WaveSpectrum(_))))
        .map(|e| e.t)
        .filter(|&at| at > 0.0 && t - at < SWITCH_NOTE_PERIODS * period_s)
        .last();
    if let Some(at) = switched {
        ui.label(
            RichText::new(format!(
                "The sea type changed at t = {at:.0} s: the new wave enters the measurement at once, so τ \
                 jumps (up to millions of N) for a few periods. A transient of the step, not a failure of the \
                 corrector."
            ))
            .small()
            .color(super::error_red(ui.visuals())),
        );
    }
}

/// How long the note after a sea-type switch stays \[wave periods\].
const SWITCH_NOTE_PERIODS: f64 = 6.0;

fn spectrum_row(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate, irregular: bool) {
    let tip = "Regular: the paper's single sinusoid (57). JONSWAP: a real, irregular sea whose \
               energy spreads around the peak ω (the spectrum of the North Sea measurements), \
               made of many sinusoids with random phases. A notch at ω̂ removes one frequency, \
               not a band: watch how much wave thrust is left.";
    row(ui, edits, Key::WaveSpectrum, "Sea", tip, |ui, edits| {
        keyed_bool(
            sim,
            edits,
            Key::WaveSpectrum,
            irregular,
            |b| radio_pair(ui, b, ("JONSWAP", "JONSWAP sea"), ("regular (paper)", "regular sea"), tip),
            |b| Edit::WaveSpectrum(if b { SeaSpectrum::Jonswap } else { SeaSpectrum::Regular }),
        );
    });
}

/// The peak enhancement γ and the number of components of an irregular sea.
fn jonswap_rows(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate) {
    let tip = "Peak enhancement γ of the JONSWAP spectrum: 1 is the broad Pierson–Moskowitz \
               sea, 3.3 the standard JONSWAP, up to 10 a narrow swell-like peak.";
    row(ui, edits, Key::WaveGamma, "Peak γ", tip, |ui, edits| {
        let gamma = sim.config().wave.gamma;
        keyed_number(
            ui,
            sim,
            edits,
            Key::WaveGamma,
            gamma,
            |ui, v| slider(ui, v, 1.0..=10.0, |s| s.max_decimals(2), "", "Peak enhancement γ", tip),
            Edit::WaveGamma,
        );
    });

    let tip = "Number of sinusoids that make up the irregular sea: one random frequency per \
               equal bin of the band [0.3, 3]·ω by default, random phases, from the run's seed. \
               Each costs one cosine per RK4 stage.";
    row(ui, edits, Key::WaveComponents, "Components", tip, |ui, edits| {
        let components = f64::from(sim.config().wave.components);
        keyed_number(
            ui,
            sim,
            edits,
            Key::WaveComponents,
            components,
            |ui, v| slider(ui, v, 1.0..=400.0, |s| s.integer().logarithmic(true), "", "Sea components", tip),
            // Out of range or fractional values are refused by the core with the rule.
            |v| Edit::WaveComponents(if v.is_finite() && v >= 0.0 { v.round() as u32 } else { 0 }),
        );
    });
}

/// The wave (or peak) frequency, its period and the next scheduled change.
fn omega_row(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate, irregular: bool) {
    let tip = "Wave frequency ω of the sinusoidal sea disturbance (57); in a JONSWAP sea, its \
               peak frequency ω_p. The dynamical corrector must be tuned to it; the estimator \
               (37)–(51) tracks it online as ω̂. Editing replaces the frequency schedule: from \
               now on the sea has this single ω.";
    let label = if irregular { "Peak ω_p" } else { "Frequency ω" };
    row(ui, edits, Key::WaveOmega, label, tip, |ui, edits| {
        let current = sim.config().omega_at(sim.time());
        let w = keyed_number(
            ui,
            sim,
            edits,
            Key::WaveOmega,
            current,
            |ui, v| {
                let r = frequency_slider(ui, v, "Wave frequency ω", tip);
                // The rail only: the response also spans the number box beside it.
                let rail = egui::Rect::from_min_size(
                    r.rect.min,
                    egui::vec2(ui.spacing().slider_width.min(r.rect.width()), r.rect.height()),
                );
                record(ui.ctx(), |rep| rep.omega_slider = xywh(rail));
                r
            },
            Edit::WaveOmega,
        );
        let period = if w > 0.0 { format!("period 2π/ω = {:.1} s", TAU / w) } else { "—".into() };
        ui.label(RichText::new(period).small());
        if let Some((t, w)) = sim.config().wave.schedule.next_after(sim.time()) {
            ui.label(RichText::new(format!("scheduled: ω → {w} rad/s at t = {t} s")).small().weak());
        }
    });
}

fn amplitude_and_noise_rows(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate) {
    let tip = "Wave amplitudes A of (57) in the measurement: x and y [m], heading ψ [deg]. The \
               presets use the force-equivalent amplitudes A_i = F_i/(ω0² M_ii) of forces \
               3·10⁶ N, 3·10⁶ N, 2·10⁷ N·m.";
    row(ui, edits, Key::WaveAmplitude, "Amplitude A", tip, |ui, edits| {
        let amplitude = sim.config().wave.amplitude;
        keyed_triplet(
            ui,
            sim,
            edits,
            Key::WaveAmplitude,
            amplitude,
            [
                ("Wave amplitude x", " m", 0.02),
                ("Wave amplitude y", " m", 0.02),
                ("Wave amplitude ψ", "°", 0.01),
            ],
            tip,
            1.0,
            Edit::WaveAmplitude,
        );
    });

    let tip = "Measurement noise (59): uniform in ±noise·A_i on each axis, held for 0.1 s. The \
               paper's second experiment uses 20 %. Noise makes ω̂ jitter; the band-pass \
               prefilter of the estimator helps.";
    row(ui, edits, Key::WaveNoise, "Noise", tip, |ui, edits| {
        let noise = sim.config().wave.noise * 100.0;
        keyed_number(
            ui,
            sim,
            edits,
            Key::WaveNoise,
            noise,
            |ui, v| slider(ui, v, 0.0..=50.0, |s| s.max_decimals(1), " % of A", "Noise", tip),
            |v| Edit::WaveNoise(v / 100.0),
        );
    });
}

fn phase_row(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate) {
    let tip = "What happens to the sinusoid when ω changes: continuous phase (a smooth sea), or \
               the paper's jump to A sin(ω_new t), which kicks the estimator.";
    row(ui, edits, Key::WavePhaseContinuous, "On a change of ω", tip, |ui, edits| {
        let continuous = sim.config().wave.phase_continuous;
        keyed_bool(
            sim,
            edits,
            Key::WavePhaseContinuous,
            continuous,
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
    });
}
