//! The cell as it will be built: the fabricated pieces, the bill of materials, and the energy
//! model with the strings at the anchor holes and made of whole band strands.

use super::{BillOfMaterials, Clearance, Fabrication, FabricationError, clearance, fabricate};
use crate::design::Design;
use crate::mechanics::{EnergyModel, StringSet};

/// The fabricated cell and its mechanics.
pub struct AsBuilt {
    /// Every piece, and the anchor plan.
    pub fabrication: Fabrication,
    /// Materials and band cut list.
    pub bom: BillOfMaterials,
    /// The energy model with the strings as built.
    pub model: EnergyModel,
    /// How close the covers come across each hinge between rest and reverted.
    pub clearance: Clearance,
}

/// Fabricates `design` and builds its as-built model from the paper's model `ideal`.
///
/// The anchor holes shorten the strings' spans (see [`super::AnchorPlan`]) and the
/// strings are whole strands of the chosen band, so both their span and their area can differ
/// from the design's.
pub fn as_built(design: &Design, ideal: &EnergyModel) -> Result<AsBuilt, FabricationError> {
    let fabrication = fabricate(design)?;
    let strings = ideal.strings();
    let bom = BillOfMaterials::new(design, &fabrication, strings.rest_length)?;
    let built = StringSet::anchored(strings.law, bom.area_built, strings.rest_length, fabrication.anchors.span_factors);
    let model = ideal.with_strings(built);
    let clearance = clearance(ideal.cell(), &fabrication, design.fabrication());
    Ok(AsBuilt { fabrication, bom, model, clearance })
}
