//! `strings`: the tension-only Ogden strings across the front and rear corner pairs (the paper's
//! model: corner anchors, W_s).

use super::bars::{self, BarElement};
use super::{Accumulator, EffectElements, ModelContext};
use crate::design::Effect;
use crate::mechanics::{EnergyModel, OgdenLaw, string_law};
use crate::simulation::Bar;
use nalgebra::Vector3;

/// The strings, as bars.
#[derive(Debug, Clone, PartialEq)]
pub struct Strings {
    law: OgdenLaw,
    bars: Vec<BarElement>,
}

impl Strings {
    /// A bar per string between its pair's far corners, A_s shared by the two pairs.
    pub fn new(context: &ModelContext) -> Strings {
        let model = EnergyModel::of(context.design);
        let set = model.strings();
        let bars = context
            .mesh
            .pattern
            .strings
            .iter()
            .zip(&set.strands)
            .map(|(segment, strand)| {
                debug_assert_eq!(segment.pair, strand.pair);
                BarElement {
                    nodes: segment.anchors,
                    bar: Bar { length: strand.span_factor * set.rest_length, area: strand.area },
                }
            })
            .collect();
        Strings { law: string_law(context.design), bars }
    }
}

impl EffectElements for Strings {
    fn effect(&self) -> Effect {
        Effect::Strings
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
}
