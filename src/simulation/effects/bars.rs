//! What the bar effects share: bars between node pairs under one law.

use super::Accumulator;
use crate::simulation::{Bar, BarLaw};
use nalgebra::Vector3;

/// A bar between two nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarElement {
    /// Its end nodes.
    pub nodes: [usize; 2],
    /// Its rest length and section.
    pub bar: Bar,
}

/// The energy of `elements` under `law` at `x` (N·mm).
pub fn energy(elements: &[BarElement], law: &dyn BarLaw, x: &[Vector3<f64>]) -> f64 {
    elements.iter().map(|e| e.bar.energy(law, &x[e.nodes[0]], &x[e.nodes[1]])).sum()
}

/// Adds the gradient and Hessian of `elements` into `sum`; returns their energy (N·mm).
pub fn assemble(elements: &[BarElement], law: &dyn BarLaw, x: &[Vector3<f64>], sum: &mut Accumulator) -> f64 {
    let mut total = 0.0;
    for element in elements {
        let [a, b] = element.nodes;
        total += element.bar.energy(law, &x[a], &x[b]);
        let g = element.bar.gradient(law, &x[a], &x[b]);
        let h = element.bar.hessian(law, &x[a], &x[b]);
        sum.add(&element.nodes, g.as_slice(), |r, c| h[(r, c)]);
    }
    total
}
