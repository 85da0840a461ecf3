//! The thruster panel: bars of |u_i| / max for the six thrusters, running counters of
//! wear and energy since the last reset or mode change, "this mode vs the last mode" per simulated
//! minute, and the ideal/limited toggle. A click on a thruster's name fails it (off) or restores
//! it, live: crossed out and red while failed, with the τ the others achieve against the command. The measures are the core's
//! ([`crate::sim::thrusters::ThrusterWindow`], the same code as the CLI summary); this file only
//! keeps the segments and draws them.

use egui::{RichText, Ui};

use super::controls::{Lock, keyed_number, lockable, row};
use super::thrust_colours::{load_colour, saturated_text};
use super::{Lab, View};
use crate::sim::scenario::validate::bounds::THRUSTER_TIME_CONSTANT_MAX_S;
use crate::sim::thrusters::{Allocation, FailureKind, ThrusterState};
use crate::sim::thrusters::{N_THRUSTERS, ThrusterModel, ThrusterWindow, Thrusters};
use crate::sim::{CorrectorMode, Edit, Key, Simulation};

/// Short names of u1…u6 in the default layout's order.
pub const NAMES: [&str; N_THRUSTERS] =
    ["u1 bow tunnel", "u2 bow tunnel", "u3 stern tunnel", "u4 stern tunnel", "u5 main stbd", "u6 main port"];

/// One stretch of constant corrector mode and thruster model, measured from `from_s` on.
#[derive(Debug, Clone)]
pub struct Segment {
    /// The corrector mode.
    pub mode: CorrectorMode,
    /// The thruster model.
    pub model: ThrusterModel,
    /// The measures since the segment began (an open-ended window).
    pub window: ThrusterWindow,
}

impl Segment {
    fn new(th: &Thrusters, mode: CorrectorMode, from_s: f64, dt_s: f64) -> Self {
        Self { mode, model: th.model, window: ThrusterWindow::new(th, from_s, f64::INFINITY, dt_s) }
    }

    /// Total thrust variation Σ_i Σ_k |Δu_i| \[N\] and energy Σ_i E_i \[kWh\] so far.
    pub fn totals(&self) -> (f64, f64) {
        let m = self.window.measures();
        (m.variation_n.iter().sum(), m.energy_kwh.iter().sum())
    }

    /// Total wear \[kN per simulated minute\] and energy \[kWh per simulated minute\]; `None` before
    /// two samples.
    pub fn per_minute(&self) -> Option<(f64, f64)> {
        let covered = self.window.covered_s();
        (self.window.samples() >= 2 && covered > 0.0).then(|| {
            let (wear_n, energy_kwh) = self.totals();
            (wear_n / 1e3 / covered * 60.0, energy_kwh / covered * 60.0)
        })
    }

    /// "astatic, ideal".
    pub fn label(&self) -> String {
        format!("{}, {}", self.mode.name(), self.model.name())
    }
}

/// Running counters since the last reset or mode change, and the segment before it; fed from the
/// history each frame.
#[derive(Debug, Clone, Default)]
pub struct Counters {
    /// The segment now running.
    pub current: Option<Segment>,
    /// The one before the last mode change.
    pub last: Option<Segment>,
    /// Samples with t below this are counted already \[s\].
    next_t: f64,
}

impl Counters {
    /// Forgets everything (the reset button); counting starts again from the next sample.
    pub fn reset(&mut self, sim: &Simulation) {
        self.current = None;
        self.last = None;
        self.next_t = sim.time();
    }

    /// Counts the samples logged since the last call. A restart (time going back) starts over; a
    /// change of corrector mode or thruster model closes the segment and starts a new one.
    pub fn update(&mut self, sim: &Simulation) {
        let dt = sim.config().dt;
        if sim.time() + 0.5 * dt < self.next_t {
            *self = Self::default();
        }
        let th = &sim.model().thrusters;
        for s in sim.history().since(self.next_t) {
            let same = self.current.as_ref().is_some_and(|c| c.mode == s.mode && c.model == th.model);
            if !same {
                let fresh = Segment::new(th, s.mode, s.t, dt);
                if let Some(old) = self.current.replace(fresh) {
                    self.last = Some(old);
                }
            }
            if let Some(c) = self.current.as_mut() {
                c.window.add(s);
            }
            self.next_t = s.t + 0.5 * dt;
        }
    }
}

/// The thruster panel.
#[derive(Debug, Default)]
pub struct ThrustersView {
    counters: Counters,
}

impl ThrustersView {
    /// The counters (tests).
    pub fn counters(&self) -> &Counters {
        &self.counters
    }
}

fn model_ui(ui: &mut Ui, lab: &mut Lab<'_>) {
    let current = lab.session.sim().config().thrusters.model;
    let mut chosen = current;
    let lock = lab.edits.lock(Key::ThrusterModel);
    lockable(ui, lock, Key::ThrusterModel, |ui| {
        ui.horizontal(|ui| {
            ui.label("Thrusters:");
            super::controls::keyed(ui, Key::ThrusterModel, "Thrusters");
            for (model, label, tip) in [
                (
                    ThrusterModel::Ideal,
                    "ideal",
                    "The paper: the vessel receives τ exactly; a thrust above its maximum is only counted \
                     as saturation (what a real thruster could not give).",
                ),
                (
                    ThrusterModel::Limited,
                    "limited",
                    "Each thrust is clipped at its maximum and the vessel and observer receive the \
                     achieved τ = T u. Clipping per thruster changes the direction of τ: the saturated \
                     thrusters' share is lost.",
                ),
            ] {
                ui.radio_value(&mut chosen, model, label)
                    .on_hover_text(tip)
                    .accessible_name(format!("thrusters {label}"));
            }
        });
    });
    if chosen != current {
        lab.edits.apply(lab.session.sim_mut(), vec![], Edit::ThrusterModel(chosen), false);
    }
    if chosen == ThrusterModel::Limited {
        egui::Grid::new("thruster_lag").num_columns(2).spacing([8.0, 4.0]).show(ui, |ui| lag_row(ui, lab));
    }
    if let Some(e) = lab.edits.error(Key::ThrusterModel) {
        ui.label(RichText::new(e).color(super::controls::error_red(ui.visuals())).small());
    }
    let explain = match chosen {
        ThrusterModel::Ideal => {
            "ideal: τ applied exactly, as in the paper; red bars mark demand a real thruster could not give."
        }
        ThrusterModel::Limited => {
            "limited: in paper1 the astatic phase asks the two mains for more than 799 kN each, so they \
             clip. The wave enters only the measurement here (spec §2): the ship's wave-frequency motion \
             is the thrusters' own response to it, so clipping makes the ship swing less in surge \
             (±1.5 m instead of ±2.1 m). After the switch to the dynamical corrector nothing saturates \
             and the run is the ideal one."
        }
    };
    ui.label(RichText::new(explain).small().weak());
}

/// Fails thruster `i` (0-based; off) if it works, restores it if not: a click on its name in
/// the panel or on it on the map. An event of the run either way.
pub fn toggle(sim: &mut Simulation, i: usize) {
    let number = i as u32 + 1;
    let working = sim.thruster_states().get(i) == Some(&ThrusterState::Working);
    let done =
        if working { sim.fail_thruster(number, FailureKind::Off) } else { sim.restore_thruster(number) };
    if let Err(e) = done {
        log::warn!("cannot change thruster u{number}: {e}");
    }
}

/// `thrusters.allocation`: how τ is shared among the thrusters that work.
fn allocation_ui(ui: &mut Ui, lab: &mut Lab<'_>) {
    let current = lab.session.sim().config().thrusters.allocation;
    let mut chosen = current;
    let lock = lab.edits.lock(Key::ThrusterAllocation);
    lockable(ui, lock, Key::ThrusterAllocation, |ui| {
        ui.horizontal(|ui| {
            ui.label("Allocation:");
            super::controls::keyed(ui, Key::ThrusterAllocation, "Allocation");
            for (allocation, label, tip) in [
                (
                    Allocation::PseudoInverse,
                    "pseudo-inverse",
                    "u = T⁺ τ (weighted), then each thrust clipped at its maximum: simple, and what is \
                     clipped is lost. After a failure it can hold much less than the thrusters could.",
                ),
                (
                    Allocation::Optimal,
                    "optimal",
                    "The least Σ w u² with T u = τ and every |u| within its maximum (an exact QP); when τ \
                     is out of reach, the reachable τ closest to it. Uses the thrusters' whole capability.",
                ),
            ] {
                ui.radio_value(&mut chosen, allocation, label)
                    .on_hover_text(tip)
                    .accessible_name(format!("allocation {label}"));
            }
        });
    });
    if chosen != current {
        lab.edits.apply(lab.session.sim_mut(), vec![], Edit::ThrusterAllocation(chosen), false);
    }
    if let Some(e) = lab.edits.error(Key::ThrusterAllocation) {
        ui.label(RichText::new(e).color(super::controls::error_red(ui.visuals())).small());
    }
}

/// The time constant of the thrust lag, a control row like the control panel's, up to the core's
/// bound.
fn lag_row(ui: &mut Ui, lab: &mut Lab<'_>) {
    let tip = "Time constant T of a first-order lag of each thrust, T u' = c − u (c: the clipped \
               command) [s]; 0 = the thrusters follow at once.";
    let sim = lab.session.sim_mut();
    row(ui, lab.edits, Key::ThrusterTimeConstant, "lag T", tip, |ui, edits| {
        let current = sim.config().thrusters.time_constant;
        let draw = |ui: &mut Ui, t: &mut f64| {
            ui.add(
                egui::DragValue::new(t)
                    .speed(0.1)
                    .range(0.0..=THRUSTER_TIME_CONSTANT_MAX_S)
                    .suffix(" s")
                    .max_decimals(2)
                    .update_while_editing(false),
            )
            .on_hover_text(tip)
            .accessible_name("Thrust lag time constant")
        };
        keyed_number(ui, sim, edits, Key::ThrusterTimeConstant, current, draw, Edit::ThrusterTimeConstant);
    });
}

/// Thruster `i`'s name in the bars: a button that fails or restores it, greyed when a lesson's
/// step locks the failures, a plain label when it hides them.
fn name_ui(ui: &mut Ui, th: &Thrusters, i: usize, working: bool, (lock, key): (Lock, Key)) -> egui::Response {
    let name = NAMES[i];
    let label = RichText::new(name).small();
    let label = if working { label } else { label.strikethrough().color(saturated_text(ui.visuals())) };
    if lock == Lock::Hidden {
        return ui.label(label);
    }
    let tip = format!(
        "Thruster {} at x = {:.1} m, y = {:.1} m, pushing along {:.0}° in the body frame; \
         maximum {:.0} kN. Click to {} it.",
        i + 1,
        th.x_m[i],
        th.y_m[i],
        th.direction_rad[i].to_degrees(),
        th.max_n[i] / 1e3,
        if working { "fail (off)" } else { "restore" }
    );
    let button = |ui: &mut Ui| {
        for key in [Key::ThrusterFailures, Key::ThrusterFailed] {
            super::controls::keyed(ui, key, name);
        }
        ui.add(egui::Button::new(label).small().frame(false))
            .on_hover_text(tip)
            .accessible_name(format!("{name} fail or restore"))
    };
    lockable(ui, lock, key, button).unwrap_or_else(|| ui.label(""))
}

/// The bars, one row a thruster; a click on a thruster's name fails it (off) or restores it:
/// the index clicked, if any.
fn bars_ui(ui: &mut Ui, sim: &Simulation, (lock, key): (Lock, Key)) -> Option<usize> {
    let th = &sim.model().thrusters;
    let Some(last) = sim.last_sample() else {
        ui.label(RichText::new("No step yet.").weak());
        return None;
    };
    super::readouts_view::all_failed_ui(ui, sim);
    let states = sim.thruster_states();
    let mut clicked = None;
    egui::Grid::new("thruster_bars").num_columns(3).spacing([8.0, 3.0]).show(ui, |ui| {
        for (i, name) in NAMES.iter().enumerate() {
            let u = last.u[i];
            let max = th.max_n[i];
            let fraction = u.abs() / max;
            let saturated = th.saturated(&last.u, i);
            let state = states[i];
            let working = state == ThrusterState::Working;
            let r = name_ui(ui, th, i, working, (lock, key));
            if r.clicked() {
                clicked = Some(i);
            }
            let failure = match state {
                ThrusterState::Working => "",
                ThrusterState::Off => "  FAILED off",
                ThrusterState::Stuck(_) => "  STUCK",
            };
            let text = format!(
                "{:+.0} kN  {:.0} %{}{failure}",
                u / 1e3,
                100.0 * fraction,
                if saturated { "  SAT" } else { "" }
            );
            load_bar_ui(ui, fraction, load_colour(fraction, saturated))
                .on_hover_text(
                    "|u_i| / max: the thrust this thruster gives now (ideal: the demand). Red: at or beyond \
                 its maximum.",
                )
                .accessible_name(format!("{name} load"));
            let colour =
                if saturated || !working { saturated_text(ui.visuals()) } else { ui.visuals().text_color() };
            ui.label(RichText::new(text).small().monospace().color(colour));
            ui.end_row();
        }
    });
    achieved_ui(ui, sim, last);
    clicked
}

/// The τ the thrusters give against the commanded τ, when they differ by more than 1 % (a failure,
/// a saturation).
fn achieved_ui(ui: &mut Ui, sim: &Simulation, last: &crate::sim::Sample) {
    let achieved = sim.tau_achieved(last);
    let off = (achieved - last.tau).norm() > 0.01 * last.tau.norm().max(1.0);
    if off {
        ui.label(
            RichText::new(format!(
                "achieved τ {:.0} kN, {:.0} kN, {:.0} kN·m against the commanded {:.0} kN, {:.0} kN, {:.0} kN·m",
                achieved.x / 1e3,
                achieved.y / 1e3,
                achieved.z / 1e3,
                last.tau.x / 1e3,
                last.tau.y / 1e3,
                last.tau.z / 1e3
            ))
            .small()
            .color(saturated_text(ui.visuals())),
        )
        .on_hover_text("T u, what the working thrusters give, is not the τ the controller asked for.");
    }
}

/// Width of a thruster's load bar \[points\].
const BAR_W: f32 = 110.0;

/// A load bar with square ends: its fill is exactly `fraction` of its width, so that 0 %, 18 % and
/// 36 % look different (a rounded bar's fill is a pill at least as wide as it is tall).
fn load_bar_ui(ui: &mut Ui, fraction: f64, colour: egui::Color32) -> egui::Response {
    let height = ui.spacing().interact_size.y.min(18.0);
    let (rect, response) = ui.allocate_exact_size(egui::vec2(BAR_W, height), egui::Sense::hover());
    let painter = ui.painter();
    painter.rect_filled(rect, 0.0, ui.visuals().extreme_bg_color);
    let w = fill_width(fraction, rect.width());
    if w > 0.0 {
        painter.rect_filled(egui::Rect::from_min_size(rect.min, egui::vec2(w, rect.height())), 0.0, colour);
    }
    painter.rect_stroke(rect, 0.0, ui.visuals().widgets.inactive.bg_stroke, egui::StrokeKind::Inside);
    // In the accessibility tree as the progress bar it looks like.
    let percent = format!("{:.0} %", 100.0 * fraction);
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::ProgressIndicator, true, percent.clone()));
    response
}

/// The fill of a bar of `width` at `fraction` of the maximum: nothing below 1 % (a sliver would
/// read as load), the bar's width at and above 100 %.
fn fill_width(fraction: f64, width: f32) -> f32 {
    if fraction.is_nan() || fraction < 0.01 {
        return 0.0;
    }
    (fraction.min(1.0) as f32) * width
}

fn counters_ui(ui: &mut Ui, counters: &Counters) {
    let row = |ui: &mut Ui, name: &str, seg: Option<&Segment>| {
        ui.label(RichText::new(name).small());
        match seg.and_then(|s| s.per_minute().map(|p| (s, p))) {
            Some((s, (wear, energy))) => {
                ui.label(RichText::new(s.label()).small());
                ui.label(format!("{wear:.0} kN/min"));
                ui.label(format!("{energy:.2} kWh/min"));
            }
            None => {
                ui.label(RichText::new("—").small());
                ui.label("—");
                ui.label("—");
            }
        }
        ui.end_row();
    };
    if let Some(c) = &counters.current {
        let (wear, energy) = c.totals();
        ui.label(format!(
            "since t = {:.0} s ({}): wear Σ|Δu| = {:.0} kN, energy = {:.2} kWh",
            c.window.from_s,
            c.label(),
            wear / 1e3,
            energy
        ))
        .on_hover_text(
            "Running counters since the last reset or mode change. Wear: the thrust variation \
             Σ_i Σ_k |u_i(k+1) − u_i(k)| the thrusters had to produce. Energy: momentum-theory power \
             P_i = |u_i|^1.5 / √(2ρA_i) integrated over time.",
        )
        .accessible_name("thruster counters");
    }
    egui::Grid::new("thruster_modes").num_columns(4).striped(true).spacing([8.0, 2.0]).show(ui, |ui| {
        ui.label("");
        ui.label(RichText::new("mode").strong());
        ui.label(RichText::new("wear").strong())
            .on_hover_text("Σ|Δu| of all six thrusters per simulated minute.");
        ui.label(RichText::new("energy").strong()).on_hover_text("Energy of all six per simulated minute.");
        ui.end_row();
        row(ui, "this mode", counters.current.as_ref());
        row(ui, "last mode", counters.last.as_ref());
    });
}

impl View for ThrustersView {
    fn title(&self) -> &'static str {
        "Thrusters (wear and power)"
    }

    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        ui.label(
            RichText::new(
                "τ = T u: four tunnels and two main propellers share τ by the least-squares allocation. \
                 The wave part of τ makes them vary thrust for nothing; the dynamical corrector removes it.",
            )
            .small()
            .weak(),
        );
        // Count this frame's steps (taken before any view ran) before a toggle can change the model.
        self.counters.update(lab.session.sim());
        model_ui(ui, lab);
        allocation_ui(ui, lab);
        if let Some(i) = bars_ui(ui, lab.session.sim(), lab.edits.failures_lock()) {
            toggle(lab.session.sim_mut(), i);
        }
        counters_ui(ui, &self.counters);
        if ui
            .button("Reset counters")
            .on_hover_text("Start the wear and energy counters again from now.")
            .accessible_name("Reset thruster counters")
            .clicked()
        {
            self.counters.reset(lab.session.sim());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bar_fills_in_proportion_and_shows_nothing_below_one_percent() {
        assert_eq!(fill_width(0.0, 110.0), 0.0);
        assert_eq!(fill_width(0.009, 110.0), 0.0);
        assert!((fill_width(0.18, 110.0) - 19.8).abs() < 1e-4);
        assert!((fill_width(0.36, 110.0) - 2.0 * fill_width(0.18, 110.0)).abs() < 1e-4, "36 % is twice 18 %");
        assert_eq!(fill_width(1.7, 110.0), 110.0);
        assert_eq!(fill_width(f64::NAN, 110.0), 0.0);
    }
    use crate::sim::ScenarioConfig;

    #[test]
    fn counters_split_at_the_mode_switch_and_count_each_sample_once() {
        let mut c = ScenarioConfig::paper1();
        c.corrector.switch_time = 20.0;
        let mut sim = Simulation::with_history(c, 4096).expect("sim");
        let mut counters = Counters::default();
        for _ in 0..800 {
            sim.step().expect("step");
            counters.update(&sim);
        }
        let (current, last) =
            (counters.current.as_ref().expect("current"), counters.last.as_ref().expect("last"));
        assert_eq!((last.mode, current.mode), (CorrectorMode::Astatic, CorrectorMode::Dynamical));
        assert_eq!(last.window.samples(), 400, "[0, 20) s at dt = 0.05 s");
        assert_eq!(current.window.samples(), 400);
        // Counted once each, although update runs every step over `since`.
        let direct =
            crate::sim::thrusters::measure(&sim.model().thrusters, sim.history().iter(), 0.0, 20.0, 0.05);
        assert_eq!(last.window.measures().variation_n, direct.variation_n);
        // A restart starts over.
        sim.reset();
        sim.step().expect("step");
        counters.update(&sim);
        assert!(counters.last.is_none() && counters.current.as_ref().map(|c| c.window.samples()) == Some(1));
    }
}
