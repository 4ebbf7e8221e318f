//! The simulation scene as written: which physical effects `morphcut simulate` models, how it
//! loads the cell and what it writes. A `[simulation]` table in a design file, or its own file
//! naming a design. It is validated against the design's cell in [`crate::simulation::SimulationSpec::from_table`].

use serde::{Deserialize, Serialize};

/// One physical effect a scene can ask for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    /// Rotational springs on the four creases, K_f per length, stiffening as a crease folds flat.
    FoldHinges,
    /// The tension-only Ogden strings across the front and rear corner pairs.
    Strings,
    /// Rotational springs on the edges inside each panel, K_b = `bending_ratio` × K_f per length.
    PanelBending,
    /// Axial bars along every panel edge and internal edge, E_p and A_p.
    PanelStretching,
    /// The self-weight of every layer (`fabrication.areal_density`), lumped at the mesh nodes,
    /// along `gravity_direction`.
    Gravity,
    /// The covers' real thickness: a one-sided penalty across each crease from where its covers
    /// touch, so a cell whose covers meet stops there instead of folding through them.
    CoverContact,
}

impl Effect {
    /// Every effect, in the order of reports and CSV columns.
    pub const ALL: [Effect; 6] = [
        Effect::FoldHinges,
        Effect::Strings,
        Effect::PanelBending,
        Effect::PanelStretching,
        Effect::Gravity,
        Effect::CoverContact,
    ];

    /// Position in [`Effect::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in scene files, reports and CSV headers.
    pub fn name(self) -> &'static str {
        match self {
            Effect::FoldHinges => "fold_hinges",
            Effect::Strings => "strings",
            Effect::PanelBending => "panel_bending",
            Effect::PanelStretching => "panel_stretching",
            Effect::Gravity => "gravity",
            Effect::CoverContact => "cover_contact",
        }
    }

    /// Whether the effect makes the panels compliant, which the rigid model cannot represent.
    pub fn is_panel_compliance(self) -> bool {
        matches!(self, Effect::PanelBending | Effect::PanelStretching)
    }
}

/// How each parallelogram panel is split into triangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
pub enum Mesh {
    /// A centre node and four triangles (MERLIN2's default, used in the paper's Fig. 4).
    #[default]
    N5B8,
    /// Two triangles along the shorter diagonal.
    N4B5,
}

/// An end of the loading: a named state of the path, or a cell length L in mm.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum LengthEnd {
    /// L in mm.
    Length(f64),
    /// `"rest"` (L0) or `"reverted"` (L2).
    State(String),
}

/// How the cell is loaded along its length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Loading {
    /// L is prescribed, increment by increment: the path through the snap stays stable.
    #[default]
    Displacement,
    /// A force along L is applied and followed by an arc-length method past its limit points,
    /// where a cell pressed by hand jumps.
    Force,
}

/// How the stiffness is stored and factored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Solver {
    /// Dense for small models, sparse from a measured size on.
    #[default]
    Auto,
    /// Dense matrices, Cholesky or LU.
    Dense,
    /// A sparse matrix and sparse LDLᵀ.
    Sparse,
}

/// What `simulate` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SimulationOutput {
    /// `<name>-simulation.csv`: energy, each effect's share and the force at every increment.
    Csv,
    /// `<name>-simulation.svg`: energy and force against L, over the analytical curves.
    Plot,
    /// `<name>-simulation.fold`: the deformed cell at the `frames` increments.
    Fold,
    /// `<name>-simulation-viewer.html`: the deformed cell at every increment in a browser.
    Viewer,
}

/// `[simulation]` as written. Angles in degrees, lengths in mm, moduli in MPa.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationTable {
    /// The effects to model; nothing else is assembled.
    pub effects: Vec<Effect>,
    /// Panel discretisation.
    #[serde(default)]
    pub mesh: Mesh,
    /// K_b / K_f; required with `panel_bending`.
    pub bending_ratio: Option<f64>,
    /// E_p of the panel bars (MPa).
    #[serde(default = "paper::panel_modulus")]
    pub panel_modulus: f64,
    /// A_p of the panel bars (mm²).
    #[serde(default = "paper::bar_area")]
    pub bar_area: f64,
    /// Within this angle of folding flat a hinge stiffens (degrees).
    #[serde(default = "paper::contact_angle")]
    pub contact_angle: f64,
    /// Which way `gravity` pulls, in the simulation's frame (x along the cell's length from the
    /// end of Y to the end of X, z up from O towards the crease ends); any length.
    #[serde(default = "paper::gravity_direction")]
    pub gravity_direction: [f64; 3],
    /// Prescribed length or applied force.
    #[serde(default)]
    pub loading: Loading,
    /// Where the loading starts.
    #[serde(default = "paper::from")]
    pub from: LengthEnd,
    /// Where the loading ends.
    #[serde(default = "paper::to")]
    pub to: LengthEnd,
    /// Equal increments of L.
    #[serde(default = "paper::increments")]
    pub increments: i64,
    /// Newton's iterations stop when the largest displacement correction is below this (mm).
    #[serde(default = "paper::tolerance")]
    pub tolerance: f64,
    /// Dense or sparse linear algebra; `auto` chooses by the model's size.
    #[serde(default)]
    pub solver: Solver,
    /// What to write.
    #[serde(default = "paper::outputs")]
    pub outputs: Vec<SimulationOutput>,
    /// Increments written as FOLD frames; the start, quarters and end when omitted.
    pub frames: Option<Vec<i64>>,
    /// The snap in time, released at the loading's first limit point (needs force control).
    pub dynamics: Option<DynamicsTable>,
}

/// `[simulation.dynamics]` as written. Times in seconds.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsTable {
    /// Time simulated after the release (s).
    #[serde(default = "paper::duration")]
    pub duration: f64,
    /// The time step (s); halved where a step does not converge.
    #[serde(default = "paper::time_step")]
    pub time_step: f64,
    /// FOLD frames and CSV rows per second of simulated time (Hz).
    #[serde(default = "paper::frame_rate")]
    pub frame_rate: f64,
    /// Rayleigh damping's mass factor α, C = αM + βK (1/s).
    #[serde(default)]
    pub mass_damping: f64,
    /// Rayleigh damping's stiffness factor β (s), with K the stiffness at the release.
    #[serde(default)]
    pub stiffness_damping: f64,
}

/// A scene in its own file: a design (path relative to the scene) and its `[simulation]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// The design file, relative to the scene file's folder.
    pub design: String,
    /// The scene.
    pub simulation: SimulationTable,
}

/// The paper's Fig. 4 values and morphcut's defaults, used for omitted keys.
mod paper {
    use super::{LengthEnd, SimulationOutput};

    pub fn panel_modulus() -> f64 {
        1000.0
    }
    pub fn bar_area() -> f64 {
        15.0
    }
    pub fn contact_angle() -> f64 {
        5.0
    }
    pub fn duration() -> f64 {
        0.05
    }
    pub fn time_step() -> f64 {
        1e-5
    }
    pub fn frame_rate() -> f64 {
        2000.0
    }
    pub fn gravity_direction() -> [f64; 3] {
        [0.0, 0.0, -1.0]
    }
    pub fn from() -> LengthEnd {
        LengthEnd::State("rest".into())
    }
    pub fn to() -> LengthEnd {
        LengthEnd::State("reverted".into())
    }
    pub fn increments() -> i64 {
        120
    }
    pub fn tolerance() -> f64 {
        1e-9
    }
    pub fn outputs() -> Vec<SimulationOutput> {
        vec![SimulationOutput::Csv, SimulationOutput::Plot, SimulationOutput::Fold, SimulationOutput::Viewer]
    }
}
