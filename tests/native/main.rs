//! The native integration tests, in one test binary: each binary links the whole library with
//! egui, so one binary instead of thirteen saves a link per file on every build. Each
//! module is one concern, named as the file it was; `cargo test --test native <module>::` runs
//! one of them (e.g. `cargo test --test native gui::`). The wasm tests stay in `tests/wasm_*.rs`,
//! one binary per runner (Chromium or Node.js).
#![cfg(not(target_arch = "wasm32"))]

mod common;

mod architecture;
mod capability;
#[cfg(feature = "gui")]
mod capability_view;
#[cfg(feature = "gui")]
mod classroom;
mod cli;
#[cfg(feature = "gui")]
mod drawer_touch;
#[cfg(feature = "gui")]
mod fonts;
mod frequency_response;
mod golden;
#[cfg(feature = "gui")]
mod gui;
mod hostile;
mod house;
mod imports;
mod irregular_sea;
#[cfg(feature = "gui")]
mod lesson_app;
#[cfg(feature = "gui")]
mod lesson_author;
#[cfg(feature = "gui")]
mod lesson_controls;
mod lessons;
#[cfg(feature = "gui")]
mod named_controls;
mod no_alloc;
mod paper_claims;
#[cfg(feature = "gui")]
mod plots;
mod properties;
#[cfg(feature = "gui")]
mod screens;
mod spectrum;
mod teacher;
#[cfg(feature = "gui")]
mod texts;
mod tuning;
mod validation;
mod wave_filter;
