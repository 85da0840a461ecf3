//! One frame of the app: the frame's logic (advance the simulation, the share work, the layout),
//! then the panels' UI, then the bookkeeping (repaint, frame statistics, the last valid settings).

use std::rc::Rc;

use egui::{RichText, Ui};

use super::frame_stats::clock_s;
use super::layout::{self, Layout};
use super::layout_report::{self, record, xywh};
use super::{DpLabApp, Lab, MAX_WALL_DT_S, View, controls, toasts, toolbar};
use crate::frame_report::frame_mark;
use crate::session::{MAX_STEPS_PER_FRAME, Session};

impl DpLabApp {
    pub(super) fn frame_ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        let started = self.stats.is_some().then(clock_s);

        let shared = Rc::clone(&self.session);
        let Ok(mut session) = shared.try_borrow_mut() else {
            // Someone else holds the session (cannot happen between frames); try again next frame.
            ui.ctx().request_repaint();
            return;
        };
        let session = &mut *session;
        // The record of a running frame; a test panic (`app::arm_test_panic`,
        // `dpLab.__test_panic('frame')`) happens here.
        let _frame = frame_mark::frame_begin();

        let png_zoom = self.share.png_zoom();
        match png_zoom {
            // A PNG export draws the plots alone, larger (super::share::picture_zoom); the session's
            // zoom is left as it is and comes back after it.
            Some(zoom) => {
                if ui.ctx().zoom_factor() != zoom {
                    ui.ctx().set_zoom_factor(zoom);
                }
                self.applied_zoom = zoom;
                self.picture_zoom = true;
            }
            None => self.follow_zoom(ui.ctx(), session),
        }
        let (steps, advance_s) = self.logic(ui, session);
        // Until the frames are drawn at the session's zoom again (a zoom takes effect a frame after
        // it is set), the export's picture stays: panels laid out at its zoom would keep the
        // widths they got there. That includes the frame whose share work ended the export (its
        // screenshot came, or it gave up): it began at the picture's zoom, which the next frame's
        // `follow_zoom` gives back; laid out in it, the controls kept a column 14 points wider.
        let native = ui.ctx().native_pixels_per_point().unwrap_or(1.0);
        let at_zoom = (ui.ctx().pixels_per_point() - native * self.applied_zoom).abs() < 1e-3;
        self.picture_zoom &= png_zoom.is_some() || self.share.png_pending().is_some() || !at_zoom;
        if self.picture_zoom {
            // Not a layout of its own: the window's layout and touch style stay as they were.
            self.png_ui(ui, session);
        } else {
            let layout = self.layout_of(ui.ctx());
            self.panels_ui(ui, session, layout);
            self.lesson_after_frame(ui.ctx(), session);
            super::text_report::collect(ui.ctx());
        }

        if session.running() {
            ui.ctx().request_repaint();
        } else if let Some(after) = super::platform::PAUSED_REPAINT {
            ui.ctx().request_repaint_after(after);
        }
        if let (Some(stats), Some(t0)) = (self.stats.as_mut(), started) {
            let ui_s = clock_s() - t0;
            stats.record(ui_s, advance_s, frame.info().cpu_usage, steps, session);
        }
        // The frame's reports, once: `dpLab.layout()` and the tests read the last published one.
        layout_report::publish(ui.ctx());
        // The settings a restart after an internal error starts from.
        frame_mark::remember(session);
    }

    /// The frame's logic before any panel: the shortcuts, the steps that the wall time since the
    /// last frame is worth, and the share work (dropped files, background reads, screenshots, the
    /// browser API's export requests, the address bar), then every side view's work of a frame
    /// ([`View::every_frame`]). Returns the steps taken and the wall time they took \[s\] (0 unless
    /// the frame statistics are on).
    fn logic(&mut self, ui: &Ui, session: &mut Session) -> (usize, f64) {
        toolbar::shortcuts_ui(ui, session);
        let wall_dt = f64::from(ui.input(|i| i.stable_dt)).min(MAX_WALL_DT_S);
        let advance_started = self.stats.is_some().then(clock_s);
        let steps = session.advance(wall_dt, MAX_STEPS_PER_FRAME);
        let advance_s = advance_started.map_or(0.0, |t| clock_s() - t);

        let from = toolbar::window_from(session, &self.ui_state);
        let lesson_link = self.lesson.as_ref().map(|l| l.link.as_str());
        let mut lab = Lab {
            session: &mut *session,
            ui: &mut self.ui_state,
            edits: &mut self.edits,
            notices: &mut self.notices,
        };
        let opened = self.share.frame(ui.ctx(), &mut lab, from, lesson_link);
        let opened = self.share.windows_ui(ui.ctx(), &mut lab).or(opened);
        for view in &mut self.side_views {
            view.every_frame(ui.ctx(), &mut lab);
        }
        if let Some(lesson) = opened {
            self.begin_lesson(lesson, session);
        }
        (steps, advance_s)
    }

    /// The presentation zoom: the session's (from a link or the View menu) becomes egui's zoom
    /// factor, at most what keeps a wide window wide ([`layout::wide_zoom`]), and a zoom the user
    /// changed with egui's keys (Ctrl + / −) becomes the session's, so that a link carries it.
    fn follow_zoom(&mut self, ctx: &egui::Context, session: &mut Session) {
        let on_screen = ctx.zoom_factor();
        if on_screen != self.applied_zoom && session.set_zoom(on_screen).is_ok() {
            self.applied_zoom = on_screen;
            return;
        }
        let zoom = layout::wide_zoom(session.zoom(), ctx.content_rect().width() * on_screen);
        if zoom != on_screen {
            ctx.set_zoom_factor(zoom);
        }
        self.applied_zoom = zoom;
    }

    /// The layout for this window: tablets and narrow windows get one drawer with tabs instead of
    /// two side panels, and touch-sized targets.
    fn layout_of(&mut self, ctx: &egui::Context) -> Layout {
        let window = ctx.content_rect().size();
        let layout = Layout::of(window);
        if self.layout != Some(layout) {
            layout::set_touch_style(ctx, layout != Layout::Wide);
            self.layout = Some(layout);
        }
        layout_report::begin(ctx, layout.name(), window.into());
        layout
    }

    /// What a PNG export pictures, alone in the window: its caption, then the plots (or the
    /// frequency response, if that is the tab shown).
    fn png_ui(&mut self, ui: &mut Ui, session: &mut Session) {
        let mut lab =
            Lab { session, ui: &mut self.ui_state, edits: &mut self.edits, notices: &mut self.notices };
        let (share, plots, response) = (&mut self.share, &mut self.plots, &mut self.response);
        egui::CentralPanel::default().frame(layout::central_frame(ui)).show(ui, |ui| {
            share.plots_rect = Some(ui.max_rect());
            record(ui.ctx(), |r| r.plots = xywh(ui.max_rect()));
            if let Some(caption) = share.png_pending() {
                ui.label(RichText::new(caption).strong());
            }
            if lab.ui.panels.response {
                response.ui(ui, &mut lab);
            } else {
                plots.picture_ui(ui, &mut lab);
            }
        });
    }

    /// The panels: toolbar and status on top, help at the bottom, the controls and the views at
    /// the sides (or in the drawer), the frequency response below the plots, the plots between.
    fn panels_ui(&mut self, ui: &mut Ui, session: &mut Session, layout: Layout) {
        // One context for every panel of the frame, the toolbar and the toasts included.
        let mut lab =
            Lab { session, ui: &mut self.ui_state, edits: &mut self.edits, notices: &mut self.notices };
        let (share, undo) = (&mut self.share, &mut self.undo_reset);
        egui::Panel::top("toolbar").frame(layout::side_frame(ui)).show(ui, |ui| {
            toolbar::toolbar_ui(ui, &mut lab, share, undo);
            toolbar::status_ui(ui, lab.session);
        });
        let help = egui::Panel::bottom("help")
            .frame(layout::side_frame(ui))
            .show(ui, |ui| toolbar::help_ui(ui, lab.edits, layout));
        record(ui.ctx(), |r| r.help = xywh(help.response.rect));
        let wide = layout == Layout::Wide;
        // Where the toasts go: over a side panel, not over the plots.
        let mut toast_home = None;
        if wide && lab.ui.panels.controls {
            let panel = layout::resizable(egui::Panel::left("controls"), ui, 300.0, 260.0);
            let shown = panel.show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    controls::controls_ui(ui, lab.session, lab.edits);
                });
            });
            toast_home = Some(shown.response.rect);
        }
        let show_side = lab.ui.panels.side;
        let views = &mut self.side_views;
        if !wide && (show_side || lab.ui.panels.controls) {
            toast_home = Some(layout::drawer_ui(
                ui,
                layout,
                &mut self.drawer_tab,
                views,
                &mut self.response,
                &mut lab,
            ));
        } else if wide && show_side {
            toast_home = Some(side_ui(ui, views, &mut lab));
        }
        let plots = &mut self.plots;
        let response = &mut self.response;
        let lesson = &mut self.lesson;
        let started = self.stats.is_some().then(clock_s);
        egui::CentralPanel::default().frame(layout::central_frame(ui)).show(ui, |ui| {
            // In the compact layouts the frequency response is the drawer's last tab instead; in the
            // wide one it takes the time plots' room, all of it: it is the why of the lab.
            if wide {
                central_tabs_ui(ui, &mut lab.ui.panels.response);
            }
            super::guide::guide_ui(ui, lab.session, lab.edits, lab.ui, !wide);
            super::lesson_strip::strip_ui(ui, lesson, lab.session, lab.edits, lab.ui, !wide);
            record(ui.ctx(), |r| r.plots = xywh(ui.max_rect()));
            if wide && lab.ui.panels.response {
                response.ui(ui, &mut lab);
            } else {
                plots.ui(ui, &mut lab);
            }
        });
        if let (Some(stats), Some(t0)) = (self.stats.as_mut(), started) {
            stats.add_plots(clock_s() - t0);
        }
        toasts::toasts_ui(ui.ctx(), &mut lab, share, undo, toast_home);
    }
}

/// The two tabs of the middle of the wide layout: the time plots, or the frequency response.
fn central_tabs_ui(ui: &mut Ui, response: &mut bool) {
    ui.horizontal(|ui| {
        ui.selectable_value(response, false, RichText::new("Time plots").strong())
            .on_hover_text("τ, position, heading and ω̂ against time.")
            .accessible_name("time plots tab");
        ui.selectable_value(response, true, RichText::new("Frequency response G(jω) and spectra").strong())
            .on_hover_text(
                "Why the dynamical corrector works: the thrust per unit wave against ω, with its notch at \
                 the tuned ω, and the measured spectra of the wave and the thrust.",
            )
            .accessible_name("frequency response view");
    });
    ui.separator();
}

/// The right-hand column of the wide layout: each view under its collapsible title, in a width
/// ([`layout::side_width`] at first) the user may drag between 260 and [`layout::SIDE_MAX_W`]
/// points and that its content wraps in
/// (a resizable panel otherwise grows to its widest content, the Compare table, and keeps that
/// width for good). Returns where it was drawn.
fn side_ui(ui: &mut Ui, views: &mut [Box<dyn View>], lab: &mut Lab<'_>) -> egui::Rect {
    let panel = layout::bounded(
        egui::Panel::right("side"),
        ui,
        layout::side_width(ui.ctx().content_rect().width()),
        260.0,
        layout::SIDE_MAX_W,
    );
    let rect = panel
        .show(ui, |ui| {
            // Scrolled both ways and not shrunk across: its width is the panel's, whatever the
            // content's (a vertical area follows its content's width, and the panel follows the
            // area's); text wraps in it, and what cannot wrap scrolls sideways.
            egui::ScrollArea::both().auto_shrink([false, true]).show(ui, |ui| {
                for view in views.iter_mut() {
                    egui::CollapsingHeader::new(view.title()).default_open(true).show(ui, |ui| {
                        view.ui(ui, lab);
                    });
                }
            });
        })
        .response
        .rect;
    record(ui.ctx(), |r| r.side = Some(xywh(rect)));
    rect
}
