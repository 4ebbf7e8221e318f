//! The elastic strings of one cell: their material, rest length and where they are anchored.

use super::OgdenLaw;
use crate::pattern::StringPair;

/// One string (band, or bundle of bands) across the cell's width.
#[derive(Debug, Clone, PartialEq)]
pub struct Strand {
    /// Which pair of far corners it spans.
    pub pair: StringPair,
    /// Cross-sectional area (mm²).
    pub area: f64,
    /// Span between its anchors as a fraction κ of the cell width W. Anchors at the panel corners
    /// give 1; anchor holes inset from the corners give less (see [`StringSet::anchored`]). The
    /// strand is cut to `κ·W_s` between its anchors, so its stretch is W / W_s whatever κ is.
    pub span_factor: f64,
}

/// The strings of one cell, all of one material and one rest length W_s.
#[derive(Debug, Clone, PartialEq)]
pub struct StringSet {
    /// The string material.
    pub law: OgdenLaw,
    /// Rest length W_s in terms of the cell width (mm): the strings are taut where W > W_s. A
    /// strand's own length between its anchors is `span_factor · W_s`.
    pub rest_length: f64,
    /// The strings; their areas add up to A_s.
    pub strands: Vec<Strand>,
}

impl StringSet {
    /// The paper's model: strings anchored at the panel corners, spanning exactly W, with total
    /// cross-section `total_area` (A_s) shared by the front and the rear pair.
    pub fn corner_anchored(law: OgdenLaw, total_area: f64, rest_length: f64) -> Self {
        Self::anchored(law, total_area, rest_length, [1.0, 1.0])
    }

    /// Strings whose front and rear spans are `span_factors` times W.
    ///
    /// An anchor hole on panel A1 at `(a − δa)·e_X + (c − δc)·e_c1` spans `2(c − δc)·sin(ψ/2)` to
    /// its mirror on A2: the span is W scaled by `1 − δc/c`, whatever the inset along X. Shorter
    /// spans carry shorter strands, so they store less energy at the same stretch.
    pub fn anchored(law: OgdenLaw, total_area: f64, rest_length: f64, span_factors: [f64; 2]) -> Self {
        let strands = StringPair::ALL
            .into_iter()
            .zip(span_factors)
            .map(|(pair, span_factor)| Strand { pair, area: 0.5 * total_area, span_factor })
            .collect();
        StringSet { law, rest_length, strands }
    }

    /// Total cross-section A_s (mm²).
    pub fn total_area(&self) -> f64 {
        self.strands.iter().map(|strand| strand.area).sum()
    }

    /// The strands' effective cross-section `Σ A_j κ_j` (mm²): their volume over W_s.
    fn effective_area(&self) -> f64 {
        self.strands.iter().map(|strand| strand.area * strand.span_factor).sum()
    }

    /// Stored energy `Σ A_j·(κ_j W_s)·𝒲(W / W_s)` at cell width `width` (N·mm).
    pub fn energy(&self, width: f64) -> f64 {
        self.effective_area() * self.rest_length * self.law.energy_density(width / self.rest_length)
    }

    /// dU_strings/dW at width `width`: `Σ A_j·κ_j·𝒲'(W / W_s)` (N).
    pub fn energy_slope(&self, width: f64) -> f64 {
        self.effective_area() * self.law.nominal_stress(width / self.rest_length)
    }

    /// The cell width at which the strands turn from slack to taut: W_s.
    pub fn taut_width(&self) -> f64 {
        self.rest_length
    }
}
