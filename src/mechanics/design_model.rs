//! The paper's rigid model of a validated design: its cell, its hinges (Eq. 22 or K_f given) and
//! its strings at the panel corners.

use super::{EnergyModel, OgdenLaw, StringSet, hinge_stiffness_eq22};
use crate::design::Design;
use crate::pattern::MorphCell;

/// K_f (N): the design's override, or Eq. 22.
pub fn hinge_stiffness(design: &Design) -> f64 {
    let h = design.hinges();
    h.k_f_override.unwrap_or_else(|| hinge_stiffness_eq22(design.pattern().a, h.panel_modulus, h.poisson, h.thickness))
}

/// The string material of the design.
pub fn string_law(design: &Design) -> OgdenLaw {
    let [alpha1, alpha2] = design.strings().ogden;
    OgdenLaw { modulus: design.strings().modulus, alpha1, alpha2 }
}

impl EnergyModel {
    /// The paper's rigid energy model of `design`, with the strings anchored at the panel corners;
    /// their rest length is W0 (just taut at rest) when the design leaves it out.
    pub fn of(design: &Design) -> EnergyModel {
        let cell = MorphCell::of(design.pattern());
        let rest_width = cell.at(cell.rest_s()).width;
        let rest_length = design.strings().rest_length.unwrap_or(rest_width);
        let strings = StringSet::corner_anchored(string_law(design), design.strings().area, rest_length);
        EnergyModel::new(cell, hinge_stiffness(design), strings)
    }
}
