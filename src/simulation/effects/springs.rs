//! What the hinge effects share: rotational springs on mesh hinges, stress-free at rest, and the
//! elements of an effect made of hinges under any law.

use super::{Accumulator, EffectElements, ModelContext};
use crate::design::Effect;
use crate::simulation::mesh::EdgeKind;
use crate::simulation::{Hinge, HingeLaw, RotationalSpring, fold_angle};
use nalgebra::Vector3;
use std::fmt::Debug;

/// Springs of `modulus` per length on the mesh's crease hinges (`creases`) or its panel hinges,
/// at rest in the rest state; the stiffening of the scene's contact angle.
pub fn springs(context: &ModelContext, creases: bool, modulus: f64) -> Vec<Hinge> {
    let x = context.rest;
    context
        .mesh
        .hinges
        .iter()
        .filter(|hinge| matches!(hinge.kind, EdgeKind::Crease(_)) == creases)
        .map(|hinge| {
            let [i, j, k, l] = hinge.nodes;
            let spring = RotationalSpring {
                stiffness: modulus * (x[k] - x[j]).norm(),
                rest_angle: fold_angle(&x[i], &x[j], &x[k], &x[l]).angle,
                contact_angle: context.scene.contact_angle,
            };
            Hinge { nodes: hinge.nodes, spring }
        })
        .collect()
}

/// Adds the gradient and Hessian of `hinges`, with any law, into `sum`; returns their energy (N·mm).
pub fn assemble_springs<Law: HingeLaw>(hinges: &[Hinge<Law>], x: &[Vector3<f64>], sum: &mut Accumulator) -> f64 {
    let mut total = 0.0;
    for hinge in hinges {
        let state = hinge.state(x);
        total += state.energy;
        sum.add(&hinge.nodes, state.gradient.as_slice(), |r, c| state.hessian[(r, c)]);
    }
    total
}

/// The elements of an effect made of hinges, each under its own `Law`: `fold_hinges`,
/// `panel_bending` and `cover_contact`.
#[derive(Debug, Clone, PartialEq)]
pub struct HingeElements<Law> {
    /// Which effect they model.
    pub effect: Effect,
    /// The hinges.
    pub hinges: Vec<Hinge<Law>>,
}

impl<Law: HingeLaw + Debug + Send + Sync> EffectElements for HingeElements<Law> {
    fn effect(&self) -> Effect {
        self.effect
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

    fn element_nodes(&self, each: &mut dyn FnMut(&[usize])) {
        self.hinges.iter().for_each(|hinge| each(&hinge.nodes));
    }
}
