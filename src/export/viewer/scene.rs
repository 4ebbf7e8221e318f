//! What the viewer page shows, as data: the faces, creases and strings by vertex index, the
//! frames along the folding paths with their energy, force, fold angles and string stretches,
//! and the marked states. Every number the page prints comes from here; the page only draws.
//!
//! Lengths in mm, energies in N·mm, forces in N, fold angles in degrees (FOLD's `180° − γ`,
//! positive for valleys), as in the other files people read.

use crate::design::FabricationSpec;
use crate::layers::Material;
use serde::Serialize;

/// Decimal places of the viewer's coordinates (mm): 1 µm, far below what a screen shows.
const POINT_DECIMALS: i32 = 3;
/// Significant decimals of the printed quantities: energies, forces, lengths, angles.
const VALUE_DECIMALS: i32 = 6;
/// The charts' length axis on a cell's page.
pub const CELL_LENGTH_AXIS: &str = "cell length L (mm)";
/// The charts' length axis on a sheet's page.
pub const SHEET_LENGTH_AXIS: &str = "sheet length (mm)";

/// The whole page's data.
#[derive(Debug, Clone, Serialize)]
pub struct ViewerScene {
    /// The page's title.
    pub title: String,
    /// `"cell"`, `"sheet"` or `"simulation"`.
    pub kind: &'static str,
    /// The title of the charts' length axis: a cell's L or a sheet's length.
    pub length_axis: &'static str,
    /// Lines of text beside the view: the verdict and its numbers.
    pub summary: Vec<String>,
    /// The panels.
    pub faces: Vec<ViewFace>,
    /// The creases, each by its two vertices (fold angles in each frame's `folds`, in this order).
    pub creases: Vec<[usize; 2]>,
    /// The strings, each between two points of every frame.
    pub strings: Vec<ViewString>,
    /// The names of the energy's parts in every frame's `parts` (a simulation's effects).
    pub parts: Vec<String>,
    /// The layers' thicknesses (mm), when the pieces are drawn on the faces.
    pub layers: Option<LayerThicknesses>,
    /// Every frame; paths list them by index.
    pub frames: Vec<Frame>,
    /// The folding paths the slider runs along: one for a cell, one per shown state for a sheet.
    pub paths: Vec<ViewPath>,
    /// The path the page opens on, at its start.
    pub start_path: usize,
}

/// One panel, or one triangle of a simulation's panel.
#[derive(Debug, Clone, Serialize)]
pub struct ViewFace {
    /// Its corners, counter-clockwise seen from the inner face; a panel's start at its creases'
    /// meeting point, then the end of its first crease, its far corner, the end of its second.
    pub vertices: Vec<usize>,
    /// Its panel's name (A1, B1, B2, A2), with its cell for a sheet.
    pub name: String,
    /// 0 for the α panels, 1 for the β panels: the fill.
    pub family: u8,
    /// Its cover on the outer face, the outline's corners as fractions (λ, μ) of its first and
    /// second crease.
    pub cover: Option<Vec<[f64; 2]>>,
    /// Its decorative paper on the inner face, likewise.
    pub decor: Option<Vec<[f64; 2]>>,
}

/// One string segment.
#[derive(Debug, Clone, Serialize)]
pub struct ViewString {
    /// What it is (front, rear; with its cell for a sheet).
    pub name: String,
    /// Its two anchors, as indices into every frame's `points`.
    pub anchors: [usize; 2],
}

/// Thicknesses of the layers (mm), from the materials.
#[derive(Debug, Clone, Serialize)]
pub struct LayerThicknesses {
    /// The base the panels are cut from.
    pub base: f64,
    /// Each adhesive sheet.
    pub adhesive: f64,
    /// The covers.
    pub cover: f64,
    /// The decorative paper.
    pub decor: f64,
}

impl LayerThicknesses {
    /// The thicknesses of the materials of `fab`.
    pub fn of(fab: &FabricationSpec) -> LayerThicknesses {
        LayerThicknesses {
            base: Material::Base.thickness(fab),
            adhesive: Material::Adhesive.thickness(fab),
            cover: Material::Cover.thickness(fab),
            decor: Material::Decorative.thickness(fab),
        }
    }
}

/// One state along a path.
#[derive(Debug, Clone, Serialize)]
pub struct Frame {
    /// The path parameter (the cell's s; a sheet's |s|).
    pub s: f64,
    /// The length (mm) of the cell or sheet.
    pub length: f64,
    /// The width (mm).
    pub width: f64,
    /// Stored energy (N·mm).
    pub energy: f64,
    /// Force along the length (N), where the length still changes along the path.
    pub force: Option<f64>,
    /// Vertices, then any further anchor points (mm).
    pub points: Vec<[f64; 3]>,
    /// Every crease's fold angle (degrees).
    pub folds: Vec<f64>,
    /// Every string's stretch W / W_s (below 1: slack).
    pub stretch: Vec<f64>,
    /// The energy's parts (N·mm), named by the scene's `parts`.
    pub parts: Vec<f64>,
}

/// A path the slider runs along.
#[derive(Debug, Clone, Serialize)]
pub struct ViewPath {
    /// Its name.
    pub name: String,
    /// Its frames, in order, as indices into `frames`.
    pub frames: Vec<usize>,
    /// The marked states on it.
    pub marks: Vec<Mark>,
}

/// A marked state: a stable state, the barrier, ψmax.
#[derive(Debug, Clone, Serialize)]
pub struct Mark {
    /// Its label.
    pub label: String,
    /// `"stable"`, `"barrier"`, `"psi_max"` or `"jump"`.
    pub kind: &'static str,
    /// Its position along the path (an index into the path's `frames`).
    pub at: usize,
}

/// Rounds a coordinate (mm) to the viewer's precision.
pub fn point(p: &nalgebra::Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z].map(|x| super::super::round_to(x, POINT_DECIMALS))
}

/// Rounds a printed quantity to [`VALUE_DECIMALS`] places.
pub fn value(x: f64) -> f64 {
    super::super::round_to(x, VALUE_DECIMALS)
}

impl ViewerScene {
    /// Whether every number is finite (JSON has no NaN or infinity: a non-finite number would
    /// be written as `null` and shown as nothing).
    pub fn is_finite(&self) -> bool {
        let frames = self.frames.iter().all(|frame| {
            [frame.s, frame.length, frame.width, frame.energy].iter().all(|x| x.is_finite())
                && frame.force.is_none_or(f64::is_finite)
                && frame.points.iter().flatten().all(|x| x.is_finite())
                && frame.folds.iter().chain(&frame.stretch).chain(&frame.parts).all(|x| x.is_finite())
        });
        let faces = self
            .faces
            .iter()
            .all(|face| face.cover.iter().chain(&face.decor).flatten().flatten().all(|x| x.is_finite()));
        frames && faces
    }
}
