//! The layered prototype as flat pieces, one set per material, in mm.
//!
//! From the bottom up (paper, "Demonstrative prototypes"): the Ice-paper base with engraved hinge
//! bands, glue tabs and seam labels; adhesive sheets; 0.5 mm plastic covers at 92.5 % of each
//! panel, clear of the hinges; decorative paper on the outer faces; and the string anchors,
//! holes through every layer they cross. The base, covers and adhesive are seen from the inside
//! of the cell (the face the covers go on); decorative pieces, for the outer face, are mirrored.

mod anchors;
mod base;
mod bom;
mod layout;
mod material;
mod panel_piece;
mod piece;
pub mod polygon;

pub use anchors::AnchorPlan;
pub use bom::{BandLine, BillOfMaterials, MaterialLine};
pub use layout::{REFERENCE_SIZE, Sheet, layout};
pub use material::Material;
pub use piece::{Hole, Label, Piece};

use crate::design::Design;
use crate::pattern::Panel;

/// Every piece of one cell, with what the maker must know about them.
#[derive(Debug, Clone, PartialEq)]
pub struct Fabrication {
    /// All pieces, base first.
    pub pieces: Vec<Piece>,
    /// Where the strings are anchored, and what that does to their span.
    pub anchors: AnchorPlan,
    /// Things the maker should know: covers trimmed to clear a hinge, and by how much.
    pub warnings: Vec<String>,
}

/// Why a design cannot be made as specified.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {reason}")]
pub struct FabricationError {
    /// The design key to change.
    pub field: String,
    /// Its value, with unit.
    pub value: String,
    /// Why, and what to do.
    pub reason: String,
}

/// Lays out every piece of `design`'s cell.
pub fn fabricate(design: &Design) -> Result<Fabrication, FabricationError> {
    let cell = design.cell();
    let fab = &design.fabrication;
    let anchors = AnchorPlan::new(&cell, fab)?;
    let base = base::base_pieces(&cell, fab, &anchors)?;
    let mut warnings = Vec::new();
    let mut pieces = base.pieces;
    let mut covers = Vec::new();
    let mut decor = Vec::new();
    for panel in Panel::ALL {
        let flat = &base.panels[panel.index()];
        let (cover, trims) = panel_piece::cover(flat, fab, &anchors);
        warnings.extend(trims);
        covers.push(cover);
        let (piece, notch) = panel_piece::decorative(flat, fab, &anchors);
        warnings.extend(notch);
        decor.push(piece);
    }
    let adhesive: Vec<Piece> = covers
        .iter()
        .map(|cover| cover.as_adhesive(&format!("adhesive, {}", cover.name)))
        .chain(decor.iter().map(|piece| piece.as_adhesive(&format!("adhesive, {}", piece.name))))
        .chain(base.tabs.iter().map(|tab| tab.as_adhesive(&tab.name)))
        .collect();
    pieces.extend(covers);
    pieces.extend(adhesive);
    pieces.extend(decor);
    Ok(Fabrication { pieces, anchors, warnings })
}
