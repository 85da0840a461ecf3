//! When the corrector is re-tuned, and to what frequency (spec §10, §14 step 2).
//!
//! The tuning (27)–(33) runs from ω̂ *before* this step's estimator update. The policy decides
//! whether a step re-tunes at all: every step (the paper), only when ω̂ has moved by more than a
//! threshold, or to the true ω whenever it changes (an oracle, for comparison). The fixed notch is
//! tuned once to its own frequency.

use super::corrector::CorrectorMode;
use super::scenario::{CorrectorConfig, RetunePolicy};

/// What the tuning step knows at `t_k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RetuneInputs {
    /// The mode active over the step.
    pub mode: CorrectorMode,
    /// ω̂ before this step's update \[rad/s\].
    pub omega_hat_rad_s: f64,
    /// ω of the held wave segment \[rad/s\].
    pub omega_true_rad_s: f64,
    /// The frequency of the tuning in use \[rad/s\].
    pub tuned_rad_s: f64,
    /// The set-point or a parameter changed: re-tune whatever the policy.
    pub changed: bool,
}

/// The frequency to tune to in this step, or `None` to keep the tuning in use.
pub fn retune_target(c: &CorrectorConfig, i: &RetuneInputs) -> Option<f64> {
    match (i.mode, c.retune) {
        (CorrectorMode::Fixed, _) => (i.changed || i.tuned_rad_s != c.fixed_omega).then_some(c.fixed_omega),
        (_, RetunePolicy::EveryStep) => Some(i.omega_hat_rad_s),
        (_, RetunePolicy::Threshold) => (i.changed
            || (i.omega_hat_rad_s - i.tuned_rad_s).abs() > c.retune_threshold)
            .then_some(i.omega_hat_rad_s),
        (_, RetunePolicy::Fixed) => {
            (i.changed || i.tuned_rad_s != i.omega_true_rad_s).then_some(i.omega_true_rad_s)
        }
    }
}
