//! The viewer's data for one cell as built: its panels with their covers and decorative paper,
//! the strings between the anchor holes, and frames along the folding path from the expanded to
//! the reverted state, with the stable states, the barrier and ψmax among them. Where the cell
//! cannot be cut, its panels are drawn bare and its strings between the far corners, as the
//! paper's model has them.

use super::scene::{
    CELL_LENGTH_AXIS, Frame, LayerThicknesses, Mark, ViewFace, ViewPath, ViewString, ViewerScene, point, value,
};
use crate::design::FabricationSpec;
use crate::export::fold_angle;
use crate::layers::Fabrication;
use crate::mechanics::{EnergyModel, Stability};
use crate::pattern::{Panel, Tessellation};

/// Evenly spaced frames along the path, before the marked states are added.
const PATH_FRAMES: usize = 160;
/// Path parameters closer than this (rad) are one frame.
const SAME_FRAME_TOL: f64 = 1e-9;

/// What the cell page shows.
pub struct CellViewInput<'a> {
    /// The page's title.
    pub title: String,
    /// Lines of text beside the view.
    pub summary: Vec<String>,
    /// The energy model with the strings as built.
    pub model: &'a EnergyModel,
    /// Its analysis.
    pub stability: &'a Stability,
    /// The pieces: where the anchors, covers and decor are; `None` where the cell cannot be cut.
    pub fabrication: Option<&'a Fabrication>,
    /// The layers' materials.
    pub fab: &'a FabricationSpec,
}

/// The cell's viewer data.
pub fn cell_scene(input: &CellViewInput) -> ViewerScene {
    let CellViewInput { model, stability, fabrication, .. } = input;
    let cell = model.cell();
    let pattern = Tessellation::cell();
    let vertex_count = pattern.vertex_count;

    let mut marked: Vec<(f64, String, &'static str)> = stability
        .stable_states
        .iter()
        .enumerate()
        .map(|(k, state)| {
            let label = if k == 0 { "expanded" } else { "reverted" };
            (state.point.s, format!("{label} (U = {:.4} N*mm)", state.energy), "stable")
        })
        .collect();
    if let Some(barrier) = &stability.barrier {
        marked.push((barrier.top.point.s, format!("barrier ({:.4} N*mm to cross)", barrier.forward), "barrier"));
    }
    marked.push((0.0, "psi_max (crease Y flat)".into(), "psi_max"));

    let (mut lo, mut hi) = (cell.reverted_s(), cell.rest_s());
    for (s, _, kind) in &marked {
        if *kind == "stable" {
            (lo, hi) = (lo.min(*s), hi.max(*s));
        }
    }
    let mut path: Vec<f64> = (0..=PATH_FRAMES).map(|k| hi + (lo - hi) * k as f64 / PATH_FRAMES as f64).collect();
    path.extend(marked.iter().map(|m| m.0));
    path.sort_by(|a, b| b.total_cmp(a));
    path.dedup_by(|p, q| (*p - *q).abs() < SAME_FRAME_TOL);

    let frames: Vec<Frame> = path
        .iter()
        .map(|&s| {
            let at = cell.at(s);
            let energy = model.at(s);
            let mut points: Vec<[f64; 3]> = Tessellation::cell_positions(cell, &at).iter().map(point).collect();
            if let Some(fabrication) = fabrication {
                points.extend(Panel::ALL.map(|panel| point(&fabrication.anchors.position(cell, &at, panel))));
            }
            Frame {
                s: value(s),
                length: value(at.length),
                width: value(at.width),
                energy: value(energy.energy),
                force: Some(value(model.force(s))),
                points,
                folds: pattern.creases.iter().map(|c| value(fold_angle(at.dihedral[c.crease.index()]))).collect(),
                stretch: pattern.strings.iter().map(|_| value(at.width / model.strings().rest_length)).collect(),
                parts: Vec::new(),
            }
        })
        .collect();
    let mut marks: Vec<Mark> = marked
        .into_iter()
        .map(|(s, label, kind)| Mark {
            label,
            kind,
            at: path.iter().position(|&p| (p - s).abs() < SAME_FRAME_TOL).expect("every mark is a frame"),
        })
        .collect();
    marks.sort_by_key(|mark| mark.at);

    let faces = pattern
        .panels
        .iter()
        .map(|face| {
            let layers = fabrication.map(|fabrication| &fabrication.panel_layers[face.panel.index()]);
            let fraction = |corners: &[[f64; 2]], lengths: [f64; 2]| {
                corners.iter().map(|&[u, v]| [value(u / lengths[0]), value(v / lengths[1])]).collect()
            };
            ViewFace {
                vertices: face.vertices.to_vec(),
                name: face.panel.name().into(),
                family: u8::from(matches!(face.panel, Panel::B1 | Panel::B2)),
                cover: layers.map(|layers| fraction(&layers.cover, layers.lengths)),
                decor: layers.map(|layers| fraction(&layers.decor, layers.lengths)),
            }
        })
        .collect();
    // A string ends at its panels' anchor holes, which follow the vertices in every frame, or
    // at the far corners where there are none.
    let strings = pattern
        .strings
        .iter()
        .map(|segment| ViewString {
            name: format!("{} string", segment.pair.name()),
            anchors: match fabrication {
                Some(_) => segment.pair.panels().map(|panel| vertex_count + panel.index()),
                None => segment.anchors,
            },
        })
        .collect();
    ViewerScene {
        title: input.title.clone(),
        kind: "cell",
        length_axis: CELL_LENGTH_AXIS,
        summary: input.summary.clone(),
        faces,
        creases: pattern.creases.iter().map(|c| c.vertices).collect(),
        strings,
        parts: Vec::new(),
        layers: fabrication.map(|_| LayerThicknesses::of(input.fab)),
        paths: vec![ViewPath { name: "expanded to reverted".into(), frames: (0..frames.len()).collect(), marks }],
        start_path: 0,
        frames,
    }
}
