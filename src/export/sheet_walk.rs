//! The one walk over a sheet that every sheet writer shares: the operations in cutting order, and
//! in each what it draws. A writer is a [`SheetSurface`]; the walk owns the order.
//!
//! The order matters at the laser: many cut in file order, so engraving comes first (while the
//! sheet is whole and flat), then the holes (a piece that drops out first leaves its holes
//! uncut), then the outlines; annotations last, never cut.

use super::Operation;
use crate::layers::polygon::P2;
use crate::layers::{Label, Sheet};

/// Stroke width of every cut (mm): a hairline, which print-driver lasers treat as a vector cut.
pub const HAIRLINE: f64 = 0.01;
/// Font size over a label's cap height, for the sans-serif text of SVG and PDF.
pub const FONT_PER_CAP: f64 = 1.4;
/// How far below a label's centre its baseline sits, in cap heights, in SVG and PDF.
pub const BASELINE_BELOW_CENTRE: f64 = 0.35;

/// What a sheet writer draws on.
pub trait SheetSurface {
    /// An operation's layer begins.
    fn begin(&mut self, _op: Operation) {}
    /// An operation's layer ends.
    fn end(&mut self, _op: Operation) {}
    /// A closed polygon: filled for engraving, a hairline for cuts.
    fn polygon(&mut self, op: Operation, points: &[P2]);
    /// A circle: the holes.
    fn circle(&mut self, op: Operation, centre: &P2, radius: f64);
    /// A label, centred on its point.
    fn label(&mut self, op: Operation, label: &Label);
}

/// Draws `sheet` on `surface`, operation by operation, in [`Operation::ALL`]'s order.
pub fn walk_sheet(sheet: &Sheet, surface: &mut dyn SheetSurface) {
    debug_assert!(sheet.pieces.iter().flat_map(|p| &p.outline).all(|p| p.x.is_finite() && p.y.is_finite()));
    for op in Operation::ALL {
        surface.begin(op);
        match op {
            Operation::Engrave => {
                for area in sheet.pieces.iter().flat_map(|p| &p.engraved) {
                    surface.polygon(op, area);
                }
            }
            Operation::InnerCut => {
                for hole in sheet.pieces.iter().flat_map(|p| &p.holes) {
                    surface.circle(op, &hole.center, hole.radius);
                }
            }
            Operation::OuterCut => {
                surface.polygon(op, &sheet.reference);
                for piece in &sheet.pieces {
                    surface.polygon(op, &piece.outline);
                }
            }
            Operation::Annotate => {
                for label in sheet.pieces.iter().flat_map(|p| &p.labels).chain(std::iter::once(&sheet.reference_label))
                {
                    surface.label(op, label);
                }
            }
        }
        surface.end(op);
    }
}
