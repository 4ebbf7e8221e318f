//! FOLD 1.2 (`cell.fold`): the assembled cell for origami tools such as Origami Simulator.
//!
//! The file's own frame is the cell at rest as a `foldedForm` in mm; `file_frames` holds the
//! base pieces' crease pattern and the cell at ψmax and in the reverted state. Faces are the
//! four panels, counter-clockwise seen from the cell's inner face (from +z at rest); fold angles
//! are `180° − γ`, positive for valleys and negative for mountains, as FOLD defines them.

use crate::layers::{AnchorPlan, FlatPanel};
use crate::pattern::{MorphCell, Panel, PathPoint, StringPair, Tessellation};
use crate::units::rad_to_deg;
use serde_json::{Value, json};

/// Decimal places of FOLD coordinates and angles (mm, degrees): 1 nm.
const FOLD_DECIMALS: i32 = 6;

pub(super) fn round(value: f64) -> f64 {
    super::round_to(value, FOLD_DECIMALS)
}

/// FOLD's fold angle for an interior dihedral `gamma` (rad): `180° − γ` in degrees.
pub fn fold_angle(gamma: f64) -> f64 {
    180.0 - rad_to_deg(gamma)
}

pub(super) fn assignment(angle: f64) -> &'static str {
    if angle > 0.0 {
        "V"
    } else if angle < 0.0 {
        "M"
    } else {
        "F"
    }
}

/// The edges of a folded `pattern`: its creases, each with its dihedral from `dihedrals` (rad, in
/// the creases' order) as a fold angle and assignment, then its boundary.
pub(super) fn folded_edges(
    pattern: &Tessellation,
    dihedrals: impl Iterator<Item = f64>,
) -> (Vec<[usize; 2]>, Vec<&'static str>, Vec<f64>) {
    let mut edges = Vec::new();
    let mut assignments = Vec::new();
    let mut angles = Vec::new();
    for (crease, dihedral) in pattern.creases.iter().zip(dihedrals) {
        let angle = fold_angle(dihedral);
        edges.push(crease.vertices);
        assignments.push(assignment(angle));
        angles.push(round(angle));
    }
    for &edge in &pattern.boundary {
        edges.push(edge);
        assignments.push("B");
        angles.push(0.0);
    }
    (edges, assignments, angles)
}

/// A folded state of the cell as a FOLD frame.
fn folded_frame(cell: &MorphCell, point: &PathPoint, title: &str, anchors: &AnchorPlan) -> Value {
    let pattern = Tessellation::cell();
    let coords: Vec<[f64; 3]> = Tessellation::cell_positions(cell, point).iter().map(|p| [p.x, p.y, p.z]).collect();
    let (edges, assignments, angles) =
        folded_edges(&pattern, pattern.creases.iter().map(|crease| point.dihedral[crease.crease.index()]));
    let faces: Vec<[usize; 4]> = pattern.panels.iter().map(|face| face.vertices).collect();
    // The anchor holes, inset from the far corners along both panel edges.
    let anchor_coords: Vec<[f64; 3]> = Panel::ALL
        .iter()
        .map(|&panel| {
            let p = anchors.position(cell, point, panel);
            [p.x, p.y, p.z]
        })
        .collect();
    json!({
        "frame_title": title,
        "frame_classes": ["foldedForm"],
        "frame_attributes": ["3D", "manifold", "orientable"],
        "frame_unit": "mm",
        "vertices_coords": coords.iter().map(|c| c.map(round)).collect::<Vec<_>>(),
        "edges_vertices": edges,
        "edges_assignment": assignments,
        "edges_foldAngle": angles,
        "faces_vertices": faces,
        "morphcut:faces_name": pattern.panels.iter().map(|face| face.panel.name()).collect::<Vec<_>>(),
        "morphcut:edges_crease": pattern.creases.iter().map(|edge| edge.crease.name()).collect::<Vec<_>>(),
        "morphcut:anchors_coords": anchor_coords.iter().map(|c| c.map(round)).collect::<Vec<_>>(),
        "morphcut:anchors_panel": Panel::ALL.map(|p| p.name()),
        "morphcut:strings_anchors": StringPair::ALL.map(|pair| pair.panels().map(Panel::index)),
        "morphcut:strings_name": StringPair::ALL.map(StringPair::name),
        "morphcut:path_parameter": round(point.s),
        "morphcut:length": round(point.length),
        "morphcut:width": round(point.width),
    })
}

/// The base pieces laid flat, with their creases' fold angles at rest.
fn crease_pattern(fans: &[Vec<FlatPanel>], rest: &PathPoint) -> Value {
    let mut coords: Vec<[f64; 2]> = Vec::new();
    let mut edges: Vec<[usize; 2]> = Vec::new();
    let mut assignments = Vec::new();
    let mut angles = Vec::new();
    let mut faces: Vec<[usize; 4]> = Vec::new();
    let mut names = Vec::new();
    for fan in fans {
        let origin = coords.len();
        coords.push([fan[0].origin.x, fan[0].origin.y]);
        let mut previous_end = None;
        for (k, flat) in fan.iter().enumerate() {
            let first_end = match previous_end {
                Some(index) => index,
                None => {
                    let p = flat.point(flat.lengths[0], 0.0);
                    coords.push([p.x, p.y]);
                    edges.push([origin, coords.len() - 1]);
                    assignments.push("B");
                    angles.push(0.0);
                    coords.len() - 1
                }
            };
            let far = flat.point(flat.lengths[0], flat.lengths[1]);
            coords.push([far.x, far.y]);
            let far_index = coords.len() - 1;
            let second = flat.point(0.0, flat.lengths[1]);
            coords.push([second.x, second.y]);
            let second_index = coords.len() - 1;
            edges.push([first_end, far_index]);
            edges.push([far_index, second_index]);
            assignments.extend(["B", "B"]);
            angles.extend([0.0, 0.0]);
            let closing = k + 1 == fan.len();
            let crease = flat.panel.creases()[1];
            let angle = fold_angle(rest.dihedral[crease.index()]);
            edges.push([origin, second_index]);
            assignments.push(if closing { "B" } else { assignment(angle) });
            angles.push(if closing { 0.0 } else { round(angle) });
            faces.push([origin, first_end, far_index, second_index]);
            names.push(flat.panel.name());
            previous_end = Some(second_index);
        }
    }
    json!({
        "frame_title": "base pieces, flat (the crease pattern; seams are boundary edges)",
        "frame_classes": ["creasePattern"],
        "frame_attributes": ["2D"],
        "frame_unit": "mm",
        "frame_inherit": false,
        "vertices_coords": coords.iter().map(|c| c.map(round)).collect::<Vec<_>>(),
        "edges_vertices": edges,
        "edges_assignment": assignments,
        "edges_foldAngle": angles,
        "faces_vertices": faces,
        "morphcut:faces_name": names,
    })
}

/// The whole FOLD file for `cell`, with its base `fans` and string `anchors`.
pub fn write_fold(name: &str, cell: &MorphCell, fans: &[Vec<FlatPanel>], anchors: &AnchorPlan) -> Vec<u8> {
    let rest = cell.at(cell.rest_s());
    let file = folded_frame(cell, &rest, "rest state", anchors);
    let mut frames = vec![crease_pattern(fans, &rest)];
    for (s, title) in [(0.0, "psi_max: crease Y flat"), (cell.reverted_s(), "reverted state")] {
        let mut frame = folded_frame(cell, &cell.at(s), title, anchors);
        frame["frame_inherit"] = json!(false);
        frames.push(frame);
    }
    fold_file(file, &format!("{name}: Morph origami-string cell"), "singleModel", frames)
}

/// A FOLD 1.2 file's bytes: its own frame `file` with the file metadata and the further `frames`.
pub(super) fn fold_file(mut file: Value, title: &str, class: &str, frames: Vec<Value>) -> Vec<u8> {
    let header = json!({
        "file_spec": 1.2,
        "file_creator": "morphcut",
        "file_author": "morphcut",
        "file_title": title,
        "file_classes": [class],
        "file_frames": frames,
    });
    for (key, value) in header.as_object().expect("an object") {
        file[key] = value.clone();
    }
    let mut bytes = serde_json::to_vec_pretty(&file).expect("FOLD serialises");
    bytes.push(b'\n');
    bytes
}
