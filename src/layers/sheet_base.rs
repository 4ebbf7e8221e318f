//! A sheet's base layer: its nets ([`super::net`]) as cut pieces, with an engraved band on every
//! hinge and tab root, an anchor hole in every panel, and labels: each panel's row, column and
//! name, each seam's number on its tab and on its partner edge.

use super::band::{Band, Shortening, fit_bands};
use super::base::{FlatPanel, check_hinge_lengths};
use super::layout::sheet_count;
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
    /// The net of fewest pieces, where the net cut has more pieces and takes fewer laser sheets.
    pub passed_over: Option<PassedOver>,
}

/// A net passed over for one on fewer laser sheets (`fabrication.seams_per_sheet`): its pieces
/// and the sheets they take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PassedOver {
    /// Its base pieces.
    pub pieces: usize,
    /// The laser sheets its base takes.
    pub sheets: usize,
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
    check_hinge_lengths(&cell, fab)?;
    let anchors = sheet_anchors(design)?;
    let nets = unfoldings(&cell, &pattern, fab)?;
    let bounds = bounds_for(&cell, &pattern, fab);
    // The net that costs least in laser sheets and seams whose bands all keep their webs; where
    // they cannot, the others in the order of `unfoldings`.
    let (cheapest, first_sheets) = cheapest_net(&nets, fab, bounds.pieces)?;
    let mut refusal = None;
    for k in std::iter::once(cheapest).chain((0..nets.len()).filter(|&k| k != cheapest)) {
        let net = &nets[k];
        match base_pieces(&cell, &pattern, net, fab, &anchors) {
            Ok((pieces, notes)) => {
                let notes = anchors.notes.iter().cloned().chain(notes).collect();
                let passed_over =
                    (k == cheapest && k > 0).then(|| PassedOver { pieces: nets[0].pieces.len(), sheets: first_sheets });
                return Ok(SheetBase { pieces, net: net.clone(), bounds, anchors, notes, passed_over });
            }
            Err(error) => refusal = Some(error),
        }
    }
    Err(refusal.expect("at least one net"))
}

/// Which of `nets` costs a maker least, the first of those in their order (fewest pieces, then
/// fewest seams), counting a laser sheet as `fab.seams_per_sheet` seams and each piece as one
/// seam (a net's seams are its creases less its panels' tree joints, so a piece more is a seam
/// more). Also the sheets the first net takes. Each net after the first is laid out only until it
/// takes as many sheets as would cost as much as the cheapest so far, and the search ends where
/// even the sheets the panels' area fills, `floor`, would cost as much with the next net's
/// pieces. Laying out two nets at a time on the two cores saved nothing measurable: the nesting
/// already spreads each piece's turns over them.
///
/// The default, 10 seams a sheet: a seam is a tab glued and pressed, a minute or so, and a
/// 300 × 200 mm sheet of the laminate is material and a laser run of several minutes. On the
/// uniform 10 × 10 sheet the net of fewest pieces, 22, takes 15 sheets and one of 23 takes 6; on
/// the largest sheet, 12 × 64, the net of one piece per cell takes 52 sheets against 53 for 608
/// seams more, and on a 6 × 40 one 17 against 19 for 162.
fn cheapest_net(nets: &[Net], fab: &FabricationSpec, floor: usize) -> Result<(usize, usize), FabricationError> {
    let cost = |pieces: usize, sheets: usize| pieces as f64 + fab.seams_per_sheet * sheets as f64;
    let mut cheapest: Option<(usize, f64)> = None;
    let mut first_sheets = 0;
    for (k, net) in nets.iter().enumerate() {
        let pieces = net.pieces.len();
        // The most sheets that cost less than the cheapest so far: fewer than `room`, which is
        // positive past the test before it (and `seams_per_sheet` with it).
        let at_most = match cheapest {
            None => usize::MAX,
            Some((_, least)) if least <= cost(pieces, floor) => break,
            Some((_, least)) => {
                let room = (least - pieces as f64) / fab.seams_per_sheet;
                (room.ceil() as usize).saturating_sub(1)
            }
        };
        let outlines =
            (0..pieces).map(|index| tabbed_outline(&net.pieces[index].outline, &tabs_of(net, index))).collect();
        if let Some(sheets) = sheet_count(outlines, Material::Base, fab, at_most)? {
            if k == 0 {
                first_sheets = sheets;
            }
            cheapest = Some((k, cost(pieces, sheets)));
        }
    }
    Ok((cheapest.map_or(0, |(k, _)| k), first_sheets))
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

/// The seams of `net` whose tabs are on piece `index`, with the tabs' shapes.
fn tabs_of(net: &Net, index: usize) -> Vec<(&Seam, &Vec<P2>)> {
    net.seams.iter().filter(|s| s.tab.piece == index).filter_map(|s| Some((s, s.tab_shape.as_ref()?))).collect()
}

/// A piece's outline, counter-clockwise, with the tabs on its edges spliced in.
fn tabbed_outline(piece: &[P2], tabbed: &[(&Seam, &Vec<P2>)]) -> Vec<P2> {
    let n = piece.len();
    let mut outline = Vec::new();
    for k in 0..n {
        let (a, b) = (piece[k], piece[(k + 1) % n]);
        outline.push(a);
        let same = |p: &P2, q: &P2| (p - q).norm() < 1e-6;
        if let Some((_, shape)) = tabbed.iter().find(|(s, _)| same(&s.tab.edge[0], &a) && same(&s.tab.edge[1], &b)) {
            outline.extend(shape.iter().copied());
        }
    }
    outline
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
    let tabbed = tabs_of(net, index);
    let outline = tabbed_outline(&piece.outline, &tabbed);
    let mut bands = Vec::new();
    let mut panel_labels = Vec::new();
    let mut holes = Vec::new();
    let mut panels = Vec::new();
    for laid in &piece.panels {
        let face = pattern.panels[laid.face];
        let first_crease = laid.corners[1] - laid.corners[0];
        let flat = FlatPanel::laid(cell, face.panel, laid.corners[0], first_crease.y.atan2(first_crease.x));
        let name = CellPanel { cell: face.cell, panel: face.panel };
        // Fitted to the panel less the strip along each edge a seam's label may take.
        let room = offset_polygon(&flat.outline(), -(SEAM_LABEL_INSET + 0.5 * SEAM_LABEL_HEIGHT));
        panel_labels.push(Label {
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
    // The seams' labels stay by their edges; the panels' give way to them.
    let mut labels = Vec::new();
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
    labels.extend(panel_labels);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layers::layout;

    fn base_sheets(pieces: &[Piece], fab: &FabricationSpec) -> usize {
        layout(pieces, fab).expect("the pieces fit").iter().filter(|sheet| sheet.material == Material::Base).count()
    }

    #[test]
    fn the_net_cut_costs_least_in_sheets_and_seams_and_every_net_before_it_more() {
        let text = include_str!("../../templates/sheets/uniform-4x3.toml");
        let design = Design::from_toml(text, "uniform-4x3").expect("the template is valid");
        let fab = design.fabrication();
        let base = sheet_base(&design).expect("the sheet unfolds");
        let kept = base_sheets(&base.pieces, fab);
        assert!(kept >= base.bounds.pieces, "{kept} sheets, under the area bound");
        let (cell, spec) = (MorphCell::of(design.pattern()), design.tessellation());
        let pattern = Tessellation::sheet(spec.rows, spec.columns);
        let nets = unfoldings(&cell, &pattern, fab).expect("the sheet unfolds");
        let position = nets.iter().position(|net| *net == base.net).expect("the net cut is one of them");
        // Here the nets of fewest pieces take more sheets: the choice saves material, and says so.
        assert!(position > 0, "the net of fewest pieces is cut");
        assert!(base.net.pieces.len() > nets[0].pieces.len());
        let (first, _) = base_pieces(&cell, &pattern, &nets[0], fab, &base.anchors).expect("the bands keep their webs");
        let passed_over = PassedOver { pieces: nets[0].pieces.len(), sheets: base_sheets(&first, fab) };
        assert_eq!(base.passed_over, Some(passed_over));
        assert!(passed_over.sheets > kept);
        // Laid out in full, with bands, holes and labels, as the build lays them.
        let cost = |net: &Net, sheets: usize| net.pieces.len() as f64 + fab.seams_per_sheet * sheets as f64;
        let least = cost(&base.net, kept);
        for (k, net) in nets.iter().enumerate().take(position + 8) {
            let (pieces, _) = base_pieces(&cell, &pattern, net, fab, &base.anchors).expect("the bands keep their webs");
            let sheets = base_sheets(&pieces, fab);
            let (pieces, at) = (net.pieces.len(), cost(net, sheets));
            if k < position {
                assert!(at > least, "net {k}: {pieces} pieces on {sheets} sheets cost {at}, no more than {least}");
            } else {
                assert!(at >= least, "net {k}: {pieces} pieces on {sheets} sheets cost {at}, less than {least}");
            }
        }
    }

    #[test]
    fn a_laser_sheet_saved_is_not_worth_hundreds_of_seams() {
        // 6 rows of 40 cells: the net of one piece per cell nests onto fewer sheets than the net
        // cut, for far more seams than the sheets it saves are worth.
        let design = crate::layers::uniform_sheet(6, 40);
        let fab = design.fabrication();
        let base = sheet_base(&design).expect("the sheet unfolds");
        let (cell, spec) = (MorphCell::of(design.pattern()), design.tessellation());
        let pattern = Tessellation::sheet(spec.rows, spec.columns);
        let nets = unfoldings(&cell, &pattern, fab).expect("the sheet unfolds");
        let most = nets.last().expect("a net");
        assert_eq!(most.pieces.len(), spec.rows * spec.columns, "one piece per cell");
        let (pieces, _) = base_pieces(&cell, &pattern, most, fab, &base.anchors).expect("the bands keep their webs");
        let (kept, theirs) = (base_sheets(&base.pieces, fab), base_sheets(&pieces, fab));
        assert!(theirs < kept, "one piece per cell takes {theirs} sheets, the net cut {kept}");
        let cost = |net: &Net, sheets: usize| net.pieces.len() as f64 + fab.seams_per_sheet * sheets as f64;
        assert!(cost(&base.net, kept) < cost(most, theirs));
        assert!(base.net.pieces.len() < most.pieces.len());
    }

    #[test]
    fn a_maker_who_counts_no_sheet_gets_the_net_of_fewest_pieces() {
        let text = format!(
            "{}\n[fabrication]\nseams_per_sheet = 0\n",
            include_str!("../../templates/sheets/uniform-4x3.toml")
        );
        let design = Design::from_toml(&text, "uniform-4x3").expect("a valid sheet");
        let base = sheet_base(&design).expect("the sheet unfolds");
        let (cell, spec) = (MorphCell::of(design.pattern()), design.tessellation());
        let nets = unfoldings(&cell, &Tessellation::sheet(spec.rows, spec.columns), design.fabrication())
            .expect("the sheet unfolds");
        assert_eq!(base.net, nets[0]);
        assert_eq!(base.passed_over, None);
        // With sheets counted, the template cuts another net (the test above).
        assert_ne!(sheet_base(&crate::layers::uniform_sheet(4, 3)).expect("the sheet unfolds").net, nets[0]);
    }
}
