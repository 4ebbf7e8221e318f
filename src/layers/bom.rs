//! The bill of materials and the band cut list.

use super::{Fabrication, Material};
use crate::design::Design;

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

/// One string of the cell, made of strands of the chosen band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandLine {
    /// "front" or "rear".
    pub position: &'static str,
    /// Strands (cut bands) in this string.
    pub strands: usize,
    /// Cross-section of one strand (mm²).
    pub strand_area: f64,
    /// Length between the anchors at rest (mm): the anchor span times W_s / W.
    pub rest_length: f64,
    /// Length to cut one strand, with the tying allowance at both ends (mm).
    pub cut_length: f64,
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
}

impl BillOfMaterials {
    /// The bill for `fabrication` of `design`, with string rest length `rest_length` (W_s, mm).
    pub fn new(design: &Design, fabrication: &Fabrication, rest_length: f64) -> BillOfMaterials {
        let materials = Material::ALL
            .iter()
            .map(|&material| {
                let pieces: Vec<_> = fabrication.pieces.iter().filter(|p| p.material == material).collect();
                MaterialLine {
                    material,
                    pieces: pieces.len(),
                    area: pieces.iter().map(|p| p.area()).sum(),
                    thickness: material.thickness(&design.fabrication),
                }
            })
            .collect();
        let fab = &design.fabrication;
        let strand_area = fab.band_section[0] * fab.band_section[1];
        let per_string = 0.5 * design.strings.area;
        let strands = ((per_string / strand_area).round() as usize).max(1);
        let bands: Vec<BandLine> = ["front", "rear"]
            .iter()
            .zip(fabrication.anchors.span_factors)
            .map(|(&position, kappa)| {
                let rest = kappa * rest_length;
                BandLine {
                    position,
                    strands,
                    strand_area,
                    rest_length: rest,
                    cut_length: rest + 2.0 * fab.tie_allowance,
                }
            })
            .collect();
        let area_built = bands.iter().map(|b| b.strands as f64 * b.strand_area).sum();
        BillOfMaterials {
            materials,
            bands,
            tie_allowance: fab.tie_allowance,
            area_design: design.strings.area,
            area_built,
        }
    }

    /// The bill as CSV: one row per material, then one per string.
    pub fn to_csv(&self) -> String {
        let mut out = String::from(
            "item,description,thickness_mm,pieces,area_mm2,strands,strand_section_mm2,rest_length_mm,cut_length_mm\n",
        );
        for line in &self.materials {
            out += &format!(
                "{},{},{:.2},{},{:.1},,,,\n",
                line.material.key(),
                line.material.description(),
                line.thickness,
                line.pieces,
                line.area
            );
        }
        for band in &self.bands {
            out += &format!(
                "band {},latex band strands (cut length includes {:.1} mm per end for tying),,,,{},{:.3},{:.3},{:.3}\n",
                band.position, self.tie_allowance, band.strands, band.strand_area, band.rest_length, band.cut_length
            );
        }
        out
    }
}
