//! The control panel: sea state, load, corrector, set-point, estimator and scenario.
//!
//! Every widget only *emits* a change to the core — [`Simulation::set`] with the dotted keys of
//! [`crate::sim::scenario`], or [`Simulation::set_mode`], [`Simulation::set_setpoint`],
//! [`Simulation::reset_estimator`] — and every change takes effect at the next step, while running.
//! Nothing here computes physics.
//!
//! The value a widget shows is read from the current configuration each frame, so that changes from
//! elsewhere (a preset, the browser API, a shortcut) show up at once. The exception is an edit that
//! the core refused ([`Edits`]): the widget keeps the user's value, the core's message is shown under
//! it in red, and the simulation keeps its last valid setting. A refused edit is tried again after
//! every accepted change, so that fixing the *other* side of a rule (lowering ω̄ after a too long
//! delay h, say) lets it through.

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use egui::{Color32, DragValue, Response, RichText, Slider, SliderClamping, Ui};

use crate::session::Session;
use crate::sim::scenario::ModeSetting;
use crate::sim::{ConfigError, CorrectorMode, Simulation};

/// How a refused edit is applied again.
type Retry = Box<dyn Fn(&mut Simulation) -> Result<(), ConfigError>>;

/// An edit the core refused: what the user typed, and why it was refused.
struct Pending {
    shown: Vec<f64>,
    error: String,
    retry: Retry,
}

/// Edits the core refused, by control (its dotted configuration key).
#[derive(Default)]
pub struct Edits {
    pending: BTreeMap<&'static str, Pending>,
}

impl std::fmt::Debug for Edits {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_map().entries(self.pending.iter().map(|(k, p)| (k, &p.error))).finish()
    }
}

impl Edits {
    /// Forgets every refused edit (after a preset or a reset to defaults).
    pub fn clear(&mut self) {
        self.pending.clear();
    }

    /// The core's message for a control's refused edit.
    pub fn error(&self, key: &str) -> Option<&str> {
        self.pending.get(key).map(|p| p.error.as_str())
    }

    /// Number of refused edits.
    pub fn len(&self) -> usize {
        self.pending.len()
    }

    /// No refused edit.
    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    /// The values a control shows: the refused edit if there is one, else the current ones.
    fn shown<const N: usize>(&self, key: &str, current: [f64; N]) -> [f64; N] {
        self.pending.get(key).and_then(|p| p.shown.as_slice().try_into().ok()).unwrap_or(current)
    }

    /// Applies a change; records it as refused on error, and retries the other refused edits on
    /// success.
    fn apply(&mut self, sim: &mut Simulation, key: &'static str, shown: Vec<f64>, retry: Retry) {
        match retry(sim) {
            Ok(()) => {
                self.pending.remove(key);
                self.retry_pending(sim);
            }
            Err(e) => {
                log::info!("refused {key}: {e}");
                self.pending.insert(key, Pending { shown, error: e.to_string(), retry });
            }
        }
    }

    /// Moves the set-point (x, y \[m\], ψ \[deg\]) as the set-point fields would (the vessel map's
    /// click).
    pub fn set_setpoint(&mut self, sim: &mut Simulation, x_m: f64, y_m: f64, psi_deg: f64) {
        let v = [x_m, y_m, psi_deg];
        self.apply(sim, SETPOINT_KEY, v.to_vec(), Box::new(move |s| s.set_setpoint(v[0], v[1], v[2])));
    }

    fn retry_pending(&mut self, sim: &mut Simulation) {
        // One accepted edit can unblock another, so go round until nothing more gets through.
        loop {
            let accepted: Vec<&'static str> =
                self.pending.iter().filter(|(_, p)| (p.retry)(sim).is_ok()).map(|(k, _)| *k).collect();
            // `retry` already applied the accepted ones; forget them.
            if accepted.is_empty() {
                return;
            }
            for k in accepted {
                self.pending.remove(k);
            }
        }
    }

    /// Shows the refused edit's message (red) with a button to go back to the current value.
    fn error_ui(&mut self, ui: &mut Ui, key: &'static str) {
        if let Some(err) = self.error(key) {
            let err = err.to_string();
            // Wrap to a fixed width: inside a grid the cell would otherwise grow the whole panel.
            ui.scope(|ui| {
                ui.set_max_width(ERROR_WIDTH);
                ui.add(egui::Label::new(RichText::new(err).color(ERROR_RED).small()).wrap());
                if ui
                    .small_button("revert")
                    .on_hover_text("Forget this edit and show the value in use again.")
                    .accessible_name(format!("revert {key}"))
                    .clicked()
                {
                    self.pending.remove(key);
                }
            });
        }
    }
}

/// Width at which the core's messages wrap under a control \[points\].
const ERROR_WIDTH: f32 = 190.0;

/// The key under which a refused set-point edit is kept.
const SETPOINT_KEY: &str = "setpoints";

/// The colour of error messages.
pub const ERROR_RED: Color32 = Color32::from_rgb(0xe0, 0x40, 0x40);

/// The mode selector's choices: the four modes of the core and the paper's switch schedule.
const MODE_CHOICES: [(ModeSetting, &str, &str); 5] = [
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
        "Dynamical corrector (7)–(8), re-tuned from the online estimate ω^ (37)–(51) by (27)–(33): \
         rejects the constant load and cancels the wave-frequency thrust at ω^.",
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
];

/// The accessible names (and labels) of the mode selector's choices.
pub fn mode_label(mode: ModeSetting) -> &'static str {
    MODE_CHOICES.iter().find(|c| c.0 == mode).map_or("?", |c| c.1)
}

/// The wave frequency active at time t: the last schedule row that has started.
fn active_omega(sim: &Simulation) -> f64 {
    let t = sim.time();
    let rows = &sim.config().wave.schedule;
    rows.iter().take_while(|r| r[0] <= t).last().or(rows.first()).map_or(0.0, |r| r[1])
}

/// The set-point row active at time t as the configuration holds it (x, y \[m\], ψ \[deg\]): the
/// degrees exactly as typed, not through radians and back. Same rule as
/// [`crate::sim::simulation::setpoint_at`]: the last row that has started, else the first.
pub fn active_setpoint(sim: &Simulation) -> [f64; 3] {
    let t = sim.time();
    let rows = &sim.config().setpoints;
    rows.iter().take_while(|r| r[0] <= t).last().or(rows.first()).map_or([0.0; 3], |r| [r[1], r[2], r[3]])
}

/// A text for `set` of a list of numbers (`1,2,3`), with full precision.
fn list(values: &[f64]) -> String {
    values.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(",")
}

/// The control panel.
pub fn controls_ui(ui: &mut Ui, session: &mut Session, edits: &mut Edits) {
    let sim = session.sim_mut();
    egui::CollapsingHeader::new("Sea state").default_open(true).show(ui, |ui| sea_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Constant load").default_open(true).show(ui, |ui| load_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Corrector").default_open(true).show(ui, |ui| corrector_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Set-point").default_open(true).show(ui, |ui| setpoint_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Frequency estimator")
        .default_open(true)
        .show(ui, |ui| estimator_ui(ui, sim, edits));
    egui::CollapsingHeader::new("Scenario").default_open(false).show(ui, |ui| scenario_ui(ui, sim));
}

/// A number field that does not clamp (the core judges the value) and applies on Enter or when the
/// field loses focus, so that half-typed numbers are not sent.
fn number(ui: &mut Ui, value: &mut f64, speed: f64, suffix: &str, name: &str, tip: &str) -> Response {
    ui.add(DragValue::new(value).speed(speed).suffix(suffix).max_decimals(4).update_while_editing(false))
        .on_hover_text(tip)
        .accessible_name(name)
}

/// A frequency slider [rad/s] that lets typed values go outside its track.
fn frequency_slider(ui: &mut Ui, value: &mut f64, name: &str, tip: &str) -> Response {
    ui.add(
        Slider::new(value, 0.05..=1.5)
            .clamping(SliderClamping::Never)
            .suffix(" rad/s")
            .max_decimals(3)
            .step_by(0.005),
    )
    .on_hover_text(tip)
    .accessible_name(name)
}

/// A label that explains itself on hover.
fn term(ui: &mut Ui, text: &str, tip: &str) {
    ui.label(text).on_hover_text(tip);
}

/// A number control bound to one dotted key.
fn keyed_number(
    ui: &mut Ui,
    sim: &mut Simulation,
    edits: &mut Edits,
    key: &'static str,
    current: f64,
    draw: impl FnOnce(&mut Ui, &mut f64) -> Response,
    to_text: fn(f64) -> String,
) -> f64 {
    let [mut v] = edits.shown(key, [current]);
    if draw(ui, &mut v).changed() {
        let text = to_text(v);
        edits.apply(sim, key, vec![v], Box::new(move |s| s.set(key, &text)));
    }
    v
}

/// A yes/no control bound to one dotted key.
fn keyed_bool(
    sim: &mut Simulation,
    edits: &mut Edits,
    key: &'static str,
    current: bool,
    draw: impl FnOnce(&mut bool) -> bool,
) {
    let [shown] = edits.shown(key, [f64::from(u8::from(current))]);
    let mut b = shown != 0.0;
    if draw(&mut b) {
        let text = b.to_string();
        edits.apply(sim, key, vec![f64::from(u8::from(b))], Box::new(move |s| s.set(key, &text)));
    }
}

/// Three number fields (x, y, ψ or X, Y, N) bound to one dotted key; `scale` converts the shown
/// unit to the configuration's (1000 for kN).
#[allow(clippy::too_many_arguments)]
fn keyed_triplet(
    ui: &mut Ui,
    sim: &mut Simulation,
    edits: &mut Edits,
    key: &'static str,
    current: [f64; 3],
    fields: [(&str, &str, f64); 3],
    tip: &str,
    scale: f64,
) {
    let mut v = edits.shown(key, current.map(|x| x / scale));
    let mut changed = false;
    ui.horizontal(|ui| {
        for (i, (name, suffix, speed)) in fields.iter().enumerate() {
            changed |= number(ui, &mut v[i], *speed, suffix, name, tip).changed();
        }
    });
    if changed {
        let text = list(&v.map(|x| x * scale));
        edits.apply(sim, key, v.to_vec(), Box::new(move |s| s.set(key, &text)));
    }
}

fn sea_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut Edits) {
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
                "wave.omega",
                active_omega(sim),
                |ui, v| frequency_slider(ui, v, "Wave frequency ω", tip),
                |v| format!("{v:?}"),
            );
            let period = if w > 0.0 { format!("period 2π/ω = {:.1} s", TAU / w) } else { "—".into() };
            ui.label(RichText::new(period).small());
            let future: Vec<_> = sim.config().wave.schedule.iter().filter(|r| r[0] > sim.time()).collect();
            if let Some(r) = future.first() {
                ui.label(
                    RichText::new(format!("scheduled: ω → {} rad/s at t = {} s", r[1], r[0])).small().weak(),
                );
            }
            edits.error_ui(ui, "wave.omega");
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
                "wave.amplitude",
                sim.config().wave.amplitude,
                [
                    ("Wave amplitude x", " m", 0.02),
                    ("Wave amplitude y", " m", 0.02),
                    ("Wave amplitude ψ", "°", 0.01),
                ],
                tip,
                1.0,
            );
            edits.error_ui(ui, "wave.amplitude");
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
                "wave.noise",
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
                |v| format!("{:?}", v / 100.0),
            );
            edits.error_ui(ui, "wave.noise");
        });
        ui.end_row();

        let tip = "What happens to the sinusoid when ω changes: continuous phase (a smooth sea), or \
                   the paper's jump to A sin(ω_new t), which kicks the estimator.";
        term(ui, "On a change of ω", tip);
        ui.vertical(|ui| {
            keyed_bool(sim, edits, "wave.phase_continuous", sim.config().wave.phase_continuous, |b| {
                let mut changed = false;
                ui.horizontal(|ui| {
                    changed |= ui
                        .radio_value(b, true, "continuous phase")
                        .on_hover_text(tip)
                        .accessible_name("continuous phase")
                        .changed();
                    changed |= ui
                        .radio_value(b, false, "phase jump (paper)")
                        .on_hover_text(tip)
                        .accessible_name("phase jump (paper)")
                        .changed();
                });
                changed
            });
            edits.error_ui(ui, "wave.phase_continuous");
        });
        ui.end_row();
    });
}

fn load_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut Edits) {
    ui.label(
        RichText::new("A slowly varying load d (1): current, wind. The astatic and dynamical correctors remove its offset.")
            .weak()
            .small(),
    );
    let tip = "Constant load d0 of (1) on the hull, in the body frame: surge X, sway Y [kN] and yaw \
               moment N [kN·m]. With the corrector off it leaves a steady position error.";
    ui.horizontal(|ui| term(ui, "d0", tip));
    keyed_triplet(
        ui,
        sim,
        edits,
        "load.d0",
        sim.config().load.d0,
        [("Load X", " kN", 5.0), ("Load Y", " kN", 5.0), ("Load N", " kN·m", 50.0)],
        tip,
        1000.0,
    );
    edits.error_ui(ui, "load.d0");
}

fn corrector_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut Edits) {
    ui.label(RichText::new("τ = τ_dp + τ_f: the corrector F(s) (7)–(8) adds τ_f = F(s) ỹ.").weak().small());
    let current = sim.config().corrector.mode;
    let mut chosen = current;
    ui.horizontal_wrapped(|ui| {
        for (setting, label, tip) in MODE_CHOICES {
            ui.selectable_value(&mut chosen, setting, label).on_hover_text(tip).accessible_name(label);
        }
    });
    if chosen != current {
        // `set_mode` for the core's modes (the step logs the mode event); the paper's schedule is
        // only reachable through its configuration key.
        let retry: Retry = match chosen {
            ModeSetting::Switch => Box::new(|s| s.set("corrector.mode", "switch")),
            ModeSetting::Astatic => Box::new(|s| s.set_mode(CorrectorMode::Astatic)),
            ModeSetting::Dynamical => Box::new(|s| s.set_mode(CorrectorMode::Dynamical)),
            ModeSetting::Off => Box::new(|s| s.set_mode(CorrectorMode::Off)),
            ModeSetting::Fixed => Box::new(|s| s.set_mode(CorrectorMode::Fixed)),
        };
        edits.apply(sim, "corrector.mode", vec![], retry);
    }
    edits.error_ui(ui, "corrector.mode");
    let active = sim.mode();
    ui.label(RichText::new(format!("active now: {}", active.name())).small());

    egui::Grid::new("corrector_grid").num_columns(2).spacing([8.0, 6.0]).show(ui, |ui| {
        if current == ModeSetting::Switch {
            let tip = "Time of the paper's switch from the astatic to the dynamical corrector [s].";
            term(ui, "Switch at", tip);
            ui.vertical(|ui| {
                keyed_number(
                    ui,
                    sim,
                    edits,
                    "corrector.switch_time",
                    sim.config().corrector.switch_time,
                    |ui, v| number(ui, v, 1.0, " s", "Switch time", tip),
                    |v| format!("{v:?}"),
                );
                edits.error_ui(ui, "corrector.switch_time");
            });
            ui.end_row();
        }
        let tip = "Frequency of the fixed notch: the dynamical corrector is tuned once, by (27)–(33), \
                   to this ω instead of following ω^. Used in the 'Fixed notch' mode.";
        term(ui, "Notch ω_f", tip);
        ui.vertical(|ui| {
            ui.add_enabled_ui(current == ModeSetting::Fixed, |ui| {
                keyed_number(
                    ui,
                    sim,
                    edits,
                    "corrector.fixed_omega",
                    sim.config().corrector.fixed_omega,
                    |ui, v| frequency_slider(ui, v, "Fixed notch frequency", tip),
                    |v| format!("{v:?}"),
                );
            });
            edits.error_ui(ui, "corrector.fixed_omega");
        });
        ui.end_row();
    });
    if let Some(e) = &sim.stats().last_tuning_error {
        ui.label(
            RichText::new(format!("tuning failed, last good tuning kept: {e}")).color(ERROR_RED).small(),
        );
    }
}

fn setpoint_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut Edits) {
    ui.label(RichText::new("η* of the PD law (7). Click the vessel map to move x, y there.").weak().small());
    let current = active_setpoint(sim);
    let key = SETPOINT_KEY;
    let mut v = edits.shown(key, current);
    let tips = [
        "North position x* of the set-point [m] (NED: x points north).",
        "East position y* of the set-point [m] (NED: y points east).",
        "Heading ψ* of the set-point [deg], clockwise from north. The tuning linearises the loop at ψ* \
         (spec §6), so a new heading re-tunes the corrector.",
    ];
    let mut changed = false;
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
    if changed {
        edits.set_setpoint(sim, v[0], v[1], v[2]);
    }
    if let Some(r) = sim.config().setpoints.iter().find(|r| r[0] > sim.time()) {
        ui.label(
            RichText::new(format!(
                "scheduled: ({}, {}) m, {}° at t = {} s; editing replaces the schedule",
                r[1], r[2], r[3], r[0]
            ))
            .small()
            .weak(),
        );
    }
    edits.error_ui(ui, key);
}

fn estimator_ui(ui: &mut Ui, sim: &mut Simulation, edits: &mut Edits) {
    ui.label(
        RichText::new("Online ω^ from the delayed residual ỹ(t), ỹ(t−h), ỹ(t−2h) (37)–(51).").weak().small(),
    );
    let e = sim.config().estimator.clone();
    egui::Grid::new("estimator_grid").num_columns(2).spacing([8.0, 6.0]).show(ui, |ui| {
        // (label, key, value, drag speed, unit, accessible name, tooltip)
        let rows = [
            (
                "Gain K",
                "estimator.gain",
                e.gain,
                0.005,
                "",
                "Estimator gain K",
                "Gain K of the gradient law (44): larger converges faster but jitters more with noise.",
            ),
            (
                "Delay h",
                "estimator.h",
                e.h,
                0.05,
                " s",
                "Estimator delay h",
                "Delay h of (37) [s]: the estimator compares ỹ at t, t−h and t−2h. It must be a \
                 multiple of the step dt, and ω_hi·h < π so that arccos stays one-to-one on [ω_lo, ω_hi].",
            ),
            (
                "Lower bound ω_lo",
                "estimator.w_lo",
                e.w_lo,
                0.005,
                " rad/s",
                "Estimator lower bound",
                "Lower bound ω_lo of the projection of ω^ [rad/s] (51).",
            ),
            (
                "Upper bound ω_hi",
                "estimator.w_hi",
                e.w_hi,
                0.005,
                " rad/s",
                "Estimator upper bound",
                "Upper bound ω_hi of the projection of ω^ [rad/s] (51); ω_hi·h must stay below π.",
            ),
        ];
        for (label, key, value, speed, unit, name, tip) in rows {
            term(ui, label, tip);
            ui.vertical(|ui| {
                keyed_number(
                    ui,
                    sim,
                    edits,
                    key,
                    value,
                    |ui, v| number(ui, v, speed, unit, name, tip),
                    |v| format!("{v:?}"),
                );
                edits.error_ui(ui, key);
            });
            ui.end_row();
        }

        let tip = "The paper's raw gradient (44), whose speed grows with the square of the residual \
                   amplitude, or a power-normalised gradient that converges at the same rate for \
                   any amplitude.";
        term(ui, "Gradient", tip);
        ui.vertical(|ui| {
            keyed_bool(sim, edits, "estimator.normalized", e.normalized, |b| {
                let mut changed = false;
                ui.horizontal(|ui| {
                    changed |= ui
                        .radio_value(b, true, "normalised")
                        .on_hover_text(tip)
                        .accessible_name("normalised gradient")
                        .changed();
                    changed |= ui
                        .radio_value(b, false, "raw (44)")
                        .on_hover_text(tip)
                        .accessible_name("raw gradient")
                        .changed();
                });
                changed
            });
            edits.error_ui(ui, "estimator.normalized");
        });
        ui.end_row();

        let tip = "Band-pass the residual ỹ around ω^ before estimating: rejects the measurement noise \
                   and the slow position error, at the price of a little lag.";
        term(ui, "Prefilter", tip);
        ui.vertical(|ui| {
            keyed_bool(sim, edits, "estimator.prefilter", e.prefilter, |b| {
                ui.checkbox(b, "band-pass ỹ")
                    .on_hover_text(tip)
                    .accessible_name("Band-pass prefilter")
                    .changed()
            });
            edits.error_ui(ui, "estimator.prefilter");
        });
        ui.end_row();
    });
    ui.horizontal(|ui| {
        ui.label(format!("ω^ = {:.4} rad/s", sim.omega_hat()));
        if ui
            .button("Reset ω^")
            .on_hover_text("Restart the estimator at its initial value ω^(0), to watch it converge again.")
            .accessible_name("Reset estimate")
            .clicked()
        {
            sim.reset_estimator();
        }
    });
}

fn scenario_ui(ui: &mut Ui, sim: &mut Simulation) {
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
        .on_hover_text("Copies the whole configuration in use, for `dp-sim --scenario FILE`.")
        .clicked()
    {
        ui.ctx().copy_text(c.to_toml());
    }
}
