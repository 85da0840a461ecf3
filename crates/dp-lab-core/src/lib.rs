//! The simulation core: the paper's closed loop with no GUI, IO or clock.
//!
//! Invariants: deterministic for a given configuration and seed (one math library, `libm`, on every
//! target); fixed time step; a step never allocates and never panics on user input; every
//! configuration change goes through validation.
//!
//! "Spec §N" in this crate's comments is section N of `docs/DP-MODEL.md`, the consistent equation
//! set the core implements; "(N)" alone is the paper's equation N (Vedyakova 2020), which the spec
//! corrects where the paper has typos or sign slips.
//!
//! | concept (paper) | module |
//! |---|---|
//! | R(ψ) (2) | [`frames`] |
//! | vessel (1)–(2) | [`vessel`] |
//! | observer (5)–(6) | [`observer`] |
//! | wave-filtering observer of Fossen & Strand (1999), PID (mode `wave_filter`) | [`wave_filter`] |
//! | PD law (7), K_Δ (14) | [`controller`] |
//! | corrector (7)–(8), modes | [`corrector`] |
//! | P(s) (18)–(20), F* (23), β, μ (27)–(33) | [`tuning`] |
//! | frequency estimator (37)–(51) | [`estimator`] |
//! | waves (57), (59) | [`waves`] |
//! | the seeded random numbers (noise, irregular sea) | [`rng`] |
//! | scenarios: schema, presets, validation, files | [`scenario`] |
//! | typed edits, the dotted-key vocabulary | [`edit`] |
//! | piecewise-constant schedules (ω, η*, mode) | [`schedule`] |
//! | the closed loop (spec §8) and RK4 | [`closed_loop`] |
//! | when to re-tune (spec §10) | [`retune`] |
//! | the stepper, schedule of spec §14 | [`simulation`] |
//! | events (markers, fit windows) | [`events`] |
//! | one logged step; the signal table and CSV of spec §15 | [`sample`], [`signals`] |
//! | linearisation, spectrum (spec §8) | [`linear`] |
//! | measured spectra: Welch PSD of η_w and τ | [`psd`] |
//! | wave-to-thrust frequency response G(jω) (spec §6, §8) | [`frequency_response`] |
//! | bounded history | [`history`] |
//! | a run as bytes and back (a snapshot restored elsewhere) | [`snapshot`] |
//! | wave-frequency thrust amplitude | [`fit`] |
//! | thrusters: layout and allocation, limits; wear and power over a window | [`thrusters`] |

// No clock, no file, no process in the core (the bans are listed in clippy.toml).
#![deny(clippy::disallowed_methods, clippy::disallowed_types)]

pub mod capability;
pub mod closed_loop;
pub mod controller;
pub mod corrector;
pub mod edit;
pub mod error;
pub mod estimator;
pub mod events;
pub mod fit;
pub mod frames;
pub mod frequency_response;
pub mod golden;
pub mod history;
pub mod jonswap;
pub mod key;
pub mod linear;
pub mod observer;
pub mod psd;
pub mod retune;
pub mod rng;
pub mod sample;
pub mod scenario;
pub mod schedule;
pub mod signals;
pub mod simulation;
pub mod snapshot;
pub mod thrusters;
pub mod tuning;
pub mod vessel;
pub mod wave_filter;
pub mod waves;

pub use corrector::CorrectorMode;
pub use edit::{Edit, Key};
pub use error::{ConfigError, SimError, TuningError};
pub use sample::Sample;
pub use scenario::ScenarioConfig;
pub use schedule::Schedule;
pub use simulation::{Simulation, WaveThrust};
