//! Whether panels that share no crease pass through each other: the bar-and-hinge model has no
//! contact between them (only a crease's fold hinge resists its two panels folding onto each
//! other), so a state where one panel's mid-surface crosses another's is not one a real sheet
//! can reach, and the run says so rather than report it as an answer.
//!
//! Two triangles of panels that share at most a vertex are tested. Where they share none, they
//! cross when an edge of one pierces the other. Where they share a vertex v, their intersection,
//! if more than v, is a segment from v whose far end lies on an edge of one of them; an edge
//! from v meets the other triangle's plane only at v (unless the two are coplanar, which no
//! crossing state is), so only the edges opposite v need testing. Triangles are paired by their
//! bounding boxes first, binned on a grid.

use super::mesh::CellMesh;
use nalgebra::Vector3;
use std::collections::HashMap;

/// A signed volume counts as non-zero only beyond this fraction of the cube of the mesh's
/// longest edge: panels that touch, as at a shared vertex, do not cross by round-off.
const VOLUME_ROUND_OFF: f64 = 1e-12;

/// The panels of every pair of triangles, of panels that share no crease, that cross each other
/// at `positions` (mm): a pair of panels (the lower index first) per pair of triangles.
pub fn panel_crossings(mesh: &CellMesh, positions: &[Vector3<f64>]) -> Vec<[usize; 2]> {
    let per_panel = mesh.triangles.len() / mesh.pattern.panels.len().max(1);
    let panel_of = |triangle: usize| triangle / per_panel.max(1);
    let longest =
        mesh.edges.iter().map(|edge| (positions[edge.nodes[0]] - positions[edge.nodes[1]]).norm()).fold(0.0, f64::max);
    let round_off = VOLUME_ROUND_OFF * longest.powi(3);
    let boxes: Vec<([f64; 3], [f64; 3])> = mesh.triangles.iter().map(|(t, _)| bounding_box(t, positions)).collect();
    let mut crossings = Vec::new();
    for (first, second) in overlapping_boxes(&boxes) {
        let (p, q) = (panel_of(first), panel_of(second));
        if p == q || share_a_crease(mesh, p, q) {
            continue;
        }
        if triangles_cross(mesh.triangles[first].0, mesh.triangles[second].0, positions, round_off) {
            crossings.push([p.min(q), p.max(q)]);
        }
    }
    crossings
}

/// Whether panels `p` and `q` of the pattern share two vertices: a crease.
fn share_a_crease(mesh: &CellMesh, p: usize, q: usize) -> bool {
    let [first, second] = [p, q].map(|k| mesh.pattern.panels[k].vertices);
    first.iter().filter(|v| second.contains(v)).count() >= 2
}

/// Every pair of `boxes` (lowest and highest corners, mm) that overlap, each once: the boxes
/// are binned on a grid in x and y as wide as the widest box, so that each spans at most two bins
/// a side, and a pair is taken in the one bin that holds the lowest corner of its overlap.
fn overlapping_boxes(boxes: &[([f64; 3], [f64; 3])]) -> Vec<(usize, usize)> {
    let widest = boxes.iter().flat_map(|(low, high)| [high[0] - low[0], high[1] - low[1]]).fold(0.0, f64::max);
    let bin_size = if widest > 0.0 { widest } else { 1.0 };
    let bin = |x: f64| (x / bin_size).floor() as i64;
    let mut bins: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (k, (low, high)) in boxes.iter().enumerate() {
        for i in bin(low[0])..=bin(high[0]) {
            for j in bin(low[1])..=bin(high[1]) {
                bins.entry((i, j)).or_default().push(k);
            }
        }
    }
    let mut pairs = Vec::new();
    for (&(i, j), members) in &bins {
        for (n, &first) in members.iter().enumerate() {
            for &second in &members[n + 1..] {
                let (a, b) = (&boxes[first], &boxes[second]);
                if (0..3).any(|axis| a.0[axis] > b.1[axis] || b.0[axis] > a.1[axis]) {
                    continue;
                }
                if (bin(a.0[0].max(b.0[0])), bin(a.0[1].max(b.0[1]))) == (i, j) {
                    pairs.push((first.min(second), first.max(second)));
                }
            }
        }
    }
    pairs
}

fn bounding_box(triangle: &[usize; 3], positions: &[Vector3<f64>]) -> ([f64; 3], [f64; 3]) {
    let mut low = [f64::INFINITY; 3];
    let mut high = [f64::NEG_INFINITY; 3];
    for &node in triangle {
        for axis in 0..3 {
            low[axis] = low[axis].min(positions[node][axis]);
            high[axis] = high[axis].max(positions[node][axis]);
        }
    }
    (low, high)
}

/// Whether triangles `first` and `second` (node indices into `positions`, sharing at most one
/// node) cross beyond a shared node, signed volumes below `round_off` (mm³) counting as zero.
fn triangles_cross(first: [usize; 3], second: [usize; 3], positions: &[Vector3<f64>], round_off: f64) -> bool {
    let mut shared = first.iter().copied().filter(|node| second.contains(node));
    let shared_node = shared.next();
    if shared.next().is_some() {
        return false;
    }
    let at = |nodes: [usize; 3]| nodes.map(|node| positions[node]);
    // An edge of `edges_of` through `triangle`, but for the edges from the shared node.
    let pierces = |edges_of: [usize; 3], triangle: [usize; 3]| {
        let [a, b, c] = edges_of;
        [[a, b], [b, c], [c, a]]
            .into_iter()
            .filter(|edge| shared_node.is_none_or(|node| !edge.contains(&node)))
            .any(|[p, q]| segment_pierces(positions[p], positions[q], at(triangle), round_off))
    };
    pierces(first, second) || pierces(second, first)
}

/// Six times the signed volume of the tetrahedron (a, b, c, d) (mm³).
fn volume(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>) -> f64 {
    (b - a).cross(&(c - a)).dot(&(d - a))
}

/// Whether the segment from `p` to `q` passes through the inside of triangle `[a, b, c]`: its
/// ends strictly on either side of the triangle's plane, and the line through it strictly on
/// one side of each of the triangle's edges.
fn segment_pierces(p: Vector3<f64>, q: Vector3<f64>, [a, b, c]: [Vector3<f64>; 3], round_off: f64) -> bool {
    let sign = |v: f64| {
        if v > round_off {
            1
        } else if v < -round_off {
            -1
        } else {
            0
        }
    };
    let (side_p, side_q) = (sign(volume(a, b, c, p)), sign(volume(a, b, c, q)));
    if side_p == 0 || side_q == 0 || side_p == side_q {
        return false;
    }
    let around = [sign(volume(p, q, a, b)), sign(volume(p, q, b, c)), sign(volume(p, q, c, a))];
    around.iter().all(|&s| s == around[0] && s != 0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, Mesh};
    use crate::pattern::{MorphCell, Tessellation, sheet_positions};
    use crate::units::deg_to_rad;

    fn at(points: &[[f64; 3]]) -> Vec<Vector3<f64>> {
        points.iter().map(|&[x, y, z]| Vector3::new(x, y, z)).collect()
    }

    /// The binned pairs are exactly those of comparing every box with every other, each once.
    #[test]
    fn binned_boxes_pair_as_all_pairs_do() {
        let mut seed: u64 = 7;
        let mut random = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let boxes: Vec<([f64; 3], [f64; 3])> = (0..300)
            .map(|_| {
                let low = [20.0 * random() - 10.0, 20.0 * random() - 10.0, random()];
                let size = [3.0 * random(), 3.0 * random(), random()];
                (low, [low[0] + size[0], low[1] + size[1], low[2] + size[2]])
            })
            .collect();
        let overlap = |a: &([f64; 3], [f64; 3]), b: &([f64; 3], [f64; 3])| {
            (0..3).all(|axis| a.0[axis] <= b.1[axis] && b.0[axis] <= a.1[axis])
        };
        let mut all: Vec<(usize, usize)> = Vec::new();
        for first in 0..boxes.len() {
            for second in first + 1..boxes.len() {
                if overlap(&boxes[first], &boxes[second]) {
                    all.push((first, second));
                }
            }
        }
        let mut binned = overlapping_boxes(&boxes);
        binned.sort();
        assert!(all.len() > 100, "the test has pairs to find: {}", all.len());
        assert_eq!(binned, all);
    }

    #[test]
    fn a_triangle_through_another_crosses_and_one_beside_or_touching_does_not() {
        // Triangle 0, 1, 2 in the plane z = 0; 3, 4, 5 stands through it, 6, 7, 8 beside it.
        let positions = at(&[
            [0.0, 0.0, 0.0],
            [4.0, 0.0, 0.0],
            [0.0, 4.0, 0.0],
            [1.0, 1.0, -1.0],
            [1.0, 1.0, 1.0],
            [3.0, 3.0, 1.0],
            [10.0, 0.0, -1.0],
            [10.0, 0.0, 1.0],
            [12.0, 2.0, 1.0],
        ]);
        let round_off = 1e-12;
        assert!(triangles_cross([0, 1, 2], [3, 4, 5], &positions, round_off));
        assert!(triangles_cross([3, 4, 5], [0, 1, 2], &positions, round_off));
        assert!(!triangles_cross([0, 1, 2], [6, 7, 8], &positions, round_off));
        // Sharing vertex 0, a triangle folded up off the plane touches only there; one folded
        // down through the first, along its inside, crosses it.
        let mut shared = positions.clone();
        shared.extend(at(&[[0.0, 0.0, 3.0], [2.0, 2.0, 3.0], [2.0, 0.5, -1.0], [0.5, 2.0, 1.0]]));
        assert!(!triangles_cross([0, 1, 2], [0, 9, 10], &shared, round_off));
        assert!(triangles_cross([0, 1, 2], [0, 11, 12], &shared, round_off));
        // Sharing an edge, as across a crease, is not a crossing to test.
        assert!(!triangles_cross([0, 1, 2], [0, 1, 10], &shared, round_off));
    }

    #[test]
    fn the_rigid_cell_crosses_nothing_along_its_path_and_a_panel_pushed_through_another_does() {
        let cell = MorphCell::of(Design::default_design().pattern());
        for scheme in [Mesh::N5B8, Mesh::N4B5] {
            let mesh = CellMesh::new(&cell, scheme);
            for k in 0..=40 {
                let s = cell.rest_s() + (cell.reverted_s() - cell.rest_s()) * k as f64 / 40.0;
                let positions = mesh.rigid_positions(&cell, &cell.at(s));
                assert_eq!(panel_crossings(&mesh, &positions), Vec::<[usize; 2]>::new(), "{scheme:?} at s = {s}");
            }
        }
        // Panels 0 and 2 share only the vertex O. Panel 0's far corner and centre set either
        // side of a point inside panel 2 make the edge between them pierce it; set both on one
        // side, nothing crosses.
        let mesh = CellMesh::new(&cell, Mesh::N5B8);
        let rest = mesh.rigid_positions(&cell, &cell.at(cell.rest_s()));
        let [o, e1, f, e2] = mesh.pattern.panels[2].vertices.map(|v| rest[v]);
        let normal = (e1 - o).cross(&(e2 - o)).normalize();
        let inside = 0.6 * (o + e1 + f + e2) / 4.0 + 0.25 * o + 0.15 * e1;
        let height = 0.2 * (f - o).norm();
        let (far_corner, centre) = (mesh.pattern.panels[0].vertices[2], mesh.pattern.vertex_count);
        let mut through = rest.clone();
        through[far_corner] = inside - normal * height;
        through[centre] = inside + normal * height;
        assert!(panel_crossings(&mesh, &through).iter().all(|&pair| pair == [0, 2]));
        assert!(!panel_crossings(&mesh, &through).is_empty());
        let mut beside = rest.clone();
        beside[far_corner] = inside + normal * 2.0 * height;
        beside[centre] = inside + normal * height;
        assert!(panel_crossings(&mesh, &beside).is_empty());
    }

    /// Rows on either branch meet without crossing: every branch pattern of rigid 3 × 2 sheets
    /// of three cells (the default; α = 75°, β = 30°, resting at 20°; and one resting at 89°,
    /// next to ψmax) and of 40 random ones (β from 5° to 85°, α between β and 89.5°, a and c
    /// from 5 to 65 mm, resting from 5 % to 99 % of the way to ψmax), at every |s| from ψmax
    /// (s = 0) to the rest state's, each row on its branch. (400 random cells, run once on
    /// 3 × 3 sheets, crossed nothing either.)
    #[test]
    fn a_rigid_sheet_crosses_nothing_in_any_branch_pattern() {
        let mut seed: u64 = 12_345;
        let mut random = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let chosen = [(60.0, 45.0, 25.0, 20.0, 60.0), (75.0, 30.0, 10.0, 40.0, 20.0), (45.5, 45.0, 25.0, 20.0, 89.0)];
        let random_cells: Vec<_> = (0..40)
            .map(|_| {
                let beta = 5.0 + 80.0 * random();
                let alpha = beta + (89.5 - beta) * random().max(0.01);
                (alpha, beta, 5.0 + 60.0 * random(), 5.0 + 60.0 * random(), 2.0 * beta * (0.05 + 0.94 * random()))
            })
            .collect();
        let cells = chosen
            .into_iter()
            .chain(random_cells)
            .map(|(alpha, beta, a, c, psi)| MorphCell::new(deg_to_rad(alpha), deg_to_rad(beta), a, c, deg_to_rad(psi)));
        let rows = 3;
        let pattern = Tessellation::sheet(rows, 2);
        for cell in cells {
            let at_rest: Vec<_> = (0..rows).map(|_| cell.at(cell.rest_s())).collect();
            let (rest, _) = sheet_positions(&cell, &pattern, &at_rest, &vec![1.0; rows]);
            let mesh = CellMesh::of(pattern.clone(), &rest, Mesh::N5B8);
            for bits in 0..1usize << rows {
                let signs: Vec<f64> = (0..rows).map(|i| if bits >> i & 1 == 1 { -1.0 } else { 1.0 }).collect();
                for k in 0..=20 {
                    let t = cell.rest_s() * k as f64 / 20.0;
                    let points: Vec<_> = signs.iter().map(|&sign| cell.at(sign * t)).collect();
                    let (x, _) = sheet_positions(&cell, &pattern, &points, &signs);
                    assert!(panel_crossings(&mesh, &mesh.node_positions(&x)).is_empty(), "{signs:?} at |s| = {t}");
                }
            }
        }
    }
}
