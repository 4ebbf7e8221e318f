//! `panel_stretching`: Green–Lagrange bars (E_p, A_p) along every panel edge and internal edge.

use super::bars::{self, BarElement};
use super::{Accumulator, EffectElements, ModelContext};
use crate::design::Effect;
use crate::simulation::{Bar, LinearGreenLagrange};
use nalgebra::Vector3;

/// The panels' bars.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelStretching {
    law: LinearGreenLagrange,
    bars: Vec<BarElement>,
}

impl PanelStretching {
    /// A bar on every mesh edge, stress-free at rest.
    pub fn new(context: &ModelContext) -> PanelStretching {
        let x = context.rest;
        let area = context.scene.bar_area;
        let bars = context
            .mesh
            .edges
            .iter()
            .map(|edge| {
                let [a, b] = edge.nodes;
                BarElement { nodes: edge.nodes, bar: Bar { length: (x[b] - x[a]).norm(), area } }
            })
            .collect();
        PanelStretching { law: LinearGreenLagrange { modulus: context.scene.panel_modulus }, bars }
    }
}

impl EffectElements for PanelStretching {
    fn effect(&self) -> Effect {
        Effect::PanelStretching
    }

    fn element_count(&self) -> usize {
        self.bars.len()
    }

    fn energy(&self, x: &[Vector3<f64>]) -> f64 {
        bars::energy(&self.bars, &self.law, x)
    }

    fn assemble(&self, x: &[Vector3<f64>], sum: &mut Accumulator) -> f64 {
        bars::assemble(&self.bars, &self.law, x, sum)
    }

    fn element_nodes(&self, each: &mut dyn FnMut(&[usize])) {
        self.bars.iter().for_each(|bar| each(&bar.nodes));
    }
}
