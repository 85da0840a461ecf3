//! The simulation core: the paper's closed loop with no GUI, IO or clock.
//!
//! Invariants: deterministic for a given configuration and seed (one math library, `libm`, on every
//! target); fixed time step; a step never allocates and never panics on user input; every
//! configuration change goes through validation.
//!
//! | concept (paper) | module |
//! |---|---|
//! | R(ψ) (2) | [`frames`] |
//! | vessel (1)–(2) | [`vessel`] |
//! | observer (5)–(6) | [`observer`] |
//! | PD law (7), K_Δ (14) | [`controller`] |
//! | corrector (7)–(8), modes | [`corrector`] |
//! | P(s) (18)–(20), F* (23), β, μ (27)–(33) | [`tuning`] |
//! | frequency estimator (37)–(51) | [`estimator`] |
//! | waves (57), (59) | [`waves`] |
//! | scenarios, presets, validation | [`scenario`] |
//! | the closed loop, RK4, schedule of spec §14 | [`simulation`] |
//! | linearisation, spectrum (spec §8) | [`linear`] |
//! | bounded history | [`history`] |
//! | wave-frequency thrust amplitude | [`fit`] |

pub mod controller;
pub mod corrector;
pub mod error;
pub mod estimator;
pub mod fit;
pub mod frames;
pub mod golden;
pub mod history;
pub mod linear;
pub mod observer;
pub mod scenario;
pub mod simulation;
pub mod tuning;
pub mod vessel;
pub mod waves;

pub use corrector::CorrectorMode;
pub use error::{ConfigError, SimError, TuningError};
pub use scenario::ScenarioConfig;
pub use simulation::{Sample, Simulation};
