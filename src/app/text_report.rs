//! The app's side of the text report ([`crate::frame_report::texts`]): at a frame's end,
//! every text row painted in it, where it shows and in which colours, read from the shapes the
//! frame gave egui (the browser suite measures each against the pixels behind it).

use egui::emath::{Rot2, TSTransform};
use egui::epaint::{ClippedShape, Shape, TextShape};
use egui::{Color32, Context, LayerId, Order, Rect};

use crate::frame_report::published;
use crate::frame_report::texts::TextRow;

/// Publishes the text of the frame so far, once the page asked for it ([`published::want_texts`]).
///
/// Layers are taken back to front, as egui paints them; a row under a window, menu or tooltip
/// that a later layer puts over it is left out, since the screen does not show it.
pub fn collect(ctx: &Context) {
    if !published::texts_wanted() {
        return;
    }
    let (layers, areas) = ctx.memory(|m| {
        let mut layers: Vec<LayerId> = m.layer_ids().collect();
        if !layers.contains(&LayerId::background()) {
            // The root's panels paint there, and it need not be an area of its own.
            layers.insert(0, LayerId::background());
        }
        let areas: Vec<(usize, Rect)> = layers
            .iter()
            .enumerate()
            .filter(|(_, l)| l.order != Order::Background && m.areas().is_visible(l))
            .filter_map(|(rank, l)| m.area_rect(l.id).map(|r| (rank, r)))
            .collect();
        (layers, areas)
    });
    let mut rows: Vec<(usize, Rect, TextRow)> = Vec::new();
    for (rank, &layer) in layers.iter().enumerate() {
        let to_global = ctx.layer_transform_to_global(layer).unwrap_or(TSTransform::IDENTITY);
        ctx.graphics(|g| {
            for ClippedShape { clip_rect, shape, transform_after_tessellation: after } in
                g.get(layer).into_iter().flat_map(|l| l.all_entries())
            {
                each_text(shape, &mut |t| {
                    let placed = rows_of(t, *clip_rect, *after, to_global);
                    rows.extend(placed.into_iter().map(|(at, r)| (rank, at, r)));
                });
            }
        });
    }
    let hidden =
        |rank: usize, at: Rect| areas.iter().any(|&(above, area)| above > rank && area.intersects(at));
    let shown = rows.into_iter().filter(|&(rank, at, _)| !hidden(rank, at)).map(|(.., r)| r).collect();
    published::publish_texts(ctx.pixels_per_point(), shown);
}

/// Calls `f` on every text shape in `shape`.
fn each_text(shape: &Shape, f: &mut impl FnMut(&TextShape)) {
    match shape {
        Shape::Text(t) => f(t),
        Shape::Vec(shapes) => shapes.iter().for_each(|s| each_text(s, f)),
        _ => {}
    }
}

/// The rows of `t` as they show: placed, rotated and coloured the way epaint's tessellator does
/// it (`Tessellator::tessellate_text`), moved by the shape's transform `after` its tessellation
/// (a pop-up scaling into place), clipped to `clip` (in the space `after` maps to), then moved by
/// the layer's transform `to_global`.
fn rows_of(t: &TextShape, clip: Rect, after: TSTransform, to_global: TSTransform) -> Vec<(Rect, TextRow)> {
    if t.opacity_factor <= 0.0 {
        return Vec::new();
    }
    let rot = Rot2::from_angle(t.angle);
    let size = t.galley.job.sections.iter().map(|s| s.format.font_id.size).fold(0.0, f32::max);
    let mut out = Vec::new();
    for row in &t.galley.rows {
        let vis = &row.visuals;
        if vis.glyph_vertex_range.is_empty() {
            continue;
        }
        let mut rect = vis.mesh_bounds;
        if t.angle != 0.0 {
            rect = rect.rotate_bb(rot);
        }
        let rect = after * rect.translate((t.pos + rot * row.pos.to_vec2()).to_vec2());
        let rect = to_global * rect.intersect(clip);
        if !(rect.width() >= 1.0 && rect.height() >= 1.0) {
            continue;
        }
        let mut colors: Vec<[u8; 4]> = Vec::new();
        for v in vis.mesh.vertices.get(vis.glyph_vertex_range.clone()).unwrap_or_default() {
            let mut c = match t.override_text_color {
                Some(o) => o,
                None if v.color == Color32::PLACEHOLDER => t.fallback_color,
                None => v.color,
            };
            if t.opacity_factor < 1.0 {
                c = c.gamma_multiply(t.opacity_factor);
            }
            let c = c.to_array();
            if c[3] > 0 && !colors.contains(&c) {
                colors.push(c);
            }
        }
        if colors.is_empty() {
            continue;
        }
        out.push((
            rect,
            TextRow {
                text: row.text().chars().take(60).collect(),
                rect: [rect.min.x, rect.min.y, rect.width(), rect.height()],
                colors,
                size,
            },
        ));
    }
    out
}
