//! The signed fold angle of a hinge between two triangles, in [0, 2π), and its gradient.

use nalgebra::Vector3;
use std::f64::consts::TAU;

/// A fold angle and its gradient in the four node positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoldAngle {
    /// The angle (rad), π when the two triangles are coplanar.
    pub angle: f64,
    /// ∂θ/∂x for the nodes i, j, k, l.
    pub gradient: [Vector3<f64>; 4],
}

/// The fold angle at the hinge j→k between triangle (i, j, k) and triangle (j, k, l), with the
/// gradient of Liu and Paulino (2017). Writing r_ij = x_i − x_j, r_kj = x_k − x_j,
/// r_kl = x_k − x_l, m = r_ij × r_kj and n = r_kj × r_kl: θ = atan2((m × n)·r̂_kj, m·n) shifted to
/// [0, 2π) around π, which has no singularity at the flat state.
pub fn fold_angle(xi: &Vector3<f64>, xj: &Vector3<f64>, xk: &Vector3<f64>, xl: &Vector3<f64>) -> FoldAngle {
    let (r_ij, r_kj, r_kl) = (xi - xj, xk - xj, xk - xl);
    let m = r_ij.cross(&r_kj);
    let n = r_kj.cross(&r_kl);
    let axis = r_kj.norm();
    let y = m.cross(&n).dot(&r_kj) / axis;
    let x = m.dot(&n);
    // The flat state maps to π; the two triangles folding onto each other approach 0 and 2π.
    let angle = (std::f64::consts::PI + y.atan2(x)).rem_euclid(TAU);
    let dm = m * (axis / m.norm_squared());
    let dn = n * (-axis / n.norm_squared());
    let kk = r_kj.norm_squared();
    let (a, b) = (r_ij.dot(&r_kj) / kk, r_kl.dot(&r_kj) / kk);
    let dj = dm * (a - 1.0) - dn * b;
    let dk = dn * (b - 1.0) - dm * a;
    FoldAngle { angle, gradient: [dm, dj, dk, dn] }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central-difference step on node coordinates (mm).
    const FD_STEP: f64 = 1e-6;
    /// Agreement with central differences (rad/mm).
    const FD_TOL: f64 = 1e-7;

    fn nodes(fold: f64) -> [Vector3<f64>; 4] {
        // Hinge along x, triangle i in the xy plane, triangle l rotated about x by `fold`.
        let (s, c) = fold.sin_cos();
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
    fn flat_is_pi_and_the_angle_covers_the_circle() {
        let flat = nodes(std::f64::consts::PI);
        assert!((fold_angle(&flat[0], &flat[1], &flat[2], &flat[3]).angle - std::f64::consts::PI).abs() < 1e-12);
        // Rotating wing l by `fold` about the hinge from the flat-folded state on the i side is
        // measured from the other side here: θ = 2π − fold, over the whole circle.
        for fold in [0.5, 2.0, 4.0, 5.5] {
            let x = nodes(fold);
            let angle = fold_angle(&x[0], &x[1], &x[2], &x[3]).angle;
            assert!((angle - (TAU - fold)).abs() < 1e-12, "fold {fold}: {angle}");
        }
    }
}
