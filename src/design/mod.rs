//! The design file: TOML parsed into raw tables, then validated into a typed [`Design`].
//!
//! Two explicit steps, as in ripgrep's `lowargs` → `hiargs`: [`DesignFile`] mirrors the file,
//! with unknown keys rejected so typos are caught; [`Design::from_file`] checks every field and
//! converts degrees to radians, reporting every problem at once.

mod error;
mod file;
mod scene;
mod validate;

pub use error::{DesignError, FieldError};
pub use file::{
    DesignFile, FabricationTable, HingesTable, PatternTable, RowStringsTable, StringsTable, TessellationTable,
};
pub use scene::{
    DynamicsTable, Effect, LengthEnd, Loading, Mesh, SceneFile, SimulationOutput, SimulationTable, Solver,
};
pub use validate::{Findings, readable};
pub use validate::{MAX_COLUMNS, MAX_NAME_LEN, MAX_ROWS, range};

/// The embedded default design: the paper's prototype (`templates/prototype.toml`).
pub const DEFAULT_DESIGN: &str = include_str!("../../templates/prototype.toml");

/// The embedded default scene: the paper's Fig. 4 on the default design
/// (`templates/scenes/fig4.toml`, whose `design` names `../prototype.toml`).
pub const DEFAULT_SCENE: &str = include_str!("../../templates/scenes/fig4.toml");

/// A validated design. Angles in radians, lengths in mm, moduli in MPa.
///
/// Its parts can be read but not changed: a design only comes out of [`Design::from_file`] (or
/// [`Design::from_toml`]), so every design in the program has passed every rule. To vary one,
/// change its [`DesignFile`] and validate that again (as `sweep` and `tune` do).
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    name: String,
    pattern: PatternSpec,
    hinges: HingeSpec,
    strings: StringSpec,
    fabrication: FabricationSpec,
    tessellation: TessellationSpec,
    simulation: Option<SimulationTable>,
}

/// The sheet of a validated design: rows × columns cells (1 × 1 for a single cell), and the
/// strings of each row.
#[derive(Debug, Clone, PartialEq)]
pub struct TessellationSpec {
    /// Rows, along crease X.
    pub rows: usize,
    /// Columns, across the width.
    pub columns: usize,
    /// The strings of each row, row 1 first: the design's `[strings]` where not overridden.
    pub row_strings: Vec<StringSpec>,
}

impl TessellationSpec {
    /// Whether the design is more than one cell.
    pub fn is_sheet(&self) -> bool {
        self.rows * self.columns > 1
    }
}

/// The sheets, laser and layer dimensions of a validated design (mm): a `[fabrication]` table
/// whose every key has passed its range. Only [`Design::from_file`] makes one; its fields are
/// read through [`FabricationTable`]'s.
#[derive(Debug, Clone, PartialEq)]
pub struct FabricationSpec(FabricationTable);

impl std::ops::Deref for FabricationSpec {
    type Target = FabricationTable;
    fn deref(&self) -> &FabricationTable {
        &self.0
    }
}

/// The cell geometry of a validated design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatternSpec {
    /// Sector angle of the a–c panels (rad).
    pub alpha: f64,
    /// Sector angle of the b–c panels (rad), below `alpha`.
    pub beta: f64,
    /// Length of crease X (mm).
    pub a: f64,
    /// Length of the c creases (mm).
    pub c: f64,
    /// ψ in the as-built rest state (rad), below 2β.
    pub rest_psi: f64,
}

/// The fold hinges of a validated design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HingeSpec {
    /// Young's modulus of the panel material (MPa), for Eq. 22.
    pub panel_modulus: f64,
    /// Poisson's ratio of the panel material, for Eq. 22.
    pub poisson: f64,
    /// Panel thickness at the hinge (mm), for Eq. 22.
    pub thickness: f64,
    /// K_f given directly (N·mm/(mm·rad)), overriding Eq. 22.
    pub k_f_override: Option<f64>,
}

/// The strings of a validated design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StringSpec {
    /// Initial tangent modulus E_s (MPa).
    pub modulus: f64,
    /// Ogden exponents α1, α2.
    pub ogden: [f64; 2],
    /// Total cross-section A_s in one cell (mm²).
    pub area: f64,
    /// Rest length W_s (mm); `None` means W0, strings just taut at rest.
    pub rest_length: Option<f64>,
}

impl Design {
    /// Name used in reports and file names.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The cell geometry.
    pub fn pattern(&self) -> &PatternSpec {
        &self.pattern
    }

    /// The fold hinges.
    pub fn hinges(&self) -> &HingeSpec {
        &self.hinges
    }

    /// The elastic strings.
    pub fn strings(&self) -> &StringSpec {
        &self.strings
    }

    /// Sheets, laser and layer dimensions (mm), validated.
    pub fn fabrication(&self) -> &FabricationSpec {
        &self.fabrication
    }

    /// The sheet: rows, columns and each row's strings.
    pub fn tessellation(&self) -> &TessellationSpec {
        &self.tessellation
    }

    /// The `[simulation]` table as written, when the file has one; `morphcut simulate` validates
    /// it against the cell ([`crate::simulation::SimulationSpec`]).
    pub fn simulation(&self) -> Option<&SimulationTable> {
        self.simulation.as_ref()
    }

    /// Parses and validates a design from TOML text. `default_name` names a design without `name`.
    pub fn from_toml(text: &str, default_name: &str) -> Result<Design, DesignError> {
        let file: DesignFile = toml::from_str(text).map_err(|err| DesignError::Syntax(err.to_string()))?;
        Design::from_file(file, default_name)
    }

    /// The embedded default design, the paper's prototype.
    pub fn default_design() -> Design {
        Design::from_toml(DEFAULT_DESIGN, "prototype").expect("the embedded default design is valid")
    }
}
