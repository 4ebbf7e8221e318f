//! `manifest.json`: every file a build wrote, so the next build knows which files are its own.

use serde::{Deserialize, Serialize};

/// The manifest's file name inside the output folder.
pub const MANIFEST_FILE: &str = "manifest.json";

/// One written file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// File name inside the output folder.
    pub file: String,
    /// "svg", "dxf-r2000", "dxf-r12" or "csv".
    pub format: String,
    /// The prototype layer it belongs to ("base", "cover", …), or "bom".
    pub layer: String,
    /// What the sheet is cut from; empty for the bill of materials.
    pub material: String,
    /// 1-based sheet number within its layer; none for the bill of materials.
    pub sheet: Option<usize>,
}

/// The whole manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Design name.
    pub design: String,
    /// Every file written besides the manifest itself.
    pub files: Vec<ManifestEntry>,
}
