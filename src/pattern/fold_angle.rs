//! The signed fold angle of a hinge between two triangles, in [0, 2π), with its gradient and
//! Hessian in the four node positions.

use nalgebra::{Matrix3, SMatrix, Vector3};
use std::f64::consts::TAU;

/// The Hessian of a fold angle in the 12 coordinates of nodes i, j, k, l (rad/mm²).
pub type HingeMatrix = SMatrix<f64, 12, 12>;

/// A fold angle and its gradient in the four node positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoldAngle {
    /// The angle (rad), π when the two triangles are coplanar.
    pub angle: f64,
    /// ∂θ/∂x for the nodes i, j, k, l.
    pub gradient: [Vector3<f64>; 4],
}

/// The vectors every derivative of the fold angle is built from.
struct HingeFrame {
    /// r_ij = x_i − x_j.
    r_ij: Vector3<f64>,
    /// r_kj = x_k − x_j, the hinge axis.
    r_kj: Vector3<f64>,
    /// r_kl = x_k − x_l.
    r_kl: Vector3<f64>,
    /// m = r_ij × r_kj, normal of triangle (i, j, k).
    m: Vector3<f64>,
    /// n = r_kj × r_kl, normal of triangle (j, k, l).
    n: Vector3<f64>,
}

impl HingeFrame {
    fn new(xi: &Vector3<f64>, xj: &Vector3<f64>, xk: &Vector3<f64>, xl: &Vector3<f64>) -> Self {
        let (r_ij, r_kj, r_kl) = (xi - xj, xk - xj, xk - xl);
        HingeFrame { r_ij, r_kj, r_kl, m: r_ij.cross(&r_kj), n: r_kj.cross(&r_kl) }
    }

    /// The projections A = r_ij·r_kj/|r_kj|² and B = r_kl·r_kj/|r_kj|² of the wing nodes on the axis.
    fn projections(&self) -> (f64, f64) {
        let kk = self.r_kj.norm_squared();
        (self.r_ij.dot(&self.r_kj) / kk, self.r_kl.dot(&self.r_kj) / kk)
    }

    /// ∂θ/∂x_i and ∂θ/∂x_l; those of j and k follow from them and the projections.
    fn wing_gradients(&self) -> (Vector3<f64>, Vector3<f64>) {
        let axis = self.r_kj.norm();
        (self.m * (axis / self.m.norm_squared()), self.n * (-axis / self.n.norm_squared()))
    }
}

/// The fold angle at the hinge j→k between triangle (i, j, k) and triangle (j, k, l), with the
/// gradient of Liu and Paulino (2017). Writing r_ij = x_i − x_j, r_kj = x_k − x_j,
/// r_kl = x_k − x_l, m = r_ij × r_kj and n = r_kj × r_kl: θ = atan2((m × n)·r̂_kj, m·n) taken in
/// [0, 2π): π when the triangles are coplanar, with no singularity there.
pub fn fold_angle(xi: &Vector3<f64>, xj: &Vector3<f64>, xk: &Vector3<f64>, xl: &Vector3<f64>) -> FoldAngle {
    let frame = HingeFrame::new(xi, xj, xk, xl);
    let y = frame.m.cross(&frame.n).dot(&frame.r_kj) / frame.r_kj.norm();
    let x = frame.m.dot(&frame.n);
    // m and n are antiparallel in the flat state (θ = π) and parallel when the triangles fold
    // onto each other, where θ wraps between 0 and 2π.
    let angle = y.atan2(x).rem_euclid(TAU);
    let (dm, dn) = frame.wing_gradients();
    let (a, b) = frame.projections();
    let dj = dm * (a - 1.0) - dn * b;
    let dk = dn * (b - 1.0) - dm * a;
    FoldAngle { angle, gradient: [dm, dj, dk, dn] }
}

/// ∂²θ/∂x², the chain rule applied to the gradient above (node order i, j, k, l).
///
/// With a = r_ij, e = r_kj, c = r_kl: the wing gradients are G_i = |e| m/|m|² and
/// G_l = −|e| n/|n|², functions of (m, e) and (n, e); m = a × e and n = e × c are bilinear in the
/// node positions; G_j = (A − 1) G_i − B G_l and G_k = (B − 1) G_l − A G_i with the projections
/// A(a, e) and B(c, e). Each block below is one of those derivatives, nothing more.
pub fn fold_angle_hessian(xi: &Vector3<f64>, xj: &Vector3<f64>, xk: &Vector3<f64>, xl: &Vector3<f64>) -> HingeMatrix {
    let frame = HingeFrame::new(xi, xj, xk, xl);
    let HingeFrame { r_ij: a, r_kj: e, r_kl: c, m, n } = frame;
    let identity = Matrix3::identity();
    let (ee, axis) = (e.norm_squared(), e.norm());
    let (mm, nn) = (m.norm_squared(), n.norm_squared());
    let (g_i, g_l) = frame.wing_gradients();
    let (proj_a, proj_b) = frame.projections();

    // Derivatives of the wing gradients in their arguments.
    let gi_by_m = (identity / mm - m * m.transpose() * (2.0 / (mm * mm))) * axis;
    let gi_by_e = m * e.transpose() / (axis * mm);
    let gl_by_n = (identity / nn - n * n.transpose() * (2.0 / (nn * nn))) * (-axis);
    let gl_by_e = n * e.transpose() * (-1.0 / (axis * nn));
    // Skew matrices [v]× with [v]× w = v × w.
    let (ex, ax, cx) = (e.cross_matrix(), a.cross_matrix(), c.cross_matrix());
    // Gradients of the projections in a, c and e.
    let p_by_wing = e / ee;
    let pa_by_e = a / ee - e * (2.0 * a.dot(&e) / (ee * ee));
    let pb_by_e = c / ee - e * (2.0 * c.dot(&e) / (ee * ee));

    // The derivatives of G_i, G_l, A and B in x_i, x_k and x_l, by the chain rule through
    // a = x_i − x_j, e = x_k − x_j, c = x_k − x_l, m = a × e and n = e × c; most links are
    // zero (G_i does not depend on x_l, nor G_l on x_i).
    let zero = Matrix3::zeros();
    let d_gi = [-(gi_by_m * ex), gi_by_m * ax + gi_by_e, zero];
    let d_gl = [zero, gl_by_n * (ex - cx) + gl_by_e, -(gl_by_n * ex)];
    let d_pa = [p_by_wing, pa_by_e, Vector3::zeros()];
    let d_pb = [Vector3::zeros(), p_by_wing + pb_by_e, -p_by_wing];

    let mut hessian = HingeMatrix::zeros();
    // The angle is unchanged when all four nodes move together, so x_j's column is minus the
    // sum of the others.
    let mut column_j = [zero; 4];
    for (column, node) in [0, 2, 3].into_iter().enumerate() {
        let (d_gi, d_gl) = (d_gi[column], d_gl[column]);
        let (outer_a, outer_b) = (g_i * d_pa[column].transpose(), g_l * d_pb[column].transpose());
        let d_gj = d_gi * (proj_a - 1.0) + outer_a - d_gl * proj_b - outer_b;
        let d_gk = d_gl * (proj_b - 1.0) + outer_b - d_gi * proj_a - outer_a;
        for (row, block) in [d_gi, d_gj, d_gk, d_gl].iter().enumerate() {
            hessian.fixed_view_mut::<3, 3>(3 * row, 3 * node).copy_from(block);
            column_j[row] -= block;
        }
    }
    for (row, block) in column_j.iter().enumerate() {
        hessian.fixed_view_mut::<3, 3>(3 * row, 3).copy_from(block);
    }
    hessian
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::finite_difference::assert_hessian_matches_energy;

    /// Central-difference step on node coordinates (mm).
    const FD_STEP: f64 = 1e-6;
    /// Agreement with central differences (rad/mm).
    const FD_TOL: f64 = 1e-7;

    /// A hinge with fold angle `theta`: along x, triangle i in the xy plane, triangle l rotated
    /// about x by π − θ from the flat state.
    fn nodes(theta: f64) -> [Vector3<f64>; 4] {
        let (s, c) = (std::f64::consts::PI - theta).sin_cos();
        [
            Vector3::new(0.3, 1.0, 0.0),
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(1.4, -c, s),
        ]
    }

    #[test]
    fn the_gradient_matches_central_differences_around_the_circle() {
        for fold in [0.3, 1.0, 2.0, 3.0, std::f64::consts::PI, 3.5, 4.5, 6.0] {
            let x = nodes(fold);
            let result = fold_angle(&x[0], &x[1], &x[2], &x[3]);
            for node in 0..4 {
                for axis in 0..3 {
                    let (mut plus, mut minus) = (x, x);
                    plus[node][axis] += FD_STEP;
                    minus[node][axis] -= FD_STEP;
                    let a = fold_angle(&plus[0], &plus[1], &plus[2], &plus[3]).angle;
                    let b = fold_angle(&minus[0], &minus[1], &minus[2], &minus[3]).angle;
                    let fd = (a - b) / (2.0 * FD_STEP);
                    let analytic = result.gradient[node][axis];
                    assert!(
                        (fd - analytic).abs() < FD_TOL,
                        "fold {fold}, node {node}, axis {axis}: {analytic} vs {fd}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_hessian_matches_central_differences_of_the_gradient() {
        // A general, non-symmetric hinge: wings off the axis' perpendicular plane.
        for fold in [0.3, 1.0, 2.5, std::f64::consts::PI, 4.0, 5.9] {
            let mut x = nodes(fold);
            x[0] += Vector3::new(0.4, 0.1, 0.3);
            x[3] += Vector3::new(-0.2, 0.3, 0.1);
            let hessian = fold_angle_hessian(&x[0], &x[1], &x[2], &x[3]);
            let scale = hessian.amax();
            for node in 0..4 {
                for axis in 0..3 {
                    let (mut plus, mut minus) = (x, x);
                    plus[node][axis] += FD_STEP;
                    minus[node][axis] -= FD_STEP;
                    let g_plus = fold_angle(&plus[0], &plus[1], &plus[2], &plus[3]).gradient;
                    let g_minus = fold_angle(&minus[0], &minus[1], &minus[2], &minus[3]).gradient;
                    for row_node in 0..4 {
                        for row_axis in 0..3 {
                            let fd = (g_plus[row_node][row_axis] - g_minus[row_node][row_axis]) / (2.0 * FD_STEP);
                            let analytic = hessian[(3 * row_node + row_axis, 3 * node + axis)];
                            assert!(
                                (fd - analytic).abs() <= FD_TOL * scale.max(1.0),
                                "fold {fold}: d2/dx{row_node}.{row_axis} dx{node}.{axis}: {analytic} vs {fd}"
                            );
                        }
                    }
                }
            }
            assert!((hessian - hessian.transpose()).amax() <= 1e-12 * scale, "symmetric");
            let flat: Vec<f64> = x.iter().flat_map(|p| p.iter().copied()).collect();
            let angle = |y: &[f64]| {
                let p: Vec<Vector3<f64>> = y.chunks_exact(3).map(Vector3::from_column_slice).collect();
                fold_angle(&p[0], &p[1], &p[2], &p[3]).angle
            };
            assert_hessian_matches_energy(angle, |i, j| hessian[(i, j)], &flat, "fold angle");
        }
    }

    #[test]
    fn flat_is_pi_and_the_angle_covers_the_circle() {
        let flat = nodes(std::f64::consts::PI);
        assert!((fold_angle(&flat[0], &flat[1], &flat[2], &flat[3]).angle - std::f64::consts::PI).abs() < 1e-12);
        // Wing l turned about the hinge by π − θ from the flat state, either way, over the whole
        // circle; near 0 and 2π it lies almost on wing i.
        for theta in [1e-3, 0.5, 2.0, 4.0, 5.5, TAU - 1e-3] {
            let x = nodes(theta);
            let angle = fold_angle(&x[0], &x[1], &x[2], &x[3]).angle;
            assert!((angle - theta).abs() < 1e-12, "theta {theta}: {angle}");
        }
        assert!((nodes(1e-3)[3] - Vector3::new(1.4, 1.0, 0.0)).norm() < 2e-3);
    }
}
