//! A hinge element for any law of its fold angle ([`HingeLaw`]), and the rotational spring of
//! the crease and panel hinges: linear about its rest angle, stiffening without bound as the
//! hinge folds flat (θ → 0 or 2π), so panels never pass through each other.

use crate::pattern::{HingeMatrix, fold_angle, fold_angle_hessian};
use nalgebra::{SVector, Vector3};
use std::f64::consts::{PI, TAU};

/// The gradient of a hinge element in the 12 coordinates of its nodes (N).
pub type HingeVector = SVector<f64, 12>;

/// An energy of one fold angle θ, with its first two derivatives.
pub trait HingeLaw {
    /// Stored energy (N·mm).
    fn energy(&self, angle: f64) -> f64;
    /// Moment dE/dθ (N·mm/rad).
    fn moment(&self, angle: f64) -> f64;
    /// Tangent stiffness d²E/dθ² (N·mm/rad²).
    fn tangent_stiffness(&self, angle: f64) -> f64;
}

/// MERLIN2's "enhanced linear" spring law (Liu and Paulino 2017) with one contact angle θ_c:
/// `M = k (θ − θ0)` on `[θ_c, 2π − θ_c]` and, beyond, a tangent branch that keeps M and its slope
/// continuous and grows to infinity at 0 and 2π.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationalSpring {
    /// Stiffness k of the whole hinge (N·mm/rad): modulus per length times hinge length.
    pub stiffness: f64,
    /// Stress-free fold angle θ0 (rad).
    pub rest_angle: f64,
    /// Contact angle θ_c (rad) within which of folding flat the spring stiffens, in (0, π).
    pub contact_angle: f64,
}

impl RotationalSpring {
    /// The linear range's end nearest to `angle`, and the tangent branch's argument there
    /// (zero inside the linear range).
    fn branch(&self, angle: f64) -> (f64, f64) {
        let (low, high) = (self.contact_angle, TAU - self.contact_angle);
        let edge = angle.clamp(low, high);
        (edge, PI * (angle - edge) / (2.0 * self.contact_angle))
    }
}

impl HingeLaw for RotationalSpring {
    fn energy(&self, angle: f64) -> f64 {
        let (edge, u) = self.branch(angle);
        let (k, turn) = (self.stiffness, edge - self.rest_angle);
        let tangent_part = -4.0 * k * self.contact_angle.powi(2) / (PI * PI) * u.cos().ln();
        0.5 * k * turn * turn + k * turn * (angle - edge) + tangent_part
    }

    fn moment(&self, angle: f64) -> f64 {
        let (edge, u) = self.branch(angle);
        let k = self.stiffness;
        k * (edge - self.rest_angle) + 2.0 * k * self.contact_angle / PI * u.tan()
    }

    fn tangent_stiffness(&self, angle: f64) -> f64 {
        let (_, u) = self.branch(angle);
        self.stiffness / u.cos().powi(2)
    }
}

/// A law on the hinge j→k between triangles (i, j, k) and (j, k, l).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hinge<Law = RotationalSpring> {
    /// Node indices i, j, k, l.
    pub nodes: [usize; 4],
    /// Its law.
    pub spring: Law,
}

/// A hinge's energy with its gradient and Hessian in the 12 node coordinates.
pub struct HingeState {
    /// The fold angle (rad).
    pub angle: f64,
    /// Stored energy (N·mm).
    pub energy: f64,
    /// Gradient (N).
    pub gradient: HingeVector,
    /// Hessian (N/mm).
    pub hessian: HingeMatrix,
}

impl<Law: HingeLaw> Hinge<Law> {
    /// The fold angle at node positions `x`.
    pub fn angle(&self, x: &[Vector3<f64>]) -> f64 {
        let [i, j, k, l] = self.nodes;
        fold_angle(&x[i], &x[j], &x[k], &x[l]).angle
    }

    /// Energy only (N·mm).
    pub fn energy(&self, x: &[Vector3<f64>]) -> f64 {
        self.spring.energy(self.angle(x))
    }

    /// Energy, gradient and Hessian: `∇E = M ∇θ` and `∇²E = K ∇θ ∇θᵀ + M ∇²θ`.
    pub fn state(&self, x: &[Vector3<f64>]) -> HingeState {
        let [i, j, k, l] = self.nodes.map(|node| x[node]);
        let fold = fold_angle(&i, &j, &k, &l);
        let angle_gradient = HingeVector::from_iterator(fold.gradient.iter().flat_map(|g| g.iter().copied()));
        let moment = self.spring.moment(fold.angle);
        let mut hessian = fold_angle_hessian(&i, &j, &k, &l);
        hessian *= moment;
        hessian.ger(self.spring.tangent_stiffness(fold.angle), &angle_gradient, &angle_gradient, 1.0);
        HingeState {
            angle: fold.angle,
            energy: self.spring.energy(fold.angle),
            gradient: angle_gradient * moment,
            hessian,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::finite_difference::assert_hessian_matches_energy;

    /// Central-difference step on the angle (rad) and on node coordinates (mm).
    const FD_STEP: f64 = 1e-6;
    /// Agreement with central differences, relative to the largest entry.
    const FD_REL_TOL: f64 = 1e-6;

    fn spring() -> RotationalSpring {
        RotationalSpring { stiffness: 1.1, rest_angle: 2.2, contact_angle: 0.5 }
    }

    #[test]
    fn the_law_is_smooth_and_its_derivatives_match_central_differences() {
        let spring = spring();
        for angle in [0.05, 0.3, 0.5, 0.5 + 1e-3, 1.5, 2.2, 4.0, TAU - 0.5, TAU - 0.2, TAU - 0.01] {
            let fd_moment = (spring.energy(angle + FD_STEP) - spring.energy(angle - FD_STEP)) / (2.0 * FD_STEP);
            let fd_stiffness = (spring.moment(angle + FD_STEP) - spring.moment(angle - FD_STEP)) / (2.0 * FD_STEP);
            let moment = spring.moment(angle);
            let stiffness = spring.tangent_stiffness(angle);
            assert!((fd_moment - moment).abs() <= FD_REL_TOL * moment.abs().max(1.0), "M at {angle}");
            assert!((fd_stiffness - stiffness).abs() <= FD_REL_TOL * stiffness.max(1.0), "K at {angle}");
        }
    }

    #[test]
    fn linear_inside_the_contact_angles_and_unbounded_towards_flat() {
        let spring = spring();
        assert_eq!(spring.energy(2.2), 0.0);
        assert!((spring.moment(3.2) - 1.1).abs() < 1e-15);
        assert_eq!(spring.tangent_stiffness(1.0), 1.1);
        assert!(spring.tangent_stiffness(0.01) > 100.0 * 1.1);
        assert!(spring.moment(1e-9) < -1e6 && spring.moment(TAU - 1e-9) > 1e6);
    }

    #[test]
    fn element_gradient_and_hessian_match_central_differences() {
        let x = vec![
            Vector3::new(0.3, 1.0, 0.2),
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(2.0, 0.1, 0.0),
            Vector3::new(1.4, -0.6, 0.8),
        ];
        // Rest angles either side of the current one, and a contact angle that puts it in the
        // stiffening branch.
        for spring in [
            RotationalSpring { stiffness: 0.7, rest_angle: 1.0, contact_angle: 0.3 },
            RotationalSpring { stiffness: 0.7, rest_angle: 3.5, contact_angle: 2.0 },
        ] {
            let hinge = Hinge { nodes: [0, 1, 2, 3], spring };
            let state = hinge.state(&x);
            let (scale_g, scale_h) = (state.gradient.amax(), state.hessian.amax());
            for dof in 0..12 {
                let (mut plus, mut minus) = (x.clone(), x.clone());
                plus[dof / 3][dof % 3] += FD_STEP;
                minus[dof / 3][dof % 3] -= FD_STEP;
                let fd = (hinge.energy(&plus) - hinge.energy(&minus)) / (2.0 * FD_STEP);
                assert!((fd - state.gradient[dof]).abs() <= FD_REL_TOL * scale_g, "gradient {dof}");
                let fd_column = (hinge.state(&plus).gradient - hinge.state(&minus).gradient) / (2.0 * FD_STEP);
                for row in 0..12 {
                    assert!(
                        (fd_column[row] - state.hessian[(row, dof)]).abs() <= FD_REL_TOL * scale_h,
                        "hessian {row},{dof}"
                    );
                }
            }
            let flat: Vec<f64> = x.iter().flat_map(|p| p.iter().copied()).collect();
            let energy = |y: &[f64]| {
                let nodes: Vec<Vector3<f64>> = y.chunks_exact(3).map(Vector3::from_column_slice).collect();
                hinge.energy(&nodes)
            };
            assert_hessian_matches_energy(energy, |i, j| state.hessian[(i, j)], &flat, "hinge");
        }
    }
}
