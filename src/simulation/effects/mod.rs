//! The simulation's physical effects, one file each: the elements an effect adds to the model,
//! and their energy, gradient and Hessian. A scene's effects are built here, and nothing else.
//!
//! A new effect is a new file building its elements (a type implementing [`EffectElements`], or
//! hinges under a [`HingeLaw`](crate::simulation::HingeLaw) in [`springs::HingeElements`]), its
//! variant in [`crate::design::Effect`], and its line in [`build`].

mod bars;
mod cover_contact;
mod fold_hinges;
mod gravity;
mod panel_bending;
mod panel_stretching;
mod springs;
mod strings;

pub use cover_contact::{CoverStop, cover_stop};
pub use gravity::{LayerPatch, layer_patches, nodal_weights, sheet_layer_patches};

use super::SimulationSpec;
use super::mesh::CellMesh;
use super::stiffness::{BlockPattern, ElementBlocks, SparseStiffness, Stiffness};
use crate::design::{Design, Effect};
use nalgebra::{DMatrix, DVector, Vector3};
use std::sync::Arc;

/// The most coordinates an element has: a hinge's four nodes.
const MAX_ELEMENT_DOFS: usize = 12;

/// What an effect's elements are built from: the design, the scene, the mesh and its rest state.
pub struct ModelContext<'a> {
    /// The design.
    pub design: &'a Design,
    /// The scene.
    pub scene: &'a SimulationSpec,
    /// The mesh.
    pub mesh: &'a CellMesh,
    /// Node positions in the rest state (mm).
    pub rest: &'a [Vector3<f64>],
}

/// The energy's gradient (N) and Hessian (N/mm) in every node coordinate, summed over elements.
#[derive(Debug)]
pub struct Accumulator {
    /// ∂U/∂x.
    pub gradient: DVector<f64>,
    /// ∂²U/∂x².
    pub hessian: Stiffness,
    /// A sparse model's element blocks, and the number of the next element to add.
    blocks: Option<(Arc<ElementBlocks>, usize)>,
}

impl Accumulator {
    /// Zeros for `dofs` coordinates, with a dense Hessian.
    pub fn new(dofs: usize) -> Accumulator {
        Accumulator {
            gradient: DVector::zeros(dofs),
            hessian: Stiffness::Dense(DMatrix::zeros(dofs, dofs)),
            blocks: None,
        }
    }

    /// Zeros with a Hessian in `pattern`, its elements' blocks in `blocks`.
    pub fn sparse(pattern: Arc<BlockPattern>, blocks: Arc<ElementBlocks>) -> Accumulator {
        let dofs = pattern.dofs();
        let hessian = Stiffness::Sparse(SparseStiffness::zeros(pattern));
        Accumulator { gradient: DVector::zeros(dofs), hessian, blocks: Some((blocks, 0)) }
    }

    /// Makes the next element added the model's `element`-th, for its blocks.
    pub fn seek(&mut self, element: usize) {
        if let Some((_, next)) = &mut self.blocks {
            *next = element;
        }
    }

    /// Adds `other`'s gradient and Hessian (on the same coordinates, in the same pattern).
    pub fn absorb(&mut self, other: &Accumulator) {
        self.gradient += &other.gradient;
        self.hessian.absorb(&other.hessian);
    }

    /// Back to zeros, keeping its storage.
    pub fn clear(&mut self) {
        self.gradient.fill(0.0);
        self.hessian.clear();
    }

    /// Adds an element's gradient and Hessian, given in its nodes' coordinates. Inlined into
    /// each element's assembly, where the dense loop is the cell's hottest code.
    #[inline]
    pub fn add(&mut self, nodes: &[usize], gradient: &[f64], hessian: impl Fn(usize, usize) -> f64) {
        let dof = |local: usize| 3 * nodes[local / 3] + local % 3;
        let local = 3 * nodes.len();
        for (row, &g) in gradient.iter().enumerate().take(local) {
            self.gradient[dof(row)] += g;
        }
        let looked_up = self.blocks.as_mut().and_then(|(blocks, next)| {
            *next += 1;
            blocks.of_element(*next - 1, nodes)
        });
        match &mut self.hessian {
            Stiffness::Dense(matrix) => {
                let mut dofs = [0; MAX_ELEMENT_DOFS];
                dofs.iter_mut().enumerate().take(local).for_each(|(local, slot)| *slot = dof(local));
                // Column by column: the dense matrix is stored by columns.
                for (column, &at) in dofs.iter().enumerate().take(local) {
                    let mut into = matrix.column_mut(at);
                    for (row, &dof) in dofs.iter().enumerate().take(local) {
                        into[dof] += hessian(row, column);
                    }
                }
            }
            Stiffness::Sparse(sparse) => match looked_up {
                Some(blocks) => sparse.add_element_at(nodes, blocks, hessian),
                None => sparse.add_element(nodes, hessian),
            },
        }
    }
}

/// The elements of one effect.
pub trait EffectElements: std::fmt::Debug + Send + Sync {
    /// Which effect they model.
    fn effect(&self) -> Effect;
    /// How many elements.
    fn element_count(&self) -> usize;
    /// Their energy at node positions `x` (N·mm).
    fn energy(&self, x: &[Vector3<f64>]) -> f64;
    /// Adds their gradient and Hessian at `x` into `sum`, and returns their energy (N·mm).
    fn assemble(&self, x: &[Vector3<f64>], sum: &mut Accumulator) -> f64;
    /// Hands each element's nodes to `each`: the nodes whose coordinates it couples.
    fn element_nodes(&self, each: &mut dyn FnMut(&[usize]));
}

/// The elements of `effect` for the model described by `context`.
pub fn build(effect: Effect, context: &ModelContext) -> Box<dyn EffectElements> {
    match effect {
        Effect::FoldHinges => Box::new(fold_hinges::fold_hinges(context)),
        Effect::Strings => Box::new(strings::Strings::new(context)),
        Effect::PanelBending => Box::new(panel_bending::panel_bending(context)),
        Effect::PanelStretching => Box::new(panel_stretching::PanelStretching::new(context)),
        Effect::Gravity => Box::new(gravity::Gravity::new(context)),
        Effect::CoverContact => Box::new(cover_contact::cover_contact(context)),
    }
}
