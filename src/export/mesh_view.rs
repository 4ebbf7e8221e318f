//! A simulated state as a picture: the deformed mesh's triangles seen from above and in front
//! (the cell pictures' projection), far to near for painting, the α panels blue and the β
//! panels yellow, the cells on the reverted branch in darker shades. The simulation plot draws
//! a strip of them under its curves, so that a sheet's snaps can be seen where they happen.

use super::cell_view::{PANEL_FILLS, STRING_COLOR, project};
use super::picture::{Picture, Shape};
use crate::pattern::Panel;
use crate::simulation::{CellMesh, Increment, SimulationRun};
use nalgebra::Point3;

/// Fills of the α and β panels of a reverted cell: [`PANEL_FILLS`], darker.
pub const REVERTED_FILLS: [&str; 2] = ["#6fa3d8", "#dcbd4e"];

/// Opacity of the triangles' outlines: light, since most are the panels' own mesh lines.
const MESH_OUTLINE: f64 = 0.3;

/// The picture of `mesh` in the state `step`, captioned with its length and, on a sheet, its
/// rows' branches.
pub fn mesh_picture(mesh: &CellMesh, step: &Increment) -> Picture {
    let faces = &mesh.pattern.panels;
    let per_face = (mesh.triangles.len() / faces.len().max(1)).max(1);
    let columns = mesh.pattern.shape[1];
    let mut triangles: Vec<(f64, Shape)> = mesh
        .triangles
        .iter()
        .enumerate()
        .map(|(k, &(nodes, panel))| {
            let [row, column] = faces[k / per_face].cell;
            let reverted = step.reverted.get(row * columns + column).copied().unwrap_or(false);
            let kind = usize::from(!matches!(panel, Panel::A1 | Panel::A2));
            let fill = if reverted { REVERTED_FILLS[kind] } else { PANEL_FILLS[kind] };
            let seen = nodes.map(|n| project(&Point3::from(step.positions[n])));
            let depth = seen.iter().map(|(_, depth)| depth).sum::<f64>();
            (depth, Shape { corners: seen.iter().map(|(p, _)| *p).collect(), fill })
        })
        .collect();
    triangles.sort_by(|a, b| b.0.total_cmp(&a.0));
    Picture {
        caption: caption(mesh, step),
        shapes: triangles.into_iter().map(|(_, triangle)| triangle).collect(),
        outline: MESH_OUTLINE,
        lines: Vec::new(),
        line_color: STRING_COLOR,
    }
}

/// The length, then on a sheet the rows (from 1) that are reverted and those parted: "79.6 mm:
/// row 1 reverted", "68.7 mm: rows 2-4 reverted", "57.8 mm: all reverted", "95.3 mm: row 2: 1 of 3
/// cells". Short enough to stand over a fifth of the plot's width.
fn caption(mesh: &CellMesh, step: &Increment) -> String {
    let [rows, columns] = mesh.pattern.shape;
    let counts: Vec<usize> = step.reverted.chunks(columns).map(|row| row.iter().filter(|&&r| r).count()).collect();
    let reverted: Vec<usize> = (0..counts.len()).filter(|&row| counts[row] == columns).collect();
    let mut parts: Vec<String> = match reverted.len() {
        0 if rows * columns == 1 => vec!["expanded".into()],
        1 if rows * columns == 1 => vec!["reverted".into()],
        n if n == rows => vec!["all reverted".into()],
        0 if counts.iter().all(|&n| n == 0) => vec!["all expanded".into()],
        0 => Vec::new(),
        1 => vec![format!("row {} reverted", reverted[0] + 1)],
        _ => vec![format!("rows {} reverted", crate::report::row_numbers(&reverted))],
    };
    for (row, &n) in counts.iter().enumerate().filter(|&(_, &n)| n > 0 && n < columns) {
        parts.push(format!("row {}: {n} of {columns} cells", row + 1));
    }
    format!("{:.1} mm: {}", step.length, parts.join("; "))
}

/// Most frames drawn under a simulation's curves: more would be too small to read.
pub const MAX_PLOT_FRAMES: usize = 5;

/// The pictures of `run`'s frames for its plot: every one when they are at most
/// [`MAX_PLOT_FRAMES`], else that many, the first, the last and evenly between.
pub fn plot_frames(run: &SimulationRun) -> Vec<Picture> {
    let frames = &run.frames;
    let shown: Vec<usize> = if frames.len() <= MAX_PLOT_FRAMES {
        frames.clone()
    } else {
        (0..MAX_PLOT_FRAMES).map(|k| frames[k * (frames.len() - 1) / (MAX_PLOT_FRAMES - 1)]).collect()
    };
    shown.into_iter().filter_map(|n| run.increments.get(n)).map(|step| mesh_picture(&run.mesh, step)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Mesh;
    use crate::pattern::Tessellation;
    use crate::simulation::EffectEnergies;
    use nalgebra::Vector3;

    fn step(length: f64, reverted: Vec<bool>, nodes: usize) -> Increment {
        Increment {
            length,
            energies: EffectEnergies::default(),
            force: 0.0,
            stable: true,
            jumps: Vec::new(),
            positions: (0..nodes).map(|n| Vector3::new(n as f64, (n % 7) as f64, (n % 3) as f64)).collect(),
            reverted,
        }
    }

    /// A 3 × 2 sheet with row 1 reverted and one cell of row 3: one shape per triangle, the
    /// reverted cells' in the darker fills, and a caption naming both rows.
    #[test]
    fn a_sheet_frame_shades_the_reverted_cells_and_names_their_rows() {
        let pattern = Tessellation::sheet(3, 2);
        let mesh = CellMesh::of(pattern.clone(), &vec![Point3::origin(); pattern.vertex_count], Mesh::N5B8);
        let reverted = vec![true, true, false, false, false, true];
        let picture = mesh_picture(&mesh, &step(80.04, reverted, mesh.node_count));
        assert_eq!(picture.shapes.len(), mesh.triangles.len());
        let per_cell = mesh.triangles.len() / 6;
        let dark = picture.shapes.iter().filter(|shape| REVERTED_FILLS.contains(&shape.fill)).count();
        assert_eq!(dark, 3 * per_cell, "cells (0, 0), (0, 1) and (2, 1)");
        assert_eq!(picture.caption, "80.0 mm: row 1 reverted; row 3: 1 of 2 cells");
        let all = mesh_picture(&mesh, &step(50.0, vec![true; 6], mesh.node_count));
        assert_eq!(all.caption, "50.0 mm: all reverted");
        assert!(all.shapes.iter().all(|shape| REVERTED_FILLS.contains(&shape.fill)));
        assert_eq!(
            mesh_picture(&mesh, &step(120.0, vec![false; 6], mesh.node_count)).caption,
            "120.0 mm: all expanded"
        );
        let parted = mesh_picture(&mesh, &step(70.0, vec![false, true, false, false, false, false], mesh.node_count));
        assert_eq!(parted.caption, "70.0 mm: row 1: 1 of 2 cells");
    }
}
