//! `strings`: the tension-only Ogden strings across the front and rear corner pairs of every
//! cell (the paper's model: corner anchors, W_s), each row of a sheet with its own bands.

use super::bars::{self, BarElement};
use super::{Accumulator, EffectElements, ModelContext};
use crate::design::Effect;
use crate::mechanics::{EnergyModel, OgdenLaw, SheetModel, StringSet};
use crate::simulation::Bar;
use nalgebra::Vector3;

/// The strings, as bars, grouped by row: one law per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Strings {
    rows: Vec<(OgdenLaw, Vec<BarElement>)>,
}

impl Strings {
    /// A bar per string segment between its pair's far corners, with its row's bands (A_s
    /// shared by the cell's two pairs).
    pub fn new(context: &ModelContext) -> Strings {
        let pattern = &context.mesh.pattern;
        // A one-cell mesh is the design's cell, with the design's bands, whatever rows its
        // tessellation table programs.
        let row_sets: Vec<StringSet> = if pattern.shape == [1, 1] {
            vec![EnergyModel::of(context.design).strings().clone()]
        } else {
            let sheet = SheetModel::of(context.design);
            (0..pattern.shape[0]).map(|row| sheet.row_strings(row).clone()).collect()
        };
        let segments = &pattern.strings;
        let rows = row_sets
            .iter()
            .enumerate()
            .map(|(row, set)| {
                let bars = segments
                    .iter()
                    .filter(|segment| segment.cell[0] == row)
                    .map(|segment| {
                        let strand = set.strands.iter().find(|s| s.pair == segment.pair).expect("a strand per pair");
                        BarElement {
                            nodes: segment.anchors,
                            bar: Bar { length: strand.span_factor * set.rest_length, area: strand.area },
                        }
                    })
                    .collect();
                (set.law, bars)
            })
            .collect();
        Strings { rows }
    }
}

impl EffectElements for Strings {
    fn effect(&self) -> Effect {
        Effect::Strings
    }

    fn element_count(&self) -> usize {
        self.rows.iter().map(|(_, bars)| bars.len()).sum()
    }

    fn energy(&self, x: &[Vector3<f64>]) -> f64 {
        self.rows.iter().map(|(law, bars)| bars::energy(bars, law, x)).sum()
    }

    fn assemble(&self, x: &[Vector3<f64>], sum: &mut Accumulator) -> f64 {
        self.rows.iter().map(|(law, bars)| bars::assemble(bars, law, x, sum)).sum()
    }

    fn element_nodes(&self, each: &mut dyn FnMut(&[usize])) {
        self.rows.iter().flat_map(|(_, bars)| bars).for_each(|bar| each(&bar.nodes));
    }
}
