//! Classroom screens: on a tablet or a narrow window the two side panels collapse into
//! one drawer with tabs — on the left in landscape (1024×768), below the plots in portrait
//! (768×1024) so that the plots keep the whole width — and every button and slider gets a touch
//! target at least [`TOUCH_TARGET`] points (CSS px) high.

use egui::Ui;

use super::layout_report::{record, xywh};
use super::{Lab, View, controls};

/// Below this window width \[points\] the side panels collapse into the drawer.
pub const COMPACT_WIDTH: f32 = 1100.0;
/// The height of buttons, sliders and fields in the compact layouts (the controls' own measure).
pub use super::controls::touch::TOUCH_TARGET;

/// How the window is laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Controls on the left, views on the right, plots between (a desktop window).
    Wide,
    /// One drawer with tabs on the left (a tablet in landscape).
    Landscape,
    /// One drawer with tabs below the plots (a tablet in portrait, a phone).
    Portrait,
}

impl Layout {
    /// The layout for a window of this size \[points\].
    pub fn of(size: egui::Vec2) -> Self {
        if size.x >= COMPACT_WIDTH {
            Layout::Wide
        } else if size.y > size.x {
            Layout::Portrait
        } else {
            Layout::Landscape
        }
    }

    /// Its name in `dpLab.layout()`.
    pub fn name(self) -> &'static str {
        match self {
            Layout::Wide => "wide",
            Layout::Landscape => "landscape",
            Layout::Portrait => "portrait",
        }
    }
}

/// A panel's frame without its fill: the window is cleared to the panels' colour
/// ([`crate::app::DpLabApp`]'s `clear_color`), so the panels need not paint it again. Software
/// WebGL samples the texture for every pixel egui fills: the panels' fills were a whole screen's
/// worth of that every frame, which costs 12.5 ms on a bare 1280×800 canvas in SwiftShader
/// (docs/PERFORMANCE.md, *Where a page frame goes*). Their borders and separators stay.
pub fn unfilled(frame: egui::Frame) -> egui::Frame {
    frame.fill(egui::Color32::TRANSPARENT)
}

/// [`unfilled`] [`egui::Frame::side_top_panel`], for `egui::Panel`s.
pub fn side_frame(ui: &Ui) -> egui::Frame {
    unfilled(egui::Frame::side_top_panel(ui.style()))
}

/// A resizable panel of the layout, [`unfilled`], `default_size` and `min_size` points across.
pub fn resizable(panel: egui::Panel, ui: &Ui, default_size: f32, min_size: f32) -> egui::Panel {
    panel.frame(side_frame(ui)).resizable(true).default_size(default_size).min_size(min_size)
}

/// The widest the right-hand column may be dragged \[points\]: at 1280 px the plots keep 58 %
/// of the window with both side panels open.
pub const SIDE_MAX_W: f32 = 380.0;

/// The right-hand column's width before the user drags it, in a window `window_w` points wide: a
/// fifth of the window between 310 points (the plots' share at 1280 px) and [`SIDE_MAX_W`], so
/// that a 1920 screen shows the readouts' and thrusters' rows whole (at 310 points the yaw
/// column of "thrust τ now" and the thrusters' percentages ran past the window's edge).
pub fn side_width(window_w: f32) -> f32 {
    (0.2 * window_w).clamp(310.0, SIDE_MAX_W)
}

/// [`resizable`], at most `max_size` points across, however wide its content.
pub fn bounded(panel: egui::Panel, ui: &Ui, default_size: f32, min_size: f32, max_size: f32) -> egui::Panel {
    resizable(panel, ui, default_size, min_size).max_size(max_size)
}

/// The zoom factor for a presentation `zoom` in a window `width_at_1` points wide at zoom 1:
/// at most what keeps a wide window's points at least [`COMPACT_WIDTH`] (to a hundredth, down).
///
/// The layout is chosen in points, which a zoom makes fewer: 1.5 on a 1280×800 projector left
/// 853×533 points, the tablet's drawer and two of the five plots. Choosing the wide layout from
/// the physical width instead would keep both side columns (at least 260 points each) in 853
/// points and leave the plots about 330; capping the zoom keeps every column at its width and
/// all five plots, with text 1.16× on 1280 px and the whole 1.5× from 1650 px (a 1920×1080
/// projector). A window compact at zoom 1 (a tablet) keeps its zoom.
pub fn wide_zoom(zoom: f32, width_at_1: f32) -> f32 {
    if width_at_1 >= COMPACT_WIDTH {
        zoom.min((100.0 * width_at_1 / COMPACT_WIDTH).floor() / 100.0)
    } else {
        zoom
    }
}

/// [`unfilled`] [`egui::Frame::central_panel`], for `egui::CentralPanel`s.
pub fn central_frame(ui: &Ui) -> egui::Frame {
    unfilled(egui::Frame::central_panel(ui.style()))
}

/// Sets touch-sized spacing (or egui's defaults back); call when the layout changes.
pub fn set_touch_style(ctx: &egui::Context, touch: bool) {
    let normal = egui::style::Spacing::default();
    ctx.all_styles_mut(|s| {
        let sp = &mut s.spacing;
        if touch {
            sp.interact_size.y = TOUCH_TARGET;
            sp.button_padding = egui::vec2(10.0, 6.0);
            sp.item_spacing = egui::vec2(8.0, 6.0);
            sp.icon_width = 22.0;
            sp.icon_width_inner = 12.0;
            sp.slider_width = normal.slider_width.max(160.0);
            // The drawer's edge is grabbed by a finger: a band of TOUCH_TARGET, not egui's 6 px.
            s.interaction.resize_grab_radius_side = 0.5 * TOUCH_TARGET;
        } else {
            s.interaction.resize_grab_radius_side =
                egui::style::Interaction::default().resize_grab_radius_side;
            sp.interact_size = normal.interact_size;
            sp.button_padding = normal.button_padding;
            sp.item_spacing = normal.item_spacing;
            sp.icon_width = normal.icon_width;
            sp.icon_width_inner = normal.icon_width_inner;
            sp.slider_width = normal.slider_width;
        }
    });
}

/// The drawer of the compact layouts: a tab row (the controls, then each view, then `last`, the
/// frequency response that has a panel of its own in the wide layout) and the chosen tab's
/// content, scrollable. Returns where the drawer was drawn.
pub fn drawer_ui(
    ui: &mut Ui,
    layout: Layout,
    tab: &mut usize,
    views: &mut [Box<dyn View>],
    last: &mut dyn View,
    lab: &mut Lab<'_>,
) -> egui::Rect {
    let mut content = |ui: &mut Ui, tab: &mut usize, views: &mut [Box<dyn View>], lab: &mut Lab<'_>| {
        tabs_ui(ui, tab, views, &*last);
        ui.separator();
        // Each tab keeps its own place in the list: one scroll state for all would open the map
        // scrolled as far as the controls were, and clamp it only a frame later.
        finger_scrolled(ui, ("drawer_scroll", *tab), |ui| match tab.checked_sub(1) {
            None => controls::controls_ui(ui, lab.session, lab.edits),
            Some(i) if i == views.len() => {
                ui.heading(last.title());
                last.ui(ui, lab);
            }
            Some(i) => match views.get_mut(i) {
                Some(view) => {
                    ui.heading(view.title());
                    view.ui(ui, lab);
                }
                None => *tab = 0,
            },
        });
    };
    let guided = lab.ui.experiment.is_some();
    let rect = match layout {
        Layout::Portrait => {
            let h = ui.ctx().content_rect().height();
            // While a guide is open the plot it names needs the room above the drawer.
            let max = if lab.ui.experiment.is_some() { GUIDED_DRAWER * h } else { h };
            // The top edge's grab band reaches resize_grab_radius_side into the drawer (a finger's
            // band, set_touch_style) and egui gives it the press before the widgets under it: the
            // tabs start below it, so a tap on a tab's upper part selects the tab.
            let band =
                ui.style().interaction.resize_grab_radius_side - f32::from(side_frame(ui).inner_margin.top);
            resizable(egui::Panel::bottom("drawer"), ui, 0.42 * h, 160.0)
                .max_size(max.max(160.0))
                .show(ui, |ui| {
                    ui.add_space(band.max(0.0));
                    content(ui, tab, views, lab);
                })
                .response
                .rect
        }
        Layout::Landscape | Layout::Wide => {
            // The right edge's grab band reaches resize_grab_radius_side into the drawer too, over
            // the scroll bar (egui's sits in the last 10 points of the list) and the widgets at the
            // right; egui gives the band the press first, so a drag on the bar resized the
            // drawer. The content ends where the band begins.
            let band =
                ui.style().interaction.resize_grab_radius_side - f32::from(side_frame(ui).inner_margin.right);
            let clear = egui::Margin { right: band.clamp(0.0, 100.0).ceil() as i8, ..egui::Margin::ZERO };
            resizable(egui::Panel::left("drawer"), ui, 320.0, 260.0)
                .show(ui, |ui| {
                    egui::Frame::NONE.inner_margin(clear).show(ui, |ui| content(ui, tab, views, lab));
                })
                .response
                .rect
        }
    };
    if lab.ui.experiment.is_some() != guided {
        // A guide opened or closed in the drawer changes its cap (GUIDED_DRAWER): laid out again
        // now, not a frame late, or the frame shows the tabs where they no longer are.
        ui.ctx().request_discard("a guide changed the drawer's height");
    }
    handle_ui(ui, rect, layout == Layout::Portrait);
    rect
}

/// The drawer's tab row: the controls, each view, then `last`.
fn tabs_ui(ui: &mut Ui, tab: &mut usize, views: &[Box<dyn View>], last: &dyn View) {
    ui.horizontal_wrapped(|ui| {
        record(ui.ctx(), |r| r.tabs.clear());
        let controls = ui.selectable_label(*tab == 0, "Controls").accessible_name("tab Controls");
        record(ui.ctx(), |r| r.tabs.push(("tab Controls".into(), xywh(controls.rect))));
        if controls.clicked() {
            *tab = 0;
        }
        let all = views
            .iter()
            .map(|v| (v.title(), v.tab_title()))
            .chain(std::iter::once((last.title(), last.tab_title())));
        for (i, (full, title)) in all.enumerate() {
            let r = ui
                .selectable_label(*tab == i + 1, title)
                .on_hover_text(full)
                .accessible_name(format!("tab {title}"));
            record(ui.ctx(), |rep| rep.tabs.push((format!("tab {title}"), xywh(r.rect))));
            if r.clicked() {
                *tab = i + 1;
            }
        }
    });
}

/// The largest share of a portrait window's height the drawer keeps while a guide is open.
pub const GUIDED_DRAWER: f32 = 0.3;

/// The drawer's handle: a grip at the middle of the edge that resizes it, [`HANDLE_LEN`] long,
/// so that a finger sees where to grab (egui draws nothing there). It is a layer of the panels'
/// order just above them (a sublayer), so that windows and pop-ups (menus, the toasts) are painted
/// over it: in the pop-ups' order it was painted over the menus that open across the drawer's edge.
fn handle_ui(ui: &Ui, drawer: egui::Rect, top_edge: bool) {
    let (center, size) = if top_edge {
        (egui::pos2(drawer.center().x, drawer.top()), egui::vec2(HANDLE_LEN, 8.0))
    } else {
        (egui::pos2(drawer.right(), drawer.center().y), egui::vec2(8.0, HANDLE_LEN))
    };
    let grip = egui::Rect::from_center_size(center, size);
    let layer = egui::LayerId::new(ui.layer_id().order, egui::Id::unique("drawer_handle"));
    ui.ctx().set_sublayer(ui.layer_id(), layer);
    let painter = ui.ctx().layer_painter(layer);
    painter.rect_filled(grip, 4.0, ui.visuals().widgets.inactive.fg_stroke.color);
    record(ui.ctx(), |r| r.drawer_handle = Some(xywh(grip)));
}

/// The length of the drawer's handle \[points\]: at least a touch target.
pub const HANDLE_LEN: f32 = 48.0;

/// A tab's label: the view's title up to a colon or bracket ("Vessel (top-down, north up)" → "Vessel").
pub fn short_title(title: &str) -> &str {
    title.split([':', '(']).next().map_or(title, str::trim)
}

/// The drawer's scroll area, scrolled by a vertical swipe that starts anywhere in it.
///
/// egui scrolls an area by a drag only where the drag starts on its background: a swipe that
/// starts on a button or a tap-to-edit number moves nothing, and on a phone those cover most of
/// the drawer. Here a drag that starts in the area, once it is decidedly a vertical swipe
/// ([`controls::swipe`]: so no click is sent, and a slider's horizontal drag does not move the
/// list) and while no widget of its own takes it (a touch slider lets a vertical one go),
/// scrolls the area by its vertical motion, the way a phone's lists follow a finger; egui's own
/// drag scrolling is off so that a drag on the background does not count twice. The wheel and
/// the scroll bar work as before.
fn finger_scrolled(
    ui: &mut Ui,
    id_salt: impl std::hash::Hash + std::fmt::Debug + Copy,
    add_contents: impl FnOnce(&mut Ui),
) {
    let area = ui.available_rect_before_wrap();
    record(ui.ctx(), |r| r.drawer = Some(xywh(area)));
    let vertical = controls::swipe(ui.ctx()) == controls::Swipe::Vertical;
    let (pressed, origin, pos, dragging) = ui.input(|i| {
        let p = &i.pointer;
        (p.any_pressed(), p.press_origin(), p.interact_pos(), p.is_decidedly_dragging())
    });
    let key = ui.make_persistent_id(("finger_scroll_offset", id_salt));
    let offset: Option<f32> = ui.data(|d| d.get_temp(key));
    // Where the press began and the offset then: the list follows the finger's whole way from
    // there, so the frames in which a touch slider still held the swipe, or in which the page
    // received several moves at once, are caught up.
    let start_key = ui.make_persistent_id(("finger_scroll_start", id_salt));
    let start: Option<(egui::Pos2, f32)> = if pressed { None } else { ui.data(|d| d.get_temp(start_key)) };
    let start = start.or_else(|| origin.filter(|o| area.contains(*o)).zip(offset));
    ui.data_mut(|d| match start.filter(|_| origin.is_some()) {
        Some(s) => {
            d.insert_temp(start_key, s);
        }
        None => {
            d.remove::<(egui::Pos2, f32)>(start_key);
        }
    });
    let source =
        egui::scroll_area::ScrollSource { drag: egui::scroll_area::DragScroll::Never, ..Default::default() };
    let mut scroll =
        egui::ScrollArea::vertical().id_salt(id_salt).auto_shrink([false, false]).scroll_source(source);
    if let (Some((from, offset0)), Some(pos)) = (start, pos)
        && vertical
        && dragging
        && ui.ctx().dragged_id().is_none()
    {
        scroll = scroll.vertical_scroll_offset((offset0 - (pos.y - from.y)).max(0.0));
    }
    let out = scroll.show(ui, add_contents);
    ui.data_mut(|d| d.insert_temp(key, out.state.clamped_offset().y));
}
