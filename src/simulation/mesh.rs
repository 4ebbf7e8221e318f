//! The bar-and-hinge mesh of one cell: nodes, triangles, edges and hinges, with what each
//! edge and hinge is (a crease, a panel's boundary or a panel's inside). The nodes are the
//! pattern description's vertices ([`Tessellation`]), then, for N5B8, one centre per panel.

use crate::design::Mesh;
use crate::pattern::{Crease, CreasePlace, MorphCell, Panel, PathPoint, Tessellation, fold_angle};
use nalgebra::{Point3, Vector3};
use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

/// What a mesh edge is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeKind {
    /// One of the four creases, from O to its far end.
    Crease(Crease),
    /// A free edge of a panel.
    Boundary,
    /// An edge inside a panel (a spoke of N5B8 or the diagonal of N4B5).
    Interior,
}

/// A straight edge between two nodes; every edge carries a panel bar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshEdge {
    /// Its end nodes.
    pub nodes: [usize; 2],
    /// What it is.
    pub kind: EdgeKind,
}

/// An edge shared by two triangles: the hinge j→k between triangles (i, j, k) and (k, j, l).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshHinge {
    /// Nodes i, j, k, l.
    pub nodes: [usize; 4],
    /// A crease (between two panels) or a panel's interior edge.
    pub kind: EdgeKind,
}

/// The mesh of one cell.
#[derive(Debug, Clone, PartialEq)]
pub struct CellMesh {
    /// The discretisation.
    pub scheme: Mesh,
    /// The pattern it meshes: its vertices are the first nodes.
    pub pattern: Tessellation,
    /// Node count.
    pub node_count: usize,
    /// Triangles, counter-clockwise seen from above, with their panel: face by face in the
    /// pattern's order, the same number for each.
    pub triangles: Vec<([usize; 3], Panel)>,
    /// Every triangle edge once.
    pub edges: Vec<MeshEdge>,
    /// Every edge shared by two triangles.
    pub hinges: Vec<MeshHinge>,
}

impl CellMesh {
    /// The mesh of the cell's four panels split by `scheme`. The triangle split of N4B5 follows
    /// the shorter diagonal in the rest state of `cell`.
    pub fn new(cell: &MorphCell, scheme: Mesh) -> Self {
        CellMesh::of(Tessellation::cell(), &Tessellation::cell_positions(cell, &cell.at(cell.rest_s())), scheme)
    }

    /// The mesh of any pattern, a cell or a sheet, with its vertices at `rest` (mm): every panel
    /// split by `scheme`, N4B5 along the panel's shorter diagonal there. Shared vertices are
    /// shared nodes, so the creases between cells are hinges like the cells' own.
    pub fn of(pattern: Tessellation, rest: &[Point3<f64>], scheme: Mesh) -> Self {
        let mut triangles = Vec::new();
        for (k, face) in pattern.panels.iter().enumerate() {
            let [o, e1, f, e2] = face.vertices;
            let panel = face.panel;
            match scheme {
                Mesh::N5B8 => {
                    let c = pattern.vertex_count + k;
                    triangles.extend([[o, e1, c], [e1, f, c], [f, e2, c], [e2, o, c]].map(|t| (t, panel)));
                }
                Mesh::N4B5 => {
                    if (rest[e1] - rest[e2]).norm() <= (rest[o] - rest[f]).norm() {
                        triangles.extend([[o, e1, e2], [e1, f, e2]].map(|t| (t, panel)));
                    } else {
                        triangles.extend([[o, e1, f], [o, f, e2]].map(|t| (t, panel)));
                    }
                }
            }
        }
        let node_count = match scheme {
            Mesh::N5B8 => pattern.vertex_count + pattern.panels.len(),
            Mesh::N4B5 => pattern.vertex_count,
        };

        // Each directed edge (a → b) with the triangle's third node; a shared edge appears once in
        // each direction because the triangles are consistently oriented.
        let mut directed: BTreeMap<(usize, usize), (usize, Panel)> = BTreeMap::new();
        for &([p, q, r], panel) in &triangles {
            for (a, b, opposite) in [(p, q, r), (q, r, p), (r, p, q)] {
                directed.insert((a, b), (opposite, panel));
            }
        }
        let mut edges = Vec::new();
        let mut hinges = Vec::new();
        for (&(j, k), &(i, panel)) in &directed {
            match directed.get(&(k, j)) {
                Some(&(l, other_panel)) => {
                    if j < k {
                        let kind = match pattern.crease_between(j, k) {
                            Some(edge) => EdgeKind::Crease(edge.crease),
                            None => {
                                debug_assert_eq!(panel, other_panel, "only creases join two panels");
                                EdgeKind::Interior
                            }
                        };
                        edges.push(MeshEdge { nodes: [j, k], kind });
                        hinges.push(MeshHinge { nodes: [i, j, k, l], kind });
                    }
                }
                None => edges.push(MeshEdge { nodes: [j, k], kind: EdgeKind::Boundary }),
            }
        }
        CellMesh { scheme, pattern, node_count, triangles, edges, hinges }
    }

    /// Node positions (mm) of the rigid cell in the state `point`; centre nodes at the panels'
    /// centroids.
    pub fn rigid_positions(&self, cell: &MorphCell, point: &PathPoint) -> Vec<Vector3<f64>> {
        self.node_positions(&Tessellation::cell_positions(cell, point))
    }

    /// Node positions (mm) for the pattern's vertices at `vertices`; centre nodes at the panels'
    /// centroids.
    pub fn node_positions(&self, vertices: &[Point3<f64>]) -> Vec<Vector3<f64>> {
        let mut x: Vec<Vector3<f64>> = vertices.iter().map(|p| p.coords).collect();
        if self.scheme == Mesh::N5B8 {
            let centres: Vec<Vector3<f64>> = self
                .pattern
                .panels
                .iter()
                .map(|face| face.vertices.iter().map(|&v| x[v]).sum::<Vector3<f64>>() / 4.0)
                .collect();
            x.extend(centres);
        }
        x
    }

    /// Every cell's crease Y dihedral γ3 at `positions` (rad), row by row.
    pub fn y_dihedrals(&self, positions: &[Vector3<f64>]) -> Vec<f64> {
        self.pattern
            .creases
            .iter()
            .filter(|edge| edge.crease == Crease::Y && edge.place == CreasePlace::Within)
            .map(|edge| {
                let [i, j, k, l] = self.pattern.hinge(edge).map(|vertex| &positions[vertex]);
                fold_angle(i, j, k, l).angle
            })
            .collect()
    }

    /// Which cells are reverted at `positions`, row by row: those whose crease Y has turned past
    /// flat. γ3 is below π at rest and monotonic along the path (π at ψ_max), so it tells the
    /// branch of a compliant cell as it does of a rigid one.
    pub fn reverted_cells(&self, positions: &[Vector3<f64>]) -> Vec<bool> {
        self.y_dihedrals(positions).into_iter().map(|dihedral| dihedral > PI).collect()
    }

    /// How many creases are within `within` (rad) of folding flat at `positions` (θ within it of
    /// 0 or 2π): their panels lie on each other, where only a contact law keeps them apart.
    pub fn creases_folded_flat(&self, positions: &[Vector3<f64>], within: f64) -> usize {
        self.crease_hinges()
            .filter(|hinge| {
                let [i, j, k, l] = hinge.nodes.map(|node| &positions[node]);
                let angle = fold_angle(i, j, k, l).angle;
                angle.min(TAU - angle) < within
            })
            .count()
    }

    /// The hinges on creases, between two panels.
    pub fn crease_hinges(&self) -> impl Iterator<Item = &MeshHinge> {
        self.hinges.iter().filter(|hinge| matches!(hinge.kind, EdgeKind::Crease(_)))
    }

    /// The index in the pattern's [`Tessellation::creases`] of the crease `hinge` lies on, if it
    /// lies on one. Pattern vertices are the mesh's first nodes.
    pub fn pattern_crease(&self, hinge: &MeshHinge) -> Option<usize> {
        let [_, j, k, _] = hinge.nodes;
        self.pattern.creases.iter().position(|edge| edge.vertices == [j, k] || edge.vertices == [k, j])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;

    fn count(mesh: &CellMesh, kind: fn(&EdgeKind) -> bool) -> (usize, usize) {
        (mesh.edges.iter().filter(|e| kind(&e.kind)).count(), mesh.hinges.iter().filter(|h| kind(&h.kind)).count())
    }

    #[test]
    fn n5b8_has_five_nodes_and_eight_bars_per_panel() {
        let cell = MorphCell::of(Design::default_design().pattern());
        let mesh = CellMesh::new(&cell, Mesh::N5B8);
        assert_eq!((mesh.node_count, mesh.triangles.len(), mesh.edges.len()), (13, 16, 28));
        assert_eq!(count(&mesh, |k| matches!(k, EdgeKind::Crease(_))), (4, 4));
        assert_eq!(count(&mesh, |k| *k == EdgeKind::Interior), (16, 16));
        assert_eq!(count(&mesh, |k| *k == EdgeKind::Boundary), (8, 0));
    }

    #[test]
    fn n4b5_has_four_nodes_and_five_bars_per_panel() {
        let cell = MorphCell::of(Design::default_design().pattern());
        let mesh = CellMesh::new(&cell, Mesh::N4B5);
        assert_eq!((mesh.node_count, mesh.triangles.len(), mesh.edges.len()), (9, 8, 16));
        assert_eq!(count(&mesh, |k| *k == EdgeKind::Interior), (4, 4));
    }

    /// Each cell of a sheet placed in its row's state reads as that row's branch, on every
    /// pattern of three rows, near ψ_max and far from it.
    #[test]
    fn reverted_cells_are_the_rows_on_the_reverted_branch() {
        let cell = MorphCell::of(Design::default_design().pattern());
        let pattern = Tessellation::sheet(3, 2);
        let mesh = CellMesh::of(pattern.clone(), &vec![Point3::origin(); pattern.vertex_count], Mesh::N5B8);
        for bits in 0..8u32 {
            let signs: Vec<f64> = (0..3).map(|i| if bits >> i & 1 == 1 { -1.0 } else { 1.0 }).collect();
            for t in [1e-3, 0.2, cell.rest_s()] {
                let rows: Vec<PathPoint> = signs.iter().map(|sign| cell.at(sign * t)).collect();
                let (vertices, _) = crate::pattern::sheet_positions(&cell, &pattern, &rows, &signs);
                let expected: Vec<bool> = signs.iter().flat_map(|&sign| [sign < 0.0; 2]).collect();
                assert_eq!(mesh.reverted_cells(&mesh.node_positions(&vertices)), expected, "{signs:?} at t = {t}");
            }
        }
    }

    #[test]
    fn crease_hinges_measure_the_rigid_dihedrals_on_one_side() {
        let cell = MorphCell::of(Design::default_design().pattern());
        for scheme in [Mesh::N5B8, Mesh::N4B5] {
            let mesh = CellMesh::new(&cell, scheme);
            for s in [cell.rest_s(), 0.1, 0.0, cell.reverted_s()] {
                let point = cell.at(s);
                let x = mesh.rigid_positions(&cell, &point);
                for hinge in &mesh.hinges {
                    let [i, j, k, l] = hinge.nodes;
                    let angle = super::super::fold_angle(&x[i], &x[j], &x[k], &x[l]).angle;
                    match hinge.kind {
                        // Every crease is measured from the same side: the fold angle is γ.
                        EdgeKind::Crease(crease) => {
                            let dihedral = point.dihedral[crease.index()];
                            assert!(
                                (angle - dihedral).abs() < 1e-12,
                                "{scheme:?} crease {} at s = {s}: {angle} vs {dihedral}",
                                crease.name()
                            );
                        }
                        _ => assert!((angle - std::f64::consts::PI).abs() < 1e-12, "panels stay flat"),
                    }
                }
            }
        }
    }

    /// On a sheet every crease hinge lies on one crease of the pattern, each crease carries one
    /// hinge, and the hinge measures the crease's dihedral as [`Tessellation::hinge`] reads it,
    /// in every branch pattern (what the covers' stops and approaches rely on); a cell's creases
    /// are in [`Crease::ALL`] order, as its scene's cover sections.
    #[test]
    fn a_sheets_crease_hinges_measure_their_creases_as_the_pattern_reads_them() {
        let cell = MorphCell::of(Design::default_design().pattern());
        let cell_kinds: Vec<Crease> = Tessellation::cell().creases.iter().map(|edge| edge.crease).collect();
        assert_eq!(cell_kinds, Crease::ALL);
        let pattern = Tessellation::sheet(3, 2);
        for scheme in [Mesh::N5B8, Mesh::N4B5] {
            let rest = vec![cell.at(cell.rest_s()); 3];
            let (at_rest, _) = crate::pattern::sheet_positions(&cell, &pattern, &rest, &[1.0; 3]);
            let mesh = CellMesh::of(pattern.clone(), &at_rest, scheme);
            let mut hinges_on = vec![0; pattern.creases.len()];
            for hinge in mesh.crease_hinges() {
                hinges_on[mesh.pattern_crease(hinge).expect("a crease hinge is on a crease")] += 1;
            }
            assert!(hinges_on.iter().all(|&n| n == 1), "{scheme:?}: {hinges_on:?}");
            for signs in [[1.0, 1.0, 1.0], [-1.0, 1.0, -1.0], [1.0, -1.0, -1.0]] {
                let rows: Vec<PathPoint> = signs.iter().map(|sign| cell.at(sign * 0.3)).collect();
                let (vertices, _) = crate::pattern::sheet_positions(&cell, &pattern, &rows, &signs);
                let x = mesh.node_positions(&vertices);
                for hinge in mesh.crease_hinges() {
                    let edge = &pattern.creases[mesh.pattern_crease(hinge).unwrap()];
                    let [i, j, k, l] = hinge.nodes.map(|node| &x[node]);
                    let [pi, pj, pk, pl] = pattern.hinge(edge).map(|vertex| &x[vertex]);
                    let (mesh_angle, pattern_angle) = (fold_angle(i, j, k, l).angle, fold_angle(pi, pj, pk, pl).angle);
                    assert!(
                        (mesh_angle - pattern_angle).abs() < 1e-12,
                        "{scheme:?} {signs:?} {edge:?}: {mesh_angle} against {pattern_angle}"
                    );
                }
            }
        }
    }

    /// A crease folded to within the angle of flat, either way, is counted; one short of it is
    /// not, nor is any crease of the cell at rest. The crease's wing node `l` (a panel centre of
    /// N5B8, which no other crease hinge on that panel's side shares as `l`) is turned about the
    /// axis to `i`'s side.
    #[test]
    fn creases_folded_flat_are_those_within_the_angle_of_folding_flat() {
        use nalgebra::{Rotation3, Unit};
        let cell = MorphCell::of(Design::default_design().pattern());
        let mesh = CellMesh::new(&cell, Mesh::N5B8);
        let rest = mesh.rigid_positions(&cell, &cell.at(cell.rest_s()));
        let within = 5f64.to_radians();
        assert_eq!(mesh.creases_folded_flat(&rest, within), 0);
        assert_eq!(mesh.crease_hinges().count(), 4);
        for hinge in mesh.crease_hinges() {
            let [i, j, k, l] = hinge.nodes;
            let axis = Unit::new_normalize(rest[k] - rest[j]);
            let folded = |angle: f64| {
                let mut x = rest.clone();
                x[l] = rest[j] + Rotation3::from_axis_angle(&axis, angle) * (rest[i] - rest[j]);
                let theta = fold_angle(&x[i], &x[j], &x[k], &x[l]).angle;
                (theta.min(TAU - theta), mesh.creases_folded_flat(&x, within))
            };
            for side in [1.0, -1.0] {
                let (near, count) = folded(side * 4f64.to_radians());
                assert!((near - 4f64.to_radians()).abs() < 1e-9, "{near}");
                assert_eq!(count, 1, "{hinge:?} folded to 4° of flat");
                let (near, count) = folded(side * 6f64.to_radians());
                assert!((near - 6f64.to_radians()).abs() < 1e-9, "{near}");
                assert_eq!(count, 0, "{hinge:?} folded to 6° of flat");
            }
        }
    }
}
