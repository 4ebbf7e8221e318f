//! A sheet's band cut list: for each row, the strands of its strings (the design's per-row
//! `[tessellation.strings]` where it overrides `[strings]`), their rest and cut lengths, how many
//! (one front and one rear string per cell), and the bands to buy.
//!
//! As on the cell, each strand is cut to κ·W_s between the holes (κ the anchor plan's span
//! factor), so its stretch stays W/W_s with the holes inset from the corners.

use super::bom::BandPurchase;
use super::{AnchorPlan, BandFit, FabricationError, strands_per_string};
use crate::design::Design;
use crate::pattern::{MorphCell, StringPair};

/// One row's strings at one position.
#[derive(Debug, Clone, PartialEq)]
pub struct RowBands {
    /// The row, 0 first.
    pub row: usize,
    /// Front or rear string of each cell.
    pub position: StringPair,
    /// How many such strings the row has: one per cell.
    pub strings: usize,
    /// Strands in each string.
    pub strands: usize,
    /// Length between the knots, unstretched (mm): κ·W_s.
    pub rest_length: f64,
    /// The anchor holes' distance with the sheet at rest, as assembled (mm): κ·W0.
    pub hole_spacing: f64,
    /// Length to cut one strand, with the tying allowance at both ends (mm).
    pub cut_length: f64,
}

impl RowBands {
    /// How each strand sits once tied, the sheet at rest.
    pub fn fit(&self) -> BandFit {
        BandFit::of(self.rest_length, self.hole_spacing)
    }
}

/// Every row's strings and the bands to buy for them.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetBands {
    /// One line per row and position.
    pub rows: Vec<RowBands>,
    /// Tying allowance at each end of a strand (mm).
    pub tie_allowance: f64,
    /// The bands to buy.
    pub purchase: BandPurchase,
}

/// The band cut list of `design`'s sheet with its anchor holes `anchors`; refused when a strand
/// is longer than a band cut open.
pub fn sheet_bands(design: &Design, anchors: &AnchorPlan) -> Result<SheetBands, FabricationError> {
    let cell = MorphCell::of(design.pattern());
    let fab = design.fabrication();
    let spec = design.tessellation();
    let rest_width = cell.at(cell.rest_s()).width;
    let mut rows = Vec::new();
    for (row, strings) in spec.row_strings.iter().enumerate() {
        let rest = strings.rest_length.unwrap_or(rest_width);
        for (position, kappa) in StringPair::ALL.into_iter().zip(anchors.span_factors) {
            rows.push(RowBands {
                row,
                position,
                strings: spec.columns,
                strands: strands_per_string(strings.area, fab.band_section),
                rest_length: kappa * rest,
                hole_spacing: kappa * rest_width,
                cut_length: kappa * rest + 2.0 * fab.tie_allowance,
            });
        }
    }
    let longest = rows.iter().map(|r| r.cut_length).fold(0.0, f64::max);
    let total: usize = rows.iter().map(|r| r.strings * r.strands).sum();
    let purchase = BandPurchase::for_strands(fab, longest, total)?;
    Ok(SheetBands { rows, tie_allowance: fab.tie_allowance, purchase })
}

impl SheetBands {
    /// The list as CSV: a line per row and position, then the bands to buy.
    pub fn to_csv(&self) -> String {
        let mut out =
            String::from("row,string,strings,strands_each,rest_length_mm,cut_length_mm,hole_spacing_at_rest_mm\n");
        for line in &self.rows {
            out += &format!(
                "{},{},{},{},{:.3},{:.3},{:.3}\n",
                line.row + 1,
                line.position.name(),
                line.strings,
                line.strands,
                line.rest_length,
                line.cut_length,
                line.hole_spacing
            );
        }
        let buy = &self.purchase;
        out += &format!(
            "bands to buy,Mobilon Band {0:.0} latex bands ({0:.0} mm flat; cut open each gives {1}; cut lengths include {2:.1} mm per end for tying),{3},,,,\n",
            buy.flat_length,
            super::strands(buy.strands_per_band),
            self.tie_allowance,
            buy.bands
        );
        out
    }
}
