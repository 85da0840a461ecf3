//! The "Try this" panel: the guided experiments of [`crate::experiments`], each a button that
//! opens its share link, with what to watch and why.

use egui::{RichText, Ui};

use super::fonts::on_screen;
use super::{Lab, View};
use crate::experiments::EXPERIMENTS;

/// The "Try this" view of the right-hand column (the open experiment's guide is at the top of
/// the plots, [`super::guide`]).
#[derive(Debug, Default)]
pub struct TryThisView;

impl View for TryThisView {
    fn title(&self) -> &'static str {
        "Try this: guided experiments"
    }

    fn ui(&mut self, ui: &mut Ui, lab: &mut Lab<'_>) {
        ui.label(
            RichText::new("Each button sets up an experiment (it is a share link: Copy link sends it on).")
                .weak()
                .small(),
        );
        for e in &EXPERIMENTS {
            let current = lab.ui.experiment == Some(e.id);
            ui.horizontal_wrapped(|ui| {
                if ui
                    .add(egui::Button::new(on_screen(e.title)).selected(current))
                    .on_hover_text(on_screen(e.watch))
                    .accessible_name(format!("Try: {}", e.title))
                    .clicked()
                {
                    super::guide::open(lab.session, lab.edits, lab.ui, e);
                }
            });
            if current {
                ui.label(RichText::new(on_screen(e.first)).small());
            }
        }
    }
}
