//! The folded sheet: where every vertex of a rows × columns [`Tessellation`] is when each row
//! is in its own state of the cell's path.
//!
//! ## Purpose and design
//!
//! Every cell of a row is in the same state (cells side by side share the edges parallel to X and
//! Y, which fixes the angle between X and Y), and the rows share only the zigzag of c1/c2 edges,
//! which needs the same width W: so row i is at s_i with |s_i| the same for all rows, on the
//! expanded branch (s_i > 0) or the reverted one (s_i < 0). With the crease vectors of each row
//! in the cell's fixed frame, cell (i, j) sits at `O_i + j (c1 − c2)`, with `O_0 = 0` and
//! `O_{i+1} = O_i + X_i − Y_{i+1}`. Both periods are horizontal (Eq. 4 makes X − Y horizontal,
//! and equal |s| gives equal heights), so the sheet stays in a plane; that every shared vertex
//! coincides and every panel keeps its shape is what the tests prove.

#[cfg(test)]
use super::CreasePlace;
use super::{CellVertex, Crease, MorphCell, PathPoint, Tessellation};
use nalgebra::{Point3, Vector3};

/// A cell's nine vertices (mm) and their rates, in [`CellVertex::ALL`] order.
pub type CellPlacement = ([Point3<f64>; 9], [Vector3<f64>; 9]);
/// Four vectors, one per crease in [`Crease::ALL`] order.
type PerCrease = [Vector3<f64>; 4];

/// The crease vectors X, c1, Y, c2 (mm) of a cell in `point`, and their rates d/ds.
fn crease_vectors(cell: &MorphCell, point: &PathPoint) -> (PerCrease, PerCrease) {
    let scale = Crease::ALL.map(|crease| cell.crease_length(crease));
    (std::array::from_fn(|k| point.creases[k] * scale[k]), std::array::from_fn(|k| point.rate.creases[k] * scale[k]))
}

/// A cell's vertex as an offset from its O, from the crease vectors `v`.
fn offset(vertex: CellVertex, v: &[Vector3<f64>; 4]) -> Vector3<f64> {
    match vertex {
        CellVertex::Origin => Vector3::zeros(),
        CellVertex::End(crease) => v[crease.index()],
        CellVertex::Far(panel) => {
            let [first, second] = panel.creases();
            v[first.index()] + v[second.index()]
        }
    }
}

/// The rows' crease vectors and the origins of their first cells in one state of the sheet,
/// with their rates d/dt along a pattern where row i moves as s_i = `signs[i]`·t: where any
/// cell's vertex is follows from them.
#[derive(Debug, Clone)]
struct SheetPlacement {
    rows: Vec<RowPlacement>,
}

/// One row's part of a [`SheetPlacement`].
#[derive(Debug, Clone)]
struct RowPlacement {
    /// Crease vectors and their rates.
    vectors: (PerCrease, PerCrease),
    /// O of the row's cell in column 0, and its rate.
    origin: (Vector3<f64>, Vector3<f64>),
    /// The period c1 − c2 from one column to the next, and its rate.
    period: (Vector3<f64>, Vector3<f64>),
}

impl SheetPlacement {
    /// The placement of a sheet whose row i is in the state `rows[i]`, moving with sign `signs[i]`.
    fn new(cell: &MorphCell, rows: &[PathPoint], signs: &[f64]) -> SheetPlacement {
        debug_assert!(rows.len() == signs.len());
        let (x, c1, y, c2) = (Crease::X.index(), Crease::C1.index(), Crease::Y.index(), Crease::C2.index());
        let mut placed: Vec<RowPlacement> = Vec::with_capacity(rows.len());
        for (point, sign) in rows.iter().zip(signs) {
            let (v, dv) = crease_vectors(cell, point);
            let dv = dv.map(|d| d * *sign);
            let origin = match placed.last() {
                None => (Vector3::zeros(), Vector3::zeros()),
                Some(below) => {
                    let (previous, d_previous) = &below.vectors;
                    (below.origin.0 + previous[x] - v[y], below.origin.1 + d_previous[x] - dv[y])
                }
            };
            let period = (v[c1] - v[c2], dv[c1] - dv[c2]);
            placed.push(RowPlacement { vectors: (v, dv), origin, period });
        }
        SheetPlacement { rows: placed }
    }

    /// Vertex `vertex` of the cell in row `cell[0]`, column `cell[1]` (mm), and its rate d/dt.
    fn vertex(&self, cell: [usize; 2], vertex: CellVertex) -> (Point3<f64>, Vector3<f64>) {
        let row = &self.rows[cell[0]];
        let column = cell[1] as f64;
        let (v, dv) = &row.vectors;
        let o = row.origin.0 + row.period.0 * column;
        let d_o = row.origin.1 + row.period.1 * column;
        (Point3::from(o + offset(vertex, v)), d_o + offset(vertex, dv))
    }
}

/// Every cell's nine vertices in the rows' states `rows` (one [`PathPoint`] per row), each cell
/// placed on its own, with the rates d/dt along a pattern where row i moves as s_i = `signs[i]`·t.
/// A vertex shared by cells appears once per cell: the tests check that the copies coincide.
pub fn cell_vertices(
    cell: &MorphCell,
    pattern: &Tessellation,
    rows: &[PathPoint],
    signs: &[f64],
) -> Vec<CellPlacement> {
    let [row_count, columns] = pattern.shape;
    debug_assert!(rows.len() == row_count);
    let placement = SheetPlacement::new(cell, rows, signs);
    (0..row_count)
        .flat_map(|i| (0..columns).map(move |j| [i, j]))
        .map(|at| {
            let placed = CellVertex::ALL.map(|vertex| placement.vertex(at, vertex));
            (placed.map(|(point, _)| point), placed.map(|(_, rate)| rate))
        })
        .collect()
}

/// Every vertex of the sheet in the rows' states `rows`, with the rates d/dt for s_i =
/// `signs[i]`·t, in the pattern's numbering.
pub fn sheet_positions(
    cell: &MorphCell,
    pattern: &Tessellation,
    rows: &[PathPoint],
    signs: &[f64],
) -> (Vec<Point3<f64>>, Vec<Vector3<f64>>) {
    let mut points = vec![Point3::origin(); pattern.vertex_count];
    let mut rates = vec![Vector3::zeros(); pattern.vertex_count];
    for (k, (cell_points, cell_rates)) in cell_vertices(cell, pattern, rows, signs).into_iter().enumerate() {
        for (n, &vertex) in pattern.cell_vertices[k].iter().enumerate() {
            points[vertex] = cell_points[n];
            rates[vertex] = cell_rates[n];
        }
    }
    (points, rates)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::fold_angle;
    use crate::units::deg_to_rad;
    use std::f64::consts::TAU;

    fn cells() -> Vec<MorphCell> {
        [(60.0, 45.0, 25.0, 20.0, 60.0), (75.0, 30.0, 10.0, 40.0, 20.0), (45.5, 45.0, 25.0, 20.0, 89.0)]
            .into_iter()
            .map(|(alpha, beta, a, c, psi)| MorphCell::new(deg_to_rad(alpha), deg_to_rad(beta), a, c, deg_to_rad(psi)))
            .collect()
    }

    /// Every sign pattern of `rows` rows at |s| = `t`.
    fn patterns(rows: usize) -> Vec<Vec<f64>> {
        (0..1usize << rows)
            .map(|bits| (0..rows).map(|i| if bits >> i & 1 == 1 { -1.0 } else { 1.0 }).collect())
            .collect()
    }

    /// Checks the derivation in one state: every cell's own copy of a shared vertex lands on
    /// the sheet's vertex, every panel stays a planar parallelogram with the cell's edges and
    /// sector angle, and every crease stays inside (0, 2π). Lengths to `tolerance` (mm).
    fn assert_consistent(cell: &MorphCell, pattern: &Tessellation, t: f64, signs: &[f64], tolerance: f64) {
        let rows: Vec<PathPoint> = signs.iter().map(|&sign| cell.at(sign * t)).collect();
        let copies = cell_vertices(cell, pattern, &rows, signs);
        let (x, _) = sheet_positions(cell, pattern, &rows, signs);
        for (k, (points, _)) in copies.iter().enumerate() {
            for (n, &vertex) in pattern.cell_vertices[k].iter().enumerate() {
                assert!((points[n] - x[vertex]).norm() < tolerance, "{signs:?}: vertex {vertex} of cell {k}");
            }
        }
        for face in &pattern.panels {
            let [o, e1, f, e2] = face.vertices.map(|v| x[v]);
            let [first, second] = face.panel.creases();
            assert!(((e1 - o) + (e2 - o) - (f - o)).norm() < tolerance, "planar parallelogram");
            assert!(((e1 - o).norm() - cell.crease_length(first)).abs() < tolerance);
            assert!(((e2 - o).norm() - cell.crease_length(second)).abs() < tolerance);
            let sector = cell.sector(face.panel);
            assert!(((e1 - o).angle(&(e2 - o)) - sector).abs() < 1e-12, "sector angle");
        }
        for crease in &pattern.creases {
            let [i, j, k, l] = pattern.hinge(crease).map(|v| x[v].coords);
            let angle = fold_angle(&i, &j, &k, &l).angle;
            assert!(angle > 1e-9 && angle < TAU - 1e-9, "{signs:?} {:?}: {angle}", crease.place);
            // A crease between cells folds as the parallel crease of the upper of its cells'
            // rows, with the opposite mountain/valley: to 2π − γ.
            let row = crease.panels.map(|p| pattern.panels[p].cell[0]).into_iter().max().unwrap_or(0);
            let own = rows[row].dihedral[crease.crease.index()];
            let expected = if crease.place == CreasePlace::Within { own } else { TAU - own };
            assert!(
                (angle - expected).abs() < 1e-11,
                "{signs:?} {:?} {:?}: {angle} vs {expected}",
                crease.place,
                crease.crease
            );
        }
    }

    #[test]
    fn shared_vertices_coincide_and_panels_keep_their_shape_in_every_hybrid_state() {
        for cell in cells() {
            let pattern = Tessellation::sheet(4, 3);
            for t in [0.05, 0.3, 0.7].map(|f| f * cell.beta()) {
                for signs in patterns(4) {
                    assert_consistent(&cell, &pattern, t, &signs, 1e-12);
                }
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
        /// The same on random sheets: any valid cell, any size up to 5 x 5, any state on the
        /// open path, any branch pattern. Lengths to 1e-12 of the sheet's size.
        #[test]
        fn random_sheets_are_consistent_in_any_state(
            beta in 5.0f64..80.0,
            alpha_above in 0.5f64..30.0,
            a in 1.0f64..100.0,
            c in 1.0f64..100.0,
            rows in 1usize..=5,
            columns in 1usize..=5,
            fraction in 0.001f64..0.999,
            bits in 0u32..32,
        ) {
            let alpha = (beta + alpha_above).min(89.5);
            proptest::prop_assume!(alpha > beta + 0.1);
            let cell = MorphCell::new(deg_to_rad(alpha), deg_to_rad(beta), a, c, deg_to_rad(beta));
            proptest::prop_assume!(cell.b() >= 0.1);
            let signs: Vec<f64> = (0..rows).map(|i| if bits >> i & 1 == 1 { -1.0 } else { 1.0 }).collect();
            let size = (rows + columns) as f64 * (a + cell.b() + c);
            assert_consistent(&cell, &Tessellation::sheet(rows, columns), fraction * cell.beta(), &signs, 1e-12 * size);
        }
    }

    #[test]
    fn the_sheet_lies_in_a_plane_and_its_length_is_the_sum_of_its_rows() {
        for cell in cells() {
            let pattern = Tessellation::sheet(3, 2);
            let t = 0.4 * cell.beta();
            for signs in patterns(3) {
                let rows: Vec<PathPoint> = signs.iter().map(|&sign| cell.at(sign * t)).collect();
                let (x, _) = sheet_positions(&cell, &pattern, &rows, &signs);
                let o = |k: usize| x[pattern.cell_vertices[k][0]];
                // Every row's O at the same height: the periods are horizontal.
                assert!((0..6).all(|k| (o(k).z - o(0).z).abs() < 1e-12));
                let first_y_end = x[pattern.cell_vertices[0][3]];
                let last_x_end = x[pattern.cell_vertices[4][1]];
                let total: f64 = rows.iter().map(|p| p.length).sum();
                assert!(((last_x_end - first_y_end).x - total).abs() < 1e-12, "{signs:?}");
            }
        }
    }

    #[test]
    fn a_one_by_one_sheet_is_the_cell() {
        for cell in cells() {
            let point = cell.at(0.2);
            let (x, _) = sheet_positions(&cell, &Tessellation::cell(), std::slice::from_ref(&point), &[1.0]);
            assert_eq!(x, Tessellation::cell_positions(&cell, &point));
        }
    }

    #[test]
    fn vertex_rates_match_central_differences() {
        let cell = &cells()[0];
        let pattern = Tessellation::sheet(3, 2);
        let signs = [1.0, -1.0, -1.0];
        let at = |t: f64| {
            let rows: Vec<PathPoint> = signs.iter().map(|&sign| cell.at(sign * t)).collect();
            sheet_positions(cell, &pattern, &rows, &signs)
        };
        let (t, h) = (0.3, 1e-6);
        let (_, rates) = at(t);
        let (plus, minus) = (at(t + h).0, at(t - h).0);
        for v in 0..pattern.vertex_count {
            let fd = (plus[v] - minus[v]) / (2.0 * h);
            assert!((fd - rates[v]).norm() < 1e-6 * (1.0 + rates[v].norm()), "vertex {v}");
        }
    }
}
