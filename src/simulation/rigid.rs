//! The rigid answer: the paper's analytical model along L, with the same hinge law as the
//! bar-and-hinge model. It is what `simulate` runs when a scene lists no panel compliance, the
//! cheapest model that contains every effect it asks for.

use super::RotationalSpring;
use super::model::EffectEnergies;
use crate::design::{Design, Effect, SimulationSpec};
use crate::pattern::Crease;

/// The rigid cell's energy per effect (N·mm) and force dU/dL (N) at cell length `length` (mm),
/// counting only the scene's effects.
pub fn rigid_state(design: &Design, scene: &SimulationSpec, length: f64) -> (EffectEnergies, f64) {
    let model = design.energy_model();
    let cell = model.cell();
    let s = cell.s_at_length(length).expect("the scene's lengths are validated to lie on the path");
    let point = cell.at(s);
    let rest = cell.at(cell.rest_s());
    let mut energies = [0.0; 4];
    let mut slope = 0.0;
    if scene.has(Effect::FoldHinges) {
        for crease in Crease::ALL {
            let i = crease.index();
            let spring = RotationalSpring {
                stiffness: model.hinge_stiffness() * cell.crease_length(crease),
                rest_angle: rest.dihedral[i],
                contact_angle: scene.contact_angle,
            };
            energies[0] += spring.energy(point.dihedral[i]);
            slope += spring.moment(point.dihedral[i]) * point.rate.dihedral[i];
        }
    }
    if scene.has(Effect::Strings) {
        energies[1] = model.strings().energy(point.width);
        slope += model.strings().energy_slope(point.width) * point.rate.width;
    }
    (energies, slope / point.rate.length)
}
