//! A sheet's base layer: its nets ([`super::net`]) as cut pieces, with an engraved band on every
//! hinge and tab root, an anchor hole in every panel, and labels: each panel's row, column and
//! name, each seam's number on its tab and on its partner edge.

use super::band::{Band, Shortening, fit_bands};
use super::base::FlatPanel;
use super::net::{Net, NetBounds, NetPiece, Seam, bounds_for, unfoldings};
use super::polygon::{P2, boundary_distance, bounds, offset_polygon, signed_area};
use super::{AnchorPlan, FabricationError, Face, Label, Material, Piece, strands_per_string};
use crate::design::{Design, FabricationSpec};
use crate::pattern::{CellPanel, MorphCell, Tessellation};
use nalgebra::Vector2;

/// Cap height of a seam's label on its partner edge (mm).
const SEAM_LABEL_HEIGHT: f64 = 2.5;
/// Distance of a partner edge's seam label's centre from that edge (mm): close enough that the
/// nearest edge is unmistakable on the narrowest panel.
const SEAM_LABEL_INSET: f64 = 2.0;
/// How far a seam's label on an edge to the far corner moves from its middle, away from the
/// anchor hole there (fraction of the edge).
const SEAM_LABEL_SHIFT: f64 = 0.12;
/// Where a tab's label sits between its root and its top (fraction of its depth).
const TAB_LABEL_DEPTH: f64 = 0.6;
/// Band webs are measured to this round-off (mm).
const WEB_ROUND_OFF: f64 = 1e-9;

/// The base of a sheet: the pieces, the net they come from and what the maker should know.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetBase {
    /// The base pieces (with their tabs), then the tabs' adhesive.
    pub pieces: Vec<Piece>,
    /// The sheet unfolded: which panels each piece holds and the seams.
    pub net: Net,
    /// The fewest pieces any net could have on these laser sheets.
    pub bounds: NetBounds,
    /// The anchor holes.
    pub anchors: AnchorPlan,
    /// What the maker should know: the holes, the hinge bands shortened to keep `min_web`, roots
    /// to score by hand.
    pub notes: Vec<String>,
}

/// The anchor holes of `design`'s sheet: one size for every panel, the one that passes the
/// thickest row's strands.
pub fn sheet_anchors(design: &Design) -> Result<AnchorPlan, FabricationError> {
    let fab = design.fabrication();
    let spec = design.tessellation();
    let strands = spec.row_strings.iter().map(|s| strands_per_string(s.area, fab.band_section)).max().unwrap_or(1);
    AnchorPlan::new(&MorphCell::of(design.pattern()), fab, strands)
}

/// The sheet of `design` unfolded and cut: its base pieces and the tabs' adhesive.
pub fn sheet_base(design: &Design) -> Result<SheetBase, FabricationError> {
    let cell = MorphCell::of(design.pattern());
    let fab = design.fabrication();
    let spec = design.tessellation();
    let pattern = Tessellation::sheet(spec.rows, spec.columns);
    let anchors = sheet_anchors(design)?;
    // The net with fewest pieces whose bands all keep their webs.
    let mut refusal = None;
    for net in unfoldings(&cell, &pattern, fab)? {
        match base_pieces(&cell, &pattern, &net, fab, &anchors) {
            Ok((pieces, notes)) => {
                let bounds = bounds_for(&cell, &pattern, fab);
                let notes = anchors.notes.iter().cloned().chain(notes).collect();
                return Ok(SheetBase { pieces, net, bounds, anchors, notes });
            }
            Err(error) => refusal = Some(error),
        }
    }
    Err(refusal.expect("at least one net"))
}

/// The net's base pieces (with their tabs), then the tabs' adhesive, and the notes on them.
fn base_pieces(
    cell: &MorphCell,
    pattern: &Tessellation,
    net: &Net,
    fab: &FabricationSpec,
    anchors: &AnchorPlan,
) -> Result<(Vec<Piece>, Vec<String>), FabricationError> {
    let mut pieces = Vec::new();
    let mut notes = Vec::new();
    let mut shortened: Vec<Shortening> = Vec::new();
    let mut tabs = Vec::new();
    for (index, piece) in net.pieces.iter().enumerate() {
        let (base, piece_shortened, piece_notes) = base_piece(cell, pattern, net, index, piece, fab, anchors)?;
        shortened.extend(piece_shortened);
        notes.extend(piece_notes);
        pieces.push(base);
        for seam in net.seams.iter().filter(|s| s.tab.piece == index) {
            let Some(shape) = &seam.tab_shape else { continue };
            let face = pattern.panels[seam.tab.face];
            let owner = CellPanel { cell: face.cell, panel: face.panel };
            let name = format!("tab S{}", seam.number);
            tabs.push(Piece::labelled(&name, Material::Base, (vec![owner], Face::Inner), shape.clone(), 2.0));
        }
    }
    pieces.extend(tabs.iter().map(|tab| tab.as_adhesive(&tab.name)));
    // One line for them all: a sheet has hundreds of bands.
    if !shortened.is_empty() {
        let bands: usize = pieces.iter().filter(|p| p.material == Material::Base).map(|p| p.engraved.len()).sum();
        let most = shortened.iter().flat_map(|s| s.ends).fold(0.0, f64::max);
        let which = if shortened.len() == bands {
            format!("all {bands}")
        } else {
            format!("{} of the {bands}", shortened.len())
        };
        notes.insert(
            0,
            format!(
                "{which} hinge bands are shortened at their ends, by at most {most:.2} mm, to keep min_web = {} mm of material",
                fab.min_web
            ),
        );
    }
    Ok((pieces, notes))
}

/// Base piece `index` of `net`: its outline with tabs, bands, holes and labels; the bands
/// shortened to keep their webs, and the notes for the maker.
fn base_piece(
    cell: &MorphCell,
    pattern: &Tessellation,
    net: &Net,
    index: usize,
    piece: &NetPiece,
    fab: &FabricationSpec,
    anchors: &AnchorPlan,
) -> Result<(Piece, Vec<Shortening>, Vec<String>), FabricationError> {
    let mut outline = Vec::new();
    let tabbed: Vec<(&Seam, &Vec<P2>)> =
        net.seams.iter().filter(|s| s.tab.piece == index).filter_map(|s| Some((s, s.tab_shape.as_ref()?))).collect();
    let n = piece.outline.len();
    for k in 0..n {
        let (a, b) = (piece.outline[k], piece.outline[(k + 1) % n]);
        outline.push(a);
        let same = |p: &P2, q: &P2| (p - q).norm() < 1e-6;
        if let Some((_, shape)) = tabbed.iter().find(|(s, _)| same(&s.tab.edge[0], &a) && same(&s.tab.edge[1], &b)) {
            outline.extend(shape.iter().copied());
        }
    }
    let mut bands = Vec::new();
    let mut labels = Vec::new();
    let mut holes = Vec::new();
    let mut panels = Vec::new();
    for laid in &piece.panels {
        let face = pattern.panels[laid.face];
        let first_crease = laid.corners[1] - laid.corners[0];
        let flat = FlatPanel::laid(cell, face.panel, laid.corners[0], first_crease.y.atan2(first_crease.x));
        let name = CellPanel { cell: face.cell, panel: face.panel };
        // Fitted to the panel less the strip along each edge a seam's label may take.
        let room = offset_polygon(&flat.outline(), -(SEAM_LABEL_INSET + 0.5 * SEAM_LABEL_HEIGHT));
        labels.push(Label {
            at: flat.point(0.5 * flat.lengths[0], 0.5 * flat.lengths[1]),
            height: flat.label_height(),
            text: name.label(true),
            within: (signed_area(&room) > 0.0).then_some(room),
        });
        holes.push(flat.anchor(anchors));
        panels.push(name);
    }
    for &crease in &piece.hinges {
        let edge = &pattern.creases[crease];
        let laid = piece.panels.iter().find(|p| edge.panels.contains(&p.face)).expect("a hinge's panels are laid");
        let vertices = pattern.panels[laid.face].vertices;
        let at = |v: usize| laid.corners[vertices.iter().position(|&w| w == v).expect("on the panel")];
        let cell_of = pattern.panels[laid.face].cell;
        let name = format!("crease R{}C{} {}", cell_of[0] + 1, cell_of[1] + 1, edge.crease.name());
        bands.push(Band::hinge(fab, name, edge.vertices.map(at)));
    }
    let mut scored = Vec::new();
    for &(seam, shape) in &tabbed {
        let [a, b] = seam.tab.edge;
        let length = (b - a).norm();
        let margin = fab.hinge_end_clearance;
        let root = Band::on_crease(format!("tab S{}", seam.number), [a, b], [margin, length - margin], fab.hinge_width);
        // A root too short to keep its webs once engraved is left for the maker to score.
        if fit_bands(&outline, &mut [root.clone()], fab.min_web).is_ok() {
            bands.push(root);
        } else {
            scored.push(format!(
                "the root of tab S{} ({:.1} mm) is too short for an engraved band that keeps min_web = {} mm; score it by hand before folding",
                seam.number,
                length - 2.0 * margin,
                fab.min_web
            ));
        }
        let depth = ((b - a) / length).perp(&(shape[1] - a)).abs();
        let middle = P2::from((shape[0].coords + shape[3].coords) * 0.5);
        let outward = Vector2::new(((b - a) / length).y, -((b - a) / length).x);
        labels.push(Label {
            at: middle + outward * (TAB_LABEL_DEPTH * depth),
            height: (0.3 * fab.tab_depth.clamp(3.0, 10.0)).min(0.6 * depth),
            text: format!("S{}", seam.number),
            within: Some(shape.clone()),
        });
    }
    // Edge labels: on every partner side, and on both sides of a seam without a tab.
    let labelled_edges = net.seams.iter().flat_map(|seam| {
        let untabbed = seam.tab_shape.is_none().then_some(seam.tab);
        [Some(seam.partner), untabbed].into_iter().flatten().map(move |side| (seam, side))
    });
    for (seam, side) in labelled_edges.filter(|(_, side)| side.piece == index) {
        if seam.tab_shape.is_none() && side == seam.tab {
            scored.push(format!(
                "seam S{} has no room for a tab on either side: join it with a strip of paper glued across it on the outer face",
                seam.number
            ));
        }
        let [a, b] = side.edge;
        let dir = (b - a).normalize();
        let inward = Vector2::new(-dir.y, dir.x);
        let panel = piece.panels.iter().find(|p| p.face == side.face).expect("the side is laid here");
        // Off the middle, away from the anchor hole at the far corner.
        let far = panel.corners[2];
        let along = if (b - far).norm() < 1e-9 {
            0.5 - SEAM_LABEL_SHIFT
        } else if (a - far).norm() < 1e-9 {
            0.5 + SEAM_LABEL_SHIFT
        } else {
            0.5
        };
        let at = a + (b - a) * along + inward * SEAM_LABEL_INSET;
        labels.push(Label {
            at,
            height: SEAM_LABEL_HEIGHT,
            text: format!("S{}", seam.number),
            within: Some(panel.corners.to_vec()),
        });
    }
    let shortened = fit_bands(&outline, &mut bands, fab.min_web)?;
    let rectangles: Vec<(Vec<P2>, (P2, P2))> = bands
        .iter()
        .map(|band| {
            let rectangle = band.polygon();
            let extent = bounds(rectangle.iter().copied());
            (rectangle, extent)
        })
        .collect();
    for (i, first) in bands.iter().enumerate() {
        for (j, second) in bands.iter().enumerate().skip(i + 1) {
            let ((a, (a_lo, a_hi)), (b, (b_lo, b_hi))) = (&rectangles[i], &rectangles[j]);
            let apart = b_lo.x > a_hi.x + fab.min_web
                || b_lo.y > a_hi.y + fab.min_web
                || a_lo.x > b_hi.x + fab.min_web
                || a_lo.y > b_hi.y + fab.min_web;
            if !apart && boundary_distance(a, b) < fab.min_web - WEB_ROUND_OFF {
                return Err(FabricationError {
                    field: "fabrication.min_web".into(),
                    value: format!("{} mm", fab.min_web),
                    reason: format!(
                        "is not kept between the {} and {} hinge bands of base piece {}; use narrower hinges or a larger hinge_end_clearance",
                        first.name,
                        second.name,
                        index + 1
                    ),
                });
            }
        }
    }
    let engraved = bands.iter().map(Band::polygon).collect();
    let piece = Piece {
        name: format!("base piece {}", index + 1),
        material: Material::Base,
        panels,
        face: Face::Inner,
        outline,
        holes,
        engraved,
        labels,
    };
    Ok((piece, shortened, scored))
}
