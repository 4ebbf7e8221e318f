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

/// A linear spring with one contact angle θ_c: `M = k (θ − θ0)` on `[θ_c, 2π − θ_c]` and,
/// beyond, a branch that keeps the energy, M and its slope continuous and grows without bound at
/// 0 and 2π. With `u = π (θ − e) / (2 θ_c)` from the linear range's nearer end e, the branch adds
/// `E = (2 k θ_c² / π²) tan² u` to the linear range's tangent line, so that
/// `M = k (e − θ0) + (2 k θ_c / π) tan u sec² u`.
///
/// MERLIN2's "enhanced linear" law (Liu and Paulino 2017) adds the moment `(2 k θ_c / π) tan u`
/// there, without the factor sec² u, and its energy `−(4 k θ_c² / π²) ln cos u` grows only as the
/// logarithm of the distance to flat. That holds a static state, but not a snap: the kinetic
/// energy of a few N·mm that a snap throws at a crease drove it within 1e-7 rad of flat and on
/// towards distances no float holds, where the time steps halved to nothing
/// (`creases_slammed_shut_turn_back_short_of_flat` in the dynamics tests). The energy here
/// grows as the inverse square of the distance, so any energy stops the hinge at a distance that
/// is a power of it, and it departs from the linear law's only at fourth order in u.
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
    /// The linear range's end nearest to `angle`, and the contact branch's argument there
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
        let contact_part = 2.0 * k * (self.contact_angle / PI).powi(2) * u.tan().powi(2);
        0.5 * k * turn * turn + k * turn * (angle - edge) + contact_part
    }

    fn moment(&self, angle: f64) -> f64 {
        let (edge, u) = self.branch(angle);
        let k = self.stiffness;
        k * (edge - self.rest_angle) + 2.0 * k * self.contact_angle / PI * u.tan() / u.cos().powi(2)
    }

    fn tangent_stiffness(&self, angle: f64) -> f64 {
        let (_, u) = self.branch(angle);
        self.stiffness * (1.0 + 3.0 * u.tan().powi(2)) / u.cos().powi(2)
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

    /// The energy that brings the hinge within d of flat grows as 1/d², to `8 k θ_c⁴ / (π⁴ d²)`,
    /// at both ends: a snap's few N·mm of kinetic energy hold it a representable distance from
    /// flat, where the logarithm of MERLIN2's law let it come within 1e-7 rad and nearer.
    #[test]
    fn the_energy_towards_flat_grows_as_the_inverse_square_of_the_distance() {
        let spring = spring();
        let (k, theta_c) = (spring.stiffness, spring.contact_angle);
        let limit = 8.0 * k * theta_c.powi(4) / PI.powi(4);
        for distance in [1e-4, 1e-6, 1e-8] {
            for angle in [distance, TAU - distance] {
                let scaled = spring.energy(angle) * distance * distance;
                assert!((scaled - limit).abs() <= 1e-3 * limit, "{scaled:e} against {limit:e} at {angle}");
            }
        }
        // The prototype's crease X (K_f = 0.044 N·mm/(mm·rad) over its 25 mm, a 5° contact angle)
        // holds more than 100 N·mm 1e-4 rad short of flat, where the linear part is 2.2 N·mm and
        // MERLIN2's contact part was 0.02 N·mm.
        let crease = RotationalSpring { stiffness: 1.1, rest_angle: 2.0, contact_angle: 5f64.to_radians() };
        assert!(crease.energy(1e-4) > 100.0, "{} N*mm", crease.energy(1e-4));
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
