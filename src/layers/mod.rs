//! The layered prototype as flat pieces, one set per material, in mm.
//!
//! From the paper's "Demonstrative prototypes": the Ice-paper base with engraved hinge bands,
//! glue tabs and seam labels; adhesive sheets; 0.5 mm plastic covers at 92.5 % of each panel,
//! clear of the hinges; decorative paper; and the string anchors, holes through every layer
//! they cross. The base is laid out as seen from the cell's inner (concave at rest) face, which
//! takes the decorative paper. The covers go on the outer face, where no crease folds shut
//! (see [`mod@clearance`]), so they and their adhesive are mirrored.

mod anchors;
mod as_built;
mod band;
mod band_fit;
mod base;
mod bom;
mod clearance;
mod join_order;
mod label_fit;
mod layout;
mod material;
mod nesting;
pub mod net;
mod panel_piece;
mod piece;
mod piece_list;
pub mod polygon;
mod sheet_bands;
mod sheet_base;
mod sheet_bom;
mod sheet_layers;

pub use anchors::{AnchorPlan, HOLE_CLEARANCE, hole_for_strands, strands_per_string};
pub use as_built::{AsBuilt, as_built, sheet_as_built};
pub use band_fit::BandFit;
pub use base::FlatPanel;
pub use bom::{BandLine, BandPurchase, BillOfMaterials, MaterialLine, strands};
pub use clearance::{Clearance, CoverSection, HingeClearance, clearance, section_gap, standoff_for_clearance};
pub use join_order::{JoinPlan, JoinStep, join_plan};
pub use label_fit::{LABEL_GAP, MIN_LABEL_HEIGHT};
pub use layout::{REFERENCE_SIZE, Sheet, layout};
pub use material::Material;
pub use panel_piece::PanelLayers;
pub use piece::{Face, Hole, Label, Piece};
pub use piece_list::{PieceLine, piece_lines};
pub use sheet_bands::{RowBands, SheetBands, sheet_bands};
pub use sheet_base::{PassedOver, SheetBase, sheet_anchors, sheet_base};
pub use sheet_bom::sheet_bom_csv;
pub use sheet_layers::{CoverStandoff, SheetLayers, sheet_layers};

use crate::design::{Design, FabricationSpec};
use crate::pattern::{MorphCell, Panel};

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
    /// Where each panel's cover and decorative paper sit on it, in [`Panel::ALL`] order.
    pub panel_layers: Vec<PanelLayers>,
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

/// The largest hinge band width, as a fraction of the narrowest panel (the distance between its
/// two crease edges' opposite sides): a band takes half its width from each panel it joins.
const MAX_HINGE_WIDTH_FRACTION: f64 = 0.5;
/// The thickest cover, as a fraction of the narrowest panel.
const MAX_COVER_THICKNESS_FRACTION: f64 = 0.5;

/// The fabrication keys whose sense depends on the panels' size, checked against them.
fn check_against_panels(cell: &MorphCell, fab: &FabricationSpec) -> Result<(), FabricationError> {
    let (sin_a, sin_b) = (cell.alpha().sin(), cell.beta().sin());
    let narrowest = [cell.a() * sin_a, cell.c() * sin_a, cell.b() * sin_b, cell.c() * sin_b]
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    for (field, value, fraction, what) in [
        (
            "fabrication.hinge_width",
            fab.hinge_width,
            MAX_HINGE_WIDTH_FRACTION,
            "a hinge band takes half its width from each panel",
        ),
        (
            "fabrication.cover_thickness",
            fab.cover_thickness,
            MAX_COVER_THICKNESS_FRACTION,
            "a cover this thick is no longer a sheet on its panel",
        ),
    ] {
        if value > fraction * narrowest {
            return Err(FabricationError {
                field: field.into(),
                value: format!("{value} mm"),
                reason: format!(
                    "is more than {fraction} of the narrowest panel ({narrowest:.3} mm across): {what}; use at most {:.3} mm",
                    fraction * narrowest
                ),
            });
        }
    }
    Ok(())
}

/// Lays out every piece of `design`'s cell.
pub fn fabricate(design: &Design) -> Result<Fabrication, FabricationError> {
    let cell = MorphCell::of(design.pattern());
    let fab = design.fabrication();
    let anchors = AnchorPlan::new(&cell, fab, strands_per_string(design.strings().area, fab.band_section))?;
    check_against_panels(&cell, fab)?;
    let base = base::base_pieces(&cell, fab, &anchors)?;
    let mut warnings = anchors.notes.clone();
    warnings.extend(base.notes);
    let mut pieces = base.pieces;
    let mut covers = Vec::new();
    let mut decor = Vec::new();
    let mut cover_gaps = [[0.0; 2]; 4];
    let mut panel_layers = Vec::new();
    for panel in Panel::ALL {
        let flat = &base.panels[panel.index()];
        let cover = panel_piece::cover(flat, fab, &anchors);
        let paper = panel_piece::decorative(flat, fab, &anchors);
        panel_layers.push(panel_piece::panel_layers(flat, &cover, &paper));
        warnings.extend(cover.warnings);
        warnings.extend(paper.warning);
        cover_gaps[panel.index()] = cover.crease_gaps;
        covers.push(cover.piece);
        decor.push(paper.piece);
    }
    let adhesive: Vec<Piece> = covers
        .iter()
        .map(|cover| cover.as_adhesive(&cover.name))
        .chain(decor.iter().map(|piece| piece.as_adhesive(&piece.name)))
        .chain(base.tabs.iter().map(|tab| tab.as_adhesive(&tab.name)))
        .collect();
    for piece in covers.iter().chain(&decor) {
        if !(polygon::is_simple(&piece.outline) && polygon::signed_area(&piece.outline) > 0.0) {
            let field =
                if piece.material == Material::Cover { "fabrication.cover_scale" } else { "fabrication.decor_margin" };
            return Err(FabricationError {
                field: field.into(),
                value: format!(
                    "{} (with hinge_width {} mm)",
                    if piece.material == Material::Cover { fab.cover_scale } else { fab.decor_margin },
                    fab.hinge_width
                ),
                reason: format!(
                    "leaves nothing of {} once it clears the hinge bands; use a smaller margin or narrower hinges",
                    piece.name
                ),
            });
        }
    }
    pieces.extend(covers);
    pieces.extend(adhesive);
    pieces.extend(decor);
    Ok(Fabrication { pieces, anchors, warnings, cover_gaps, fans: base.fans, panel_layers })
}

/// The uniform template's cell and fabrication on a sheet of `rows` × `columns` cells, for tests.
#[cfg(test)]
pub(crate) fn uniform_sheet(rows: usize, columns: usize) -> Design {
    let text = include_str!("../../templates/sheets/uniform-4x3.toml")
        .replace("rows = 4 ", &format!("rows = {rows} "))
        .replace("columns = 3 ", &format!("columns = {columns} "));
    Design::from_toml(&text, &format!("uniform {rows} x {columns}")).expect("a valid sheet")
}
