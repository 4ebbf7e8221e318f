//! FOLD 1.2 (`NAME-nets.fold`): a sheet's nets as they are cut, a crease pattern of every base
//! piece side by side, for origami tools and for checking the cut against the assembled sheet
//! (`NAME-sheet.fold`).
//!
//! Each piece's panels are faces (counter-clockwise seen from the inner face, the face the base
//! shows); an engraved hinge is one edge, mountain or valley with the fold angle of the
//! assembled sheet at rest; every seam side and free edge is a boundary edge. Custom keys tie it
//! back: each face's panel label and piece, each edge's crease in `NAME-sheet.fold` and seam
//! number.

use super::fold::{assignment, fold_file, round};
use crate::layers::net::Net;
use crate::pattern::{CellPanel, Tessellation};
use serde_json::{Value, json};

/// Space between pieces laid side by side (mm).
const PIECE_GAP: f64 = 10.0;
/// Laid corners closer than this are one vertex (mm).
const SAME_VERTEX: f64 = 1e-6;

/// The nets of `pattern` as one crease-pattern FOLD file; `rest_fold_angles` are the assembled
/// sheet's at rest (degrees, FOLD's sign), one per crease.
pub fn write_net_fold(name: &str, pattern: &Tessellation, net: &Net, rest_fold_angles: &[f64]) -> Vec<u8> {
    let mut vertices: Vec<[f64; 2]> = Vec::new();
    let mut faces = Vec::new();
    let mut face_panels = Vec::new();
    let mut face_pieces = Vec::new();
    let mut edges: Vec<[usize; 2]> = Vec::new();
    let mut edge_data: Vec<(&'static str, f64, Value, Value)> = Vec::new();
    let mut offset = 0.0;
    for (index, piece) in net.pieces.iter().enumerate() {
        let first = vertices.len();
        let mut vertex_of = |x: f64, y: f64| {
            let at = [x + offset, y];
            match vertices[first..].iter().position(|v| (v[0] - at[0]).hypot(v[1] - at[1]) < SAME_VERTEX) {
                Some(k) => first + k,
                None => {
                    vertices.push(at);
                    vertices.len() - 1
                }
            }
        };
        for laid in &piece.panels {
            let ids = laid.corners.map(|c| vertex_of(c.x, c.y));
            let face = pattern.panels[laid.face];
            for k in 0..4 {
                let (a, b) = (ids[k], ids[(k + 1) % 4]);
                if edges.iter().any(|e| *e == [a, b] || *e == [b, a]) {
                    continue;
                }
                let ends = [face.vertices[k], face.vertices[(k + 1) % 4]];
                let crease =
                    pattern.creases.iter().position(|c| c.vertices == ends || c.vertices == [ends[1], ends[0]]);
                let seam = crease.and_then(|c| net.seams.iter().find(|s| s.crease == c)).map(|s| s.number);
                let hinge = crease.filter(|c| piece.hinges.contains(c));
                let data = match hinge {
                    Some(c) => (assignment(rest_fold_angles[c]), round(rest_fold_angles[c]), json!(c), Value::Null),
                    None => {
                        ("B", 0.0, crease.map_or(Value::Null, |c| json!(c)), seam.map_or(Value::Null, |n| json!(n)))
                    }
                };
                edges.push([a, b]);
                edge_data.push(data);
            }
            faces.push(ids);
            face_panels.push(CellPanel { cell: face.cell, panel: face.panel }.label(true));
            face_pieces.push(index);
        }
        let width = piece.panels.iter().flat_map(|p| p.corners).map(|c| c.x).fold(0.0, f64::max);
        offset += width + PIECE_GAP;
    }
    let file = json!({
        "frame_title": "the base pieces as cut, side by side",
        "frame_classes": ["creasePattern"],
        "frame_attributes": ["2D"],
        "frame_unit": "mm",
        "vertices_coords": vertices.iter().map(|v| v.map(round)).collect::<Vec<_>>(),
        "edges_vertices": edges,
        "edges_assignment": edge_data.iter().map(|d| d.0).collect::<Vec<_>>(),
        "edges_foldAngle": edge_data.iter().map(|d| d.1).collect::<Vec<_>>(),
        "faces_vertices": faces,
        "morphcut:faces_panel": face_panels,
        "morphcut:faces_piece": face_pieces,
        "morphcut:edges_crease": edge_data.iter().map(|d| d.2.clone()).collect::<Vec<_>>(),
        "morphcut:edges_seam": edge_data.iter().map(|d| d.3.clone()).collect::<Vec<_>>(),
    });
    let [rows, columns] = pattern.shape;
    fold_file(
        file,
        &format!("{name}: the nets of a {rows} x {columns} Morph origami-string sheet"),
        "creasePattern",
        Vec::new(),
    )
}
