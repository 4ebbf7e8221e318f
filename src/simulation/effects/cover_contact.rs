//! `cover_contact`: the covers' real thickness, as a one-sided penalty on each crease.
//!
//! Across a crease the covers are slabs standing off the base ([`CoverSection`], the clearance
//! model of the build): their gap is a function of the crease's dihedral γ alone, and closes at
//! the dihedral γ_t where they touch. Past γ_t the crease's hinge carries the penalty
//! `½ k (γ − γ_t)²`, zero before it, with k = [`PENALTY_RATIO`] × K_f per length of crease: the
//! covers push back as a stiff rotational stop, and a cell whose covers meet stops there
//! instead of folding through them. The penalty is C¹ in γ: its moment is continuous, its
//! stiffness jumps from 0 to k at γ_t. On a sheet every crease, inside and between cells, has
//! its stop, from the sheet's covers as `build` cuts them (`SimulationSpec::cover_sections`,
//! one per crease of the pattern).

use super::ModelContext;
use super::springs::HingeElements;
use crate::design::Effect;
use crate::layers::CoverSection;
use crate::mechanics::hinge_stiffness;
use crate::simulation::{Hinge, HingeLaw};

/// The penalty's stiffness per length of crease over the creases' own, K_f: stiff enough that
/// the strings' moments (at most a few hundred N·mm on the paper's cells) push the covers
/// into each other by well under a thousandth of a radian.
pub const PENALTY_RATIO: f64 = 1e6;

/// The one-sided penalty of a crease's covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoverStop {
    /// k of the whole crease (N·mm/rad²).
    pub stiffness: f64,
    /// The dihedral γ_t at which the covers touch (rad).
    pub touching: f64,
}

impl HingeLaw for CoverStop {
    fn energy(&self, angle: f64) -> f64 {
        let overlap = (angle - self.touching).max(0.0);
        0.5 * self.stiffness * overlap * overlap
    }

    fn moment(&self, angle: f64) -> f64 {
        self.stiffness * (angle - self.touching).max(0.0)
    }

    fn tangent_stiffness(&self, angle: f64) -> f64 {
        if angle > self.touching { self.stiffness } else { 0.0 }
    }
}

/// The penalty of `section`'s covers on a crease of `length` (mm) for `design`'s K_f.
pub fn cover_stop(section: &CoverSection, length: f64, creases_modulus: f64) -> CoverStop {
    CoverStop { stiffness: PENALTY_RATIO * creases_modulus * length, touching: section.touching_dihedral() }
}

/// A stop on every crease hinge of the cell or sheet, from the scene's cover section of its
/// crease.
pub fn cover_contact(context: &ModelContext) -> HingeElements<CoverStop> {
    let modulus = hinge_stiffness(context.design);
    let x = context.rest;
    let hinges = context
        .mesh
        .crease_hinges()
        .filter_map(|hinge| {
            let section = context.scene.cover_sections.get(context.mesh.pattern_crease(hinge)?)?;
            let [_, j, k, _] = hinge.nodes;
            Some(Hinge { nodes: hinge.nodes, spring: cover_stop(section, (x[k] - x[j]).norm(), modulus) })
        })
        .collect();
    HingeElements { effect: Effect::CoverContact, hinges }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central-difference step on the angle (rad).
    const FD_STEP: f64 = 1e-7;

    #[test]
    fn the_stop_is_zero_before_the_covers_touch_and_its_derivatives_match_central_differences() {
        let stop = CoverStop { stiffness: 3.0, touching: 5.0 };
        assert_eq!((stop.energy(4.9), stop.moment(4.9), stop.tangent_stiffness(4.9)), (0.0, 0.0, 0.0));
        for angle in [4.0, 4.999, 5.001, 5.3, 6.2] {
            let fd_moment = (stop.energy(angle + FD_STEP) - stop.energy(angle - FD_STEP)) / (2.0 * FD_STEP);
            let fd_stiffness = (stop.moment(angle + FD_STEP) - stop.moment(angle - FD_STEP)) / (2.0 * FD_STEP);
            assert!((fd_moment - stop.moment(angle)).abs() < 1e-7, "M at {angle}");
            assert!((fd_stiffness - stop.tangent_stiffness(angle)).abs() < 1e-6, "K at {angle}");
        }
    }
}
