//! The frequency estimator (37)–(51): gain, delay, bounds, washout, gradient and pre-filter.

use egui::{RichText, Ui};

use super::{EditGate, keyed_bool, keyed_number, number, radio_pair, row};
use crate::sim::estimator::Sight;
use crate::sim::scenario::EstimatorConfig;
use crate::sim::{Edit, Key, Simulation};

pub(super) fn estimator_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate) {
    ui.label(
        RichText::new("Online ω̂ from the delayed residual ỹ(t), ỹ(t−h), ỹ(t−2h) (37)–(51).").weak().small(),
    );
    let e = sim.config().estimator.clone();
    egui::Grid::new("estimator_grid").num_columns(2).spacing([8.0, 6.0]).show(ui, |ui| {
        number_rows(ui, sim, edits, &e);
        switch_rows(ui, sim, edits, &e);
    });
    ui.horizontal(|ui| {
        ui.label(format!("ω̂ = {:.4} rad/s", sim.omega_hat()));
        if ui
            .button("Reset ω̂")
            .on_hover_text("Restart the estimator at its initial value ω̂(0), to watch it converge again.")
            .accessible_name("Reset estimate")
            .clicked()
        {
            sim.reset_estimator();
        }
    });
    sight_ui(ui, sim);
}

/// The gain, the delay and the bounds of ω̂.
fn number_rows(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate, e: &EstimatorConfig) {
    // (label, key, edit, value, drag speed, unit, accessible name, tooltip)
    let rows = [
        (
            "Gain K",
            Key::EstimatorGain,
            Edit::EstimatorGain as fn(f64) -> Edit,
            e.gain,
            0.005,
            "",
            "Estimator gain K",
            "Gain K of the gradient law (44): larger converges faster but jitters more with noise.",
        ),
        (
            "Delay h",
            Key::EstimatorH,
            Edit::EstimatorH as fn(f64) -> Edit,
            e.h,
            0.05,
            " s",
            "Estimator delay h",
            "Delay h of (37) [s]: the estimator compares ỹ at t, t−h and t−2h. It must be a \
             multiple of the step dt, and ω_hi·h < π so that arccos stays one-to-one on [ω_lo, ω_hi].",
        ),
        (
            "Lower bound ω_lo",
            Key::EstimatorWLo,
            Edit::EstimatorWLo as fn(f64) -> Edit,
            e.w_lo,
            0.005,
            " rad/s",
            "Estimator lower bound",
            "Lower bound ω_lo of the projection of ω̂ [rad/s] (51).",
        ),
        (
            "Upper bound ω_hi",
            Key::EstimatorWHi,
            Edit::EstimatorWHi as fn(f64) -> Edit,
            e.w_hi,
            0.005,
            " rad/s",
            "Estimator upper bound",
            "Upper bound ω_hi of the projection of ω̂ [rad/s] (51); ω_hi·h must stay below π.",
        ),
        (
            "Washout ω_w",
            Key::EstimatorWashout,
            Edit::EstimatorWashout as fn(f64) -> Edit,
            e.washout_rad_s,
            0.005,
            " rad/s",
            "Estimator washout",
            "Corner ω_w of a washout s/(s + ω_w) on ỹ before the delay lines [rad/s]; 0 = off, the \
             paper's estimator. A constant load leaves a constant part in ỹ that the regression \
             (37)–(48) reads as a slow wave, pulling ω̂ down; the washout removes it and keeps a \
             sinusoid a sinusoid. Above 0 it must be at most ω_lo, so the band [ω_lo, ω_hi] passes.",
        ),
    ];
    for (label, key, make, value, speed, unit, name, tip) in rows {
        row(ui, edits, key, label, tip, |ui, edits| {
            keyed_number(ui, sim, edits, key, value, |ui, v| number(ui, v, speed, unit, name, tip), make);
        });
    }
}

/// The gradient (raw or normalised) and the prefilter.
fn switch_rows(ui: &mut Ui, sim: &mut Simulation, edits: &mut EditGate, e: &EstimatorConfig) {
    let tip = "The paper's raw gradient (44), whose speed grows with the square of the residual \
               amplitude, or a power-normalised gradient that converges at the same rate for \
               any amplitude.";
    row(ui, edits, Key::EstimatorNormalized, "Gradient", tip, |ui, edits| {
        keyed_bool(
            sim,
            edits,
            Key::EstimatorNormalized,
            e.normalized,
            |b| radio_pair(ui, b, ("normalised", "normalised gradient"), ("raw (44)", "raw gradient"), tip),
            Edit::EstimatorNormalized,
        );
    });

    let tip = "Band-pass the residual ỹ around ω̂ before estimating: rejects the measurement noise \
               and the slow position error, at the price of a little lag.";
    row(ui, edits, Key::EstimatorPrefilter, "Prefilter", tip, |ui, edits| {
        keyed_bool(
            sim,
            edits,
            Key::EstimatorPrefilter,
            e.prefilter,
            |b| {
                ui.checkbox(b, "band-pass ỹ")
                    .on_hover_text(tip)
                    .accessible_name("Band-pass prefilter")
                    .changed()
            },
            Edit::EstimatorPrefilter,
        );
    });
}

/// One line on what the estimator can make of the present sea: followed, held at a bound, or
/// aliased (a sea above π/h looks slower to a regression that samples ỹ every h).
fn sight_ui(ui: &mut Ui, sim: &Simulation) {
    let omega = sim.config().omega_at(sim.time());
    // In a JONSWAP sea ω is the spectrum's peak, and ω̂ settles near the energy's centre instead.
    let (sea, followed) = if sim.config().irregular_sea().is_some() {
        ("The peak ω_p", "ω̂ settles near the centre of the sea's energy, a little above ω_p")
    } else {
        ("ω", "ω̂ can follow it")
    };
    let text = match sim.estimator().settings().sees(omega) {
        Sight::Followed { nyquist_rad_s } => {
            ui.label(
                RichText::new(format!(
                    "{sea} = {omega:.3} rad/s is in [ω_lo, ω_hi] and below π/h = {nyquist_rad_s:.3} rad/s: {followed}."
                ))
                .weak()
                .small(),
            )
            .on_hover_text(SIGHT_TIP);
            return;
        }
        Sight::BelowBound { bound_rad_s } => format!(
            "{sea} = {omega:.3} rad/s is below ω_lo: ω̂ stops at {bound_rad_s:.3} rad/s (51), where the \
             dynamical corrector is then tuned."
        ),
        Sight::AboveBound { bound_rad_s } => format!(
            "{sea} = {omega:.3} rad/s is above ω_hi: ω̂ stops at {bound_rad_s:.3} rad/s (51), where the \
             dynamical corrector is then tuned."
        ),
        Sight::Aliased { nyquist_rad_s, apparent_rad_s, settles_rad_s } => format!(
            "{sea} = {omega:.3} rad/s is above π/h = {nyquist_rad_s:.3} rad/s: sampled every h it looks like \
             {apparent_rad_s:.3} rad/s (aliasing); ω̂ goes to {settles_rad_s:.3} rad/s, where the dynamical \
             corrector is then tuned. A shorter delay h raises π/h."
        ),
    };
    ui.label(RichText::new(text).color(ui.visuals().warn_fg_color).small()).on_hover_text(SIGHT_TIP);
}

const SIGHT_TIP: &str = "The regression (37)–(48) sees the wave only through ỹ at t, t−h and t−2h, that is through \
                         cos(ωh): every ω above π/h has the cos(ωh) of a frequency below it, and the projection \
                         (51) keeps ω̂ inside [ω_lo, ω_hi]. A corrector tuned to a wrong ω̂ lets the wave \
                         through to the thrusters.";
