//! The cell or sheet as it will be built: the fabricated pieces, the bill of materials, and the
//! energy model with the strings at the anchor holes and made of whole band strands.

use super::{
    AnchorPlan, BillOfMaterials, Clearance, Fabrication, FabricationError, clearance, fabricate, strands_per_string,
};
use crate::design::Design;
use crate::mechanics::{EnergyModel, SheetModel, StringSet};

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

/// The rigid model of `design`'s sheet (`ideal`, strings at the panel corners) as built: each
/// row's strings at the sheet's anchor holes and made of whole strands of the band, as
/// [`super::sheet_bands()`] cuts them, their span and area as on a cell built alone, with the
/// sheet's `anchors` ([`super::sheet_anchors()`]).
pub fn sheet_as_built(design: &Design, ideal: &SheetModel, anchors: &AnchorPlan) -> SheetModel {
    let [width, thickness] = design.fabrication().band_section;
    let strings = (0..ideal.shape()[0])
        .map(|row| {
            let strings = ideal.row_strings(row);
            let strands = strands_per_string(strings.total_area(), [width, thickness]);
            // Two strings a cell, each of `strands` strands.
            let area = 2.0 * strands as f64 * width * thickness;
            StringSet::anchored(strings.law, area, strings.rest_length, anchors.span_factors)
        })
        .collect();
    ideal.with_strings_of_rows(strings)
}
