//! Writers: every output format is filled from the same [`Sheet`](crate::layers::Sheet)
//! description, and every writer returns bytes, so a build renders everything before it writes
//! anything.
//!
//! Coordinates are written at a fixed precision ([`COORD_DECIMALS`]) and nothing time-dependent
//! is written, so two builds of one design give identical bytes.

pub(crate) mod cell_view;
pub(crate) mod chart;
mod dxf_r12;
mod dxf_r2000;
mod fold;
pub mod guide;
pub(crate) mod landscape_plot;
mod manifest;
pub mod mesh_view;
mod net_fold;
mod operation;
mod output_dir;
pub(crate) mod pdf_backend;
pub(crate) mod pdf_canvas;
mod pdf_sheet;
mod pdf_tiles;
pub(crate) mod phase_map;
pub mod picture;
mod sheet_fold;
pub(crate) mod sheet_plot;
mod sheet_walk;
mod simulation_fold;
pub mod simulation_plot;
mod svg_sheet;
pub mod viewer;

pub use dxf_r12::write_dxf_r12;
pub use dxf_r2000::write_dxf_r2000;
pub use fold::{fold_angle, write_fold};
pub use manifest::{MANIFEST_FILE, Manifest, ManifestEntry, OutputFile, OutputKind, PlacedPiece, sha256_hex};
pub use net_fold::write_net_fold;
pub use operation::Operation;
pub use output_dir::{LOCK_FILE, LOCK_WAIT, write_output};
pub use pdf_sheet::write_pdf_sheet;
pub use pdf_tiles::{MARGIN as TILE_MARGIN, OVERLAP as TILE_OVERLAP, SCALE_BAR, Tiling, write_pdf_tiles};
pub use sheet_fold::{rest_fold_angles, write_sheet_fold};
pub use simulation_fold::{write_simulation_fold, write_snap_fold};
pub use svg_sheet::write_svg;

/// Decimal places of every written coordinate: 0.1 µm, far below any laser's resolution.
pub const COORD_DECIMALS: usize = 4;

/// Rounds a coordinate (mm) to the written precision.
pub fn round_coord(value: f64) -> f64 {
    round_to(value, COORD_DECIMALS as i32)
}

/// Rounds `value` to `decimals` places, without a negative zero (which would write `-0`).
pub fn round_to(value: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    let rounded = (value * scale).round() / scale;
    if rounded == 0.0 { 0.0 } else { rounded }
}
