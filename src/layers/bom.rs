//! The bill of materials and the band cut list.

use super::{BandFit, Fabrication, FabricationError, Material, Piece};
use crate::design::{Design, FabricationSpec};
use crate::pattern::{MorphCell, StringPair};

/// One material: how much, in how many pieces.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialLine {
    /// The material.
    pub material: Material,
    /// Number of pieces.
    pub pieces: usize,
    /// Area of all pieces (mm²).
    pub area: f64,
    /// Sheet thickness (mm).
    pub thickness: f64,
}

impl MaterialLine {
    /// The line of `material` among `pieces`.
    pub fn of(material: Material, pieces: &[Piece], fab: &FabricationSpec) -> MaterialLine {
        let mine: Vec<&Piece> = pieces.iter().filter(|p| p.material == material).collect();
        MaterialLine {
            material,
            pieces: mine.len(),
            area: mine.iter().map(|p| p.area()).sum(),
            thickness: material.thickness(fab),
        }
    }
}

/// `count` strands, in words: "1 strand", "3 strands".
pub fn strands(count: usize) -> String {
    format!("{count} strand{}", if count == 1 { "" } else { "s" })
}

/// One string of the cell, made of strands of the chosen band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandLine {
    /// Which string.
    pub position: StringPair,
    /// Strands (cut bands) in this string.
    pub strands: usize,
    /// Cross-section of one strand (mm²).
    pub strand_area: f64,
    /// Length between the knots, unstretched (mm): the anchor span times W_s / W.
    pub rest_length: f64,
    /// The anchor holes' distance with the cell at rest (mm), which the strand spans once tied.
    pub hole_spacing: f64,
    /// Length to cut one strand, with the tying allowance at both ends (mm).
    pub cut_length: f64,
}

impl BandLine {
    /// How the strand sits once tied, the cell at rest.
    pub fn fit(&self) -> BandFit {
        BandFit::of(self.rest_length, self.hole_spacing)
    }
}

/// How many bands to buy: each, cut open, is a strip twice its flat length, from which whole
/// strands are cut.
#[derive(Debug, Clone, PartialEq)]
pub struct BandPurchase {
    /// Flat length of one band as sold (mm).
    pub flat_length: f64,
    /// Strands one band gives.
    pub strands_per_band: usize,
    /// Bands to buy for every strand of the cell.
    pub bands: usize,
}

impl BandPurchase {
    /// The bands of `fab` to buy for `strands` strands, the longest `longest` mm to cut; refused
    /// when that strand is longer than a band cut open.
    pub fn for_strands(fab: &FabricationSpec, longest: f64, strands: usize) -> Result<BandPurchase, FabricationError> {
        let strip = 2.0 * fab.band_flat_length;
        let strands_per_band = (strip / longest).floor() as usize;
        if strands_per_band == 0 {
            return Err(FabricationError {
                field: "fabrication.band_flat_length".into(),
                value: format!("{} mm", fab.band_flat_length),
                reason: format!(
                    "cut open, a band is a {strip} mm strip, shorter than one strand ({longest:.1} mm with the tying allowance); use longer bands or a smaller fabrication.tie_allowance"
                ),
            });
        }
        Ok(BandPurchase {
            flat_length: fab.band_flat_length,
            strands_per_band,
            bands: strands.div_ceil(strands_per_band),
        })
    }
}

/// Everything to buy and cut for one cell.
#[derive(Debug, Clone, PartialEq)]
pub struct BillOfMaterials {
    /// One line per material.
    pub materials: Vec<MaterialLine>,
    /// One line per string.
    pub bands: Vec<BandLine>,
    /// Tying allowance at each end of a strand (mm).
    pub tie_allowance: f64,
    /// The cross-section the design asks for (A_s, mm²).
    pub area_design: f64,
    /// The cross-section of the strands as cut (mm²).
    pub area_built: f64,
    /// The bands to buy.
    pub purchase: BandPurchase,
}

impl BillOfMaterials {
    /// The bill for `fabrication` of `design`, with string rest length `rest_length` (W_s, mm);
    /// refused when a strand is longer than a band cut open.
    pub fn new(
        design: &Design,
        fabrication: &Fabrication,
        rest_length: f64,
    ) -> Result<BillOfMaterials, FabricationError> {
        let materials =
            Material::ALL.iter().map(|&m| MaterialLine::of(m, &fabrication.pieces, design.fabrication())).collect();
        let fab = design.fabrication();
        let strand_area = fab.band_section[0] * fab.band_section[1];
        let strands = super::strands_per_string(design.strings().area, fab.band_section);
        let cell = MorphCell::of(design.pattern());
        let rest_width = cell.at(cell.rest_s()).width;
        let bands: Vec<BandLine> = StringPair::ALL
            .into_iter()
            .zip(fabrication.anchors.span_factors)
            .map(|(position, kappa)| {
                let rest = kappa * rest_length;
                BandLine {
                    position,
                    strands,
                    strand_area,
                    rest_length: rest,
                    hole_spacing: kappa * rest_width,
                    cut_length: rest + 2.0 * fab.tie_allowance,
                }
            })
            .collect();
        let area_built = bands.iter().map(|b| b.strands as f64 * b.strand_area).sum();
        let longest = bands.iter().map(|b| b.cut_length).fold(0.0, f64::max);
        let total: usize = bands.iter().map(|b| b.strands).sum();
        let purchase = BandPurchase::for_strands(fab, longest, total)?;
        Ok(BillOfMaterials {
            materials,
            bands,
            tie_allowance: fab.tie_allowance,
            area_design: design.strings().area,
            area_built,
            purchase,
        })
    }

    /// The bill as CSV: one row per material, then one per string.
    pub fn to_csv(&self) -> String {
        let mut out = String::from(
            "item,description,thickness_mm,pieces,area_mm2,strands,strand_section_mm2,rest_length_mm,cut_length_mm,hole_spacing_at_rest_mm\n",
        );
        for line in &self.materials {
            out += &format!(
                "{},{},{:.2},{},{:.1},,,,,\n",
                line.material.key(),
                line.material.description(),
                line.thickness,
                line.pieces,
                line.area
            );
        }
        for band in &self.bands {
            out += &format!(
                "band {},latex band strands (cut length includes {:.1} mm per end for tying),,,,{},{:.3},{:.3},{:.3},{:.3}\n",
                band.position.name(),
                self.tie_allowance,
                band.strands,
                band.strand_area,
                band.rest_length,
                band.cut_length,
                band.hole_spacing
            );
        }
        let buy = &self.purchase;
        out += &format!(
            "bands to buy,Mobilon Band {0:.0} latex bands ({0:.0} mm flat; cut open each gives {1}),,{2},,,,,,\n",
            buy.flat_length,
            strands(buy.strands_per_band),
            buy.bands
        );
        out
    }
}
