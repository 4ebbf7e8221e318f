//! The design file as written: TOML tables in the units people use (mm, MPa, degrees).

use serde::{Deserialize, Serialize};

/// The whole design file. Unknown keys are errors.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Design name; defaults to the file's stem.
    pub name: Option<String>,
    /// `[pattern]`: the cell geometry.
    pub pattern: PatternTable,
    /// `[hinges]`: the fold hinges; the paper's values when omitted.
    #[serde(default)]
    pub hinges: HingesTable,
    /// `[strings]`: the elastic strings; the paper's values when omitted.
    #[serde(default)]
    pub strings: StringsTable,
    /// `[fabrication]`: sheets, laser and layer dimensions; the paper's prototype when omitted.
    #[serde(default)]
    pub fabrication: FabricationTable,
    /// `[tessellation]`: a sheet of rows × columns cells; one cell when omitted.
    #[serde(default)]
    pub tessellation: TessellationTable,
    /// `[simulation]`: a bar-and-hinge scene for `morphcut simulate`; ignored by the other commands.
    pub simulation: Option<super::SimulationTable>,
}

/// `[tessellation]`: how many cells, and the strings of each row where they differ.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TessellationTable {
    /// Rows, along crease X (the period X − Y); row 1 (R1 on the pieces) first.
    #[serde(default = "one")]
    pub rows: i64,
    /// Columns, across the width (the period c1 − c2).
    #[serde(default = "one")]
    pub columns: i64,
    /// `[tessellation.strings]`: per-row values, each an array with one entry per row.
    #[serde(default)]
    pub strings: RowStringsTable,
}

fn one() -> i64 {
    1
}

impl Default for TessellationTable {
    fn default() -> Self {
        TessellationTable { rows: 1, columns: 1, strings: RowStringsTable::default() }
    }
}

/// `[tessellation.strings]`: the strings of each row, where they differ from `[strings]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RowStringsTable {
    /// W_s of each row (mm).
    pub rest_length: Option<Vec<f64>>,
    /// E_s of each row (MPa).
    pub modulus: Option<Vec<f64>>,
    /// A_s of each row's cells (mm², per cell).
    pub area: Option<Vec<f64>>,
}

impl RowStringsTable {
    /// Whether every row sets its own `key` (`rest_length`, `modulus` or `area`), so that the
    /// same key of `[strings]` changes nothing.
    pub fn sets(&self, key: &str) -> bool {
        match key {
            "rest_length" => self.rest_length.is_some(),
            "modulus" => self.modulus.is_some(),
            "area" => self.area.is_some(),
            _ => false,
        }
    }
}

/// `[fabrication]`. Every length in mm.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct FabricationTable {
    /// Sheet size [width, height] the laser cuts from.
    pub sheet: [f64; 2],
    /// Gap between pieces, and between pieces and the sheet edge.
    pub spacing: f64,
    /// Laser kerf; cut outlines are offset by half of it. 0 turns compensation off.
    pub kerf: f64,
    /// Width of the engraved hinge bands (1.5 mm in the paper).
    pub hinge_width: f64,
    /// Hinge band length; the crease length less twice `hinge_end_clearance` when omitted.
    pub hinge_length: Option<f64>,
    /// Unengraved length left at each end of a crease.
    pub hinge_end_clearance: f64,
    /// Depth of the glue tabs.
    pub tab_depth: f64,
    /// Cover size as a fraction of the panel's dimensions (0.925 in the paper).
    pub cover_scale: f64,
    /// Cover sheet thickness (0.5 mm in the paper).
    pub cover_thickness: f64,
    /// Margin of the decorative paper inside the panel's free edges.
    pub decor_margin: f64,
    /// Distance of each anchor hole's centre from both edges at the panel's far corner.
    pub anchor_inset: f64,
    /// Diameter of the anchor holes; sized to pass the strands when omitted.
    pub anchor_hole: Option<f64>,
    /// Cross-section of one band strand [width, thickness] (Mobilon 55x2x0.3: [2.0, 0.3]).
    pub band_section: [f64; 2],
    /// Band length added at each end for tying it off at the anchor.
    pub tie_allowance: f64,
    /// Flat length of one band as sold (Mobilon Band 55: 55 mm); cut open, it gives a strip
    /// twice as long, from which the strands are cut.
    pub band_flat_length: f64,
    /// The narrowest strip of material the laser must leave between two cuts, engravings or a
    /// cut and an engraving (a web).
    pub min_web: f64,
    /// The clearance between covers across a hinge below which the build warns: what a
    /// laser-cut sheet and a hand-glued stack can be trusted to hold.
    pub min_clearance: f64,
    /// How many seams to glue a laser sheet saved is worth, in choosing a sheet's net: a piece
    /// more is a seam more. 0 cuts the net of fewest pieces, whatever the sheets it takes.
    pub seams_per_sheet: f64,
    /// Mass per area of each layer's stock (g/m²), for the simulation's `gravity`.
    pub areal_density: ArealDensityTable,
}

/// `[fabrication.areal_density]`: what each layer's stock weighs (g/m², paper's "gsm").
///
/// The defaults, and where they come from:
/// - `base` 200: Durilla Ice Paper has no published grammage that we found; 0.25 mm of
///   paper–film–paper at 0.8 g/cm³, a usual density for paperboard. Weigh a sheet and set it.
/// - `adhesive` 94: 3M's technical data for 8153LE gives 88 µm of 300LSE adhesive; at
///   1.071 g/cm³, the density 3M uses to turn its acrylic coat weights into thickness.
/// - `cover` 1.38 g/cm³ × `cover_thickness` when omitted (690 at 0.5 mm): the density of PET.
/// - `decorative` 130: school construction paper is sold at about 120 to 150 g/m².
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArealDensityTable {
    /// The base laminate (g/m²).
    pub base: f64,
    /// One adhesive transfer sheet (g/m²).
    pub adhesive: f64,
    /// The covers (g/m²); PET of `cover_thickness` when omitted.
    pub cover: Option<f64>,
    /// The decorative paper (g/m²).
    pub decorative: f64,
}

impl Default for ArealDensityTable {
    fn default() -> Self {
        ArealDensityTable { base: 200.0, adhesive: 94.0, cover: None, decorative: 130.0 }
    }
}

impl Default for FabricationTable {
    fn default() -> Self {
        FabricationTable {
            sheet: [300.0, 200.0],
            spacing: 3.0,
            kerf: 0.0,
            hinge_width: 1.5,
            hinge_length: None,
            hinge_end_clearance: 2.0,
            tab_depth: 6.0,
            cover_scale: 0.925,
            cover_thickness: 0.5,
            decor_margin: 0.5,
            anchor_inset: 2.5,
            anchor_hole: None,
            band_section: [2.0, 0.3],
            tie_allowance: 10.0,
            band_flat_length: 55.0,
            min_web: 1.0,
            min_clearance: 0.5,
            seams_per_sheet: 10.0,
            areal_density: ArealDensityTable::default(),
        }
    }
}

/// `[pattern]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PatternTable {
    /// Sector angle of the a–c panels (degrees).
    pub alpha: f64,
    /// Sector angle of the b–c panels (degrees).
    pub beta: f64,
    /// Length of crease X (mm).
    pub a: f64,
    /// Length of creases c1, c2 (mm).
    pub c: f64,
    /// ψ in the rest state (degrees).
    pub rest_psi: f64,
}

/// `[hinges]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HingesTable {
    /// Panel Young's modulus E_p (MPa).
    #[serde(default = "paper::panel_modulus")]
    pub panel_modulus: f64,
    /// Panel Poisson's ratio ν.
    #[serde(default = "paper::poisson")]
    pub poisson: f64,
    /// Panel thickness at the hinge t (mm).
    #[serde(default = "paper::thickness")]
    pub thickness: f64,
    /// K_f (N·mm/(mm·rad)), overriding Eq. 22.
    pub k_f: Option<f64>,
}

/// `[strings]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StringsTable {
    /// E_s (MPa).
    #[serde(default = "paper::string_modulus")]
    pub modulus: f64,
    /// Ogden exponents [α1, α2].
    #[serde(default = "paper::ogden")]
    pub ogden: [f64; 2],
    /// A_s, total in one cell (mm²).
    #[serde(default = "paper::string_area")]
    pub area: f64,
    /// W_s (mm); W0 when omitted.
    pub rest_length: Option<f64>,
}

impl Default for HingesTable {
    fn default() -> Self {
        HingesTable {
            panel_modulus: paper::panel_modulus(),
            poisson: paper::poisson(),
            thickness: paper::thickness(),
            k_f: None,
        }
    }
}

impl Default for StringsTable {
    fn default() -> Self {
        StringsTable {
            modulus: paper::string_modulus(),
            ogden: paper::ogden(),
            area: paper::string_area(),
            rest_length: None,
        }
    }
}

/// The paper's values (Eq. 22 and the Fig. 3 strings), used for omitted keys.
mod paper {
    pub fn panel_modulus() -> f64 {
        1000.0
    }
    pub fn poisson() -> f64 {
        0.3
    }
    pub fn thickness() -> f64 {
        0.2
    }
    pub fn string_modulus() -> f64 {
        12.0
    }
    pub fn ogden() -> [f64; 2] {
        [5.0, 1.0]
    }
    pub fn string_area() -> f64 {
        3.0
    }
}
