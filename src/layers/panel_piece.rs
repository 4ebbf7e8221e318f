//! Pieces cut to one panel: its cover and its decorative paper.

use super::base::FlatPanel;
use super::polygon::{P2, clip_half_plane, contains, inside_convex, point_segment};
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
    pub on_panel: Vec<[f64; 2]>,
}

/// A decorative paper and what it means for the panel.
pub struct Decorative {
    /// The paper's piece.
    pub piece: Piece,
    /// Its corner cut off clear of the anchor hole, for the maker to know.
    pub warning: Option<String>,
    /// Where it sits on its panel: corners in (u, v), as [`Cover::on_panel`].
    pub on_panel: Vec<[f64; 2]>,
}

/// Round-off allowed on a web the anchor plan sets to exactly `min_web` (mm).
const WEB_ROUND_OFF: f64 = 1e-9;

/// A layer's piece and how it meets the panel's anchor hole.
pub(super) struct AroundAnchor {
    /// The outline, its far corner cut off where it could not hold the hole.
    pub outline: Vec<P2>,
    /// The hole punched through it, where it holds the hole with `min_web` all round.
    pub hole: Option<Hole>,
    /// Whether its far corner was cut off to clear the hole by `min_web`.
    pub corner_cut: bool,
}

/// A layer `outline` on `flat` and the panel's anchor hole: the hole is punched where the
/// outline keeps `min_web` all round it; where the hole reaches the outline or comes within
/// `min_web` of its edge (a panel too narrow, or a layer stopping short of the hole), the far
/// corner is cut off across its bisector, `min_web` clear of the hole, and the band passes
/// beside the layer. A web thinner than that the laser burns through.
pub(super) fn around_anchor(
    outline: Vec<P2>,
    flat: &FlatPanel,
    anchors: &AnchorPlan,
    fab: &FabricationSpec,
) -> AroundAnchor {
    let hole = flat.anchor(anchors);
    let room = hole.radius + fab.min_web;
    // The anchor plan sets a hole exactly `min_web` from the far edges of the layers that decide
    // its place: that web is kept, to round-off.
    if outline.is_empty() || inside_convex(&outline, &hole.center, room - WEB_ROUND_OFF) {
        let hole = (!outline.is_empty()).then_some(hole);
        return AroundAnchor { outline, hole, corner_cut: false };
    }
    if !contains(&outline, &hole.center)
        && edge_distance(&outline, &hole.center) - hole.radius >= fab.min_web - WEB_ROUND_OFF
    {
        return AroundAnchor { outline, hole: None, corner_cut: false };
    }
    let corner = flat.point(flat.lengths[0], flat.lengths[1]);
    let towards = (corner - hole.center).normalize();
    let outline = clip_half_plane(&outline, &(hole.center - towards * room), &towards);
    AroundAnchor { outline, hole: None, corner_cut: true }
}

/// The distance from `point` to the nearest edge of `polygon` (mm).
fn edge_distance(polygon: &[P2], point: &P2) -> f64 {
    (0..polygon.len())
        .map(|k| point_segment(point, &polygon[k], &polygon[(k + 1) % polygon.len()]))
        .fold(f64::INFINITY, f64::min)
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
    let fitted = around_anchor(flat.quad(ranges[0], ranges[1]), flat, anchors, fab);
    if fitted.corner_cut {
        warnings.push(corner_cut_warning(&format!("cover of panel {name}"), fab));
    }
    let identity = (vec![CellPanel::of_cell(flat.panel)], Face::Outer);
    let on_panel = on_panel(flat, &fitted, ranges);
    let mut piece =
        Piece::labelled(&format!("cover {name} outer"), Material::Cover, identity, fitted.outline, flat.label_height());
    piece.holes.extend(fitted.hole);
    // The edge v = v0 runs along the first crease, u = u0 along the second.
    let sin = flat.sector.sin();
    Cover { piece: mirror(piece), crease_gaps: [ranges[1][0] * sin, ranges[0][0] * sin], warnings, on_panel }
}

/// Where a layer `fitted` from the parallelogram `[u0, u1] × [v0, v1]` (`ranges`) sits on its
/// panel, in (u, v): those corners, or where its far corner was cut off, the outline's.
fn on_panel(flat: &FlatPanel, fitted: &AroundAnchor, [[u0, u1], [v0, v1]]: [[f64; 2]; 2]) -> Vec<[f64; 2]> {
    if fitted.corner_cut {
        fitted.outline.iter().map(|p| flat.oblique(p)).collect()
    } else {
        vec![[u0, v0], [u1, v0], [u1, v1], [u0, v1]]
    }
}

/// What the maker is told of a layer whose far corner is cut off to clear its anchor hole.
fn corner_cut_warning(what: &str, fab: &FabricationSpec) -> String {
    format!(
        "{what} cannot hold its anchor hole with min_web = {} mm all round: its far corner is cut off to clear the hole by that web, and the band passes beside it",
        fab.min_web
    )
}

/// The decorative paper of `flat` for the cell's inner face, the face the base layout shows, so it
/// is cut as laid out (not mirrored), printed side up: clear of the hinge bands on the crease
/// edges and `decor_margin` inside the free edges.
pub fn decorative(flat: &FlatPanel, fab: &FabricationSpec, anchors: &AnchorPlan) -> Decorative {
    let ranges = decor_ranges(flat, fab);
    let fitted = around_anchor(flat.quad(ranges[0], ranges[1]), flat, anchors, fab);
    let warning =
        fitted.corner_cut.then(|| corner_cut_warning(&format!("decorative paper of panel {}", flat.panel.name()), fab));
    let on_panel = on_panel(flat, &fitted, ranges);
    let name = format!("decor {} inner", flat.panel.name());
    let identity = (vec![CellPanel::of_cell(flat.panel)], Face::Inner);
    let mut piece = Piece::labelled(&name, Material::Decorative, identity, fitted.outline, flat.label_height());
    piece.holes.extend(fitted.hole);
    Decorative { piece, warning, on_panel }
}

/// The decorative paper's ranges of u and v on `flat` (mm).
fn decor_ranges(flat: &FlatPanel, fab: &FabricationSpec) -> [[f64; 2]; 2] {
    let sin = flat.sector.sin();
    let start = 0.5 * fab.hinge_width / sin + fab.decor_margin / sin;
    flat.lengths.map(|length| [start, length - fab.decor_margin / sin])
}

/// Where the cover and the decorative paper of `flat` sit on it.
pub fn panel_layers(flat: &FlatPanel, cover: &Cover, decor: &Decorative) -> PanelLayers {
    PanelLayers {
        panel: flat.panel,
        lengths: flat.lengths,
        cover: cover.on_panel.clone(),
        decor: decor.on_panel.clone(),
    }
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
