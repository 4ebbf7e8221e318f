//! FOLD 1.2 (`NAME-sheet.fold`): the assembled sheet in its rest state, every row expanded, and
//! its stable states as frames, for origami tools such as Origami Simulator.
//!
//! Vertices are numbered as [`Tessellation::sheet`] numbers them; faces are the panels,
//! counter-clockwise seen from the inner face, as in the cell's file. A crease's fold angle is
//! `180° − γ` with γ the dihedral on the inner face, from the sheet's own vertices. Over
//! [`MAX_LISTED_FRAMES`] stable states, one frame stands for each level of equal energy.

use super::fold::{fold_angle, fold_file, folded_edges, round};
use crate::mechanics::{SheetAnalysis, SheetModel};
use crate::pattern::{Tessellation, sheet_positions};
use nalgebra::Point3;
use serde_json::{Value, json};

/// The most stable states written one frame each.
pub const MAX_LISTED_FRAMES: usize = 32;

/// The sheet's vertices with row i at s = `signs[i]`·t, and each crease's dihedral there (rad).
fn folded_sheet(model: &SheetModel, pattern: &Tessellation, signs: &[f64], t: f64) -> (Vec<Point3<f64>>, Vec<f64>) {
    let cell = model.cell();
    let rows: Vec<_> = signs.iter().map(|&sign| cell.at(sign * t)).collect();
    let (x, _) = sheet_positions(cell, pattern, &rows, signs);
    let dihedrals = pattern
        .creases
        .iter()
        .map(|crease| {
            let [i, j, k, l] = pattern.hinge(crease).map(|n| x[n].coords);
            crate::pattern::fold_angle(&i, &j, &k, &l).angle
        })
        .collect();
    (x, dihedrals)
}

/// Each crease's FOLD fold angle (degrees) in the sheet's rest state, every row expanded.
pub fn rest_fold_angles(model: &SheetModel, pattern: &Tessellation) -> Vec<f64> {
    let expanded = vec![1.0; pattern.shape[0]];
    folded_sheet(model, pattern, &expanded, model.cell().rest_s()).1.into_iter().map(fold_angle).collect()
}

/// The sheet with row i at s = `signs[i]`·t as a folded FOLD frame.
fn sheet_frame(model: &SheetModel, pattern: &Tessellation, signs: &[f64], t: f64, title: &str) -> Value {
    let (x, dihedrals) = folded_sheet(model, pattern, signs, t);
    let (edges, assignments, angles) = folded_edges(pattern, dihedrals.into_iter());
    let reverted: Vec<usize> = (0..signs.len()).filter(|&i| signs[i] < 0.0).collect();
    json!({
        "frame_title": title,
        "frame_classes": ["foldedForm"],
        "frame_attributes": ["3D", "manifold", "orientable"],
        "frame_unit": "mm",
        "vertices_coords": x.iter().map(|p| [p.x, p.y, p.z].map(round)).collect::<Vec<_>>(),
        "edges_vertices": edges,
        "edges_assignment": assignments,
        "edges_foldAngle": angles,
        "faces_vertices": pattern.panels.iter().map(|face| face.vertices).collect::<Vec<_>>(),
        "morphcut:faces_name": pattern.panels.iter().map(|face| face.panel.name()).collect::<Vec<_>>(),
        "morphcut:reverted_rows": reverted,
        "morphcut:path_parameter": round(t),
    })
}

/// The whole FOLD file of `model`'s sheet and its stable states (`analysis`).
pub fn write_sheet_fold(name: &str, model: &SheetModel, analysis: &SheetAnalysis) -> Vec<u8> {
    let [rows, columns] = model.shape();
    let pattern = Tessellation::sheet(rows, columns);
    let expanded = vec![1.0; rows];
    let file = sheet_frame(model, &pattern, &expanded, model.cell().rest_s(), "rest state, every row expanded");
    let frames = analysis
        .shown_states(MAX_LISTED_FRAMES)
        .into_iter()
        .map(|k| {
            let state = &analysis.states[k];
            let signs: Vec<f64> =
                (0..rows).map(|i| if state.reverted_rows.contains(&i) { -1.0 } else { 1.0 }).collect();
            let title = format!("stable state {}, U = {:.6} N*mm", k + 1, state.energy);
            let mut frame = sheet_frame(model, &pattern, &signs, state.t, &title);
            frame["frame_inherit"] = json!(false);
            frame["morphcut:state"] = json!(k);
            frame
        })
        .collect();
    fold_file(file, &format!("{name}: {rows} x {columns} Morph origami-string sheet"), "singleModel", frames)
}
