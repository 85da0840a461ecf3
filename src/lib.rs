//! # DP Lab
//!
//! An interactive teaching lab for ship dynamic positioning under sea waves, implementing
//! Vedyakova (2020), "Multi-purpose control law for marine dynamic positioning system under the
//! influence of sea waves", with the consistent equation set of `docs/DP-MODEL.md` (the "spec": section numbers such as
//! "spec §14" refer to it; equation numbers in brackets to the paper).
//!
//! - [`sim`]: the core (model, observer, controller, corrector tuning, estimator, scenarios). No
//!   GUI, IO or clock.
//! - [`session`]: a simulation advanced in real time at a chosen speed, with the state report the
//!   GUI and the browser API share.
//! - `cli` (native): the headless `dp-sim` runner and its CSV of spec §15.
//! - `app` (feature `gui`): the egui/eframe app, a thin UI over a [`session::Session`].
//! - `web_api` (wasm32): the browser API `window.dpLab` over the session the app shows; it builds
//!   no GUI type (an export it asks for waits in the session for the app's next frame).
//! - [`link`], [`export`], [`experiments`]: the teacher's workflow — share links (a scenario in
//!   a URL fragment), the exported CSV/TOML, the guided experiments — shared by the CLI, the
//!   native app and `window.dpLab`.
//!
//! | paper | code |
//! |---|---|
//! | (1)–(2) plant | [`sim::vessel::Vessel`] |
//! | (5) observer | [`sim::observer::ObserverGains::derivatives`] |
//! | (7) PD law | [`sim::controller::PdGains::tau_dp`] |
//! | (14) K_Δ | [`sim::controller::astatic_gain`] |
//! | (8) F(s) | [`sim::corrector::transfer`] |
//! | (18)–(20) P(s) | [`sim::tuning::WaveToThrust::p`] |
//! | (23) F* | [`sim::tuning::WaveToThrust::f_star`] |
//! | (27)–(33) β, μ | [`sim::tuning::tune`] |
//! | (37)–(51) estimator | [`sim::estimator::FrequencyEstimator::update`] |
//! | (57), (59) waves | [`sim::waves`] |
//! | (58) astatic corrector | [`sim::corrector::CorrectorMode::Astatic`] |

#[cfg(feature = "gui")]
pub mod app;
pub mod catch_up;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod compare;
pub mod compute_pool;
pub mod experiments;
pub mod export;
pub mod frame_report;
pub mod hints;
pub mod json_value;
pub mod lesson;
pub mod link;
pub mod run_limits;
pub mod session;
/// The simulation core, the crate `dp-lab-core` (crates/dp-lab-core): no GUI, IO or clock.
pub use dp_lab_core as sim;
#[cfg(target_arch = "wasm32")]
pub mod web_api;
