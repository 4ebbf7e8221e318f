//! `gravity`: the self-weight of every layer of the prototype, as constant nodal loads.
//!
//! Each layer's piece on a panel (the base laminate over the whole panel; the cover, the
//! decorative paper and an adhesive sheet under each of them, see [`crate::layers`]) is a
//! polygon of uniform weight per area. Its load goes to the nodes of the panel's mesh
//! triangles with the triangles' linear shape functions, integrated exactly: the polygon is
//! clipped to each triangle, and a linear function integrates to its value at the centroid
//! times the area. So the lumped loads keep the layers' total weight and their centre of
//! gravity in the panel's plane. A sheet carries its own layers face by face, as `build` cuts
//! them for the sheet (its covers stand back further from the creases between cells than a
//! cell's, and some have a corner cut off to clear an anchor hole). Not counted: the anchor
//! holes, the engraved hinge bands, the glue tabs and the layers' offsets off the mid-plane.
//!
//! The potential is −Σ f_i · x_i: its gradient is constant and its Hessian zero.

use super::{Accumulator, EffectElements, ModelContext};
use crate::design::{Design, Effect};
use crate::layers::{Fabrication, Material, PanelLayers, SheetLayers};
use crate::pattern::Panel;
use crate::simulation::mesh::CellMesh;
use crate::units::grammage_to_weight_per_area;
use nalgebra::{Vector2, Vector3};

/// One layer's piece on one panel: its outline in the panel's oblique coordinates (u, v), mm
/// along its first and second crease, and its weight per area (N/mm²).
#[derive(Debug, Clone, PartialEq)]
pub struct LayerPatch {
    /// The panel it lies on.
    pub panel: Panel,
    /// The face of the pattern it lies on, a sheet's own; `None` for a cell's layers, which lie
    /// on that panel of every cell.
    pub face: Option<usize>,
    /// A convex outline, as (u, v) corners.
    pub outline: Vec<[f64; 2]>,
    /// Weight per area (N/mm²).
    pub weight_per_area: f64,
}

/// The layers' weight as constant loads on the mesh nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Gravity {
    /// The load on each node (N) with a load.
    loads: Vec<(usize, Vector3<f64>)>,
}

impl Gravity {
    /// The scene's layer patches lumped on the mesh in its rest state.
    pub fn new(context: &ModelContext) -> Gravity {
        let weights = nodal_weights(context.mesh, context.rest, &context.scene.self_weight);
        let direction = context.scene.gravity_direction;
        Gravity {
            loads: weights.iter().enumerate().filter(|(_, w)| **w > 0.0).map(|(n, &w)| (n, direction * w)).collect(),
        }
    }
}

impl EffectElements for Gravity {
    fn effect(&self) -> Effect {
        Effect::Gravity
    }

    fn element_count(&self) -> usize {
        self.loads.len()
    }

    fn energy(&self, x: &[Vector3<f64>]) -> f64 {
        -self.loads.iter().map(|(node, load)| load.dot(&x[*node])).sum::<f64>()
    }

    fn assemble(&self, x: &[Vector3<f64>], sum: &mut Accumulator) -> f64 {
        for (node, load) in &self.loads {
            for axis in 0..3 {
                sum.gradient[3 * node + axis] -= load[axis];
            }
        }
        self.energy(x)
    }

    /// A constant load couples no coordinates.
    fn element_nodes(&self, _each: &mut dyn FnMut(&[usize])) {}
}

/// Every layer's piece on every panel of `fabrication`, the prototype of `design`'s cell.
pub fn layer_patches(design: &Design, fabrication: &Fabrication) -> Vec<LayerPatch> {
    patches(design, &fabrication.panel_layers, false)
}

/// Every layer's piece on every face of `layers`, the sheet `build` cuts for `design`.
pub fn sheet_layer_patches(design: &Design, layers: &SheetLayers) -> Vec<LayerPatch> {
    patches(design, &layers.panel_layers, true)
}

/// The base, cover and decorative paper of each of `panel_layers`, the last two with their
/// adhesive; on `faces` of a sheet, one each, in the pattern's order.
fn patches(design: &Design, panel_layers: &[PanelLayers], faces: bool) -> Vec<LayerPatch> {
    let fab = design.fabrication();
    let weight = |material: Material| grammage_to_weight_per_area(material.areal_density(fab));
    let bonded = |material: Material| weight(material) + weight(Material::Adhesive);
    panel_layers
        .iter()
        .enumerate()
        .flat_map(|(k, layers)| {
            let face = faces.then_some(k);
            let [first, second] = layers.lengths;
            let whole = vec![[0.0, 0.0], [first, 0.0], [first, second], [0.0, second]];
            [
                (whole, weight(Material::Base)),
                (layers.cover.clone(), bonded(Material::Cover)),
                (layers.decor.clone(), bonded(Material::Decorative)),
            ]
            .map(|(outline, weight_per_area)| LayerPatch {
                panel: layers.panel,
                face,
                outline,
                weight_per_area,
            })
        })
        .collect()
}

/// The weight (N) each mesh node carries from `patches`, lumped on the triangles of the mesh at
/// positions `rest` (where every panel is flat): a patch of a face on that face, a cell's patch
/// on its panel of every cell.
pub fn nodal_weights(mesh: &CellMesh, rest: &[Vector3<f64>], patches: &[LayerPatch]) -> Vec<f64> {
    let mut weights = vec![0.0; mesh.node_count];
    let per_face = mesh.triangles.len() / mesh.pattern.panels.len();
    for (k, face) in mesh.pattern.panels.iter().enumerate() {
        let frame = PanelFrame::new(rest, face.vertices);
        let triangles: Vec<&[usize; 3]> =
            mesh.triangles[k * per_face..(k + 1) * per_face].iter().map(|(t, _)| t).collect();
        debug_assert!(triangles.iter().all(|triangle| on_face(mesh, k, triangle)), "triangles come face by face");
        for patch in patches.iter().filter(|patch| patch.panel == face.panel && patch.face.is_none_or(|on| on == k)) {
            let outline: Vec<Vector2<f64>> = patch.outline.iter().map(|&[u, v]| frame.oblique(u, v)).collect();
            for triangle in &triangles {
                let corners = triangle.map(|node| frame.project(&rest[node]));
                let piece = clip_to_triangle(&outline, &corners);
                let (area, centroid) = area_and_centroid(&piece);
                if area <= 0.0 {
                    continue;
                }
                for (node, share) in triangle.iter().zip(barycentric(&centroid, &corners)) {
                    weights[*node] += patch.weight_per_area * area * share;
                }
            }
        }
    }
    weights
}

/// Whether `triangle` splits face `k` of `mesh`: its nodes are the face's corners or its centre.
fn on_face(mesh: &CellMesh, k: usize, triangle: &[usize; 3]) -> bool {
    let face = &mesh.pattern.panels[k];
    let centre = mesh.pattern.vertex_count + k;
    triangle.iter().all(|node| face.vertices.contains(node) || *node == centre)
}

/// A flat panel's own 2D frame: O at the origin, the first crease along the first axis.
struct PanelFrame {
    origin: Vector3<f64>,
    axes: [Vector3<f64>; 2],
    /// Unit directions of the first and second crease, in the frame.
    creases: [Vector2<f64>; 2],
}

impl PanelFrame {
    /// The frame of the panel with corners `[o, first crease end, far corner, second crease end]`.
    fn new(rest: &[Vector3<f64>], [o, first, _, second]: [usize; 4]) -> PanelFrame {
        let origin = rest[o];
        let along = (rest[first] - origin).normalize();
        let normal = along.cross(&(rest[second] - origin)).normalize();
        let axes = [along, normal.cross(&along)];
        let to_2d = |p: Vector3<f64>| Vector2::new(p.dot(&axes[0]), p.dot(&axes[1]));
        let creases = [to_2d(rest[first] - origin).normalize(), to_2d(rest[second] - origin).normalize()];
        PanelFrame { origin, axes, creases }
    }

    /// A point of the panel in the frame.
    fn project(&self, p: &Vector3<f64>) -> Vector2<f64> {
        let d = p - self.origin;
        Vector2::new(d.dot(&self.axes[0]), d.dot(&self.axes[1]))
    }

    /// The point u along the first crease and v along the second.
    fn oblique(&self, u: f64, v: f64) -> Vector2<f64> {
        self.creases[0] * u + self.creases[1] * v
    }
}

/// The part of the convex polygon `polygon` inside the triangle `corners` (Sutherland–Hodgman).
fn clip_to_triangle(polygon: &[Vector2<f64>], corners: &[Vector2<f64>; 3]) -> Vec<Vector2<f64>> {
    let orientation = cross(&(corners[1] - corners[0]), &(corners[2] - corners[0])).signum();
    let mut kept = polygon.to_vec();
    for k in 0..3 {
        let (a, b) = (corners[k], corners[(k + 1) % 3]);
        let side = |p: &Vector2<f64>| orientation * cross(&(b - a), &(p - a));
        let input = std::mem::take(&mut kept);
        for (i, current) in input.iter().enumerate() {
            let next = &input[(i + 1) % input.len()];
            let (here, there) = (side(current), side(next));
            if here >= 0.0 {
                kept.push(*current);
            }
            if (here >= 0.0) != (there >= 0.0) {
                kept.push(current + (next - current) * (here / (here - there)));
            }
        }
    }
    kept
}

/// The area (mm², unsigned) and centroid of a simple polygon.
fn area_and_centroid(polygon: &[Vector2<f64>]) -> (f64, Vector2<f64>) {
    if polygon.len() < 3 {
        return (0.0, Vector2::zeros());
    }
    let (mut twice_area, mut moment) = (0.0, Vector2::zeros());
    for (i, p) in polygon.iter().enumerate() {
        let q = &polygon[(i + 1) % polygon.len()];
        let c = cross(p, q);
        twice_area += c;
        moment += (p + q) * c;
    }
    if twice_area == 0.0 {
        return (0.0, Vector2::zeros());
    }
    (0.5 * twice_area.abs(), moment / (3.0 * twice_area))
}

/// The barycentric coordinates of `p` in the triangle `corners`.
fn barycentric(p: &Vector2<f64>, [a, b, c]: &[Vector2<f64>; 3]) -> [f64; 3] {
    let total = cross(&(b - a), &(c - a));
    let first = cross(&(b - p), &(c - p)) / total;
    let second = cross(&(c - p), &(a - p)) / total;
    [first, second, 1.0 - first - second]
}

fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_polygon_inside_a_triangle_lumps_its_weight_by_its_centroid() {
        let corners = [Vector2::new(0.0, 0.0), Vector2::new(4.0, 0.0), Vector2::new(0.0, 4.0)];
        let square = [Vector2::new(0.5, 0.5), Vector2::new(1.5, 0.5), Vector2::new(1.5, 1.5), Vector2::new(0.5, 1.5)];
        let piece = clip_to_triangle(&square, &corners);
        let (area, centroid) = area_and_centroid(&piece);
        assert!((area - 1.0).abs() < 1e-15 && (centroid - Vector2::new(1.0, 1.0)).norm() < 1e-15);
        let shares = barycentric(&centroid, &corners);
        assert!((shares[0] - 0.5).abs() < 1e-15 && (shares[1] - 0.25).abs() < 1e-15);
    }

    #[test]
    fn clipping_splits_a_square_across_a_diagonal() {
        let square = [Vector2::new(0.0, 0.0), Vector2::new(2.0, 0.0), Vector2::new(2.0, 2.0), Vector2::new(0.0, 2.0)];
        // The lower-right half of the square, given clockwise to exercise the orientation.
        let corners = [Vector2::new(0.0, 0.0), Vector2::new(2.0, 2.0), Vector2::new(2.0, 0.0)];
        let (area, centroid) = area_and_centroid(&clip_to_triangle(&square, &corners));
        assert!((area - 2.0).abs() < 1e-15);
        assert!((centroid - Vector2::new(4.0 / 3.0, 2.0 / 3.0)).norm() < 1e-15);
    }
}
