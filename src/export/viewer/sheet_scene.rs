//! The viewer's data for a sheet in the rigid model: its panels, creases and string segments,
//! and for each shown stable state a path from the expanded sheet through W1 (every row at
//! ψmax, where the branches meet) out along that state's pattern to the state itself.
//!
//! Each panel carries its cover and decorative paper as `build` cuts them (the outlines, cut
//! back from the creases and clear of the anchor holes), or is drawn bare when there are none;
//! the strings run through the anchor holes as `build` cuts them, or between the far corners,
//! as the sheet model has them, when the holes cannot be cut.

use super::scene::{
    Frame, LayerThicknesses, Mark, SHEET_LENGTH_AXIS, ViewFace, ViewPath, ViewString, ViewerScene, point, value,
};
use crate::design::FabricationSpec;
use crate::export::fold_angle;
use crate::layers::polygon::P2;
use crate::layers::{AnchorPlan, Face, FlatPanel, Material, Piece, SheetLayers};
use crate::mechanics::{SheetAnalysis, SheetModel};
use crate::pattern::{MorphCell, Panel, PanelFace, Tessellation, fold_angle as dihedral_of, sheet_positions};
use nalgebra::Point3;
use std::collections::BTreeMap;

/// Frames of a path's half (rest to W1, W1 to the state) for a small sheet.
const MAX_HALF_FRAMES: usize = 40;
/// The fewest frames of a half, however large the sheet.
const MIN_HALF_FRAMES: usize = 4;
/// About how many vertex positions the page holds in all: it keeps a 16 × 16 sheet's page to
/// a few MB.
const VERTEX_BUDGET: usize = 150_000;
/// The most states shown one by one (beyond, one per level of equal energy).
const MAX_SHOWN_STATES: usize = 32;
/// |dΛ/dt| (mm per unit t) below which the sheet's length is stationary and no force is shown.
const STATIONARY_LENGTH_RATE: f64 = 1e-9;

/// What `build` cuts for a sheet, where it can: the anchor holes, and each panel's cover and
/// decorative paper (with the fabrication spec they are cut from).
#[derive(Debug, Clone, Copy, Default)]
pub struct SheetBuilt<'a> {
    /// The anchor holes, the same on every panel of a kind.
    pub anchors: Option<&'a AnchorPlan>,
    /// Every panel's cover and decorative paper, and the spec of their materials' thicknesses.
    pub layers: Option<(&'a SheetLayers, &'a FabricationSpec)>,
}

/// The sheet's viewer data, with the strings through the holes and each panel's cover and
/// decorative paper from `built` where given.
pub fn sheet_scene(
    title: String,
    summary: Vec<String>,
    model: &SheetModel,
    analysis: &SheetAnalysis,
    built: SheetBuilt,
) -> ViewerScene {
    let [rows, columns] = model.shape();
    let pattern = Tessellation::sheet(rows, columns);
    let cell = model.cell();
    let shown = analysis.shown_states(MAX_SHOWN_STATES);
    let holes = if built.anchors.is_some() { pattern.panels.len() } else { 0 };
    let points_per_frame = pattern.vertex_count + holes;
    let half = (VERTEX_BUDGET / (points_per_frame * (shown.len() + 1))).clamp(MIN_HALF_FRAMES, MAX_HALF_FRAMES);

    let frame = |signs: &[f64], t: f64| -> Frame {
        let at: Vec<_> = signs.iter().map(|&sign| cell.at(sign * t)).collect();
        let (x, _) = sheet_positions(cell, &pattern, &at, signs);
        let hole_points =
            built.anchors.iter().flat_map(|plan| pattern.panels.iter().map(|face| hole_at(plan, face, &x)));
        let (energy, slope) = model.energy(signs, t);
        let (length, rate) = model.length(signs, t);
        let width = at[0].width;
        Frame {
            s: value(t),
            length: value(length),
            width: value(width),
            energy: value(energy),
            force: (rate.abs() > STATIONARY_LENGTH_RATE).then(|| value(slope / rate)),
            points: x.iter().map(point).chain(hole_points.map(|hole| point(&hole))).collect(),
            folds: pattern
                .creases
                .iter()
                .map(|crease| {
                    let [i, j, k, l] = pattern.hinge(crease).map(|n| x[n].coords);
                    value(fold_angle(dihedral_of(&i, &j, &k, &l).angle))
                })
                .collect(),
            stretch: pattern
                .strings
                .iter()
                .map(|segment| value(width / model.row_strings(segment.cell[0]).rest_length))
                .collect(),
            parts: Vec::new(),
        }
    };

    // From the expanded state (or the rest state, when the sheet has none) to W1, every row
    // expanded: the same for every state. The strings only pull the expanded state further from
    // W1 than the rest state, so it is where the path starts.
    let expanded = vec![1.0; rows];
    let start = analysis.expanded.map_or(cell.rest_s(), |k| analysis.states[k].t).max(cell.rest_s());
    let mut frames: Vec<Frame> = (0..=half).map(|k| frame(&expanded, start * (1.0 - k as f64 / half as f64))).collect();
    let common: Vec<usize> = (0..frames.len()).collect();

    // The page opens on the way to the state a squeezed sheet reaches first, else to the first
    // state with a reverted row.
    let start_path = analysis
        .first_reached
        .and_then(|k| shown.iter().position(|&j| j == k))
        .or_else(|| shown.iter().position(|&k| !analysis.states[k].reverted_rows.is_empty()))
        .unwrap_or(0);
    let paths = shown
        .into_iter()
        .map(|k| {
            let state = &analysis.states[k];
            let signs: Vec<f64> =
                (0..rows).map(|i| if state.reverted_rows.contains(&i) { -1.0 } else { 1.0 }).collect();
            let mut indices = common.clone();
            if !state.reverted_rows.is_empty() {
                for j in 1..=half {
                    frames.push(frame(&signs, state.t * j as f64 / half as f64));
                    indices.push(frames.len() - 1);
                }
            }
            let mut marks = Vec::new();
            if analysis.expanded.is_some() {
                marks.push(Mark { label: "expanded".into(), kind: "stable", at: 0 });
            }
            marks.push(Mark { label: "W1: every row at psi_max".into(), kind: "psi_max", at: half });
            let top = (0..indices.len())
                .max_by(|&a, &b| frames[indices[a]].energy.total_cmp(&frames[indices[b]].energy))
                .expect("a path has frames");
            marks.push(Mark { label: "highest on the way".into(), kind: "barrier", at: top });
            if !state.reverted_rows.is_empty() {
                let label = format!("state {} (U = {:.4} N*mm)", k + 1, state.energy);
                marks.push(Mark { label, kind: "stable", at: indices.len() - 1 });
            }
            let name = format!("state {}: {}", k + 1, crate::report::reverted_rows_label(&state.reverted_rows));
            ViewPath { name, frames: indices, marks }
        })
        .collect();

    let pieces: BTreeMap<([usize; 2], Panel, Material), &Piece> = built
        .layers
        .iter()
        .flat_map(|(layers, _)| &layers.pieces)
        .filter(|piece| matches!(piece.material, Material::Cover | Material::Decorative))
        .filter_map(|piece| piece.panels.first().map(|at| ((at.cell, at.panel, piece.material), piece)))
        .collect();
    let faces = pattern
        .panels
        .iter()
        .map(|face| {
            let layer = |material| pieces.get(&(face.cell, face.panel, material)).map(|piece| fractions(cell, piece));
            ViewFace {
                vertices: face.vertices.to_vec(),
                name: format!("{} of cell ({}, {})", face.panel.name(), face.cell[0] + 1, face.cell[1] + 1),
                family: u8::from(matches!(face.panel, Panel::B1 | Panel::B2)),
                cover: layer(Material::Cover),
                decor: layer(Material::Decorative),
            }
        })
        .collect();
    // A string ends at its panels' holes, which follow the vertices in every frame, panel by panel.
    let face_of: BTreeMap<([usize; 2], Panel), usize> =
        pattern.panels.iter().enumerate().map(|(k, face)| ((face.cell, face.panel), k)).collect();
    let strings = pattern
        .strings
        .iter()
        .map(|segment| ViewString {
            name: format!("{} string of cell ({}, {})", segment.pair.name(), segment.cell[0] + 1, segment.cell[1] + 1),
            anchors: match built.anchors {
                Some(_) => segment.pair.panels().map(|panel| pattern.vertex_count + face_of[&(segment.cell, panel)]),
                None => segment.anchors,
            },
        })
        .collect();
    ViewerScene {
        title,
        kind: "sheet",
        length_axis: SHEET_LENGTH_AXIS,
        summary,
        faces,
        creases: pattern.creases.iter().map(|c| c.vertices).collect(),
        strings,
        parts: Vec::new(),
        layers: built.layers.map(|(_, fab)| LayerThicknesses::of(fab)),
        frames,
        paths,
        start_path,
    }
}

/// The anchor hole of `face` in the sheet posed at `x` (mm): back from the far corner along both
/// far edges by the plan's edge inset, as the holes are cut. A panel is a parallelogram, so its
/// far edges run along its creases.
fn hole_at(plan: &AnchorPlan, face: &PanelFace, x: &[Point3<f64>]) -> Point3<f64> {
    let [corner, first, far, second] = face.vertices.map(|v| x[v]);
    far - ((first - corner).normalize() + (second - corner).normalize()) * plan.edge_inset_of(face.panel)
}

/// The outline of a panel's `piece` as fractions (λ, μ) of the panel's first and second crease.
/// The layers are cut on the panel laid flat at the origin, its first crease along x, and a piece
/// for the outer face is cut mirrored (seen from outside): it is turned back first.
fn fractions(cell: &MorphCell, piece: &Piece) -> Vec<[f64; 2]> {
    let panel = piece.panels[0].panel;
    let flat = FlatPanel::laid(cell, panel, P2::origin(), 0.0);
    let [e1, e2] = [0, 1].map(|k| flat.dirs[k] * flat.lengths[k]);
    let det = e1.x * e2.y - e1.y * e2.x;
    piece
        .outline
        .iter()
        .map(|p| if piece.face == Face::Outer { P2::new(-p.x, p.y) } else { *p })
        .map(|p| [value((p.x * e2.y - p.y * e2.x) / det), value((e1.x * p.y - e1.y * p.x) / det)])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::layers::strands_per_string;

    #[test]
    fn a_hole_lies_where_the_cells_anchor_plan_puts_it_all_along_the_path() {
        let design = Design::default_design();
        let (cell, fab) = (MorphCell::of(design.pattern()), design.fabrication());
        let strands = strands_per_string(design.strings().area, fab.band_section);
        let plan = AnchorPlan::new(&cell, fab, strands).expect("the prototype's holes are cut");
        let pattern = Tessellation::cell();
        for s in [cell.rest_s(), 0.5 * cell.rest_s(), 0.0, -0.5 * cell.rest_s()] {
            let at = cell.at(s);
            let x = Tessellation::cell_positions(&cell, &at);
            for face in &pattern.panels {
                let (drawn, planned) = (hole_at(&plan, face, &x), plan.position(&cell, &at, face.panel));
                assert!((drawn - planned).norm() < 1e-12, "{:?} at s = {s}: {drawn} against {planned}", face.panel);
            }
        }
    }
}
