//! `panel_bending`: rotational springs on the edges inside each panel, K_b = `bending_ratio` ×
//! K_f per length.

use super::springs::{assemble_springs, springs};
use super::{Accumulator, EffectElements, ModelContext};
use crate::design::Effect;
use crate::mechanics::hinge_stiffness;
use crate::simulation::Hinge;
use nalgebra::Vector3;

/// The panels' bending springs.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelBending {
    hinges: Vec<Hinge>,
}

impl PanelBending {
    /// A spring on every edge inside a panel, stress-free at rest.
    pub fn new(context: &ModelContext) -> PanelBending {
        let modulus = context.scene.bending_ratio * hinge_stiffness(context.design);
        PanelBending { hinges: springs(context, false, modulus) }
    }
}

impl EffectElements for PanelBending {
    fn effect(&self) -> Effect {
        Effect::PanelBending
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
