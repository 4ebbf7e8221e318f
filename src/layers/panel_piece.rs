//! Pieces cut to one panel: its cover and its decorative paper.

use super::base::FlatPanel;
use super::polygon::{P2, inside_convex};
use super::{AnchorPlan, Face, Hole, Material, Piece};
use crate::design::FabricationSpec;
use crate::pattern::{CellPanel, Panel};

/// A cover and what it means for the panel.
pub struct Cover {
    /// The cover piece.
    pub piece: Piece,
    /// Distance (mm) of its edges from the panel's first and second crease, in the panel plane.
    pub crease_gaps: [f64; 2],
    /// Trims the maker should know about.
    pub warnings: Vec<String>,
    /// Where it sits on its panel, before mirroring: corners in (u, v), mm along the panel's
    /// first and second crease.
    pub on_panel: [[f64; 2]; 4],
}

/// Where a panel's cover and decorative paper sit on it, for 3D views: each outline's corners
/// in the panel's oblique coordinates (u, v), mm along its first and second crease.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelLayers {
    /// Which panel.
    pub panel: Panel,
    /// The panel's two crease lengths (mm): u runs to the first, v to the second.
    pub lengths: [f64; 2],
    /// The cover, on the outer face: a convex outline of (u, v) corners, counter-clockwise.
    pub cover: Vec<[f64; 2]>,
    /// The decorative paper, on the inner face, likewise.
    pub decor: Vec<[f64; 2]>,
}

/// The corners of `[u0, u1] × [v0, v1]` as (u, v), counter-clockwise like [`FlatPanel::quad`].
fn corners([u0, u1]: [f64; 2], [v0, v1]: [f64; 2]) -> [[f64; 2]; 4] {
    [[u0, v0], [u1, v0], [u1, v1], [u0, v1]]
}

/// The cover of `flat`: the panel scaled by `cover_scale` about its centre, with each edge on a
/// crease pulled back to clear the hinge band, with a warning for every edge pulled back.
///
/// Covers go on the cell's outer face: on the inner face the c creases close to a few degrees
/// in the reverted state and rigid covers there would collide (see [`mod@super::clearance`]). The
/// piece is therefore mirrored, as it is seen from the other side of the base.
pub fn cover(flat: &FlatPanel, fab: &FabricationSpec, anchors: &AnchorPlan) -> Cover {
    let name = flat.panel.name();
    let mut warnings = Vec::new();
    let clear = 0.5 * fab.hinge_width;
    let mut ranges = [[0.0; 2]; 2];
    for (axis, range) in ranges.iter_mut().enumerate() {
        let length = flat.lengths[axis];
        let scaled = 0.5 * (1.0 - fab.cover_scale) * length;
        // Distance to the crease edge across this axis is (coordinate)·sin θ.
        let needed = clear / flat.sector.sin();
        let start = if scaled < needed {
            let overlap = (needed - scaled) * flat.sector.sin();
            let crease = flat.panel.creases()[1 - axis].name();
            warnings.push(format!(
                "cover of panel {name} at {:.1} % would overlap the hinge band on crease {crease} by {overlap:.2} mm; trimmed to clear it",
                100.0 * fab.cover_scale
            ));
            needed
        } else {
            scaled
        };
        *range = [start, length - scaled];
    }
    let outline = flat.quad(ranges[0], ranges[1]);
    let identity = (vec![CellPanel::of_cell(flat.panel)], Face::Outer);
    let piece =
        Piece::labelled(&format!("cover {name} outer"), Material::Cover, identity, outline, flat.label_height());
    let piece = with_anchor(piece, flat, anchors);
    // The edge v = v0 runs along the first crease, u = u0 along the second.
    let sin = flat.sector.sin();
    Cover {
        piece: mirror(piece),
        crease_gaps: [ranges[1][0] * sin, ranges[0][0] * sin],
        warnings,
        on_panel: corners(ranges[0], ranges[1]),
    }
}

/// The decorative paper of `flat` for the cell's inner face, the face the base layout shows, so it
/// is cut as laid out (not mirrored), printed side up: clear of the hinge bands on the crease
/// edges and `decor_margin` inside the free edges.
pub fn decorative(flat: &FlatPanel, fab: &FabricationSpec, anchors: &AnchorPlan) -> Piece {
    let ranges = decor_ranges(flat, fab);
    let outline = flat.quad(ranges[0], ranges[1]);
    let name = format!("decor {} inner", flat.panel.name());
    let identity = (vec![CellPanel::of_cell(flat.panel)], Face::Inner);
    with_anchor(Piece::labelled(&name, Material::Decorative, identity, outline, flat.label_height()), flat, anchors)
}

/// The decorative paper's ranges of u and v on `flat` (mm).
fn decor_ranges(flat: &FlatPanel, fab: &FabricationSpec) -> [[f64; 2]; 2] {
    let sin = flat.sector.sin();
    let start = 0.5 * fab.hinge_width / sin + fab.decor_margin / sin;
    flat.lengths.map(|length| [start, length - fab.decor_margin / sin])
}

/// Where the cover and the decorative paper of `flat` sit on it.
pub fn panel_layers(flat: &FlatPanel, cover: &Cover, fab: &FabricationSpec) -> PanelLayers {
    let [u, v] = decor_ranges(flat, fab);
    PanelLayers {
        panel: flat.panel,
        lengths: flat.lengths,
        cover: cover.on_panel.to_vec(),
        decor: corners(u, v).to_vec(),
    }
}

/// Punches the panel's anchor hole through `piece`, since the band passes through every layer
/// there. The anchor plan puts the hole `min_web` inside every layer's edge.
fn with_anchor(mut piece: Piece, flat: &FlatPanel, anchors: &AnchorPlan) -> Piece {
    let hole: Hole = flat.anchor(anchors);
    debug_assert!(inside_convex(&piece.outline, &hole.center, hole.radius), "{} holds its anchor hole", piece.name);
    piece.holes.push(hole);
    piece
}

/// Mirrors a piece across the y axis, keeping its outline counter-clockwise.
pub(super) fn mirror(mut piece: Piece) -> Piece {
    let flip = |p: &P2| P2::new(-p.x, p.y);
    piece.outline = piece.outline.iter().rev().map(flip).collect();
    for hole in &mut piece.holes {
        hole.center = flip(&hole.center);
    }
    for label in &mut piece.labels {
        label.at = flip(&label.at);
    }
    piece
}
