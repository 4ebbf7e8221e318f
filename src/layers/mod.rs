//! The layered prototype as flat pieces, one set per material, in mm.
//!
//! From the paper's "Demonstrative prototypes": the Ice-paper base with engraved hinge bands,
//! glue tabs and seam labels; adhesive sheets; 0.5 mm plastic covers at 92.5 % of each panel,
//! clear of the hinges; decorative paper; and the string anchors, holes through every layer
//! they cross. The base is laid out as seen from the cell's inner (concave at rest) face, which
//! takes the decorative paper. The covers go on the outer face, where no crease folds shut
//! (see [`clearance`]), so they and their adhesive are mirrored.

mod anchors;
mod base;
mod bom;
mod clearance;
mod layout;
mod material;
mod panel_piece;
mod piece;
pub mod polygon;

pub use anchors::AnchorPlan;
pub use base::FlatPanel;
pub use bom::{BandLine, BillOfMaterials, MaterialLine};
pub use clearance::{Clearance, HingeClearance, clearance, section_gap};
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
    /// For each panel (in [`Panel::ALL`] order), the distance of its cover from its first and
    /// second crease, in the panel plane (mm).
    pub cover_gaps: [[f64; 2]; 4],
    /// The base pieces' panels as laid flat, in fan order: the crease pattern.
    pub fans: Vec<Vec<FlatPanel>>,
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
    let mut cover_gaps = [[0.0; 2]; 4];
    for panel in Panel::ALL {
        let flat = &base.panels[panel.index()];
        let cover = panel_piece::cover(flat, fab, &anchors);
        warnings.extend(cover.warnings);
        cover_gaps[panel.index()] = cover.crease_gaps;
        covers.push(cover.piece);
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
    Ok(Fabrication { pieces, anchors, warnings, cover_gaps, fans: base.fans })
}
