//! `fold_hinges`: rotational springs on the creases, K_f per length, stiffening as a crease
//! folds flat.

use super::springs::{assemble_springs, springs};
use super::{Accumulator, EffectElements, ModelContext};
use crate::design::Effect;
use crate::mechanics::hinge_stiffness;
use crate::simulation::Hinge;
use nalgebra::Vector3;

/// The crease springs.
#[derive(Debug, Clone, PartialEq)]
pub struct FoldHinges {
    hinges: Vec<Hinge>,
}

impl FoldHinges {
    /// A spring on every crease of the mesh, stress-free at rest.
    pub fn new(context: &ModelContext) -> FoldHinges {
        FoldHinges { hinges: springs(context, true, hinge_stiffness(context.design)) }
    }
}

impl EffectElements for FoldHinges {
    fn effect(&self) -> Effect {
        Effect::FoldHinges
    }

    fn element_count(&self) -> usize {
        self.hinges.len()
    }

    fn energy(&self, x: &[Vector3<f64>]) -> f64 {
        self.hinges.iter().map(|hinge| hinge.energy(x)).sum()
    }

    fn assemble(&self, x: &[Vector3<f64>], sum: &mut Accumulator) -> f64 {
        assemble_springs(&self.hinges, x, sum)
    }
}
