//! A sheet's panel layers: for every panel a cover on the outer face and decorative paper on
//! the inner face, each with its adhesive.
//!
//! ## Purpose and design
//!
//! On one cell only two edges of a panel are creases. On a sheet every edge inside the sheet is
//! one, and a crease between cells folds to 2π − γ of its parallel crease
//! ([`crate::pattern::sheet_positions`]): where the c creases close on the inner face (to 16° on the
//! templates), the creases between rows close as far on the outer face, where the covers are.
//! So every cover edge on a crease stands back from it by the larger of half the hinge band and
//! the stand-off at which the two covers across it keep `min_clearance` at the tightest opening
//! of that kind of crease along the whole path ([`mod@super::clearance`]'s cross-section); the
//! cover is otherwise `cover_scale` of its panel, as on the cell. Each row runs the whole path
//! on one branch or the other, so the tightest opening of a kind of crease is one minimum over
//! the cell's path; where even that is π or more, the covers sit on the convex side of the
//! hinge and only the band sets their stand-off. The decorative paper, thin and on the face where these creases open, keeps
//! `decor_margin` inside the hinge bands and the sheet's edges.
//!
//! A layer that reaches its panel's anchor hole with `min_web` to spare has the hole punched
//! through it; a layer that stops short of the hole, or reaches it with less, has its far corner
//! cut off across the corner's bisector, `min_web` clear of the hole.

use super::base::FlatPanel;
use super::clearance::standoff_for_clearance;
use super::panel_piece::{AroundAnchor, PanelLayers, around_anchor, mirror};
use super::polygon::{P2, signed_area};
use super::{AnchorPlan, FabricationError, Face, Material, Piece};
use crate::design::FabricationSpec;
use crate::numerics::minimize_sampled;
use crate::pattern::{CellPanel, Crease, MorphCell, Panel, Tessellation};
use std::collections::BTreeMap;
use std::f64::consts::TAU;

/// Samples of the path before refining a crease's tightest opening.
const OPENING_SAMPLES: usize = 400;
/// Absolute tolerance on the path parameter of the tightest opening (rad).
const OPENING_S_TOL: f64 = 1e-10;

/// How far every cover stands back from one kind of crease, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoverStandoff {
    /// The cell crease it is, or is parallel to.
    pub crease: Crease,
    /// Inside a cell, or between cells (columns or rows).
    pub within: bool,
    /// The tightest opening of the covers' side along the path (rad).
    pub opening: f64,
    /// The cell length there (mm).
    pub length: f64,
    /// Each cover's distance from the crease, in its panel's plane, at least (mm): the larger of
    /// half the hinge band and what the clearance needs.
    pub standoff: f64,
    /// Whether the clearance, not the hinge band, sets it.
    pub set_by_clearance: bool,
}

/// A sheet's covers, decorative paper and their adhesive, and what the maker should know.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetLayers {
    /// Covers, then their adhesive and the decorative paper's, then the decorative paper.
    pub pieces: Vec<Piece>,
    /// The covers' stand-off from each kind of crease: within cells, then between them, each in
    /// [`Crease::ALL`] order.
    pub standoffs: Vec<CoverStandoff>,
    /// Each panel's cover: its distance from each edge of its panel, in the panel's plane, edge k
    /// running from the panel's vertex k to vertex k + 1 (mm); panels in the pattern's order.
    pub cover_edges: Vec<[f64; 4]>,
    /// Where each panel's cover and decorative paper sit on it, in its (u, v) as a cell's
    /// [`super::Fabrication::panel_layers`], as cut (a corner cut off for an anchor hole
    /// included); panels in the pattern's order.
    pub panel_layers: Vec<PanelLayers>,
    /// Layers cut back to clear an anchor hole, once per layer and kind of panel.
    pub notes: Vec<String>,
}

/// The covers' stand-off from each kind of crease of `cell`'s sheets.
fn standoffs(cell: &MorphCell, fab: &FabricationSpec) -> Vec<CoverStandoff> {
    let (lo, hi) = (cell.reverted_s(), cell.rest_s());
    let samples: Vec<f64> = (0..=OPENING_SAMPLES).map(|k| lo + (hi - lo) * k as f64 / OPENING_SAMPLES as f64).collect();
    let offset = 0.5 * Material::Base.thickness(fab) + Material::Adhesive.thickness(fab);
    let thickness = Material::Cover.thickness(fab);
    let band = 0.5 * fab.hinge_width;
    [true, false]
        .into_iter()
        .flat_map(|within| Crease::ALL.into_iter().map(move |crease| (within, crease)))
        .map(|(within, crease)| {
            // The covers' side opens to 2π − γ across a cell's crease, to γ across one between cells.
            let opening = |s: f64| {
                let own = cell.at(s).dihedral[crease.index()];
                if within { TAU - own } else { own }
            };
            let values: Vec<f64> = samples.iter().map(|&s| opening(s)).collect();
            let (s, opening) = minimize_sampled(opening, &samples, &values, OPENING_S_TOL).unwrap_or((lo, f64::NAN));
            let needed = standoff_for_clearance(opening, offset, thickness, fab.min_clearance);
            CoverStandoff {
                crease,
                within,
                opening,
                length: cell.at(s).length,
                standoff: needed.max(band),
                set_by_clearance: needed > band,
            }
        })
        .collect()
}

/// Every panel's cover, decorative paper and their adhesive for the sheet `pattern` of `cell`.
pub fn sheet_layers(
    cell: &MorphCell,
    pattern: &Tessellation,
    fab: &FabricationSpec,
    anchors: &AnchorPlan,
) -> Result<SheetLayers, FabricationError> {
    let standoffs = standoffs(cell, fab);
    let standoff = |crease: Crease, within: bool| {
        standoffs.iter().find(|s| s.crease == crease && s.within == within).expect("every kind").standoff
    };
    let mut covers = Vec::new();
    let mut cover_edges = Vec::new();
    let mut panel_layers = Vec::new();
    let mut decor = Vec::new();
    let mut trimmed = BTreeMap::new();
    for face in &pattern.panels {
        let [o, first_end, far, second_end] = face.vertices;
        let [first, second] = face.panel.creases();
        // The creases on the far edges, if the edges are inside the sheet: u = length along the
        // first crease is parallel to the second, v = length parallel to the first.
        let far_u = pattern.crease_between(first_end, far).map(|edge| edge.crease);
        let far_v = pattern.crease_between(far, second_end).map(|edge| edge.crease);
        debug_assert!(
            pattern.crease_between(o, first_end).is_some() && pattern.crease_between(second_end, o).is_some()
        );
        let flat = FlatPanel::laid(cell, face.panel, P2::origin(), 0.0);
        let name = CellPanel { cell: face.cell, panel: face.panel };
        // Each layer's distance from the panel's edges, in the panel plane, in the order
        // u = 0 (the second crease), u = end, v = 0 (the first crease), v = end.
        let sin = flat.sector.sin();
        let scaled = |axis: usize| 0.5 * (1.0 - fab.cover_scale) * flat.lengths[axis] * sin;
        let cover_from = [
            standoff(second, true).max(scaled(0)),
            far_u.map_or(0.0, |crease| standoff(crease, false)).max(scaled(0)),
            standoff(first, true).max(scaled(1)),
            far_v.map_or(0.0, |crease| standoff(crease, false)).max(scaled(1)),
        ];
        let decor_from = [true, far_u.is_some(), true, far_v.is_some()]
            .map(|crease| fab.decor_margin + if crease { 0.5 * fab.hinge_width } else { 0.0 });
        let label = name.label(true);
        let cover = Layer { name: format!("cover {label} outer"), material: Material::Cover, face: Face::Outer };
        let cover = cover.cut(&flat, name, cover_from, anchors, fab, &mut trimmed)?;
        // Edges O → first end (v = 0), first end → far (u = end), far → second end (v = end),
        // second end → O (u = 0).
        cover_edges.push([cover_from[2], cover_from[1], cover_from[3], cover_from[0]]);
        let paper = Layer { name: format!("decor {label} inner"), material: Material::Decorative, face: Face::Inner };
        let paper = paper.cut(&flat, name, decor_from, anchors, fab, &mut trimmed)?;
        // The pieces as cut, corners off for the holes included, in the panel's (u, v).
        let on_panel = |piece: &Piece| piece.outline.iter().map(|p| flat.oblique(p)).collect();
        panel_layers.push(PanelLayers {
            panel: face.panel,
            lengths: flat.lengths,
            cover: on_panel(&cover),
            decor: on_panel(&paper),
        });
        decor.push(paper);
        covers.push(mirror(cover));
    }
    let adhesive: Vec<Piece> = covers.iter().chain(&decor).map(|piece| piece.as_adhesive(&piece.name)).collect();
    let pieces = covers.into_iter().chain(adhesive).chain(decor).collect();
    // One line per layer, counting the panels of each kind.
    let notes = [Material::Cover, Material::Decorative]
        .into_iter()
        .filter_map(|material| {
            let counts: Vec<(Panel, usize)> =
                trimmed.iter().filter(|((m, _), _)| *m == material).map(|((_, panel), n)| (*panel, *n)).collect();
            let total: usize = counts.iter().map(|(_, n)| n).sum();
            let kinds: Vec<String> = counts.iter().map(|(panel, n)| format!("{n} {}", panel.name())).collect();
            let layer = if material == Material::Cover { "covers" } else { "decorative papers" };
            (total > 0).then(|| {
                format!(
                    "the {layer} of {total} panels ({}) stop short of their anchor holes and have their far corner cut off to clear them by min_web = {} mm",
                    kinds.join(", "),
                    fab.min_web
                )
            })
        })
        .collect();
    Ok(SheetLayers { pieces, standoffs, cover_edges, panel_layers, notes })
}

/// One panel's layer: what it is, before it is cut to the panel.
struct Layer {
    name: String,
    material: Material,
    face: Face,
}

impl Layer {
    /// The layer on `flat`, `from` each of the panel's edges (mm, in the order u = 0, u = end,
    /// v = 0, v = end), with the anchor hole punched through it or cleared by `min_web`, each
    /// corner cut counted in `trimmed`.
    fn cut(
        self,
        flat: &FlatPanel,
        panel: CellPanel,
        from: [f64; 4],
        anchors: &AnchorPlan,
        fab: &FabricationSpec,
        trimmed: &mut BTreeMap<(Material, Panel), usize>,
    ) -> Result<Piece, FabricationError> {
        let sin = flat.sector.sin();
        let [lu, lv] = flat.lengths;
        let u = [from[0] / sin, lu - from[1] / sin];
        let v = [from[2] / sin, lv - from[3] / sin];
        let outline = if u[1] > u[0] && v[1] > v[0] { flat.quad(u, v) } else { Vec::new() };
        let AroundAnchor { outline, hole, corner_cut } = around_anchor(outline, flat, anchors, fab);
        if corner_cut {
            *trimmed.entry((self.material, panel.panel)).or_default() += 1;
        }
        if outline.len() < 3 || signed_area(&outline) <= 0.0 {
            let (field, value) = match self.material {
                Material::Cover => ("fabrication.cover_thickness", format!("{} mm", fab.cover_thickness)),
                _ => ("fabrication.decor_margin", format!("{} mm", fab.decor_margin)),
            };
            return Err(FabricationError {
                field: field.into(),
                value,
                reason: format!(
                    "leaves nothing of {} once it clears the hinge bands, the covers across its creases and its anchor hole; use thinner covers, a smaller fabrication.min_clearance, a smaller margin or narrower hinges",
                    self.name
                ),
            });
        }
        let mut piece =
            Piece::labelled(&self.name, self.material, (vec![panel], self.face), outline, flat.label_height());
        piece.holes.extend(hole);
        Ok(piece)
    }
}
