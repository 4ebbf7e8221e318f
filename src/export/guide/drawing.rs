//! Drawings for the assembly guide: a flat piece fitted to a box, the cell in 3D, the layer stack.

use super::flow::{Area, BODY, INK};
use crate::export::Operation;
use crate::export::cell_view::{CellView, STRING_COLOR};
use crate::export::pdf_canvas::{Align, Canvas, text_width};
use crate::layers::polygon::{P2, bounds, contains};
use crate::layers::{AnchorPlan, Piece};
use crate::pattern::{MorphCell, PathPoint};

/// Smallest label size in a drawing (mm), legible when printed.
const MIN_LABEL: f64 = 2.0;

/// A map from piece coordinates into `area`, keeping proportions.
fn fit(points: impl IntoIterator<Item = P2>, area: Area) -> impl Fn(&P2) -> P2 {
    let (lo, hi) = bounds(points);
    let scale = ((area.w - 4.0) / (hi.x - lo.x)).min((area.h - 4.0) / (hi.y - lo.y));
    let offset =
        P2::new(area.x + 0.5 * (area.w - scale * (hi.x - lo.x)), area.y + 0.5 * (area.h - scale * (hi.y - lo.y)));
    move |p: &P2| P2::new(offset.x + scale * (p.x - lo.x), offset.y + scale * (p.y - lo.y))
}

/// Draws `pieces` (in one coordinate frame) fitted into `area`: outlines, hinge bands, holes
/// and labels, in the cut files' colours, plus `overlays` outlined in `overlay_color`.
pub fn draw_pieces(canvas: &mut Canvas, area: Area, pieces: &[&Piece], overlays: &[Vec<P2>], overlay_color: &str) {
    let map = fit(pieces.iter().flat_map(|p| p.outline.iter().copied()), area);
    let scale = (map(&P2::new(1.0, 0.0)) - map(&P2::new(0.0, 0.0))).x;
    for piece in pieces {
        for band in &piece.engraved {
            let points: Vec<P2> = band.iter().map(&map).collect();
            canvas.fill(&points, Operation::Engrave.svg_color());
        }
        let outline: Vec<P2> = piece.outline.iter().map(&map).collect();
        canvas.stroke(&outline, true, INK, 0.3);
        for hole in &piece.holes {
            canvas.circle(&map(&hole.center), (hole.radius * scale).max(0.3), Operation::InnerCut.svg_color(), 0.2);
        }
    }
    for overlay in overlays {
        let points: Vec<P2> = overlay.iter().map(&map).collect();
        canvas.stroke(&points, true, overlay_color, 0.3);
    }
    for piece in pieces {
        for label in &piece.labels {
            let size = (1.4 * label.height * scale).max(MIN_LABEL);
            let at = map(&label.at);
            canvas.text(
                &P2::new(at.x, at.y - 0.35 * size),
                size,
                &label.text,
                Align::Center,
                Operation::Annotate.svg_color(),
            );
        }
    }
}

/// Draws the cell at `point` in 3D, fitted into `area`, with its strings between the anchors.
pub fn draw_cell(
    canvas: &mut Canvas,
    area: Area,
    cell: &MorphCell,
    point: &PathPoint,
    anchors: &AnchorPlan,
    caption: &str,
) {
    let view = CellView::new(cell, point, Some(anchors));
    let drawing = Area { h: area.h - 2.0 * BODY, y: area.y + 2.0 * BODY, ..area };
    let map = fit(view.points(), drawing);
    let outlines: Vec<Vec<P2>> = view.panels.iter().map(|panel| panel.corners.iter().map(&map).collect()).collect();
    for (panel, points) in view.panels.iter().zip(&outlines) {
        canvas.fill(points, panel.fill);
        canvas.stroke(points, true, "#333333", 0.3);
    }
    for string in &view.strings {
        canvas.stroke(&[map(&string[0]), map(&string[1])], false, STRING_COLOR, 0.6);
    }
    // Labels go on top of every panel, on a white ground so no edge crosses them. A panel whose
    // centre a nearer panel hides is labelled beside the cell, with a leader to its centre.
    let size = 0.8 * BODY;
    let (lo, hi) = bounds(outlines.iter().flatten().copied());
    let middle = P2::new(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
    for (k, panel) in view.panels.iter().enumerate() {
        let at = map(&panel.centre);
        let hidden = outlines[k + 1..].iter().any(|nearer| contains(nearer, &at));
        let label_at = if hidden {
            let outward = (at - middle).try_normalize(1e-9).unwrap_or(nalgebra::Vector2::new(1.0, 0.0));
            let reach = 0.5 * (hi.x - lo.x).max(hi.y - lo.y) + 2.0 * size;
            let beside = middle + outward * reach;
            let beside = P2::new(
                beside.x.clamp(drawing.x + 3.0 * size, drawing.x + drawing.w - 3.0 * size),
                beside.y.clamp(drawing.y + size, drawing.y + drawing.h - size),
            );
            canvas.stroke(&[beside, at], false, "#333333", 0.2);
            beside
        } else {
            at
        };
        let name = panel.panel.name();
        let half = 0.5 * text_width(name, size) + 0.4;
        let ground = [
            P2::new(label_at.x - half, label_at.y - 0.5 * size),
            P2::new(label_at.x + half, label_at.y - 0.5 * size),
            P2::new(label_at.x + half, label_at.y + 0.6 * size),
            P2::new(label_at.x - half, label_at.y + 0.6 * size),
        ];
        canvas.fill(&ground, "#ffffff");
        canvas.text(&P2::new(label_at.x, label_at.y - 0.35 * size), size, name, Align::Center, "#333333");
    }
    canvas.text(&P2::new(area.x + 0.5 * area.w, area.y + 0.5), BODY, caption, Align::Center, INK);
}

/// The layer stack through a panel and across a hinge, outer face on top, not to scale.
pub fn draw_layer_stack(canvas: &mut Canvas, area: Area) {
    let layers = [
        ("cover: 0.5 mm plastic (outer face)", "#9ecae1", 4.0),
        ("adhesive sheet", "#dddddd", 1.5),
        ("base: Ice paper, hinge engraved through the paper to the film", "#f3e3b5", 3.0),
        ("adhesive sheet", "#dddddd", 1.5),
        ("decorative paper (inner face)", "#f4b6c2", 2.0),
    ];
    let total: f64 = layers.iter().map(|l| l.2).sum();
    let (x0, width) = (area.x, 0.42 * area.w);
    let hinge = 8.0;
    let mut top = area.y + 0.5 * (area.h + total * 1.6);
    for (index, (name, color, thickness)) in layers.iter().enumerate() {
        let h = thickness * 1.6;
        let bottom = top - h;
        // Left and right panel, with the hinge gap in every layer but the base's film.
        let spans: Vec<(f64, f64)> = if index == 2 {
            vec![(x0, x0 + width)]
        } else {
            vec![(x0, x0 + 0.5 * (width - hinge)), (x0 + 0.5 * (width + hinge), x0 + width)]
        };
        for (a, b) in spans {
            let rect = [P2::new(a, bottom), P2::new(b, bottom), P2::new(b, top), P2::new(a, top)];
            canvas.fill(&rect, color);
            canvas.stroke(&rect, true, "#555555", 0.15);
        }
        if index == 2 {
            let band = [
                P2::new(x0 + 0.5 * (width - hinge), bottom),
                P2::new(x0 + 0.5 * (width + hinge), bottom),
                P2::new(x0 + 0.5 * (width + hinge), top),
                P2::new(x0 + 0.5 * (width - hinge), top),
            ];
            canvas.fill(&band, Operation::Engrave.svg_color());
        }
        let label_x = x0 + width + 4.0;
        let size = 0.85 * BODY;
        let text = if text_width(name, size) > area.x + area.w - label_x { "(see text)" } else { name };
        canvas.text(&P2::new(label_x, bottom + 0.5 * h - 0.35 * size), size, text, Align::Left, INK);
        top = bottom;
    }
    let hinge_label = "hinge band";
    canvas.text(&P2::new(x0 + 0.5 * width, top - 4.0), 0.8 * BODY, hinge_label, Align::Center, INK);
}
