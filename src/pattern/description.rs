//! The pattern as a general description: vertices, panels as vertex lists, creases with the two
//! panels they join, the free edges, and the string segments with their two anchors, each
//! addressable by index. One cell is a 1 × 1 sheet; a sheet of rows × columns cells is the same
//! constructor.
//!
//! ## Purpose and design
//!
//! Cells tile by translation (see [`super::sheet`]): the neighbour across the width is the cell
//! moved by c1 − c2, the next row the cell moved by X − Y. So a cell's c1 end is its right
//! neighbour's c2 end, its X end the next row's Y end, and each far corner is shared by the four
//! cells around it. Vertices are numbered as they are first met, cell by cell (row by row), each
//! cell's in the order O, the crease ends (X, c1, Y, c2), the far corners (A1, B1, B2, A2): a
//! 1 × 1 sheet is numbered as the cell always was. The FOLD writer and the bar-and-hinge mesh
//! read this description, so they share one numbering. It is topology only: where the vertices
//! are in a folded state comes from the geometry ([`super::sheet_positions`]).

use super::{Crease, MorphCell, Panel, PathPoint, StringPair};
use nalgebra::Point3;
use std::collections::HashMap;

/// A panel of a sheet, named by its cell and its place in the cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellPanel {
    /// The cell: row, column.
    pub cell: [usize; 2],
    /// Which of the cell's four panels.
    pub panel: Panel,
}

impl CellPanel {
    /// `panel` of the one cell (row 0, column 0).
    pub fn of_cell(panel: Panel) -> CellPanel {
        CellPanel { cell: [0, 0], panel }
    }

    /// Its label on cut pieces: the panel, with its row and column (1-based) on a sheet.
    pub fn label(&self, sheet: bool) -> String {
        if sheet {
            format!("R{}C{} {}", self.cell[0] + 1, self.cell[1] + 1, self.panel.name())
        } else {
            self.panel.name().to_string()
        }
    }
}

/// One panel: its four corners, counter-clockwise seen from the inner face, starting at the
/// corner where its two creases meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PanelFace {
    /// Which of a cell's four panels it is (its sector angle and sides).
    pub panel: Panel,
    /// The cell it belongs to: row, column.
    pub cell: [usize; 2],
    /// The corner at its creases' meeting point, the end of its first crease, its far corner, the
    /// end of its second crease.
    pub vertices: [usize; 4],
}

/// Where a crease lies in the sheet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CreasePlace {
    /// One of a cell's own four creases, at its central vertex.
    Within,
    /// Between two cells of a row (side by side across the width): parallel to X or Y.
    BetweenColumns,
    /// Between two rows: parallel to c1 or c2.
    BetweenRows,
}

/// One crease: an edge two panels share.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CreaseEdge {
    /// The cell crease it is, or is parallel to: its direction and length.
    pub crease: Crease,
    /// Where it lies.
    pub place: CreasePlace,
    /// Its two end vertices.
    pub vertices: [usize; 2],
    /// The panels on either side: the one in which it runs from its second vertex to its first
    /// counter-clockwise, then the one in which it runs from its first to its second.
    pub panels: [usize; 2],
}

/// One string segment between two anchor vertices (far corners of panels).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StringSegment {
    /// Which pair of its cell it is.
    pub pair: StringPair,
    /// The cell: row, column.
    pub cell: [usize; 2],
    /// Its two anchors.
    pub anchors: [usize; 2],
}

/// A pattern of Morph panels.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tessellation {
    /// Rows (along the cell length, the period X − Y) and columns (across the width, c1 − c2).
    pub shape: [usize; 2],
    /// How many vertices.
    pub vertex_count: usize,
    /// The panels, cell by cell, each cell's in [`Panel::ALL`] order.
    pub panels: Vec<PanelFace>,
    /// The creases, each once: every cell's own four, then those between cells.
    pub creases: Vec<CreaseEdge>,
    /// The free edges (of one panel only).
    pub boundary: Vec<[usize; 2]>,
    /// The string segments, cell by cell, front then rear.
    pub strings: Vec<StringSegment>,
    /// Each cell's nine vertices in [`CellVertex::ALL`] order, cells row by row.
    pub cell_vertices: Vec<[usize; 9]>,
}

/// A cell's vertices in the order they are numbered: O, the crease ends in [`Crease::ALL`]
/// order, the far corners in [`Panel::ALL`] order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellVertex {
    /// The central vertex.
    Origin,
    /// The far end of a crease.
    End(Crease),
    /// The far corner of a panel.
    Far(Panel),
}

impl CellVertex {
    /// All nine, in numbering order.
    pub const ALL: [CellVertex; 9] = [
        CellVertex::Origin,
        CellVertex::End(Crease::X),
        CellVertex::End(Crease::C1),
        CellVertex::End(Crease::Y),
        CellVertex::End(Crease::C2),
        CellVertex::Far(Panel::A1),
        CellVertex::Far(Panel::B1),
        CellVertex::Far(Panel::B2),
        CellVertex::Far(Panel::A2),
    ];
}

/// The lattice site a cell's vertex sits on, shared by the cells that meet there: rows of crease
/// ends along L, columns of crease ends across W, and far corners on both lattices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Site {
    Origin(usize, usize),
    RowEnd(usize, usize),
    ColumnEnd(usize, usize),
    Corner(usize, usize),
}

fn site([i, j]: [usize; 2], vertex: CellVertex) -> Site {
    match vertex {
        CellVertex::Origin => Site::Origin(i, j),
        CellVertex::End(Crease::X) => Site::RowEnd(i + 1, j),
        CellVertex::End(Crease::Y) => Site::RowEnd(i, j),
        CellVertex::End(Crease::C1) => Site::ColumnEnd(i, j + 1),
        CellVertex::End(Crease::C2) => Site::ColumnEnd(i, j),
        CellVertex::Far(Panel::A1) => Site::Corner(i + 1, j + 1),
        CellVertex::Far(Panel::A2) => Site::Corner(i + 1, j),
        CellVertex::Far(Panel::B1) => Site::Corner(i, j + 1),
        CellVertex::Far(Panel::B2) => Site::Corner(i, j),
    }
}

impl Tessellation {
    /// One cell: four panels around O, four creases from O, eight free edges, two strings.
    pub fn cell() -> Tessellation {
        Tessellation::sheet(1, 1)
    }

    /// A sheet of `rows` × `columns` cells (both at least 1).
    pub fn sheet(rows: usize, columns: usize) -> Tessellation {
        let mut index: HashMap<Site, usize> = HashMap::new();
        let mut vertex_of = |cell: [usize; 2], vertex: CellVertex| {
            let next = index.len();
            *index.entry(site(cell, vertex)).or_insert(next)
        };
        let rows = rows.max(1);
        let columns = columns.max(1);
        let cells: Vec<[usize; 2]> = (0..rows).flat_map(|i| (0..columns).map(move |j| [i, j])).collect();
        let mut numbered: Vec<[usize; 9]> = Vec::new();
        for &cell in &cells {
            numbered.push(CellVertex::ALL.map(|vertex| vertex_of(cell, vertex)));
        }
        let at = |k: usize, vertex: CellVertex| {
            numbered[k][CellVertex::ALL.iter().position(|v| *v == vertex).expect("one of the nine")]
        };
        let mut panels = Vec::new();
        let mut creases = Vec::new();
        let mut strings = Vec::new();
        for (k, &cell) in cells.iter().enumerate() {
            for panel in Panel::ALL {
                let [first, second] = panel.creases();
                let vertices = [
                    at(k, CellVertex::Origin),
                    at(k, CellVertex::End(first)),
                    at(k, CellVertex::Far(panel)),
                    at(k, CellVertex::End(second)),
                ];
                panels.push(PanelFace { panel, cell, vertices });
            }
            // Crease i is the first crease of panel i and the second of panel i − 1.
            for crease in Crease::ALL {
                let i = crease.index();
                let vertices = [at(k, CellVertex::Origin), at(k, CellVertex::End(crease))];
                creases.push(CreaseEdge {
                    crease,
                    place: CreasePlace::Within,
                    vertices,
                    panels: [4 * k + (i + 3) % 4, 4 * k + i],
                });
            }
            for pair in StringPair::ALL {
                let anchors = pair.panels().map(|panel| at(k, CellVertex::Far(panel)));
                strings.push(StringSegment { pair, cell, anchors });
            }
        }
        // Every far edge of a panel: a crease where two panels share it, a free edge otherwise.
        let mut far_edges: Vec<([usize; 2], usize, Crease)> = Vec::new();
        for (p, face) in panels.iter().enumerate() {
            let [first, second] = face.panel.creases();
            let v = face.vertices;
            far_edges.push(([v[1], v[2]], p, second));
            far_edges.push(([v[2], v[3]], p, first));
        }
        let mut boundary = Vec::new();
        for (n, &(edge, p, crease)) in far_edges.iter().enumerate() {
            let partner =
                far_edges.iter().enumerate().find(|(m, (other, _, _))| *m != n && *other == [edge[1], edge[0]]);
            match partner {
                None => boundary.push(edge),
                Some((m, &(_, q, _))) if m > n => {
                    let place = if panels[p].cell[0] == panels[q].cell[0] {
                        CreasePlace::BetweenColumns
                    } else {
                        CreasePlace::BetweenRows
                    };
                    // Panel p runs along the edge forwards, its partner q backwards.
                    creases.push(CreaseEdge { crease, place, vertices: edge, panels: [q, p] });
                }
                Some(_) => {}
            }
        }
        let vertex_count = index.len();
        Tessellation {
            shape: [rows, columns],
            vertex_count,
            panels,
            creases,
            boundary,
            strings,
            cell_vertices: numbered,
        }
    }

    /// The first crease of kind `crease`: for one cell, the crease itself.
    pub fn crease(&self, crease: Crease) -> &CreaseEdge {
        self.creases
            .iter()
            .find(|edge| edge.crease == crease && edge.place == CreasePlace::Within)
            .expect("every kind of crease is in the pattern")
    }

    /// The crease between vertices `a` and `b`, either way round.
    pub fn crease_between(&self, a: usize, b: usize) -> Option<&CreaseEdge> {
        self.creases.iter().find(|edge| edge.vertices == [a, b] || edge.vertices == [b, a])
    }

    /// The hinge of `crease` as the fold angle reads it, `[i, j, k, l]`: the crease j → k, with i
    /// on the panel that runs along it forwards and l on the other, so that the angle is the
    /// dihedral γ of the panels on the inner face (below π where the crease is a mountain of the
    /// rest cone, as the cell's dihedrals).
    pub fn hinge(&self, crease: &CreaseEdge) -> [usize; 4] {
        let [j, k] = crease.vertices;
        let after = |panel: usize, vertex: usize| {
            let v = self.panels[panel].vertices;
            let at = v.iter().position(|&x| x == vertex).expect("the crease's vertex is on its panel");
            v[(at + 1) % 4]
        };
        [after(crease.panels[1], k), j, k, after(crease.panels[0], j)]
    }

    /// Where the cell's vertices are in the state `point` (mm), in [`Tessellation::cell`]'s
    /// numbering.
    pub fn cell_positions(cell: &MorphCell, point: &PathPoint) -> Vec<Point3<f64>> {
        let vertices = super::CellVertices::new(cell, point);
        std::iter::once(Point3::origin()).chain(vertices.crease_ends).chain(vertices.far_corners).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::deg_to_rad;

    #[test]
    fn every_panel_edge_is_a_crease_or_free_and_creases_join_their_panels() {
        for (rows, columns) in [(1, 1), (2, 3), (4, 3)] {
            let sheet = Tessellation::sheet(rows, columns);
            let mut edges = Vec::new();
            for (index, face) in sheet.panels.iter().enumerate() {
                for k in 0..4 {
                    let (a, b) = (face.vertices[k], face.vertices[(k + 1) % 4]);
                    edges.push((a, b));
                    if let Some(crease) = sheet.crease_between(a, b) {
                        assert!(crease.panels.contains(&index), "{:?} borders panel {index}", crease.crease);
                    } else {
                        assert!(
                            sheet.boundary.contains(&[a, b]) || sheet.boundary.contains(&[b, a]),
                            "({a}, {b}) is free"
                        );
                    }
                }
            }
            assert_eq!(
                edges.len(),
                2 * sheet.creases.len() + sheet.boundary.len(),
                "each crease twice, each free edge once"
            );
            // The count of the module docs: 4 per cell, 2 per pair of neighbours in a row and in a column.
            let expected = 4 * rows * columns + 2 * rows * (columns - 1) + 2 * columns * (rows - 1);
            assert_eq!(sheet.creases.len(), expected, "{rows} x {columns}");
            let vertices = rows * columns + (rows + 1) * columns + rows * (columns + 1) + (rows + 1) * (columns + 1);
            assert_eq!(sheet.vertex_count, vertices);
        }
    }

    #[test]
    fn a_one_by_one_sheet_is_numbered_as_the_cell() {
        let cell = Tessellation::cell();
        assert_eq!(cell.vertex_count, 9);
        for (k, crease) in Crease::ALL.iter().enumerate() {
            assert_eq!(cell.creases[k].vertices, [0, 1 + k], "{crease:?}");
        }
        for (k, face) in cell.panels.iter().enumerate() {
            assert_eq!(face.vertices[2], 5 + k, "the far corner of {:?}", face.panel);
        }
        assert_eq!(cell.boundary.len(), 8);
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
        for crease in &pattern.creases {
            let [i, j, k, l] = pattern.hinge(crease).map(|v| x[v].coords);
            let angle = super::super::fold_angle(&i, &j, &k, &l).angle;
            assert!((angle - point.dihedral[crease.crease.index()]).abs() < 1e-12, "{:?}", crease.crease);
        }
    }
}
