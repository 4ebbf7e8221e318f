//! The pattern as a general description: vertices, panels as vertex lists, creases with the two
//! panels they join, the free edges, and the string segments with their two anchors, each
//! addressable by index. One cell is one instance of it; a sheet of cells is another constructor.
//!
//! The FOLD writer and the bar-and-hinge mesh read this description, so they share one vertex
//! numbering. The description is topology only: where the vertices are in a folded state comes
//! from the geometry ([`Tessellation::cell_positions`] for the cell).

use super::{CellVertices, Crease, MorphCell, Panel, PathPoint, StringPair};
use nalgebra::Point3;

/// One panel: its four corners, counter-clockwise seen from the inner face, starting at the
/// corner where its two creases meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PanelFace {
    /// Which of the cell's four panels it is (its sector angle and sides).
    pub panel: Panel,
    /// The corner at its creases' meeting point, the end of its first crease, its far corner, the
    /// end of its second crease.
    pub vertices: [usize; 4],
}

/// One crease: an edge two panels share.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CreaseEdge {
    /// Which of the cell's creases it is (its length and rest angle).
    pub crease: Crease,
    /// Its two end vertices.
    pub vertices: [usize; 2],
    /// The panels on either side: the one for which it is the second crease, then the one for
    /// which it is the first (counter-clockwise about its first vertex).
    pub panels: [usize; 2],
}

/// One string segment between two anchor vertices (far corners of panels).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StringSegment {
    /// Which pair of the cell it is.
    pub pair: StringPair,
    /// Its two anchors.
    pub anchors: [usize; 2],
}

/// A pattern of Morph panels.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tessellation {
    /// How many vertices.
    pub vertex_count: usize,
    /// The panels.
    pub panels: Vec<PanelFace>,
    /// The creases, each once.
    pub creases: Vec<CreaseEdge>,
    /// The free edges (of one panel only).
    pub boundary: Vec<[usize; 2]>,
    /// The string segments.
    pub strings: Vec<StringSegment>,
}

/// The cell's vertex numbering: O, then the crease ends in [`Crease::ALL`] order, then the far
/// corners in [`Panel::ALL`] order.
const CELL_VERTICES: usize = 9;

fn crease_end(crease: Crease) -> usize {
    1 + crease.index()
}

fn far_corner(panel: Panel) -> usize {
    5 + panel.index()
}

impl Tessellation {
    /// One cell: four panels around O, four creases from O, eight free edges, two strings.
    pub fn cell() -> Tessellation {
        let panels: Vec<PanelFace> = Panel::ALL
            .iter()
            .map(|&panel| {
                let [first, second] = panel.creases();
                PanelFace { panel, vertices: [0, crease_end(first), far_corner(panel), crease_end(second)] }
            })
            .collect();
        // Crease i is the first crease of panel i and the second of panel i − 1.
        let creases = Crease::ALL
            .iter()
            .map(|&crease| {
                let i = crease.index();
                CreaseEdge { crease, vertices: [0, crease_end(crease)], panels: [(i + 3) % 4, i] }
            })
            .collect();
        let boundary = panels
            .iter()
            .flat_map(|face| [[face.vertices[1], face.vertices[2]], [face.vertices[2], face.vertices[3]]])
            .collect();
        let strings = StringPair::ALL
            .iter()
            .map(|&pair| StringSegment { pair, anchors: pair.panels().map(far_corner) })
            .collect();
        Tessellation { vertex_count: CELL_VERTICES, panels, creases, boundary, strings }
    }

    /// The first crease of kind `crease`: for one cell, the crease itself.
    pub fn crease(&self, crease: Crease) -> &CreaseEdge {
        self.creases.iter().find(|edge| edge.crease == crease).expect("every kind of crease is in the pattern")
    }

    /// The crease between vertices `a` and `b`, either way round.
    pub fn crease_between(&self, a: usize, b: usize) -> Option<&CreaseEdge> {
        self.creases.iter().find(|edge| edge.vertices == [a, b] || edge.vertices == [b, a])
    }

    /// Where the cell's vertices are in the state `point` (mm), in [`Tessellation::cell`]'s
    /// numbering.
    pub fn cell_positions(cell: &MorphCell, point: &PathPoint) -> Vec<Point3<f64>> {
        let vertices = CellVertices::new(cell, point);
        std::iter::once(Point3::origin()).chain(vertices.crease_ends).chain(vertices.far_corners).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::deg_to_rad;

    #[test]
    fn every_panel_edge_is_a_crease_or_free_and_creases_join_their_panels() {
        let cell = Tessellation::cell();
        let mut edges = Vec::new();
        for (index, face) in cell.panels.iter().enumerate() {
            for k in 0..4 {
                let (a, b) = (face.vertices[k], face.vertices[(k + 1) % 4]);
                edges.push((a, b));
                if let Some(crease) = cell.crease_between(a, b) {
                    assert!(crease.panels.contains(&index), "{:?} borders panel {index}", crease.crease);
                } else {
                    assert!(cell.boundary.contains(&[a, b]) || cell.boundary.contains(&[b, a]), "({a}, {b}) is free");
                }
            }
        }
        assert_eq!(edges.len(), 2 * cell.creases.len() + cell.boundary.len(), "each crease twice, each free edge once");
    }

    #[test]
    fn positions_make_planar_parallelograms_and_strings_span_w() {
        let cell = MorphCell::new(deg_to_rad(60.0), deg_to_rad(45.0), 25.0, 20.0, deg_to_rad(60.0));
        let point = cell.at(0.3);
        let x = Tessellation::cell_positions(&cell, &point);
        let pattern = Tessellation::cell();
        for face in &pattern.panels {
            let [o, e1, f, e2] = face.vertices.map(|v| x[v]);
            assert!(((e1 - o) + (e2 - o) - (f - o)).norm() < 1e-12, "{:?} is a parallelogram", face.panel);
        }
        for segment in &pattern.strings {
            let [a, b] = segment.anchors.map(|v| x[v]);
            assert!(((b - a).norm() - point.width).abs() < 1e-12);
        }
    }
}
