//! The rigid answer: the paper's analytical model along L, with the same hinge law as the
//! bar-and-hinge model. It is what `simulate` runs when a scene lists no panel compliance, the
//! cheapest model that contains every effect it asks for.

use super::RotationalSpring;
use super::SimulationSpec;
use super::model::EffectEnergies;
use crate::design::{Design, Effect};
use crate::mechanics::EnergyModel;
use crate::pattern::Crease;

/// The rigid cell with the scene's effects, built once for a whole loading.
pub struct RigidModel {
    model: EnergyModel,
    /// The crease springs, in [`Crease::ALL`] order; empty without `fold_hinges`.
    springs: Vec<RotationalSpring>,
    strings: bool,
}

impl RigidModel {
    /// The rigid model of `design` with the effects of `scene`.
    pub fn new(design: &Design, scene: &SimulationSpec) -> Self {
        let model = EnergyModel::of(design);
        let cell = model.cell();
        let rest = cell.at(cell.rest_s());
        let springs = if scene.has(Effect::FoldHinges) {
            Crease::ALL
                .map(|crease| RotationalSpring {
                    stiffness: model.hinge_stiffness() * cell.crease_length(crease),
                    rest_angle: rest.dihedral[crease.index()],
                    contact_angle: scene.contact_angle,
                })
                .to_vec()
        } else {
            Vec::new()
        };
        RigidModel { springs, strings: scene.has(Effect::Strings), model }
    }

    /// Energy per effect (N·mm) and force dU/dL (N) at cell length `length` (mm).
    pub fn state(&self, length: f64) -> (EffectEnergies, f64) {
        let cell = self.model.cell();
        let s = cell.s_at_length(length).expect("the scene's lengths are validated to lie on the path");
        let point = cell.at(s);
        let mut energies = EffectEnergies::default();
        let mut slope = 0.0;
        for (spring, (angle, rate)) in self.springs.iter().zip(point.dihedral.iter().zip(&point.rate.dihedral)) {
            energies[Effect::FoldHinges] += spring.energy(*angle);
            slope += spring.moment(*angle) * rate;
        }
        if self.strings {
            energies[Effect::Strings] = self.model.strings().energy(point.width);
            slope += self.model.strings().energy_slope(point.width) * point.rate.width;
        }
        (energies, slope / point.rate.length)
    }
}
